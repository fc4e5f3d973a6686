"""The simulator's timing statistics: nearest-rank percentiles over the last N values, the
recent samples' send times."""
import math
import random

import pytest

from moto_brake_sim.timing import RecentValues, SendTimes


def nearest_rank(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, int(round(q / 100.0 * (len(ordered) - 1)))))]


def test_percentiles_match_sorting():
    rng = random.Random(7)
    w = RecentValues(size=1000)
    values = [rng.expovariate(1e3) for _ in range(700)]
    for v in values:
        w.add(v)
    for q in (0, 1, 50, 99, 100):
        assert w.percentile(q) == nearest_rank(values, q)
    assert w.percentiles(50, 99) == [nearest_rank(values, 50), nearest_rank(values, 99)]


def test_window_keeps_only_the_latest_values():
    w = RecentValues(size=100)
    for v in range(1000):          # 0..999: the window holds 900..999
        w.add(float(v))
    assert w.count == 1000
    assert w.percentile(0) == 900.0
    assert w.percentile(100) == 999.0
    assert w.percentile(50) == nearest_rank(range(900, 1000), 50)


def test_empty_and_cleared_window_is_nan():
    w = RecentValues(size=10)
    assert all(math.isnan(x) for x in w.percentiles(50, 99))
    w.add(1.0)
    w.clear()
    assert math.isnan(w.percentile(50)) and w.count == 0


def test_send_times_give_the_latency_of_the_recent_samples_only():
    sent = SendTimes(keep=3)
    for k in range(5):
        sent.sent(k, 10.0 + k * 1e-3)
    assert sent.latency(4, 10.0045) == pytest.approx(0.0005)
    assert sent.latency(2, 10.005) == pytest.approx(0.003)
    assert sent.latency(1, 10.005) is None  # older than the last 3 samples
    assert sent.latency(7, 10.005) is None  # not sent yet
