"""Fuzz: random and truncated CDR and random field values on every topic the controller
subscribes to (wheel_speeds, vehicle_speed, its set-point, the simulator's status). The node
never raises (a raise would end the spin here), counts and flags what it refused, and
answers the next good samples. Deterministic seed; waits on answers, no sleeps."""
import math
import random

from rclpy.serialization import serialize_message

from moto_brake_msgs.msg import BrakeTorqueCommand, SimulatorStatus, SlipSetpoint, VehicleSpeed, WheelSpeeds
from moto_brake_ros.qos import status_qos
from moto_brake_ros.testing import spin_until, wait_for_subscribers
from moto_brake_ros.wire import DecodeError, FlatCodec
from test_controller_node import Driver

EDGE_SAMPLES = (0, 2**62, 2**64 - 1, 2**53 + 1)
EDGE_FLOATS = (math.nan, math.inf, -math.inf, -1.0, 5.0, 1e308, -0.0)


def _hostile(rng, msg_type):
    """Undecodable bytes (truncated or random) and messages with edge field values."""
    codec = FlatCodec(msg_type)
    good = serialize_message(msg_type())
    out = [good[:rng.randrange(len(good))] for _ in range(20)]
    out += [bytes(rng.randrange(256) for _ in range(rng.randrange(1, 15))) for _ in range(20)]
    for _ in range(40):
        values = list(codec.values(msg_type()))
        for i, name in enumerate(codec.fields[3:], start=3):
            current = values[i]
            if isinstance(current, bool):
                values[i] = rng.random() < 0.5
            elif isinstance(current, int):
                values[i] = rng.choice(EDGE_SAMPLES) if name in ("sample", "last_sample") \
                    else rng.randrange(256)
            else:
                values[i] = rng.choice(EDGE_FLOATS)
        out.append(codec.encode(values))
    return out


def test_a_fuzzed_controller_keeps_answering(rclpy_context):
    driver = Driver(rclpy_context)
    try:
        rng = random.Random(1818)
        status_pub = driver.node.create_publisher(SimulatorStatus, "/moto/status",
                                                  status_qos())
        wait_for_subscribers(driver.executor, status_pub)
        pubs = ((driver.ws, WheelSpeeds), (driver.vs, VehicleSpeed), (driver.sp, SlipSetpoint))
        undecodable = 0
        for _round in range(3):
            for pub, msg_type in pubs:
                codec = FlatCodec(msg_type)
                for data in _hostile(rng, msg_type):
                    pub.publish(data)  # raw bytes, as any DDS writer could send them
                    try:
                        codec.decode(data)
                    except DecodeError:
                        undecodable += 1  # (a truncation into the end padding decodes)
        # the status is latched, depth 1: one message of it
        status_pub.publish(bytes(rng.randrange(256) for _ in range(9)))
        undecodable += 1
        ctrl = driver.ctrl
        assert undecodable > 300
        # every undecodable message is refused
        spin_until(driver.executor, lambda: ctrl._reject.count >= undecodable, 30, "the refusals")
        # The fuzz's only index a run can have is 0 (the others are above MAX_SAMPLE).
        # Whether its sample-0 messages completed a sample depends on how DDS interleaved
        # the three topics, so the good samples go on from 1: new either way.
        driver.k = 1
        answers = [driver.send() for _ in range(20)]
        assert [a.sample for a in answers] == list(range(1, 21))
        assert all(math.isfinite(a.torque) and a.mode == BrakeTorqueCommand.MODE_ACTIVE for a in answers)
        # counted and flagged in the state: the refusals show once, then the flag clears
        assert answers[-1].rejected_messages == ctrl._reject.count + ctrl.sync.rejected
        assert answers[-1].rejected_messages > undecodable
        assert any(m.fault_flags & m.FAULT_REJECTED for m in driver.states)
        assert not answers[-1].fault_flags & answers[-1].FAULT_REJECTED
    finally:
        driver.close()
