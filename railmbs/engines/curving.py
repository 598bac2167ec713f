"""The curve's terms of the equations: a track-following frame per body (ANALYSES.md §4).

Every body's six small coordinates are measured from the track frame at its own
station s_i = s + X_i (s = V·t, X_i its nominal X), which follows the layout
(:mod:`railmbs.track.layout`: it yaws with the heading χ and rolls with the
cant angle φt). The large motions of the curve stay in the frames; what the
equations gain are known functions of time, the **curve inputs**, that enter
exactly where the track irregularities enter (a displacement and a rate
subtracted from a link channel's Δ and Δ') plus the pseudo-forces that replace
the weight. With no layout none of this exists and the equations do the same
floating-point operations as before.

Links between bodies at different stations (ANALYSES.md §4). A link's channel
is evaluated in the frame at its station X_P (the X of its point on object 1).
Each end's point, given in its own body's frame at X_e (the body's station, or
for the ground the point's own X) as (X − X_e, Y, Z), is carried into the frame
at X_P by the layout; its deviation δ_e from the straight-track position
(X − X_P, Y, Z) is the geometry between the stations::

        frame at X_P (bogie)         car body frame at X_c = X_P − 8.5 m
             ●──── pivot             on R = 300 m its pivot point lies
             ┆ δ = −0.120 m          0.120 m outside the bogie's centre
             ●  (car body's point)   and its axes turn by −28.3 mrad

    translational channel along axis a:  Δ = D2 − D1 − u,   u = (δ1 − δ2)·e_a
    angular channel about axis a:        Δ = D2 − D1 − u,   u = (α1 − α2)·e_a

with α_e the small rotation of the end's frame relative to the frame at X_P
(the skew part of R_Pᵀ·R_e). Their rates are exact derivatives (the frames'
rates κ·(0, sin φt, cos φt) + φt'·(1, 0, 0) per metre, times V). The
directions of forces stay those of the link's frame: the product of the
frames' relative rotation (tens of mrad) with the small coordinates is left out
(second order), in both engines alike.

Creep (MODEL.md §4, with the frame). The rail's material at the contact point
(Y_c, Z_c) moves, relative to the frame, at −V·e_x − V·w × (0, Y_c, Z_c), w the
frame's rotation per metre. The slip against the rail therefore gains the rate
inputs u'_x = V·κ·(cos φt·Y_c − sin φt·Z_c) and u'_y = V·φt'·Z_c, so that per
wheel ε_x = ±b·ψ'/V + γ·y/r0 terms as before − κ·cos φt·Y_c (the −b/R of
the absolute yaw rate, zero on the pure-rolling line y0 = −κ·r0·b·cos φt/γ),
and ε_y keeps its yaw relative to the local tangent (the frame's own axis).
A profile contact link (:mod:`railmbs.model.wheelrail`) gets the same u'_x and u'_y at
its nominal contact point (Y_c = ±b, Z_c), so that its ξ gains −κ·cos φt·Y_c against
the rolling-radius difference (pure rolling where r_σ − r0 = −σ·r0·b·κ·cos φt), and its
yaw channel's rate the frame's yaw rate, u'_ψ = −V·κ·cos φt: the wheel turns against
the rail at ψ' + V·κ·cos φt, which is what its spin creepage sees.

Pseudo-forces on every body (its frame accelerates with the curve): lateral
F_y = m·(g·sin φt − V²·κ·cos φt), normal F_z = m·(g·cos φt + V²·κ·sin φt)
(both in the frame, replacing the weight m·g on Z), yaw moment
M_z = −I_z·V²·κ' (transitions). Left out: the frame's centripetal terms on the
body's offset from the centre line ((V·κ)²·y), Coriolis terms 2·Ω × v, the roll
acceleration V²·φt'' (zero inside a linear cant ramp) and the cos φt factor of
the frame's yaw rate in M_z.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from railmbs.errors import ModelError
from railmbs.model.bodies import GROUND
from railmbs.model.links import AXIS
from railmbs.track.excitation import TrackExcitation
from railmbs.track.layout import Layout

LOADED = (1, 2, 5)
"""Body coordinates that carry the curve's pseudo-forces: Y, Z and yaw."""

CONTACT_RATES = {"x": 0, "y": 1, "yaw": 2}
"""Channels of a profile contact link (:mod:`railmbs.model.wheelrail`) that get the
curve's rate inputs, and which: 0 the rail's longitudinal rate at the contact (u'_x),
1 its lateral rate (u'_y), 2 the frame's yaw rate (u'_ψ = −V·κ·cos φt, for the spin)."""


def _skew(w: np.ndarray) -> np.ndarray:
    """[w]× (…, 3, 3) of vectors (…, 3)."""
    out = np.zeros(w.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def _vee(a: np.ndarray) -> np.ndarray:
    """The axial vector of the skew part of matrices (…, 3, 3)."""
    return 0.5 * np.stack([a[..., 2, 1] - a[..., 1, 2], a[..., 0, 2] - a[..., 2, 0],
                           a[..., 1, 0] - a[..., 0, 1]], axis=-1)


class CurveInputs:
    """The curve inputs of one model on a layout: link offsets, creep rates, loads.

    Parameters
    ----------
    eq : Equations
        The model's equations (arrays built); ``eq.track.layout`` is the layout.

    Attributes
    ----------
    channels : ndarray of int
        Link channels that get a curve input (each once).
    load_bodies, load_coordinates : ndarray of int
        Body index and coordinate (1 Y, 2 Z, 5 yaw) of each load entry.
    n_links, n_loads : int
        Sizes of the two parts of :meth:`__call__`'s output.
    """

    def __init__(self, eq: Any) -> None:
        layout: Layout = eq.track.layout
        self.layout = layout
        self.speed = float(eq.speed)
        model = eq.model
        self.gravity = float(model.gravity)
        bodies = model.bodies
        index = {b.name: i for i, b in enumerate(bodies)}
        stations: dict[float, int] = {}

        def station(x: float) -> int:
            return stations.setdefault(float(x), len(stations))

        pairs: dict[tuple[int, int], int] = {}

        def pair(a: int, b: int) -> int:
            return pairs.setdefault((a, b), len(pairs))

        chans, kinds, axes, ends = [], [], [], []   # ends: (pair, local, straight) × 2
        creep_rows = []                              # (channel, component, Y_c, Z_c, station)
        c = 0
        for link in eq.links:
            sp = station(link.point[0])
            for comp in link.components:
                if link.is_creep or (link.is_contact and comp in CONTACT_RATES):
                    creep_rows.append((c, CONTACT_RATES.get(comp, AXIS[comp]),
                                       link.point[1], link.point[2], sp))
                    c += 1
                    continue
                per_end = []
                differs = False
                for end, role in ((1, link.lower), (2, link.upper)):
                    pt = np.asarray(link.point_on(end), dtype=float)
                    xe = bodies[index[role]].position[0] if role != GROUND else pt[0]
                    se = station(xe)
                    differs = differs or se != sp
                    local = np.array([pt[0] - xe, pt[1], pt[2]])
                    straight = np.array([pt[0] - link.point[0], pt[1], pt[2]])
                    per_end.append((pair(se, sp), local, straight))
                if differs:
                    chans.append(c)
                    kinds.append(link.is_angular)
                    axes.append(AXIS[comp])
                    ends.append(per_end)
                c += 1
        self._station_x = np.array(sorted(stations, key=stations.get))
        self._pairs = np.array(list(pairs), dtype=int).reshape(-1, 2)
        self._geo_channels = np.array(chans, dtype=int)
        self._geo_angular = np.array(kinds, dtype=bool)
        self._geo_axis = np.array(axes, dtype=int)
        self._geo_pair = np.array([[e[0] for e in pe] for pe in ends], dtype=int).reshape(-1, 2)
        self._geo_local = np.array([[e[1] for e in pe] for pe in ends]).reshape(-1, 2, 3)
        self._geo_straight = np.array([[e[2] for e in pe] for pe in ends]).reshape(-1, 2, 3)
        self._creep_channels = np.array([r[0] for r in creep_rows], dtype=int)
        self._creep_comp = np.array([r[1] for r in creep_rows], dtype=int)
        self._creep_y = np.array([r[2] for r in creep_rows], dtype=float)
        self._creep_z = np.array([r[3] for r in creep_rows], dtype=float)
        self._creep_station = np.array([r[4] for r in creep_rows], dtype=int)
        self.channels = np.concatenate([self._geo_channels, self._creep_channels])
        self.n_links = self.channels.size
        # loads: Y, Z, yaw of every body on which that coordinate is free
        lb, lk = [], []
        for i, b in enumerate(bodies):
            for k in LOADED:
                if eq.free_mask[i, k]:
                    lb.append(i)
                    lk.append(k)
        self.load_bodies = np.array(lb, dtype=int)
        self.load_coordinates = np.array(lk, dtype=int)
        self.n_loads = self.load_bodies.size
        body_x = np.array([b.position[0] for b in bodies])
        self._body_x = body_x
        masses = np.array([b.mass_diagonal for b in bodies]).reshape(len(bodies), 6)
        self._load_mass = np.where(self.load_coordinates == 5,
                                   masses[self.load_bodies, 5], masses[self.load_bodies, 0])
        self._load_x = body_x[self.load_bodies] if self.n_loads else np.zeros(0)
        self.size = self.n_links + self.n_loads
        self.positions = np.concatenate([self._station_x, body_x])

    # ------------------------------------------------------------ range
    def required_range(self, duration: float, t0: float = 0.0) -> tuple[float, float]:
        """Smallest and largest s (m) the curve inputs evaluate between t0 and t0 + duration."""
        x = self.positions
        v = self.speed
        return (float(min(x.min() + v * t0, x.min() + v * (t0 + duration))),
                float(max(x.max() + v * t0, x.max() + v * (t0 + duration))))

    def check(self, duration: float, t0: float = 0.0) -> None:
        """Raise :class:`ModelError` if a body or link of the run leaves the layout."""
        s_min, s_max = self.required_range(duration, t0)
        if not (self.layout.start <= s_min and s_max <= self.layout.end):
            raise ModelError(
                f"the layout covers s = {self.layout.start:g} … {self.layout.end:g} m, but "
                f"the run (stations X = {self.positions.min():g} … {self.positions.max():g} m, "
                f"V = {self.speed:g} m/s, t = {t0:g} … {t0 + duration:g} s) needs "
                f"s = {s_min:g} … {s_max:g} m: the run is longer than the layout")

    def check_start(self, t0: float = 0.0) -> None:
        """Raise :class:`ModelError` unless every body is on a tangent at t0 (s): the
        statics (creep off) cannot hold a vehicle in a curve or a transition."""
        s = self.speed * t0 + self._body_x
        kappa, h = self.layout.curvature(s), self.layout.cant(s)
        bad = (kappa != 0.0) | (h != 0.0)
        if np.any(bad):
            raise ModelError(
                f"the run starts with bodies in a curve or transition (s = "
                f"{s[bad].min():g} … {s[bad].max():g} m of the layout): the static "
                f"equilibrium (creep off) cannot hold a vehicle there; start the layout "
                f"with a tangent longer than the vehicle ahead of its reference point, or "
                f"use railmbs.analysis.curving.quasi_static for the steady state in a curve")

    # ------------------------------------------------------------ values
    def _frames(self, s: np.ndarray) -> tuple[np.ndarray, ...]:
        """Origins, rotations and rotation rates per metre of every station at the
        reference distances s (nt,): shapes (nt, ns, 3), (nt, ns, 3, 3), (nt, ns, 3)."""
        st = s[:, None] + self._station_x[None, :]
        o, r = self.layout.frame(st)
        kappa = self.layout.curvature(st)
        phi = self.layout.cant_angle(st)
        w = np.stack([self.layout.cant_angle_rate(st), kappa * np.sin(phi),
                      kappa * np.cos(phi)], axis=-1)
        return o, r, w, kappa, phi

    def links(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inputs u (m, rad) and rates u' (m/s, rad/s) of :attr:`channels` at t (s),
        shape t.shape + (n_links,)."""
        t = np.asarray(t, dtype=float)
        flat = t.reshape(-1)
        nt = flat.size
        u = np.zeros((nt, self.n_links))
        ud = np.zeros((nt, self.n_links))
        v = self.speed
        o, r, w, kappa, phi = self._frames(v * flat)
        ng = self._geo_channels.size
        if ng:
            a, b = self._pairs[:, 0], self._pairs[:, 1]
            rb_t = np.swapaxes(r[:, b], -1, -2)
            rel = rb_t @ r[:, a]                                          # R_bᵀ·R_a
            off = np.einsum("...ij,...j->...i", rb_t, o[:, a] - o[:, b])  # R_bᵀ(o_a − o_b)
            drel = -_skew(w[:, b]) @ rel + rel @ _skew(w[:, a])
            doff = -np.cross(w[:, b], off) + rel[..., :, 0] - np.array([1.0, 0.0, 0.0])
            angles, angle_rates = _vee(rel), _vee(drel)            # (nt, pairs, 3)
            cols = np.arange(ng)
            ax = self._geo_axis
            n_pairs = rel.shape[1]
            rel_rows = rel.reshape(nt, 3 * n_pairs, 3)
            drel_rows = drel.reshape(nt, 3 * n_pairs, 3)
            flat = [x.reshape(nt, 3 * n_pairs) for x in (off, doff, angles, angle_rates)]
            vals, rates = [], []
            for e in range(2):
                # only the link's own axis of each end's point: row `ax` of R_bᵀ·R_a
                row = 3 * self._geo_pair[:, e] + ax
                local = self._geo_local[:, e]
                p = np.einsum("tcj,cj->tc", rel_rows[:, row], local) + flat[0][:, row]
                dp = np.einsum("tcj,cj->tc", drel_rows[:, row], local) + flat[1][:, row]
                dev = p - self._geo_straight[cols, e, ax]
                vals.append(np.where(self._geo_angular, flat[2][:, row], dev))
                rates.append(np.where(self._geo_angular, flat[3][:, row], dp))
            u[:, :ng] = vals[0] - vals[1]
            ud[:, :ng] = v * (rates[0] - rates[1])
        if self._creep_channels.size:
            k = self._creep_station
            kc, ph, wx = kappa[:, k], phi[:, k], w[:, k, 0]
            x_rate = v * kc * (np.cos(ph) * self._creep_y - np.sin(ph) * self._creep_z)
            y_rate = v * wx * self._creep_z
            yaw_rate = -v * kc * np.cos(ph)
            ud[:, ng:] = np.where(self._creep_comp == 0, x_rate,
                                  np.where(self._creep_comp == 1, y_rate, yaw_rate))
        return u.reshape(t.shape + (self.n_links,)), ud.reshape(t.shape + (self.n_links,))

    def loads(self, t: float | np.ndarray) -> np.ndarray:
        """Pseudo-forces with gravity (N, N·m) of the load entries at t (s), shape
        t.shape + (n_loads,): F_y, F_z in the body's frame and the yaw moment."""
        t = np.asarray(t, dtype=float)
        v, g = self.speed, self.gravity
        # curvature and cant at each distinct body station, then per load entry
        xs, where = np.unique(self._load_x, return_inverse=True)
        s = v * t[..., None] + xs
        kappa = self.layout.curvature(s)[..., where]
        phi = self.layout.cant_angle(s)[..., where]
        dk = self.layout.curvature_rate(s)[..., where]
        m = self._load_mass
        c, sn = np.cos(phi), np.sin(phi)
        k = self.load_coordinates
        return np.where(k == 1, m * (g * sn - v * v * kappa * c),
                        np.where(k == 2, m * (g * c + v * v * kappa * sn),
                                 -m * v * v * dk))

    def body_loads(self, t: float | np.ndarray, n_bodies: int) -> np.ndarray:
        """The loads as body forces (…, n_bodies, 6), zero where no load acts."""
        t = np.asarray(t, dtype=float)
        out = np.zeros(t.shape + (n_bodies, 6))
        out[..., self.load_bodies, self.load_coordinates] = self.loads(t)
        return out

    def __call__(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """[link inputs, loads] and [link rates, zeros], shape t.shape + (size,)."""
        u, ud = self.links(t)
        loads = self.loads(t)
        return (np.concatenate([u, loads], axis=-1),
                np.concatenate([ud, np.zeros_like(loads)], axis=-1))


class Inputs:
    """Everything the equations take per time: the track excitation's inputs, then the
    curve's (:class:`CurveInputs`), in one vector (the compiled code and the Exudyn
    connectors index into it).

    Parameters
    ----------
    excitation : TrackExcitation
        The irregularities' inputs (first ``excitation.size`` entries).
    curve : CurveInputs
        The curve's inputs (the next ``curve.size`` entries).
    """

    def __init__(self, excitation: TrackExcitation, curve: CurveInputs) -> None:
        self.excitation = excitation
        self.curve = curve
        self.size = excitation.size + curve.size
        self.curve_offset = excitation.size

    @property
    def speed(self) -> float:
        return self.excitation.speed

    @speed.setter
    def speed(self, value: float) -> None:
        self.excitation.speed = float(value)
        self.curve.speed = float(value)

    def required_range(self, duration: float, t0: float = 0.0) -> tuple[float, float]:
        a = self.curve.required_range(duration, t0)
        if self.excitation.size == 0:
            return a
        b = self.excitation.required_range(duration, t0)
        return min(a[0], b[0]), max(a[1], b[1])

    def check(self, duration: float, t0: float = 0.0) -> None:
        """Refuse a run that leaves the track's irregularities or its layout."""
        self.excitation.check(duration, t0)
        self.curve.check(duration, t0)

    def __call__(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u1, ud1 = self.excitation(t)
        u2, ud2 = self.curve(t)
        return np.concatenate([u1, u2], axis=-1), np.concatenate([ud1, ud2], axis=-1)
