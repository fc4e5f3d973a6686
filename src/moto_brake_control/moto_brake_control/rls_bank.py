"""One sample of the Burckhardt model bank's recursive least squares, compiled (numba).

`friction_estimator.FrictionEstimator` keeps one RLS per ``theta2`` of its grid; per
sample each needs ~25 float operations, which numpy spends ~100 us on in array-call
overhead for two wheels. This loop does the same arithmetic in place, model by model.
"""
from __future__ import annotations

import math

from moto_brake_jit import njit


# error_model "numpy": the divisions without Python's zero check, whose branch kept the
# models' loop from being vectorised; none of them can divide by zero (den >= rho > 0 for
# the positive semi-definite P, tr > trace_max > 0 where it divides), so the floats are the
# ones the interpreted code computes
@njit(error_model="numpy")
def bank_update(t2, phi1, th1, th3, P11, P12, P22, cost, lam, c, phi2, y, rho,
                trace_max, best):
    """Update every model with the sample (lam, y); returns (best model, its a-priori error).

    Per model i: regressor ``phi1_i = c phi1_i + (1 - c)(1 - exp(-t2_i lam))`` (the lag
    of the tyre relaxation), ``phi2`` given (already lagged ``-lam``); a-priori error
    ``e = y - th1 phi1 - th3 phi2``; RLS with forgetting ``rho``; the covariance scaled
    back to trace ``trace_max`` when it exceeds it; ``cost = rho cost + e^2``. The best
    model is the first one with the smallest cost; the error returned is the one of the
    model that was best *before* this sample (``best``), the one the caller predicted with.
    """
    n = t2.shape[0]
    # three passes with the floats of one pass per model: the regressors (a libm call
    # each), the RLS arithmetic (no call, no branch: the compiler overlaps the models'
    # divisions, which a call in the same loop body prevents), the smallest cost
    for i in range(n):
        phi1[i] = c * phi1[i] + (1.0 - c) * (1.0 - math.exp(-t2[i] * lam))
    e_best = y - (th1[best] * phi1[best] + th3[best] * phi2)
    for i in range(n):
        p1 = phi1[i]
        e = y - (th1[i] * p1 + th3[i] * phi2)
        a1 = P11[i] * p1 + P12[i] * phi2
        a2 = P12[i] * p1 + P22[i] * phi2
        den = rho + p1 * a1 + phi2 * a2
        k1 = a1 / den
        k2 = a2 / den
        th1[i] += k1 * e
        th3[i] += k2 * e
        q11 = (P11[i] - k1 * a1) / rho
        q12 = (P12[i] - k1 * a2) / rho
        q22 = (P22[i] - k2 * a2) / rho
        tr = q11 + q22
        over = tr > trace_max
        s = trace_max / tr if over else 1.0
        P11[i] = q11 * s if over else q11
        P12[i] = q12 * s if over else q12
        P22[i] = q22 * s if over else q22
        cost[i] = rho * cost[i] + e * e
    new_best = 0
    low = math.inf
    for i in range(n):
        if cost[i] < low:
            low = cost[i]
            new_best = i
    return new_best, e_best
