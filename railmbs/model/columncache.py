"""A disk cache of the profile contact law's wheel columns
(:func:`railmbs.model.wheelrail.wheel_columns`): the Hertz and Kalker constants of every
table row need scipy's elliptic integrals, and importing scipy.special alone takes
0.3-1 s, most of loading a profile vehicle whose contact table is cached already.

A file is named by the SHA-256 of everything the columns depend on: the table's columns
(every one, with the grid), the wheel's side, G, ν and the rolling radius, railmbs'
version and the digest of its source files (any change of the code invalidates), and
numpy's and scipy's versions. It lives in ``columns/`` under
:func:`railmbs.cachedir.cache_root`, is written atomically, and a damaged file is
computed again; the folder is trimmed with the others (:func:`railmbs.cachedir.trim`); ``--no-cache`` (``RAILMBS_NO_CACHE``) neither reads nor writes it.
"""

from __future__ import annotations

import hashlib
import io
from typing import Any, Callable

import numpy as np

from railmbs.cachedir import cache_root, enabled, mark_used, write_cached
from railmbs.model.tables import Column
from railmbs.version import __version__, installed_version, source_digest

FORMAT = "railmbs wheel columns 1"
"""Changes with the layout of a file."""

_MEMORY: dict[str, dict[str, Column]] = {}
"""Columns of this process by key (a vehicle's links share a few tables)."""


def _table_arrays(table: Any) -> dict[str, np.ndarray]:
    data = getattr(table, "data", None)
    names = (["y", *data] if isinstance(data, dict) else list(table))
    return {str(k): np.ascontiguousarray(table[k], dtype=float) for k in names}


def columns_key(table: Any, side: float, shear_modulus: float, poisson: float,
                radius: float | None) -> str:
    """The key of the columns (see the module docstring).

    Parameters
    ----------
    table : mapping or ContactTable
        The contact table.
    side : float
        +1 (right wheel) or −1 (left).
    shear_modulus : float, Pa
    poisson : float, -
    radius : float or None, m
        The link's nominal rolling radius.
    """
    h = hashlib.sha256()
    for part in (FORMAT, __version__, source_digest(), np.__version__,
                 installed_version("scipy"), repr((float(side), float(shear_modulus),
                                                   float(poisson), radius))):
        h.update(str(part).encode() + b"\0")
    for name, a in sorted(_table_arrays(table).items()):
        h.update(name.encode() + b"\0" + a.dtype.str.encode() + repr(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _read(path) -> dict[str, Column] | None:
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["format"]) != FORMAT:
                return None
            names = [str(n) for n in z["names"]]
            return {n: Column(float(z[f"{n}.x0"]), float(z[f"{n}.dx"]), z[f"{n}.values"],
                              int(z[f"{n}.last"])) for n in names}
    except Exception:           # noqa: BLE001 - a damaged or foreign file is a miss
        return None


def _write(path, columns: dict[str, Column]) -> None:
    arrays: dict[str, np.ndarray] = {"format": np.array(FORMAT),
                                     "names": np.array(list(columns), dtype=str)}
    for n, c in columns.items():
        arrays.update({f"{n}.x0": np.array(float(c.x0)), f"{n}.dx": np.array(float(c.dx)),
                       f"{n}.values": np.asarray(c.values), f"{n}.last": np.array(int(c.last))})
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    write_cached(path, buf.getvalue())      # a read-only cache is not an error


def cached_columns(table: Any, side: float, shear_modulus: float, poisson: float,
                   radius: float | None, compute: Callable[[], dict[str, Column]]
                   ) -> dict[str, Column]:
    """The wheel columns of these arguments: from this process, the disk cache, or
    ``compute()`` (then stored).

    Parameters
    ----------
    table, side, shear_modulus, poisson, radius
        As :func:`columns_key`.
    compute : callable
        Makes the columns (:func:`railmbs.model.wheelrail.wheel_columns` of the same
        arguments); called on a miss.

    Returns
    -------
    dict of Column
    """
    if not enabled():
        return compute()
    key = columns_key(table, side, shear_modulus, poisson, radius)
    if key in _MEMORY:
        return dict(_MEMORY[key])
    path = cache_root() / "columns" / f"{key}.npz"
    found = _read(path) if path.is_file() else None
    if found is None:
        found = compute()
        _write(path, found)
    else:
        mark_used(path)
    _MEMORY[key] = found
    return dict(found)
