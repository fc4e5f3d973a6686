"""The friction bank's fast arithmetic: `exp_poly` against libm, `target_slip`'s bracket
against the plain bisection it shortens."""
import math

import numpy as np
import pytest

from moto_brake_control.friction_estimator import burckhardt, curve_peak, target_slip
from moto_brake_control.rls_bank import exp_poly


def test_exp_poly_is_within_one_ulp_of_libm():
    rng = np.random.default_rng(0)
    xs = np.concatenate([np.linspace(-708.0, 709.0, 20001), rng.uniform(-3.0, 3.0, 20000),
                         [0.0, -0.0, 1e-300, -1e-17, 0.5 * math.log(2.0)]])
    for x in xs:
        ref = math.exp(x)
        assert abs(exp_poly(x) - ref) <= math.ulp(ref), x


def test_exp_poly_outside_the_normal_range():
    assert exp_poly(710.0) == math.inf
    assert 1.0 - exp_poly(-1000.0) == 1.0       # as 1 - exp(x) with libm's exp


def _bisection(t1, t2, t3, peak, margin):
    """The definition: 20 bisection steps on (24), every midpoint evaluated."""
    goal = (1.0 - margin) * burckhardt(peak, t1, t2, t3)
    lo, hi = 0.0, peak
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        if burckhardt(mid, t1, t2, t3) >= goal:
            hi = mid
        else:
            lo = mid
    return hi


@pytest.mark.parametrize("seed", range(4))
def test_target_slip_equals_the_plain_bisection(seed):
    rng = np.random.default_rng(seed)
    checked = 0
    for _ in range(3000):
        t1, t3 = rng.uniform(-0.2, 2.5), rng.uniform(-0.5, 1.5)
        t2 = math.exp(rng.uniform(math.log(0.1), math.log(400.0)))
        margin = 0.01 if rng.random() < 0.7 else rng.uniform(0.0, 0.5)
        peak = curve_peak(t1, t2, t3, 0.45)
        if burckhardt(peak, t1, t2, t3) > 0.0:
            assert target_slip(t1, t2, t3, peak, margin) == \
                _bisection(t1, t2, t3, peak, margin), (t1, t2, t3, margin)
            checked += 1
    assert checked > 1000


@pytest.mark.parametrize("t2", [4.0, 25.0, 120.0, 400.0])
def test_target_slip_bracket_holds_the_root_at_an_interior_peak(t2):
    """The shortcut is taken where the bank's curves have their peak inside the slip range
    (there the slope at the peak is 0 up to rounding, either sign) and the root it brackets
    is the plain bisection's answer."""
    from moto_brake_control.friction_estimator import _goal_bracket
    rng = np.random.default_rng(int(t2))
    for _ in range(200):
        t1, t3 = 1.0 + rng.uniform(-1e-6, 1e-6), 0.2 + rng.uniform(-1e-6, 1e-6)
        peak = curve_peak(t1, t2, t3, 2.0)
        mu_p = burckhardt(peak, t1, t2, t3)
        below, above = _goal_bracket(t1, t2, t3, peak, mu_p, 0.99 * mu_p)
        assert math.isfinite(below) and math.isfinite(above), (t1, t3)
        hit = _bisection(t1, t2, t3, peak, 0.01)
        assert below - 1e-6 <= hit <= above + 1e-6


def test_pow2_is_the_power_of_two():
    from moto_brake_control.rls_bank import pow2

    from moto_brake_jit import njit

    @njit(cache=False)
    def compiled(k):
        return pow2(k)

    for k in (-1022, -1021, -600, -1, 0, 1, 52, 600, 1023):
        assert pow2(k) == compiled(k) == 2.0 ** k
