"""The one place that sets up numba: cache location and the decorator every kernel uses.

Compiled code is cached on disk under :func:`cache_dir` (``$MOTO_BRAKE_CACHE_DIR``, else
``$XDG_CACHE_HOME/moto-brake``, else ``~/.cache/moto-brake``): ``numba/<digest>/`` holds
numba's cache for one state of the sources (:func:`source_digest`), ``kernels/`` the
generated model-variant modules (``moto_brake_sim.kernel``), which must be real files for
numba to cache them. A warm start only loads machine code.

``NUMBA_DISABLE_JIT=1`` turns every :func:`njit` function back into the plain Python it is
written in (debugging, coverage): the compiled code and the interpreted code are one source.
"""
from __future__ import annotations

import os
from typing import Any
from pathlib import Path

CACHE_ENV = "MOTO_BRAKE_CACHE_DIR"


def cache_dir() -> Path:
    """Root of the project's compiled-code cache (created on first use)."""
    root = os.environ.get(CACHE_ENV)
    if not root:
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        root = str(Path(base) / "moto-brake")
    return Path(root)


# the packages whose compiled functions call one another across files
COMPILED_PACKAGES = ("moto_brake_sim", "moto_brake_control", "moto_brake_eval")


def source_digest() -> str:
    """Digest of the source files of `COMPILED_PACKAGES` that hold compiled functions.

    numba's disk cache checks a function's own file, not the files of the compiled
    functions it calls: a changed callee would be linked stale into its caller's cached
    code. One numba cache directory per digest (``numba/<digest>``) makes any change of
    these sources a fresh compile; an installed tree never changes, so it compiles once.
    """
    import hashlib
    import importlib.util
    h = hashlib.sha256()
    for pkg in COMPILED_PACKAGES:
        spec = importlib.util.find_spec(pkg)
        for folder in (spec.submodule_search_locations or []) if spec else []:
            for path in sorted(Path(folder).rglob("*.py")):
                text = path.read_bytes()
                if b"njit" in text:
                    h.update(str(path.relative_to(folder)).encode())
                    h.update(text)
    return h.hexdigest()[:16]


# numba reads NUMBA_CACHE_DIR when it is imported: set it first (a caller's own wins)
os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_dir() / "numba" / source_digest()))

import numba  # noqa: E402

_config: Any = numba.config  # its settings are set at import time: not typed

if not _config.CACHE_DIR:  # numba was imported before us: point it here all the same
    _config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]

DISABLED = bool(_config.DISABLE_JIT)

# libm functions compiled code calls, and glibc's name of the bare routine behind each
# (``__<name>_finite``, exported since glibc 2.15; the math headers no longer declare it)
LIBM_ROUTINES = {"exp": "__exp_finite", "log": "__log_finite"}


def bind_libm(routines=LIBM_ROUTINES) -> list[str]:
    """Link compiled code's calls of ``exp`` and ``log`` to glibc's bare routines; returns
    the names bound (none off glibc, with the JIT disabled, or where a symbol is missing).

    glibc's ``exp`` (either symbol version) is a wrapper: it calls the routine
    ``__exp_finite`` (the CPU's variant, e.g. FMA) and returns its result unchanged,
    setting ``errno`` when the result overflowed or underflowed to zero; compiled code
    never reads ``errno``. The floats are the same for every input, without the
    wrapper's call per ``exp`` (the model's tyre curves take eight per physics step; a
    third of their time was the wrapper). ``log`` likewise for every ``x >= 0``; for
    ``x < 0`` (which no compiled code passes: its logs take a ratio above 1 or ``1 - u``
    of a uniform ``u < 1``) both give NaN, numba's wrapper without the sign bit.
    Interpreted code (``math.exp``, ``math.log``) keeps the wrappers. Cached machine code
    is linked by symbol name when it is loaded, so it takes the binding too."""
    import ctypes
    import sys
    if DISABLED or not sys.platform.startswith("linux"):
        return []
    try:
        libm = ctypes.CDLL("libm.so.6")
        try:
            dlvsym = ctypes.CDLL(None).dlvsym
        except AttributeError:             # glibc < 2.34: in libdl
            dlvsym = ctypes.CDLL("libdl.so.2").dlvsym
    except (OSError, AttributeError):
        return []
    dlvsym.restype = ctypes.c_void_p
    dlvsym.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]
    import llvmlite.binding as ll
    from numba.core.registry import cpu_target
    # numba binds its math symbols when its CPU context is made: make it first, then
    # bind ours over them
    _context = cpu_target.target_context
    bound = []
    for name, routine in routines.items():
        addr = dlvsym(libm._handle, routine.encode(), b"GLIBC_2.15")
        if addr:
            ll.add_symbol(name, addr)
            bound.append(name)
    return bound


LIBM_BOUND = bind_libm()


def njit(fn=None, *, refcount: bool = True, **options):
    """``numba.njit`` with the project's options: cached on disk, no GIL held.

    IEEE semantics are kept (no ``fastmath``): the compiled loop gives the same floats as
    the interpreted one, which the agreement tests check.

    ``refcount=False``: compiled without numba's reference counting of arrays (its
    ``_nrt`` option; the functions it calls inherit that), for a function that only
    indexes the arrays it is given and returns no array: each call of a counted function
    increments and decrements the count of every array argument atomically, which in a
    per-sample loop costs more than the arithmetic. Such a function cannot allocate an
    array (numba then refuses to compile it): a counted wrapper allocates and calls it.
    """
    options.setdefault("cache", True)
    options.setdefault("nogil", True)
    if not refcount:
        options["_nrt"] = False
    if fn is None:
        return lambda f: numba.njit(f, **options)
    return numba.njit(fn, **options)


def run_interpreted(script, *args: str, timeout: float = 900.0) -> None:
    """Run ``python script args...`` with ``NUMBA_DISABLE_JIT=1``: the same functions as
    plain Python, in a fresh process (numba reads the switch on import). For the agreement
    tests, which compare its output with the compiled code's."""
    import subprocess
    import sys
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    subprocess.run([sys.executable, str(script), *map(str, args)], env=env, check=True,
                   timeout=timeout)
