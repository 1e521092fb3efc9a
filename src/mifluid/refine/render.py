"""Images of the presence field (paper §4.1): light proportional to the deformation.

A frame is oversampled by cubic interpolation (``oversample`` pixels per
phyxel), divided by ``scale`` (default: the 99.5th percentile of the whole
record, so that a few peaks do not darken the rest), clipped to [0, 1] and
mapped through a matplotlib colormap (``gray``: black where nothing is, as
in the paper's figures 6 to 8). Rows run from the top of the box down.
"""

import pathlib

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


MOVIES = (".mp4", ".gif")
# imageio-ffmpeg's quality scale (0-10) for MP4: 4 keeps the smoke's gradients and halves the
# file of its default 5 (E3's 401 frames: 0.46 MB against 0.90)
MOVIE_QUALITY = 4


def write_movie(pictures, path, fps=20):
    """Write RGB pictures (an iterable of equal (rows, columns, 3) uint8 arrays) as a movie,
    atomically: MP4 for ``.mp4`` (H.264, yuv420p, through the ffmpeg of imageio-ffmpeg; a
    record of hundreds of frames in half a megabyte), else an animated GIF (one palette per
    frame: tens of megabytes for the same)."""
    path = pathlib.Path(path)
    if path.suffix not in MOVIES:
        raise UsageError(f"{path}: a movie is {' or '.join(MOVIES)}")
    if path.suffix == ".gif":
        from PIL import Image
        frames = [Image.fromarray(p) for p in pictures]
        return write_atomically(path, lambda temporary: frames[0].save(
            temporary, format="GIF", save_all=True, append_images=frames[1:],
            duration=int(round(1000 / fps)), loop=0))
    import imageio_ffmpeg

    def write(temporary):
        writer = None
        for picture in pictures:
            rows, columns = picture.shape[:2]
            even = np.pad(picture, ((0, rows % 2), (0, columns % 2), (0, 0)), mode="edge")
            if writer is None:
                writer = imageio_ffmpeg.write_frames(
                    str(temporary), (even.shape[1], even.shape[0]), fps=fps, codec="libx264",
                    quality=MOVIE_QUALITY, macro_block_size=1, ffmpeg_log_level="error")
                writer.send(None)                             # start ffmpeg
            writer.send(np.ascontiguousarray(even))
        if writer is not None:
            writer.close()
    return write_atomically(path, write)


def write_animation(frames, path, scale, oversample=2, colormap="gray", fps=20):
    """Write frames (time, y, x) as a movie (:func:`write_movie`: .mp4 or .gif), atomically."""
    return write_movie((image(f, scale, oversample, colormap) for f in frames), path, fps)
