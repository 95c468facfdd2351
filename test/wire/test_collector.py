"""The garbage collector off the loop: start-up objects frozen, every collection measured."""

from __future__ import annotations

import gc

from afti_fcs.wire.collector import CollectorPauses, freeze_start_up, process_pauses


def test_frozen_start_up_objects_are_out_of_every_later_collection():
    start_up = [[i] for i in range(50_000)]  # tracked containers, as a node's imports and designs leave
    try:
        frozen = freeze_start_up()
        assert frozen >= len(start_up)
        # A full collection now walks only what is younger: none of the frozen objects is in a generation.
        tracked = {id(o) for generation in range(3) for o in gc.get_objects(generation)}
        assert not any(id(o) in tracked for o in start_up[::1000])
    finally:
        gc.unfreeze()  # the test process goes on as it was
        process_pauses().armed = False


def test_every_collection_of_the_run_is_counted_with_its_pause():
    pauses = CollectorPauses()
    try:
        gc.collect()
        assert pauses.collections == 0  # not armed: start-up is not the run
        pauses.armed = True
        gc.collect(0)
        gc.collect()
        assert pauses.collections >= 2 and pauses.full_collections >= 1
        assert 0.0 < pauses.max_pause_s < 10.0
    finally:
        pauses.close()
    counted = pauses.collections
    gc.collect()
    assert pauses.collections == counted  # closed: no longer measuring


def test_the_freeze_arms_the_process_measurement_after_its_own_collection():
    pauses = process_pauses()
    assert process_pauses() is pauses  # one per process
    before = pauses.collections
    try:
        freeze_start_up()
        assert pauses.armed and pauses.collections == before  # its own collection is start-up's
    finally:
        gc.unfreeze()
        pauses.armed = False
