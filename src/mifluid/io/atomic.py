"""Atomic writing: a file appears complete under its name, or not at all."""

import contextlib
import glob
import os
import pathlib
import shutil
import signal
import sys
import threading
from typing import TYPE_CHECKING

from ..errors import OutputError
from . import conventions

if TYPE_CHECKING:
    import xarray as xr


def check_output(path, inputs=(), folder=False):
    """Refuse, before any work is done, an output ``path`` that is a folder (a file, for an
    output that is a ``folder``), that is one of the ``inputs`` (writing it would destroy it),
    or whose folder cannot be written (the nearest existing one: :func:`write_atomically`
    makes the missing ones)."""
    path = pathlib.Path(path)
    if path.is_dir() and not folder:
        raise OutputError(f"{path}: is a folder; give a file name to write the result to")
    if folder and path.exists() and not path.is_dir():
        raise OutputError(f"{path}: is a file; give a folder name to write to")
    for source in inputs:
        if path.exists() and pathlib.Path(source).exists() and os.path.samefile(path, source):
            raise OutputError(f"{path}: is the input {source}; writing there would destroy it")
    folder = path.absolute().parent
    while not folder.exists():
        folder = folder.parent
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: cannot write in {folder} (not a writable folder)")


# The signals whose default action ends the process (Python turns SIGINT into Ctrl-C's
# KeyboardInterrupt and ignores SIGPIPE): SIGTERM (``timeout``, ``kill``, a batch scheduler),
# SIGHUP (a closing terminal), SIGQUIT, SIGUSR1/2, SIGALRM.
TERMINATING = tuple(getattr(signal, name) for name in
                    ("SIGTERM", "SIGHUP", "SIGQUIT", "SIGUSR1", "SIGUSR2", "SIGALRM")
                    if hasattr(signal, name))


class Terminated(KeyboardInterrupt):
    """One of :data:`TERMINATING`, raised like Ctrl-C so that every ``finally`` runs and no
    temporary file is left behind (see :func:`terminate_like_ctrl_c`); ``signum`` says which
    (the exit status is 128 + it, as for a process the signal ended)."""

    def __init__(self, signum=signal.SIGTERM):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


# The signals whose Terminated was raised: one raised inside a callback from C (numba's
# compiler calls back into Python while it compiles) is printed and dropped there, so the
# run would go on; :func:`raise_swallowed_termination` raises it again at a safe point.
_RAISED = []


def _raise_terminated(signum, frame):
    _RAISED.append(signum)
    raise Terminated(signum)


def raise_swallowed_termination():
    """Raise :class:`Terminated` again for a signal caught within :func:`terminate_like_ctrl_c`
    whose exception was dropped where it was raised (see ``_RAISED``); nothing otherwise. For
    the safe points of a long run, such as each recorded frame."""
    if _RAISED:
        raise Terminated(_RAISED[-1])


def drop_stdout():
    """Send the process's stdout to /dev/null from now on: its reader has gone (a closed pipe,
    ``mifluid … | head``), and what is still buffered or printed later, the exit's flush
    included, must not raise again."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


@contextlib.contextmanager
def terminate_like_ctrl_c():
    """Within: each of :data:`TERMINATING` raises :class:`Terminated` instead of ending the
    process outright (from the main thread only, where Python handles signals)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {number: signal.signal(number, _raise_terminated) for number in TERMINATING}
    try:
        yield
        raise_swallowed_termination()     # a run that went on after its signal was dropped
    finally:
        _RAISED.clear()
        for number, handler in previous.items():
            signal.signal(number, handler)


@contextlib.contextmanager
def signals_deferred():
    """Within: Ctrl-C and the :data:`TERMINATING` signals are held and act when the block ends (from the main thread
    only, where Python runs its handlers). A write into an HDF5 file stopped halfway can
    leave the library's lock held and the process hanging at exit. The handlers are replaced,
    not the signal mask: a signal the main thread blocks is taken by another thread (numba's
    workers) and Python runs its handler in the main thread all the same."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held = []
    previous = {number: signal.signal(number, lambda caught, frame: held.append(caught))
                for number in (signal.SIGINT, *TERMINATING)}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        if held:
            handler = previous[held[0]]
            if callable(handler):
                handler(held[0], None)
            elif handler != signal.SIG_IGN:             # the default action, now
                os.kill(os.getpid(), held[0])


def _remove_stale_temporaries(path):
    """Delete the temporaries of ``path`` left by processes that no longer run (killed with
    SIGKILL, a power cut): ``.STEM.tmp-PID.SUFFIX`` beside it."""
    for stale in path.parent.glob(f".{glob.escape(path.stem)}.tmp-*{path.suffix}"):
        pid = stale.name[len(path.stem) + 6:len(stale.name) - len(path.suffix)]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            stale.unlink(missing_ok=True)
        except PermissionError:        # alive, someone else's
            pass


def temporary_for(path):
    """The temporary name of ``path`` for this process, beside it (same suffix, hidden);
    temporaries that dead processes left for ``path`` are removed first."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_temporaries(path)
    return path.with_name(f".{path.stem}.tmp-{os.getpid()}{path.suffix}")   # keeps the type


def move_into_place(temporary, path):
    """Rename a complete ``temporary`` to ``path`` (atomic on one file system), with the mode
    a new file (folder) of the user's umask has, whatever the library that wrote it chose."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(temporary, (0o777 if os.path.isdir(temporary) else 0o666) & ~mask)
    os.replace(temporary, path)
    return pathlib.Path(path)


def write_atomically(path, write):
    """Call ``write(temporary_path)``, then rename the file to ``path``: never a half file.
    Temporaries that dead processes left for ``path`` are removed first. A write the system
    refuses (a full disk, a file-size limit, a folder that cannot be made) raises
    :class:`OutputError` naming ``path`` (netCDF reports a full disk as a RuntimeError)."""
    path = pathlib.Path(path)
    temporary = None
    try:
        temporary = temporary_for(path)
        write(temporary)
        move_into_place(temporary, path)
    except (OSError, RuntimeError) as error:
        raise OutputError(f"{path}: could not be written ({system_reason(path, error)}); "
                          "nothing was left there") from None
    finally:
        if temporary is not None:
            temporary.unlink(missing_ok=True)
    return path


def system_reason(path, error):
    """Why the system refused a write to ``path``, in words: the error's own (an OSError's
    strerror) or, for a library that reports only its own failure (netCDF/HDF5: "HDF error"),
    what the system says now: a full disk, a file-size limit."""
    if isinstance(error, OSError) and error.strerror:
        return f"{error.strerror} [errno {error.errno}]: {error.filename or path}"
    reasons = []
    try:
        import resource
        limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
        if limit != resource.RLIM_INFINITY:
            reasons.append(f"a file-size limit of {limit:,} bytes (ulimit -f)")
    except (ImportError, ValueError, OSError):
        pass
    folder = pathlib.Path(path).absolute().parent
    while not folder.exists():
        folder = folder.parent
    if shutil.disk_usage(folder).free < 2 ** 20:
        reasons.append(f"the disk of {folder} is full")
    return f"{error}: " + " and ".join(reasons) if reasons else str(error)


def write_netcdf(dataset: "xr.Dataset", path: "str | os.PathLike",
                 compress: bool = False) -> pathlib.Path:
    """Write ``dataset`` to ``path`` atomically (NetCDF4, with :mod:`conventions`' encoding;
    ``compress``: zlib on every data variable)."""
    encoding = conventions.encoding(dataset)
    if compress:
        encoding.update({name: {"zlib": True, "complevel": 4} for name in dataset.data_vars})
    return write_atomically(path, lambda temporary: dataset.to_netcdf(
        temporary, engine="netcdf4", encoding=encoding))


def write_text(text, path):
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    return write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))
