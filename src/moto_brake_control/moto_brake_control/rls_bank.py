"""One sample of the Burckhardt model bank's recursive least squares, compiled (numba).

`friction_estimator.FrictionEstimator` keeps one RLS per ``theta2`` of its grid; per
sample each needs ~25 float operations, which numpy spends ~100 us on in array-call
overhead for two wheels. This loop does the same arithmetic in place, model by model,
written so the compiler runs several models per instruction (SIMD): no call (the
regressors' exponential is :func:`exp_poly`, plain arithmetic), one division per model.
"""
from __future__ import annotations

import math

from llvmlite import ir
from numba import types
from numba.extending import intrinsic, overload

from moto_brake_jit import njit

# exp(x) = 2^k e^r with x = k ln 2 + r, |r| <= ln 2 / 2 (Cody & Waite's argument reduction;
# ln 2 split as in fdlibm's e_exp.c, so that k * LN2_HI is exact), e^r by its Taylor
# polynomial of degree 13 (remainder < 4e-18 relative), 2^k built from its bits (`pow2`)
LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
EXP_LO, EXP_HI = -708.0, 709.0          # 2^k stays a normal float
# the bank: one column per model, these rows (theta2, lagged regressor, the parameters,
# the covariance, the forgetting-weighted cost)
B_T2, B_PHI1, B_TH1, B_TH3, B_P11, B_P12, B_P22, B_COST = range(8)
B_ROWS = 8
TAYLOR = tuple(1.0 / math.factorial(n) for n in range(13, -1, -1))   # 1/13!, ..., 1/0!
TAYLOR_TAIL = TAYLOR[1:]


def pow2(k):
    """``2.0 ** k`` for an integer ``k`` in [-1022, 1023] (a normal float), exactly."""
    return math.ldexp(1.0, int(k))


@intrinsic
def _float_from_bits(typingctx, bits):
    """The float64 whose IEEE 754 bit pattern is the int64 ``bits``."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@overload(pow2)
def _pow2_compiled(k):
    # compiled: the biased exponent k + 1023 in the exponent field, a zero mantissa (no
    # table lookup: a gather per four models, which kept the loop from vectorising well)
    def impl(k):
        return _float_from_bits((int(k) + 1023) << 52)
    return impl


@njit(error_model="numpy")
def exp_poly(x):
    """``exp(x)`` within 1 ulp of libm's on [-708, 709] in arithmetic alone (no call), so
    a loop over it vectorises; below -708 it is ``exp(-708)`` (``1 - exp(x)`` is 1 exactly
    either way), above 709 ``inf``."""
    xc = min(max(x, EXP_LO), EXP_HI)
    k = math.floor(xc * INV_LN2 + 0.5)
    r = (xc - k * LN2_HI) - k * LN2_LO
    # Horner from the leading coefficient (0 r + 1/13! is 1/13! for the finite r here)
    p = TAYLOR[0]
    for f in TAYLOR_TAIL:
        p = p * r + f
    e = p * pow2(k)
    return math.inf if x > EXP_HI else e


# error_model "numpy": IEEE division without Python's zero check, whose branch keeps a loop
# from being vectorised; no division here can be by zero (den >= rho > 0 for the positive
# semi-definite P, tr > trace_max > 0 where it divides)
@njit(error_model="numpy")
def bank_update(bank, lam, c, phi2, y, rho, trace_max, best):
    """Update every model (column of ``bank``, rows ``B_*``) with the sample (lam, y);
    returns (best model, its a-priori error).

    The rows are indexed in place, not taken as views: a view per row and sample costs an
    atomic reference count up and down each, more than the arithmetic of a small bank.
    Per model i: regressor ``phi1_i = c phi1_i + (1 - c)(1 - exp(-t2_i lam))`` (the lag
    of the tyre relaxation), ``phi2`` given (already lagged ``-lam``); a-priori error
    ``e = y - th1 phi1 - th3 phi2``; RLS with forgetting ``rho``; the covariance scaled
    back to trace ``trace_max`` when it exceeds it; ``cost = rho cost + e^2``. The best
    model is the first one with the smallest cost; the error returned is the one of the
    model that was best *before* this sample (``best``), the one the caller predicted with.
    """
    n = bank.shape[1]
    for i in range(n):
        regressor = 1.0 - exp_poly(-bank[B_T2, i] * lam)
        bank[B_PHI1, i] = c * bank[B_PHI1, i] + (1.0 - c) * regressor
    e_best = y - (bank[B_TH1, best] * bank[B_PHI1, best] + bank[B_TH3, best] * phi2)
    inv_rho = 1.0 / rho
    over = False
    for i in range(n):
        p1 = bank[B_PHI1, i]
        e = y - (bank[B_TH1, i] * p1 + bank[B_TH3, i] * phi2)
        a1 = bank[B_P11, i] * p1 + bank[B_P12, i] * phi2
        a2 = bank[B_P12, i] * p1 + bank[B_P22, i] * phi2
        g = 1.0 / (rho + p1 * a1 + phi2 * a2)
        k1 = a1 * g
        k2 = a2 * g
        bank[B_TH1, i] += k1 * e
        bank[B_TH3, i] += k2 * e
        q11 = (bank[B_P11, i] - k1 * a1) * inv_rho
        q22 = (bank[B_P22, i] - k2 * a2) * inv_rho
        bank[B_P11, i] = q11
        bank[B_P12, i] = (bank[B_P12, i] - k1 * a2) * inv_rho
        bank[B_P22, i] = q22
        over |= q11 + q22 > trace_max
        bank[B_COST, i] = rho * bank[B_COST, i] + e * e
    if over:                       # rare: the data leave a direction unexcited
        for i in range(n):
            tr = bank[B_P11, i] + bank[B_P22, i]
            if tr > trace_max:
                s = trace_max / tr
                bank[B_P11, i] *= s
                bank[B_P12, i] *= s
                bank[B_P22, i] *= s
    new_best = 0
    low = math.inf
    for i in range(n):
        if bank[B_COST, i] < low:
            low = bank[B_COST, i]
            new_best = i
    return new_best, e_best
