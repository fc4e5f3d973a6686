"""A requested start that cannot happen says what it waits for."""
from rclpy.parameter import Parameter

from moto_brake_sim.nodes.simulator import create_node


def test_the_simulator_names_what_its_start_waits_for(rclpy_context):
    sim = create_node(context=rclpy_context, parameter_overrides=[
        Parameter("scenario", value="emergency_dry_asphalt"),
        Parameter("autostart", value=False)])
    try:
        # nobody subscribed: the controllers' inputs first
        assert "wheel_speeds" in sim.waiting_for()
        assert not sim.graph_ready()
    finally:
        sim.destroy_node()


def test_an_estimated_speed_scenario_waits_for_the_controllers_imu(rclpy_context):
    from rclpy.node import Node

    from moto_brake_msgs.msg import VehicleSpeed, WheelSpeeds
    from moto_brake_ros.qos import control_qos
    from moto_brake_ros.testing import wait_for_subscribers
    from rclpy.experimental import EventsExecutor

    sim = create_node(context=rclpy_context, parameter_overrides=[
        Parameter("scenario", value="emergency_dry_asphalt"), Parameter("controllers",
                                                                        value=["front"]),
        Parameter("autostart", value=False)])
    probe = Node("waiting_probe", context=rclpy_context)
    executor = EventsExecutor(context=rclpy_context)
    for n in (sim, probe):
        executor.add_node(n)
    try:
        # a controller without an estimator: it reads wheel speeds and vehicle speed only
        probe.create_subscription(WheelSpeeds, "/moto/wheel_speeds", lambda m: None,
                                  control_qos())
        probe.create_subscription(VehicleSpeed, "/moto/vehicle_speed", lambda m: None,
                                  control_qos())
        wait_for_subscribers(executor, sim.speed_pub, 1)
        wait_for_subscribers(executor, sim.wheel_pub, 1)
        assert "imu" in sim.waiting_for() and "speed_source estimated" in sim.waiting_for()
    finally:
        executor.shutdown(timeout_sec=1.0)
        probe.destroy_node()
        sim.destroy_node()

