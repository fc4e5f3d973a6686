"""``pi_slip_controller``: one wheel's PI slip controller as a ROS 2 node (rclpy and
moto_brake_msgs only, as a user writes it).

Subscribes ``wheel_speeds``, ``vehicle_speed`` and ``slip_setpoint/<wheel>``; answers every
sample k, once it has both speeds of k, with a ``BrakeTorqueCommand`` on
``brake_torque/<wheel>`` carrying k (what a lockstep simulator waits for). Parameters:
``wheel`` (front | rear), ``wheel_radius`` [m], ``kp``, ``ki``, ``t_max``, ``dt``.
"""
from __future__ import annotations

import signal
import sys

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from moto_brake_msgs.msg import BrakeTorqueCommand, SlipSetpoint, VehicleSpeed, WheelSpeeds
from pi_slip_controller.law import PiSlipLaw

WHEELS = ("front", "rear")


class PiSlipControllerNode(Node):
    def __init__(self, **kwargs):
        kwargs.setdefault("namespace", "/moto")
        wheel = kwargs.pop("wheel", None)
        super().__init__(f"pi_slip_controller_{wheel}" if wheel else "pi_slip_controller",
                         **kwargs)
        self.wheel = self.declare_parameter("wheel", wheel or "front").value
        if self.wheel not in WHEELS:
            raise ValueError(f"parameter wheel = {self.wheel!r} must be front or rear")
        radius = self.declare_parameter("wheel_radius", 0.0).value
        if not radius > 0.0:
            raise ValueError(f"parameter wheel_radius = {radius!r} must be > 0 [m]")
        self.law = PiSlipLaw(kp=self.declare_parameter("kp", 5000.0).value,
                             ki=self.declare_parameter("ki", 100000.0).value,
                             dt=self.declare_parameter("dt", 0.001).value,
                             wheel_radius=radius,
                             t_max=self.declare_parameter("t_max", 2500.0).value)
        self.setpoint = 0.0
        self.vehicle_speeds: dict[int, float] = {}
        self.wheel_speeds: dict[int, tuple] = {}
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        # TRANSIENT_LOCAL: a recorder or the test harness whose reader this writer matches
        # only after the run began (DDS matches the two ends on their own) still gets the
        # first commands
        kept = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pub = self.create_publisher(BrakeTorqueCommand, f"brake_torque/{self.wheel}", kept)
        self.create_subscription(WheelSpeeds, "wheel_speeds", self.on_wheel_speeds, qos)
        self.create_subscription(VehicleSpeed, "vehicle_speed", self.on_vehicle_speed, qos)
        self.create_subscription(SlipSetpoint, f"slip_setpoint/{self.wheel}",
                                 self.on_setpoint, qos)

    def on_setpoint(self, msg: SlipSetpoint) -> None:
        self.setpoint = msg.slip

    def on_vehicle_speed(self, msg: VehicleSpeed) -> None:
        self.vehicle_speeds[msg.sample] = msg.speed
        self.answer(msg.sample)

    def on_wheel_speeds(self, msg: WheelSpeeds) -> None:
        speed = msg.front if self.wheel == "front" else msg.rear
        self.wheel_speeds[msg.sample] = (speed, msg.header.stamp)
        self.answer(msg.sample)

    def answer(self, k: int) -> None:
        if k not in self.vehicle_speeds or k not in self.wheel_speeds:
            return
        speed, stamp = self.wheel_speeds.pop(k)
        torque, active = self.law.step(speed, self.vehicle_speeds.pop(k), self.setpoint)
        # drop what can no longer pair (a sample whose partner was lost)
        for old in [j for j in self.wheel_speeds if j < k]:
            del self.wheel_speeds[old]
        for old in [j for j in self.vehicle_speeds if j < k]:
            del self.vehicle_speeds[old]
        cmd = BrakeTorqueCommand(sample=k, wheel=WHEELS.index(self.wheel), torque=torque,
                                 mode=BrakeTorqueCommand.MODE_ACTIVE if active
                                 else BrakeTorqueCommand.MODE_CUTOUT)
        cmd.header.stamp = stamp
        cmd.header.frame_id = f"{self.wheel}_wheel"
        self.pub.publish(cmd)


def main(argv=None) -> int:
    # Our own SIGINT/SIGTERM handling: rclpy's shuts the context down under a running spin,
    # which then ends in KeyboardInterrupt, ExternalShutdownException or an RCLError
    # ("context is not valid") depending on where it was; a flag ends the spin cleanly.
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, _frame: stop.append(signum))
    try:
        node = PiSlipControllerNode()
    except ValueError as exc:
        print(f"pi_slip_controller: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while not stop:
            executor.spin_once(timeout_sec=0.1)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
