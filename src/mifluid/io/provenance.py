"""Which code wrote a file."""

import pathlib
import subprocess

from .. import __version__


def code_version():
    """Package version, with the git commit when run from a checkout."""
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, cwd=pathlib.Path(__file__).parent, timeout=5)
        if commit.returncode == 0:
            return f"{__version__}+g{commit.stdout.strip()}"
    except (OSError, subprocess.SubprocessError):
        pass
    return __version__
