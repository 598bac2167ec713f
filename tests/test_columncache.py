"""The disk cache of the profile contact law's wheel columns (railmbs.model.columncache):
a hit gives exactly the columns computed, anything they depend on is in the key, a
damaged file is computed again, --no-cache neither reads nor writes, and a profile
vehicle whose tables and columns are cached loads without importing scipy."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from railmbs.contact.shipped import shipped_table
from railmbs.model import columncache
from railmbs.model.wheelrail import wheel_columns

ROOT = Path(__file__).resolve().parents[1]
G, NU, R0 = 82e9, 0.28, 0.4785


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("RAILMBS_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("RAILMBS_NO_CACHE", raising=False)
    monkeypatch.setattr(columncache, "_MEMORY", {})
    return tmp_path


@pytest.fixture(scope="module")
def table():
    return shipped_table("1520 new/R65", radius=R0)


def _same(a, b):
    assert list(a) == list(b)
    for k in a:
        assert (a[k].x0, a[k].dx, a[k].last) == (b[k].x0, b[k].dx, b[k].last), k
        assert np.array_equal(a[k].values, b[k].values), k
        assert np.array_equal(a[k].steps, b[k].steps) and a[k].inv_dx == b[k].inv_dx, k


def _cached(table, side=1.0, g=G, nu=NU, r0=R0, calls=None):
    def compute():
        if calls is not None:
            calls.append(1)
        return wheel_columns(table, side, g, nu, r0)
    return columncache.cached_columns(table, side, g, nu, r0, compute)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_hit_from_disk_is_the_computed_columns(cache_dir, table, side):
    calls: list = []
    first = _cached(table, side, calls=calls)
    columncache._MEMORY.clear()                       # a new process: from the file
    again = _cached(table, side, calls=calls)
    assert len(calls) == 1 and len(list((cache_dir / "columns").glob("*.npz"))) == 1
    _same(again, wheel_columns(table, side, G, NU, R0))
    _same(first, again)


@pytest.mark.parametrize("change", ["side", "shear_modulus", "poisson", "radius", "table",
                                    "source"])
def test_what_the_columns_depend_on_is_in_the_key(cache_dir, table, change, monkeypatch):
    base = columncache.columns_key(table, 1.0, G, NU, R0)
    t = {"y": table["y"], **{k: v.copy() for k, v in table.data.items()}}
    args = {"side": (table, -1.0, G, NU, R0), "shear_modulus": (table, 1.0, 1.01 * G, NU, R0),
            "poisson": (table, 1.0, G, 0.3, R0), "radius": (table, 1.0, G, NU, None),
            "table": (t, 1.0, G, NU, R0), "source": (table, 1.0, G, NU, R0)}[change]
    if change == "table":
        assert columncache.columns_key(t, 1.0, G, NU, R0) == base   # the same content
        t["kwx_right"][150] *= 1.0 + 1e-12
    if change == "source":
        import railmbs.version
        monkeypatch.setattr(railmbs.version, "_SOURCE", "0" * 64)
    assert columncache.columns_key(*args) != base


def test_a_damaged_file_is_computed_again(cache_dir, table):
    calls: list = []
    _cached(table, calls=calls)
    (f,) = (cache_dir / "columns").glob("*.npz")
    f.write_bytes(f.read_bytes()[:100])
    columncache._MEMORY.clear()
    _same(_cached(table, calls=calls), wheel_columns(table, 1.0, G, NU, R0))
    assert len(calls) == 2


def test_no_cache_neither_reads_nor_writes(cache_dir, table, monkeypatch):
    monkeypatch.setenv("RAILMBS_NO_CACHE", "1")
    calls: list = []
    _cached(table, calls=calls)
    _cached(table, calls=calls)
    assert len(calls) == 2 and not (cache_dir / "columns").exists()


def test_a_cached_profile_vehicle_loads_without_scipy(tmp_path):
    """scipy (0.5-2 s to import here) only computes tables and columns: a second load of
    the loaded gondola on profiles imports none of it."""
    code = ("import sys, railmbs; railmbs.load('vehicles/gondola_loaded_profiles.yaml'); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))")
    env = dict(os.environ, RAILMBS_CACHE_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    env.pop("RAILMBS_NO_CACHE", None)
    first = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           cwd=ROOT, env=env, timeout=300)
    assert first.returncode == 0, first.stderr
    assert "scipy" in first.stdout                   # computed: scipy used
    second = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=ROOT, env=env, timeout=300)
    assert second.returncode == 0, second.stderr
    assert second.stdout.strip() == "[]"
