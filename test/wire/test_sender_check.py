"""SenderCheck: a control input from its named producer is accepted; anyone else is refused, reported once."""

from __future__ import annotations

from afti_fcs.wire.sender_check import UNKNOWN_NODE, UNNAMED_WAIT_S, Publisher, SenderCheck

PARTICIPANT_A = bytes(range(12))
PARTICIPANT_B = bytes(range(100, 112))
CONTROLLER = Publisher("controller_node", "/", PARTICIPANT_A + b"\x00\x00\x13\x03")
ROGUE = Publisher("rogue_node", "/", PARTICIPANT_B + b"\x00\x00\x13\x03")
OTHER_JET = Publisher("controller_node", "/jet2", PARTICIPANT_B + b"\x00\x00\x14\x03")
UNNAMED = Publisher(UNKNOWN_NODE, "/", PARTICIPANT_B + b"\x00\x00\x15\x03")


def _check(graph: list[Publisher], lookups: list[int] | None = None) -> SenderCheck:
    def publishers():
        if lookups is not None:
            lookups.append(1)
        return list(graph)

    return SenderCheck("/afti/actuator_command", ("controller_node",), "/", publishers)


def test_the_producer_is_accepted_and_looked_up_once():
    lookups: list[int] = []
    check = _check([CONTROLLER, ROGUE], lookups)
    for k in range(3):
        admission = check.admit(f"command {k}", CONTROLLER.gid, 0.0)
        assert admission.accepted == [f"command {k}"] and admission.intruders == []
    assert len(lookups) == 1  # later messages of a known writer cost a set lookup, not a graph query
    assert check.intruders == [] and check.refused_messages == 0 and not check.waiting


def test_another_publisher_is_refused_and_reported_on_its_first_message_only():
    check = _check([CONTROLLER, ROGUE])
    first = check.admit("rogue 0", ROGUE.gid, 0.0)
    assert first.accepted == []
    (intruder,) = first.intruders
    assert intruder.node == "/rogue_node" and intruder.gid == ROGUE.gid and intruder.topic == "/afti/actuator_command"
    assert "rogue_node" in intruder.describe() and ROGUE.gid.hex() in intruder.describe()
    assert first.refused == ["rogue 0"]  # handed back apart: a recorder keeps it off the loop's topic
    again = check.admit("rogue 1", ROGUE.gid, 0.0)
    assert again.accepted == [] and again.intruders == [] and again.refused == ["rogue 1"]
    assert check.admit("command", CONTROLLER.gid, 0.0).accepted == ["command"]
    assert check.refused_messages == 2 and len(check.intruders) == 1


def test_the_producers_name_in_another_namespace_is_an_intruder():
    """A second aircraft's controller (/jet2) must not fly this one."""
    check = _check([CONTROLLER, OTHER_JET])
    (intruder,) = check.admit("jet2 command", OTHER_JET.gid, 0.0).intruders
    assert intruder.node == "/jet2/controller_node"


def test_a_writer_the_graph_does_not_name_yet_is_held_in_order_until_it_does():
    """The first lockstep tick can arrive before ros_discovery_info names the plant's writer."""
    graph = [Publisher(UNKNOWN_NODE, "/", CONTROLLER.gid)]
    check = _check(graph)
    assert check.admit("sample 0", CONTROLLER.gid, 0.0).accepted == []
    assert check.admit("sample 1", CONTROLLER.gid, 0.001).accepted == []
    assert check.waiting and check.retry(0.002).accepted == []
    graph[0] = CONTROLLER  # discovery caught up
    assert check.retry(0.003).accepted == ["sample 0", "sample 1"]
    assert not check.waiting and check.admit("sample 2", CONTROLLER.gid, 0.004).accepted == ["sample 2"]


def test_a_held_writer_named_a_rogue_is_refused_and_an_unnamed_one_dropped_after_the_wait():
    graph = [CONTROLLER, UNNAMED]
    check = _check(graph)
    assert check.admit("held", UNNAMED.gid, 0.0).accepted == []
    assert check.admit("command", CONTROLLER.gid, 0.0).accepted == ["command"]  # not held behind it
    graph[1] = Publisher("rogue_node", "/", UNNAMED.gid)
    admission = check.retry(0.01)
    assert admission.accepted == [] and [i.node for i in admission.intruders] == ["/rogue_node"]
    assert admission.refused == ["held"]
    absent = _check([CONTROLLER])
    absent.admit("ghost", ROGUE.gid, 0.0)
    assert absent.retry(UNNAMED_WAIT_S - 0.01).accepted == [] and absent.waiting
    gone = absent.retry(UNNAMED_WAIT_S + 0.01)
    assert gone.accepted == [] and gone.unidentified == ["ghost"] and not absent.waiting
    assert absent.unidentified_messages == 1 and absent.intruders == []


def test_giving_up_hands_back_what_is_held_in_order():
    """A recorder that stops while a writer is still unnamed keeps its messages (apart) rather than losing them."""
    check = _check([UNNAMED])
    check.admit("a", UNNAMED.gid, 0.0)
    check.admit("b", UNNAMED.gid, 0.001)
    assert check.give_up() == ["a", "b"] and not check.waiting and check.unidentified_messages == 2
    assert check.give_up() == []


def test_any_of_several_producers_is_accepted():
    stick = Publisher("stick_node", "/", PARTICIPANT_B + b"\x00\x00\x16\x03")
    check = SenderCheck("/afti/reference", ("command_node", "stick_node"), "/", lambda: [stick])
    assert check.admit("v", stick.gid, 0.0).accepted == ["v"]
