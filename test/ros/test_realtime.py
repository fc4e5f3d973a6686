"""Realtime mode: a wall-clock loop at 1 kHz brings the emergency stop home without lock."""
import time

from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from graph_run import Collector, spin_until
from moto_brake_eval.nodes.graph import compose


def test_realtime_emergency_stop_without_wheel_lock(rclpy_context):
    nodes = compose(rclpy_context, "emergency_dry_asphalt", "fs_sosm", mode="realtime",
                    simulator_overrides=[Parameter("autostart", value=False)])
    sim = nodes[0]
    probe = Node("realtime_probe", context=rclpy_context)
    collector = Collector(probe, intra=sim.intra)
    executor = EventsExecutor(context=rclpy_context)
    for n in (*nodes, probe):
        executor.add_node(n)
    try:
        spin_until(executor, lambda: collector.matched() and sim.graph_ready(), 20, "matching",
                   nodes=nodes)
        sim.start()
        wall0 = time.monotonic()
        spin_until(executor, collector.finished, 60, "the stop", nodes=nodes)
        wall = time.monotonic() - wall0
    finally:
        executor.shutdown(timeout_sec=1.0)
        for n in (*nodes, probe):
            n.destroy_node()
    status = collector.status[-1]
    assert status.state == status.STATE_FINISHED, status.message
    # it ran on the wall clock: the simulated stop took about as long in real time
    assert 0.8 * status.sim_time < wall < 1.5 * status.sim_time + 0.5
    cutout = sim.scenario.cutout_speed
    braking = [m for m in collector.truth if m.speed > cutout]
    assert len(braking) > 1000
    assert not any(m.front_locked or m.rear_locked for m in braking)
    # the controllers kept up: timing figures are measured and published
    assert status.latency_p50 > 0 and status.tick_jitter_p50 >= 0
