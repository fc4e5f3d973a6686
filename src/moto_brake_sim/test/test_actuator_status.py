"""The simulator's status as its actuator falls back (realtime): the controllers hold their
torque integrators on it (moto_brake_control.watchdog.ReleasedActuator)."""
from types import SimpleNamespace

from rclpy.parameter import Parameter

from moto_brake_msgs.msg import SimulatorStatus
from moto_brake_sim.nodes.simulator import create_node


def test_a_realtime_status_goes_out_as_an_actuator_falls_back(rclpy_context):
    """Realtime, a front controller that never answers: the actuator releases once no
    answer is newer than command_timeout (20 samples), and a status saying so goes out at
    that sample, not at the next 10 Hz one; none while nothing changes."""
    sim = create_node(context=rclpy_context, parameter_overrides=[
        Parameter("scenario", value="emergency_dry_asphalt"),
        Parameter("mode", value="realtime"), Parameter("controllers", value=["front"]),
        Parameter("autostart", value=False)])
    try:
        sent = []
        sim.status_pub = SimpleNamespace(publish=sent.append)
        for _ in range(60):
            assert sim._advance()
        assert [(s.sample, s.fallback) for s in sent] == [(21, SimulatorStatus.FALLBACK_FRONT)]
    finally:
        sim.destroy_node()
