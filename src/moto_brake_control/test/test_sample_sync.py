"""Pairing by sample index: a controller answers sample k only with k's own inputs."""
import pytest

from moto_brake_control.sample_sync import Repeat, SampleAssembler


def test_inputs_pair_by_sample_in_any_arrival_order():
    sync = SampleAssembler(sync_setpoint=True)
    assert sync.setpoint(1, 0.1) is None
    assert sync.wheel(1, 0, 90.0, True) is None
    ready = sync.vehicle(1, 27.0, True)
    assert (ready.sample, ready.wheel_speed, ready.vehicle_speed, ready.slip_setpoint) == \
        (1, 90.0, 27.0, 0.1)
    # sample 2 arrives vehicle-first, set-point last
    assert sync.vehicle(2, 26.9, True) is None
    assert sync.wheel(2, 1_000_000, 89.0, False) is None
    ready = sync.setpoint(2, 0.15)
    assert ready.sample == 2 and ready.slip_setpoint == 0.15 and ready.valid is False


def test_never_answers_out_of_order_and_drops_stale_partials():
    sync = SampleAssembler(sync_setpoint=False, default_setpoint=0.07)
    sync.wheel(5, 0, 1.0, True)          # sample 5 never completes
    ready = sync.wheel(6, 0, 2.0, True) or sync.vehicle(6, 3.0, True)
    assert ready.sample == 6 and ready.slip_setpoint == 0.07
    assert sync.vehicle(5, 3.0, True) is None  # late partner of a skipped sample
    # the answered sample again: its answer again, the law does not step
    assert sync.wheel(6, 0, 2.0, True) == Repeat(6)
    assert sync.wheel(6, 0, 2.5, True) is None  # other speeds under its index: late


def test_latest_setpoint_is_used_without_sync():
    sync = SampleAssembler(sync_setpoint=False)
    sync.setpoint(0, 0.12)
    sync.wheel(0, 0, 1.0, True)
    assert sync.vehicle(0, 2.0, True).slip_setpoint == 0.12


def test_pending_samples_are_bounded():
    sync = SampleAssembler(sync_setpoint=True)
    for k in range(3 * SampleAssembler.MAX_PENDING):
        sync.wheel(k, 0, 1.0, True)
    assert len(sync._pending) <= SampleAssembler.MAX_PENDING


def test_a_backlog_that_comes_topic_by_topic_is_answered_sample_by_sample():
    """A controller resumed after a 1 s stop gets its queue one topic after the other:
    every wheel speed first, then every IMU sample. Each sample is still answered, in
    order (the speed estimate integrates every one of them)."""
    sync = SampleAssembler(sync_setpoint=False, needs_vehicle=False, needs_imu=True)
    queued = range(1000)
    assert all(sync.wheel(k, k, 1.0, True, 1.0, True) is None for k in queued)
    answered = [sync.imu(k, (0.0, -9.81, 0.0, True)) for k in queued]
    assert [a.sample for a in answered] == list(queued)


@pytest.mark.parametrize("constant", [False, True])
def test_sample_zero_after_a_run_starts_a_new_run(constant):
    """``constant``: one span for the whole run, so the reset simulator's first span is the
    last run's again, and comes first: a copy of the span held, and the new run opens when
    the samples go back to 0, with that span."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1))
    if constant:
        sync.setpoint(0, 0.05, last_sample=10)
    for k in range(3):
        if not constant:
            sync.setpoint(k, 0.1)
        sync.vehicle(k, 20.0, True)
        assert sync.wheel(k, 0, 60.0, True).sample == k
    # the simulator was reset: sample 0 again, its set-point span first
    assert sync.setpoint(0, 0.05, last_sample=10) is None
    assert restarts == ([] if constant else [1])
    sync.vehicle(0, 30.0, True)
    assert restarts == [1]
    ready = sync.wheel(0, 0, 90.0, True)
    assert ready.sample == 0 and ready.slip_setpoint == 0.05 and restarts == [1]


def test_a_setpoint_span_covers_later_samples_and_a_newer_span_takes_over():
    sync = SampleAssembler(sync_setpoint=True)
    assert sync.setpoint(0, 0.05, last_sample=2) is None
    for k in range(3):
        sync.vehicle(k, 20.0, True)
        assert sync.wheel(k, 0, 60.0, True).slip_setpoint == 0.05
    # sample 3 is beyond the span: it waits for the next set-point, which completes it
    sync.vehicle(3, 20.0, True)
    assert sync.wheel(3, 0, 60.0, True) is None
    ready = sync.setpoint(3, 0.10, last_sample=10)
    assert ready.sample == 3 and ready.slip_setpoint == 0.10
    assert sync.setpoint(1, 0.5, last_sample=2) is None   # a late span of answered samples
    sync.vehicle(4, 20.0, True)
    assert sync.wheel(4, 0, 60.0, True).slip_setpoint == 0.10


def test_a_span_arriving_after_its_samples_answers_the_newest_in_order():
    sync = SampleAssembler(sync_setpoint=True)
    for k in (0, 1):
        sync.vehicle(k, 20.0, True)
        assert sync.wheel(k, 0, 60.0, True) is None
    ready = sync.setpoint(0, 0.2, last_sample=5)
    assert ready.sample == 1                                   # sample 0 is dropped
    assert sync.wheel(0, 0, 60.0, True) is None


def test_spans_are_bounded():
    sync = SampleAssembler(sync_setpoint=True)
    for k in range(10 * SampleAssembler.MAX_SPANS):
        sync.setpoint(k + 1, 0.1)
    assert len(sync._spans) <= SampleAssembler.MAX_SPANS


def test_a_person_s_setpoint_holds_from_now_on_and_never_restarts():
    """``ros2 topic pub -r 20 ... "{wheel: 0, slip: 0.12}"``: sample 0, no end."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1))
    assert sync.setpoint(0, 0.12, last_sample=0) is None     # before the run: kept
    for k in range(5):
        sync.vehicle(k, 20.0, True)
        assert sync.wheel(k, 0, 60.0, True).slip_setpoint == 0.12
        sync.setpoint(0, 0.12, last_sample=0)                 # the same, many times
    assert restarts == [] and sync.last_answered == 4
    # a span the simulator sends takes over where it is newer, and loses to a newer one
    sync.setpoint(5, 0.05, last_sample=100)
    sync.vehicle(5, 20.0, True)
    assert sync.wheel(5, 0, 60.0, True).slip_setpoint == 0.05
    assert sync.setpoint(0, 0.2) is None                     # newer than the span
    sync.vehicle(6, 20.0, True)
    ready = sync.wheel(6, 0, 60.0, True)
    assert ready.sample == 6 and ready.slip_setpoint == 0.2 and restarts == []


def test_a_setpoint_from_now_on_completes_a_waiting_sample_and_outlives_a_new_run():
    sync = SampleAssembler(sync_setpoint=True)
    sync.vehicle(0, 20.0, True)
    assert sync.wheel(0, 0, 60.0, True) is None              # no set-point yet: waits
    assert sync.setpoint(0, 0.08, last_sample=0).sample == 0
    for k in range(1, 3):
        sync.vehicle(k, 20.0, True)
        sync.wheel(k, 0, 60.0, True)
    sync.vehicle(0, 25.0, True)                                # a new run (sample 0 again)
    ready = sync.wheel(0, 0, 80.0, True)
    assert ready.sample == 0 and ready.slip_setpoint == 0.08


def test_estimated_sample_waits_for_the_imu_not_the_vehicle_speed():
    sync = SampleAssembler(sync_setpoint=False, default_setpoint=0.1, needs_vehicle=False,
                           needs_imu=True)
    assert sync.wheel(0, 0, 90.0, True, 91.0, False) is None
    ready = sync.imu(0, (-1.0, 9.8, 0.01, True))
    assert ready is not None and ready.sample == 0
    assert (ready.wheel_speed, ready.other_wheel_speed, ready.other_valid) == (90.0, 91.0, False)
    assert ready.imu == (-1.0, 9.8, 0.01, True)
    assert ready.valid and ready.wheel_valid and not ready.vehicle_valid
    assert ready.vehicle_speed != ready.vehicle_speed   # NaN: not measured


def test_measured_sample_with_estimation_waits_for_all_three():
    sync = SampleAssembler(sync_setpoint=False, needs_imu=True)
    assert sync.imu(4, (0.0, 9.81, 0.0, True)) is None
    assert sync.vehicle(4, 20.0, False) is None
    ready = sync.wheel(4, 0, 60.0, True, 61.0, True)
    assert ready is not None and ready.vehicle_speed == 20.0
    assert not ready.valid and ready.wheel_valid and not ready.vehicle_valid


def test_a_topic_s_first_message_behind_the_run_is_late_not_a_new_run():
    """``speed_source: estimated``: the vehicle speed, not waited for, whose reader matched
    during the run, comes from sample 0 after hundreds of answered samples."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1),
                           needs_vehicle=False, needs_imu=True)
    sync.setpoint(0, 0.17, last_sample=8000)
    for k in range(700):
        sync.wheel(k, 0, 90.0, True, 91.0, True)
        assert sync.imu(k, (-9.0, 9.8, 0.0, True)).sample == k
    assert all(sync.vehicle(k, 27.0, True) is None for k in range(700))  # late, dropped
    assert restarts == [] and sync.last_answered == 699
    sync.vehicle(700, 27.0, True)
    sync.wheel(700, 0, 90.0, True, 91.0, True)
    ready = sync.imu(700, (-9.0, 9.8, 0.0, True))
    assert ready.sample == 700 and ready.slip_setpoint == 0.17   # the span still holds
    # that topic going back to 0 is a new run
    sync.vehicle(0, 27.0, True)
    assert restarts == [1] and sync.last_answered == -1


def test_the_simulator_s_first_span_late_behind_a_person_s_setpoint_is_not_a_new_run():
    """A realtime run with a person's set-point: the controller's reader of the simulator's
    set-point matched late, so the run's first span (from sample 0) comes after samples the
    person's set-point answered. It is late, and holds for the samples after them."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1))
    sync.setpoint(0, 0.12, last_sample=0)                     # the person's, from now on
    for k in range(50):
        sync.vehicle(k, 20.0, True)
        assert sync.wheel(k, 0, 60.0, True).slip_setpoint == 0.12
    assert sync.setpoint(0, 0.05, last_sample=1000) is None   # the simulator's, late
    assert restarts == [] and sync.last_answered == 49
    sync.vehicle(50, 20.0, True)
    assert sync.wheel(50, 0, 60.0, True).slip_setpoint == 0.05   # newer than the person's
    # the simulator reset: its next span from sample 0 is the one held, a copy until
    # the samples go back to 0; the new run then opens, with that span
    sync.setpoint(0, 0.05, last_sample=1000)
    assert restarts == []
    sync.vehicle(0, 20.0, True)
    assert restarts == [1]
    assert sync.wheel(0, 0, 60.0, True).slip_setpoint == 0.05


def test_the_start_handshake_s_copies_of_sample_0_never_step_the_law_twice():
    """The lockstep simulator sends sample 0 again until every controller has answered it:
    the answered sample's wheel speeds again are a repeat (the stored answer goes out
    again), its spans again are copies that change nothing."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1),
                           sync_rider=True)
    sync.setpoint(0, 0.1, last_sample=3000)
    sync.rider(0, float("nan"), last_sample=3000)   # no rider: a NaN span
    sync.vehicle(0, 27.0, True)
    ready = sync.wheel(0, 0, 90.0, True, 89.0, True)
    assert ready.sample == 0 and ready.slip_setpoint == 0.1
    for _ in range(3):  # sample 0 again, as the simulator sends it
        assert sync.setpoint(0, 0.1, last_sample=3000) is None
        assert sync.rider(0, float("nan"), last_sample=3000) is None
        assert sync.vehicle(0, 27.0, True) is None
        assert sync.wheel(0, 0, 90.0, True, 89.0, True) == Repeat(0)
    assert restarts == [] and sync.repeats == 3
    sync.vehicle(1, 26.9, True)
    assert sync.wheel(1, 1_000_000, 89.0, True, 88.0, True).sample == 1


def test_sample_0_sent_again_completes_what_its_first_sending_lost():
    """A reader that matched the simulator's writer late lost the first sending of sample 0
    (here its set-point and vehicle speed): the sample goes out again and completes."""
    sync = SampleAssembler(sync_setpoint=True)
    assert sync.wheel(0, 0, 90.0, True) is None     # the wheel speeds alone came through
    assert sync.setpoint(0, 0.1, last_sample=3000) is None
    assert sync.vehicle(0, 27.0, True).sample == 0
    assert sync.wheel(0, 0, 90.0, True) == Repeat(0)


def test_a_copy_of_the_first_span_behind_later_samples_is_not_a_new_run():
    """DDS does not order topics: a copy of sample 0's span sent by the start handshake
    can come in after the samples that followed; the law goes on."""
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, on_restart=lambda: restarts.append(1))
    sync.setpoint(0, 0.1, last_sample=3000)
    for k in range(5):
        sync.vehicle(k, 27.0, True)
        assert sync.wheel(k, k, 90.0, True).sample == k
    assert sync.setpoint(0, 0.1, last_sample=3000) is None
    assert restarts == [] and sync.last_answered == 4
    sync.vehicle(5, 27.0, True)
    assert sync.wheel(5, 5, 90.0, True).slip_setpoint == 0.1
    # a different span from sample 0 is a new run at once
    sync.setpoint(0, 0.2, last_sample=3000)
    assert restarts == [1]
