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


def check_fits(needed, what, advice):
    """Raise :class:`TooLarge` if ``needed`` bytes exceed the physical memory: ``what`` asked
    for them (e.g. "a grid of 10⁸ nodes × 400 frames"), ``advice`` says what to change."""
    available = physical_memory()
    if needed > available:
        raise TooLarge(f"{what} needs {gib(needed)}, more than this machine's "
                       f"{gib(available)} of memory: {advice}")
