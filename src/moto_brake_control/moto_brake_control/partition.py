"""Region partitions of the S-SOSM (Sec. III-A).

Both kinds answer ``region(z1, z2, v) -> int`` with 0 the outermost region, the
index into the per-region parameter lists (alpha*_i, V_i):

* `BoxPartition` - nested boxes (7) ``R_i = {|z1| <= z1_i and |z2| <= z2_i}``,
  R_{i+1} inside R_i. Region 0 is Z1 (outside every box, where the outer law
  (13)-(15) runs), region i is inside box i but not box i+1.
* `SpeedBands` - the braking application's schedule (Sec. V): vehicle-speed
  thresholds, e.g. (10, 18, 25) m/s. Region 0 is v > 25 (the fixed SOSM's
  setting), region 3 is v <= 10. A band boundary belongs to the lower band, as in
  the paper ("10 < v <= 18"). Optional hysteresis keeps the current band until
  the speed is `hysteresis` beyond its boundary, so speed noise at a threshold
  cannot toggle the gains every sample.
"""
from __future__ import annotations


class BoxPartition:
    has_outer = True

    def __init__(self, z1_limits, z2_limits):
        z1_limits = [float(x) for x in z1_limits]
        z2_limits = [float(x) for x in z2_limits]
        if len(z1_limits) != len(z2_limits) or not z1_limits:
            raise ValueError("boxes: z1 and z2 limit lists must be non-empty and of equal length")
        for i in range(len(z1_limits)):
            if z1_limits[i] <= 0.0 or z2_limits[i] <= 0.0:
                raise ValueError(f"boxes[{i}] = ({z1_limits[i]}, {z2_limits[i]}) must be > 0 (7)")
            if i and (z1_limits[i] > z1_limits[i - 1] or z2_limits[i] > z2_limits[i - 1]):
                raise ValueError(f"boxes[{i}] must lie inside boxes[{i - 1}]: R_(i+1) subset of R_i (7)")
        self.z1 = tuple(z1_limits)
        self.z2 = tuple(z2_limits)
        self.n_regions = len(z1_limits) + 1

    def region(self, z1: float, z2: float, v: float = 0.0) -> int:
        a1, a2 = abs(z1), abs(z2)
        i = 0
        for b1, b2 in zip(self.z1, self.z2):
            if a1 <= b1 and a2 <= b2:
                i += 1
            else:
                break
        return i


class SpeedBands:
    has_outer = False

    def __init__(self, thresholds, hysteresis: float = 0.0):
        th = [float(x) for x in thresholds]
        if any(b <= a for a, b in zip(th, th[1:])) or any(x <= 0.0 for x in th):
            raise ValueError(f"speed_bands = {th} must be positive and strictly increasing")
        if hysteresis < 0.0:
            raise ValueError(f"speed_band_hysteresis = {hysteresis} must be >= 0")
        self.thresholds = tuple(th)
        self.hysteresis = float(hysteresis)
        self.n_regions = len(th) + 1
        self._last = -1

    def band(self, v: float) -> int:
        """Region index of speed v without hysteresis (0 = fastest band)."""
        n = len(self.thresholds)
        i = 0
        while i < n and v > self.thresholds[i]:
            i += 1
        return n - i

    def reset(self) -> None:
        self._last = -1

    def region(self, z1: float, z2: float, v: float) -> int:
        i = self.band(v)
        last = self._last
        if self.hysteresis > 0.0 and last >= 0 and i != last:
            n = len(self.thresholds)
            # band `last` spans (thresholds[n-last-1], thresholds[n-last]]
            lo = self.thresholds[n - last - 1] if last < n else float("-inf")
            hi = self.thresholds[n - last] if last > 0 else float("inf")
            if lo - self.hysteresis < v <= hi + self.hysteresis:
                i = last
        self._last = i
        return i

    def speed_range(self, i: int, v_min: float, v_max: float) -> tuple[float, float]:
        """Speeds (lo, hi] covered by region i, clipped to [v_min, v_max]."""
        n = len(self.thresholds)
        lo = self.thresholds[n - i - 1] if i < n else v_min
        hi = self.thresholds[n - i] if i > 0 else v_max
        return max(lo, v_min), min(hi, v_max)
