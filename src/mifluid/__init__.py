"""mifluid: mass-interaction (CORDIS-ANIMA) particle fluids.

The simulator of masses and interactions (:class:`Simulation`), scene files
(:func:`load_scene`), NetCDF output (:func:`write_netcdf`).
"""

__version__ = "0.1.0"

import os as _os
import sys as _sys


def _prefer_wide_vectors():
    """Let numba's LLVM use 512-bit vectors where the CPU has AVX-512.

    LLVM's default tuning for these CPUs keeps 256-bit vectors; the force
    kernel runs about 15 % faster with 512 (measured by ``mifluid bench``).
    Only when the user has not chosen features and numba is not yet loaded.
    """
    if "NUMBA_CPU_FEATURES" in _os.environ or "numba" in _sys.modules:
        return
    import llvmlite.binding as llvm
    features = llvm.get_host_cpu_features().flatten()
    if "+avx512f" in features.split(","):
        _os.environ["NUMBA_CPU_FEATURES"] = features + ",-prefer-256-bit"


_prefer_wide_vectors()

from .scene import SceneError, load_scene  # noqa: E402
from .simulation import BlowUp, Simulation, UnstableScene  # noqa: E402
from .output import write_netcdf  # noqa: E402

__all__ = ["Simulation", "load_scene", "SceneError", "BlowUp", "UnstableScene", "write_netcdf"]
