"""The simulator's run state machine, without ROS (moto_brake_sim.run_state)."""
import pytest

from moto_brake_msgs.msg import SimulatorStatus
from moto_brake_sim.run_state import (EXIT_GRACE, FAILED, FINISHED, RUNNING, WAITING,
                                      WAIT_NOTE_PERIOD, GraphCounts, GraphNeeds, RunState)


def test_states_are_the_status_message_codes():
    assert (WAITING, RUNNING, FINISHED, FAILED) == (
        SimulatorStatus.STATE_WAITING, SimulatorStatus.STATE_RUNNING,
        SimulatorStatus.STATE_FINISHED, SimulatorStatus.STATE_FAILED)


def test_autostart_starts_once_the_graph_is_ready():
    run = RunState(autostart=True, exit_on_finish=False)
    assert run.state == WAITING and run.wants_start
    assert not run.look("a brake_torque/rear publisher", 1.0).start
    assert run.look("", 1.1).start
    run.begin()
    assert run.running and run.name == "running" and not run.wants_start
    assert not run.look("", 1.2).start  # a running run is not started again


def test_without_autostart_the_run_waits_for_the_start_request():
    run = RunState(autostart=False, exit_on_finish=False)
    assert not run.wants_start and not run.look("", 1.0).start
    assert run.request_start() == (True, "starting as soon as the expected controllers "
                                         "are matched")
    assert run.look("", 1.1).start


def test_start_is_idempotent_while_running_and_refused_once_ended():
    run = RunState(autostart=False, exit_on_finish=False)
    run.request_start()
    run.begin()
    assert run.request_start() == (True, "the run is already running")
    assert run.running
    run.end(False, "stopped: v < 1 m/s")
    assert run.state == FINISHED and run.message == "stopped: v < 1 m/s"
    assert run.request_start() == (False, "cannot start: the run is finished")
    with pytest.raises(RuntimeError, match="cannot start: the run is finished"):
        run.begin()


def test_reset_makes_a_new_waiting_run():
    run = RunState(autostart=False, exit_on_finish=False)
    run.request_start()
    run.begin()
    run.end(True, "model failed")
    assert run.state == FAILED
    assert run.reset() == (True, "reset: waiting for ~/start or autostart")
    assert run.state == WAITING and run.message == "" and not run.wants_start
    assert run.request_start().success and run.look("", 2.0).start


def test_a_waiting_start_says_what_for_every_note_period():
    """No note at the first look (a start usually needs a moment of discovery), then one
    every WAIT_NOTE_PERIOD seconds naming what is missing."""
    run = RunState(autostart=True, exit_on_finish=False)
    missing = "2 subscriber(s) of wheel_speeds (the expected controllers)"
    notes = [(t, run.look(missing, t).note) for t in (10.0, 12.0, 14.9, 15.0, 16.0, 20.5)]
    assert [t for t, note in notes if note] == [15.0, 20.5]
    assert notes[3][1] == f"start requested, waiting for {missing}"
    assert not run.look(missing, 30.0).start and run.state == WAITING
    assert WAIT_NOTE_PERIOD == 5.0


def test_the_first_note_after_a_reset_comes_one_period_after_its_first_look():
    run = RunState(autostart=True, exit_on_finish=False)
    run.look("x", 10.0)
    run.reset()
    assert run.look("x", 15.0).note == ""  # the reset's first look: no note yet
    assert run.look("x", 20.0).note == "start requested, waiting for x"


def test_no_exit_without_exit_on_finish_nor_before_the_end():
    run = RunState(autostart=True, exit_on_finish=False)
    run.begin()
    run.end(False, "t_max")
    assert run.ending(final_sample=100, now=0.0) is None
    running = RunState(autostart=True, exit_on_finish=True)
    running.begin()
    assert running.ending(final_sample=100, now=0.0) is None


@pytest.mark.parametrize("failed, code", [(False, 0), (True, 1)])
def test_exit_on_finish_waits_for_the_observers_and_the_grace(failed, code):
    run = RunState(autostart=True, exit_on_finish=True)
    run.begin()
    run.end(failed, "why")
    ending = run.ending(final_sample=1234, now=100.0)
    assert ending is not None and ending.final_sample == 1234 and ending.code == code
    assert not ending.may_leave(caught_up=True, now=100.0 + EXIT_GRACE / 2)
    assert not ending.may_leave(caught_up=False, now=100.0 + 60.0)  # a recorder still behind
    assert ending.may_leave(caught_up=True, now=100.0 + EXIT_GRACE)
    assert EXIT_GRACE == 0.5


def counts(**kw):
    base = dict(wheel_speeds=2, vehicle_speed=2, imu=2, observers=(1, 1, 1), commands=(1, 1),
                setpoints=(1, 1))
    return GraphCounts(**{**base, **kw})


def test_a_matched_graph_lacks_nothing():
    assert GraphNeeds((True, True), extra_subscribers=1).missing(counts()) == ""


def test_the_graph_names_what_it_lacks_controllers_inputs_first():
    needs = GraphNeeds((True, True), extra_subscribers=1)
    lacking = counts(wheel_speeds=1, commands=(0, 0))
    assert needs.missing(lacking) == "2 subscriber(s) of wheel_speeds (the expected controllers)"
    assert needs.missing(counts(observers=(1, 0, 1))) == "1 observer(s) (extra_subscribers)"
    assert needs.missing(counts(commands=(1, 0))) == "a brake_torque/rear publisher"
    assert needs.missing(counts(setpoints=(0, 1))) == "a slip_setpoint/front subscriber"
    # a recorder's reader in the graph, matched on its side but not yet on the simulator's
    assert needs.missing(counts(unmatched=(("/moto/wheel_speeds", 1), ("/moto/imu", 0)))) == \
        "1 reader(s) of /moto/wheel_speeds the graph shows to be matched"


def test_the_imu_is_waited_for_only_when_the_controllers_estimate_the_speed():
    assert GraphNeeds((True, True)).missing(counts(imu=0)) == ""
    needs = GraphNeeds((True, True), imu_reason="speed_source estimated")
    assert needs.missing(counts(imu=1)) == "2 subscriber(s) of imu (speed_source estimated)"


def test_an_open_loop_run_or_foreign_setpoints_wait_for_no_controller():
    nothing = counts(wheel_speeds=0, vehicle_speed=0, imu=0, commands=(0, 0), setpoints=(0, 0))
    assert GraphNeeds((False, False), imu_reason="estimated").missing(nothing) == ""
    assert GraphNeeds((True, False), setpoints=False).missing(
        counts(wheel_speeds=1, vehicle_speed=1, commands=(1, 0), setpoints=(0, 0))) == ""
