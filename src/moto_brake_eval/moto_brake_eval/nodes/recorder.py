"""``recorder``: record topics into a rosbag2 bag (metadata.yaml + split MCAP files).

    recorder [-o DIR] [--topics T ...] [--regex RE] [--namespace /moto] [--all]
             [--split-duration 1.0] [--max-file-size BYTES] [--flush-interval 0.2]
             [--ros-args -p use_sim_time:=true ...]

Default selection: every topic under ``--namespace`` (default: the node's namespace if it
was remapped with ``--ros-args -r __ns:=/ns``, else ``/moto``) plus ``/clock``. Topics
are discovered as they appear (the graph is polled every 0.2 s) and subscribed *raw*, so
the CDR bytes go to the bag unchanged; the QoS that the publishers offer is stored per
topic (``offered_qos_profiles``), as rosbag2 does, and the subscription adapts to it
(reliable only if every publisher is reliable, transient-local likewise).

Time stamps: the receive time, taken when the subscription callback runs (rclpy's
EventsExecutor runs it within microseconds of the arrival). Without ``use_sim_time`` it is
the system clock (ns since the epoch); with ``use_sim_time:=true`` it is the node's ROS
clock, driven by ``/clock``, so the bag's time axis is simulation time (0 until the first
``/clock`` arrives).

Every option is also a ROS parameter of the same name (``output``, ``topics``, ``regex``,
``namespace``, ``all``, ``split_duration``, ``max_file_size``, ``flush_interval``), and
``realtime_priority`` / ``cpu_dma_latency`` as on the graph's nodes
(:mod:`moto_brake_ros.scheduling`);
``--ros-args -p`` values win over the command line defaults.

SIGINT/SIGTERM: the queued messages are drained (until 0.2 s pass without one and, after a
finished run, the bag holds what its final status says was sent; at most 5 s), the last
file closed, ``metadata.yaml`` written, exit 0; exit 1 (naming topic and count) when a
simulator's final ``status`` was recorded and the bag holds fewer samples than it reports
sent. SIGKILL: the closed files and every chunk flushed (at most ``--flush-interval`` old)
survive; ``moto-brake bag reindex DIR`` makes the bag whole.
"""
from __future__ import annotations

import argparse
import gc
import re
import signal
import sys
import time
from datetime import datetime
from typing import Any

from moto_brake_ros import ros_env
from moto_brake_ros import scheduling
from moto_brake_ros.qos import subscription_qos

DEFAULT_NAMESPACE = "/moto"
STATUS_TYPE = "moto_brake_msgs/msg/SimulatorStatus"  # its final one says what was sent
CLOCK_TOPIC = "/clock"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="recorder", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-o", "--output", default="",
                        help="bag directory to create (default: rosbag2_<date>-<time>)")
    parser.add_argument("--topics", nargs="+", default=[], metavar="TOPIC",
                        help="record exactly these topics")
    parser.add_argument("--regex", default="", help="record topics matching this regex")
    parser.add_argument("--namespace", default="",
                        help="default selection: topics under this namespace, plus /clock "
                             "(default: the node's namespace, e.g. from -r __ns:=/run1, "
                             f"else {DEFAULT_NAMESPACE})")
    parser.add_argument("-a", "--all", action="store_true", help="record every topic")
    parser.add_argument("--split-duration", type=float, default=1.0, metavar="S",
                        help="start a new file after S seconds of messages (0: never)")
    parser.add_argument("--max-file-size", type=int, default=16 * 2**20, metavar="BYTES",
                        help="start a new file after BYTES (0: no limit)")
    parser.add_argument("--flush-interval", type=float, default=0.2, metavar="S",
                        help="hand the data to the OS every S seconds (bounds a SIGKILL's loss)")
    return parser


class TopicSelection:
    """Which topic names to record (explicit list, regex, namespace + /clock, or all)."""

    def __init__(self, topics=(), regex: str = "", namespace: str = DEFAULT_NAMESPACE,
                 record_all: bool = False):
        self.topics = {t if t.startswith("/") else "/" + t for t in topics if t}
        self.regex = re.compile(regex) if regex else None
        self.namespace = "/" + namespace.strip("/") if namespace.strip("/") else ""
        self.record_all = record_all

    def __call__(self, topic: str) -> bool:
        if self.record_all:
            return True
        if self.topics or self.regex:
            return topic in self.topics or bool(self.regex and self.regex.search(topic))
        return (topic == CLOCK_TOPIC or not self.namespace
                or topic == self.namespace or topic.startswith(self.namespace + "/"))


def to_rosbags_qos(profile):
    """rclpy QoSProfile -> rosbags Qos (the enum values are rmw's in both)."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    def span(duration) -> QosTime:
        ns = int(duration.nanoseconds)
        return QosTime(ns // 1_000_000_000, ns % 1_000_000_000)

    return Qos(QosHistory(int(profile.history)), int(profile.depth),
               QosReliability(int(profile.reliability)), QosDurability(int(profile.durability)),
               span(profile.deadline), span(profile.lifespan),
               QosLiveliness(int(profile.liveliness)), span(profile.liveliness_lease_duration),
               bool(profile.avoid_ros_namespace_conventions))


class Recorder:
    """The recording node's logic: graph polling, raw subscriptions, the split writer."""

    def __init__(self, node, writer, selection: TopicSelection, flush_interval: float):
        from moto_brake_eval.bag.typesys import build_typestore

        self.node = node
        self.writer = writer
        self.select = selection
        self.typestore = build_typestore()
        self.ignored: set[str] = set()
        self.subscriptions: dict[str, Any] = {}
        self.received = 0
        self.counts: dict[str, int] = {}        # messages written per topic
        self.last_status: dict[str, bytes] = {}  # newest SimulatorStatus per status topic
        use_sim_time = node.get_parameter("use_sim_time").value
        self._clock = node.get_clock() if use_sim_time else None
        # on the steady clock: with use_sim_time a ROS-time timer would wait for /clock,
        # which is only recorded once discovery has found it
        from rclpy.clock import Clock, ClockType

        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._reports: list = []  # one per simulator status recorded (_progress_reporter)
        node.create_timer(0.2, self._tick, clock=steady)
        if flush_interval > 0:
            node.create_timer(flush_interval, writer.flush, clock=steady)
        self.discover()

    def _tick(self) -> None:
        self.discover()
        self.report_progress()

    def discover(self) -> None:
        """Subscribe every newly appeared topic that is selected and has a publisher."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self.subscriptions or topic in self.ignored or not self.select(topic):
                continue
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers:
                continue  # only subscribers so far: nothing to record, look again later
            msgtype = types[0]
            if len(types) > 1:
                self._warn(f"{topic} has several types {types}; recording {msgtype}")
            self._subscribe(topic, msgtype, [p.qos_profile for p in publishers])

    def _subscribe(self, topic: str, msgtype: str, offered) -> None:
        from moto_brake_eval.bag.typesys import ensure_type, message_class

        cls = message_class(msgtype)
        if cls is None or not ensure_type(self.typestore, msgtype):
            self._warn(f"not recording {topic}: type {msgtype} is not installed "
                       "(no Python module or no .msg definition in the ament index)")
            self.ignored.add(topic)
            return
        conn = self.writer.add_connection(
            topic, msgtype, typestore=self.typestore,
            offered_qos_profiles=[to_rosbags_qos(q) for q in offered])
        write = self.writer.write
        time_ns = time.time_ns
        clock = self._clock
        counts = self.counts
        counts[topic] = 0
        keep = self.last_status if msgtype == STATUS_TYPE else None
        # a simulator's status (ns/status): the recording reports its progress to it
        progress = self._progress_reporter(topic) \
            if keep is not None and topic.endswith("/status") else _no_report

        if clock is not None:
            def on_message(data: bytes) -> None:
                write(conn, clock.now().nanoseconds, data)
                self.received += 1
                counts[topic] += 1
                if keep is not None:
                    keep[topic] = data
                    progress(data)
        else:
            def on_message(data: bytes) -> None:
                # Callback time: the EventsExecutor rejects callbacks that take the
                # message info (with rmw's received_timestamp); it runs a callback within
                # microseconds of the arrival, so the difference is negligible.
                write(conn, time_ns(), data)
                self.received += 1
                counts[topic] += 1
                if keep is not None:
                    keep[topic] = data
                    progress(data)

        self.subscriptions[topic] = self.node.create_subscription(
            cls, topic, on_message, subscription_qos(offered), raw=True)
        self.node.get_logger().info(f"recording {topic} [{msgtype}]")

    def _progress_reporter(self, status_topic: str):
        """A function that reports, for each status of that simulator the recording took,
        how far the recording holds the run on the simulator's ``observer_progress``, so a
        lockstep run waits for this recording instead of outrunning it
        (:class:`moto_brake_sim.pacing.ObserverPacing`): the status's sample, but no
        further than the simulator's per-sample topics have come in. Each topic is a
        reader of its own and DDS does not order across them: under load a status arrives
        while hundreds of ``wheel_speeds`` are still on their way, and a simulator that
        left on the status alone took them with it. The discovery timer reports again
        when those topics have caught up after the last status (:meth:`report_progress`)."""
        from rclpy.serialization import deserialize_message

        from moto_brake_eval.run_completeness import PER_SAMPLE_TOPICS
        from moto_brake_msgs.msg import ObserverProgress, SimulatorStatus
        from moto_brake_ros.qos import progress_qos

        namespace = status_topic[:-len("/status")]
        topic = status_topic[:-len("status")] + "observer_progress"
        self.ignored.add(topic)  # pacing traffic of its own making, not the run's
        publisher = self.node.create_publisher(ObserverProgress, topic, progress_qos())
        report = ObserverProgress(observer=self.node.get_fully_qualified_name())
        per_sample = [(f"{namespace}/{t}", extra) for t, extra in PER_SAMPLE_TOPICS.items()]
        counts = self.counts
        # the last status's sample and missed realtime ticks, the last report
        state = {"status": -1, "missed": 0, "sent": -1}

        def send() -> None:
            # sample k's messages in on a per-sample topic: count - extra = k + 1, less
            # the realtime ticks that published nothing (run_completeness)
            held = min([state["status"]] + [counts[name] - extra + state["missed"]
                                             for name, extra in per_sample if name in counts])
            if held > state["sent"]:
                report.sample = state["sent"] = held
                publisher.publish(report)

        def progress(data: bytes) -> None:
            try:
                status = deserialize_message(data, SimulatorStatus)
            except Exception:  # rclpy's own error types; a bad status is the run's problem
                return
            state["status"], state["missed"] = status.sample, status.missed_ticks
            send()

        self._reports.append(send)
        return progress

    def report_progress(self) -> None:
        """Report again what the per-sample topics brought in since the last status."""
        for send in self._reports:
            send()

    def _warn(self, text: str) -> None:
        self.node.get_logger().warning(text)

    def lost_messages(self) -> list[str]:
        """What the simulator's final status says was sent and this recording lacks
        (:mod:`moto_brake_eval.run_completeness`); nothing while a run has not ended
        (a recording stopped mid-run holds what it was meant to)."""
        from rclpy.serialization import deserialize_message

        from moto_brake_eval.run_completeness import run_problems
        from moto_brake_msgs.msg import SimulatorStatus

        problems = []
        for topic, data in self.last_status.items():
            try:
                status = deserialize_message(data, SimulatorStatus)
            except Exception as exc:  # rclpy's own error types for bytes that do not decode
                problems.append(f"{topic}: the last status does not deserialize ({exc})")
                continue
            if status.state in (status.STATE_FINISHED, status.STATE_FAILED):
                problems += run_problems([status], self.counts, topic[:-len("/status")])
        return problems


def _no_report(data: bytes) -> None:
    """What a topic other than a simulator's status reports: nothing."""


def default_output() -> str:
    return datetime.now().strftime("rosbag2_%Y_%m_%d-%H_%M_%S")


def _declare(node, options: argparse.Namespace) -> argparse.Namespace:
    """Options as ROS parameters (``--ros-args -p`` overrides the command line)."""
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.parameter import Parameter

    values = {}
    for name, value, kind in (
            ("output", options.output, Parameter.Type.STRING),
            ("topics", list(options.topics), Parameter.Type.STRING_ARRAY),
            ("regex", options.regex, Parameter.Type.STRING),
            ("namespace", options.namespace, Parameter.Type.STRING),
            ("all", options.all, Parameter.Type.BOOL),
            ("split_duration", float(options.split_duration), Parameter.Type.DOUBLE),
            ("max_file_size", int(options.max_file_size), Parameter.Type.INTEGER),
            ("flush_interval", float(options.flush_interval), Parameter.Type.DOUBLE)):
        # An empty list has no type of its own: declare the type explicitly.
        param = node.declare_parameter(name, value if value != [] else kind,
                                       ParameterDescriptor(read_only=True))
        values[name] = param.value if param.value is not None else value
    topics: Any = values["topics"]
    values["topics"] = list(topics or [])
    return argparse.Namespace(**values)


def main(argv: list[str] | None = None) -> int:
    ros_env.prepare()
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions
    from rclpy.utilities import remove_ros_args

    argv = list(sys.argv if argv is None else argv)
    options = build_parser().parse_args(remove_ros_args(argv)[1:])
    # Our own handlers: SIGINT and SIGTERM must both finish the bag, not just stop rclpy.
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, _frame: stop.append(signum))
    node = rclpy.create_node("recorder")
    try:
        try:
            declared = _declare(node, options)
            # beside a graph under SCHED_FIFO a recorder under the normal scheduler starves
            scheduling.apply(scheduling.declare(node))
        except (ValueError, PermissionError) as exc:
            print(f"recorder: {exc}", file=sys.stderr)
            return 2
        return _record(node, declared, stop, EventsExecutor)
    finally:
        # the bag is closed: the rest ends within runner.SHUTDOWN_LIMIT or exits 1
        from moto_brake_ros.runner import bounded_shutdown, shutdown_done

        bounded_shutdown()
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        shutdown_done()


def _record(node, options, stop, executor_type) -> int:
    from pathlib import Path

    from moto_brake_eval.bag.writer import SplitBagWriter
    from rosbags.rosbag2 import WriterError

    output = Path(options.output or default_output())
    writer = SplitBagWriter(output, max_duration_ns=int(options.split_duration * 1e9),
                            max_bytes=options.max_file_size,
                            custom_data={"recorder": "moto_brake_eval/recorder"})
    try:
        writer.open()
    except (WriterError, OSError) as exc:
        print(f"recorder: cannot create the bag: {exc}", file=sys.stderr)
        return 2
    namespace = options.namespace or (node.get_namespace() if node.get_namespace() != "/"
                                      else DEFAULT_NAMESPACE)
    selection = TopicSelection(options.topics, options.regex, namespace, options.all)
    recorder = Recorder(node, writer, selection, options.flush_interval)
    executor = executor_type(context=node.context)
    executor.add_node(node)
    node.get_logger().info(f"recording to {output}")
    gc.freeze()  # set-up objects leave the collector's scans: fewer latency spikes
    try:
        while not stop:
            executor.spin_once(timeout_sec=0.1)
        _drain(executor, recorder)
    finally:
        writer.close()
        executor.shutdown()
    print(f"recorder: {recorder.received} message(s) on {len(recorder.subscriptions)} "
          f"topic(s) written to {output}", file=sys.stderr)
    lost = recorder.lost_messages()
    for problem in lost:
        print(f"recorder: the bag lacks what the simulator sent: {problem}", file=sys.stderr)
    return 1 if lost else 0


def _drain(executor, recorder, quiet: float = 0.2, limit: float = 5.0) -> None:
    """Take what is already queued: until ``quiet`` s pass without a message and the bag
    holds what a finished run's final status says was sent (messages of other topics can
    still be on their way when the status is in: each topic is a reader of its own), at
    most ``limit`` s (then the loss is for good and the recorder says so)."""
    deadline = time.monotonic() + limit
    last_count, last_change = recorder.received, time.monotonic()
    while time.monotonic() < deadline:
        if time.monotonic() - last_change >= quiet and not recorder.lost_messages():
            break
        executor.spin_once(timeout_sec=0.02)
        if recorder.received != last_count:
            last_count, last_change = recorder.received, time.monotonic()


if __name__ == "__main__":
    sys.exit(main())
