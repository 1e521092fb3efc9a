"""mifluid: mass-interaction (CORDIS-ANIMA) particle fluids.

The simulator of masses and interactions (:class:`Simulation`), scene files
(:func:`load_scene`), NetCDF output (:func:`write_netcdf`) and its reader for xarray users
(:func:`open_result`). The layers, each a
subpackage: ``scene`` (input), ``engine`` (the simulation; the only one that
loads numba's kernels), ``io`` (the file format), ``analysis`` (fields, vortices,
criteria), ``refine`` (phyxels, rendering), ``study`` (search, accuracy, benchmarks)
and ``apps`` (the command line, the interactive player). Names load on first use, so
``import mifluid`` stays light.
"""

__version__ = "0.1.0"

# public name -> the module that defines it
_PUBLIC = {
    "Simulation": "mifluid.engine", "BlowUp": "mifluid.engine", "UnstableScene": "mifluid.engine",
    "load_scene": "mifluid.scene", "SceneError": "mifluid.scene",
    "write_netcdf": "mifluid.io.atomic", "open_result": "mifluid.io.trajectory",
    "MifluidError": "mifluid.errors",
}

# the layers, importable as attributes too (``mifluid.io.trajectory``)
_SUBPACKAGES = ("scene", "engine", "io", "analysis", "refine", "study", "apps")

__all__ = list(_PUBLIC)


def __getattr__(name):
    import importlib
    if name in _SUBPACKAGES:
        return importlib.import_module(f"mifluid.{name}")
    if name not in _PUBLIC:
        raise AttributeError(f"module 'mifluid' has no attribute {name!r}")
    return getattr(importlib.import_module(_PUBLIC[name]), name)


def __dir__():
    """The public names and the layers (tab completion)."""
    return sorted({*globals(), *__all__, *_SUBPACKAGES})
