"""``ros2 launch moto_brake_eval scenario.launch.py scenario:=paper_steps [controller:=fs_sosm]
[mode:=lockstep|realtime] [record:=DIR] [namespace:=/moto] [realtime_priority:=N]
[cpu_dma_latency:=US]``: one scenario run, as ``moto-brake launch`` starts it.

The simulator, both ``slip_controller`` nodes (each with its controller's ROS parameters
file from ``moto_brake_control``'s share directory and its wheel's rolling radius from the
vehicle file) and, with ``record``, ``ros2 bag record -s mcap`` of the run's topics. The
simulator starts once its controllers (and the recorder) are matched and ends the launch
when the run is over. The arguments are ``moto-brake launch``'s (same names, same defaults;
a test holds them together). The parameters files name each wheel's section by its node
under ``/moto``; each controller also gets the file as its ``config`` parameter, so that
under another ``namespace`` it still has its own wheel's gains.
"""
from __future__ import annotations

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction, Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from moto_brake_control.names import CONTROLLER_NAMES

# name -> (default or None: required, description)
ARGUMENTS = {
    "scenario": (None, "scenario name (config/scenarios) or YAML path"),
    "controller": ("fs_sosm", f"{' | '.join(CONTROLLER_NAMES)}, or a controller YAML path"),
    "mode": ("lockstep", "lockstep | realtime"),
    "record": ("", "record the run into this rosbag2 directory (MCAP); empty: no recording"),
    "namespace": ("/moto", "namespace of the run's nodes and topics"),
    "realtime_priority": ("0", "SCHED_FIFO priority 1-99 of every node; 0: normal"),
    "cpu_dma_latency": ("-1", "simulator's PM QoS request [us] while samples are in flight; "
                              "-1: the system's"),
}


def params_file(controller: str) -> str:
    """The controller's ROS parameters file: a path as given, a name from the installed
    ``share/moto_brake_control/config/controllers``."""
    if controller.endswith((".yaml", ".yml")):
        return str(Path(controller).resolve())
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory("moto_brake_control"))
    return str(share / "config" / "controllers" / f"{controller}.yaml")


def run_actions(context) -> list:
    """The nodes of one run, from the launch arguments' values."""
    from moto_brake_control.names import WHEELS
    from moto_brake_eval.launch import (RIDER_TOPICS, RUN_TOPICS, controller_parameters,
                                        realtime_parameters, rider_parameters)

    value = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    namespace, mode, record = value["namespace"], value["mode"], value["record"]
    lockstep = mode == "lockstep"
    realtime = realtime_parameters(int(value["realtime_priority"]),
                                   int(value["cpu_dma_latency"]))
    actions = []
    for wheel in WHEELS:
        actions.append(Node(
            package="moto_brake_control", executable="slip_controller",
            name=f"slip_controller_{wheel}", namespace=namespace, output="screen",
            parameters=[params_file(value["controller"]), {
                **controller_parameters(wheel, value["controller"]),
                **rider_parameters(value["scenario"]),
                "use_sim_time": lockstep, **realtime["slip_controller"]}]))
    actions.append(Node(
        package="moto_brake_sim", executable="simulator", name="simulator",
        namespace=namespace, output="screen", on_exit=Shutdown(reason="the run is over"),
        parameters=[{"scenario": value["scenario"], "mode": mode, "autostart": True,
                     "exit_on_finish": True, "extra_subscribers": 1 if record else 0,
                     **realtime["simulator"]}]))
    if record:
        topics = [f"{namespace.rstrip('/')}/{t}" for t in RUN_TOPICS + RIDER_TOPICS] + \
            ["/clock"]
        actions.append(ExecuteProcess(
            cmd=["ros2", "bag", "record", "-s", "mcap", "-o", record, *topics],
            name="recorder", output="screen"))
    return actions


def generate_launch_description() -> LaunchDescription:
    declared = [DeclareLaunchArgument(name, description=text,
                                      **({} if default is None else {"default_value": default}))
                for name, (default, text) in ARGUMENTS.items()]
    return LaunchDescription([*declared, OpaqueFunction(function=run_actions)])
