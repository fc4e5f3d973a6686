"""The three executables as separate processes, lockstep: same floats as the offline loop."""
import contextlib

import numpy as np
import pytest
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger

from graph_run import Collector, spin_until
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.launch import controller_parameters, estimator_parameters, ros_arguments
from moto_brake_eval.metrics import evaluate
from moto_brake_ros.services import call_idempotent


def start_graph(processes, controller, simulator_params=None, controller_params=None):
    simulator = {"scenario": "paper_steps", "autostart": False, **(simulator_params or {})}
    # the scenario's speed source and the estimators' vehicle model, as launch gives them
    estimators = estimator_parameters(simulator["scenario"])
    for wheel in ("front", "rear"):
        processes.start_node(f"controller_{wheel}", "moto_brake_control", "slip_controller",
                             ros_arguments("/moto", f"slip_controller_{wheel}", {
                                 **controller_parameters(wheel, controller), **estimators,
                                 "use_sim_time": True, **(controller_params or {})}))
    return processes.start_node("simulator", "moto_brake_sim", "simulator",
                                ros_arguments("/moto", "simulator", simulator))


@contextlib.contextmanager
def probed_run(rclpy_context, processes, controller, simulator_params=None,
               controller_params=None, ready=None):
    """The graph as processes with our probe matched, started: (executor, node, collector).
    ``ready(node)``: a further condition (with what it is) the start waits for."""
    start_graph(processes, controller, {"extra_subscribers": 1, **(simulator_params or {})},
                controller_params)
    node = Node("processes_probe", context=rclpy_context)
    executor = EventsExecutor(context=rclpy_context)
    executor.add_node(node)
    collector = Collector(node)
    try:
        spin_until(executor, collector.matched, 30, "the graph's publishers")
        if ready is not None:
            condition, what = ready(node)
            spin_until(executor, condition, 30, what)
        request_start(executor, node)
        yield executor, node, collector
    finally:
        executor.shutdown(timeout_sec=1.0)


def request_start(executor, node):
    client = node.create_client(Trigger, "/moto/simulator/start")
    spin_until(executor, client.service_is_ready, 30, "the ~/start service")
    answer = call_idempotent(executor, client, Trigger.Request(), 30)
    assert answer.success, answer.message


# The probe starts the run once it has the controllers' latched configurations; its state
# readers may still be unmatched on the controllers' side then (DDS matches the two
# directions independently). The states are TRANSIENT_LOCAL
# (moto_brake_ros.qos.controller_output_qos), so such a writer sends the first samples
# when the match completes: the probe has every sample, and a failure names the samples it
# missed after asserting the run had none.
@pytest.mark.parametrize("controller", ["sosm", "fs_sosm"])
def test_separate_processes_reproduce_offline(rclpy_context, processes, controller):
    with probed_run(rclpy_context, processes, controller) as (executor, _node, collector):
        spin_until(executor, collector.finished, 300, "the run to finish")
        status = collector.status[-1]
        assert status.state == status.STATE_FINISHED, status.message
        spin_until(executor, collector.complete, 10, "the last samples")
    assert status.missed_front == 0 and status.missed_rear == 0
    offline = run_offline("paper_steps", controller)
    ros = collector.record(offline.dt, scenario="paper_steps", controller=controller,
                           cutout_speed=offline.cutout_speed)
    assert len(ros) == len(offline), \
        f"probe missed samples {sorted(set(range(len(offline))) - set(ros.k.tolist()))[:20]} " \
        f"(first samples: truth {[m.sample for m in collector.truth[:2]]}, front " \
        f"{[m.sample for m in collector.front[:2]]}, rear {[m.sample for m in collector.rear[:2]]})"
    for column in ("torque_cmd_f", "torque_cmd_r", "s_f", "s_r", "x", "v"):
        np.testing.assert_array_equal(getattr(ros, column), getattr(offline, column),
                                      err_msg=column)
    a, b = evaluate(ros), evaluate(offline)
    assert (a["rmse_front"], a["rmse_rear"], a["stop_distance_m"]) == \
        (b["rmse_front"], b["rmse_rear"], b["stop_distance_m"])
