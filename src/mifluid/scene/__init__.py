"""The input layer: units, the declarative schema, scene files and recorded gestures."""

from .format import (
                     PROXIMITY_TYPES,
                     Scene,
                     SceneError,
                     apply_override,
                     load_scene,
                     proximity_cutoff,
                     scene_reference,
                     validate_scene,
)
from .units import UnitError, parse_quantity

__all__ = ["PROXIMITY_TYPES", "Scene", "SceneError", "apply_override", "load_scene",
           "proximity_cutoff", "scene_reference", "validate_scene", "UnitError", "parse_quantity"]
