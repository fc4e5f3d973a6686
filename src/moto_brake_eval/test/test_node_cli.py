"""Nodes started by hand: a ROS parameters file, `moto-brake param`, clean exit on
SIGINT/SIGTERM, and `moto-brake launch` reporting a process that fails."""
import signal
from pathlib import Path

import pytest

from harness import moto_brake as cli
from moto_brake_eval.launch import controller_parameters, ros_arguments

ROOT = Path(__file__).resolve().parents[3]
NODE = "/moto/slip_controller_front"




@pytest.fixture
def front_from_params_file(processes, rclpy_context, executor):
    """The front controller from a parameters file, up: its parameter services are
    discovered (a process started just now takes seconds under load, more than the
    discovery window of one `moto-brake param` call)."""
    import rclpy

    from moto_brake_ros.testing import wait_for_parameter_services

    proc = processes.start_node("front", "moto_brake_control", "slip_controller", [
        "--ros-args", "-r", "__ns:=/moto", "--params-file",
        str(ROOT / "config" / "controllers" / "gs_sosm.yaml"), "-p", "wheel:=front",
        "-p", f"wheel_radius:={controller_parameters('front', 'gs_sosm')['wheel_radius']}"])
    probe = rclpy.create_node("node_cli_probe", context=rclpy_context)
    executor.add_node(probe)
    try:
        wait_for_parameter_services(executor, probe, NODE, timeout=60.0)
    except TimeoutError as exc:
        pytest.fail(f"{exc}\n{proc.log()}")
    return proc


def test_params_file_and_param_command(front_from_params_file):
    got = cli("param", "get", NODE, "controller")
    assert got.returncode == 0, got.stderr + front_from_params_file.log()
    assert got.stdout.strip() == "gs_sosm"
    listed = cli("param", "list", NODE)
    names = set(listed.stdout.split())
    assert {"V", "alpha_star", "outer.G11", "speed_bands", "wheel"} <= names
    assert not any(n.startswith(("front.", "rear.")) for n in names)  # its own wheel only
    refused = cli("param", "set", NODE, "V", "[0.0, 1.0, 1.0, 1.0]")
    assert refused.returncode == 1 and "V[0] = 0.0 must be in (0, 1e+07]" in refused.stderr
    accepted = cli("param", "set", NODE, "cutout_speed", "4.0")
    assert accepted.returncode == 0, accepted.stderr
    assert cli("param", "get", NODE, "cutout_speed").stdout.strip() == "4.0"
    read_only = cli("param", "set", NODE, "controller", "fs_sosm")
    assert read_only.returncode == 1


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_nodes_exit_cleanly_on_signals(front_from_params_file, sig):
    got = cli("param", "get", NODE, "wheel")  # it answers
    assert (got.returncode, got.stdout.strip()) == (0, "front"), got.stderr
    assert front_from_params_file.stop(sig=sig) == 0, front_from_params_file.log()
    assert "Traceback" not in front_from_params_file.log()


def test_a_parameter_by_its_old_name_is_refused_with_its_new_one(processes):
    proc = processes.start_node("old", "moto_brake_control", "slip_controller", ros_arguments(
        "/moto", "slip_controller_front", {**controller_parameters("front", "gs_sosm"),
                                           "rear.V": "[1.0, 1.0, 1.0, 1.0]"}))
    assert proc.popen.wait(30) == 2
    assert "rear.V" in proc.log() and "V on the rear wheel's node" in proc.log()
    assert "Traceback" not in proc.log()


def test_startup_refusal_names_the_rule(processes):
    proc = processes.start_node("bad", "moto_brake_control", "slip_controller",
                                ros_arguments("/moto", "bad", {"wheel": "middle"}))
    assert proc.popen.wait(30) == 2
    assert "wheel" in proc.log() and "front or rear" in proc.log()
    assert "Traceback" not in proc.log()


def test_launch_refuses_an_unknown_controller_before_starting_anything():
    out = cli("launch", "paper_steps", "--controller", "no_such_controller", timeout=120)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert "no_such_controller" in out.stderr and "not found" in out.stderr


def test_launch_reports_a_failing_process(tmp_path):
    from moto_brake_eval.launch import launch
    result = launch("paper_steps", "no_such_controller", progress=None, log_dir=tmp_path)
    assert result.exit_code == 1
    assert result.return_codes.get("controller_front") == 2 or \
        result.return_codes.get("controller_rear") == 2, result.return_codes
    assert any("no_such_controller" in text for text in result.logs.values())
