"""The numba set-up: the cache goes where the project says, and one source runs both ways."""
import os
import subprocess
import sys


def test_the_cache_is_under_the_project_directory(tmp_path):
    code = ("import numba; import moto_brake_jit as jit; "
            "print(jit.cache_dir()); print(numba.config.CACHE_DIR)")
    # a caller's own NUMBA_CACHE_DIR would win: this process's environment without it
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["MOTO_BRAKE_CACHE_DIR"] = str(tmp_path)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] == str(tmp_path)
    assert out[1].startswith(str(tmp_path / "numba"))


def test_an_njit_function_is_plain_python_when_jit_is_disabled():
    code = ("import moto_brake_jit as jit\n"
            "@jit.njit\n"
            "def f(x):\n    return 2.0 * x\n"
            "print(jit.DISABLED, type(f).__name__, f(1.5))")
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["True", "function", "3.0"]


def test_a_function_without_reference_counting_indexes_arrays_and_cannot_allocate(tmp_path):
    # in a fresh process with its own cache: these functions are compiled, not loaded
    code = ("import numpy as np\n"
            "import moto_brake_jit as jit\n"
            "@jit.njit(refcount=False, cache=False)\n"
            "def scale(a, out, k):\n"
            "    for i in range(a.shape[0]):\n        out[i] = k * a[i]\n"
            "    return out[-1]\n"
            "@jit.njit(cache=False)\n"
            "def counted(a, k):\n"
            "    out = np.empty_like(a)\n    return scale(a, out, k), out\n"
            "@jit.njit(refcount=False, cache=False)\n"
            "def allocates(n):\n    return np.zeros(n)\n"
            "last, out = counted(np.arange(4.0), 0.5)\n"
            "print(last, out.tolist())\n"
            "try:\n    allocates(3)\n    print('allocated')\n"
            "except Exception as exc:\n    print('refused', type(exc).__name__)\n")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["MOTO_BRAKE_CACHE_DIR"] = str(tmp_path)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out[0] == "1.5 [0.0, 0.5, 1.0, 1.5]"
    assert out[1].startswith("refused")


def test_compiled_exp_and_log_give_the_floats_of_libm_exp_and_log():
    # compiled code calls glibc's bare routines (bind_libm); the wrappers (what math.exp
    # calls) return the same floats: bit for bit, from subnormal results to overflow
    import ctypes
    import math

    import numpy as np
    import pytest

    import moto_brake_jit as jit
    if jit.DISABLED or not jit.LIBM_BOUND:
        pytest.skip("not glibc or JIT disabled: numba's own binding, nothing to compare")

    @jit.njit(cache=False)
    def both(x, e, lg):
        for i in range(x.shape[0]):
            e[i] = math.exp(x[i])
            lg[i] = math.log(x[i])

    libm = ctypes.CDLL("libm.so.6")
    for name in ("exp", "log"):
        getattr(libm, name).restype = ctypes.c_double
        getattr(libm, name).argtypes = [ctypes.c_double]
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.uniform(-50.0, 50.0, 20000), rng.uniform(-760.0, 720.0, 5000),
                        rng.uniform(0.0, 2.0, 5000), 10.0 ** rng.uniform(-320, 300, 5000),
                        [0.0, -0.0, -1.0, 709.78, 709.79, -745.1, -745.2, math.inf,
                         -math.inf, math.nan, 5e-324]])
    e, lg = np.empty_like(x), np.empty_like(x)
    both(x, e, lg)
    want_e = np.array([libm.exp(v) for v in x])
    want_log = np.array([libm.log(v) for v in x])
    assert e.tobytes() == want_e.tobytes()
    # NaN of log(x < 0): the routine's and the wrapper's NaN may carry another sign bit
    finite = ~np.isnan(want_log)
    assert lg[finite].tobytes() == want_log[finite].tobytes()
    assert np.isnan(lg[~finite]).all()
