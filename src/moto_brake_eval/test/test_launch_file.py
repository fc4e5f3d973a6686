"""The ROS launch file (launch/scenario.launch.py) against the install tree and the CLI.

launch and launch_ros are not on PyPI, so the file runs here against a stub of the few
classes it uses: the test checks what it names (every package, executable and parameters
file resolves in the install tree, each controller's node has its section in its file) and
that its arguments are ``moto-brake launch``'s, with the same defaults.
"""
from __future__ import annotations

import argparse
import ast
import importlib.util
import sys
import types
from pathlib import Path

import pytest
import yaml

SOURCE = Path(__file__).resolve().parents[1] / "launch" / "scenario.launch.py"


class _Recorded:
    """Any launch action: keeps its arguments."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration:
    def __init__(self, name):
        self.name = name

    def perform(self, context):
        return context.launch_configurations[self.name]


def _stub_modules() -> dict[str, types.ModuleType]:
    launch = types.ModuleType("launch")
    actions = types.ModuleType("launch.actions")
    substitutions = types.ModuleType("launch.substitutions")
    launch_ros = types.ModuleType("launch_ros")
    ros_actions = types.ModuleType("launch_ros.actions")

    class LaunchDescription:
        def __init__(self, entities):
            self.entities = list(entities)

    class DeclareLaunchArgument(_Recorded):
        pass

    class OpaqueFunction(_Recorded):
        pass

    class ExecuteProcess(_Recorded):
        pass

    class Shutdown(_Recorded):
        pass

    class Node(_Recorded):
        pass

    launch.LaunchDescription = LaunchDescription
    actions.DeclareLaunchArgument = DeclareLaunchArgument
    actions.OpaqueFunction = OpaqueFunction
    actions.ExecuteProcess = ExecuteProcess
    actions.Shutdown = Shutdown
    substitutions.LaunchConfiguration = _LaunchConfiguration
    ros_actions.Node = Node
    launch.actions, launch.substitutions, launch_ros.actions = actions, substitutions, ros_actions
    return {"launch": launch, "launch.actions": actions, "launch.substitutions": substitutions,
            "launch_ros": launch_ros, "launch_ros.actions": ros_actions}


@pytest.fixture
def installed_launch_file(monkeypatch):
    """The launch file as installed (share/moto_brake_eval/launch), imported on the stub."""
    from ament_index_python.packages import get_package_share_directory

    path = Path(get_package_share_directory("moto_brake_eval")) / "launch" / SOURCE.name
    assert path.is_file(), f"{path} is not installed (data_files of moto_brake_eval)"
    for name, module in _stub_modules().items():
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location("scenario_launch", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _cli_options() -> dict[str, object]:
    """``moto-brake launch``'s options: dest -> default (positionals: None)."""
    from moto_brake_eval.commands import launch as command

    parser = argparse.ArgumentParser()
    command.register(parser.add_subparsers())
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {a.dest: (None if not a.option_strings else a.default)
            for a in sub.choices["launch"]._actions if a.dest != "help"}


def test_the_launch_file_parses():
    ast.parse(SOURCE.read_text(), str(SOURCE))


def test_its_arguments_are_those_of_moto_brake_launch(installed_launch_file):
    description = installed_launch_file.generate_launch_description()
    declared = {e.args[0]: e.kwargs.get("default_value") for e in description.entities
                if type(e).__name__ == "DeclareLaunchArgument"}
    # what only the stand-in launcher has: its own time-out and log files
    cli = {k: v for k, v in _cli_options().items() if k not in ("timeout", "logs")}
    assert set(declared) == set(cli)
    for name, default in cli.items():
        expected = None if name == "scenario" else ("" if default is None else str(default))
        assert declared[name] == expected, name


@pytest.mark.parametrize("values", [
    {"scenario": "paper_steps", "controller": "fs_sosm", "mode": "lockstep", "record": "",
     "namespace": "/moto", "realtime_priority": "0", "cpu_dma_latency": "-1"},
    {"scenario": "reference_steps", "controller": "gs_sosm", "mode": "realtime",
     "record": "bags/x", "namespace": "/moto", "realtime_priority": "10",
     "cpu_dma_latency": "0"},
])
def test_every_package_executable_and_parameters_file_resolves(installed_launch_file, values):
    from moto_brake_control.names import WHEELS
    from moto_brake_eval.launch import RIDER_TOPICS, RUN_TOPICS
    from moto_brake_eval.processes import find_executable
    from moto_brake_sim.params import load_vehicle, wheel_radii

    description = installed_launch_file.generate_launch_description()
    opaque = [e for e in description.entities if type(e).__name__ == "OpaqueFunction"]
    context = types.SimpleNamespace(launch_configurations=dict(values))
    actions = [a for e in opaque for a in e.kwargs["function"](context)]
    nodes = [a.kwargs for a in actions if type(a).__name__ == "Node"]
    assert sorted(n["executable"] for n in nodes) == \
        ["simulator", "slip_controller", "slip_controller"]
    radii = wheel_radii(load_vehicle())
    for node in nodes:
        assert find_executable(node["package"], node["executable"]).is_file()
        assert node["namespace"] == values["namespace"]
        files = [p for p in node["parameters"] if isinstance(p, str)]
        given = {k: v for p in node["parameters"] if isinstance(p, dict) for k, v in p.items()}
        if node["executable"] == "simulator":
            assert given["scenario"] == values["scenario"] and given["mode"] == values["mode"]
            assert given["extra_subscribers"] == (1 if values["record"] else 0)
            assert given["cpu_dma_latency"] == int(values["cpu_dma_latency"])
            continue
        wheel = given["wheel"]
        assert wheel in WHEELS and node["name"] == f"slip_controller_{wheel}"
        assert given["wheel_radius"] == radii[wheel]
        assert given["use_sim_time"] == (values["mode"] == "lockstep")
        assert given["realtime_priority"] == int(values["realtime_priority"])
        assert given["sync_rider"] is False      # these scenarios have no rider: profile
        (path,) = files
        assert "/install/" in path or "/share/" in path, path
        document = yaml.safe_load(Path(path).read_text())
        assert document["/**"]["ros__parameters"]["controller"] == values["controller"]
        assert f"{values['namespace']}/{node['name']}" in document
    processes = [a.kwargs for a in actions if type(a).__name__ == "ExecuteProcess"]
    if not values["record"]:
        assert processes == []
        return
    (recorder,) = processes
    cmd = recorder["cmd"]
    assert cmd[:7] == ["ros2", "bag", "record", "-s", "mcap", "-o", values["record"]]
    assert cmd[7:] == [f"/moto/{t}" for t in RUN_TOPICS + RIDER_TOPICS] + ["/clock"]
