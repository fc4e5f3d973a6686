"""Lockstep in one process with the estimators (``abs``, ``speed_source: estimated``)
reproduces the offline loop: every column, every sample, the same floats."""
import numpy as np
import pytest
import yaml

from graph_run import run_composed
from moto_brake_eval.closed_loop import COLUMNS, run_offline
from moto_brake_eval.estimation_metrics import estimation_figures
from moto_brake_sim.params import load_vehicle
from moto_brake_sim.scenario import scenario_path


def short_scenario(tmp_path, name: str, t_max: float):
    data = yaml.safe_load(scenario_path(name).read_text())
    data.update(name=f"{name}_short", t_max=t_max)
    path = tmp_path / f"{name}_short.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def _lockstep_equals_offline(rclpy_context, scenario: str, controller: str, samples: int):
    sim, collector, _ = run_composed(rclpy_context, scenario, controller)
    status = collector.status[-1]
    assert status.state == status.STATE_FINISHED, status.message
    assert status.missed_front == 0 and status.missed_rear == 0
    ros = collector.record(sim.dt, scenario=sim.scenario.name, controller=controller,
                           cutout_speed=sim.scenario.cutout_speed)
    offline = run_offline(scenario, controller)
    assert ros.speed_source == offline.speed_source
    assert len(ros) == len(offline) == samples
    for column in COLUMNS:
        np.testing.assert_array_equal(np.asarray(getattr(ros, column), dtype=float),
                                      np.asarray(getattr(offline, column), dtype=float),
                                      err_msg=column)
    return ros


def test_lockstep_measured_speed_with_estimators_equals_offline(rclpy_context, tmp_path):
    """``abs`` on paper_steps: measured speed, the friction estimator and the policy still
    run (IMU and vehicle speed both awaited)."""
    ros = _lockstep_equals_offline(rclpy_context, short_scenario(tmp_path, "paper_steps", 0.3),
                                   "abs", 300)
    assert ros.speed_source == "measured" and np.isfinite(ros.v_hat).all()


def test_lockstep_estimated_speed_without_estimation_block_equals_offline(rclpy_context,
                                                                          tmp_path):
    """fs_sosm on an estimated scenario: the speed estimator on its defaults."""
    ros = _lockstep_equals_offline(
        rclpy_context, short_scenario(tmp_path, "emergency_dry_asphalt", 0.3), "fs_sosm", 300)
    assert ros.speed_source == "estimated" and np.isfinite(ros.v_hat).all()


def test_lockstep_abs_estimated_equals_offline(rclpy_context, tmp_path):
    scenario = short_scenario(tmp_path, "emergency_wet_asphalt", 0.6)
    ros = _lockstep_equals_offline(rclpy_context, scenario, "abs", 600)
    assert ros.speed_source == "estimated"
    # the estimators ran: a speed estimate, a fitted curve, the policy past its search
    assert np.isfinite(ros.v_hat).all() and np.isfinite(ros.target_f).any()
    assert (ros.policy_f == 1).any() and (ros.policy_r == 1).any()
    fig = estimation_figures(ros, load_vehicle().wheelbase)
    assert 0.0 < fig["speed_error_rms"] < 0.02
    assert fig["jump_delay_front_s"] is None   # one road: no jump to detect


@pytest.mark.parametrize("name, source", [("emergency_wet_asphalt", "estimated"),
                                          ("paper_steps", "measured")])
def test_launched_abs_run_bag_carries_the_estimation(tmp_path, name, source):
    """Separate processes + recorder: the bag holds the IMU, and its evaluation gives the
    offline run's figures, the speed-estimate error included (measured speed: the
    simulator is told to wait for the controllers' IMU subscriptions too)."""
    from moto_brake_eval.bag.reader import bag_info, read_messages
    from moto_brake_eval.evaluation import evaluate_bags
    from moto_brake_eval.launch import launch
    from moto_brake_eval.metrics import evaluate

    scenario = short_scenario(tmp_path, name, 0.4)
    bag = tmp_path / "bag"
    result = launch(scenario, "abs", "lockstep", record=bag, timeout=300.0,
                    log_dir=tmp_path, progress=None)
    assert result.exit_code == 0, result.report()
    assert "/moto/imu" in {t.name for t in bag_info(bag).topics}
    stamps = [(m.message.header.stamp.sec, m.message.header.stamp.nanosec)
              for m in read_messages(bag, ["/moto/imu"])]
    # one IMU sample per control period; sample 0 more than once only where the start
    # handshake sent it again (docs/ros-interface.md, "The start of a lockstep run")
    assert len(set(stamps)) == 400 and len(stamps) - 400 == stamps.count((0, 0)) - 1
    runs, _ = evaluate_bags([bag])
    fig = runs[0].figures
    offline = run_offline(scenario, "abs")
    want = evaluate(offline)
    want.update(estimation_figures(offline, load_vehicle().wheelbase))
    for key in ("rmse_front", "rmse_rear", "stop_distance_m", "lock_time_front_s",
                "speed_error_rms", "speed_error_max_mps", "jump_delay_front_s"):
        assert fig[key] == want[key], key
    assert runs[0].record.speed_source == source
    # named as the run was started (the abs config), not by its law (fs_sosm)
    assert runs[0].record.controller == offline.controller == "abs"
    # replay-check runs the estimators again on the recorded IMU and wheel speeds
    from moto_brake_eval.replay_bag import check_bag
    results, _ = check_bag(bag)
    for wheel, (divergence, matched) in results.items():
        assert divergence is None and matched == 400, (wheel, str(divergence))


def test_an_estimating_node_without_its_vehicle_model_is_refused(rclpy_context):
    from rclpy.parameter import Parameter

    from moto_brake_control.nodes.slip_controller import create_node
    from moto_brake_ros.runner import StartupError

    with pytest.raises(StartupError) as refused:
        create_node("front", context=rclpy_context, parameter_overrides=[
            Parameter("config", value="abs"), Parameter("wheel_radius", value=0.3),
            Parameter("speed_source", value="estimated"),
            Parameter("vehicle.mass", value=270.0)])
    text = str(refused.value)
    assert "vehicle.h" in text and "vehicle.mass" not in text and "> 0" in text
    with pytest.raises(StartupError, match="speed_source = 'gps'"):
        create_node("front", context=rclpy_context, parameter_overrides=[
            Parameter("config", value="fs_sosm"), Parameter("wheel_radius", value=0.3),
            Parameter("speed_source", value="gps")])
