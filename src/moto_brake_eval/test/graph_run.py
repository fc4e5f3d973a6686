"""Run a scenario through the ROS graph and collect what it published into a RunRecord.

Shared by the lockstep/realtime integration tests: ``collect`` subscribes ground truth,
both controller states and the simulator status; ``run_in_process`` composes the three
nodes in one EventsExecutor (the ``graph`` executable's composition).
"""
from __future__ import annotations

import copy
import gc

from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import String

from moto_brake_msgs.msg import SimulatorStatus, SlipControllerState, VehicleState

from moto_brake_eval.records import by_sample, record_from_messages
from moto_brake_ros.testing import spin_until
from moto_brake_ros.intra import make_subscription
from moto_brake_ros.qos import control_qos, controller_output_qos, status_qos

DONE = (SimulatorStatus.STATE_FINISHED, SimulatorStatus.STATE_FAILED)


class Taken:
    """Messages kept as the bytes DDS delivered, deserialized when read (a list to read)."""

    def __init__(self, msg_type):
        self.msg_type = msg_type
        self.raw: list[bytes] = []
        self._decoded: dict[int, object] = {}

    def append(self, data: bytes) -> None:
        self.raw.append(data)

    def __len__(self) -> int:
        return len(self.raw)

    def __getitem__(self, i):
        from rclpy.serialization import deserialize_message

        if isinstance(i, slice):
            return [self[j] for j in range(len(self.raw))[i]]
        i = range(len(self.raw))[i]
        if i not in self._decoded:
            self._decoded[i] = deserialize_message(self.raw[i], self.msg_type)
        return self._decoded[i]

    def __iter__(self):
        return (self[i] for i in range(len(self.raw)))


# A lockstep graph does not wait for its observers: the probe takes raw (a few us a
# message, against ~20 us for rclpy's conversion of a VehicleState) with the deepest queue
# DDS allows, so that it keeps up with three processes at 2-3x real time.
PROBE_DEPTH = 5000


class Collector:
    """Subscriptions of a test node that keep every sample of a run."""

    def __init__(self, node, namespace: str = "/moto", intra=None):
        """With ``intra`` (the bus of an in-process graph) the controller states come by
        local delivery, copied (a local callback must not keep the message)."""
        self.node = node
        self.status = []
        qos = control_qos()
        topics = ((VehicleState, f"{namespace}/vehicle_state"),
                  (SlipControllerState, f"{namespace}/controller_state/front"),
                  (SlipControllerState, f"{namespace}/controller_state/rear"))
        if intra is not None:
            self.truth, self.front, self.rear = [], [], []
            self.subs = [make_subscription(node, intra, msg_type, topic,
                                           lambda m, store=store: store.append(
                                               copy.deepcopy(m)), qos)
                         for (msg_type, topic), store in zip(topics, (self.truth, self.front,
                                                                       self.rear))]
        else:
            # the controller states with the controllers' durability: a state writer that
            # matches us only after the run began still sends its first samples
            qos.depth = PROBE_DEPTH
            latched = controller_output_qos()
            latched.depth = PROBE_DEPTH
            self.truth, self.front, self.rear = (Taken(t) for t, _ in topics)
            self.subs = [node.create_subscription(msg_type, topic, store.append, q, raw=True)
                         for (msg_type, topic), store, q in zip(
                             topics, (self.truth, self.front, self.rear), (qos, latched, latched))]
        self.clock: list = []
        self.subs += [
            node.create_subscription(SimulatorStatus, f"{namespace}/status",
                                     self.status.append, status_qos()),
            # counted, as a recorder would (the simulator waits for its observers' /clock)
            node.create_subscription(ClockMsg, "/clock", lambda m: self.clock.append(m.clock),
                                     control_qos()),
        ]

        # The controllers' latched configurations: once both came in, their participants and
        # ours have matched endpoints both ways, not only as seen from here.
        self.configs = {}
        for wheel in ("front", "rear"):
            self.subs.append(node.create_subscription(
                String, f"{namespace}/controller_config/{wheel}",
                lambda m, w=wheel: self.configs.__setitem__(w, m.data), status_qos()))

    def matched(self) -> bool:
        return all(s.get_publisher_count() > 0 for s in self.subs) and len(self.configs) == 2

    def finished(self) -> bool:
        return bool(self.status) and self.status[-1].state in DONE

    def complete(self) -> bool:
        """Every sample of a finished run is in (the states trail the final status)."""
        if not self.finished():
            return False
        final = self.status[-1].sample  # the state after the last command
        if not self.truth or self.truth[-1].sample < final:
            return False
        # the controllers answer what went out: the sample before the final state, or an
        # earlier one when a realtime run caught up several periods in its last tick
        sent = [m.sample for m in self.truth[-3:] if m.sample < final]
        last = max(sent) if sent else final - 1
        return all(s and s[-1].sample >= last for s in (self.front, self.rear))

    def record(self, dt: float, **meta):
        return record_from_messages(by_sample(self.truth), by_sample(self.front),
                                    by_sample(self.rear), dt, **meta)


def run_composed(context, scenario: str, controller: str, mode: str = "lockstep",
                 timeout: float = 300.0, simulator_overrides=(), stall=None):
    """Compose the graph in one process (the ``graph`` executable's nodes), run the scenario
    to its end with a probe collecting every sample; returns (simulator, collector, wall s).
    ``simulator_overrides``: more simulator parameters (rclpy Parameters). ``stall``:
    (sample, seconds): once the run reached that sample, the process stops for that long
    (a callback that blocks the executor, as a descheduled process would)."""
    import time

    from rclpy.clock import Clock, ClockType
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from moto_brake_eval.nodes.graph import compose

    nodes = compose(context, scenario, controller, mode=mode,
                    simulator_overrides=[Parameter("autostart", value=False),
                                         *simulator_overrides])
    sim = nodes[0]
    probe = Node(f"{mode}_probe", context=context)
    collector = Collector(probe, intra=sim.intra)
    if stall is not None:
        stalled = []

        def stall_once():
            if not stalled and sim.sim.k >= stall[0]:
                stalled.append(sim.sim.k)
                time.sleep(stall[1])  # the stall itself, not a wait for anything

        probe.create_timer(0.001, stall_once, clock=Clock(clock_type=ClockType.STEADY_TIME))
    executor = EventsExecutor(context=context)
    for n in (*nodes, probe):
        executor.add_node(n)
    try:
        spin_until(executor, lambda: collector.matched() and sim.graph_ready(), 20,
                   "the graph to be matched", nodes=nodes)
        # as the executables do (runner.run_nodes): a full collection of the test session's
        # garbage mid-run stalls a realtime loop for tens of milliseconds
        gc.collect()
        gc.freeze()
        sim.start()
        wall0 = time.monotonic()
        spin_until(executor, collector.finished, timeout, "the run to finish", nodes=nodes)
        wall = time.monotonic() - wall0
        spin_until(executor, collector.complete, 10, "the last samples", nodes=nodes)
        return sim, collector, wall
    finally:
        gc.unfreeze()
        executor.shutdown(timeout_sec=1.0)
        for n in (*nodes, probe):
            n.destroy_node()
