"""A person's set-point (``ros2 topic pub -r 20``, no sample span) during a run.

Another process publishes it at 20 Hz while the simulator and both controllers run as
processes: the run finishes, the set-point took effect (the controller states carry it),
and no message reset the controller (its samples only go forward).
"""
from pathlib import Path

import pytest
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger

from moto_brake_eval.launch import controller_parameters, ros_arguments
from moto_brake_msgs.msg import SimulatorStatus, SlipControllerState
from moto_brake_ros.qos import controller_output_qos, observer_qos, status_qos
from moto_brake_ros.testing import spin_until

USER_SLIP = 0.123  # none of reference_steps' set-points (0.05, 0.10)
PUBLISHER = Path(__file__).with_name("setpoint_publisher.py")
DONE = (SimulatorStatus.STATE_FINISHED, SimulatorStatus.STATE_FAILED)


@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
def test_a_setpoint_published_at_20_hz_during_a_run_takes_effect(rclpy_context, processes,
                                                                   mode):
    for wheel in ("front", "rear"):
        processes.start_node(f"controller_{wheel}", "moto_brake_control", "slip_controller",
                             ros_arguments("/moto", f"slip_controller_{wheel}", {
                                 **controller_parameters(wheel, "fs_sosm"),
                                 "use_sim_time": mode == "lockstep"}))
    processes.start_node("simulator", "moto_brake_sim", "simulator", ros_arguments(
        "/moto", "simulator", {"scenario": "reference_steps", "mode": mode,
                               "autostart": False, "extra_subscribers": 1}))
    publisher = processes.start_python("setpoint_publisher", PUBLISHER,
                                       ["/moto/slip_setpoint/front", "0", str(USER_SLIP), "20"])
    node = Node("setpoint_probe", context=rclpy_context)
    executor = EventsExecutor(context=rclpy_context)
    executor.add_node(node)
    states, status = [], []
    depth = controller_output_qos()
    sub = node.create_subscription(SlipControllerState, "/moto/controller_state/front",
                                   states.append, depth)
    node.create_subscription(SimulatorStatus, "/moto/status", status.append, status_qos())
    # observers of what the simulator waits for (extra_subscribers)
    from moto_brake_msgs.msg import VehicleState
    from rosgraph_msgs.msg import Clock

    node.create_subscription(VehicleState, "/moto/vehicle_state", lambda m: None,
                             observer_qos())
    node.create_subscription(Clock, "/clock", lambda m: None, 10)
    try:
        spin_until(executor, lambda: sub.get_publisher_count() > 0 and node.count_publishers(
            "/moto/slip_setpoint/front") >= 2, 30, "the controller and both set-point senders")
        # the person's publisher reaches the controller before the run: a realtime run is
        # over in 1.2 s of wall time, whatever discovery takes on a loaded machine
        spin_until(executor, lambda: "setpoint_publisher: matched" in publisher.log(), 30,
                   "the set-point publisher matched with the controller")
        client = node.create_client(Trigger, "/moto/simulator/start")
        spin_until(executor, client.service_is_ready, 30, "the ~/start service")
        from moto_brake_ros.services import call_idempotent

        answer = call_idempotent(executor, client, Trigger.Request(), 30)
        assert answer.success, answer.message
        spin_until(executor, lambda: bool(status) and status[-1].state in DONE, 120,
                   "the run to finish")
        assert status[-1].state == SimulatorStatus.STATE_FINISHED, status[-1].message
        spin_until(executor, lambda: bool(states) and states[-1].sample >= status[-1].sample - 1,
                   10, "the last controller states")
    finally:
        executor.shutdown(timeout_sec=1.0)
    codes = processes.stop_all()
    samples = [s.sample for s in states]
    assert samples == sorted(samples), "a set-point sent the controller back to sample 0"
    taken = [s for s in states if s.slip_setpoint == USER_SLIP]
    assert taken, sorted({s.slip_setpoint for s in states})
    log = processes.processes[0].log()
    assert "new run" not in log, log[-2000:]
    assert codes["setpoint_publisher"] == 0
