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
