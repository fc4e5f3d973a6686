"""``player``: republish a bag with its recorded timing (``moto-brake play`` is the same).

    player BAG [--rate R] [--loop] [--topics T ...] [--start-offset S] [--clock [HZ]]
               [--remap OLD:=NEW ...] [--wait-for-subscribers S]

- Timing: a message recorded at bag time ``t`` goes out at ``(t - start) / rate`` after
  the start, ``start`` being the first message time plus ``--start-offset``.
- The CDR bytes are published unchanged (rclpy's ``Publisher.publish`` accepts ``bytes``
  and hands them to ``publish_raw``); publishers use the recorded QoS: reliable and
  transient-local only if every recorded publisher offered it, KEEP_LAST with the
  recorded depth (at least 100).
- ``--clock [HZ]`` publishes ``/clock`` (``rosgraph_msgs/Clock``, default 100 Hz) with the
  bag time being played, so nodes with ``use_sim_time`` follow the bag. If the replayed
  topics include a recorded ``/clock`` (a simulator's run), that one is replayed and no
  second clock is generated: two clocks would make the time jump back and forth.
- ``--wait-for-subscribers S``: before starting, wait up to S s until every publisher is
  matched by a subscriber (fresh processes need ~2 s to discover each other).
- Topics whose type has no installed Python module are skipped with a warning.
- No time filter unless asked: without ``--start-offset`` every message is played, from the
  first one stored (whatever ``metadata.yaml`` says the start is).
- A bag that is not whole (a file missing, unlisted, truncated or corrupt: see
  :mod:`moto_brake_eval.bag.reader`) is refused, unless ``--partial`` asks to play what is
  readable.

Exit codes: 0 when every selected message was published (or SIGINT/SIGTERM stopped it);
1 when fewer were published than selected (skipped topics, a chunk that failed its CRC
mid-way, ``--partial`` on a damaged bag), with the reason on stderr; 2 when the bag cannot
be read or is refused (one line).
"""
from __future__ import annotations

import argparse
import gc
import math
import signal
import sys
import time
from typing import Any

from moto_brake_ros import ros_env

CLOCK_TOPIC = "/clock"
DEFAULT_CLOCK_HZ = 100.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="bag directory (metadata.yaml + files) or .mcap file")
    parser.add_argument("--rate", "-r", type=float, default=1.0,
                        help="playback speed factor (2: twice as fast)")
    parser.add_argument("--loop", "-l", action="store_true", help="play again and again")
    parser.add_argument("--topics", nargs="+", metavar="TOPIC",
                        help="play only these topics")
    parser.add_argument("--start-offset", type=float, default=0.0, metavar="S",
                        help="skip the first S seconds of the bag")
    parser.add_argument("--clock", nargs="?", type=float, const=DEFAULT_CLOCK_HZ,
                        default=None, metavar="HZ",
                        help=f"publish /clock at HZ (default {DEFAULT_CLOCK_HZ:g}) "
                             "from the bag time")
    parser.add_argument("--remap", action="append", default=[], metavar="OLD:=NEW",
                        help="publish topic OLD as NEW (repeatable)")
    parser.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                        help="wait up to S s for a subscriber on every topic first")
    parser.add_argument("--partial", action="store_true",
                        help="play what is readable of a bag that is not whole (exit 1)")


def parse_remaps(items: list[str]) -> dict[str, str]:
    remaps = {}
    for item in items:
        old, sep, new = item.partition(":=")
        if not sep or not old or not new:
            raise ValueError(f"--remap {item!r}: expected OLD:=NEW")
        remaps["/" + old.lstrip("/")] = "/" + new.lstrip("/")
    return remaps


def publisher_qos(offered):
    """QoS for republishing, from the recorded offered profiles (rosbags Qos tuples)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    names = [(q.reliability.name, q.durability.name, q.depth) for q in offered]
    reliable = all(r != "BEST_EFFORT" for r, _, _ in names)
    latched = bool(names) and all(d == "TRANSIENT_LOCAL" for _, d, _ in names)
    depth = max([100] + [d for _, _, d in names])
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=min(depth, 5000),
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Player:
    """Plays one bag through publishers of ``node`` (no executor needed: nothing to receive)."""

    def __init__(self, node, options: argparse.Namespace, stop: list):
        from moto_brake_eval.bag.reader import BagError, bag_info, topic_qos
        from moto_brake_eval.bag.typesys import message_class

        if not (math.isfinite(options.rate) and options.rate > 0):
            raise BagError(f"--rate must be a finite number > 0, got {options.rate}")
        if options.clock is not None and not (math.isfinite(options.clock) and options.clock > 0):
            raise BagError(f"--clock must be a finite rate > 0 Hz, got {options.clock}")
        if not (math.isfinite(options.start_offset) and options.start_offset >= 0):
            raise BagError(f"--start-offset must be a finite number >= 0, got "
                           f"{options.start_offset}")
        self.node, self.options, self.stop = node, options, stop
        self.info = bag_info(options.bag)
        if self.info.problems and not options.partial:
            raise BagError(f"{options.bag}: the bag is not whole: "
                           + "; ".join(self.info.problems) + " (--partial plays the rest)")
        for problem in self.info.problems:
            self._warn(f"playing a partial bag: {problem}")
        available = {t.name: t for t in self.info.topics}
        wanted = self.wanted = options.topics or sorted(available)
        missing = [t for t in wanted if t not in available]
        if missing:
            raise BagError(f"{options.bag}: no topic(s) {', '.join(missing)} in the bag "
                           f"(it has {', '.join(sorted(available))})")
        remaps = parse_remaps(options.remap)
        qos = topic_qos(options.bag)
        self.publishers = {}
        for topic in wanted:
            if not available[topic].count:
                continue  # nothing to publish (rosbag2 lists topics that got no message)
            cls = message_class(available[topic].msgtype)
            if cls is None:
                self._warn(f"skipping {topic}: type {available[topic].msgtype} is not installed")
                continue
            self.publishers[topic] = node.create_publisher(
                cls, remaps.get(topic, topic), publisher_qos(qos.get(topic, ())))
        if not self.publishers or not self.info.message_count:
            why = ("the bag holds no messages" if not self.info.message_count
                   else "no topic with an installed type")
            raise BagError(f"{options.bag}: nothing to play ({why})")
        self.clock_publisher: Any = None
        if options.clock:
            if CLOCK_TOPIC in self.publishers:
                self._warn("the bag has /clock: replaying it instead of generating a second one")
            else:
                from rosgraph_msgs.msg import Clock

                self.clock_publisher = node.create_publisher(Clock, CLOCK_TOPIC, 10)
        self.start_ns = self.info.start_ns + int(options.start_offset * 1e9)
        # a time window only when asked for one: no offset, no filter
        self.window_ns = self.start_ns if options.start_offset > 0 else None
        self.selected = self._count_selected(wanted)
        self.published = 0
        self.passes = 0  # complete passes over the bag
        self.failure = ""  # why a pass ended early (a read error), '' if it did not

    def _count_selected(self, wanted: list[str]) -> int:
        """Messages the options select: the index counts, or a pass with a start offset."""
        from moto_brake_eval.bag.reader import read_raw

        if self.window_ns is None:
            return sum(t.count for t in self.info.topics if t.name in set(wanted))
        return sum(1 for _ in read_raw(self.options.bag, wanted, start_ns=self.window_ns,
                                       partial=self.options.partial))

    def _warn(self, text: str) -> None:
        print(f"player: {text}", file=sys.stderr)

    def wait_for_subscribers(self, timeout: float) -> None:
        endpoints = list(self.publishers.values()) + (
            [self.clock_publisher] if self.clock_publisher else [])
        deadline = time.monotonic() + timeout
        while not self.stop and time.monotonic() < deadline:
            if all(p.get_subscription_count() > 0 for p in endpoints):
                return
            time.sleep(0.02)
        if not self.stop:
            lonely = [p.topic_name for p in endpoints if p.get_subscription_count() == 0]
            self._warn(f"no subscriber after {timeout:g} s on {', '.join(lonely)}; playing anyway")

    def play_once(self) -> bool:
        """One pass over the bag; False if stopped by a signal."""
        from rosgraph_msgs.msg import Clock

        from moto_brake_eval.bag.reader import BagError, read_raw

        rate = self.options.rate
        clock_period = 1.0 / self.options.clock if self.clock_publisher else None
        clock_msg = Clock()
        wall0 = time.monotonic()
        next_clock = wall0

        def publish_clock(bag_ns: int) -> None:
            clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(bag_ns, 1_000_000_000)
            self.clock_publisher.publish(clock_msg)

        last_ns = None  # the time stamp of the last message played

        messages = read_raw(self.options.bag, list(self.publishers), start_ns=self.window_ns,
                            partial=self.options.partial)
        while True:
            try:
                msg = next(messages)
            except StopIteration:
                break
            except BagError as exc:  # e.g. a chunk failing its CRC: stop, say so
                self.failure = str(exc)
                return True
            due = wall0 + (msg.timestamp_ns - self.start_ns) / 1e9 / rate
            while True:
                if self.stop:
                    return False
                now = time.monotonic()
                if clock_period is not None and next_clock <= min(now, due):
                    publish_clock(self.start_ns + int((next_clock - wall0) * rate * 1e9))
                    next_clock += clock_period
                    continue
                wake = due if clock_period is None else min(due, next_clock)
                if wake <= now:
                    break
                time.sleep(min(wake - now, 0.05))
            self.publishers[msg.topic].publish(msg.data)
            self.published += 1
            last_ns = msg.timestamp_ns
        if self.clock_publisher is not None and last_ns is not None:
            # the time of the end of the bag, as last word: the last message's stamp, not
            # the wall time now (on a loaded machine that was 119 ms past the bag's end)
            publish_clock(last_ns)
        self.passes += 1
        return True

    def play(self) -> None:
        from rclpy.duration import Duration

        if self.options.wait_for_subscribers > 0:
            self.wait_for_subscribers(self.options.wait_for_subscribers)
        while self.play_once() and self.options.loop and not self.failure:
            pass
        # Reliable messages still in the DDS history would die with the publisher.
        for publisher in self.publishers.values():
            if publisher.get_subscription_count():
                publisher.wait_for_all_acked(Duration(seconds=1.0))


def run(options: argparse.Namespace, argv: list[str] | None = None) -> int:
    """Play as ``options`` say (the environment must have been prepared); exit code."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from moto_brake_eval.bag.reader import BagError

    # Checked before any ROS set-up: a broken bag gives its one-line error quickly.
    try:
        parse_remaps(options.remap)
    except ValueError as exc:
        print(f"player: {exc}", file=sys.stderr)
        return 2
    stop: list = []
    previous = {sig: signal.signal(sig, lambda signum, _frame: stop.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    context = rclpy.Context()
    rclpy.init(args=argv, context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("player", context=context)
    try:
        player = Player(node, options, stop)
        gc.freeze()  # set-up garbage out of the collector's way during playback
        player.play()
    except BagError as exc:
        print(f"player: {exc}", file=sys.stderr)
        return 2
    finally:
        from moto_brake_ros.runner import bounded_shutdown, shutdown_done

        bounded_shutdown()  # the teardown ends within runner.SHUTDOWN_LIMIT or exits 1
        node.destroy_node()
        rclpy.shutdown(context=context)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        shutdown_done()
    return report(player, bool(stop))


def report(player: Player, interrupted: bool) -> int:
    """The last line(s) on stderr and the exit code: 1 when fewer than selected went out."""
    if interrupted:
        print(f"player: {player.published} message(s) published (interrupted)", file=sys.stderr)
        return 0
    passes = max(1, player.passes)
    expected = player.selected * passes
    reasons = []
    if player.failure:
        reasons.append(player.failure)
    counts = {t.name: t.count for t in player.info.topics}
    skipped = [t for t in player.wanted if t not in player.publishers and counts[t]]
    if skipped:
        reasons.append(f"topic(s) {', '.join(skipped)} skipped (type not installed)")
    if player.info.problems:
        reasons.append(f"the bag is not whole ({len(player.info.problems)} problem(s))")
    if player.published == expected and not reasons:
        print(f"player: {player.published} message(s) published", file=sys.stderr)
        return 0
    print(f"player: published {player.published} of the {expected} message(s) selected"
          + (f": {'; '.join(reasons)}" if reasons else ""), file=sys.stderr)
    return 1


def main(argv: list[str] | None = None) -> int:
    ros_env.prepare()
    from rclpy.utilities import remove_ros_args

    argv = list(sys.argv if argv is None else argv)
    parser = argparse.ArgumentParser(prog="player", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    return run(parser.parse_args(remove_ros_args(argv)[1:]), argv)


if __name__ == "__main__":
    sys.exit(main())
