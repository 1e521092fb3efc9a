"""mifluid: mass-interaction (CORDIS-ANIMA) particle fluids.

The simulator of masses and interactions (:class:`Simulation`), scene files
(:func:`load_scene`), NetCDF output (:func:`write_netcdf`).
"""

__version__ = "0.1.0"

from .scene import SceneError, load_scene  # noqa: E402
from .simulation import BlowUp, Simulation, UnstableScene  # noqa: E402
from .output import write_netcdf  # noqa: E402

__all__ = ["Simulation", "load_scene", "SceneError", "BlowUp", "UnstableScene", "write_netcdf"]
