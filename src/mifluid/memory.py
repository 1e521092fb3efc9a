"""What this machine can hold: refuse an allocation before making it.

A scene, a grid or a surface whose arrays would not fit in the machine's physical memory is
refused with its size and the memory there is (a MemoryError traceback after minutes of
trying helps nobody).
"""

import os

from .errors import MifluidError


class TooLarge(MifluidError, ValueError):
    """An allocation larger than the machine's memory (names what asked for it)."""


def physical_memory():
    """Bytes of physical memory of this machine."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def gib(count):
    return f"{count / 2 ** 30:.3g} GiB"


def too_large(needed, what):
    """Why ``needed`` bytes, asked for by ``what`` (e.g. "a grid of 10⁸ nodes × 400 frames"),
    cannot be held here, or None if the physical memory holds them."""
    available = physical_memory()
    if needed <= available:
        return None
    return f"{what} needs {gib(needed)}, more than this machine's {gib(available)} of memory"


def check_fits(needed, what, advice):
    """Raise :class:`TooLarge` (:func:`too_large`), ``advice`` saying what to change."""
    reason = too_large(needed, what)
    if reason is not None:
        raise TooLarge(f"{reason}: {advice}")
