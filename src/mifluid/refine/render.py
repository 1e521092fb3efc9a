"""Images of the presence field (paper §4.1): light proportional to the deformation.

A frame is oversampled by cubic interpolation (``oversample`` pixels per
phyxel), divided by ``scale`` (default: the 99.5th percentile of the whole
record, so that a few peaks do not darken the rest), clipped to [0, 1] and
mapped through a matplotlib colormap (``gray``: black where nothing is, as
in the paper's figures 6 to 8). Rows run from the top of the box down.
"""

import numpy as np
from scipy import ndimage

from ..errors import UsageError
from ..io.atomic import write_atomically


def record_scale(presence):
    """The deformation that maps to full light: the 99.5th percentile of the positive values
    of the whole record (m; 1 if there are none)."""
    values = np.asarray(presence)
    positive = values[values > 0]
    return float(np.percentile(positive, 99.5)) if positive.size else 1.0


def image(frame, scale, oversample=3, colormap="gray"):
    """RGB image (rows, columns, 3) uint8 of one deformation frame (y, x)."""
    from matplotlib import colormaps
    if colormap not in colormaps:
        raise UsageError(f"unknown colormap {colormap!r} (any matplotlib colormap, e.g. gray, "
                         "magma, viridis)")
    fine = ndimage.zoom(np.asarray(frame, float), oversample, order=3) if oversample > 1 else frame
    light = np.clip(fine / scale, 0.0, 1.0)[::-1]              # the top of the box first
    return (colormaps[colormap](light)[..., :3] * 255).round().astype(np.uint8)


def write_image(frame, path, scale, oversample=3, colormap="gray"):
    """Write one frame as PNG, atomically."""
    from PIL import Image
    picture = Image.fromarray(image(frame, scale, oversample, colormap))
    return write_atomically(path, lambda temporary: picture.save(temporary, format="PNG"))


def write_animation(frames, path, scale, oversample=2, colormap="gray", fps=20):
    """Write frames (time, y, x) as an animated GIF, atomically."""
    from PIL import Image
    pictures = [Image.fromarray(image(f, scale, oversample, colormap)) for f in frames]
    return write_atomically(path, lambda temporary: pictures[0].save(
        temporary, format="GIF", save_all=True, append_images=pictures[1:],
        duration=int(round(1000 / fps)), loop=0))
