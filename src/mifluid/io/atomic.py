"""Atomic writing: a file appears complete under its name, or not at all."""

import os
import pathlib

from ..errors import OutputError


def check_output(path, inputs=()):
    """Refuse, before any work is done, an output ``path`` that is a folder, that is one of
    the ``inputs`` (writing it would destroy it), or whose folder cannot be written (the
    nearest existing one: :func:`write_atomically` makes the missing ones)."""
    path = pathlib.Path(path)
    if path.is_dir():
        raise OutputError(f"{path}: is a folder; give a file name to write the result to")
    for source in inputs:
        if path.exists() and pathlib.Path(source).exists() and os.path.samefile(path, source):
            raise OutputError(f"{path}: is the input {source}; writing there would destroy it")
    folder = path.absolute().parent
    while not folder.exists():
        folder = folder.parent
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: cannot write in {folder} (not a writable folder)")


def write_atomically(path, write):
    """Call ``write(temporary_path)``, then rename the file to ``path``: never a half file."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.stem}.tmp-{os.getpid()}{path.suffix}")   # keeps the type
    try:
        write(temporary)
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
    return path


def write_netcdf(dataset, path, compress=False):
    """Write ``dataset`` to ``path`` atomically (NetCDF4; ``compress``: zlib on every variable)."""
    encoding = {name: {"zlib": True, "complevel": 4} for name in dataset.data_vars} if compress else None
    return write_atomically(path, lambda temporary: dataset.to_netcdf(
        temporary, engine="netcdf4", encoding=encoding))


def write_text(text, path):
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    return write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))
