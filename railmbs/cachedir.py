"""Where railmbs keeps what it can compute again (compiled code, contact tables), and how
it writes a file there so that parallel writers never leave a half-written one.

The root is ``$RAILMBS_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/railmbs`` (by default
``~/.cache/railmbs``; without a home directory, under the temporary directory). Each kind
of cached data has its own folder below it (:data:`FOLDERS`: ``compiled/``, ``contact/``,
``columns/``). Deleting the root clears every cache; nothing in it is needed to reproduce a
result.

One trimming rule holds for all of them (:func:`trim`, run by every writer after it
writes, :func:`write_cached`): the files of every folder together are kept below :data:`MAX_BYTES`, the least
recently used deleted first (a reader marks a file used, :func:`mark_used`). A file is
only ever deleted, never truncated, so a process that has it open keeps reading the whole
file (POSIX; where an open file cannot be deleted, it is left for the next trim).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

CACHE_ENV = "RAILMBS_CACHE_DIR"
"""Environment variable naming the cache root."""

NO_CACHE_ENV = "RAILMBS_NO_CACHE"
"""Environment variable switching the caches of compiled code and wheel columns off (any
value but empty or ``0``); set by ``--no-cache`` so that a sweep's worker processes
inherit it."""


MAX_BYTES = 512 * 2**20
"""Every cache under the root together is trimmed below this size (bytes), least recently
used first (the loaded gondola's compiled code with its Jacobian takes 0.5 MB, a contact
table or a wheel's columns ~0.1 MB; a parameter sweep writes a compiled file per distinct
set of parameters)."""

FOLDERS = {"compiled": "*.bin", "contact": "*.npz", "columns": "*.npz"}
"""Each cache's folder under the root and the pattern of its files: the compiled code
(:mod:`railmbs.engines.cache`), the contact tables (:func:`railmbs.contact.geometry.contact_table`)
and the profile law's wheel columns (:mod:`railmbs.model.columncache`)."""


def enabled() -> bool:
    """Whether the caches of compiled code and wheel columns are read and written."""
    return os.environ.get(NO_CACHE_ENV, "") in ("", "0")


def cache_root() -> Path:
    """The cache root (see the module docstring)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if not xdg:
        try:
            xdg = str(Path.home() / ".cache")
        except (RuntimeError, KeyError):     # no home directory: the temporary one
            xdg = tempfile.gettempdir()
    return Path(xdg) / "railmbs"


def atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same directory and
    :func:`os.replace` (atomic on POSIX and Windows): a reader sees the whole file or the
    one before, and parallel writers each write their own temporary file.

    Parameters
    ----------
    path : Path
        The file (its directory is made if missing).
    data : bytes
        Its content.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name[:24]}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_cached(path: Path, data: bytes) -> bool:
    """Write a cache file (:func:`atomic_write`), then :func:`trim` every cache.

    Parameters
    ----------
    path : Path
        The file, in a folder of :data:`FOLDERS` under :func:`cache_root`.
    data : bytes
        Its content.

    Returns
    -------
    bool
        False if the cache is not writable (never an error: a cache that cannot be
        written never fails a run).
    """
    try:
        atomic_write(path, data)
    except OSError:
        return False
    trim()
    return True


def mark_used(path: Path) -> None:
    """Mark a cache file used now (its modification time): :func:`trim` keeps it longest.

    Parameters
    ----------
    path : Path
        The file (a missing or read-only one is passed over).
    """
    try:
        os.utime(path)
    except OSError:
        pass


def cache_files() -> list[Path]:
    """Every cache file under the root, of every folder of :data:`FOLDERS` (the
    temporary files of writers at work are not among them)."""
    root = cache_root()
    return [p for folder, pattern in FOLDERS.items() for p in (root / folder).glob(pattern)]


def trim(limit: int | None = None) -> int:
    """Delete the least recently used cache files, of every folder together, until they
    hold at most ``limit`` bytes.

    Parameters
    ----------
    limit : int, optional
        Bytes (default :data:`MAX_BYTES`).

    Returns
    -------
    int
        The number of files deleted.
    """
    limit = MAX_BYTES if limit is None else limit
    files = []
    for p in cache_files():
        try:
            st = p.stat()
        except OSError:                  # deleted meanwhile by another process
            continue
        files.append((st.st_mtime, st.st_size, p))
    total = sum(size for _, size, _ in files)
    deleted = 0
    for _, size, p in sorted(files, key=lambda x: x[0]):
        if total <= limit:
            break
        try:
            p.unlink()
        except FileNotFoundError:        # another process trimmed it first
            pass
        except OSError:                  # in use where that forbids deleting: kept
            continue
        else:
            deleted += 1
        total -= size
    return deleted
