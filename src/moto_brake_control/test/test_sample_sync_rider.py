"""The scenario's rider demand pairs with the samples by index (``sync_rider``), whatever
order DDS delivers the topics in; an external rider's demand wins while it carries one."""
import math

from moto_brake_control.input_check import rider_demand, rider_for
from moto_brake_control.sample_sync import SampleAssembler


def _sample(sync, k, setpoint=True):
    """Wheel, vehicle (and set-point span of k alone) of sample k; the answer, if any."""
    out = sync.wheel(k, k * 1_000_000, 90.0 - k, True) or sync.vehicle(k, 27.0, True)
    if setpoint and out is None:
        out = sync.setpoint(k, 0.1, k)
    return out


def test_a_sample_waits_for_the_demand_that_covers_it_in_any_arrival_order():
    sync = SampleAssembler(sync_setpoint=True, sync_rider=True)
    assert sync.setpoint(0, 0.1, 100) is None
    # sample 0: sensors before the demand, then the span 0..2
    assert sync.wheel(0, 0, 90.0, True) is None and sync.vehicle(0, 27.0, True) is None
    ready = sync.rider(0, 300.0, 2)
    assert (ready.sample, ready.rider) == (0, 300.0)
    assert _sample(sync, 1, setpoint=False).rider == 300.0
    # sample 3 is past the span: it waits for the next one, which arrives after it
    assert _sample(sync, 2, setpoint=False).rider == 300.0
    assert _sample(sync, 3, setpoint=False) is None
    ready = sync.rider(3, 900.0, 10)
    assert (ready.sample, ready.rider) == (3, 900.0)
    # the next span ahead of its sample (publish-before-sample): taken when the sample comes
    assert sync.rider(11, 250.0, 20) is None
    for k in range(4, 11):
        assert _sample(sync, k, setpoint=False).rider == 900.0
    assert _sample(sync, 11, setpoint=False).rider == 250.0


def test_no_rider_span_for_a_wheel_is_nan_and_without_sync_the_latest_counts():
    sync = SampleAssembler(sync_setpoint=False, sync_rider=True)
    sync.wheel(0, 0, 90.0, True)
    ready = sync.vehicle(0, 27.0, True) or sync.rider(0, math.nan, 50)
    assert ready.sample == 0 and math.isnan(ready.rider)
    latest = SampleAssembler(sync_setpoint=False)            # sync_rider off: no waiting
    assert math.isnan(_sample(latest, 0, setpoint=False).rider)
    latest.rider(5, 400.0, 9)
    assert _sample(latest, 1, setpoint=False).rider == 400.0


def test_a_rider_span_from_sample_0_starts_the_next_run_unless_the_sensors_did():
    restarts = []
    sync = SampleAssembler(sync_setpoint=True, sync_rider=True,
                           on_restart=lambda: restarts.append(1))
    sync.setpoint(0, 0.1, 1000)
    sync.rider(0, 300.0, 1000)
    for k in range(5):
        assert _sample(sync, k, setpoint=False).rider == 300.0
    # the next run: its first rider span comes before its set-point and sensors
    assert sync.rider(0, 700.0, 1000) is None and restarts == [1]
    sync.setpoint(0, 0.1, 1000)
    assert restarts == [1]                                  # one run, not two
    assert _sample(sync, 0, setpoint=False).rider == 700.0

    for k in range(1, 5):
        assert _sample(sync, k, setpoint=False).rider == 700.0
    # the run after: its sensors first (they start it), then its first rider span
    assert sync.wheel(0, 0, 90.0, True) is None and restarts == [1, 1]
    assert sync.vehicle(0, 27.0, True) is None and sync.setpoint(0, 0.1, 1000) is None
    ready = sync.rider(0, 50.0, 1000)
    assert (ready.sample, ready.rider) == (0, 50.0) and restarts == [1, 1]


def test_an_external_rider_wins_while_it_carries_a_demand():
    assert rider_for(rider_demand(120.0), 800.0) == 120.0
    assert rider_for(rider_demand(-1.0), 800.0) == 800.0      # withdrawn: the scenario's
    assert rider_for(rider_demand(math.inf), 800.0) == 800.0
    assert math.isnan(rider_for(rider_demand(math.nan), math.nan))   # nobody: no rider
