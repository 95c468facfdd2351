"""A subscription that knows which publisher sent each message.

rcl hands every taken message to rclpy with the sender's GID (the DDS writer's
16-byte GUID: 12 bytes name its participant, 4 the writer in it), but rclpy 7.1
(Jazzy) drops it: its ``MessageInfo`` has timestamps and sequence numbers only
(ros2/rclpy keeps ``publisher_gid`` out of the Python dict). The graph does
give each publisher's GID (``Node.get_publishers_info_by_topic`` ->
``endpoint_gid``), so with the per-message GID a consumer can tell the
publisher it expects from any other process on the domain.

:class:`SenderIdentifiedSubscription` is an rclpy :class:`~rclpy.waitable.Waitable`
around an rcl subscription that this module takes from with
``rcl_take_serialized_message`` through ctypes (the C struct keeps the GID),
then deserializes with rclpy. Both executors serve it (the SingleThreadedExecutor
through its wait set, the Jazzy EventsExecutor through the subscription's
new-message callback). What it relies on: the layout of ``rmw_message_info_t``
and ``rmw_gid_t`` in Jazzy's rmw (``RMW_GID_STORAGE_SIZE`` 16), and librcl and
librcutils being loaded by rclpy (they are: its extension links them).
:func:`sender_identity_available` says whether the binding works here.

The same take keeps the message's timestamps and sequence number
(:class:`TakenInfo`, ``info=True``): the recorder writes them as log and
publish time, and the Jazzy EventsExecutor cannot serve rclpy's own raw
subscription with message info.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Awaitable, Callable
from functools import cache
from typing import Any, NamedTuple

from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.type_support import check_for_type_support
from rclpy.waitable import NumberOfEntities, Waitable

GID_SIZE = 16
"""Bytes of an rmw GID in Jazzy (``RMW_GID_STORAGE_SIZE``)."""

_TAKE_FAILED = 401  # RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing to take
_BUFFER_BYTES = 4096  # initial capacity; rcl grows it for a larger message


class _Allocator(ctypes.Structure):
    _fields_ = [
        ("allocate", ctypes.c_void_p),
        ("deallocate", ctypes.c_void_p),
        ("reallocate", ctypes.c_void_p),
        ("zero_allocate", ctypes.c_void_p),
        ("state", ctypes.c_void_p),
    ]


class _SerializedMessage(ctypes.Structure):  # rcutils_uint8_array_t
    _fields_ = [
        ("buffer", ctypes.POINTER(ctypes.c_uint8)),
        ("buffer_length", ctypes.c_size_t),
        ("buffer_capacity", ctypes.c_size_t),
        ("allocator", _Allocator),
    ]


class _Gid(ctypes.Structure):  # rmw_gid_t
    _fields_ = [("implementation_identifier", ctypes.c_char_p), ("data", ctypes.c_uint8 * GID_SIZE)]


class _MessageInfo(ctypes.Structure):  # rmw_message_info_t
    _fields_ = [
        ("source_timestamp", ctypes.c_int64),
        ("received_timestamp", ctypes.c_int64),
        ("publication_sequence_number", ctypes.c_uint64),
        ("reception_sequence_number", ctypes.c_uint64),
        ("publisher_gid", _Gid),
        ("from_intra_process", ctypes.c_bool),
    ]


class _Rcl:
    """The two C libraries and the three functions this module calls."""

    def __init__(self) -> None:
        self.rcl = ctypes.CDLL("librcl.so")
        self.rcutils = ctypes.CDLL("librcutils.so")
        self.rcutils.rcutils_get_default_allocator.restype = _Allocator
        self.rcutils.rcutils_uint8_array_init.argtypes = [
            ctypes.POINTER(_SerializedMessage),
            ctypes.c_size_t,
            ctypes.POINTER(_Allocator),
        ]
        self.rcutils.rcutils_uint8_array_fini.argtypes = [ctypes.POINTER(_SerializedMessage)]
        self.rcl.rcl_take_serialized_message.argtypes = [
            ctypes.c_void_p,
            ctypes.POINTER(_SerializedMessage),
            ctypes.POINTER(_MessageInfo),
            ctypes.c_void_p,
        ]

    def new_buffer(self) -> _SerializedMessage:
        buffer = _SerializedMessage()
        allocator = self.rcutils.rcutils_get_default_allocator()
        if self.rcutils.rcutils_uint8_array_init(ctypes.byref(buffer), _BUFFER_BYTES, ctypes.byref(allocator)) != 0:
            raise MemoryError("rcutils_uint8_array_init failed")
        return buffer


@cache
def _rcl() -> _Rcl:
    import rclpy.impl.implementation_singleton  # noqa: F401  (loads librcl and librcutils into the process)

    return _Rcl()


def sender_identity_available() -> bool:
    """True when the ctypes binding to rcl loads here (the node then identifies every sender)."""
    try:
        _rcl()
    except OSError:
        return False
    return True


class TakenInfo(NamedTuple):
    """What rcl says of a taken message: its timestamps (ns), its sequence number, its sender.

    Also what the recorder writes (log time = ``received_timestamp``, publish
    time = ``source_timestamp``): rclpy's raw subscription gives the same values
    as a dict, but the Jazzy EventsExecutor cannot serve such a subscription.
    """

    source_timestamp: int
    received_timestamp: int
    publication_sequence_number: int
    publisher_gid: bytes

    @classmethod
    def from_rclpy(cls, info: dict) -> TakenInfo:
        """From rclpy's message-info dict (no sender GID there: 16 zero bytes)."""
        return cls(
            int(info.get("source_timestamp") or 0),
            int(info.get("received_timestamp") or 0),
            int(info.get("publication_sequence_number") or 0),
            bytes(GID_SIZE),
        )


async def _done() -> None:
    """What :meth:`SenderIdentifiedSubscription.execute` returns for the executor to await: nothing left."""


class SenderIdentifiedSubscription(Waitable):
    """A subscription whose callback gets ``(message, sender_gid)``, or ``(message, TakenInfo)``.

    Parameters
    ----------
    node : rclpy.node.Node
        The node that owns it (it is added to the node's waitables; rclpy's ``destroy_node`` does not destroy
        waitables: :meth:`destroy` it first where the process lives on).
    msg_type : type
        The ROS message class.
    topic : str
        Topic name (resolved like any subscription's: relative names take the node's namespace).
    callback : callable
        Called for each message as ``callback(message, sender_gid)`` (the 16-byte GID); with ``info``,
        ``callback(message, taken_info)``; with ``batch``, once per take as ``callback([(message, ...), ...])``.
    qos : QoSProfile
        The subscription's QoS.
    raw : bool
        Hand the callback the serialized bytes as taken (the reader decodes them), not a message.
    info : bool
        Hand the callback the message's :class:`TakenInfo` instead of the sender's GID.
    batch : bool
        Hand the callback all that one take took, in order, in one call (the recorder writes a
        burst, then lets the next gather).
    """

    def __init__(
        self,
        node: Any,
        msg_type: type,
        topic: str,
        callback: Callable[..., None],
        qos: QoSProfile,
        *,
        raw: bool = False,
        info: bool = False,
        batch: bool = False,
    ) -> None:
        super().__init__(node.default_callback_group)
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

        self._lib = _rcl()
        self.msg_type = msg_type
        self.callback = callback
        self.raw = raw
        self.with_info = info
        self.batch = batch
        check_for_type_support(msg_type)  # as create_subscription does: loads the type's C support if not yet
        with node.handle:
            self.handle = _rclpy.Subscription(node.handle, msg_type, topic, qos.get_c_qos_profile())
        self.topic_name = self.handle.get_topic_name()
        self._buffer = self._lib.new_buffer()
        self._info = _MessageInfo()
        self._index: int | None = None
        node.add_waitable(self)
        self._node = node

    # -- Waitable ---------------------------------------------------------
    def add_to_wait_set(self, wait_set) -> None:
        """Add the rcl subscription to the executor's wait set."""
        self._index = wait_set.add_subscription(self.handle)

    def get_num_entities(self) -> NumberOfEntities:
        """One subscription."""
        return NumberOfEntities(num_subs=1)

    def is_ready(self, wait_set) -> bool:
        """The subscription has a message."""
        return self._index is not None and wait_set.is_ready("subscription", self._index)

    def take_data(self) -> list[tuple[bytes, TakenInfo]]:
        """Every message waiting, as (serialized bytes, what rcl says of it)."""
        taken = []
        with self.handle:
            pointer = self.handle.pointer
            while True:
                rc = self._lib.rcl.rcl_take_serialized_message(
                    pointer, ctypes.byref(self._buffer), ctypes.byref(self._info), None
                )
                if rc == _TAKE_FAILED:
                    break
                if rc != 0:
                    raise RuntimeError(f"rcl_take_serialized_message on {self.topic_name} returned {rc}")
                data = ctypes.string_at(self._buffer.buffer, self._buffer.buffer_length)
                i = self._info
                sender = bytes(i.publisher_gid.data)
                taken.append(
                    (data, TakenInfo(i.source_timestamp, i.received_timestamp, i.publication_sequence_number, sender))
                )
        return taken

    def execute(self, taken_data: list[tuple[bytes, TakenInfo]]) -> Awaitable[None]:
        """Call the callback with each taken message (deserialized unless ``raw``) and its sender's GID (or info).

        With ``batch``, once with the list of them.

        Not a coroutine, though both executors await what it returns: the
        EventsExecutor would otherwise run the work as a task on its next
        spin, after spin_once has returned and been called again, which puts
        a Python round of the spin loop between a message's arrival and its
        callback. Here the callback runs as the message is taken.
        """
        taken = taken_data or ()
        delivered = (
            (
                data if self.raw else deserialize_message(data, self.msg_type),
                info if self.with_info else info.publisher_gid,
            )
            for data, info in taken
        )
        if self.batch:
            if taken:
                self.callback(list(delivered))
        else:
            for message, about in delivered:
                self.callback(message, about)
        return _done()

    # -- life -------------------------------------------------------------
    def get_publisher_count(self) -> int:
        """Publishers matched to this subscription."""
        return self.handle.get_publisher_count()

    def destroy(self) -> None:
        """Destroy the rcl subscription and free the take buffer.

        Only once no executor serves it: the EventsExecutor holds a callback on the subscription.
        """
        self._node.remove_waitable(self)
        self.handle.destroy_when_not_in_use()
        self._lib.rcutils.rcutils_uint8_array_fini(ctypes.byref(self._buffer))
