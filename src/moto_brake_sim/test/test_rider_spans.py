"""The scenario's rider demand as spans: every sample of a run is covered by exactly the
span the simulator sent, whose torque is the offline loop's demand for that sample."""
import math

from moto_brake_sim.scenario import Profile, load_scenario
from moto_brake_sim.setpoint_spans import RiderSpan, RiderSpans
from moto_brake_sim.simulation import Simulation


def test_rider_spans_cover_every_sample_with_its_demand():
    # a step at sample 0 -> 1 (the span of sample 0 alone) and later steps, rear constant
    scen = load_scenario("emergency_dry_asphalt").replace(
        t_max=0.5, rider_f=Profile((0.0, 0.001, 0.2, 0.35), (0.0, 300.0, 900.0, 250.0)),
        rider_r=Profile.constant(150.0))
    sim = Simulation(scen)
    spans = RiderSpans(sim)
    sent = []
    while not sim.done:
        s = sim.sample()
        due = spans.due(s.k, (s.rider_f, s.rider_r))
        sent += due
        for wheel, demand in enumerate((s.rider_f, s.rider_r)):
            # the newest span of that wheel covering k: what a controller pairs with k
            span = next(x for x in reversed(sent)
                        if x.wheel == wheel and x.sample <= s.k <= x.last_sample)
            assert span.torque == demand, (s.k, wheel)
        sim.advance(0.0, 0.0)
    front = [(x.sample, x.last_sample, x.torque) for x in sent if x.wheel == 0]
    assert front == [(0, 0, 0.0), (1, 199, 300.0), (200, 349, 900.0), (350, 500, 250.0)]
    assert [x for x in sent if x.wheel == 1] == [RiderSpan(1, 0, 500, 150.0)]


def test_a_wheel_without_a_rider_profile_gets_one_nan_span():
    scen = load_scenario("emergency_dry_asphalt").replace(
        t_max=0.2, rider_f=Profile.constant(400.0), rider_r=None)
    sim = Simulation(scen)
    s = sim.sample()
    (front, rear) = RiderSpans(sim).due(0, (s.rider_f, s.rider_r))
    assert (front.sample, front.last_sample, front.torque) == (0, 200, 400.0)
    assert (rear.sample, rear.last_sample) == (0, 200) and math.isnan(rear.torque)
