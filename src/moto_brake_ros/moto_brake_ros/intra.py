"""Publishers and subscriptions of our nodes; intra-process delivery between nodes composed
in one process (rclcpp has it, rclpy not).

Every publisher keeps its matched-reader count from its matched events
(:class:`CountedPublisher`): the nodes skip topics nobody listens to, and asking the
middleware for the count costs a lock and a call per publish. Publishers and subscriptions
made with a :class:`..wire.FlatCodec` move the hot control messages as flat tuples: raw CDR
on DDS, the tuple itself between local nodes.

Nodes built with an :class:`IntraProcess` hand messages to each other's callbacks directly
instead of through DDS (serialise, take, deserialise: more than a physics step costs),
while every topic stays on DDS for anybody outside: a publication is
serialised only when a DDS subscriber (a recorder, ``moto-brake`` tools, a test probe) is
matched. Nodes built without one use plain rclpy publishers and subscriptions.

Rules that keep it equivalent to DDS delivery:
- delivery is queued and run by the spin loop (:func:`..runner.spin_until` drains it), never
  inside ``publish``: no recursion, and callbacks run in publication order;
- a callback must not keep the message object (publishers reuse theirs): read its fields
  (a codec subscription gets an immutable tuple, read off at publication).
"""
from __future__ import annotations

from collections import defaultdict, deque
from typing import Any, Callable


class IntraProcess:
    """The local bus of one process: resolved topic name -> local subscription callbacks."""

    def __init__(self) -> None:
        # resolved topic -> [(callback, codec or None: the callback takes tuples)]
        self._callbacks: dict[str, list[tuple[Callable, Any]]] = defaultdict(list)
        self._publishers: dict[str, int] = defaultdict(int)
        self._queue: deque = deque()

    def publisher(self, node, msg_type, topic: str, qos, codec=None) -> "LocalPublisher":
        name = node.resolve_topic_name(topic)
        self._publishers[name] += 1
        return LocalPublisher(self, name, CountedPublisher(node, msg_type, topic, qos, codec))

    def subscription(self, node, msg_type, topic: str, callback: Callable, qos, codec=None
                     ) -> "LocalSubscription":
        name = node.resolve_topic_name(topic)
        self._callbacks[name].append((callback, codec))
        return LocalSubscription(self, name)

    def drain(self, limit: int = 256) -> int:
        """Run up to ``limit`` queued deliveries (and those they cause); how many ran.

        Bounded so that the spin loop gets back to the executor (timers, services, DDS
        subscribers) every few samples even while a lockstep run feeds itself.
        """
        queue, n = self._queue, 0
        while queue and n < limit:
            callback, msg = queue.popleft()
            callback(msg)
            n += 1
        return n


class CountedPublisher:
    """An rclpy publisher whose ``get_subscription_count()`` is kept by its matched events.

    rclpy's own asks the middleware at every call (a lock and a look-up, and the loops ask
    per sample); the count changes
    only when discovery matches or unmatches a reader, which the matched event reports (the
    executor runs it; events of readers matched before the node was added are queued).
    """

    def __init__(self, node, msg_type, topic: str, qos, codec=None):
        from rclpy.event_handler import PublisherEventCallbacks

        self.readers = 0
        self.matches = 0  # readers ever matched: a reader that replaced another counts too
        self.codec = codec
        self.publisher = node.create_publisher(
            msg_type, topic, qos, event_callbacks=PublisherEventCallbacks(
                matched=self._on_matched))
        self.publish = self.publisher.publish
        self.topic_name = self.publisher.topic_name

    def _on_matched(self, status) -> None:
        self.readers = status.current_count
        self.matches = status.total_count

    def publish_values(self, values: tuple) -> None:
        """Publish the flat tuple of the codec's fields, serialized by the codec."""
        self.publisher.publish(self.codec.encode(values))

    def get_subscription_count(self) -> int:
        return self.readers

    @property
    def dds_readers(self) -> int:
        """DDS readers matched on this writer's side."""
        return self.readers


class LocalPublisher:
    """Publishes to local callbacks (queued) and, when someone outside listens, to DDS."""

    def __init__(self, bus: IntraProcess, name: str, dds_publisher):
        self._bus = bus
        self._local = bus._callbacks[name]  # the live list: later subscriptions count too
        self._dds = dds_publisher
        self.topic_name = name

    def publish(self, msg) -> None:
        if self._local:
            self._bus._queue.extend((cb, codec.values(msg) if codec else msg)
                                    for cb, codec in self._local)
        if self._dds.readers:
            self._dds.publish(msg)

    def publish_values(self, values: tuple) -> None:
        if self._local:
            msg = None
            for cb, codec in self._local:
                if codec is None and msg is None:
                    msg = self._dds.codec.message(values)
                self._bus._queue.append((cb, values if codec else msg))
        if self._dds.readers:
            self._dds.publish_values(values)

    def get_subscription_count(self) -> int:
        return len(self._local) + self._dds.readers

    @property
    def dds_readers(self) -> int:
        """DDS readers matched on this writer's side (the local callbacks are not)."""
        return self._dds.readers

    @property
    def matches(self) -> int:
        """Readers ever matched (local ones are never removed)."""
        return len(self._local) + self._dds.matches


class LocalSubscription:
    """A local callback registration; counts local and DDS publishers like a subscription."""

    def __init__(self, bus: IntraProcess, name: str):
        self._bus = bus
        self.topic_name = name

    def get_publisher_count(self) -> int:
        return self._bus._publishers[self.topic_name]


class Refusals:
    """A node's count of refused messages (``on_reject`` of :func:`make_subscription`, and
    the node's own checks); the 1st, 2nd, 4th, 8th ... go to the log with the reason."""

    def __init__(self, logger):
        self.count = 0
        self._logger = logger

    def __call__(self, reason: str) -> None:
        self.count += 1
        if self.count & (self.count - 1) == 0:
            self._logger.warning(f"message refused ({self.count} so far): {reason}")


def _decoding(decode: Callable, callback: Callable, on_reject) -> Callable[[bytes], None]:
    from moto_brake_ros.wire import DecodeError

    def take(data: bytes) -> None:
        try:
            values = decode(data)
        except DecodeError as exc:
            if on_reject is not None:
                on_reject(str(exc))
            return
        callback(values)

    return take


def readers_to_match(node, publisher) -> int:
    """Readers of ``publisher``'s topic that the graph shows and that this VOLATILE writer
    has not matched yet (those asking TRANSIENT_LOCAL never match it, and are not counted).

    DDS matches the two directions of a pair independently, and the ROS graph learns of a
    reader by its own path: a reader can be in the graph, matched on its side, and not yet
    on the writer's, which then never sends it what it publishes in the meantime. A run
    that starts only once this is 0 loses none of its first samples to such a reader (a
    recorder's, on a loaded machine)."""
    from rclpy.qos import DurabilityPolicy

    shown = sum(1 for info in node.get_subscriptions_info_by_topic(publisher.topic_name)
                if info.qos_profile.durability != DurabilityPolicy.TRANSIENT_LOCAL)
    return max(0, shown - publisher.dds_readers)


def make_publisher(node, intra: IntraProcess | None, msg_type, topic: str, qos, codec=None):
    """A publisher with ``publish(msg)``; with a :class:`..wire.FlatCodec` also
    ``publish_values(values)`` (the flat tuple of the message's fields)."""
    if intra is None:
        return CountedPublisher(node, msg_type, topic, qos, codec)
    return intra.publisher(node, msg_type, topic, qos, codec)


def make_subscription(node, intra: IntraProcess | None, msg_type, topic: str, callback, qos,
                      codec=None, on_reject: Callable[[str], None] | None = None,
                      on_matched: Callable[[int], None] | None = None):
    """``callback(msg)``; with a :class:`..wire.FlatCodec`, ``callback(values)`` with the flat
    tuple of the message's fields, taken raw from DDS (or read off a local message).

    A raw message that does not decode (:class:`..wire.DecodeError`) is dropped and
    ``on_reject(reason)`` called: the node counts and flags it, it never raises.
    ``on_matched(total)``: the DDS reader matched a writer (``total``: writers it ever
    matched; local delivery has no matching to report)."""
    if intra is not None:
        return intra.subscription(node, msg_type, topic, callback, qos, codec)
    events = None
    if on_matched is not None:
        from rclpy.event_handler import SubscriptionEventCallbacks

        def matched(status: Any) -> None:
            on_matched(status.total_count)

        events = SubscriptionEventCallbacks(matched=matched)
    if codec is not None:
        return node.create_subscription(
            msg_type, topic, _decoding(codec.decode, callback, on_reject), qos, raw=True,
            event_callbacks=events)
    return node.create_subscription(msg_type, topic, callback, qos, event_callbacks=events)
