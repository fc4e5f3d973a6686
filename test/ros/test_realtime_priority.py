"""``realtime_priority``: every thread of a node's process under SCHED_FIFO, or a start-up
refusal that says why; out-of-range values refused like any parameter."""
import os
from pathlib import Path

import pytest

from harness import moto_brake as cli
from moto_brake_eval.launch import ros_arguments
from moto_brake_sim.nodes import scheduling

SCHED_FIFO = 1


def _fifo_allowed() -> bool:
    return scheduling.fifo_refusal(5) is None


def _policies(pid: int) -> dict[str, int]:
    """Thread name -> scheduling policy (field 41 of /proc/PID/task/TID/stat)."""
    out = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        text = (task / "stat").read_text()
        name = text[text.index("(") + 1:text.rindex(")")]
        out[f"{name}/{task.name}"] = int(text.rsplit(")", 1)[1].split()[38])
    return out


def test_a_controller_runs_every_thread_fifo_or_says_why(processes):
    proc = processes.start_node("front", "moto_brake_control", "slip_controller",
                                ros_arguments("/moto", "slip_controller_front", {
                                    "wheel": "front", "config": "fs_sosm",
                                    "realtime_priority": 7}))
    if not _fifo_allowed():
        assert proc.popen.wait(30) == 2
        assert "CAP_SYS_NICE" in proc.log() and "Traceback" not in proc.log()
        return
    # up once it answers a parameter request: its threads are all started by then
    got = cli("param", "get", "/moto/slip_controller_front", "realtime_priority")
    assert got.returncode == 0 and got.stdout.strip() == "7", got.stderr + proc.log()
    policies = _policies(proc.popen.pid)
    assert any(name.startswith("dds.") for name in policies)  # Fast DDS's threads too
    assert set(policies.values()) == {SCHED_FIFO}, policies
    assert proc.stop() == 0, proc.log()


@pytest.mark.parametrize("value", ["100", "-1", "high"])
def test_out_of_range_priorities_are_refused_at_start_up(processes, value):
    proc = processes.start_node("sim", "moto_brake_sim", "simulator",
                                ["--ros-args", "-p", f"realtime_priority:={value}"])
    assert proc.popen.wait(30) == 2
    assert "realtime_priority" in proc.log() and "0..99" in proc.log()
    assert "Traceback" not in proc.log()


def test_launch_refuses_an_out_of_range_priority():
    out = cli("launch", "paper_steps", "--realtime-priority", "100", timeout=60)
    assert out.returncode == 2 and "0..99" in out.stderr


def test_a_refused_policy_leaves_no_thread_changed(monkeypatch):
    calls = []

    def refuse_third(tid, policy, param):
        calls.append((tid, policy))
        if policy == os.SCHED_FIFO and len(calls) == 3:
            raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(scheduling.os, "listdir", lambda path: ["11", "12", "13", "14"])
    monkeypatch.setattr(scheduling.os, "sched_setscheduler", refuse_third)
    with pytest.raises(PermissionError, match=r"CAP_SYS_NICE .* RLIMIT_RTPRIO of at least 20"):
        scheduling.use_fifo(20)
    assert [c for c in calls[3:]] == [(t, os.SCHED_OTHER) for t in (11, 12, 13, 14)]
    with pytest.raises(ValueError, match="1..99"):
        scheduling.use_fifo(0)


def test_a_launch_under_fifo_records_every_sample(tmp_path):
    """The recorder runs at the graph's priority: left to the normal scheduler beside three
    FIFO processes it kept only 35-55 % of the samples."""
    if not _fifo_allowed():
        pytest.skip("SCHED_FIFO is not permitted here")
    from moto_brake_eval.bag.reader import read_messages
    from moto_brake_eval.launch import launch

    bag = tmp_path / "fifo_run"
    result = launch("paper_steps", "fs_sosm", record=bag, progress=None,
                    log_dir=tmp_path / "logs", realtime_priority=10)
    assert result.exit_code == 0, (result.status_message, result.logs)
    topics = ["/moto/wheel_speeds", "/moto/vehicle_speed", "/moto/brake_torque/front",
              "/moto/brake_torque/rear", "/moto/controller_state/front",
              "/moto/controller_state/rear", "/moto/vehicle_state"]
    samples = {t: [] for t in topics}
    for item in read_messages(bag, topics=topics):
        samples[item.topic].append(item.message.sample)
    n = len(samples["/moto/wheel_speeds"])
    assert n > 3000
    for topic in topics:
        # vehicle_state also carries the state after the last command
        expected = list(range(n + 1 if topic.endswith("vehicle_state") else n))
        assert sorted(samples[topic]) == expected, topic
