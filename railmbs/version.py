"""The version of railmbs (one place; recorded in every run), the digest of its source
(what caches of computed data are keyed by, so that any change of the code invalidates
them) and the versions of installed distributions."""

from __future__ import annotations

import hashlib
from pathlib import Path

__version__ = "0.1.0"

_SOURCE: str | None = None


def source_digest() -> str:
    """SHA-256 (hex) of railmbs' Python source files (names and contents), computed once
    per process."""
    global _SOURCE
    if _SOURCE is None:
        package = Path(__file__).resolve().parent
        h = hashlib.sha256()
        for path in sorted(package.rglob("*.py")):
            h.update(str(path.relative_to(package)).encode() + b"\0")
            h.update(path.read_bytes() + b"\0")
        _SOURCE = h.hexdigest()
    return _SOURCE


_INSTALLED: dict[str, str] = {}


def installed_version(name: str) -> str:
    """The version of the installed distribution ``name`` (looked up once per process),
    from the name of its ``NAME-VERSION.dist-info`` directory beside the package (the
    wheel format's rule), without importing it or importlib.metadata (20-35 ms to
    import, of a 0.6 s run); importlib.metadata where there is no such directory
    (another kind of install); "not installed" if neither finds it.

    Parameters
    ----------
    name : str
        The distribution's (and its top-level package's) name.
    """
    if name in _INSTALLED:
        return _INSTALLED[name]
    from importlib.util import find_spec
    try:
        spec = find_spec(name)
    except (ImportError, ValueError):
        spec = None
    version = None
    if spec is not None and spec.origin:
        site = Path(spec.origin).resolve().parent.parent
        found = sorted(site.glob(f"{name}-*.dist-info"))
        if len(found) == 1:
            version = found[0].name[len(name) + 1:-len(".dist-info")]
    if version is None:
        from importlib import metadata
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            version = "not installed"
    _INSTALLED[name] = version
    return version
