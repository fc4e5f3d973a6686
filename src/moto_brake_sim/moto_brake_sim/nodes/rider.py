"""The scenario's rider demand on the wire: ``rider_profile/<wheel>`` (RiderDemand).

A scenario with a ``rider:`` profile (either wheel) makes the simulator publish it as
spans (:class:`moto_brake_sim.setpoint_spans.RiderSpans`: one message where a wheel's
demand changes, naming the samples it holds for; a wheel without a profile gets one NaN
span, no rider), each before the sample it starts with, on the control QoS. A controller
with ``sync_rider`` pairs them with its samples by index, as it pairs the set-points, so a
lockstep (or realtime) run gives the controller, for sample k, the demand the offline loop
uses for sample k (``SensorSample.rider_f/_r``). A scenario without one publishes nothing
and asks nothing of the graph: the controllers then take only an external rider
(``rider_demand/<wheel>``, std_msgs/Float64).

Before the start the simulator also waits for every expected controller to subscribe its
wheel's topic (a span sent before the match would be lost, and a controller with
``sync_rider`` would wait for it).
"""
from __future__ import annotations

from moto_brake_msgs.msg import RiderDemand
from moto_brake_ros.frames import wheel_frame
from moto_brake_ros.intra import make_publisher
from moto_brake_ros.topics import RIDER_PROFILE, per_wheel
from moto_brake_ros.wire import WHEELS
from moto_brake_sim.setpoint_spans import RiderSpans


def topic(wheel: str) -> str:
    """The topic of ``wheel``'s scenario demand, relative to the namespace."""
    return per_wheel(RIDER_PROFILE, wheel)


def has_rider(scenario) -> bool:
    """The scenario has a ``rider:`` profile on either wheel."""
    return scenario.rider_f is not None or scenario.rider_r is not None


class RiderPublication:
    """The simulator's rider-demand publishers (none for a scenario without a rider)."""

    def __init__(self, node, intra, scenario, qos) -> None:
        self.active = has_rider(scenario)
        self.spans = RiderSpans()
        self.pubs = [make_publisher(node, intra, RiderDemand, topic(w), qos)
                     for w in WHEELS] if self.active else []
        self._msgs = [RiderDemand(wheel=i) for i in range(len(WHEELS))]
        for i, w in enumerate(WHEELS):
            self._msgs[i].header.frame_id = wheel_frame(w)

    def reset(self, sim) -> None:
        """A new run of ``sim``: its first sample sends both wheels' spans."""
        self.spans.reset(sim)

    def matched(self) -> None:
        """A controller that joined (or came back) gets the span in force again."""
        for i, pub in enumerate(self.pubs):
            self.spans.matched(i, pub.matches)

    def publish(self, sample, at) -> list:
        """Send the spans due with ``sample`` (a SensorSample), stamped ``at``, before the
        sample's own messages go out; returns them."""
        if not self.active:
            return []
        spans = self.spans.due(sample.k, (sample.rider_f, sample.rider_r))
        self.send(spans, at)
        return spans

    def send(self, spans, at) -> None:
        """Send ``spans`` (RiderSpan), stamped ``at`` (again: the start handshake)."""
        for span in spans:
            msg = self._msgs[span.wheel]
            msg.header.stamp = at
            msg.sample, msg.last_sample, msg.torque = span.sample, span.last_sample, span.torque
            self.pubs[span.wheel].publish(msg)

    def missing(self, expected) -> str:
        """What the start still waits for ('' when nothing): a subscriber of each expected
        controller's wheel."""
        for i, pub in enumerate(self.pubs):
            if expected[i] and pub.get_subscription_count() < 1:
                return f"a {topic(WHEELS[i])} subscriber (the scenario has a rider: profile)"
        return ""
