"""Wheel and rail profiles: curves (lateral coordinate, height) with their source.

Conventions (SI inside; mm only in files)::

    wheel (right wheel seen from behind)          rail (right rail)
                                                           z up
      flange back   taping line                     gauge   |   field
         |            |                             side    |   side
         |   flange   |  tread                        ______|______  z = 0 at the top
         |   /\\_______|________  f up = larger radius   /      |      \\
         |  /         |        \\                      |       |       |
      s = -70 mm      s = 0   s -> field side         u < 0   u = 0   u > 0

- wheel: ``s`` lateral from the taping line, positive towards the field side (away
  from the flange); ``f(s)`` the radius increase above the taping-line radius
  (positive towards the flange tip). ``flange_back`` is the ``s`` of the flange back
  (inner face), -70 mm for EN 13715 profiles.
- rail: ``u`` lateral, positive towards the field side, ``z`` height, positive up.
  ``inclination`` is the cant already in the coordinates (rad; 0 for an upright profile,
  atan(1/40) for the Manchester benchmark's UIC60).

Readers: plain two-column text/CSV (:func:`read_text`), MiniProf ``.ban``/``.whl``
(:func:`read_miniprof`), SIMPACK ``.prr``/``.prw`` (:func:`read_simpack`);
:func:`read_profile` picks by the file's suffix. A bad file raises
:class:`~railmbs.errors.InputFileError` naming the file and line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from railmbs.errors import InputFileError

MIN_POINTS = 10
"""Fewest points a profile may have."""

TIP_ZONE = 1e-3
"""Within this height (m) of a wheel's flange tip the points need not be a function of
the lateral coordinate (measured tips wiggle); the fit keeps the points that advance."""

CONTACT_DEPTH_FIELD = 0.005
"""The same on the rail's field side (m): the wheel's outer tread stays above it, and
worn heads overhang lower down."""

REVERSAL_TOL = 5e-5
"""Backward steps of the lateral coordinate up to this (m) are measurement noise (measured
files round to 0.01 mm, and vertical faces repeat a coordinate); the fit drops them.
Larger ones mean the profile is not a function of the lateral coordinate."""

CONTACT_DEPTH_RAIL = 0.016
"""Depth below the rail's top (m) down to which a rail profile must be a function of
the lateral coordinate (the gauge is measured at 13-14 mm; contact happens above)."""

EXTENT_MM = {"wheel": ((40.0, 250.0), (5.0, 80.0)), "rail": ((20.0, 200.0), (2.0, 200.0))}
"""Plausible lateral and height extents (mm) of a profile's points; outside them the
units are wrong (metres or micrometres read as mm)."""


@dataclass(frozen=True)
class Profile:
    """A wheel or rail profile.

    Parameters
    ----------
    kind : {"wheel", "rail"}
    y : ndarray, m
        Lateral coordinate (wheel: ``s`` from the taping line; rail: ``u``), positive
        towards the field side, in the order of the curve.
    z : ndarray, m
        Height (wheel: radius increase above the taping line; rail: height, up).
    name : str
        Short name.
    source : str
        Where the coordinates came from.
    path : str
        File read ("" when built in code).
    confirmed : bool
        False when the geometry is from a secondary or remembered source.
    flange_back : float or None, m
        Wheel: ``s`` of the flange back (inner face); None when the file does not say.
    inclination : float, rad
        Rail: cant already in the coordinates (0: upright).
    lines : ndarray of int
        Line of each point in its file (0 when built in code): error messages name it.
    """

    kind: str
    y: np.ndarray
    z: np.ndarray
    name: str = ""
    source: str = ""
    path: str = ""
    confirmed: bool = True
    flange_back: float | None = None
    inclination: float = 0.0
    lines: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))

    def with_reference(self, flange_back: float | None = None,
                       taping_line_shift: float = 0.0) -> "Profile":
        """The same wheel with its reference points set.

        Parameters
        ----------
        flange_back : float, optional, m
            ``s`` of the flange back in the new coordinates.
        taping_line_shift : float, m
            Move the taping line (origin of ``s``) by this much towards the field side;
            ``f`` is re-referenced to the new taping line's radius.
        """
        y = self.y - taping_line_shift
        z = self.z - float(np.interp(0.0, *_ascending(y, self.z)))
        fb = self.flange_back if flange_back is None else flange_back
        if fb is not None and flange_back is None:
            fb = fb - taping_line_shift
        return replace(self, y=y, z=z, flange_back=fb)

    def describe(self) -> str:
        """One line: name, kind, source, confirmed or not."""
        mark = "" if self.confirmed else " [UNCONFIRMED geometry]"
        return f"{self.kind} profile {self.name!r} ({self.source}){mark}"

    def content_key(self) -> bytes:
        """Bytes identifying the geometry (for caches)."""
        meta = f"{self.kind}|{self.flange_back}|{self.inclination}".encode()
        return meta + np.ascontiguousarray(self.y).tobytes() + \
            np.ascontiguousarray(self.z).tobytes()


def _ascending(y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(y, kind="stable")
    return y[order], z[order]


# --------------------------------------------------------------------- checks
def _where(path: str, lines: np.ndarray, i: int) -> str:
    line = int(lines[i]) if len(lines) > i else 0
    return f"{path or '<profile>'}, line {line}" if line else f"{path or '<profile>'}"


def check_profile(p: Profile) -> Profile:
    """Refuse a profile that cannot be right; returns it unchanged.

    Checks: at least :data:`MIN_POINTS` points, all finite, plausible extents (units),
    no self-intersection, and a function of the lateral coordinate where contact can
    happen (wheel: from the flange tip to the field side; rail: from the top down to
    :data:`CONTACT_DEPTH_RAIL` on both sides).

    Raises
    ------
    InputFileError
        With the file, the line and what was expected.
    """
    path, n = p.path, len(p.y)
    if p.kind not in ("wheel", "rail"):
        raise InputFileError(f"{path}: profile kind {p.kind!r}; expected 'wheel' or 'rail'")
    if n < MIN_POINTS:
        raise InputFileError(f"{path}: {n} profile points; expected at least {MIN_POINTS}")
    bad = np.flatnonzero(~(np.isfinite(p.y) & np.isfinite(p.z)))
    if bad.size:
        raise InputFileError(f"{_where(path, p.lines, bad[0])}: coordinate is not a finite "
                             "number (NaN or inf); expected two finite numbers (mm)")
    (lo_y, hi_y), (lo_z, hi_z) = EXTENT_MM[p.kind]
    ext_y = (p.y.max() - p.y.min()) * 1e3
    ext_z = (p.z.max() - p.z.min()) * 1e3
    if not (lo_y <= ext_y <= hi_y and lo_z <= ext_z <= hi_z):
        hint = "metres read as mm?" if ext_y < lo_y else "micrometres or inches?" \
            if ext_y > hi_y else "check the columns"
        raise InputFileError(f"{path}: the {p.kind} profile spans {ext_y:.4g} mm laterally "
                             f"and {ext_z:.4g} mm in height; a {p.kind} profile spans "
                             f"{lo_y:g}-{hi_y:g} mm and {lo_z:g}-{hi_z:g} mm ({hint})")
    _check_self_intersection(p)
    lo, hi = contact_range(p)
    if p.kind == "wheel":         # measured flange tips wiggle: checked from TIP_ZONE down
        lo, hi = _below_tip(p, lo, hi)
    d = np.diff(p.y[lo:hi + 1])
    step = np.sign(np.median(d)) if d.size else 1.0
    wrong = np.flatnonzero(d * step < -REVERSAL_TOL)
    if p.kind == "rail":
        wrong = np.array([k for k in wrong if _visible(p, lo, lo + int(k) + 1, step)], int)
    if wrong.size:
        i = lo + int(wrong[0]) + 1
        raise InputFileError(f"{_where(path, p.lines, i)}: the {p.kind} profile turns back "
                             f"on itself at lateral {p.y[i] * 1e3:.4f} mm (height "
                             f"{p.z[i] * 1e3:.4f} mm); expected a function of the lateral "
                             "coordinate where contact can happen")
    return p


def _visible(p: Profile, lo: int, i: int, step: float) -> bool:
    """Whether point ``i`` of a rail, reached by a backward step, is visible from above:
    higher than the curve already traced at its lateral position (a worn head's undercut
    gauge face lies below it and no wheel reaches it; a reversed crown does not)."""
    y, z = p.y[lo:i] * step, p.z[lo:i]
    order = np.argsort(y)
    ahead = np.maximum.accumulate(y[order]) <= y[order]
    ys, zs = y[order][ahead], z[order][ahead]
    return bool(p.z[i] > np.interp(p.y[i] * step, ys, zs) + REVERSAL_TOL)


def _below_tip(p: Profile, lo: int, hi: int) -> tuple[int, int]:
    """The part of a wheel's contact range from TIP_ZONE below the flange tip on."""
    idx = np.arange(lo, hi + 1)
    tip = int(np.argmax(p.z[lo:hi + 1])) + lo
    flank = idx[(p.z[idx] <= p.z[tip] - TIP_ZONE)]
    if flank.size == 0:
        return lo, hi
    if tip == lo:
        return int(flank[0]), hi
    return lo, int(flank[-1])


def contact_range(p: Profile) -> tuple[int, int]:
    """Index range (inclusive) of the points where contact can happen.

    Wheel: from the flange tip (highest ``f`` at ``s <= 0``) to the field-side end.
    Rail: the contiguous run of points within :data:`CONTACT_DEPTH_RAIL` of the top on
    the gauge side (u below the top's) and :data:`CONTACT_DEPTH_FIELD` on the field side.
    """
    n = len(p.y)
    if p.kind == "wheel":
        flange_side = np.flatnonzero(p.y <= 0.0)       # the flange lies at s < 0
        tip = int(flange_side[np.argmax(p.z[flange_side])]) if flange_side.size \
            else int(np.argmin(p.y))
        field_end = int(np.argmax(p.y))
        return (min(tip, field_end), max(tip, field_end))
    top = int(np.argmax(p.z))
    depth = np.where(p.y <= p.y[top], CONTACT_DEPTH_RAIL, CONTACT_DEPTH_FIELD)
    near = p.z >= p.z[top] - depth
    lo = top
    while lo > 0 and near[lo - 1]:
        lo -= 1
    hi = top
    while hi < n - 1 and near[hi + 1]:
        hi += 1
    return lo, hi


def _overlapping_pairs(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j), i < j − 1, of the intervals [lo, hi] that overlap, in the order
    of :func:`numpy.triu_indices` (i, then j ascending)."""
    order = np.argsort(lo, kind="stable")
    slo, shi = lo[order], hi[order]
    # in the order of lo, interval a overlaps the later b exactly when lo_b <= hi_a
    ends = np.searchsorted(slo, shi, side="right")
    counts = np.maximum(ends - np.arange(len(slo)) - 1, 0)
    first = np.repeat(np.arange(len(slo)), counts)
    offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    a, b = order[first], order[first + 1 + offset]
    i, j = np.minimum(a, b), np.maximum(a, b)
    keep = j >= i + 2                       # adjacent segments share a point
    i, j = i[keep], j[keep]
    k = np.lexsort((j, i))
    return i[k], j[k]


def _check_self_intersection(p: Profile) -> None:
    """Non-adjacent segments of the polyline must not cross. Only pairs whose lateral
    extents overlap can cross (a crossing point lies in both), so only those are tested
    (vectorised): the same verdict as testing all O(n^2) pairs, 0.39 s -> a few ms for the
    1520 mm wheel's 4000 segments."""
    x, z = p.y, p.z
    ax, az, bx, bz = x[:-1], z[:-1], x[1:], z[1:]
    m = len(ax)
    if m > 4000:           # measured profiles are a few hundred to a few thousand points
        step = int(math.ceil(m / 4000))
        idx = np.arange(0, m + 1, step)
        idx[-1] = min(idx[-1], m)
        ax, az, bx, bz = x[idx[:-1]], z[idx[:-1]], x[idx[1:]], z[idx[1:]]
        m = len(ax)
    dx, dz = bx - ax, bz - az

    def orient(px, pz, qx, qz, rx, rz):
        return (qx - px) * (rz - pz) - (qz - pz) * (rx - px)

    i, j = _overlapping_pairs(np.minimum(ax, bx), np.maximum(ax, bx))
    o1 = orient(ax[i], az[i], bx[i], bz[i], ax[j], az[j])
    o2 = orient(ax[i], az[i], bx[i], bz[i], bx[j], bz[j])
    o3 = orient(ax[j], az[j], bx[j], bz[j], ax[i], az[i])
    o4 = orient(ax[j], az[j], bx[j], bz[j], bx[i], bz[i])
    scale = (np.hypot(dx[i], dz[i]) * np.hypot(dx[j], dz[j])) * 1e-12
    cross = (o1 * o2 < -scale) & (o3 * o4 < -scale)
    hit = np.flatnonzero(cross)
    if hit.size:
        k = int(j[hit[0]]) + 1
        raise InputFileError(f"{_where(p.path, p.lines, k)}: the {p.kind} profile crosses "
                             f"itself (segment of points {int(i[hit[0]]) + 1}-"
                             f"{int(i[hit[0]]) + 2} and {k}-{k + 1}); expected a simple curve")


# -------------------------------------------------------------------- readers
_META = re.compile(r"^\s*#\s*([A-Za-z_][A-Za-z0-9_ ]*?)\s*:\s*(.*?)\s*$")


def read_profile(path: str | Path, kind: str | None = None) -> Profile:
    """Read a profile file, by its suffix: ``.ban``/``.whl`` MiniProf, ``.prr``/``.prw``
    SIMPACK, anything else plain two-column text (see :func:`read_text`).

    Parameters
    ----------
    path : str or Path
    kind : {"wheel", "rail"}, optional
        Required for text files without a ``# kind:`` line; checked against the file's
        own kind otherwise.
    """
    path = Path(path)
    if not path.is_file():
        raise InputFileError(f"{path}: no such profile file")
    suffix = path.suffix.lower()
    if suffix in (".ban", ".whl"):
        p = read_miniprof(path)
    elif suffix in (".prr", ".prw"):
        p = read_simpack(path)
    else:
        p = read_text(path, kind)
    if kind is not None and p.kind != kind:
        raise InputFileError(f"{path}: a {p.kind} profile where a {kind} profile was "
                             "expected")
    return check_profile(p)


def _floats(text: str, path: Path, line: int, count: int = 2) -> list[float]:
    parts = [t for t in re.split(r"[,\s;]+", text.strip()) if t]
    try:
        vals = [float(t) for t in parts[:count]]
    except ValueError:
        raise InputFileError(f"{path}, line {line}: {text.strip()[:60]!r} is not "
                             f"{count} numbers; expected lateral and height (mm)") from None
    if len(vals) < count:
        raise InputFileError(f"{path}, line {line}: {len(vals)} number(s); expected "
                             f"{count} (lateral, height in mm)")
    return vals


def read_text(path: str | Path, kind: str | None = None) -> Profile:
    """Plain text or CSV: two columns, lateral and height in mm, in the conventions of
    this module (wheel: ``s`` from the taping line towards the field side, ``f`` radius
    increase; rail: ``u`` towards the field side, ``z`` up).

    ``#`` starts a comment; ``# key: value`` lines set ``kind``, ``name``, ``source``,
    ``confirmed`` (yes/no), ``flange_back`` (mm), ``inclination`` (rad or ``1:40``). A
    first line of column names is skipped.
    """
    path = Path(path)
    meta: dict[str, str] = {}
    pts, lines = [], []
    for n, raw in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        m = _META.match(raw)
        if m:
            meta[m.group(1).strip().lower().replace(" ", "_")] = m.group(2)
            continue
        text = raw.split("#", 1)[0].strip()
        if not text:
            continue
        if not pts and re.match(r"^[A-Za-z_\"']", text):
            continue                                  # a header of column names
        pts.append(_floats(text, path, n))
        lines.append(n)
    kind = meta.get("kind", kind)
    if kind is None:
        raise InputFileError(f"{path}: no '# kind: wheel|rail' line and no kind given")
    arr = np.array(pts, dtype=float).reshape(-1, 2) * 1e-3
    confirmed = meta.get("confirmed", "yes").strip().lower() not in ("no", "false", "0")
    fb = meta.get("flange_back")
    return Profile(kind=kind.strip(), y=arr[:, 0], z=arr[:, 1], name=meta.get("name", path.stem),
                   source=meta.get("source", f"file {path.name}"), path=str(path),
                   confirmed=confirmed,
                   flange_back=None if fb is None else float(fb) * 1e-3,
                   inclination=parse_inclination(meta.get("inclination", "0"), str(path)),
                   lines=np.array(lines, dtype=int))


def read_simpack(path: str | Path) -> Profile:
    """SIMPACK profile (``.prr`` rail, ``.prw`` wheel): the ``point.begin``/``point.end``
    block (y, z in the file's length unit, ``units.len.f`` per metre; z down), with
    ``mirror.y``/``mirror.z`` applied. Wheel: ``z`` is the radius increase, ``y``
    (after mirroring) from the taping line towards the field side; rail: ``z`` down,
    converted to up. The header's ``type`` (0 rail, 1 wheel) gives the kind."""
    path = Path(path)
    kind, factor, mirror_y, mirror_z = None, 1e3, 0, 0
    comment, inside = "", False
    pts, lines = [], []
    for n, raw in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        s = raw.split("!", 1)[0].strip()
        if not s:
            continue
        if s.startswith("point.begin"):
            inside = True
            continue
        if s.startswith("point.end"):
            inside = False
            continue
        if "=" in s and not inside:
            key, val = (t.strip() for t in s.split("=", 1))
            if key == "type" and kind is None:
                kind = {"0": "rail", "1": "wheel"}.get(val)
                if kind is None:
                    raise InputFileError(f"{path}, line {n}: type = {val}; expected 0 "
                                         "(rail) or 1 (wheel)")
            elif key == "units.len.f":
                factor = _floats(val, path, n, 1)[0]
            elif key == "mirror.y":
                mirror_y = int(float(val))
            elif key == "mirror.z":
                mirror_z = int(float(val))
            elif key == "comment":
                comment = val.strip("'\" ")
            continue
        if inside:
            pts.append(_floats(s, path, n))
            lines.append(n)
    if kind is None:
        raise InputFileError(f"{path}: no 'type = 0|1' in the header; expected a SIMPACK "
                             "profile (.prr rail, .prw wheel)")
    if not math.isfinite(factor) or factor <= 0:
        raise InputFileError(f"{path}: units.len.f = {factor}; expected a positive factor")
    arr = np.array(pts, dtype=float).reshape(-1, 2) / factor
    y, z = arr[:, 0], arr[:, 1]
    if mirror_y:
        y = -y
    if mirror_z:
        z = -z
    if kind == "rail":
        z = -z                      # SIMPACK z points down
    return Profile(kind=kind, y=y, z=z, name=path.stem,
                   source=f"SIMPACK file {path.name}" + (f" ({comment})" if comment else ""),
                   path=str(path), lines=np.array(lines, dtype=int),
                   inclination=math.atan(1 / 40) if "canted" in comment.lower() else 0.0)


def read_miniprof(path: str | Path) -> Profile:
    """MiniProf text file: ``.whl`` wheel (X from the flange back outwards, Y the radius
    increase above the taping line, which lies 70 mm from the flange back), ``.ban``
    rail (X positive towards the gauge side, as the Manchester benchmark's
    ``MBench_UIC60_v3.ban`` against its ``.prr``; Y down there and up in measured files:
    the crown is taken as the extreme of Y inside the profile, the other extreme an end). The points follow the first empty
    line; lines starting with ``"`` are points commented out."""
    path = Path(path)
    kind = "wheel" if path.suffix.lower() == ".whl" else "rail"
    in_data, pts, lines = False, [], []
    for n, raw in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        s = raw.strip()
        if not in_data:
            if not s:
                in_data = True
            continue
        if not s or s.startswith('"') or s.startswith("["):
            continue
        pts.append(_floats(s.split("!", 1)[0], path, n))
        lines.append(n)
    if not in_data:
        raise InputFileError(f"{path}: no empty line before the points; expected a MiniProf "
                             "file (header, an empty line, then X Y per line)")
    arr = np.array(pts, dtype=float).reshape(-1, 2) * 1e-3
    if kind == "wheel":
        y, z, fb = arr[:, 0] - 0.070, arr[:, 1], -0.070
    else:
        # Y down (the benchmark's .ban) or up (measured files): the crown is the interior
        # extreme, the deepest point an end of the head
        ys = arr[:, 1]
        n = len(ys)
        up = 0 < int(np.argmax(ys)) < n - 1 and int(np.argmin(ys)) in (0, n - 1)
        down = 0 < int(np.argmin(ys)) < n - 1 and int(np.argmax(ys)) in (0, n - 1)
        if not up and not down:
            up = 0.5 * (ys[0] + ys[-1]) < 0.5 * (ys.max() + ys.min()) if n else False
        y, z, fb = -arr[:, 0], (ys if up else -ys), None
    return Profile(kind=kind, y=y, z=z, name=path.stem, source=f"MiniProf file {path.name}",
                   path=str(path), flange_back=fb, lines=np.array(lines, dtype=int))


def parse_inclination(text: str | float, where: str = "inclination") -> float:
    """A rail inclination: ``"1:40"``, ``"none"``/``"0"`` or a number in rad."""
    if isinstance(text, (int, float)):
        val = float(text)
    else:
        t = str(text).strip().lower()
        if t in ("none", "0", ""):
            return 0.0
        m = re.fullmatch(r"1\s*:\s*([0-9.]+)", t)
        try:
            val = math.atan(1.0 / float(m.group(1))) if m else float(t)
        except (ValueError, ZeroDivisionError):
            raise InputFileError(f"{where}: inclination {text!r}; expected 1:N (e.g. 1:40), "
                                 "none, or an angle in rad") from None
    if not math.isfinite(val) or abs(val) > 0.2:
        raise InputFileError(f"{where}: inclination {text!r}; expected 1:N with N >= 5 or "
                             "an angle below 0.2 rad")
    return val


def write_text(p: Profile, path: str | Path, header: str = "") -> None:
    """Write a profile in the plain text format :func:`read_text` reads (mm)."""
    rows = [f"# kind: {p.kind}", f"# name: {p.name}", f"# source: {p.source}",
            f"# confirmed: {'yes' if p.confirmed else 'no'}"]
    if p.flange_back is not None:
        rows.append(f"# flange_back: {p.flange_back * 1e3:.6f}")
    rows.append(f"# inclination: {p.inclination:.12g}")
    rows += [f"# {line}" if line else "#" for line in header.splitlines()]
    rows.append("lateral_mm,height_mm")
    rows += [f"{a * 1e3:.6f},{b * 1e3:.6f}" for a, b in zip(p.y, p.z)]
    Path(path).write_text("\n".join(rows) + "\n", encoding="utf-8")
