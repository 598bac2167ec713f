"""Creep laws of the wheel–rail contact patch, selectable by name.

Each law is a small frozen dataclass (its parameters) with one formula,
``_evaluate(p, xi, eta, phi, patch, ops)``, written over an ops namespace
(:data:`railmbs.model.laws.NUMPY_OPS`, the LLVM IR and dual-number ops of the
compiled equations, exudyn.symbolic's) exactly as the link laws of
:mod:`railmbs.model.laws`, so that every engine evaluates the same formula.
The sign convention is the one of :class:`railmbs.model.laws.CarterCreepLaw`::

      creepages ξ (x), η (y), φ (spin about the normal, 1/m) of the wheel
      relative to the rail, divided by the speed V
                │
        [creep law] ──► S = (Sx, Sy), along the creepages for small ones
                │
      the wheel receives −S, the rail +S

The patch (:class:`Patch`) carries the Hertz semi-axes a (x) and b (y), the
normal force N, Kalker's coefficients C11, C22, C23 for the current a/b
(:func:`railmbs.contact.kalker.creep_coefficients`, tabulated with the contact
geometry against the lateral position) and the rolling speed V.

Laws (:data:`CREEP_LAWS`):

- ``carter``: eq. 10 of the paper, f from its fit f(P) (:func:`carter_ratio`);
- ``carter_kalker``: eq. 10's saturation with Kalker's coefficient for the
  current ellipse, f = G·a·b·C11;
- ``kalker_linear``: Kalker's linear theory, S = G·c²·(C11·ξ, C22·η + c·C23·φ),
  c = sqrt(a·b), unbounded (for linearisation and tests);
- ``kalker_vermeulen_johnson``, ``kalker_shen_hedrick_elkins``: the linear
  force scaled by the cubic saturation of Vermeulen and Johnson (1964),
  |S|/(μN) = u − u²/3 + u³/27 for u = |S_lin|/(μN) < 3, else 1. Shen, Hedrick and
  Elkins (1983) apply it to Kalker's linear force with the spin term; the
  Vermeulen–Johnson form here takes ξ and η only (their theory has no spin);
- ``polach``: Polach's model (O. Polach, Wear 258 (2005) 992–1000) with the
  reduction factors kA, kS and the friction falling with the slip velocity
  w = V·s, μ = μ0·((1 − A)·exp(−B·w) + A); spin is not included.

Regularisation (stated once): forces are floored at :data:`FORCE_FLOOR` and
creepages at :data:`CREEPAGE_FLOOR` where a division or a square root at zero
would make a value or a derivative infinite (a lifted wheel, N = 0; zero
creepage at an equilibrium). They change a value by (floor/value)² relative:
below 1e-10 for creepages above 1e-5 and 1e-12 for forces above 1 N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, ClassVar, Mapping, NamedTuple

import numpy as np

from railmbs.errors import ModelError
from railmbs.model.laws import NUMPY_OPS, carter_ratio, carter_saturation

ArrayLike = Any

FORCE_FLOOR = 1e-6
"""N: the least normal force (and the force added in quadrature to |S_lin|) the
formulas divide by; finite values and derivatives where the wheel lifts."""

CREEPAGE_FLOOR = 1e-10
"""-: the creepage added in quadrature to |s| in Polach's law (the direction of
the creepage at zero creepage; its Jacobian there is Kalker's linear one)."""


class Patch(NamedTuple):
    """The contact patch a creep law reads (numbers, arrays or ops values).

    Attributes
    ----------
    a, b : m
        Hertz semi-axes along x (rolling) and y.
    normal : N
        Normal force N >= 0.
    c11, c22, c23 : -
        Kalker's creep coefficients for the current a/b and ν.
    speed : m/s
        Rolling speed V (Polach's slip velocity w = |V|·s).
    """

    a: Any
    b: Any
    normal: Any
    c11: Any = 0.0
    c22: Any = 0.0
    c23: Any = 0.0
    speed: Any = 0.0


PATCH_CONSTANTS = ("stiffness", "a_per_root", "b_per_root", "c11", "c22", "c23")
"""The per-row constants of :func:`patch_constants`."""


def patch_constants(a1: ArrayLike, b1: ArrayLike, shear_modulus: float, poisson: float
                    ) -> dict[str, np.ndarray]:
    """What a creep law needs of the contact at each row of a contact table.

    For relative curvatures A1, B1 (1/m) at the contact (one value per lateral
    position of the wheelset), the Hertz constants of N = C·δ^1.5, a = ka·sqrt(δ),
    b = kb·sqrt(δ) (:class:`railmbs.contact.hertz.HertzScaling`) and Kalker's
    C11, C22, C23 for the ellipse's a/b, which depends on A1/B1 only.

    Returns
    -------
    dict of ndarray
        ``stiffness`` (N/m^1.5), ``a_per_root``, ``b_per_root`` (m^0.5), ``c11``,
        ``c22``, ``c23`` (-).
    """
    from railmbs.contact.hertz import from_approach
    from railmbs.contact.kalker import creep_coefficients

    h = from_approach(a1, b1, 1.0, shear_modulus, poisson)
    a, b = np.asarray(h.a, dtype=float), np.asarray(h.b, dtype=float)
    c = creep_coefficients(a / b, poisson)
    return {"stiffness": np.asarray(h.normal_force, dtype=float), "a_per_root": a,
            "b_per_root": b, "c11": c[..., 0], "c22": c[..., 1], "c23": c[..., 2]}


def patch_from_approach(row: Mapping[str, Any], approach: Any, speed: Any, ops: Any) -> Patch:
    """The patch for the approach δ (m) from one row of :func:`patch_constants`
    (values of any ops type, e.g. interpolated in a table); zero when δ <= 0."""
    d = ops.maximum(approach, 0.0)
    root = ops.sqrt(d)
    return Patch(row["a_per_root"] * root, row["b_per_root"] * root,
                 row["stiffness"] * d * root, row["c11"], row["c22"], row["c23"], speed)


def _positive_number(value: object, what: str, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ModelError(f"{what}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or v < 0.0 or (v == 0.0 and not allow_zero):
        raise ModelError(f"{what}: expected a finite number {'>=' if allow_zero else '>'} 0, "
                         f"got {v}")
    return v


def _array(value: ArrayLike, what: str, nonnegative: bool = False) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or (nonnegative and np.any(arr < 0.0)):
        need = "finite numbers >= 0" if nonnegative else "finite numbers"
        raise ModelError(f"{what}: expected {need}, got {value!r}")
    return arr


class CreepLaw:
    """Base of the creep laws: ``force`` validates and calls ``_evaluate``.

    Subclasses are frozen dataclasses whose fields are their numeric parameters
    (listed in ``parameters``); not link laws (:class:`railmbs.model.laws.ForceLaw`):
    a creep law acts on a contact patch, not on one link's deformation.
    """

    kind: ClassVar[str] = ""
    parameters: ClassVar[tuple[str, ...]] = ()

    def params(self) -> dict[str, float]:
        """The numeric parameters as a dict of floats."""
        return {name: float(getattr(self, name)) for name in self.parameters}

    @classmethod
    def stack(cls, laws: list["CreepLaw"]) -> dict[str, np.ndarray]:
        """Parameters of several laws of this class as arrays, one entry per law."""
        return {name: np.array([getattr(law, name) for law in laws], dtype=float)
                for name in cls.parameters}

    def __post_init__(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            v = _positive_number(getattr(self, f.name), f"{self.kind} creep law: {f.name}",
                                 allow_zero=f.name in self.may_be_zero)
            object.__setattr__(self, f.name, v)

    may_be_zero: ClassVar[tuple[str, ...]] = ()

    def force(self, xi: ArrayLike, eta: ArrayLike, phi: ArrayLike, patch: Patch
              ) -> tuple[np.ndarray, np.ndarray]:
        """Creep forces (Sx, Sy) in N; the wheel receives −S.

        Parameters
        ----------
        xi, eta : array_like, -
            Longitudinal and lateral creepage.
        phi : array_like, 1/m
            Spin creepage.
        patch : Patch
            The contact patch (m, N, -, m/s); all >= 0 but the speed.
        """
        x = _array(xi, "creepage xi")
        y = _array(eta, "creepage eta")
        z = _array(phi, "spin creepage phi")
        checked = Patch(*(_array(v, f"patch.{name}", nonnegative=name != "speed")
                          for name, v in zip(Patch._fields, patch)))
        return self._evaluate(self.params(), x, y, z, checked, NUMPY_OPS)

    @staticmethod
    def _evaluate(p: Mapping[str, Any], xi: Any, eta: Any, phi: Any, patch: Patch,
                  ops: Any) -> tuple[Any, Any]:
        raise NotImplementedError


@dataclass(frozen=True)
class CarterPaper(CreepLaw):
    """Eq. 10 of the paper with its fit f(P) (:func:`railmbs.model.laws.carter_ratio`);
    the patch's normal force is P; a, b, the coefficients and the spin are not used.

    Parameters
    ----------
    friction_coefficient : float, -
        fT > 0.
    """

    friction_coefficient: float

    kind: ClassVar[str] = "carter"
    parameters: ClassVar[tuple[str, ...]] = ("friction_coefficient",)

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        return carter_saturation(carter_ratio(patch.normal, ops), patch.normal,
                                 p["friction_coefficient"], xi, eta, ops)


@dataclass(frozen=True)
class CarterKalker(CreepLaw):
    """Eq. 10's saturation with Kalker's coefficient of the current ellipse,
    f = G·a·b·C11 (Carter's theory is the longitudinal one); no spin.

    Parameters
    ----------
    friction_coefficient : float, -
        fT > 0.
    shear_modulus : float, Pa
        G of wheel and rail.
    """

    friction_coefficient: float
    shear_modulus: float

    kind: ClassVar[str] = "carter_kalker"
    parameters: ClassVar[tuple[str, ...]] = ("friction_coefficient", "shear_modulus")

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        f = p["shear_modulus"] * patch.a * patch.b * patch.c11
        ratio = f / ops.maximum(patch.normal, FORCE_FLOOR)
        return carter_saturation(ratio, patch.normal, p["friction_coefficient"], xi, eta, ops)


def kalker_linear(shear_modulus: Any, xi: Any, eta: Any, phi: Any, patch: Patch, ops: Any,
                  spin: bool = True) -> tuple[Any, Any]:
    """Kalker's linear forces S = G·c²·(C11·ξ, C22·η + c·C23·φ), c = sqrt(a·b) (N)."""
    c2 = patch.a * patch.b
    gc2 = shear_modulus * c2
    sy = gc2 * patch.c22 * eta
    if spin:
        sy = sy + gc2 * ops.sqrt(c2) * patch.c23 * phi
    return gc2 * patch.c11 * xi, sy


def cubic_saturation(sx: Any, sy: Any, limit: Any, ops: Any) -> tuple[Any, Any]:
    """Vermeulen–Johnson's cubic: S·(1 − u/3 + u²/27) for u = |S|/limit < 3, S/u beyond.

    Branch-free: r = (1 − v/3 + v²/27)·3/max(u, 3) with v = min(u, 3); |S| has
    :data:`FORCE_FLOOR` added in quadrature and the limit is floored at it.
    """
    u = ops.sqrt(ops.square(sx) + ops.square(sy) + FORCE_FLOOR * FORCE_FLOOR) / ops.maximum(
        limit, FORCE_FLOOR)
    v = ops.minimum(u, 3.0)
    r = (1.0 - v / 3.0 + ops.square(v) / 27.0) * 3.0 / ops.maximum(u, 3.0)
    return r * sx, r * sy


@dataclass(frozen=True)
class KalkerLinear(CreepLaw):
    """Kalker's linear theory, unbounded (creep coefficients from the patch).

    Parameters
    ----------
    shear_modulus : float, Pa
        G of wheel and rail.
    """

    shear_modulus: float

    kind: ClassVar[str] = "kalker_linear"
    parameters: ClassVar[tuple[str, ...]] = ("shear_modulus",)

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        return kalker_linear(p["shear_modulus"], xi, eta, phi, patch, ops)


@dataclass(frozen=True)
class KalkerVermeulenJohnson(CreepLaw):
    """Kalker's linear force from ξ and η (no spin), saturated by the cubic of
    Vermeulen and Johnson (1964) at μN.

    Parameters
    ----------
    friction_coefficient : float, -
        μ > 0.
    shear_modulus : float, Pa
        G of wheel and rail.
    """

    friction_coefficient: float
    shear_modulus: float

    kind: ClassVar[str] = "kalker_vermeulen_johnson"
    parameters: ClassVar[tuple[str, ...]] = ("friction_coefficient", "shear_modulus")

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        sx, sy = kalker_linear(p["shear_modulus"], xi, eta, phi, patch, ops, spin=False)
        return cubic_saturation(sx, sy, p["friction_coefficient"] * patch.normal, ops)


@dataclass(frozen=True)
class KalkerShenHedrickElkins(CreepLaw):
    """Kalker's linear force with the spin term, saturated by the same cubic
    (Shen, Hedrick, Elkins, 8th IAVSD Symposium, 1983).

    Parameters
    ----------
    friction_coefficient : float, -
        μ > 0.
    shear_modulus : float, Pa
        G of wheel and rail.
    """

    friction_coefficient: float
    shear_modulus: float

    kind: ClassVar[str] = "kalker_shen_hedrick_elkins"
    parameters: ClassVar[tuple[str, ...]] = ("friction_coefficient", "shear_modulus")

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        sx, sy = kalker_linear(p["shear_modulus"], xi, eta, phi, patch, ops, spin=True)
        return cubic_saturation(sx, sy, p["friction_coefficient"] * patch.normal, ops)


@dataclass(frozen=True)
class Polach(CreepLaw):
    """Polach's creep force model (Wear 258 (2005) 992–1000), without spin::

        s = |(ξ, η)|,  c_jj = sqrt((C11·ξ/s)² + (C22·η/s)²)
        ε = π·G·a·b·c_jj·s / (4·N·μ)                 (gradient of the tangential stress)
        |S| = (2Nμ/π)·[kA·ε/(1 + (kA·ε)²) + atan(kS·ε)],   S = |S|·(ξ, η)/s
        μ = μ0·((1 − A)·exp(−B·w) + A),  w = |V|·s   (slip velocity)

    kA = kS = 1 is the 1999 model (O. Polach, VSD 33 suppl. (1999) 728–739); for
    small ε, |S| = (kA + kS)/2 · G·a·b·c_jj·s, Kalker's linear magnitude when
    kA = kS = 1. Read in the first pages of the 2005 paper (a stored copy): its
    eq. (2) |S| = (2Qμ/π)·(ε/(1 + ε²) + atan ε), eq. (3) ε = (2/3)·C·π·a²·b·s/(Qμ)
    (C = 3G·c_jj/(8a), which gives the ε above) and the falling friction. The
    reduction factors' form was not in the part read: the denominator here is the
    adhesion term of eq. (2) with the reduced gradient kA·ε put in, 1 + (kA·ε)²
    (one public implementation writes 1 + kA·ε²): unconfirmed.

    Written without dividing by s: S = (G·a·b/2)·Φ(ε)·c_jj·(ξ, η) with
    Φ(ε) = kA/(1 + (kA·ε)²) + atan(kS·ε)/ε; c_jj has :data:`CREEPAGE_FLOOR` added
    in quadrature, with C11 for ξ and C22 for η, so that at zero creepage the
    Jacobian is Kalker's linear one.

    Parameters
    ----------
    friction_coefficient : float, -
        μ0, the maximum friction coefficient (at zero slip velocity), > 0.
    shear_modulus : float, Pa
        G of wheel and rail.
    k_adhesion : float, -
        kA, reduction factor in the area of adhesion, 0 < kA <= 1.
    k_slip : float, -
        kS, reduction factor in the area of slip, 0 < kS <= kA.
    friction_ratio : float, -
        A = μ∞/μ0, 0 < A <= 1 (1: no falling friction).
    friction_decay : float, s/m
        B, exponential decrease of μ with the slip velocity, >= 0.
    """

    friction_coefficient: float
    shear_modulus: float
    k_adhesion: float = 1.0
    k_slip: float = 1.0
    friction_ratio: float = 1.0
    friction_decay: float = 0.0

    kind: ClassVar[str] = "polach"
    parameters: ClassVar[tuple[str, ...]] = ("friction_coefficient", "shear_modulus",
                                             "k_adhesion", "k_slip", "friction_ratio",
                                             "friction_decay")
    may_be_zero: ClassVar[tuple[str, ...]] = ("friction_decay",)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.k_adhesion > 1.0 or self.k_slip > self.k_adhesion:
            raise ModelError(f"polach creep law: expected 0 < k_slip <= k_adhesion <= 1, got "
                             f"k_adhesion = {self.k_adhesion}, k_slip = {self.k_slip}")
        if self.friction_ratio > 1.0:
            raise ModelError(f"polach creep law: friction_ratio A = mu_inf/mu_0 must be <= 1, "
                             f"got {self.friction_ratio}")

    @staticmethod
    def _evaluate(p, xi, eta, phi, patch, ops):
        ka, ks = p["k_adhesion"], p["k_slip"]
        f2 = CREEPAGE_FLOOR * CREEPAGE_FLOOR
        s2 = ops.square(xi) + ops.square(eta) + f2
        weighted = ops.square(patch.c11 * xi) + ops.square(patch.c22 * eta)
        cx = ops.sqrt((weighted + ops.square(patch.c11) * f2) / s2)
        cy = ops.sqrt((weighted + ops.square(patch.c22) * f2) / s2)
        slip_velocity = ops.abs(patch.speed) * ops.sqrt(s2)
        mu = p["friction_coefficient"] * ((1.0 - p["friction_ratio"])
                                          * ops.exp(-p["friction_decay"] * slip_velocity)
                                          + p["friction_ratio"])
        gab = p["shear_modulus"] * patch.a * patch.b
        eps = ops.maximum(math.pi * gab * ops.sqrt(weighted + ops.square(patch.c11) * f2)
                          / (4.0 * ops.maximum(patch.normal, FORCE_FLOOR) * mu), 1e-12)
        phi_eps = ka / (1.0 + ops.square(ka * eps)) + ops.atan(ks * eps) / eps
        half = 0.5 * gab * phi_eps
        return half * cx * xi, half * cy * eta


CREEP_LAWS: dict[str, type[CreepLaw]] = {
    "carter": CarterPaper,
    "carter_kalker": CarterKalker,
    "kalker_linear": KalkerLinear,
    "kalker_vermeulen_johnson": KalkerVermeulenJohnson,
    "kalker_shen_hedrick_elkins": KalkerShenHedrickElkins,
    "polach": Polach,
}
"""Registry: the creep law's name → its class."""


def register_creep_law(name: str, cls: type[CreepLaw]) -> None:
    """Register a user creep law class under a name."""
    if name in CREEP_LAWS:
        raise ModelError(f"a creep law named {name!r} is registered already")
    if not (isinstance(cls, type) and issubclass(cls, CreepLaw)):
        raise ModelError(f"creep law {name!r}: expected a CreepLaw subclass, got {cls!r}")
    CREEP_LAWS[name] = cls


def make_creep_law(name: str, params: Mapping[str, Any]) -> CreepLaw:
    """A creep law from its registry name and keyword parameters; unknown names and
    unknown or missing parameters are errors that list what was expected."""
    try:
        cls = CREEP_LAWS[name]
    except (KeyError, TypeError):
        raise ModelError(f"unknown creep law {name!r}; known creep laws: "
                         f"{', '.join(sorted(CREEP_LAWS))}") from None
    names = [f.name for f in fields(cls)]  # type: ignore[arg-type]
    unknown = sorted(set(params) - set(names))
    if unknown:
        raise ModelError(f"{name} creep law: unknown parameter(s) {', '.join(unknown)}; "
                         f"expected some of {', '.join(names)}")
    try:
        return cls(**params)
    except TypeError as exc:
        raise ModelError(f"{name} creep law: {exc}; parameters are {', '.join(names)}") from None
