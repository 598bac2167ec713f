"""Translation of a railmbs model into Exudyn, and Exudyn's solver runs.

This is the only module that speaks Exudyn (camelCase keywords, item
numbers, user-function signatures stay here). The translation:

* every body becomes an Exudyn rigid body on a ``RotationRxyz`` node (six
  plain coordinates x, y, z, rx, ry, rz; for small angles rx, ry, rz are roll,
  pitch and yaw) in the frame moving with the vehicle; each locked coordinate
  is a coordinate constraint to the ground (RK44 eliminates them);
* a track mass becomes an ``RotationRxyz`` node whose mass is given by an
  ``ObjectGenericODE2`` mass matrix, with every coordinate but its free one
  locked. The lateral and vertical track masses under one wheel (the rails of
  one creep link and of its wheel-load link) share one node with the mass
  diag(·, m_lateral, m_vertical, ·, ·, ·), so that one connector sees the whole
  contact;
* links are grouped by the pair of objects and attachment points they join;
  one group becomes one connector carrying all its directions:
  ``ObjectConnectorCartesianSpringDamper`` for translational links (exact
  relative displacement of the two points, forces along the fixed axes, as
  the paper's links), ``ObjectConnectorCoordinateSpringDamper`` on the
  rotation coordinates for angular links, and
  ``ObjectConnectorRigidBodySpringDamper`` for a group that needs the
  relative rotation too (wheel–rail creep uses the wheelset's yaw; an angular
  friction whose normal force is a translational link's force). A link whose
  law takes another link's force (friction wedge, creep wheel load) must be
  in the same group as that link;
* every force law is evaluated by the law's own formula (``_evaluate`` in
  :mod:`railmbs.laws`) over ``exudyn.symbolic`` operations, so the user
  functions run in C++, or over plain Python math (``symbolic=False``, for
  debugging); both give the same numbers;
* the speed V, the statics switches (friction and creep off) and the track
  inputs are ``exudyn.symbolic`` variables changed without rebuilding. The
  track inputs are sampled once per step, in a pre-step function, at the end
  of the step for the implicit solvers and at its middle for RK44.

Statics: Exudyn's static solver, with dry friction and creep switched off
(as the equations engine) and, because a rail vehicle without creep floats
longitudinally and laterally, with weak holding springs on every coordinate
(stiffness m·(2π·0.01 Hz)²) that are switched off before the dynamic run;
the static solve is repeated with the holders re-centred on the last
solution, so that their pull on the equilibrium vanishes (each pass divides
it by k/k_hold, 1e4 or more for vehicle links).

Link channels in the results (deformation, force) are evaluated from
Exudyn's body motions with the model's laws and eq. 4 kinematics (the
compiled :meth:`railmbs.compiled.CompiledEquations.outputs`, which equal
:meth:`railmbs.equations.Equations.link_state`); body coordinates,
velocities and accelerations are Exudyn's own.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

os.environ.setdefault("EXUDYN_SUPPRESS_UI_WINDOW_OPEN", "1")

import exudyn as exu  # noqa: E402
from exudyn.itemInterface import (LoadCoordinate, LoadMassProportional,  # noqa: E402
                                  MarkerBodyMass, MarkerBodyPosition, MarkerBodyRigid,
                                  MarkerNodeCoordinate, MarkerNodePosition, MarkerNodeRigid,
                                  NodeGenericODE2, NodePointGround, NodeRigidBodyRxyz,
                                  ObjectConnectorCartesianSpringDamper,
                                  ObjectConnectorCoordinate,
                                  ObjectConnectorCoordinateSpringDamper,
                                  ObjectConnectorRigidBodySpringDamper, ObjectGenericODE2,
                                  ObjectGround, ObjectRigidBody, SensorNode)
from exudyn.utilities import CreateSymbolicUserFunction  # noqa: E402

from railmbs.bodies import COORDINATES, GROUND, Body, BodyKind  # noqa: E402
from railmbs.compiled import compiled  # noqa: E402
from railmbs.equations import Equations, creepages  # noqa: E402
from railmbs.errors import ModelError, SimulationError  # noqa: E402
from railmbs.integrate import (DIVERGENCE_LIMIT, _check_times,  # noqa: E402
                               static_equilibrium)
from railmbs.laws import CarterCreepLaw, DryFrictionLaw  # noqa: E402
from railmbs.links import AXIS, Link  # noqa: E402
from railmbs.model import Model  # noqa: E402
from railmbs.results import Results  # noqa: E402
from railmbs.track import Track  # noqa: E402

esym = exu.symbolic
SOLVERS = {"generalized-alpha": exu.DynamicSolverType.GeneralizedAlpha,
           "rk44": exu.DynamicSolverType.RK44}
"""Exudyn solvers by railmbs name (``default`` is generalized-alpha)."""

NEWTON_TOLERANCE = 1e-4
"""Relative Newton tolerance of the dynamic solvers (residual over the step's initial
residual).

Measured against 1e-8 at the same step (railmbs.crosscheck.compare, relative RMS of
each of the 72 coordinates, 1 s at 20 m/s): the loaded gondola on ORE B176 low track
at dt 1e-3 max 3.1e-5, median 2.5e-6, and at dt 1e-4 max 3.6e-5, median 3.3e-6; the
empty gondola on FRA class 4 max 4.3e-5, median 4.0e-6; the loaded one there max
1.0e-4, median 5.1e-6. The error of the step dt 1e-3 itself (against dt 1e-4) is
2e-3 to 1e-2 (max) in these runs and does not change in the second digit. Newton
iterations a step: 5.75 -> 3.14 (loaded, ORE), 7.1 -> 5.0 (empty, FRA 4), against
1e-6. (1e-3 would save another quarter of the iterations but moves the motion by
3.9e-4 to 7.4e-4 against 1e-8, up to 8 % of the step error at dt 1e-3.)
"""

SPECTRAL_RADIUS = 0.9
"""Generalized-alpha spectral radius at infinite frequency (numerical damping of
the highest modes only)."""

HOLD_FREQUENCY = 0.01
"""Hz, natural frequency of the weak holding springs used only in statics."""

HOLD_STIFFER = 1.0e4
"""Factor on the holders of directions nothing else holds in statics (1 Hz)."""

HOLD_PASSES = 3
"""Static solves, each with the holding springs re-centred on the previous solution."""

_TRACK_KINDS = (BodyKind.TRACK_VERTICAL, BodyKind.TRACK_LATERAL)


def _sym(x: Any) -> Any:
    return x if isinstance(x, esym.Real) else esym.Real(float(x))


def _plain(x: Any, value: float) -> bool:
    """x is a plain number (not an expression) equal to value."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and x == value


def _raw(x: Any) -> Any:
    """The exudyn.symbolic expression (or plain number) behind x."""
    return x.x if isinstance(x, _Expr) else x


class _Expr:
    """An exudyn.symbolic expression being recorded, which leaves out the
    operations with a plain 0 or 1 that the formulas write for generality:
    x + 0, x - 0, x·1, x/1 are x and x·0, 0/x are 0.

    The laws add terms that vanish for a given link (a zero offset, a link with
    no excitation, a force component no link gives); recorded as they are, these
    are nodes the C++ user function walks at every call. The values are the
    same for finite x (up to the sign of a zero).
    """

    __slots__ = ("x",)

    def __init__(self, x: Any) -> None:
        self.x = x

    def __add__(self, other: Any) -> Any:
        return self if _plain(other, 0.0) else _Expr(self.x + _raw(other))

    def __radd__(self, other: Any) -> Any:
        return self if _plain(other, 0.0) else _Expr(_raw(other) + self.x)

    def __sub__(self, other: Any) -> Any:
        return self if _plain(other, 0.0) else _Expr(self.x - _raw(other))

    def __rsub__(self, other: Any) -> Any:
        return -self if _plain(other, 0.0) else _Expr(_raw(other) - self.x)

    def __mul__(self, other: Any) -> Any:
        if _plain(other, 0.0):
            return 0.0
        return self if _plain(other, 1.0) else _Expr(self.x * _raw(other))

    def __rmul__(self, other: Any) -> Any:
        if _plain(other, 0.0):
            return 0.0
        return self if _plain(other, 1.0) else _Expr(_raw(other) * self.x)

    def __truediv__(self, other: Any) -> Any:
        return self if _plain(other, 1.0) else _Expr(self.x / _raw(other))

    def __rtruediv__(self, other: Any) -> Any:
        return 0.0 if _plain(other, 0.0) else _Expr(_raw(other) / self.x)

    def __pow__(self, other: Any) -> Any:
        return _Expr(self.x ** _raw(other))

    def __neg__(self) -> Any:
        return _Expr(-self.x)


class SymbolicOps:
    """The elementary functions of :mod:`railmbs.laws` over exudyn.symbolic
    (on :class:`_Expr`; plain numbers are worked out in Python)."""

    wrap = _Expr
    raw = staticmethod(_raw)

    @staticmethod
    def abs(x: Any) -> Any:
        return _Expr(esym.abs(x.x)) if isinstance(x, _Expr) else abs(x)

    @staticmethod
    def sqrt(x: Any) -> Any:
        return _Expr(esym.sqrt(x.x)) if isinstance(x, _Expr) else math.sqrt(x)

    @staticmethod
    def tanh(x: Any) -> Any:
        return _Expr(esym.tanh(x.x)) if isinstance(x, _Expr) else math.tanh(x)

    # esym.min / esym.max hold each argument once; IfThenElse(a < b, a, b) held it
    # twice, so every nested clip doubled the recorded tree (and its evaluation).
    @staticmethod
    def minimum(a: Any, b: Any) -> Any:
        if isinstance(b, float) and b == math.inf:
            return a
        if not isinstance(a, _Expr) and not isinstance(b, _Expr):
            return MathOps.minimum(a, b)
        return _Expr(esym.min(_sym(_raw(a)), _sym(_raw(b))))

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        if isinstance(b, float) and b == -math.inf:
            return a
        if not isinstance(a, _Expr) and not isinstance(b, _Expr):
            return MathOps.maximum(a, b)
        return _Expr(esym.max(_sym(_raw(a)), _sym(_raw(b))))

    @staticmethod
    def step(x: Any) -> Any:
        if not isinstance(x, _Expr):
            return MathOps.step(x)
        return _Expr(esym.IfThenElse(x.x > _sym(0.0), _sym(1.0), _sym(0.0)))

    @staticmethod
    def square(x: Any) -> Any:
        return _Expr(x.x ** 2) if isinstance(x, _Expr) else x * x


class MathOps:
    """The same functions on Python floats (the plain-Python user functions)."""

    @staticmethod
    def wrap(x: Any) -> Any:
        return x

    @staticmethod
    def raw(x: Any) -> Any:
        return x

    abs = staticmethod(abs)
    sqrt = staticmethod(math.sqrt)
    tanh = staticmethod(math.tanh)

    @staticmethod
    def minimum(a: float, b: float) -> float:
        return a if a < b else b

    @staticmethod
    def maximum(a: float, b: float) -> float:
        return a if a > b else b

    @staticmethod
    def step(x: float) -> float:
        return 1.0 if x > 0.0 else 0.0

    @staticmethod
    def square(x: float) -> float:
        return x * x


class _Switches:
    """Values the user functions read: speed ``V``, the statics switches
    ``friction`` and ``creep`` (1 on, 0 off) and the track inputs ``u<i>``,
    ``ud<i>`` (m, m/s) of the excited links.

    Symbolic: ``esym.Real`` variables recorded into the C++ functions;
    Python: plain floats read at every call.
    """

    def __init__(self, symbolic: bool, speed: float, n_inputs: int) -> None:
        self.symbolic = symbolic
        start = {"V": speed, "friction": 1.0, "creep": 1.0}
        for i in range(n_inputs):
            start[f"u{i}"] = 0.0
        for i in range(n_inputs):
            start[f"ud{i}"] = 0.0
        self.values: dict[str, Any] = (
            {k: esym.Real(k, v) for k, v in start.items()} if symbolic else start)
        self.n_inputs = n_inputs
        # the inputs in the order of set_inputs' row: u0 … u(n-1), ud0 … ud(n-1)
        self._input_names = list(start)[3:]
        self._input_variables = [self.values[k] for k in self._input_names]

    def get(self, name: str) -> Any:
        """The variable (symbolic) or its current value (Python)."""
        return self.values[name]

    def set(self, name: str, value: float) -> None:
        if self.symbolic:
            self.values[name].SetValue(float(value))
        else:
            self.values[name] = float(value)

    def set_inputs(self, u: np.ndarray, ud: np.ndarray) -> None:
        """Set the track inputs: displacements u (m) and rates ud (m/s), one per input."""
        self.set_input_row(np.concatenate([u, ud]).tolist())

    def set_input_row(self, row: list[float]) -> None:
        """Set the track inputs from one row [u0 … u(n-1), ud0 … ud(n-1)] (m, m/s) of
        Python floats: the per-step path, one C++ call per variable and nothing else."""
        if self.symbolic:
            # map over the unbound method: ~0.5 µs a variable, a third less than a loop
            list(map(esym.Real.SetValue, self._input_variables, row))
        else:
            self.values.update(zip(self._input_names, row))


class _InputTable:
    """The track inputs of every time step of a run, sampled in vectorised blocks.

    Row k holds [u, ud] at ``k·dt + shift``. A pre-step function is called once
    a step; evaluating the excitation there costs ~0.1 ms a step, a block of
    ``block`` steps costs as much as a few single steps. Times off the grid
    (a step Exudyn's adaptive step control has cut) are sampled directly.

    Parameters
    ----------
    excitation : callable
        t (s, scalar or array) → (u (m), ud (m/s)), as
        :class:`railmbs.track.TrackExcitation`.
    dt : float, s
        Time step.
    shift : float, s
        Added to the step time before sampling.
    block : int
        Steps sampled at once (bounds the memory of a long run).
    """

    def __init__(self, excitation: Callable[[Any], tuple[np.ndarray, np.ndarray]],
                 dt: float, shift: float = 0.0, block: int = 1000) -> None:
        self.excitation = excitation
        self.dt = float(dt)
        self.shift = float(shift)
        self.block = int(block)
        self._first = -1                 # step index of the table's first row
        self._rows: np.ndarray = np.zeros((0, 0))

    def row(self, t: float) -> list[float]:
        """[u, ud] (m, m/s) sampled at t + shift (t in s), as a list of floats."""
        x = t / self.dt
        k = round(x)
        if abs(x - k) > 1e-6 or k < 0:
            u, ud = self.excitation(t + self.shift)
            return np.concatenate([u, ud]).tolist()
        i = k - self._first
        if self._first < 0 or not 0 <= i < self.block:
            self._first = k
            times = (k + np.arange(self.block)) * self.dt + self.shift
            u, ud = self.excitation(times)
            self._rows = np.concatenate([u, ud], axis=1)
            i = 0
        return self._rows[i].tolist()


@dataclass(frozen=True)
class _Prepared:
    """What a user function needs of one link, worked out once at translation."""

    link: Link
    params: dict
    axis: int            # 0..2 along x, y, z (or about them, angular links)
    side: float          # sign of the contact point's Y on the wheelset (creep)
    input: int | None    # index of the link's track input, if excited


@dataclass
class _Group:
    """Links joining one pair of Exudyn nodes at one pair of points."""

    key: tuple
    links: list[Link] = field(default_factory=list)

    @property
    def needs_rotation(self) -> bool:
        return any(l.is_creep or (l.is_angular and l.depends_on) for l in self.links)


class ExudynModel:
    """A railmbs model translated into an Exudyn system.

    Parameters
    ----------
    model : Model
        The model (validated here).
    speed : float, m/s
        Vehicle speed V (can be changed later with :meth:`set_speed`).
    track : Track, optional
        Track irregularities.
    symbolic : bool
        True: user functions in C++ via exudyn.symbolic; False: plain Python.

    Attributes
    ----------
    n_connectors : int
        Connectors created for the links.
    connectors : list of tuple
        (item number, user-function name, link names, user function object)
        of every connector, for inspection and tests.
    """

    def __init__(self, model: Model, speed: float, track: Track | None = None,
                 symbolic: bool = True) -> None:
        self.eq = Equations(model, speed, track)      # validation, channels, link outputs
        self.model = model
        self.track = self.eq.track
        self.symbolic = symbolic
        self.sc = exu.SystemContainer()
        self.mbs = self.sc.AddSystem()
        self._keep: list[Any] = []                    # symbolic functions must stay alive
        self.connectors: list[tuple[int, str, list[str], Any]] = []
        self._holders: list[int] = []
        self._holder_coordinate: list[tuple[int, int]] = []
        self._holder_stiffness: list[float] = []
        self._build_nodes()
        self._build_links()
        self._build_sensors()
        self.mbs.Assemble()
        self._holder_index = [self.mbs.GetNodeODE2Index(n) + c
                              for n, c in self._holder_coordinate]

    # ------------------------------------------------------------- bodies
    def _rail_pairs(self) -> dict[str, str]:
        """Lateral track mass → vertical track mass sharing one Exudyn node."""
        pairs: dict[str, str] = {}
        model = self.model
        for link in model.links:
            if not link.is_creep or link.lower == GROUND:
                continue
            lateral = model.body(link.lower)
            contact = model.link(link.law.load_link)
            if contact.lower == GROUND:
                continue
            vertical = model.body(contact.lower)
            if (lateral.kind is BodyKind.TRACK_LATERAL
                    and vertical.kind is BodyKind.TRACK_VERTICAL):
                if lateral.name in pairs or vertical.name in pairs.values():
                    raise ModelError(
                        f"Exudyn translation: track masses {lateral.name!r} / "
                        f"{vertical.name!r} are under more than one wheel; expected one "
                        "lateral and one vertical track mass per wheel")
                pairs[lateral.name] = vertical.name
            else:
                raise ModelError(
                    f"Exudyn translation: creep link {link.name!r} runs on {lateral.name!r} "
                    f"({lateral.kind.value}) and its wheel load link {contact.name!r} on "
                    f"{vertical.name!r} ({vertical.kind.value}); expected a lateral and a "
                    "vertical track mass (or the ground for both)")
        return pairs

    def _build_nodes(self) -> None:
        mbs, model = self.mbs, self.model
        g = model.gravity
        self.ground = mbs.AddObject(ObjectGround())
        n_ground = mbs.AddNode(NodePointGround())
        self._ground_coord = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n_ground,
                                                                coordinate=0))
        pairs = self._rail_pairs()
        partner = {v: k for k, v in pairs.items()}
        self.node_of: dict[str, int] = {}
        self.body_of: dict[str, int | None] = {}
        self.node_position: dict[int, np.ndarray] = {}
        for body in model.bodies:
            if body.name in self.node_of:
                continue
            if body.kind in _TRACK_KINDS:
                group = [body]
                other = pairs.get(body.name) or partner.get(body.name)
                if other is not None:
                    group.append(model.body(other))
                self._add_track_node(group, g)
            else:
                self._add_rigid_body(body, g)

    def _lock(self, node: int, coordinates: list[int]) -> None:
        for c in coordinates:
            m = self.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=c))
            self.mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[self._ground_coord, m]))

    def _hold(self, node: int, coordinates: list[int], masses: np.ndarray) -> None:
        """Weak springs to ground, active only in statics."""
        for c in coordinates:
            k = float(masses[c]) * (2.0 * math.pi * HOLD_FREQUENCY) ** 2
            m = self.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=c))
            self._holders.append(self.mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[self._ground_coord, m], stiffness=k, damping=0.0)))
            self._holder_coordinate.append((node, c))
            self._holder_stiffness.append(k)

    def _add_rigid_body(self, body: Body, g: float) -> None:
        mbs = self.mbs
        jx, jy, jz = body.inertia
        # locked rotations may have zero inertia; Exudyn needs a regular mass matrix
        inertia = [max(j, 1e-3 * body.mass) for j in (jx, jy, jz)]
        node = mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=[*body.position, 0, 0, 0]))
        obj = mbs.AddObject(ObjectRigidBody(nodeNumber=node, mass=body.mass,
                                            inertia=[*inertia, 0.0, 0.0, 0.0]))
        mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(
            MarkerBodyMass(bodyNumber=obj)), loadVector=[0.0, 0.0, g]))
        self._lock(node, [i for i, f in enumerate(body.free_mask) if not f])
        self._hold(node, [i for i, f in enumerate(body.free_mask) if f], body.mass_diagonal)
        self.node_of[body.name] = node
        self.body_of[body.name] = obj
        self.node_position[node] = np.asarray(body.position)

    def _add_track_node(self, bodies: list[Body], g: float) -> None:
        mbs = self.mbs
        masses = np.ones(6)
        free = np.zeros(6, dtype=bool)
        for b in bodies:
            idx = [i for i, f in enumerate(b.free_mask) if f]
            free[idx] = True
            masses[idx] = b.mass
        position = np.asarray(bodies[-1].position if len(bodies) > 1 else bodies[0].position)
        node = mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=[*position, 0, 0, 0]))
        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.diag(masses)))
        if free[2]:
            m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=2))
            mbs.AddLoad(LoadCoordinate(markerNumber=m, load=masses[2] * g))
        self._lock(node, [i for i in range(6) if not free[i]])
        self._hold(node, [i for i in range(6) if free[i]], masses)
        for b in bodies:
            self.node_of[b.name] = node
            self.body_of[b.name] = None
        self.node_position[node] = position

    # -------------------------------------------------------------- links
    def _marker(self, name: str, point: np.ndarray,
                position_only: bool = False) -> tuple[int, np.ndarray]:
        """A marker at a point of a body (or of the ground); its nominal position.

        Rigid (position and orientation), or, with ``position_only``, a position
        marker: the same point, without the rotation Jacobian a connector that
        uses only the point's motion does not need.
        """
        mbs = self.mbs
        if name == GROUND:
            kind = MarkerBodyPosition if position_only else MarkerBodyRigid
            return mbs.AddMarker(kind(bodyNumber=self.ground, localPosition=list(point))), point
        node = self.node_of[name]
        obj = self.body_of[name]
        if obj is None:          # track node: its rotations are locked, a node marker will do
            kind = MarkerNodePosition if position_only else MarkerNodeRigid
            return mbs.AddMarker(kind(nodeNumber=node)), self.node_position[node]
        local = point - self.node_position[node]
        kind = MarkerBodyPosition if position_only else MarkerBodyRigid
        return mbs.AddMarker(kind(bodyNumber=obj, localPosition=list(local))), point

    def _build_links(self) -> None:
        eq = self.eq
        excited = {l.name: i for i, l in enumerate(l for l in eq.links if l.track_input)}
        self._excited = excited
        self.switches = _Switches(self.symbolic, eq.speed, len(excited))
        self.excitation = eq.excitation      # the same track sampling as the equations
        groups: dict[tuple, _Group] = {}
        for link in eq.links:
            key = (self.node_of.get(link.lower, -1) if link.lower != GROUND else -1,
                   self.node_of[link.upper] if link.upper != GROUND else -1,
                   link.point, link.point_on(2))
            groups.setdefault(key, _Group(key)).links.append(link)
        self.n_connectors = 0
        for group in groups.values():
            names = {l.name for l in group.links}
            for l in group.links:
                if l.depends_on and l.depends_on not in names:
                    raise ModelError(
                        f"Exudyn translation: link {l.name!r} takes its force from link "
                        f"{l.depends_on!r}, which joins other objects or points; put both "
                        "links on the same two objects at the same point")
            if group.needs_rotation:
                self._add_rigid_group(group)
            else:
                translational = [l for l in group.links if not l.is_angular]
                if translational:
                    self._add_cartesian_group(group, translational)
                for l in group.links:
                    if l.is_angular:
                        self._add_angular_link(l)

    def _prepare(self, links: list[Link]) -> list[_Prepared]:
        """Per-link data for the group's user function: independent laws first."""
        ordered = [l for l in links if not l.depends_on] + [l for l in links if l.depends_on]
        out = []
        for l in ordered:
            side = 0.0
            if l.is_creep:
                side = 1.0 if l.arm(2, self.model.body(l.upper))[1] > 0 else -1.0
            out.append(_Prepared(l, l.law.params(), AXIS.get(l.direction, 0), side,
                                 self._excited.get(l.name)))
        return out

    def _group_forces(self, prepared: list[_Prepared], d: list, v: list, rot: list | None,
                      ops: Any) -> tuple[list, list]:
        """Forces and moments (global axes) of a group, from Δ and Δ' along the axes."""
        def var(name: str) -> Any:
            return ops.wrap(self.switches.get(name))

        force: list[Any] = [0.0, 0.0, 0.0]
        moment: list[Any] = [0.0, 0.0, 0.0]
        done: dict[str, Any] = {}
        for pr in prepared:
            l, law, p, ax = pr.link, pr.link.law, pr.params, pr.axis
            u, ud = ((var(f"u{pr.input}"), var(f"ud{pr.input}"))
                     if pr.input is not None else (0.0, 0.0))
            if l.is_creep:
                load = ops.maximum(done[law.load_link], 0.0)
                eps_x, eps_y = creepages(p, pr.side, d[1] - u, v[0], v[1] - ud, rot[2],
                                         var("V"))
                sx, sy = CarterCreepLaw._evaluate(p, eps_x, eps_y, ops, load)
                force[0] = force[0] + sx * var("creep")
                force[1] = force[1] + sy * var("creep")
                continue
            if l.is_angular:
                delta, rate = rot[ax], v[3 + ax]
            else:
                delta, rate = d[ax] - u, v[ax] - ud
            if isinstance(law, DryFrictionLaw):
                if law.normal_link is not None:
                    normal = law.normal_share * ops.maximum(done[law.normal_link], 0.0)
                else:
                    normal = law.normal_force
                s = DryFrictionLaw._evaluate(p, delta, rate, ops, normal * var("friction"))
            else:
                s = type(law)._evaluate(p, delta, rate, ops)
            done[l.name] = s
            target = moment if l.is_angular else force
            target[ax] = target[ax] + s
        return force, moment

    def _register(self, item: int, func: Callable, name: str, links: list[Link]) -> None:
        if self.symbolic:
            sym = CreateSymbolicUserFunction(self.mbs, func, name, item)
            self._keep.append(sym)
            self.mbs.SetObjectParameter(item, name, sym)
        else:
            sym = func
            self._keep.append(func)
            self.mbs.SetObjectParameter(item, name, func)
        self.connectors.append((item, name, [l.name for l in links], sym))
        self.n_connectors += 1

    def _add_cartesian_group(self, group: _Group, links: list[Link]) -> None:
        first = links[0]
        m0, p0 = self._marker(first.lower, np.asarray(first.point_on(1)), position_only=True)
        m1, p1 = self._marker(first.upper, np.asarray(first.point_on(2)), position_only=True)
        offset = list(np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float))
        item = self.mbs.AddObject(ObjectConnectorCartesianSpringDamper(
            markerNumbers=[m0, m1], stiffness=[0.0] * 3, damping=[0.0] * 3, offset=offset))
        ops = SymbolicOps if self.symbolic else MathOps
        prepared = self._prepare(links)

        def uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            d = [ops.wrap(displacement[i]) for i in range(3)]
            v = [ops.wrap(velocity[i]) for i in range(3)]
            f, _ = self._group_forces(prepared, d, v, None, ops)
            return [ops.raw(c) for c in f]

        self._register(item, uf, "springForceUserFunction", links)

    def _add_angular_link(self, link: Link) -> None:
        mbs = self.mbs
        c = 3 + AXIS[link.direction]
        markers = []
        for name in (link.lower, link.upper):
            if name == GROUND:
                markers.append(self._ground_coord)
            else:
                markers.append(mbs.AddMarker(MarkerNodeCoordinate(
                    nodeNumber=self.node_of[name], coordinate=c)))
        item = mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
            markerNumbers=markers, stiffness=0.0, damping=0.0))
        ops = SymbolicOps if self.symbolic else MathOps
        law = link.law
        p = law.params()
        sw = self.switches

        def uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            delta, rate = ops.wrap(displacement), ops.wrap(velocity)
            if isinstance(law, DryFrictionLaw):
                return ops.raw(DryFrictionLaw._evaluate(
                    p, delta, rate, ops, law.normal_force * ops.wrap(sw.get("friction"))))
            return ops.raw(type(law)._evaluate(p, delta, rate, ops))

        self._register(item, uf, "springForceUserFunction", [link])

    def _add_rigid_group(self, group: _Group) -> None:
        first = group.links[0]
        m0, p0 = self._marker(first.lower, np.asarray(first.point_on(1)))
        m1, p1 = self._marker(first.upper, np.asarray(first.point_on(2)))
        nominal = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
        item = self.mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[m0, m1], stiffness=np.zeros((6, 6)), damping=np.zeros((6, 6))))
        ops = SymbolicOps if self.symbolic else MathOps
        links = group.links
        prepared = self._prepare(links)

        # Marker 0 on the ground or on a track node (rotations locked): its joint frame
        # stays parallel to the fixed axes and no rotation of inputs or outputs is
        # needed, which keeps the recorded expression (and its cost) several times smaller.
        fixed = first.lower == GROUND or self.body_of.get(first.lower) is None

        def uf(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity,
               stiffness, damping, rotJ0, rotJ1, offset):
            w = ops.wrap
            rot = [w(rotation[i]) for i in range(3)]
            if fixed:
                d = [w(displacement[i]) - float(nominal[i]) for i in range(3)]
                v = [w(velocity[i]) for i in range(3)] + [w(angularVelocity[i]) for i in range(3)]
                f, m = self._group_forces(prepared, d, v, rot, ops)
                return [ops.raw(c) for c in f + m]
            # joint frame (marker 0) → fixed axes: a = R·a_local
            r0 = rotJ0 if self.symbolic else np.asarray(rotJ0)
            R = [[w(r0[i, j]) for j in range(3)] for i in range(3)]
            dl = [w(displacement[i]) for i in range(3)]
            vl = [w(velocity[i]) for i in range(3)]
            wl = [w(angularVelocity[i]) for i in range(3)]
            d = [R[i][0] * dl[0] + R[i][1] * dl[1] + R[i][2] * dl[2] - float(nominal[i])
                 for i in range(3)]
            v = [R[i][0] * vl[0] + R[i][1] * vl[1] + R[i][2] * vl[2] for i in range(3)]
            om = [R[i][0] * wl[0] + R[i][1] * wl[1] + R[i][2] * wl[2] for i in range(3)]
            f, m = self._group_forces(prepared, d, v + om, rot, ops)
            # back to the joint frame: a_local = Rᵀ·a
            fl = [R[0][i] * f[0] + R[1][i] * f[1] + R[2][i] * f[2] for i in range(3)]
            ml = [R[0][i] * m[0] + R[1][i] * m[1] + R[2][i] * m[2] for i in range(3)]
            return [ops.raw(c) for c in fl + ml]

        self._register(item, uf, "springForceTorqueUserFunction", links)

    # ------------------------------------------------------------- output
    def _build_sensors(self) -> None:
        mbs = self.mbs
        self.sensors = {}
        for node in dict.fromkeys(self.node_of.values()):
            self.sensors[node] = _node_sensors(mbs, node)

    def set_speed(self, speed: float) -> None:
        """Change V (m/s) without rebuilding."""
        self.switches.set("V", float(speed))
        self.eq.speed = float(speed)
        self.eq.excitation.speed = float(speed)

    def set_initial(self, coordinates: np.ndarray) -> None:
        """Set the initial state to the given body coordinates (n_bodies, 6), at rest."""
        q = np.array(self.mbs.systemData.GetODE2Coordinates(
            configuration=exu.ConfigurationType.Initial))
        for i, b in enumerate(self.model.bodies):
            start = self.mbs.GetNodeODE2Index(self.node_of[b.name])
            for c in np.flatnonzero(b.free_mask):
                q[start + c] = coordinates[i, c]
        self.mbs.systemData.SetODE2Coordinates(q.tolist(),
                                               configuration=exu.ConfigurationType.Initial)
        zero = [0.0] * len(q)
        self.mbs.systemData.SetODE2Coordinates_t(zero, configuration=exu.ConfigurationType.Initial)

    def coordinates(self) -> np.ndarray:
        """Current coordinates (n_bodies, 6) of every railmbs body."""
        out = np.zeros((len(self.model.bodies), 6))
        for i, b in enumerate(self.model.bodies):
            q = np.asarray(self.mbs.GetNodeOutput(self.node_of[b.name],
                                                  exu.OutputVariableType.Coordinates))
            out[i][b.free_mask] = q[b.free_mask]
        return out


def _settings(dt: float, duration: float, output_interval: float) -> exu.SimulationSettings:
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = duration
    s.timeIntegration.numberOfSteps = int(round(duration / dt))
    s.timeIntegration.verboseMode = 0
    s.staticSolver.verboseMode = 0
    s.show.computationTime = False
    s.solution.file.write = False
    s.solution.sensors.writePeriod = output_interval
    for newton in (s.timeIntegration.newton, s.staticSolver.newton):
        newton.absoluteTolerance = 1e-4       # N: the default 1e-10 can stall at vehicle stiffness
        newton.useModifiedNewton = True
        newton.maxIterations = 25
    # Relative Newton tolerance of a time step (see NEWTON_TOLERANCE); statics keep 1e-8.
    s.timeIntegration.newton.relativeTolerance = NEWTON_TOLERANCE
    s.staticSolver.newton.relativeTolerance = 1e-8
    s.timeIntegration.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
    s.timeIntegration.explicit.eliminateConstraints = True
    # sparse LU: as fast as dense for one car, and it keeps a train from growing as n³
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s


def _solver(name: str) -> Any:
    key = "generalized-alpha" if name == "default" else name
    if key not in SOLVERS:
        raise ModelError(f"unknown Exudyn solver {name!r}; expected one of "
                         f"{', '.join(SOLVERS)}")
    return SOLVERS[key]


def _solve(what: str, call: Callable[[], Any]) -> None:
    try:
        call()
    except exu.ExudynError as exc:
        raise SimulationError(f"Exudyn {what} failed: {str(exc).strip().splitlines()[0]}") from None


def static_solution(xm: ExudynModel, dt: float = 1e-4) -> np.ndarray:
    """Exudyn's static equilibrium (friction and creep off, as the equations' statics);
    sets it as the initial state.

    Exudyn's Newton starts from the equilibrium of the hand-derived equations
    (the two differ only by the exact kinematics), which keeps it clear of the
    kinks of no-tension contacts at the nominal geometry.

    Returns
    -------
    ndarray (n_bodies, 6)
        Coordinates of every body at equilibrium.
    """
    s = _settings(dt, dt, dt)
    sw = xm.switches
    sw.set("friction", 0.0)
    sw.set("creep", 0.0)
    u, ud = xm.excitation(0.0)
    sw.set_inputs(u, ud)
    guess = static_equilibrium(xm.eq)
    full = np.zeros((xm.eq.n_bodies, 6))
    full[xm.eq.free_mask] = guess.q
    xm.set_initial(full)
    # Directions nothing holds in statics (found by the equations' statics) are
    # held at the same place as there, by stiffer holders that stay put; all
    # other holders are re-centred on the last solution after each pass, which
    # removes their pull (each pass divides it by k/k_hold, >= 1e4 for vehicle links).
    held = set()
    for name in guess.indeterminate:
        body, coord = name.rsplit(".", 1)
        held.add((xm.node_of[body], COORDINATES.index(coord)))
    initial = xm.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)
    for h, index, nc, k in zip(xm._holders, xm._holder_index, xm._holder_coordinate,
                               xm._holder_stiffness):
        xm.mbs.SetObjectParameter(h, "activeConnector", True)
        xm.mbs.SetObjectParameter(h, "offset", float(initial[index]))
        xm.mbs.SetObjectParameter(h, "stiffness", k * (HOLD_STIFFER if nc in held else 1.0))
    for _ in range(HOLD_PASSES):
        _solve("static solver", lambda: xm.mbs.SolveStatic(s, updateInitialValues=True))
        q = xm.mbs.systemData.GetODE2Coordinates()
        for h, index, nc in zip(xm._holders, xm._holder_index, xm._holder_coordinate):
            if nc not in held:
                xm.mbs.SetObjectParameter(h, "offset", float(q[index]))
    for h in xm._holders:
        xm.mbs.SetObjectParameter(h, "activeConnector", False)
    sw.set("friction", 1.0)
    sw.set("creep", 1.0)
    return xm.coordinates()


def _set_inputs_per_step(xm: ExudynModel, dt: float, explicit: bool) -> None:
    # Exudyn calls the pre-step function with the time the step goes to (found by
    # the amplitude study of validation/crossvalidate.py: sampling at t + dt left a
    # difference proportional to the amplitude; at t it shrinks quadratically).
    # RK44 takes the middle of the step.
    # Sampled in blocks of steps (_InputTable), at k·dt + shift; the step times
    # Exudyn passes differ from k·dt by rounding only (~1e-16 s).
    table = _InputTable(xm.excitation, dt, -0.5 * dt if explicit else 0.0)
    row, set_row = table.row, xm.switches.set_input_row

    def pre_step(mbs, t):
        set_row(row(t))
        return True

    if xm.excitation.size:
        xm.mbs.SetPreStepUserFunction(pre_step)
        xm._keep.append(pre_step)


def simulate(model: Model, settings: Any, track: Track,
             progress: Callable[[float], None] | None = None) -> Results:
    """Run ``exudyn`` or ``equations-exudyn`` (see :data:`railmbs.simulation.ENGINES`)."""
    from railmbs.simulation import metadata
    _check_times(settings.duration, settings.dt, settings.output_interval)
    solver = _solver(settings.solver)
    if settings.engine == "equations-exudyn":
        return _simulate_equations(model, settings, track, solver, metadata)
    xm = ExudynModel(model, settings.speed, track, settings.symbolic)
    xm.eq.excitation.check(settings.duration)   # a run that would leave the track is refused
    for h in xm._holders:
        xm.mbs.SetObjectParameter(h, "activeConnector", False)
    extra = {"exudyn": {"connectors": xm.n_connectors, "symbolic": settings.symbolic,
                        "spectral_radius": SPECTRAL_RADIUS,
                        "newton_relative_tolerance": NEWTON_TOLERANCE}}
    if settings.start == "static":
        static_solution(xm, settings.dt)
    else:
        xm.mbs.Assemble()
    s = _settings(settings.dt, settings.duration, settings.output_interval)
    explicit = solver == exu.DynamicSolverType.RK44
    _set_inputs_per_step(xm, settings.dt, explicit)
    u, ud = xm.excitation(0.0)
    xm.switches.set_inputs(u, ud)
    _solve("dynamic solver", lambda: xm.mbs.SolveDynamic(s, solverType=solver))
    return _collect(xm, settings, metadata(model, xm.track, settings, **extra))


def _node_sensors(mbs: Any, node: int) -> list[int]:
    """Sensors storing a node's coordinates, their rates and accelerations."""
    return [mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                     outputVariableType=kind))
            for kind in (exu.OutputVariableType.Coordinates,
                         exu.OutputVariableType.Coordinates_t,
                         exu.OutputVariableType.Coordinates_tt)]


def _stored(mbs: Any, sensors: list[int], settings: Any,
            name: str) -> tuple[np.ndarray, list[np.ndarray]]:
    """Output times and the stored (coordinates, rates, accelerations) of one node."""
    data = [np.asarray(mbs.GetSensorStoredData(k)) for k in sensors]
    expected = int(round(settings.duration / settings.output_interval)) + 1
    times = data[0][:, 0]
    if times.size < expected:
        raise SimulationError(f"Exudyn run of {name!r} stopped at t = {times[-1]:.6g} s "
                              f"of {settings.duration} s")
    return times[:expected], [d[:expected, 1:] for d in data]


def _collect(xm: ExudynModel, settings: Any, meta: dict) -> Results:
    stored = {node: _stored(xm.mbs, sensors, settings, xm.model.name)
              for node, sensors in xm.sensors.items()}
    times = next(iter(stored.values()))[0]
    nb = len(xm.model.bodies)
    arrays = [np.zeros((times.size, nb, 6)) for _ in range(3)]
    for i, b in enumerate(xm.model.bodies):
        values = stored[xm.node_of[b.name]][1]
        for k in range(3):
            arrays[k][:, i, :][:, b.free_mask] = values[k][:, b.free_mask]
    _check_finite(xm.model.name, times, arrays[0], arrays[1])
    return _results(xm.eq, times, arrays[0], arrays[1], arrays[2], meta)


def _check_finite(name: str, times: np.ndarray, q: np.ndarray, qd: np.ndarray) -> None:
    bad = ~np.all(np.isfinite(q), axis=(1, 2)) | ~np.all(np.isfinite(qd), axis=(1, 2))
    if np.any(bad):
        t = times[int(np.argmax(bad))]
        raise SimulationError(f"Exudyn run of {name!r} went unstable at t = {t:.6g} s "
                              "(NaN); reduce the step size")
    big = np.max(np.abs(q), axis=(1, 2)) > DIVERGENCE_LIMIT
    if np.any(big):
        t = times[int(np.argmax(big))]
        raise SimulationError(f"Exudyn run of {name!r} diverged at t = {t:.6g} s (a "
                              f"coordinate beyond {DIVERGENCE_LIMIT} m or rad)")


def _results(eq: Equations, times: np.ndarray, q: np.ndarray, qd: np.ndarray,
             qdd: np.ndarray, meta: dict) -> Results:
    mask = eq.free_mask
    # the same channels as Equations.link_state, by the compiled equations (0.05 s
    # instead of 0.5 s for 10 001 outputs of the loaded gondola)
    _, deform, _, force = compiled(eq).outputs(times, q[:, mask], qd[:, mask])
    return Results(times, list(eq.body_names), q, qd, qdd, list(eq.channels), deform, force,
                   meta)


def _simulate_equations(model: Model, settings: Any, track: Track, solver: Any,
                        metadata: Callable) -> Results:
    """The hand-derived equations integrated by Exudyn (one ObjectGenericODE2)."""
    eq = Equations(model, settings.speed, track)
    eq.excitation.check(settings.duration)
    n = eq.n_dof
    q0 = np.zeros(n)
    extra: dict = {"exudyn": {"object": "ObjectGenericODE2 with the equations as forces "
                              "(railmbs.compiled, called from a Python user function)"}}
    if settings.start == "static":
        st = static_equilibrium(eq)
        q0 = st.q
        extra["statics"] = {"iterations": st.iterations, "residual_N": st.residual,
                            "solver": "railmbs (equations)"}
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(NodeGenericODE2(numberOfODE2Coordinates=n, referenceCoordinates=[0.0] * n,
                                       initialCoordinates=q0.tolist(),
                                       initialCoordinates_t=[0.0] * n))

    ce = compiled(eq)

    def forces(mbs, t, itemNumber, q, q_t):
        return ce.generalized_forces(t, np.asarray(q), np.asarray(q_t))

    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.diag(eq.mass),
                                    forceUserFunction=forces))
    sensors = _node_sensors(mbs, node)
    mbs.Assemble()
    s = _settings(settings.dt, settings.duration, settings.output_interval)
    _solve("dynamic solver", lambda: mbs.SolveDynamic(s, solverType=solver))
    times, values = _stored(mbs, sensors, settings, model.name)
    arrays = []
    for k in range(3):
        a = np.zeros((times.size, eq.n_bodies, 6))
        a[:, eq.free_mask] = values[k]
        arrays.append(a)
    _check_finite(model.name, times, arrays[0], arrays[1])
    return _results(eq, times, *arrays, metadata(model, eq.track, settings, **extra))
