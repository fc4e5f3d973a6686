"""The real-time set-up: ``realtime_priority`` (every thread of a node's process under
SCHED_FIFO) and ``cpu_dma_latency`` (a PM QoS request: held while a controller runs, while
the simulator's samples are in flight), or a start-up refusal that says why; out-of-range
values refused like any parameter."""
import os
import struct
from pathlib import Path

import pytest

from harness import moto_brake as cli
from moto_brake_eval.launch import controller_parameters, ros_arguments
from moto_brake_ros import scheduling

SCHED_FIFO = 1


def _fifo_allowed() -> bool:
    return scheduling.fifo_refusal(5) is None


def _dma_latency_allowed() -> bool:
    return scheduling.dma_latency_refusal() is None


def _system_dma_latency() -> int:
    """The latency the kernel currently grants every CPU (the lowest request in force)."""
    with open(scheduling.DMA_LATENCY_DEVICE, "rb") as device:
        return struct.unpack("=i", device.read(4))[0]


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
                                    **controller_parameters("front", "fs_sosm"),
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


def test_a_controller_holds_the_cpu_latency_request_while_it_runs(processes):
    """cpu_dma_latency 0 keeps the cores polling for as long as the node lives, and no
    longer; refused, with the reason, where the device may not be written."""
    if not _dma_latency_allowed():
        proc = processes.start_node("front", "moto_brake_control", "slip_controller",
                                    ros_arguments("/moto", "slip_controller_front", {
                                        **controller_parameters("front", "fs_sosm"),
                                        "cpu_dma_latency": 0}))
        assert proc.popen.wait(30) == 2
        assert "cpu_dma_latency = 0" in proc.log() and "Traceback" not in proc.log()
        return
    before = _system_dma_latency()
    assert before > 0, "something else holds the CPUs polling; the test cannot tell"
    proc = processes.start_node("front", "moto_brake_control", "slip_controller",
                                ros_arguments("/moto", "slip_controller_front", {
                                    **controller_parameters("front", "fs_sosm"),
                                    "cpu_dma_latency": 0}))
    got = cli("param", "get", "/moto/slip_controller_front", "cpu_dma_latency")
    assert got.returncode == 0 and got.stdout.strip() == "0", got.stderr + proc.log()
    assert _system_dma_latency() == 0
    assert proc.stop() == 0, proc.log()
    assert _system_dma_latency() == before


@pytest.mark.parametrize("name, value, rule", [
    ("realtime_priority", "100", "0..99"), ("realtime_priority", "-1", "0..99"),
    ("realtime_priority", "high", "0..99"), ("cpu_dma_latency", "-2", "-1..2000000000"),
    ("cpu_dma_latency", "0.5", "-1..2000000000")])
def test_out_of_range_set_ups_are_refused_at_start_up(processes, name, value, rule):
    proc = processes.start_node("sim", "moto_brake_sim", "simulator",
                                ["--ros-args", "-p", f"{name}:={value}"])
    assert proc.popen.wait(30) == 2
    assert f"parameter {name}" in proc.log() and rule in proc.log()
    assert "Traceback" not in proc.log()


@pytest.mark.parametrize("option, value, rule", [("--realtime-priority", "100", "0..99"),
                                                 ("--cpu-dma-latency", "-5", "-1..")])
def test_launch_refuses_an_out_of_range_set_up(option, value, rule):
    out = cli("launch", "paper_steps", option, value, timeout=60)
    assert out.returncode == 2 and option in out.stderr and rule in out.stderr


def _requests(device: Path) -> list[int]:
    """The values written to a stand-in for the device, in order."""
    data = device.read_bytes()
    return list(struct.unpack(f"={len(data) // 4}i", data))


def test_the_latency_request_is_the_kernels_32_bit_value_and_lasts(tmp_path, monkeypatch):
    """What goes to the device: native 32-bit integers, the file kept open (the kernel
    drops the request when it closes), a write only where the request changes."""
    monkeypatch.setattr(scheduling, "_held_requests", [])
    device = tmp_path / "cpu_dma_latency"
    device.write_bytes(b"")
    off = scheduling.LatencyRequest.OFF
    held = scheduling.hold_cpu_dma_latency(25, device=str(device))
    assert _requests(device) == [off, 25] and held.active
    assert scheduling._held_requests == [held] and not held._file.closed
    other = tmp_path / "another_request"
    other.write_bytes(b"")
    request = scheduling.LatencyRequest(0, device=str(other))
    request.request(), request.request(), request.release(), request.release()
    assert _requests(other) == [off, 0, off]
    with pytest.raises(ValueError, match=r"cpu_dma_latency = -1 must be in 0\.\.2000000000"):
        scheduling.hold_cpu_dma_latency(-1, device=str(device))
    with pytest.raises(PermissionError, match="this system has no .*PM QoS"):
        scheduling.hold_cpu_dma_latency(0, device=str(tmp_path / "missing"))
    if os.geteuid() != 0:  # root may open a read-only file
        device.chmod(0o400)
        with pytest.raises(PermissionError, match="refused .* needs root"):
            scheduling.hold_cpu_dma_latency(0, device=str(device))


@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
def test_the_simulator_asks_for_polling_cores_only_while_samples_are_in_flight(
        rclpy_context, tmp_path, monkeypatch, mode):
    """Lockstep: on for the whole run. Realtime: on at each tick, off once both controllers
    answered it (a core polling through the idle rest of the period is taken away by a
    VM's host); off at the end."""
    from rclpy.parameter import Parameter

    from graph_run import run_composed

    device = tmp_path / "cpu_dma_latency"
    device.write_bytes(b"")
    monkeypatch.setattr(scheduling, "DMA_LATENCY_DEVICE", str(device))
    sim, collector, _wall = run_composed(
        rclpy_context, "emergency_dry_asphalt", "fs_sosm", mode=mode, timeout=60,
        simulator_overrides=[Parameter("cpu_dma_latency", value=0)])
    assert collector.status[-1].state == collector.status[-1].STATE_FINISHED
    off = scheduling.LatencyRequest.OFF
    written = _requests(device)
    if mode == "lockstep":
        assert written == [off, 0, off]
        return
    assert written[0] == off and written[-1] == off
    assert all(a != b for a, b in zip(written, written[1:]))  # a write only on a change
    ticks = collector.status[-1].sample
    assert 0.9 * ticks <= written.count(0) <= ticks + 1, (written.count(0), ticks)


def test_one_process_takes_the_most_demanding_set_up_of_its_nodes():
    setup = scheduling.requested([scheduling.RealtimeSetup(5, -1),
                                  scheduling.RealtimeSetup(0, 20),
                                  scheduling.RealtimeSetup(10, 3)])
    assert setup == scheduling.RealtimeSetup(priority=10, cpu_dma_latency=3)
    assert scheduling.requested([scheduling.RealtimeSetup()] * 2) == scheduling.RealtimeSetup()
    assert scheduling.requested([]) == scheduling.RealtimeSetup(0, -1)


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
    FIFO processes it kept only 35-55 % of the samples. With polling cores as well where
    the system allows it (the set-up the README's benchmarks use)."""
    if not _fifo_allowed():
        pytest.skip("SCHED_FIFO is not permitted here")
    from moto_brake_eval.bag.reader import read_messages
    from moto_brake_eval.launch import launch

    bag = tmp_path / "fifo_run"
    result = launch("paper_steps", "fs_sosm", record=bag, progress=None,
                    log_dir=tmp_path / "logs", realtime_priority=10,
                    cpu_dma_latency=0 if _dma_latency_allowed() else -1)
    assert result.exit_code == 0, result.report()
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
