"""Burckhardt tyre-road friction, paper eq. (24).

``mu(lambda) = theta1 (1 - exp(-theta2 lambda)) - theta3 lambda`` for braking slip
``lambda`` in [0, 1]. For negative slip (wheel faster than the vehicle, which only
happens transiently) the curve is continued as an odd function, so the force always
pushes the slip back towards zero and mu is continuous with its first derivative.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


def burckhardt_mu(slip: float, theta1: float, theta2: float, theta3: float) -> float:
    """Friction coefficient (24); odd continuation for slip < 0."""
    if slip >= 0.0:
        return theta1 * (1.0 - math.exp(-theta2 * slip)) - theta3 * slip
    return -(theta1 * (1.0 - math.exp(theta2 * slip)) + theta3 * slip)


def burckhardt_dmu(slip: float, theta1: float, theta2: float, theta3: float) -> float:
    """d mu / d slip of (24) (even in slip, from the odd continuation)."""
    a = -slip if slip < 0.0 else slip
    return theta1 * theta2 * math.exp(-theta2 * a) - theta3


@dataclass(frozen=True)
class BurckhardtRoad:
    """One road surface: the three parameters of (24)."""

    name: str
    theta1: float
    theta2: float
    theta3: float

    def mu(self, slip: float) -> float:
        return burckhardt_mu(slip, self.theta1, self.theta2, self.theta3)

    def dmu(self, slip: float) -> float:
        return burckhardt_dmu(slip, self.theta1, self.theta2, self.theta3)

    @property
    def peak_slip(self) -> float:
        """argmax of mu over slip in [0, 1].

        From dmu = 0: ``ln(theta1 theta2 / theta3) / theta2``. A curve that never
        falls (theta3 = 0, e.g. ice) or whose peak lies beyond full lock peaks at 1;
        such roads have no useful peak and scenarios pick their set-point explicitly.
        """
        t1, t2, t3 = self.theta1, self.theta2, self.theta3
        if t3 <= 0.0 or t1 * t2 <= t3:
            return 1.0 if t1 * t2 > t3 else 0.0
        return min(1.0, math.log(t1 * t2 / t3) / t2)

    @property
    def peak_mu(self) -> float:
        return self.mu(self.peak_slip)

    def share_band(self, share: float) -> tuple[float, float]:
        """The slips on either side of the peak where mu is ``share`` of :attr:`peak_mu`
        (bisection on the rising and the falling side; the falling edge is 1 where mu stays
        above it up to full lock)."""
        peak, goal = self.peak_slip, share * self.peak_mu

        def edge(lo: float, hi: float, rising: bool) -> float:
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if (self.mu(mid) >= goal) == rising:
                    hi = mid
                else:
                    lo = mid
            return 0.5 * (lo + hi)
        falling = 1.0 if self.mu(1.0) >= goal else edge(peak, 1.0, False)
        return edge(0.0, peak, True), falling

    # share of the friction supremum that defines the set-point `peak` on a road whose curve
    # has no interior maximum (the same 99 % the friction estimator's target slip uses)
    PLATEAU_SHARE = 0.99

    @property
    def setpoint_slip(self) -> float:
        """The slip a set-point ``peak`` means: :attr:`peak_slip` where the curve has an
        interior maximum; on a curve that never falls (ice, theta3 = 0) or peaks beyond full
        lock, the smallest slip where mu reaches ``PLATEAU_SHARE`` of its supremum (found by
        bisection; mu rises monotonically up to the supremum there)."""
        peak = self.peak_slip
        if peak < 1.0:
            return peak
        target = self.PLATEAU_SHARE * self.mu(1.0)
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.mu(mid) < target else (lo, mid)
        return hi

