"""The harness against the project's own slip controllers: a lockstep run it drives gives
the offline loop's figures, whether the controllers run in this process or as processes."""
import pytest

from moto_brake_testing import HarnessError, executable


def _controllers_in_process(context):
    from rclpy.parameter import Parameter

    from moto_brake_control.nodes.slip_controller import create_node
    from moto_brake_eval.launch import controller_parameters

    return [create_node(wheel, context=context, parameter_overrides=[
        Parameter(k, value=v) for k, v in controller_parameters(wheel, "fs_sosm").items()])
        for wheel in ("front", "rear")]


def test_a_run_against_in_process_controllers_gives_the_offline_figures(brake_harness):
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.metrics import evaluate

    result = brake_harness.run("reference_steps", [_controllers_in_process])
    offline = evaluate(run_offline("reference_steps", "fs_sosm"))
    for key in ("rmse_front", "rmse_rear", "controlled_time_front_s", "lock_time_front_s"):
        assert result.metrics[key] == offline[key], key
    assert len(result.commands["front"]) == len(result.record.k)


def test_an_in_process_simulator_against_controller_processes(brake_harness):
    """Controllers as launched (their watchdog takes the pacing from the simulator's
    status): the record is the offline run's, row for row."""
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.launch import controller_parameters, ros_arguments
    from moto_brake_eval.metrics import evaluate

    controllers = [executable("moto_brake_control", "slip_controller", *ros_arguments(
        "/moto", f"slip_controller_{w}", controller_parameters(w, "fs_sosm")))
        for w in ("front", "rear")]
    result = brake_harness.run("reference_steps", controllers, simulator="in_process")
    offline = run_offline("reference_steps", "fs_sosm")
    assert list(result.record.k) == list(offline.k)
    for name in ("v", "slip_f", "slip_r", "torque_cmd_f", "torque_cmd_r", "mode_f", "mode_r"):
        assert list(getattr(result.record, name)) == list(getattr(offline, name)), name
    figures = evaluate(offline)
    assert result.metrics["rmse_front"] == figures["rmse_front"]
    assert result.metrics["rmse_rear"] == figures["rmse_rear"]


def _controllers_that_lose_the_first_sample_0(context, lost):
    """The in-process controllers, each losing the first sending of sample 0 as a match DDS
    completed on one side only loses it: the front its wheel speeds (its reader matched
    the simulator's writer late), the rear its answer (the simulator's reader matched
    late). ``lost`` gets what was dropped."""
    front, rear = _controllers_in_process(context)
    take = front.sync.wheel

    def wheel(sample, *values):
        if sample == 0 and "front input" not in lost:
            lost.append("front input")
            return None
        return take(sample, *values)

    send = rear.cmd_pub.publish_values

    def command(values):
        if values[3] == 0 and "rear answer" not in lost:  # COMMAND_FIELDS: sample
            lost.append("rear answer")
            return
        send(values)

    front.sync.wheel, rear.cmd_pub.publish_values = wheel, command
    return [front, rear]


def test_the_start_handshake_makes_up_for_a_lost_sample_0_in_either_direction(
        brake_harness):
    """Sample 0 goes out again until both controllers have answered it (the rear answers
    the repeat with its stored command), and the model waits: the record is still the
    offline run's, row for row."""
    from moto_brake_eval.closed_loop import run_offline

    lost: list = []
    result = brake_harness.run(
        "reference_steps", [lambda context: _controllers_that_lose_the_first_sample_0(
            context, lost)], simulator="in_process")
    assert sorted(lost) == ["front input", "rear answer"]
    offline = run_offline("reference_steps", "fs_sosm")
    assert list(result.record.k) == list(offline.k)
    for name in ("v", "slip_f", "slip_r", "torque_cmd_f", "torque_cmd_r", "mode_f", "mode_r"):
        assert list(getattr(result.record, name)) == list(getattr(offline, name)), name


def test_a_controller_that_dies_is_named_with_its_output(brake_harness):
    dead = executable("moto_brake_control", "slip_controller", "--ros-args",
                      "-p", "wheel:=front", "-p", "wheel_radius:=-1.0")
    with pytest.raises(HarnessError, match=r"(?s)controller_0 exited with status 2 "
                                           r".*wheel_radius = -1.0 must be > 0"):
        brake_harness.run("reference_steps", [dead], wheels=("front",))


def test_each_test_has_its_own_domain(ros_domain):
    import os

    assert os.environ["ROS_DOMAIN_ID"] == str(ros_domain) and 1 <= ros_domain <= 99


def test_the_plugin_is_registered_for_pytest_to_load():
    """``pytest11`` entry point: any pytest run in the environment loads it (and ``-p
    moto_brake_testing`` names the same module)."""
    from importlib.metadata import entry_points

    import moto_brake_testing

    (point,) = [e for e in entry_points(group="pytest11") if e.name == "moto_brake_testing"]
    assert point.load() is moto_brake_testing
    assert callable(moto_brake_testing.brake_harness) and callable(moto_brake_testing.ros_domain)
