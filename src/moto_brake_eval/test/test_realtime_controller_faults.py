"""Realtime, separate processes: a controller that stops (SIGSTOP) or dies (SIGKILL) mid-run
never has its last torque held into a lock. The simulator's actuator watchdog
(moto_brake_sim.pacing.CommandTimeout) releases once the command is older than
command_timeout, counts it in the status, and a resumed controller takes over again. (It
works through its queued samples, whose slip the released wheel shaped, knowing its answers
to them came too late to be applied, so its torque integrator does not wind up on them:
moto_brake_control.watchdog.LateAnswers and ReleasedActuator, tested in
test_controller_node.py; what it does afterwards is fs_sosm in realtime on a busy machine,
not the fault's.) A killed controller is released for good: 500 samples of plant time
without front torque (the held command lasts command_timeout after the last answer:
test_pacing.py), and the simulator still on its fallback after them, while the run goes on."""
import signal

import pytest

from graph_run import spin_until
from moto_brake_ros.actuator import COMMAND_TIMEOUT
from test_lockstep_processes import probed_run

DT = 0.001  # the scenarios' control period [s]


class _ReleasedRun:
    """The ground truth after sample ``at``: how many samples in a row, up to the latest,
    had no front torque commanded, and the first of them (read on from where it stopped)."""

    def __init__(self, truth, at: int):
        self.truth, self.at, self.read, self.length, self.start = truth, at, 0, 0, None

    def __call__(self) -> int:
        while self.read < len(self.truth):
            m = self.truth[self.read]
            self.read += 1
            if m.sample > self.at:
                if m.torque_command_front != 0.0:
                    self.length, self.start = 0, None
                else:
                    self.length += 1
                    self.start = m.sample if self.start is None else self.start
        return self.length


def _release_start(truth, end: int) -> int:
    """The first sample of the run of samples without front torque that ends at ``end``."""
    start = end
    for m in sorted((m for m in truth if m.sample <= end), key=lambda m: -m.sample):
        if m.torque_command_front != 0.0 or m.sample < start - 1:
            break
        start = m.sample
    return start


def _healthy(collector, samples: int = 100) -> bool:
    """The front's last ``samples`` of ground truth rolling (no lock, slip below 0.3) and
    its actuator applying the controller's commands (no fallback in the latest status)."""
    truth = collector.truth[-samples:] if len(collector.truth) >= samples else []
    status = collector.status[-1] if collector.status else None
    return bool(truth) and status is not None and \
        not status.fallback & status.FALLBACK_FRONT and \
        all(not m.front_locked and m.slip_front < 0.3 for m in truth)


def _run_with_fault(rclpy_context, processes, scenario, fault):
    with probed_run(rclpy_context, processes, "fs_sosm",
                    {"mode": "realtime", "scenario": scenario},
                    {"use_sim_time": False}) as (executor, _node, collector):
        front = processes.processes[0]
        spin_until(executor, lambda: len(collector.truth) > 300, 60, "300 samples")
        # The fault hits a controller that keeps up and a wheel that rolls: on a loaded
        # machine a live controller that is starved can lock the wheel on ice by itself
        # (its answers late, then a burst of them), and such a lock is not the dead or
        # stopped controller's held command, which is what this test is about.
        spin_until(executor, lambda: _healthy(collector), 60,
                   "the front controller in time and its wheel rolling")
        # The probe sees the run late, by a lag a loaded machine makes anything: ``at`` is
        # a sample before the fault, and how long the controller has been gone is read off
        # the plant (the simulator's status, the ground truth), never off the probe's clock
        # or its count of samples. Nor is the run's pace: on ice, the stop takes 55 s of
        # plant time, far more wall time when starved, so the kill's claims are made on the
        # 500 samples after the release, not at the end of the run.
        at = collector.truth[-1].sample
        if fault == "stop":
            before = collector.status[-1].fallback_front if collector.status else 0
            front.send(signal.SIGSTOP)

            def stopped_500():
                # half a second of samples go by without the front controller, or the stop
                # ends first (the probe sees the plant late: on a loaded machine the stop
                # can come in the run's last half second)
                st = collector.status[-1] if collector.status else None
                return st is not None and (st.state == st.STATE_FINISHED or bool(
                    st.fallback & st.FALLBACK_FRONT) and st.fallback_front > before + 500)

            spin_until(executor, stopped_500, 30, "the simulator 500 samples on its fallback")
            end = collector.status[-1].sample  # a sample before the resume
            spin_until(executor, lambda: collector.truth and collector.truth[-1].sample >= end,
                       10, "the ground truth")
            start = _release_start(collector.truth, end)
            front.send(signal.SIGCONT)
            spin_until(executor, collector.finished, 120, "the run to finish")
            status = collector.status[-1]
            logs = "\n".join(f"--- {p.name}\n{p.log()[-1500:]}" for p in processes.processes)
            assert status.state == status.STATE_FINISHED, status.message + logs
        else:
            front.send(signal.SIGKILL)
            front.popen.wait(10)
            released = _ReleasedRun(collector.truth, at)
            # A starved live controller is released too (its answers late), and the probe
            # can be a second behind the plant, so a release the probe sees after ``at``
            # may come before the kill: the kill's release is the one the simulator still
            # reports after its 500 samples. A live controller's ends: the search goes on
            # after the sample its status says it was applied at.
            while True:
                spin_until(executor, lambda run=released: run() >= 500, 120,
                           "500 samples of ground truth without front torque")
                end, start = collector.truth[-1].sample, released.start
                spin_until(executor, lambda last=end: collector.status[-1].sample >= last, 10,
                           "the simulator's status of those samples")
                status = collector.status[-1]
                if status.fallback & status.FALLBACK_FRONT or \
                        status.state != status.STATE_RUNNING:
                    break
                released = _ReleasedRun(collector.truth, status.sample)
        spin_until(executor, lambda: collector.truth and
                   collector.truth[-1].sample >= status.sample, 10, "the ground truth")
    # the fault's window on the plant's terms: the held command (at most command_timeout
    # of samples before the release) and the release up to ``end``
    start = max(at, start - round(COMMAND_TIMEOUT / DT) - 1)
    return status, collector, start, end


@pytest.mark.parametrize("scenario,fault", [("emergency_dry_asphalt", "stop"),
                                            ("emergency_ice", "kill")])
def test_a_stopped_or_dead_controller_is_released_not_held_into_a_lock(
        rclpy_context, processes, scenario, fault):
    status, collector, start, end = _run_with_fault(rclpy_context, processes, scenario, fault)
    # the fallback came, was counted, and the held command never locked the wheel
    assert status.fallback_front > 0, status
    # no lock while the controller was stopped or after it died (the held command)
    held = [m for m in collector.truth if start <= m.sample <= end and m.speed > 2.0]
    # (a stop that came in a dry stop's last half second, seen late, may have none above
    # 2 m/s)
    assert held or fault == "stop"
    assert not any(m.front_locked for m in held), \
        [m.sample for m in held if m.front_locked][:10]
    if fault == "kill":
        assert status.fallback & status.FALLBACK_FRONT, status
