"""The simulator's per-sample messages: the tuples its codecs encode read back through
rclpy's own deserializer as the sample's values (no node, no graph)."""
from rclpy.serialization import deserialize_message

from moto_brake_msgs.msg import SlipSetpoint, VehicleSpeed, WheelSpeeds
from moto_brake_ros.frames import BASE_FRAME
from moto_brake_ros.wire import FlatCodec
from moto_brake_sim.nodes.messages import (VEHICLE_SPEED_FIELDS, WHEEL_SPEEDS_FIELDS,
                                           fill_setpoint, stamp, vehicle_speed_values,
                                           wheel_speeds_values)
from moto_brake_sim.setpoint_spans import SetpointSpan
from moto_brake_sim.simulation import SensorSample

SAMPLE = SensorSample(k=1234, t=1.234, w_f=101.5, w_r=99.25, v=31.75, valid_f=True,
                      valid_r=False, valid_v=True, setpoint_f=0.1, setpoint_r=0.15)


def test_the_sensor_messages_carry_the_sample():
    at = stamp(SAMPLE.t)
    speed = deserialize_message(
        FlatCodec(VehicleSpeed, VEHICLE_SPEED_FIELDS).encode(
            vehicle_speed_values(at.sec, at.nanosec, SAMPLE)), VehicleSpeed)
    assert (speed.header.stamp, speed.header.frame_id) == (at, BASE_FRAME)
    assert (speed.sample, speed.speed, speed.valid) == (1234, 31.75, True)
    wheels = deserialize_message(
        FlatCodec(WheelSpeeds, WHEEL_SPEEDS_FIELDS).encode(
            wheel_speeds_values(at.sec, at.nanosec, SAMPLE)), WheelSpeeds)
    assert (wheels.sample, wheels.front, wheels.rear) == (1234, 101.5, 99.25)
    assert (wheels.front_valid, wheels.rear_valid) == (True, False)
    assert wheels.header.stamp == at


def test_a_setpoint_message_names_the_samples_it_holds_for():
    msg = SlipSetpoint(wheel=1)
    fill_setpoint(msg, SetpointSpan(wheel=1, sample=600, last_sample=1199, slip=0.15),
                  stamp(0.6))
    assert (msg.wheel, msg.sample, msg.last_sample, msg.slip) == (1, 600, 1199, 0.15)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (0, 600_000_000)
