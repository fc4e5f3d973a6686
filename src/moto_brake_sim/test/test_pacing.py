"""The two pacing protocols of the simulator, without ROS."""
import pytest

from moto_brake_sim.pacing import LockstepPacing, RealtimePacing, StartHandshake, unanswered


def test_realtime_ticks_on_schedule_advance_one_period_each():
    pacing = RealtimePacing(dt=0.001)
    pacing.start(10.0)
    assert pacing.tick(10.0005, k=0) is None  # sample 1 is not due yet
    assert pacing.tick(10.0012, k=0) == pytest.approx(0.0002)
    assert pacing.due(2) == pytest.approx(10.002) and pacing.slipped == 0


def test_a_stalled_tick_moves_the_schedule_on_not_the_model():
    """300 ms late: one period advances and the schedule slips by the 300 lost periods, so
    the next sample is due one period after this tick's, not at once."""
    pacing = RealtimePacing(dt=0.001)
    pacing.start(0.0)
    late = pacing.tick(0.3013, k=0)  # sample 1 was due at 0.001
    assert late == pytest.approx(0.3003)
    assert pacing.slipped == 300
    assert pacing.due(1) == pytest.approx(0.301)
    assert pacing.tick(0.3015, k=1) is None  # sample 2 is due at 0.302
    assert pacing.tick(0.3021, k=1) == pytest.approx(0.0001)


def test_the_schedule_must_start_first():
    with pytest.raises(RuntimeError, match="not started"):
        RealtimePacing(dt=0.001).due(1)


def test_lockstep_advances_when_every_expected_controller_answered():
    pacing = LockstepPacing(expected=(True, True), answer_timeout=2.0)
    pacing.published()
    assert not pacing.answer(0)
    assert pacing.answer(1)
    only_front = LockstepPacing(expected=(True, False), answer_timeout=2.0)
    only_front.published()
    assert only_front.answer(0)


def test_lockstep_misses_count_and_fail_after_max_misses_in_a_row():
    pacing = LockstepPacing(expected=(True, True), answer_timeout=0.5, max_misses=2)
    pacing.published()
    pacing.answer(1)
    assert not pacing.timed_out(0.4) and pacing.timed_out(0.5)
    assert pacing.count_misses() == ([0], None)
    pacing.published()
    pacing.answer(1)
    assert pacing.count_misses() == ([0], 0)
    assert pacing.misses == [2, 0] and pacing.misses_in_row == [2, 0]
    pacing.published()
    pacing.answer(0)  # an answer resets the run of misses
    assert pacing.misses_in_row[0] == 0


def test_a_command_older_than_the_timeout_falls_back_to_release():
    """The actuator's watchdog: a stopped controller's last command (825 N m in issue 18)
    is applied for ``timeout`` of plant time, then released until a fresh one comes."""
    from moto_brake_sim.pacing import FALLBACK, CommandTimeout

    actuator = CommandTimeout(dt=0.001, timeout=0.02)
    actuator.command(0, 100)
    applied = [actuator.torque(0, k, 825.0) for k in range(100, 130)]
    assert applied[:21] == [825.0] * 21          # up to 20 ms old: applied
    assert applied[21:] == [FALLBACK] * 9 == [0.0] * 9
    assert actuator.on_fallback[0] and actuator.fallback_periods[0] == 9
    actuator.command(0, 129)                      # the controller is back
    assert actuator.torque(0, 129, 300.0) == 300.0 and not actuator.on_fallback[0]
    # the other wheel is judged on its own commands
    assert actuator.fallback_periods[1] == 0


def test_a_late_answer_within_the_timeout_is_applied():
    from moto_brake_sim.pacing import CommandTimeout

    actuator = CommandTimeout(dt=0.001, timeout=0.02)
    for k in range(1, 200):
        actuator.command(1, k - 3)  # every answer three periods late
        assert actuator.torque(1, k, 50.0) == 50.0
    assert actuator.fallback_periods == [0, 0]


def test_a_command_is_refused_for_its_torque_wheel_or_sample():
    from moto_brake_sim.pacing import command_refusal
    assert command_refusal(0, 800.0, 0, 5, published=5) == ""
    assert command_refusal(1, 0.0, 1, 3, published=5) == ""      # an older sample: taken
    for torque, code, sample in ((float("nan"), 0, 5), (-1.0, 0, 5), (float("inf"), 0, 5),
                                 (800.0, 1, 5), (800.0, 0, 6)):
        assert command_refusal(0, torque, code, sample, published=5) == \
            f"torque {torque!r}, wheel code {code}, sample {sample} (published: 5)"


def test_applied_torques_open_loop_commands_and_the_actuator_fallback():
    from moto_brake_sim.pacing import FALLBACK, CommandTimeout, applied_torques
    # the rear has no controller: the scenario's open-loop torque
    assert applied_torques((True, False), [700.0, 300.0], (0.0, 80.0), None, 10) == (700.0, 80.0)
    actuator = CommandTimeout(dt=0.001, timeout=0.02)
    actuator.command(0, 10)
    actuator.command(1, 40)
    # realtime at sample 41: the front's command answers sample 10, 31 ms old: released
    assert applied_torques((True, True), [700.0, 300.0], (0.0, 0.0), actuator, 41) == \
        (FALLBACK, 300.0)
    assert actuator.on_fallback == [True, False] and actuator.fallback_periods == [1, 0]


def test_realtime_late_commands_count_as_misses():
    pacing = LockstepPacing(expected=(True, False), answer_timeout=2.0)
    pacing.count_late([4, -1], k=5)      # the front answered sample 4 only; no rear expected
    pacing.count_late([5, -1], k=5)
    assert pacing.misses == [1, 0]


def test_the_wheels_a_realtime_tick_still_waits_for():
    assert unanswered((True, True), [4, 5], k=5) == [0]
    assert unanswered((False, True), [-1, 5], k=5) == []   # every expected one answered
    assert unanswered([True, True], [-1, -1], k=0) == [0, 1]


def test_observers_hold_the_run_only_when_too_far_behind():
    from moto_brake_sim.pacing import ObserverPacing

    pacing = ObserverPacing(lead=100, timeout=5.0)
    assert pacing.holds(10_000, 0.0) == (False, [])  # nobody reported: nobody to wait for
    pacing.report("/moto/recorder", 0, 0.0)
    assert pacing.holds(100, 0.0) == (False, [])
    assert pacing.holds(101, 0.0) == (True, [])
    pacing.report("/moto/recorder", 50, 1.0)
    pacing.report("/moto/recorder", 20, 1.5)  # an older report never moves it back
    assert pacing.holds(150, 2.0) == (False, [])
    assert pacing.holds(151, 2.0) == (True, [])
    pacing.report("/moto/probe", 151, 2.0)  # the slowest one counts
    assert pacing.holds(151, 2.0) == (True, [])
    assert pacing.held_samples == 2  # 101 and 151, each counted once however often asked


def test_a_silent_observer_is_dropped_after_its_timeout():
    from moto_brake_sim.pacing import ObserverPacing

    pacing = ObserverPacing(lead=100, timeout=5.0)
    pacing.report("/moto/recorder", 0, 0.0)
    assert pacing.holds(200, 4.0) == (True, [])
    assert pacing.holds(200, 5.5) == (False, ["/moto/recorder"])
    pacing.report("/moto/recorder", 300, 6.0)  # a dropped observer stays dropped
    assert pacing.holds(10_000, 6.0) == (False, [])


def test_no_lead_means_no_waiting():
    from moto_brake_sim.pacing import ObserverPacing

    pacing = ObserverPacing(lead=0, timeout=5.0)
    pacing.report("/moto/recorder", 0, 0.0)
    assert pacing.holds(10**6, 0.0) == (False, [])


def test_the_run_ends_once_every_observer_has_its_last_sample():
    from moto_brake_sim.pacing import ObserverPacing

    pacing = ObserverPacing(lead=100, timeout=5.0)
    assert pacing.caught_up(3605, 0.0) == (True, [])
    pacing.report("/moto/recorder", 3500, 0.0)
    assert pacing.caught_up(3605, 1.0) == (False, [])
    pacing.report("/moto/recorder", 3605, 1.5)
    assert pacing.caught_up(3605, 1.5) == (True, [])
    pacing.report("/moto/stuck", 10, 0.0)
    assert pacing.caught_up(3605, 6.0) == (True, ["/moto/stuck"])


def test_the_start_handshake_sends_sample_0_again_after_a_new_match_or_a_miss():
    opening = StartHandshake(period=0.1)
    opening.sent(5.0, matches=12)
    assert not opening.due(5.5, matches=12) and opening.resends == 0  # sent once
    assert opening.due(5.6, matches=14) and opening.resends == 1  # a match re-made: at once
    assert not opening.due(5.65, matches=14)
    assert opening.due(5.72, matches=14) and opening.resends == 2  # then every period
    again = StartHandshake(period=0.1)
    again.sent(5.0, matches=12)
    again.again(7.0)               # a miss (answer_timeout) sends it at once ...
    assert not again.due(7.05, matches=12) and again.due(7.12, matches=12)  # ... then every period
    assert again.resends == 2
