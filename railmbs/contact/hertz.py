"""Hertz normal contact of wheel and rail: the contact ellipse from the relative
curvatures, the load or the approach, and back.

The undeformed gap near the contact point is h = A1·x² + B1·y² (x rolling, y
lateral, both in the tangent plane; A1, B1 > 0 the relative curvatures, 1/m).
The contact is an ellipse with semi-axes a (along x) and b (along y) and the
pressure p = p0·sqrt(1 − x²/a² − y²/b²), p0 = 3N/(2πab). With α = max(a, b),
β = min(a, b), g = β/α, m = e² = 1 − g², K = K(m), E = E(m) the complete
elliptic integrals (parameter m) and E* = G/(1 − ν) the combined modulus of two
bodies of the same steel (Johnson, Contact Mechanics, 1985, section 4.2;
eve70a/CONTACT ``src/m_hertz.f90``, subroutine ``hzcalc3d``)::

    D_α = p0·β·(K − E) / (E*·α²·m)          curvature along the major axis
    D_β = p0·β·(E/(1 − m) − K) / (E*·α²·m)   curvature along the minor axis
        (computed as p0·β·R_D/(3·E*·α²) with Carlson's R_D, exact at the circle)
    D_α + D_β = 3·N·E / (2π·E*·g²·α³)
    δ = p0·β·K / E*                            approach (N ∝ δ^1.5)

The curvature is smaller along the major axis: a > b exactly when A1 < B1.
The inverse (A1, B1 and N, or δ) finds g from D_min/D_max by bisection, then
α from the sum (no cancellation for a circle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from railmbs.errors import ModelError

ArrayLike = Any

_BISECTION_STEPS = 64
_G_MIN = 1e-6
"""The least semi-axis ratio b/a the inverse resolves (a contact 10⁶ times longer
than wide; CONTACT's table of creep coefficients ends at 0.1)."""


def shear_modulus_of(youngs_modulus: float, poisson: float) -> float:
    """G = E/(2(1 + ν)), Pa, for Young's modulus E (Pa) and ν (-).

    Steel wheel and rail: E = 210 GPa, ν = 0.28 give G = 82.0 GPa (CONTACT's examples
    use G = 82 000 N/mm², ν = 0.28).
    """
    if not (isinstance(youngs_modulus, (int, float)) and math.isfinite(youngs_modulus)
            and youngs_modulus > 0.0):
        raise ModelError(f"hertz: youngs_modulus must be a number > 0 Pa, got {youngs_modulus!r}")
    _material(1.0, poisson)
    return youngs_modulus / (2.0 * (1.0 + poisson))


def combined_modulus(shear_modulus: float, poisson: float) -> float:
    """E* = G/(1 − ν) of two bodies of the same material, Pa.

    Parameters
    ----------
    shear_modulus : float, Pa
        G > 0.
    poisson : float, -
        ν, 0 <= ν < 0.5.
    """
    _material(shear_modulus, poisson)
    return shear_modulus / (1.0 - poisson)


def _material(shear_modulus: float, poisson: float) -> None:
    if not (isinstance(shear_modulus, (int, float)) and math.isfinite(shear_modulus)
            and shear_modulus > 0.0):
        raise ModelError(f"hertz: shear_modulus must be a number > 0 Pa, got {shear_modulus!r}")
    if not (isinstance(poisson, (int, float)) and 0.0 <= poisson < 0.5):
        raise ModelError(f"hertz: poisson must be a number in [0, 0.5), got {poisson!r}")


def _positive(value: ArrayLike, what: str, allow_zero: bool = False) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | ((arr < 0.0) if allow_zero else (arr <= 0.0))
    if np.any(bad):
        sign = ">= 0" if allow_zero else "> 0"
        raise ModelError(f"hertz: {what} must be finite and {sign}, got {value!r}")
    return arr


def _ratio_of_curvatures(g: np.ndarray) -> np.ndarray:
    """D_α/D_β (major over minor axis direction) for the semi-axis ratio g = β/α.

    (K − E)/m = R_D(0, g², 1)/3 and (E/(1 − m) − K)/m = R_D(0, 1, g²)/3 (Carlson's
    symmetric integral, DLMF 19.25.1): no cancellation near the circle.
    """
    g2 = g * g
    from scipy.special import elliprd    # here: 0.3-1 s to import, unneeded on a cached path
    return elliprd(0.0, g2, 1.0) / elliprd(0.0, 1.0, g2)


def semi_axis_ratio(a1: ArrayLike, b1: ArrayLike) -> np.ndarray:
    """g = min(a, b)/max(a, b) of the contact ellipse for curvatures A1, B1 (1/m).

    It depends on the ratio of the curvatures only (not on the load). Found by
    bisection on g in [1e-6, 1], 64 halvings (exact to rounding).
    """
    a1 = _positive(a1, "curvature A1")
    b1 = _positive(b1, "curvature B1")
    r = np.minimum(a1, b1) / np.maximum(a1, b1)
    lo = np.full(r.shape, _G_MIN)
    hi = np.ones(r.shape)
    if np.any(r < _ratio_of_curvatures(lo)):
        raise ModelError(f"hertz: curvatures A1 = {a1!r}, B1 = {b1!r} 1/m give a contact "
                         f"ellipse longer than {1 / _G_MIN:.0e} times its width")
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        below = _ratio_of_curvatures(mid) < r
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class HertzContact:
    """A Hertz contact ellipse (arrays of equal shape, or floats).

    Attributes
    ----------
    a : m
        Semi-axis along x (rolling).
    b : m
        Semi-axis along y (lateral).
    normal_force : N
        N.
    approach : m
        δ, the approach of the two bodies (penetration of the undeformed surfaces).
    max_pressure : Pa
        p0 = 3N/(2πab).
    a1, b1 : 1/m
        Relative curvatures along x and y.
    """

    a: Any
    b: Any
    normal_force: Any
    approach: Any
    max_pressure: Any
    a1: Any
    b1: Any


def _pack(a, b, n, delta, a1, b1) -> HertzContact:
    with np.errstate(invalid="ignore", divide="ignore"):
        p0 = np.where(n > 0.0, 3.0 * n / (2.0 * math.pi * a * b), 0.0)
    vals = [a, b, n, delta, p0, a1, b1]
    if all(np.ndim(v) == 0 for v in vals):
        vals = [float(v) for v in vals]
    return HertzContact(*vals)


def _scales(a1: np.ndarray, b1: np.ndarray, e_star: float):
    """g, the elliptic integrals, and the constants of α³ = c_n·N and α² = c_d·δ."""
    g = semi_axis_ratio(a1, b1)
    m = 1.0 - g * g
    from scipy.special import ellipe, ellipk
    k, e = ellipk(m), ellipe(m)
    d_sum = a1 + b1
    c_n = 3.0 * e / (2.0 * math.pi * e_star * g * g * d_sum)
    c_d = e / (k * g * g * d_sum)
    return g, c_n, c_d


def _axes(alpha: np.ndarray, g: np.ndarray, a1: np.ndarray, b1: np.ndarray):
    beta = g * alpha
    major_along_x = a1 <= b1
    return np.where(major_along_x, alpha, beta), np.where(major_along_x, beta, alpha)


def from_load(a1: ArrayLike, b1: ArrayLike, normal_force: ArrayLike, shear_modulus: float,
              poisson: float) -> HertzContact:
    """The contact ellipse for curvatures A1, B1 and normal force N.

    Parameters
    ----------
    a1, b1 : array_like, 1/m
        Relative curvatures along x (rolling) and y (lateral), > 0.
    normal_force : array_like, N
        N >= 0 (0 gives a point: a = b = δ = 0).
    shear_modulus : float, Pa
        G of both bodies.
    poisson : float, -
        ν of both bodies.
    """
    e_star = combined_modulus(shear_modulus, poisson)
    a1, b1 = np.broadcast_arrays(_positive(a1, "curvature A1"), _positive(b1, "curvature B1"))
    n = _positive(normal_force, "normal_force", allow_zero=True)
    g, c_n, c_d = _scales(a1, b1, e_star)
    alpha = np.cbrt(c_n * n)
    a, b = _axes(alpha, g, a1, b1)
    return _pack(a, b, n * np.ones_like(a), alpha * alpha / c_d, a1, b1)


def from_approach(a1: ArrayLike, b1: ArrayLike, approach: ArrayLike, shear_modulus: float,
                  poisson: float) -> HertzContact:
    """The contact ellipse for curvatures A1, B1 and approach δ (N = C_H·δ^1.5).

    Parameters
    ----------
    a1, b1 : array_like, 1/m
        Relative curvatures along x (rolling) and y (lateral), > 0.
    approach : array_like, m
        δ >= 0.
    shear_modulus : float, Pa
        G of both bodies.
    poisson : float, -
        ν of both bodies.
    """
    e_star = combined_modulus(shear_modulus, poisson)
    a1, b1 = np.broadcast_arrays(_positive(a1, "curvature A1"), _positive(b1, "curvature B1"))
    d = _positive(approach, "approach", allow_zero=True)
    g, c_n, c_d = _scales(a1, b1, e_star)
    alpha = np.sqrt(c_d * d)
    a, b = _axes(alpha, g, a1, b1)
    return _pack(a, b, alpha ** 3 / c_n, d * np.ones_like(a), a1, b1)


def curvatures(a: ArrayLike, b: ArrayLike, normal_force: ArrayLike, shear_modulus: float,
               poisson: float) -> tuple[np.ndarray, np.ndarray]:
    """The relative curvatures (A1, B1) in 1/m that give semi-axes a, b (m) under N (N).

    The closed form of the module docstring (CONTACT's ``ipotcn = -3``).
    """
    e_star = combined_modulus(shear_modulus, poisson)
    a = _positive(a, "semi-axis a")
    b = _positive(b, "semi-axis b")
    n = _positive(normal_force, "normal_force")
    alpha, beta = np.maximum(a, b), np.minimum(a, b)
    g2 = (beta / alpha) ** 2
    p0 = 3.0 * n / (2.0 * math.pi * a * b)
    scale = p0 * beta / (3.0 * e_star * alpha ** 2)
    from scipy.special import elliprd
    d_major = scale * elliprd(0.0, g2, 1.0)
    d_minor = scale * elliprd(0.0, 1.0, g2)
    along_x = a >= b
    return np.where(along_x, d_major, d_minor), np.where(along_x, d_minor, d_major)


def relative_curvatures(wheel_radius: ArrayLike, wheel_profile_curvature: ArrayLike,
                        rail_profile_curvature: ArrayLike, contact_angle: ArrayLike = 0.0
                        ) -> tuple[np.ndarray, np.ndarray]:
    """A1, B1 (1/m) from the principal curvatures of wheel and rail at the contact.

    A1 = cos(γ)/(2·r) (the wheel's normal curvature in the rolling direction of a
    surface of revolution, by Meusnier; a straight rail adds none), B1 = (κw + κr)/2.
    Curvatures are positive where the surface is convex towards the other body
    (a worn, hollow wheel tread or a conformal flange root has κw < 0).

    Parameters
    ----------
    wheel_radius : array_like, m
        Rolling radius r at the contact, > 0.
    wheel_profile_curvature, rail_profile_curvature : array_like, 1/m
        κw, κr of the profiles in the lateral plane at the contact.
    contact_angle : array_like, rad
        γ, the angle of the contact plane to the axle.
    """
    r = _positive(wheel_radius, "wheel_radius")
    a1 = 0.5 * np.cos(np.asarray(contact_angle, dtype=float)) / r
    b1 = 0.5 * (np.asarray(wheel_profile_curvature, dtype=float)
                + np.asarray(rail_profile_curvature, dtype=float))
    if np.any(b1 <= 0.0):
        raise ModelError("hertz: the profiles are conformal or concave at the contact "
                         f"(κw + κr = {2 * b1!r} 1/m <= 0); Hertz needs B1 > 0")
    return a1, b1


@dataclass(frozen=True)
class HertzScaling:
    """N, a and b against the approach for fixed curvatures: N = C·δ^1.5,
    a = ka·sqrt(δ), b = kb·sqrt(δ), written over an ops namespace for the time loop.

    Attributes
    ----------
    stiffness : N/m^1.5
        C.
    a_per_root : m^0.5
        ka.
    b_per_root : m^0.5
        kb.
    """

    stiffness: float
    a_per_root: float
    b_per_root: float

    @classmethod
    def of(cls, a1: float, b1: float, shear_modulus: float, poisson: float) -> "HertzScaling":
        """The constants for curvatures A1, B1 (1/m) and the material (Pa, -)."""
        h = from_approach(a1, b1, 1.0, shear_modulus, poisson)
        return cls(float(h.normal_force), float(h.a), float(h.b))

    def evaluate(self, approach: Any, ops: Any) -> tuple[Any, Any, Any]:
        """(N, a, b) in N, m, m for the approach δ (m); zero when δ <= 0 (lift)."""
        d = ops.maximum(approach, 0.0)
        root = ops.sqrt(d)
        return self.stiffness * d * root, self.a_per_root * root, self.b_per_root * root
