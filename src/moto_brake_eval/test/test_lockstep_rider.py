"""A scenario with a rider's demand (``rider:`` profiles) through the ROS graph: the
simulator publishes the demand (``rider_profile/<wheel>``), the controllers pair it with
their samples, and a lockstep run gives the offline loop's torques float for float, in one
process and as separate processes over DDS, recorded."""
import numpy as np
import yaml

from graph_run import run_composed
from moto_brake_eval.bag.reader import read_messages
from moto_brake_eval.closed_loop import COLUMNS, run_offline
from moto_brake_eval.evaluation import record_from_bag
from moto_brake_eval.launch import launch
from moto_brake_eval.replay_bag import check_bag
from moto_brake_sim.scenario import load_scenario, scenario_path

# front: nothing at sample 0, then a squeeze, a grab (slip control takes the torque below
# it) and a release to a light demand; rear: a light demand, then a firmer one
RIDER = {"front": {"type": "piecewise", "times": [0.0, 0.001, 0.08, 0.2],
                   "values": [0.0, 300.0, 2500.0, 250.0]},
         "rear": {"type": "piecewise", "times": [0.0, 0.15], "values": [100.0, 400.0]}}


def rider_scenario(tmp_path, t_max: float = 0.3) -> str:
    data = yaml.safe_load(scenario_path("emergency_dry_asphalt").read_text())
    data.update(name="emergency_rider_short", t_max=t_max, rider=RIDER)
    path = tmp_path / "emergency_rider_short.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def _demand(scenario: str, t):
    scen = load_scenario(scenario)
    return (np.array([scen.rider_f(x) for x in t]), np.array([scen.rider_r(x) for x in t]))


def test_the_offline_run_is_shaped_by_the_rider(tmp_path):
    """What the graph tests below reproduce is the rider's run, not the full-grab one."""
    scenario = rider_scenario(tmp_path)
    offline = run_offline(scenario, "fs_sosm")
    demand_f, demand_r = _demand(scenario, offline.t)
    for torque, demand in ((offline.torque_cmd_f, demand_f), (offline.torque_cmd_r, demand_r)):
        assert (np.asarray(torque) <= demand).all()           # the ABS only reduces it
    # without ABS action the demand passes through (the light rear demand, the squeeze)
    assert (np.asarray(offline.torque_cmd_r)[100:150] == 100.0).all()
    free = run_offline(load_scenario(scenario).replace(rider_f=None, rider_r=None), "fs_sosm")
    assert not np.array_equal(free.torque_cmd_f, offline.torque_cmd_f)


def test_lockstep_in_one_process_with_a_rider_equals_offline(rclpy_context, tmp_path):
    scenario = rider_scenario(tmp_path)
    sim, collector, _ = run_composed(rclpy_context, scenario, "fs_sosm")
    status = collector.status[-1]
    assert status.state == status.STATE_FINISHED, status.message
    assert status.missed_front == 0 and status.missed_rear == 0
    ros = collector.record(sim.dt, scenario=sim.scenario.name, controller="fs_sosm",
                           cutout_speed=sim.scenario.cutout_speed)
    offline = run_offline(scenario, "fs_sosm")
    assert len(ros) == len(offline) == 300
    for column in COLUMNS:
        np.testing.assert_array_equal(np.asarray(getattr(ros, column), dtype=float),
                                      np.asarray(getattr(offline, column), dtype=float),
                                      err_msg=column)


def test_separate_processes_with_a_rider_equal_offline_and_the_bag_has_the_demand(tmp_path):
    """Simulator, controllers and recorder as processes (``moto-brake launch``): the demand
    crosses DDS on its own topic, the torques are the offline loop's, the bag holds the
    spans the simulator sent."""
    scenario = rider_scenario(tmp_path)
    bag = tmp_path / "rider_bag"
    result = launch(scenario, "fs_sosm", record=bag, progress=None, log_dir=tmp_path / "logs")
    assert result.exit_code == 0, result.report()
    ros, partial = record_from_bag(bag)
    assert partial == ()
    offline = run_offline(scenario, "fs_sosm")
    assert len(ros) == len(offline)
    for column in ("torque_cmd_f", "torque_cmd_r", "s_f", "s_r", "v", "x"):
        np.testing.assert_array_equal(np.asarray(getattr(ros, column), dtype=float),
                                      np.asarray(getattr(offline, column), dtype=float),
                                      err_msg=column)
    spans = {"front": [], "rear": []}
    for m in read_messages(bag, ["/moto/rider_profile/front", "/moto/rider_profile/rear"]):
        spans[m.topic.rsplit("/", 1)[1]].append(
            (m.message.sample, m.message.last_sample, m.message.torque))
    assert spans == {"front": [(0, 0, 0.0), (1, 79, 300.0), (80, 199, 2500.0),
                               (200, 300, 250.0)],
                     "rear": [(0, 149, 100.0), (150, 300, 400.0)]}
    # replay-check feeds the recorded demand back: every command is reproduced
    checked, reasons = check_bag(bag)
    assert reasons == ()
    assert {w: r[0] for w, r in checked.items()} == {"front": None, "rear": None}
    assert checked["front"][1] == checked["rear"][1] == len(offline)


def test_realtime_processes_answer_every_sample_within_its_own_demand(tmp_path):
    """Realtime, as processes over DDS: whatever order the topics arrive in, a controller
    answers sample k with the demand of sample k. The front demand drops from 2500 to
    250 N m at sample 200, where slip control holds about 550 N m: an answer paired with
    the previous span's demand would exceed 250 N m there."""
    from moto_brake_msgs.msg import BrakeTorqueCommand

    scenario = rider_scenario(tmp_path)
    bag = tmp_path / "rider_realtime"
    result = launch(scenario, "fs_sosm", mode="realtime", record=bag, progress=None,
                    log_dir=tmp_path / "logs")
    assert result.exit_code == 0, result.report()
    scen = load_scenario(scenario)
    demand = {"front": scen.rider_f, "rear": scen.rider_r}
    checked = {"front": [], "rear": []}
    for m in read_messages(bag, ["/moto/controller_state/front", "/moto/controller_state/rear"]):
        state = m.message
        if state.mode == BrakeTorqueCommand.MODE_FAILSAFE:
            continue   # the fail-safe holds the last torque (a stalled process, a dropout)
        wheel = m.topic.rsplit("/", 1)[1]
        assert state.torque <= demand[wheel](state.sample * scen.dt), (wheel, state.sample)
        checked[wheel].append(state.sample)
    assert max(checked["front"]) >= 250 and max(checked["rear"]) >= 250
    assert any(k >= 200 for k in checked["front"])
