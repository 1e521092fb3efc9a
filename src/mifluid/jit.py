"""numba, configured for this CPU: every module that compiles kernels imports it from here.

LLVM's default tuning for CPUs with AVX-512 keeps 256-bit vectors; the force kernel runs
about 15 % faster with 512 (measured by ``mifluid bench``). The setting must be made before
numba loads, and only when the user has not chosen features.
"""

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

import numba  # noqa: E402

__all__ = ["numba"]
