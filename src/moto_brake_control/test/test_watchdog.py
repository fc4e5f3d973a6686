"""The controller's sample watchdog: steady-clock liveness, fail-safe only where plant time
passes without the controller (realtime), never in lockstep."""
from moto_brake_control.watchdog import LateAnswers, ReleasedActuator, SampleWatchdog

MS = 1_000_000


def test_realtime_silence_runs_one_failsafe_period_per_period_after_the_timeout():
    dog = SampleWatchdog(stale_timeout=0.05, dt=0.001)
    assert dog.look(0, samples=10) == 0
    assert dog.look(50 * MS, samples=10) == 0      # exactly stale_timeout: not yet
    assert dog.look(60 * MS, samples=10) == 10     # 10 periods past the timeout
    assert dog.silent
    assert dog.look(65 * MS, samples=10) == 5      # only the periods since the last look
    assert dog.look(66 * MS, samples=11) == 0      # a sample: live again
    assert not dog.silent


def test_lockstep_silence_is_reported_never_acted_on():
    """A SIGSTOPped neighbour holds a lockstep run: no plant time passes, so the law's
    state must not change (lockstep ROS = offline)."""
    dog = SampleWatchdog(stale_timeout=0.05, dt=0.001, lockstep=True)
    dog.look(0, samples=3)
    assert dog.look(500 * MS, samples=3) == 0
    assert dog.silent
    dog.lockstep = False  # the simulator said realtime after all
    assert dog.look(510 * MS, samples=3) > 0


def _answer_times(samples, start_ms, per_sample_ms):
    """(sample, steady time [ns]) of answers given every ``per_sample_ms`` from ``start_ms``."""
    return [(k, int((start_ms + i * per_sample_ms) * MS)) for i, k in enumerate(samples)]


def _cuts(late, answers, torque=lambda k: 10.0 * k):
    """Samples at which the detector cuts, and to what; ``torque(k)``: the integrator's
    torque before answering k (a law ramping up on a released wheel)."""
    return [(k, c) for k, t in answers if (c := late.cut(k, t, torque(k))) is not None]


def test_answers_in_time_never_cut_whatever_their_jitter_or_the_simulators_slips():
    late = LateAnswers(timeout=0.02, dt=0.001)
    jitter = [0.0, 0.9, 0.1, 0.7, 0.0, 0.95]
    on_time = [(k, int((5000 + k + jitter[k % 6]) * MS)) for k in range(2000)]
    # the simulator stalls 300 ms at sample 2000 and slips its schedule: later samples come
    # 300 ms later than k dt says, and are answered at once
    slipped = [(k, int((5300 + k) * MS)) for k in range(2000, 4000)]
    assert _cuts(late, on_time + slipped) == []


def test_a_backlog_worked_off_is_cut_back_to_where_it_began_once_per_timeout_of_it():
    """A controller stalled 250 ms from the start of a run, then answering the queue at
    0.05 ms a sample: each answer of the queue was later than the actuator takes, and the
    detector says so once for every 20 ms it catches up, each time back to the torque
    before the queue (what can wind up between two cuts is 20 ms of the law's ramp); once
    it is in time again, never."""
    late = LateAnswers(timeout=0.02, dt=0.001)
    queue = _answer_times(range(0, 263), 250.0, 0.05)   # caught up at about sample 263
    in_time = _answer_times(range(263, 1000), 263.2, 1.0)
    cuts = _cuts(late, queue)
    assert [k for k, _ in cuts] == list(range(22, 263, 22))
    assert all(c == 0.0 for _, c in cuts)      # the torque before sample 0
    assert _cuts(late, in_time) == []


def test_a_controller_slower_than_the_samples_is_cut_back_to_where_it_fell_behind():
    """A controller starved from the start of a run (1.5 ms an answer for 300 samples: its
    lateness rises 0.5 ms a sample, to 150 ms), then catching up at 0.2 ms an answer: its
    torque wound up on the released wheel all the way (the first command in time again
    locked the wheel on ice). The cuts go back to the torque before the first answer that
    was more than the timeout late (sample 41: 20.5 ms), not to the top of the rise."""
    late = LateAnswers(timeout=0.02, dt=0.001)
    slow = _answer_times(range(0, 300), 0.0, 1.5)
    catching_up = _answer_times(range(300, 488), 450.0, 0.2)   # 0.4 ms late at 487
    in_time = _answer_times(range(488, 1000), 488.4, 1.0)
    assert _cuts(late, slow) == []      # nothing proves a rising lateness late yet
    cuts = _cuts(late, catching_up)
    assert cuts and cuts[-1][1] == 10.0 * 41
    # each cut reaches further back as the proof grows, never forward
    assert [c for _, c in cuts] == sorted((c for _, c in cuts), reverse=True)
    assert _cuts(late, in_time) == []


def test_a_stall_mid_run_is_cut_back_to_its_torque_before_and_reset_forgets_the_run():
    late = LateAnswers(timeout=0.02, dt=0.001)
    before = _answer_times(range(0, 500), 1000.0, 1.0)
    # SIGSTOP for 100 ms after sample 499: samples 500..599 queued, answered at 0.02 ms each
    queue = _answer_times(range(500, 605), 1600.0, 0.02)
    assert _cuts(late, before) == []
    assert _cuts(late, queue)[:1] == [(521, 5000.0)]   # where the queue began: sample 500
    late.reset()  # a new run: its sample 0 comes at a new time
    assert _cuts(late, _answer_times(range(0, 100), 9000.0, 1.0)) == []


def test_a_released_actuator_holds_the_integrator_at_its_torque_before_the_release():
    """The status says the actuator released from plant sample 300 on (no answer to sample
    280 or later had come): the hold is the torque before the answer to sample 280, kept
    whatever the law winds up to until a status says the commands are applied again."""
    held = ReleasedActuator(timeout=0.02, dt=0.001)
    torque = [10.0 * k for k in range(1000)]
    assert all(held.answer(k, torque[k]) is None for k in range(0, 305))
    held.report(True, 300, torque[305])
    assert held.hold == torque[280]
    assert all(held.answer(k, torque[k]) == torque[280] for k in range(305, 600))
    held.report(True, 400, torque[600])        # still released: the hold stays
    assert held.hold == torque[280]
    held.report(False, 610, torque[600])       # applied again
    assert held.answer(600, torque[600]) is None


def test_a_controller_further_behind_than_the_timeout_holds_its_torque_now():
    held = ReleasedActuator(timeout=0.02, dt=0.001)
    for k in range(0, 250):
        held.answer(k, 5.0 * k)
    held.report(True, 300, 5.0 * 250)   # it has answered up to 249 < 280: nothing to undo
    assert held.hold == 5.0 * 250
    held.reset()
    assert held.hold is None and held.answer(0, 0.0) is None
