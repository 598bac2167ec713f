"""Where railmbs keeps what it can compute again (compiled code, contact tables), and how
it writes a file there so that parallel writers never leave a half-written one.

The root is ``$RAILMBS_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/railmbs`` (by default
``~/.cache/railmbs``; without a home directory, under the temporary directory). Each kind
of cached data has its own folder below it (``compiled/``, ``contact/``). Deleting the root
clears every cache; nothing in it is needed to reproduce a result.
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
