"""A stop with noisy wheel speeds and an actuator slower than the estimator's model (10 Hz,
no delay): the setting of the set-point policy's closed-loop tests."""
import dataclasses

from moto_brake_eval.closed_loop import nominal_vehicle, run_offline
from moto_brake_eval.metrics import evaluate
from moto_brake_sim.scenario import load_scenario


def slow_actuator_stop(scenario: str, seed: int, wheel_noise: float, bandwidth_hz: float,
                       delay_s: float):
    """``(scenario, vehicle)``: ``scenario`` with ``wheel_noise`` rad/s (1 sigma) on both
    wheel speeds from sensor seed ``seed``, the nominal bike with the given actuator."""
    base = load_scenario(scenario)
    noisy = base.replace(sensors=dataclasses.replace(
        base.sensors, seed=seed, noise={"w_f": wheel_noise, "w_r": wheel_noise, "v": 0.0}))
    vehicle = dataclasses.replace(nominal_vehicle(), actuator_bandwidth_hz=bandwidth_hz,
                                  actuator_delay_s=delay_s)
    return noisy, vehicle


def clean_stop(scenario, config, vehicle):
    """``(record, figures)`` of ``config`` on that stop, which must have stopped without a
    lock or a pitch-over."""
    rec = run_offline(scenario, config, vehicle=vehicle)
    fig = evaluate(rec)
    assert fig["stopped"] and fig["lock_events"] == 0 and not fig["pitch_over"], fig
    return rec, fig
