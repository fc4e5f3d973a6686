"""Read what ``replay-check`` needs from a bag: per wheel, the controller's configuration(s),
its inputs per sample and the command it sent (see :mod:`moto_brake_control.replay`)."""
from __future__ import annotations

import math
import sys

from pathlib import Path
from typing import Any, Mapping

from moto_brake_control.config import ControllerConfig
from moto_brake_control.input_check import rider_demand, rider_for
from moto_brake_control.replay import (Divergence, RecordedSample, config_from_document,
                                       estimation_from_document, first_divergence)
from moto_brake_ros.topics import RIDER_DEMAND, RIDER_PROFILE


class ReplayError(ValueError):
    """The bag lacks what a replay needs; the message says what."""


def check_bag(bag: Path | str, wheels=("front", "rear"), overrides: Mapping | None = None,
              namespace: str = "/moto", partial: bool = False
              ) -> tuple[dict[str, tuple[Divergence | None, int]], tuple[str, ...]]:
    """Per wheel the first divergence (None: identical) and the commands matched, plus why
    the bag is not a whole run (a BagError unless ``partial``; see
    :func:`moto_brake_eval.evaluation.unfinished_run`)."""
    from moto_brake_eval.bag.reader import bag_info, read_messages
    from moto_brake_eval.evaluation import refuse_partial, unfinished_run

    info = bag_info(bag, verify=True)
    reasons = refuse_partial(bag, list(info.problems), partial)
    present = {t.name for t in info.topics}
    status_topic = f"{namespace}/status"
    statuses = ([m.message for m in read_messages(bag, [status_topic], partial=True)]
                if status_topic in present else [])
    reasons += refuse_partial(bag, unfinished_run(info, statuses, namespace), partial)
    topics = {f"{namespace}/wheel_speeds", f"{namespace}/vehicle_speed"}
    for wheel in wheels:
        topics |= {f"{namespace}/slip_setpoint/{wheel}", f"{namespace}/brake_torque/{wheel}",
                   f"{namespace}/controller_config/{wheel}"}
    missing = sorted(topics - present)
    if missing:
        raise ReplayError(f"{bag}: replay needs topics {', '.join(missing)}, which the bag "
                          "does not hold (record the whole /moto namespace)")
    imu_topic = f"{namespace}/imu"
    if imu_topic in present:
        topics.add(imu_topic)
    # the rider's demand, where the run had one (docs/ros-interface.md, "The rider's demand")
    topics |= present & {f"{namespace}/{kind}/{w}" for kind in (RIDER_PROFILE, RIDER_DEMAND)
                         for w in wheels}
    wheel_speeds, vehicle_speeds, imu_stamps = {}, {}, {}
    spans: dict[str, list] = {w: [] for w in wheels}           # (first, last, slip) in arrival order
    commands: dict[str, dict] = {w: {} for w in wheels}
    configs: dict[str, list] = {w: [] for w in wheels}         # (first sample after it, document)
    riders: dict[str, list] = {w: [] for w in wheels}          # scenario's (first, last, torque)
    external: dict[str, list] = {w: [] for w in wheels}        # (first sample after it, demand)
    last_sample = -1
    for item in read_messages(bag, topics=sorted(topics), partial=True):
        name = item.topic[len(namespace) + 1:]
        msg: Any = item.message  # a decoded message of any of the topics
        if name == "wheel_speeds":
            wheel_speeds[msg.sample] = msg
            last_sample = max(last_sample, msg.sample)
        elif name == "vehicle_speed":
            vehicle_speeds[msg.sample] = msg
        elif name == "imu":
            stamp = msg.header.stamp
            imu_stamps[(int(stamp.sec), int(stamp.nanosec))] = msg
        else:
            kind, wheel = name.rsplit("/", 1)
            if kind == "slip_setpoint":
                # bags from before set-point spans carry one set-point per sample
                last = getattr(msg, "last_sample", msg.sample)
                if msg.sample == 0 and last == 0:
                    # no span (a person's set-point): from the samples after its arrival
                    # on, as near as the recording's order tells (SlipSetpoint.msg)
                    spans[wheel].append((last_sample + 1, sys.maxsize, msg.slip))
                else:
                    spans[wheel].append((msg.sample, max(msg.sample, last), msg.slip))
            elif kind == "brake_torque":
                commands[wheel][msg.sample] = msg
            elif kind == RIDER_PROFILE:
                riders[wheel].append((msg.sample, max(msg.sample, msg.last_sample),
                                      rider_demand(msg.torque)))
            elif kind == RIDER_DEMAND:
                # not paired with samples: from the samples after its arrival on, as near
                # as the recording's order tells
                external[wheel].append((last_sample + 1, rider_demand(msg.data)))
            else:
                configs[wheel].append((last_sample + 1, msg.data))
    # a set-point holds for the samples its message names; a later one takes over
    setpoints: dict[str, dict] = {w: {} for w in wheels}
    for wheel in wheels:
        for first, last, slip in spans[wheel]:
            for k in range(first, min(last, last_sample) + 1):
                setpoints[wheel][k] = slip
    demands = {w: _demands(riders[w], external[w], last_sample) for w in wheels}
    results = {}
    for wheel in wheels:
        if not configs[wheel]:
            raise ReplayError(f"{bag}: no {namespace}/controller_config/{wheel} message")
        try:
            base, cfg_wheel, radius = config_from_document(configs[wheel][0][1], overrides)
            retunes: dict[int, ControllerConfig] = {
                k: config_from_document(text, overrides)[0] for k, text in configs[wheel][1:]}
        except ValueError as exc:
            raise ReplayError(f"{bag}: controller_config/{wheel}: {exc}") from None
        estimation = estimation_from_document(configs[wheel][0][1])
        if estimation is not None and not imu_stamps:
            raise ReplayError(f"{bag}: the {wheel} controller ran the estimators: replay "
                              f"needs {imu_topic}, which the bag does not hold")
        imus = _imu_by_sample(imu_stamps, base.dt) if estimation is not None else {}
        estimated = estimation is not None and estimation[0] == "estimated"
        other = "rear" if wheel == "front" else "front"
        samples = []
        for k in sorted(commands[wheel]):
            ws, vs = wheel_speeds.get(k), vehicle_speeds.get(k)
            if ws is None or (vs is None and not estimated) or k not in setpoints[wheel] or \
                    (estimation is not None and k not in imus):
                raise ReplayError(f"{bag}: the inputs of sample {k} ({wheel}) are incomplete")
            w_valid = bool(getattr(ws, f"{wheel}_valid"))
            v, v_valid = (vs.speed, bool(vs.valid)) if vs is not None else (math.nan, False)
            samples.append(RecordedSample(
                k, getattr(ws, wheel), v, setpoints[wheel][k], w_valid and v_valid,
                commands[wheel][k].torque, w_valid, getattr(ws, other),
                bool(getattr(ws, f"{other}_valid")), imus.get(k), v_valid,
                demands[wheel].get(k, math.nan)))
        results[wheel] = first_divergence(base, cfg_wheel, radius, samples, retunes=retunes,
                                          estimation=estimation)
    return results, reasons


def _demands(scenario: list, external: list, last_sample: int) -> dict[int, float]:
    """``{k: demand}`` the controller applied: the scenario's spans (a later one takes
    over), under an external rider's latest demand while it carries one."""
    by_sample: dict[int, float] = {}
    for first, last, torque in scenario:
        for k in range(first, min(last, last_sample) + 1):
            by_sample[k] = torque
    for i, (first, demand) in enumerate(external):
        end = external[i + 1][0] if i + 1 < len(external) else last_sample + 1
        for k in range(first, end):
            by_sample[k] = rider_for(demand, by_sample.get(k, math.nan))
    return by_sample


def _imu_by_sample(by_stamp: dict, dt: float) -> dict[int, tuple]:
    """``{k: (ax, az, q, valid)}`` of the recorded IMU messages (:mod:`moto_brake_ros.imu`)."""
    from moto_brake_ros import imu

    codec = imu.codec()
    return {imu.sample_index(sec, nanosec, dt): imu.read_imu(codec.values(msg))
            for (sec, nanosec), msg in by_stamp.items()}
