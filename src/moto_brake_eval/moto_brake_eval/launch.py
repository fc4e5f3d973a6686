"""Our stand-in for ``ros2 launch``: one scenario run as separate processes.

Starts the recorder (optional), both slip controllers and the simulator as processes of
their own (:mod:`moto_brake_eval.processes`), waits until the graph is matched (the recorder
subscribed to every topic of the run, the simulator matched with its controllers), asks the
simulator to start (``~/start``), shows progress from its ``status``, and when the simulator
exits stops everything else cleanly. The result is non-zero if any process failed, or if
the recorded bag lost messages (fewer samples than the simulator's final status reports).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from moto_brake_control.names import WHEELS
from moto_brake_eval.processes import ProcessGroup
from moto_brake_ros.services import call_idempotent
from moto_brake_ros.topics import RIDER_DEMAND, RIDER_PROFILE, per_wheel

# Topics of one run, relative to the namespace (plus /clock): what a recorder must hold.
RUN_TOPICS = ("wheel_speeds", "vehicle_speed", "imu", "vehicle_state", "slip_setpoint/front",
              "slip_setpoint/rear", "brake_torque/front", "brake_torque/rear",
              "controller_state/front", "controller_state/rear", "controller_config/front",
              "controller_config/rear", "status")
# The rider's demand (docs/ros-interface.md): the scenario's, published when it has a
# rider: profile, and an external rider's; a recorder takes them as they appear.
RIDER_TOPICS = tuple(per_wheel(name, w) for name in (RIDER_PROFILE, RIDER_DEMAND)
                     for w in WHEELS)


def run_topics(scenario: str | None = None) -> list[str]:
    """The topics a recorder of a run of ``scenario`` must have subscribed before it starts:
    `RUN_TOPICS`, and the scenario's rider demand where it has one."""
    rider = bool(scenario) and rider_parameters(scenario)["sync_rider"]
    return [*RUN_TOPICS, *(per_wheel(RIDER_PROFILE, w) for w in WHEELS if rider)]


class LaunchError(RuntimeError):
    """A process of the run failed or the graph did not come up; the message says which."""


@dataclass
class LaunchResult:
    exit_code: int
    bag: Path | None
    status_message: str
    wall_time_s: float
    return_codes: dict[str, int] = field(default_factory=dict)
    logs: dict[str, str] = field(default_factory=dict)

    def report(self, tail: int = 3000) -> str:
        """The outcome in full, then the end of each process's log (for a failing check)."""
        parts = [f"exit {self.exit_code}: {self.status_message}"]
        parts += [f"--- {name} (exit {self.return_codes.get(name)}):\n{log[-tail:]}"
                  for name, log in self.logs.items()]
        return "\n".join(parts)


def ros_arguments(namespace: str, node_name: str, params: dict) -> list[str]:
    args = ["--ros-args", "-r", f"__ns:={namespace}", "-r", f"__node:={node_name}"]
    for key, value in params.items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        args += ["-p", f"{key}:={value}"]
    return args


def realtime_parameters(realtime_priority: int = 0, cpu_dma_latency: int = -1) -> dict:
    """The real-time set-up of one run (:mod:`moto_brake_ros.scheduling`): node name
    -> parameters. Every process gets the priority; the latency request, system-wide, goes
    to the simulator alone, which knows when its samples are in flight (a controller would
    hold it through the idle rest of each realtime period too)."""
    priority = {"realtime_priority": realtime_priority}
    return {"simulator": {**priority, "cpu_dma_latency": cpu_dma_latency},
            "slip_controller": priority}


def controller_parameters(wheel: str, controller: str, vehicle_file: str | None = None) -> dict:
    """The parameters a ``slip_controller`` needs besides the run's set-up: its wheel, its
    controller YAML and its wheel's rolling radius from the vehicle file (the simulator's
    default when ``vehicle_file`` is None)."""
    from moto_brake_sim.params import load_vehicle, wheel_radii

    return {"wheel": wheel, "config": controller,
            "wheel_radius": wheel_radii(load_vehicle(vehicle_file))[wheel]}


def estimator_parameters(scenario: str, roads_file: str | None = None) -> dict:
    """What a ``slip_controller`` needs from the run's scenario: its ``speed_source`` and
    the estimators' vehicle model, the nominal vehicle file's (the offline loop's
    ``model_vehicle``: the estimators do not know a changed vehicle), and ``sync_rider``
    when it has a ``rider:`` profile (the simulator then publishes it, and the controller
    pairs it with its samples)."""
    from moto_brake_control.node_estimation import vehicle_parameters
    from moto_brake_sim.params import load_roads, load_vehicle
    from moto_brake_sim.scenario import load_scenario

    roads = load_roads(roads_file) if roads_file else None
    scen = load_scenario(scenario, roads)
    return {"speed_source": scen.speed_source, **rider_parameters(scen),
            **vehicle_parameters(load_vehicle())}


def rider_parameters(scenario) -> dict:
    """``sync_rider`` of a ``slip_controller`` in a run of ``scenario`` (a name, a path or
    a loaded Scenario; one that does not load: false, the simulator's process says why):
    true when it has a ``rider:`` profile, which the simulator then publishes."""
    from moto_brake_sim.nodes.rider import has_rider
    from moto_brake_sim.scenario import Scenario, load_scenario

    try:
        scen = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    except Exception:
        return {"sync_rider": False}
    return {"sync_rider": has_rider(scen)}


def start_controllers(group: ProcessGroup, namespace: str, controller: str, lockstep: bool,
                      extra: dict | None = None, scenario: str | None = None) -> None:
    """Start both wheels' ``slip_controller`` processes in ``group`` (with ``scenario``:
    its speed source and the estimators' vehicle, :func:`estimator_parameters`)."""
    try:
        estimators = estimator_parameters(scenario) if scenario else {}
    except Exception:   # a scenario that does not load: the simulator's process says why
        estimators = {}
    for wheel in WHEELS:
        group.start_node(f"controller_{wheel}", "moto_brake_control", "slip_controller",
                         ros_arguments(namespace, f"slip_controller_{wheel}", {
                             **controller_parameters(wheel, controller), **estimators,
                             "use_sim_time": lockstep, **(extra or {})}))


def check_run(scenario: str, controller: str) -> None:
    """Refuse, before any process starts, a scenario or controller file that is bad or a
    controller whose ``dt`` is not the scenario's (`ConfigError` / `ControllerConfigError`
    naming the file and the rule); the nodes themselves know only one of the two."""
    from moto_brake_control.config import check_period, load_controller_config
    from moto_brake_sim.scenario import load_scenario

    from moto_brake_eval.closed_loop import check_stated_bounds

    cfg = load_controller_config(controller)
    check_period(cfg, load_scenario(scenario).dt,
                 source=f"controller {controller} in scenario {scenario}")
    check_stated_bounds(cfg, source=f"controller {controller}")


def recorder_arguments(bag: Path, namespace: str, realtime_priority: int = 0) -> list[str]:
    """Arguments of the ``recorder`` executable for one run's bag."""
    return ["--output", str(bag), "--ros-args", "-r", f"__ns:={namespace}",
            "-p", f"realtime_priority:={realtime_priority}"]


def launch(scenario: str, controller: str, mode: str = "lockstep", record: Path | None = None,
           namespace: str = "/moto", timeout: float = 600.0, log_dir: Path | None = None,
           progress: Callable[[str], None] | None = print,
           discovery_timeout: float = 60.0, realtime_priority: int = 0,
           cpu_dma_latency: int = -1, vehicle: Path | None = None) -> LaunchResult:
    """Run ``scenario`` with ``controller`` on both wheels; record to ``record`` if given.
    ``vehicle``: a vehicle YAML for the simulator (default: the default vehicle).
    ``realtime_priority`` (1..99) runs every process under SCHED_FIFO, the recorder's too:
    one left to the normal scheduler beside FIFO nodes is starved and loses samples;
    ``cpu_dma_latency`` (µs, 0: polling cores) is the simulator's
    PM QoS request while its samples are in flight (:func:`realtime_parameters`)."""
    realtime = realtime_parameters(realtime_priority, cpu_dma_latency)
    import rclpy
    from rclpy.context import Context
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions
    from std_srvs.srv import Trigger

    from moto_brake_msgs.msg import SimulatorStatus
    from moto_brake_ros.qos import status_qos

    say = progress or (lambda _msg: None)
    group = ProcessGroup(log_dir=log_dir)
    lockstep = mode == "lockstep"
    started = time.monotonic()
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = Node("moto_brake_launch", context=context)
    executor = EventsExecutor(context=context)
    executor.add_node(node)
    statuses: list = []
    node.create_subscription(SimulatorStatus, f"{namespace}/status", statuses.append,
                             status_qos())
    bag = None
    failure = ""
    try:
        if record is not None:
            bag = Path(record)
            group.start_node("recorder", "moto_brake_eval", "recorder",
                             recorder_arguments(bag, namespace, realtime_priority))
        start_controllers(group, namespace, controller, lockstep, realtime["slip_controller"],
                          scenario)
        sim = group.start_node("simulator", "moto_brake_sim", "simulator",
                               ros_arguments(namespace, "simulator", {
                                   "scenario": scenario, "mode": mode, "autostart": False,
                                   "exit_on_finish": True,
                                   "extra_subscribers": 1 if record is not None else 0,
                                   "wait_for_imu": _has_estimation(controller),
                                   **({"vehicle_config": str(vehicle)} if vehicle else {}),
                                   **realtime["simulator"]}))

        def spin_until(predicate, limit, what):
            deadline = time.monotonic() + limit
            while not predicate():
                dead = [p for p in group.processes if not p.running]
                if dead:
                    raise LaunchError(f"{dead[0].name} exited with status "
                                      f"{dead[0].returncode} while waiting for {what}")
                if time.monotonic() > deadline:
                    raise LaunchError(f"timed out after {limit:.0f} s waiting for {what}")
                executor.spin_once(timeout_sec=0.05)

        if record is not None:
            say("waiting for the recorder to subscribe to the run's topics ...")
            topics = [f"{namespace}/{t}" for t in run_topics(scenario)] + ["/clock"]
            spin_until(lambda: all_subscribed(node, topics, "recorder"), discovery_timeout,
                       "the recorder's subscriptions")
        client = node.create_client(Trigger, f"{namespace}/simulator/start")
        say("waiting for the simulator ...")
        spin_until(lambda: client.service_is_ready(), discovery_timeout,
                   "the simulator's ~/start service")
        try:
            answer = call_idempotent(executor, client, Trigger.Request(), discovery_timeout)
        except TimeoutError as exc:
            raise LaunchError(f"the simulator did not answer ~/start: {exc}") from None
        if not answer.success:
            raise LaunchError(f"the simulator refused to start: {answer.message}")
        say(f"{scenario} with {controller} ({mode}): starting as soon as the controllers "
            "are matched")
        last_print = 0.0
        deadline = time.monotonic() + timeout
        while sim.running:
            if time.monotonic() > deadline:
                raise LaunchError(f"the run did not finish within {timeout:.0f} s")
            for proc in group.processes:
                if proc is not sim and not proc.running:
                    raise LaunchError(f"{proc.name} exited with status {proc.returncode} "
                                      "during the run")
            executor.spin_once(timeout_sec=0.05)
            if statuses and time.monotonic() - last_print > 1.0:
                st = statuses[-1]
                if st.state == SimulatorStatus.STATE_RUNNING:
                    say(f"  t = {st.sim_time:6.3f} s  sample {st.sample:6d}  "
                        f"{st.realtime_factor:5.1f}x real time")
                    last_print = time.monotonic()
        if sim.returncode != 0:
            failure = f"simulator exited with status {sim.returncode}"
    except LaunchError as exc:
        failure = str(exc)
    finally:
        codes = group.stop_all()
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        context.try_shutdown()
    message = statuses[-1].message if statuses else ""
    bad = {name: code for name, code in codes.items() if code not in (0,)}
    # the run ended: check the bag first (a recorder that lost messages also exits 1)
    lost = recording_problems(bag, namespace) if bag is not None and not failure else []
    if lost:
        failure = f"the recording {bag} is not whole: {'; '.join(lost)}"
    elif not failure and bad:
        failure = "; ".join(f"{name} exited with status {code}" for name, code in bad.items())
    if failure:
        say(f"launch failed: {failure}")
    logs = {p.name: p.log() for p in group.processes}
    return LaunchResult(1 if failure else 0, bag, failure or message,
                        time.monotonic() - started, codes, logs)


def _has_estimation(controller: str) -> bool:
    """Whether ``controller`` (name or YAML path) runs the estimators (it takes the IMU).
    A controller that does not load says so from its own process, as without estimators."""
    from moto_brake_control.config import load_controller_config

    try:
        return load_controller_config(controller, validate=False).estimation is not None
    except Exception:
        return False


def recording_problems(bag: Path, namespace: str) -> list[str]:
    """What the bag of a finished run lacks, as ``evaluate`` would refuse it: damaged files,
    no final status, fewer samples than the simulator's final status reports sent, a
    lockstep sample missing (:func:`moto_brake_eval.evaluation.record_from_bag`)."""
    from moto_brake_eval.bag.errors import BagError
    from moto_brake_eval.evaluation import record_from_bag

    try:
        return list(record_from_bag(bag, namespace, partial=True)[1])
    except BagError as exc:
        return [str(exc)]


def all_subscribed(node, topics, node_name: str) -> bool:
    """Does ``node``'s graph show ``node_name`` subscribed to every one of ``topics``?"""
    for topic in topics:
        infos = node.get_subscriptions_info_by_topic(topic)
        if not any(info.node_name == node_name for info in infos):
            return False
    return True
