"""QoS of the moto-brake topics (documented in the README's topic table).

Control traffic (sensor samples, set-points, commands, controller state, ground truth) is
RELIABLE / VOLATILE / KEEP_LAST: in lockstep a lost sample would stall the loop for a
timeout, and a recorder must see every sample. A lockstep run does not wait for its
observers, so a reliable writer keeps what a descheduled reader (a recorder, a test probe)
has not acknowledged yet for as deep as its history and drops older ones: every topic has
the deepest history KEEP_LAST takes here (5000 samples, seconds of a loaded run).
"""
from __future__ import annotations

CONTROL_DEPTH = 5000  # the most KEEP_LAST takes here


def control_qos():
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=CONTROL_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def observer_qos():
    """What only observers read (ground truth, controller state): as :func:`control_qos`."""
    return control_qos()


def controller_output_qos():
    """What a controller publishes per sample (``brake_torque``, ``controller_state``): as
    :func:`observer_qos`, TRANSIENT_LOCAL.

    A reader that is matched on its side when the run starts may not be matched yet on the
    controller's side (DDS matches the two directions independently): a VOLATILE writer
    never sends it the samples of that moment, a TRANSIENT_LOCAL one sends them (its last
    ``CONTROL_DEPTH``) when the match completes, so an observer (a recorder, a test probe)
    that was there before the run gets all of it. (A recorder of a lockstep run on a busy
    core lost the first 367 of 3605 commands to a volatile ``brake_torque`` writer.) The
    simulator's own VOLATILE reader of the commands gets no history: only live samples."""
    from rclpy.qos import DurabilityPolicy

    qos = observer_qos()
    qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def status_qos():
    """Simulator status: the last one is kept for late joiners (TRANSIENT_LOCAL, depth 1)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def progress_qos():
    """Observer progress (ObserverProgress): reliable, volatile, a few reports deep, so the
    reports of several observers do not overwrite each other before the simulator takes
    them."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def subscription_qos(offered):
    """A reader's QoS that matches every offered writer profile (what rosbag2's recorder
    adapts to): RELIABLE if every writer is, TRANSIENT_LOCAL if every writer is (then a
    writer that completes its side of the match late still sends what it has kept), as deep
    as KEEP_LAST takes."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
    latched = bool(offered) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL
                                    for q in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=CONTROL_DEPTH,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
