"""One lockstep run of the moto-brake simulator against your own controller node(s).

:meth:`BrakeHarness.run` starts the simulator (a process of its own, or a node in this
process) for a scenario, your controllers (commands run as processes, or node factories
spun here), and an observer node; waits until every endpoint it needs is matched (no
fixed sleeps), starts the run (``~/start``), waits for its end and for its last samples,
and returns a :class:`RunResult`: the :class:`~moto_brake_eval.closed_loop.RunRecord` of
the run and its figures (:func:`moto_brake_eval.metrics.evaluate`).

What your controller must do (docs/ros-interface.md): subscribe ``wheel_speeds``,
``vehicle_speed`` (and ``slip_setpoint/<wheel>`` if it wants the scenario's set-point) in
the run's namespace, and answer every sample ``k`` with a ``BrakeTorqueCommand`` on
``brake_torque/<wheel>`` carrying the same ``sample`` (mode ``MODE_ACTIVE`` while it
controls: the figures count those samples). If it also publishes ``SlipControllerState``
on ``controller_state/<wheel>`` (one per answered sample), the record takes its internals
from there. A controller with a wall-clock watchdog should run on the simulator's clock
(``use_sim_time``) in lockstep: the run goes at the speed of the slowest process, not of
the wall clock.
"""
from __future__ import annotations

import gc
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Callable, Iterable, Mapping, Sequence

from moto_brake_ros.wire import WHEELS

DISCOVERY_TIMEOUT = 30.0


class HarnessError(RuntimeError):
    """The run could not be set up or did not finish; the message says why (with the
    processes' last output)."""


@dataclass
class RunResult:
    record: Any                # moto_brake_eval.closed_loop.RunRecord
    metrics: dict              # moto_brake_eval.metrics.evaluate(record)
    status: Any                # the simulator's final SimulatorStatus
    commands: dict = field(default_factory=dict)  # wheel -> {sample: BrakeTorqueCommand}
    logs: dict = field(default_factory=dict)      # process name -> its output


def executable(package: str, name: str, *arguments: str) -> list[str]:
    """The command line of an installed executable, found as ``ros2 run`` finds it."""
    from moto_brake_eval.processes import find_executable

    return [str(find_executable(package, name)), *arguments]


ControllerSpec = Sequence[str] | Callable[[Any], Any]


class _Taken:
    """Messages kept as DDS delivered them (raw bytes: a probe must keep up with a lockstep
    graph that does not wait for it), decoded when read."""

    def __init__(self, msg_type):
        self.msg_type, self.raw = msg_type, []

    def messages(self) -> list:
        from rclpy.serialization import deserialize_message

        return [deserialize_message(b, self.msg_type) for b in self.raw]


class BrakeHarness:
    """Runs scenarios in lockstep; ``log_dir`` keeps each process's output."""

    def __init__(self, log_dir: Path | None = None, namespace: str = "/moto"):
        self.log_dir = log_dir
        self.namespace = namespace.rstrip("/") or ""

    def run(self, scenario: str, controllers: Iterable[ControllerSpec],
            wheels: Sequence[str] = WHEELS, simulator: str = "process",
            simulator_parameters: Mapping[str, Any] | None = None,
            timeout: float = 300.0) -> RunResult:
        """Run ``scenario`` to its end against ``controllers``.

        ``controllers``: each a command line (a list of strings, e.g. from
        :func:`executable`), run as a process, or a callable ``f(context)`` returning an
        rclpy node (or several) made in ``context``, spun here. ``wheels``: the wheels
        whose commands the simulator waits for. ``simulator``: ``"process"`` or
        ``"in_process"``. ``simulator_parameters``: more simulator parameters.
        """
        import rclpy
        from rclpy.context import Context
        from rclpy.experimental import EventsExecutor

        from moto_brake_eval.processes import ProcessGroup

        if simulator not in ("process", "in_process"):
            raise ValueError(f"simulator = {simulator!r} must be 'process' or 'in_process'")
        bad = [w for w in wheels if w not in WHEELS]
        if bad or not wheels:
            raise ValueError(f"wheels = {list(wheels)} must name some of {WHEELS}")
        group = ProcessGroup(log_dir=self.log_dir)
        context = Context()
        rclpy.init(context=context)
        executor = EventsExecutor(context=context)
        nodes: list = []
        observer = None
        try:
            for spec in controllers:
                if callable(spec):
                    made = spec(context)
                    nodes += list(made) if isinstance(made, (list, tuple)) else [made]
                else:
                    argv = list(spec)
                    group.start(f"controller_{len(group.processes)}", argv)
            params = {"scenario": scenario, "mode": "lockstep", "autostart": False,
                      "extra_subscribers": 1, "controllers": list(wheels),
                      **(simulator_parameters or {})}
            if simulator == "process":
                from moto_brake_eval.launch import ros_arguments

                group.start_node("simulator", "moto_brake_sim", "simulator",
                                 ros_arguments(self.namespace or "/", "simulator", params))
            else:
                from rclpy.parameter import Parameter

                from moto_brake_sim.nodes.simulator import create_node

                nodes.append(create_node(context=context, namespace=self.namespace or "/",
                                         parameter_overrides=[Parameter(k, value=v)
                                                              for k, v in params.items()]))
            observer = _Observer(context, self.namespace, wheels)
            for n in (*nodes, observer.node):
                executor.add_node(n)
            return self._run(executor, nodes, observer, group, scenario, wheels, timeout)
        finally:
            group.stop_all()
            executor.shutdown(timeout_sec=1.0)
            # the next test of this process can lease the same domain: this run's
            # participant must be gone, or its TRANSIENT_LOCAL status (FINISHED) reaches
            # the next run's observer before that run has started
            for n in (*nodes, *(() if observer is None else (observer.node,))):
                n.destroy_node()
            context.try_shutdown()
            context.destroy()

    def _run(self, executor, nodes, observer, group, scenario, wheels, timeout) -> RunResult:
        from std_srvs.srv import Trigger

        from moto_brake_msgs.msg import SimulatorStatus

        def spin_until(predicate, limit, what):
            from moto_brake_ros import runner

            deadline = time.monotonic() + limit
            while not predicate():
                dead = [p for p in group.processes if not p.running]
                if dead:
                    raise HarnessError(f"{dead[0].name} exited with status "
                                       f"{dead[0].returncode} while waiting for {what}"
                                       + _tails(group))
                if time.monotonic() > deadline:
                    raise HarnessError(f"timed out after {limit:.0f} s waiting for {what}"
                                       + _tails(group))
                runner.spin_until(executor, predicate, min(0.5, limit), nodes=nodes)

        spin_until(observer.matched, DISCOVERY_TIMEOUT,
                   "the simulator and a brake_torque publisher of each wheel "
                   f"({', '.join(wheels)}) to be matched")
        client = observer.node.create_client(Trigger, f"{self.namespace}/simulator/start")
        spin_until(client.service_is_ready, DISCOVERY_TIMEOUT, "the simulator's ~/start")
        from moto_brake_ros.services import call_idempotent

        try:
            answer = call_idempotent(executor, client, Trigger.Request(), DISCOVERY_TIMEOUT,
                                     nodes=nodes)
        except TimeoutError as exc:
            raise HarnessError(f"the simulator did not answer ~/start: {exc}"
                               + _tails(group)) from None
        if not answer.success:
            raise HarnessError(f"the simulator refused to start: {answer.message}")
        # as the nodes' own executables do (moto_brake_ros.runner): a full collection of
        # the test session's garbage mid-run would stall the nodes spun here
        gc.collect()
        gc.freeze()
        try:
            spin_until(observer.finished, timeout, f"the run of {scenario} to finish")
        finally:
            gc.unfreeze()
        final = observer.status[-1]
        if final.state == SimulatorStatus.STATE_FAILED:
            raise HarnessError(f"the run failed: {final.message}" + _tails(group))
        spin_until(observer.complete, DISCOVERY_TIMEOUT, "the run's last samples")
        record, commands = observer.record(scenario)
        from moto_brake_eval.metrics import evaluate

        return RunResult(record, evaluate(record), final, commands,
                         {p.name: p.log() for p in group.processes})


class _Observer:
    """The harness's node: ground truth, commands, states and status of the run."""

    def __init__(self, context, namespace: str, wheels: Sequence[str]):
        from rclpy.node import Node
        from rosgraph_msgs.msg import Clock

        from moto_brake_msgs.msg import (BrakeTorqueCommand, SimulatorStatus,
                                         SlipControllerState, VehicleState)
        from moto_brake_ros.qos import (control_qos, controller_output_qos, observer_qos,
                                        status_qos)

        self.node = Node("moto_brake_testing_observer", context=context)
        self.wheels = tuple(wheels)
        self.status: list = []
        self.truth = _Taken(VehicleState)
        self.commands = {w: _Taken(BrakeTorqueCommand) for w in wheels}
        self.states = {w: _Taken(SlipControllerState) for w in wheels}
        # subscription -> [writers its reader has matched] (its matched events): the graph
        # shows a writer before the reader's side of the pair may have matched it, and a
        # VOLATILE reader gets nothing sent before that
        self._writers: dict[Any, list[int]] = {}
        ns = namespace

        def sub(msg_type, topic, callback, qos, raw=False):
            from rclpy.event_handler import SubscriptionEventCallbacks

            writers = [0]

            def matched(status):
                writers[0] = status.current_count

            made = self.node.create_subscription(
                msg_type, topic, callback, qos, raw=raw,
                event_callbacks=SubscriptionEventCallbacks(matched=matched))
            self._writers[made] = writers
            return made
        self._sub = sub
        self._command_type, self._namespace = BrakeTorqueCommand, ns
        self.truth_sub = sub(VehicleState, f"{ns}/vehicle_state", self.truth.raw.append,
                             observer_qos(), raw=True)
        # made once a wheel's command writer is in the graph (connect_commands)
        self.command_subs: dict[str, Any] = {}
        self.state_subs = {w: sub(SlipControllerState, f"{ns}/controller_state/{w}",
                                  self.states[w].raw.append, controller_output_qos(),
                                  raw=True)
                           for w in wheels}
        self.status_sub = sub(SimulatorStatus, f"{ns}/status", self.status.append, status_qos())
        # counted by the simulator as an observer of /clock (extra_subscribers)
        self.clock_sub = sub(Clock, "/clock", lambda _m: None, control_qos())
        self._done = (SimulatorStatus.STATE_FINISHED, SimulatorStatus.STATE_FAILED)

    def connect_commands(self) -> bool:
        """Subscribe each wheel's ``brake_torque`` once its writers are in the graph, with
        their durability (:func:`moto_brake_ros.qos.subscription_qos`); True when every
        wheel has its reader.

        DDS matches the two directions of a pair independently: this node's reader can be
        matched while the controller's writer has not matched it yet, and a writer sends
        nothing to a reader it has not matched. A TRANSIENT_LOCAL writer (ours:
        :func:`moto_brake_ros.qos.controller_output_qos`) sends what it kept once it does,
        to a TRANSIENT_LOCAL reader only; a VOLATILE writer's first commands can be lost
        on a busy machine, and :meth:`record` then says so."""
        from moto_brake_ros.qos import subscription_qos

        for w in self.wheels:
            if w in self.command_subs:
                continue
            topic = f"{self._namespace}/brake_torque/{w}"
            offered = [p.qos_profile for p in self.node.get_publishers_info_by_topic(topic)]
            if offered:
                self.command_subs[w] = self._sub(self._command_type, topic,
                                                 self.commands[w].raw.append,
                                                 subscription_qos(offered), raw=True)
        return len(self.command_subs) == len(self.wheels)

    def matched(self) -> bool:
        """The simulator's writers and each wheel's command writer are matched on this
        node's side (the simulator waits for its own side before it starts)."""
        if not self.connect_commands():
            return False
        subs = (self.truth_sub, self.status_sub, self.clock_sub, *self.command_subs.values())
        return all(self._writers[s][0] > 0 for s in subs)

    def finished(self) -> bool:
        return bool(self.status) and self.status[-1].state in self._done

    def publishes_state(self, wheel: str) -> bool:
        """The wheel's controller publishes SlipControllerState (the record's source)."""
        return bool(self.states[wheel].raw) or \
            self.state_subs[wheel].get_publisher_count() > 0

    def complete(self) -> bool:
        """The final state and every wheel's answer to the last sample sent are in: its
        command and, from a controller that publishes them, its state. Each stream comes
        from one reliable writer, in order, so its last message brings all before it; the
        streams of one controller are separate writers, and a command can come in before
        the state of the same sample does."""
        final = self.status[-1].sample
        if _last_sample(self.truth) < final:
            return False
        for w in self.wheels:
            if _last_sample(self.commands[w]) < final - 1:
                return False
            if self.publishes_state(w) and _last_sample(self.states[w]) < final - 1:
                return False
        return True

    def record(self, scenario: str):
        """The run's RunRecord (and each wheel's commands by sample)."""
        from moto_brake_eval.records import by_sample, record_from_messages
        from moto_brake_sim.scenario import load_scenario

        spec = load_scenario(scenario)
        truth = by_sample(self.truth.messages())
        commands = {w: by_sample(self.commands[w].messages()) for w in self.wheels}
        answers: dict[str, dict] = {}
        for i, w in enumerate(WHEELS):
            if w not in self.wheels:
                answers[w] = {}
                continue
            states = by_sample(self.states[w].messages())
            profile = spec.setpoint_r if i else spec.setpoint_f
            # a controller that publishes no state: the record from its commands and the
            # scenario's set-point (what the simulator sent for that sample)
            answers[w] = states or {k: _state_from_command(c, profile(k * spec.dt))
                                    for k, c in commands[w].items()}
        for what, streams in (("command", commands), ("state", answers)):
            # a row needs truth and both answers: a sample left out would change the
            # figures silently
            missing = [(w, k) for w in self.wheels for k in truth
                       if k < max(truth) and k not in streams[w]]
            if missing:
                raise HarnessError(f"{len(missing)} samples without a {what}, the first "
                                   f"{missing[0][1]} of the {missing[0][0]} wheel: the "
                                   "observer lost messages (a VOLATILE writer sends nothing "
                                   "to a reader it has not matched yet: offer "
                                   "TRANSIENT_LOCAL, docs/ros-interface.md)")
        record = record_from_messages(truth, answers["front"], answers["rear"], spec.dt,
                                      scenario=spec.name)
        return record, commands


def _last_sample(taken: _Taken) -> int:
    """The sample of the last message taken (-1: none yet)."""
    from rclpy.serialization import deserialize_message

    return deserialize_message(taken.raw[-1], taken.msg_type).sample if taken.raw else -1


def _state_from_command(command, setpoint: float):
    """What a SlipControllerState would say, from a command alone (internals unknown)."""
    nan = math.nan
    return SimpleNamespace(sample=command.sample, slip=nan, slip_setpoint=setpoint,
                           sliding_variable=nan, sliding_variable_rate=nan,
                           torque=command.torque, mode=command.mode, phase=0, region=0,
                           z_max=nan, alpha=nan, gain=nan)


def _tails(group) -> str:
    out = [f"\n--- {p.name} (exit {p.returncode}):\n{p.log()[-1500:]}"
           for p in group.processes if p.log()]
    return "".join(out)
