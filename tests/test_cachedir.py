"""The one trimming rule of every cache under the cache root (railmbs.cachedir.trim): the
compiled code, the contact tables and the wheel columns are trimmed together below a
size, the least recently used first, by whichever of them writes; a reader marks its file
used; a file another process has open is deleted, never truncated, and that process
still reads it whole. Every test works in a temporary cache root, with a limit of a few
kilobytes set for the test."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from railmbs import cachedir
from railmbs.engines import cache as compiled_cache
from railmbs.model import columncache
from railmbs.model.tables import Column


@pytest.fixture(autouse=True)
def root(monkeypatch, tmp_path) -> Path:
    """An empty cache root of the test, caches on."""
    monkeypatch.setenv(cachedir.CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.delenv(cachedir.NO_CACHE_ENV, raising=False)
    return tmp_path / "cache"


def _file(root: Path, folder: str, name: str, size: int, age: float) -> Path:
    """A cache file of ``size`` bytes last used ``age`` s ago."""
    path = root / folder / (name + (".bin" if folder == "compiled" else ".npz"))
    cachedir.atomic_write(path, bytes(size))
    t = path.stat().st_mtime - age
    os.utime(path, (t, t))
    return path


def _fill(root: Path) -> list[Path]:
    """Two files in each folder, 1000 bytes each, oldest first in the list."""
    return [_file(root, folder, f"{folder}{i}", 1000, 600.0 - 100.0 * (2 * j + i))
            for j, folder in enumerate(cachedir.FOLDERS) for i in range(2)]


def test_valid_every_folder_is_a_cache_of_the_root(root):
    assert set(cachedir.FOLDERS) == {"compiled", "contact", "columns"}
    assert compiled_cache.directory() == root / "compiled"
    from railmbs.contact.geometry import cache_dir
    assert cache_dir() == root / "contact"


def test_valid_trim_deletes_the_oldest_used_of_every_folder_first(root):
    files = _fill(root)
    assert cachedir.trim(3500) == 3                 # 6000 bytes → 3000
    assert [p.exists() for p in files] == [False] * 3 + [True] * 3
    assert cachedir.trim(3500) == 0


def test_valid_a_read_marks_the_file_used(root):
    files = _fill(root)
    cachedir.mark_used(files[0])                    # the oldest, read now: kept
    assert cachedir.trim(1000) == 5
    assert [p.exists() for p in files] == [True] + [False] * 5


def _columns() -> dict[str, Column]:
    return {"a": Column(0.0, 1e-4, np.linspace(0.0, 1.0, 2000), 1999)}


@pytest.mark.parametrize("writer", ["compiled", "columns"])
def test_valid_every_writer_trims_the_whole_root(root, monkeypatch, writer):
    """A write into one folder past the limit (set small for the test) deletes the
    oldest files of the others."""
    files = _fill(root)
    monkeypatch.setattr(cachedir, "MAX_BYTES", 20_000)
    if writer == "compiled":
        compiled_cache.store("k" * 64, {"object": np.zeros(2000)})
        new = compiled_cache.path_of("k" * 64)
    else:
        new = root / "columns" / "new.npz"
        columncache._write(new, _columns())
    size = new.stat().st_size
    assert size > 15_000                            # past the limit with the six others
    assert new.exists()
    kept = [p.exists() for p in files]
    assert sum(p.stat().st_size for p in cachedir.cache_files()) <= 20_000
    assert kept == sorted(kept)                     # the oldest went first
    assert not all(kept)


def test_valid_a_columns_hit_marks_its_file_used(root, monkeypatch):
    table = {"y": np.linspace(-0.01, 0.01, 5), "r": np.ones(5)}
    monkeypatch.setattr(columncache, "_MEMORY", {})
    columncache.cached_columns(table, 1.0, 8e10, 0.28, 0.475, _columns)
    (path,) = (root / "columns").glob("*.npz")
    os.utime(path, (1.0, 1.0))
    monkeypatch.setattr(columncache, "_MEMORY", {})
    got = columncache.cached_columns(table, 1.0, 8e10, 0.28, 0.475,
                                     lambda: pytest.fail("a hit computes nothing"))
    assert np.array_equal(got["a"].values, _columns()["a"].values)
    assert path.stat().st_mtime > 1.0


def test_valid_a_file_open_in_another_process_is_not_corrupted(root):
    path = _file(root, "columns", "open", 200_000, 0.0)
    path.write_bytes(np.random.default_rng(1).bytes(200_000))
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    reader = subprocess.Popen(
        [sys.executable, "-c",
         "import hashlib, sys\n"
         f"fh = open({str(path)!r}, 'rb')\n"
         "print('open', flush=True)\n"
         "sys.stdin.readline()\n"
         "print(hashlib.sha256(fh.read()).hexdigest(), flush=True)\n"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert reader.stdout.readline().strip() == "open"
        deleted = cachedir.trim(0)
        out, _ = reader.communicate("go\n", timeout=60)
    finally:
        if reader.poll() is None:
            reader.kill()
    assert out.strip() == digest                    # read whole after the trim
    if os.name == "posix":
        assert deleted == 1 and not path.exists()


def test_valid_trim_passes_over_writers_temporary_files(root):
    tmp = root / "compiled" / ".x.bin.12345.tmp"
    tmp.parent.mkdir(parents=True)
    tmp.write_bytes(bytes(5000))
    assert cachedir.trim(0) == 0 and tmp.exists()
