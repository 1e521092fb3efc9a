"""The kernel cache: a second process loads what the first compiled, gets the same bits, and
the cache does not grow."""

import os
import subprocess
import sys

import numpy as np
import xarray as xr


def _run(tmp_path, name, cache):
    out = tmp_path / f"{name}.nc"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    subprocess.run([sys.executable, "-m", "mifluid", "run", "config/scenes/example.yaml",
                    "-o", str(out), "--threads", "1", "--set", "duration=0.1 s"],
                   env=env, check=True, capture_output=True)
    return out


def _entries(cache):
    return sorted(p.relative_to(cache) for p in cache.rglob("*") if p.is_file())


def test_second_run_hits_the_cache_with_the_same_bits(tmp_path):
    cache = tmp_path / "numba"
    first = _run(tmp_path, "first", cache)
    entries = _entries(cache)
    assert any(str(p).endswith(".nbi") and "neighbours" in str(p) for p in entries)
    sizes = {p: (cache / p).stat().st_size for p in entries}
    second = _run(tmp_path, "second", cache)
    assert _entries(cache) == entries                      # nothing new compiled or indexed
    assert {p: (cache / p).stat().st_size for p in entries} == sizes
    with xr.open_dataset(first) as a, xr.open_dataset(second) as b:
        for name in ("x", "y", "vx", "vy", "kinetic_energy", "potential_energy"):
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


def test_each_specialisation_has_its_own_cache_file():
    """Two processes compiling different specialisations at once must not share an index (numba
    numbers a file's entries as it read them, and could pair one's entry with the other's
    code: a kernel of the wrong specialisation, silently)."""
    from mifluid.engine.kernels import engine_kernels
    files = {engine_kernels(dim)[1]._cache._cache_file._index_name for dim in (2, 3)}
    assert len(files) == 2
