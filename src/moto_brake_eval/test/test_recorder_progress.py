"""The recorder's progress report (ObserverProgress) goes no further than the simulator's
per-sample topics have come in, whatever sample the status it took names: DDS does not
order across topics, and a simulator that left on the status alone took the samples still
on their way with it (a launched run lost the last 269 wheel_speeds under load)."""
from rclpy.experimental import EventsExecutor
from rclpy.node import Node

from moto_brake_eval.bag.writer import SplitBagWriter
from moto_brake_eval.nodes.recorder import Recorder, TopicSelection
from moto_brake_msgs.msg import (ObserverProgress, SimulatorStatus, VehicleSpeed, VehicleState,
                                 WheelSpeeds)
from moto_brake_ros.qos import control_qos, progress_qos, status_qos
from moto_brake_ros.testing import spin_until

NS = "/progress_test"
SENSORS = (("wheel_speeds", WheelSpeeds, 0), ("vehicle_speed", VehicleSpeed, 0),
           ("vehicle_state", VehicleState, 1))


def test_the_report_waits_for_the_per_sample_topics_not_only_the_status(rclpy_context,
                                                                        tmp_path):
    executor = EventsExecutor(context=rclpy_context)
    # a namespace of its own: the session's later tests record /moto
    recorder_node = Node("recorder", namespace=NS, context=rclpy_context)
    sim = Node("simulator", namespace=NS, context=rclpy_context)
    for node in (recorder_node, sim):
        executor.add_node(node)
    writer = SplitBagWriter(tmp_path / "bag")
    writer.open()
    try:
        pubs = {name: sim.create_publisher(cls, name, control_qos())
                for name, cls, _ in SENSORS}
        status_pub = sim.create_publisher(SimulatorStatus, "status", status_qos())
        reports: list[int] = []
        sim.create_subscription(ObserverProgress, "observer_progress",
                                lambda m: reports.append(m.sample), progress_qos())
        recorder = Recorder(recorder_node, writer, TopicSelection(namespace=NS), 0.0)
        topics = [f"{NS}/{name}" for name, _, _ in SENSORS] + [f"{NS}/status"]
        spin_until(executor, lambda: all(t in recorder.subscriptions for t in topics) and
                   all(p.get_subscription_count() for p in [*pubs.values(), status_pub]),
                   30, "the recorder's subscriptions")

        def publish(first: int, last: int) -> None:
            """Samples first .. last - 1 (vehicle_state: up to last, the state after it)."""
            for name, cls, extra in SENSORS:
                for k in range(first + (extra if first else 0), last + extra):
                    pubs[name].publish(cls(sample=k))

        def taken(n: int) -> bool:
            return all(recorder.counts[f"{NS}/{name}"] >= n + extra
                       for name, _, extra in SENSORS)

        publish(0, 50)
        status_pub.publish(SimulatorStatus(sample=100, state=SimulatorStatus.STATE_FINISHED))
        spin_until(executor, lambda: taken(50) and 50 in reports, 30, "the report of 50")
        assert max(reports) == 50           # the status said 100; the topics hold 50
        publish(50, 100)                    # the rest comes in after the status
        spin_until(executor, lambda: taken(100) and 100 in reports, 30,
                   "the report of 100 from the timer")
        assert reports == sorted(reports) and max(reports) == 100
    finally:
        executor.shutdown(timeout_sec=1.0)
        for node in (recorder_node, sim):
            node.destroy_node()
        writer.close()
