"""numba, configured for this CPU: every module that compiles kernels imports it from here.

LLVM's default tuning for CPUs with AVX-512 keeps 256-bit vectors; the force kernel runs
about 15 % faster with 512 (measured by ``mifluid bench``). The setting must be made before
numba loads, and only when the user has not chosen features.
"""

import hashlib
import os
import sys


def _prefer_wide_vectors():
    if "NUMBA_CPU_FEATURES" in os.environ or "numba" in sys.modules:
        return
    import llvmlite.binding as llvm
    features = llvm.get_host_cpu_features().flatten()
    if "+avx512f" in features.split(","):
        os.environ["NUMBA_CPU_FEATURES"] = features + ",-prefer-256-bit"


_prefer_wide_vectors()

# numba's OpenMP threads spin at the end of each parallel loop, for 300,000 rounds by default:
# on cores that other programs use, a thread waiting for one that is descheduled holds its
# core, and each loop can cost a time slice (the example's 0.5 s once took 10 s on two busy
# cores, 0.5 s on one thread). 3,000 rounds keep the waits inside a step (the street 6.03 ->
# 6.23 s on two idle cores); a passive wait cost 70 µs a loop (the example 0.46 -> 2.0 s).
# See mifluid.engine.threads for the thread count chosen by speed.
os.environ.setdefault("GOMP_SPINCOUNT", "3000")

import numba  # noqa: E402

from .errors import UsageError  # noqa: E402

__all__ = ["numba", "cached", "checked_threads"]


def checked_threads(count):
    """``count`` threads, refused with the limit beyond those numba may use on this machine
    (its cores, or ``NUMBA_NUM_THREADS``)."""
    most = numba.config.NUMBA_NUM_THREADS
    if not 1 <= count <= most:
        raise UsageError(f"threads: {count} asked; this machine lets numba use 1 to {most} "
                         "(its cores, or NUMBA_NUM_THREADS set before the start)")
    return count


def cached(key=(), **options):
    """``numba.njit(cache=True, error_model="numpy", **options)`` whose disk cache hits in
    every new process.

    numpy's error model: a float division by zero gives inf or nan (IEEE) instead of
    raising, so a division carries no branch and loops of arithmetic vectorise; the
    kernels never divide by zero where the result is used (each division is guarded by
    the range test it is selected by).

    numba keys the cache of a closure on its pickled cells, and a kernel pickles with a uuid
    drawn at random in each process: a kernel made by a factory (:func:`engine_kernels`) that
    calls other kernels was compiled again by every run and added its index entries to the
    cache each time. Here the uuid is the function's module and qualified name with ``key``
    (the factory's arguments): the same in every process, different for every specialisation,
    and each specialisation has its own cache file.
    """
    def compile_kernel(function):
        name = f"{function.__module__}.{function.__qualname__}{tuple(key)!r}"
        if key:
            # one cache file per specialisation: numba numbers the entries of a file by its
            # index as read, so two processes adding different entries to one file at once
            # can pair one's index entry with the other's code, and a process then loaded a
            # kernel of another specialisation with the same argument types (seen with
            # pytest -n 2: a viscous fluid without its viscous forces)
            tag = hashlib.sha256(repr(tuple(key)).encode()).hexdigest()[:12]
            function.__qualname__ = f"{function.__qualname__}.{tag}"
        kernel = numba.njit(cache=True, error_model="numpy", **options)(function)
        kernel._set_uuid(name)
        return kernel
    return compile_kernel
