"""The hand-derived equations compiled to machine code, and RK4 over them.

:class:`railmbs.equations.Equations` evaluates the paper's equations with
vectorised numpy; for one state of a vehicle (some 70 coordinates, 100
links) that is mostly Python overhead on small arrays, about 0.5 ms per
evaluation. Here the same equations run as loops compiled by numba:

* deformations and rates of every channel from the :class:`Equations` rows
  (eq. 4), track inputs subtracted;
* every force law by its own ``_evaluate`` (:mod:`railmbs.laws`): the
  formula is printed as Python source by :data:`SOURCE_OPS` (elementary
  functions that write text instead of computing, as the Exudyn translation
  records the same formula into C++) into one loop per law class, over the
  links of that class; creepages by :func:`railmbs.equations.creepages`, the
  same way;
* forces and moments on every object with the arm r = L + ω×L (eq. 5), and
  q'' = force / mass (eq. 6);
* the fixed-step RK4 of :func:`railmbs.integrate.rk4`, with the track inputs
  of every stage tabulated by numpy beforehand, a chunk of steps at a time.

The generated module depends only on which law classes a model uses (the
numbers are arrays passed at run time), so it is written once to a cache
folder (``$RAILMBS_CACHE``, else ``$XDG_CACHE_HOME/railmbs`` or
``~/.cache/railmbs``) and numba's own cache keeps the machine code: only the
first run of a new set of law classes pays the compilation (5-10 s here).
Results agree with the numpy equations to rounding (the sums run in another
order; ~1e-15 relative, tested).
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import math
import os
import sys
import tempfile
from pathlib import Path
from types import ModuleType
from typing import Any, Callable

import numpy as np

from railmbs.equations import Equations, creepages
from railmbs.errors import SimulationError
from railmbs.laws import CarterCreepLaw, DryFrictionLaw

CHUNK_STEPS = 4096
"""Steps integrated per call into the compiled code (the track inputs of a chunk are
tabulated at once: 3 stage times × excited links × 2 floats per step)."""


# ---------------------------------------------------------------- source ops

def _literal(x: float) -> str:
    x = float(x)
    if math.isinf(x):
        return "math.inf" if x > 0 else "(-math.inf)"
    return repr(x)


class _Src:
    """An expression as Python source text; arithmetic on it builds longer text."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    @staticmethod
    def of(x: Any) -> str:
        """Source text of an expression or a number."""
        return x.text if isinstance(x, _Src) else _literal(x)

    def _bin(self, op: str, other: Any, reverse: bool = False) -> "_Src":
        a, b = _Src.of(self), _Src.of(other)
        return _Src(f"({b} {op} {a})" if reverse else f"({a} {op} {b})")

    def __add__(self, o: Any) -> "_Src":
        return self._bin("+", o)

    def __radd__(self, o: Any) -> "_Src":
        return self._bin("+", o, True)

    def __sub__(self, o: Any) -> "_Src":
        return self._bin("-", o)

    def __rsub__(self, o: Any) -> "_Src":
        return self._bin("-", o, True)

    def __mul__(self, o: Any) -> "_Src":
        return self._bin("*", o)

    def __rmul__(self, o: Any) -> "_Src":
        return self._bin("*", o, True)

    def __truediv__(self, o: Any) -> "_Src":
        return self._bin("/", o)

    def __rtruediv__(self, o: Any) -> "_Src":
        return self._bin("/", o, True)

    def __neg__(self) -> "_Src":
        return _Src(f"(-{self.text})")


class SourceOps:
    """The elementary functions of :mod:`railmbs.laws`, printing source text."""

    @staticmethod
    def abs(x: Any) -> _Src:
        return _Src(f"abs({_Src.of(x)})")

    @staticmethod
    def sqrt(x: Any) -> _Src:
        return _Src(f"math.sqrt({_Src.of(x)})")

    @staticmethod
    def tanh(x: Any) -> _Src:
        return _Src(f"math.tanh({_Src.of(x)})")

    @staticmethod
    def minimum(a: Any, b: Any) -> _Src:
        return _Src(f"min({_Src.of(a)}, {_Src.of(b)})")

    @staticmethod
    def maximum(a: Any, b: Any) -> _Src:
        return _Src(f"max({_Src.of(a)}, {_Src.of(b)})")

    @staticmethod
    def step(x: Any) -> _Src:
        return _Src(f"(1.0 if {_Src.of(x)} > 0.0 else 0.0)")

    @staticmethod
    def square(x: Any) -> _Src:
        s = _Src.of(x)
        return _Src(f"({s} * {s})")


SOURCE_OPS = SourceOps()


# --------------------------------------------- loops copied into the module
# These are compiled as they stand (numba.njit) in the generated module; they
# are plain Python, so they can also be read and stepped through here.

def kinematics(q, qd, u, ud, ptr, col, coef, excited, delta, rate):
    """Δ and Δ' of every channel (eq. 4; the rows as a sparse matrix over q), track
    inputs subtracted."""
    for c in range(ptr.size - 1):
        d = 0.0
        r = 0.0
        for k in range(ptr[c], ptr[c + 1]):
            d += coef[k] * q[col[k]]
            r += coef[k] * qd[col[k]]
        delta[c] = d
        rate[c] = r
    for k in range(excited.size):
        delta[excited[k]] -= u[k]
        rate[excited[k]] -= ud[k]


def body_accelerations(force, q, fptr, fch, fcoef, rot, weight, mass, qx, acc):
    """Forces and moments of every channel on its objects, then q'' = (W + ΣS) / m
    (eq. 5-6).

    Sparse rows by coordinate i: entries fptr[i] … fptr[i+1] − 1 name a channel
    ``fch`` and four coefficients a0 … a3 (``fcoef``), the contribution being
    S·(a0 + a1·θ + a2·φ + a3·ψ) with the angles of the coordinate's own object
    (``rot[i]``: their indices in ``qx``, q with a zero appended for a locked
    angle). For a force along its axis a0 = ±1 (+ on object 1, − on object 2);
    for its moment the a's are the components of the arm r = L + ω×L that
    r × S·e_axis takes; for an angular channel's moment a0 = ±1."""
    n = acc.size
    for i in range(n):
        qx[i] = q[i]
    qx[n] = 0.0
    for i in range(n):
        th = qx[rot[i, 0]]
        ph = qx[rot[i, 1]]
        ps = qx[rot[i, 2]]
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        s3 = 0.0
        for k in range(fptr[i], fptr[i + 1]):
            s = force[fch[k]]
            s0 += fcoef[k, 0] * s
            s1 += fcoef[k, 1] * s
            s2 += fcoef[k, 2] * s
            s3 += fcoef[k, 3] * s
        acc[i] = (weight[i] + (s0 + (s1 * th + s2 * ph + s3 * ps))) / mass[i]


def rk4_steps(y, dt, n_steps, every, u, ud, states, limit, data):
    """RK4 over n_steps from y (changed in place) with the stage inputs u, ud
    (n_steps, 3, n_excited); every ``every`` steps the state is the next row of
    ``states``. Returns the rows written, or −(row + 1) if that row's state is
    not finite or has a coordinate beyond ``limit`` (m, rad)."""
    n = y.size // 2
    k1 = np.empty(2 * n)
    k2 = np.empty(2 * n)
    k3 = np.empty(2 * n)
    k4 = np.empty(2 * n)
    tmp = np.empty(2 * n)
    acc = np.empty(n)
    h = 0.5 * dt
    w = dt / 6.0
    rows = 0
    for i in range(n_steps):
        accelerations(y[:n], y[n:], u[i, 0], ud[i, 0], acc, data)
        k1[:n] = y[n:]
        k1[n:] = acc
        for j in range(2 * n):
            tmp[j] = y[j] + h * k1[j]
        accelerations(tmp[:n], tmp[n:], u[i, 1], ud[i, 1], acc, data)
        k2[:n] = tmp[n:]
        k2[n:] = acc
        for j in range(2 * n):
            tmp[j] = y[j] + h * k2[j]
        accelerations(tmp[:n], tmp[n:], u[i, 1], ud[i, 1], acc, data)
        k3[:n] = tmp[n:]
        k3[n:] = acc
        for j in range(2 * n):
            tmp[j] = y[j] + dt * k3[j]
        accelerations(tmp[:n], tmp[n:], u[i, 2], ud[i, 2], acc, data)
        k4[:n] = tmp[n:]
        k4[n:] = acc
        for j in range(2 * n):
            y[j] = y[j] + w * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
        if (i + 1) % every == 0:
            bad = False
            for j in range(2 * n):
                if not np.isfinite(y[j]):
                    bad = True
            for j in range(n):
                if abs(y[j]) > limit:
                    bad = True
            states[rows, :] = y
            rows += 1
            if bad:
                return -rows
    return rows


def outputs(q, qd, u, ud, data, acc, delta, rate, force):
    """q'' and every channel's Δ (creepage for creep channels), Δ' and S at the
    states of the rows of q, qd (the results of a run)."""
    n = q.shape[1]
    work = np.empty(n)
    nc = delta.shape[1]
    for k in range(q.shape[0]):
        accelerations(q[k], qd[k], u[k], ud[k], work, data)
        acc[k, :] = work
        d, r, s = data[-4], data[-3], data[-2]
        for c in range(nc):
            delta[k, c] = d[c]
            rate[k, c] = r[c]
            force[k, c] = s[c]


_FIXED = (kinematics, body_accelerations, rk4_steps, outputs)


# ------------------------------------------------------------ code generator

def _law_loop(name: str, cls: type) -> list[str]:
    """A loop evaluating one independent law class over its links."""
    p = {n: _Src(f"P[j, {k}]") for k, n in enumerate(cls.parameters)}
    expr = cls._evaluate(p, _Src("delta[c]"), _Src("rate[c]"), SOURCE_OPS)
    return [f"def {name}(ch, P, delta, rate, force):",
            "    for j in range(ch.size):",
            "        c = ch[j]",
            f"        force[c] = {_Src.of(expr)}"]


def _friction_loop() -> list[str]:
    p = {n: _Src(f"P[j, {k}]") for k, n in enumerate(DryFrictionLaw.parameters)}
    expr = DryFrictionLaw._evaluate(p, _Src("delta[c]"), _Src("rate[c]"), SOURCE_OPS,
                                    _Src("normal"))
    return ["def friction_law(ch, P, source, share, const, on, delta, rate, force):",
            "    for j in range(ch.size):",
            "        c = ch[j]",
            "        normal = (share[j] * max(force[source[j]], 0.0) if source[j] >= 0 "
            "else const[j]) * on",
            f"        force[c] = {_Src.of(expr)}"]


def _creep_loop() -> list[str]:
    p = {n: _Src(f"P[j, {k}]") for k, n in enumerate(CarterCreepLaw.parameters)}
    ex, ey = creepages(p, _Src("side[j]"), _Src("delta[cy]"), _Src("rate[cx]"),
                       _Src("rate[cy]"), _Src("yaw"), _Src("speed"))
    sx, sy = CarterCreepLaw._evaluate(p, _Src("ex"), _Src("ey"), SOURCE_OPS, _Src("load"))
    return ["def creep_law(chx, chy, P, load_ch, yaw_q, side, speed, on, q, delta, rate, force):",
            "    for j in range(chx.size):",
            "        cx = chx[j]",
            "        cy = chy[j]",
            "        load = max(force[load_ch[j]], 0.0)",
            "        yaw = q[yaw_q[j]] if yaw_q[j] >= 0 else 0.0",
            f"        ex = {_Src.of(ex)}",
            f"        ey = {_Src.of(ey)}",
            f"        force[cx] = {_Src.of(sx)} * on",
            f"        force[cy] = {_Src.of(sy)} * on",
            "        delta[cx] = ex",
            "        delta[cy] = ey"]


def module_source(eq: Equations) -> str:
    """Source of the compiled module for the law classes of ``eq``.

    Its ``accelerations(q, qd, u, ud, acc, data)`` fills q'' (m/s², rad/s²)
    from q, q', the track inputs u, u' (m, m/s) of ``eq.excited_channels`` and
    the model's arrays ``data`` (:func:`model_data`); ``rk4_steps`` integrates.
    """
    lines = ["# Generated by railmbs.compiled; compiled by numba. Do not edit.",
             "import math", "import numba", "import numpy as np", ""]
    names = []
    for fn in _FIXED:
        lines += [inspect.getsource(fn), ""]
        names.append(fn.__name__)
    body = ["def accelerations(q, qd, u, ud, acc, data):",
            "    (ptr, col, coef, excited, fptr, fch, fcoef, rot, weight, mass,",
            "     groups, friction, creep, switch, delta, rate, force, qx) = data",
            "    kinematics(q, qd, u, ud, ptr, col, coef, excited, delta, rate)"]
    for k, g in enumerate(eq.groups):
        name = f"law_{k}_{g.cls.__name__}"
        lines += _law_loop(name, g.cls) + [""]
        names.append(name)
        body.append(f"    {name}(groups[{k}][0], groups[{k}][1], delta, rate, force)")
    if eq.friction is not None:
        lines += _friction_loop() + [""]
        names.append("friction_law")
        body.append("    friction_law(friction[0], friction[1], friction[2], friction[3], "
                    "friction[4], switch[0], delta, rate, force)")
    if eq.creep is not None:
        lines += _creep_loop() + [""]
        names.append("creep_law")
        body.append("    creep_law(creep[0], creep[1], creep[2], creep[3], creep[4], creep[5], "
                    "creep[6], switch[1], q, delta, rate, force)")
    body.append("    body_accelerations(force, q, fptr, fch, fcoef, rot, weight, mass, qx, acc)")
    lines += body + [""]
    names.append("accelerations")
    lines += [f"{n} = numba.njit(cache=True, error_model='numpy')({n})" for n in names]
    return "\n".join(lines) + "\n"


def model_data(eq: Equations, friction: bool = True, creep: bool = True,
               unit_mass: bool = False) -> tuple:
    """The model's numbers as the arrays the module's ``accelerations`` takes (and
    its work arrays).

    ``friction`` and ``creep`` False leave those forces out (statics);
    ``unit_mass`` makes ``accelerations`` return the generalized forces (N, N·m)."""
    nb, nc = eq.n_bodies, eq.n_channels
    qmap = -np.ones((nb + 1, 6), dtype=np.int64)        # ground row last: never free
    qmap[:nb][eq.free_mask] = np.arange(eq.n_dof)
    # eq. 4 rows over q as a sparse matrix (compressed rows)
    ptr, col, coef = [0], [], []
    for c in range(nc):
        for sign, rows, ends in ((1.0, eq.rows2, eq.end2), (-1.0, eq.rows1, eq.end1)):
            for k in range(6):
                i = qmap[ends[c], k]
                if rows[c, k] != 0.0 and i >= 0:
                    col.append(i)
                    coef.append(sign * rows[c, k])
        ptr.append(len(col))
    # forces and moments by coordinate: entries (channel, a0..a3), see body_accelerations
    entries: list[list[tuple[int, list[float]]]] = [[] for _ in range(eq.n_dof)]
    # r × e_a: its two components (moment axis, sign, component of r) for a force along a
    cross = {0: ((4, 1.0, 2), (5, -1.0, 1)), 1: ((3, -1.0, 2), (5, 1.0, 0)),
             2: ((3, 1.0, 1), (4, -1.0, 0))}
    for c in range(nc):
        for sign, ends, arms in ((1.0, eq.end1, eq.arms1), (-1.0, eq.end2, eq.arms2)):
            b = int(ends[c])
            if b == nb:
                continue
            lx, ly, lz = arms[c]
            # r = L + ω×L: constant and coefficients of θ, φ, ψ, per component
            r = ((lx, 0.0, lz, -ly), (ly, -lz, 0.0, lx), (lz, ly, -lx, 0.0))
            if eq.force_dir[c].any():
                a = int(eq.force_dir[c].argmax())
                parts = [(a, [sign, 0.0, 0.0, 0.0])]
                parts += [(m_axis, [sign * m_sign * x for x in r[comp]])
                          for m_axis, m_sign, comp in cross[a]]
            else:
                parts = [(3 + int(eq.moment_dir[c].argmax()), [sign, 0.0, 0.0, 0.0])]
            for k, co in parts:
                i = qmap[b, k]
                if i >= 0:
                    entries[i].append((c, co))
    fptr = np.cumsum([0] + [len(e) for e in entries])
    fch = [c for e in entries for c, _ in e]
    fcoef = np.array([co for e in entries for _, co in e], dtype=float).reshape(-1, 4)
    body_of = np.nonzero(eq.free_mask)[0]
    rot = qmap[body_of][:, 3:6]
    rot[rot < 0] = eq.n_dof                              # a locked angle: the zero of qx

    def params(g: Any) -> np.ndarray:
        cols = [np.asarray(g.params[n], dtype=float) for n in g.cls.parameters]
        return np.ascontiguousarray(np.stack(cols, axis=1) if cols
                                    else np.zeros((len(g.channels), 0)))

    def i64(a: Any) -> np.ndarray:
        return np.ascontiguousarray(a, dtype=np.int64)

    def index(a: Any) -> np.ndarray:
        # unsigned: numba then skips the wrap-around test of negative indices (~20 %)
        return np.ascontiguousarray(a, dtype=np.uint64)

    def f64(a: Any) -> np.ndarray:
        return np.ascontiguousarray(a, dtype=float)

    groups = tuple((index(g.channels), params(g)) for g in eq.groups)
    empty_i, empty_u, empty_f = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.uint64), np.zeros(0)
    friction_data: tuple = (empty_u, np.zeros((0, 0)), empty_i, empty_f, empty_f)
    if eq.friction is not None:
        friction_data = (index(eq.friction.channels), params(eq.friction), i64(eq.friction_source),
                    f64(eq.friction_share), f64(eq.friction_const))
    creep_data: tuple = (empty_u, empty_u, np.zeros((0, 0)), empty_u, empty_i, empty_f, 1.0)
    if eq.creep is not None:
        g = eq.creep
        creep_data = (index(g.channels[:, 0]), index(g.channels[:, 1]), params(g), index(eq.creep_load),
                 i64(qmap[eq.creep_wheel, 5]), f64(eq.creep_side), float(eq.speed))
    return (i64(ptr), index(col), f64(coef), index(eq.excited_channels), i64(fptr), index(fch),
            f64(fcoef), index(rot), f64(eq.weight[eq.free_mask]), np.ones(eq.n_dof) if unit_mass else f64(eq.mass),
            groups, friction_data, creep_data, np.array([float(friction), float(creep)]),
            np.zeros(nc), np.zeros(nc), np.zeros(nc), np.zeros(eq.n_dof + 1))


# -------------------------------------------------------------- compilation

def cache_folder() -> Path:
    """Where generated modules (and numba's machine code beside them) are kept."""
    env = os.environ.get("RAILMBS_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "railmbs"


_MODULES: dict[str, ModuleType] = {}


def _write(folder: Path, name: str, source: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    if not path.exists() or path.read_text() != source:
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "w") as f:
            f.write(source)
        os.replace(tmp, path)
    return path


def load_module(source: str) -> ModuleType:
    """Import a generated module (written to :func:`cache_folder`, or to a temporary
    folder if that cannot be written)."""
    try:
        import numba  # noqa: F401
    except ImportError:  # pragma: no cover - numba is a dependency
        raise SimulationError("the compiled equations need numba (pip install numba), "
                              "one of railmbs' dependencies") from None
    import numba
    key = hashlib.sha256((source + numba.__version__ + sys.version).encode()).hexdigest()[:16]
    if key in _MODULES:
        return _MODULES[key]
    name = f"railmbs_equations_{key}"
    try:
        path = _write(cache_folder(), name, source)
    except OSError:
        path = _write(Path(tempfile.gettempdir()) / "railmbs-cache", name, source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _MODULES[key] = module
    return module


class CompiledEquations:
    """The equations of one model, compiled.

    Parameters
    ----------
    eq : Equations
        The model's equations (speed and track included).
    """

    def __init__(self, eq: Equations) -> None:
        self.eq = eq
        self.module = load_module(module_source(eq))
        self.data = model_data(eq)
        self._static_data: dict[tuple[bool, bool], tuple] = {}
        self._last_inputs: tuple[float, np.ndarray, np.ndarray] | None = None

    def _inputs(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Track inputs at t, kept for the next call at the same t (statics and the
        stability limit evaluate hundreds of states at t = 0)."""
        if self._last_inputs is None or self._last_inputs[0] != t:
            u, ud = self.eq.excitation(t)
            self._last_inputs = (t, np.ascontiguousarray(u, dtype=float),
                                 np.ascontiguousarray(ud, dtype=float))
        return self._last_inputs[1], self._last_inputs[2]

    def generalized_forces(self, t: float, q: np.ndarray, qd: np.ndarray,
                           friction: bool = True, creep: bool = True) -> np.ndarray:
        """Generalized forces (N, N·m) on the free coordinates, weight included, as
        :meth:`Equations.generalized_forces`."""
        key = (bool(friction), bool(creep))
        if key not in self._static_data:
            self._static_data[key] = model_data(self.eq, friction, creep, unit_mass=True)
        u, ud = self._inputs(t)
        out = np.empty(self.eq.n_dof)
        self.module.accelerations(np.ascontiguousarray(q, dtype=float),
                                  np.ascontiguousarray(qd, dtype=float), u, ud, out,
                                  self._static_data[key])
        return out

    def outputs(self, times: np.ndarray, q: np.ndarray, qd: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """q'' and the link channels at a batch of states, as
        :meth:`Equations.link_state` and :meth:`Equations.accelerations`.

        Parameters
        ----------
        times : ndarray (nt,), s
        q, qd : ndarray (nt, n_dof), m, rad and m/s, rad/s

        Returns
        -------
        acc : ndarray (nt, n_dof)
            q'' (m/s², rad/s²).
        delta, rate, force : ndarray (nt, n_channels)
            Δ (m, rad; creepage for creep channels), Δ' and S (N, N·m).
        """
        nt, nc = len(times), self.eq.n_channels
        u, ud = self.eq.excitation(np.asarray(times, dtype=float))
        acc = np.empty((nt, self.eq.n_dof))
        delta, rate, force = (np.empty((nt, nc)) for _ in range(3))
        self.module.outputs(np.ascontiguousarray(q, dtype=float),
                            np.ascontiguousarray(qd, dtype=float), np.ascontiguousarray(u),
                            np.ascontiguousarray(ud), self.data, acc, delta, rate, force)
        return acc, delta, rate, force

    def accelerations(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """q'' (n_dof,) at one state (m/s², rad/s²), as :meth:`Equations.accelerations`."""
        u, ud = self._inputs(t)
        acc = np.empty(self.eq.n_dof)
        self.module.accelerations(np.ascontiguousarray(q, dtype=float),
                                  np.ascontiguousarray(qd, dtype=float), u, ud, acc, self.data)
        return acc

    def stage_inputs(self, first_step: int, n_steps: int, dt: float
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Track inputs (m, m/s) at RK4's stage times t, t + dt/2, t + dt of steps
        first_step … first_step + n_steps − 1, shape (n_steps, 3, n_excited); the
        times are formed as :func:`railmbs.integrate.rk4` forms them."""
        t = np.arange(first_step, first_step + n_steps, dtype=float) * dt
        u, ud = self.eq.excitation(np.stack([t, t + 0.5 * dt, t + dt], axis=1))
        return np.ascontiguousarray(u), np.ascontiguousarray(ud)

    def rk4(self, y0: np.ndarray, steps: int, every: int, dt: float, limit: float,
            progress: Callable[[float], None] | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
        """Fixed-step RK4 (see :func:`railmbs.integrate.rk4`).

        Parameters
        ----------
        y0 : ndarray (2·n_dof,)
            Initial [q, q'] (m, rad; m/s, rad/s).
        steps : int
            Number of steps.
        every : int
            Output every this many steps.
        dt : float, s
            Step size.
        limit : float, m or rad
            A coordinate beyond this is a divergence.
        progress : callable, optional
            Called with the fraction done after every chunk of steps.

        Returns
        -------
        time : ndarray (nt,), s
        states : ndarray (nt, 2·n_dof)

        Raises
        ------
        SimulationError
            NaN or divergence (message of :func:`railmbs.integrate.check_state`).
        """
        from railmbs.integrate import check_state

        eq = self.eq
        y = np.array(y0, dtype=float)
        n_out = steps // every + 1
        states = np.zeros((n_out, y.size))
        states[0] = y
        row = 1
        chunk = max(every, (CHUNK_STEPS // every) * every)
        done = 0
        while done < steps:
            n = min(chunk, steps - done)
            u, ud = self.stage_inputs(done, n, dt)
            written = self.module.rk4_steps(y, dt, n, every, u, ud, states[row:], limit,
                                            self.data)
            if written < 0:
                t = (done + (-written) * every) * dt
                check_state(eq, t, states[row - written - 1])
                raise SimulationError(f"run of {eq.model.name!r} failed at t = {t:.6g} s")
            row += written
            done += n
            if progress is not None:
                progress(done / steps)
        return (np.arange(n_out) * every) * dt, states


def compiled(eq: Equations) -> CompiledEquations:
    """The compiled equations of ``eq``, made once and kept with it."""
    ce = getattr(eq, "_compiled", None)
    if ce is None:
        ce = CompiledEquations(eq)
        eq._compiled = ce
    return ce
