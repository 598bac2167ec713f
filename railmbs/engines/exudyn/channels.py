"""The ``exudyn`` engine's link channels: what its connectors apply, evaluated at the
recorded output steps through the connectors' own code path.

The connectors' user functions (:mod:`railmbs.engines.exudyn.translate`) and
:func:`link_channels` share :func:`_joint_kinematics` (a rigid-body connector's inputs
on the fixed axes), the per-link laws of ``ExudynModel._group_forces`` and
``ExudynModel._coordinate_force`` (:func:`_law_force`); the user functions run
them over exudyn.symbolic (or Python floats), :func:`link_channels` over numpy arrays
of all output steps at once (:class:`~railmbs.engines.exudyn.symbolic.ArrayOps`).
This module imports nothing of the translation (the model is passed in).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

import exudyn as exu

from railmbs.engines.exudyn.symbolic import ArrayOps
from railmbs.model.laws import DryFrictionLaw
from railmbs.model.links import Link


_OVT = exu.OutputVariableType
_CURRENT = exu.ConfigurationType.Current
OUTPUT_KINDS = {"cartesian": (_OVT.Displacement, _OVT.Velocity),
                "coordinate": (_OVT.Displacement, _OVT.Velocity),
                "rigid": (_OVT.DisplacementLocal, _OVT.Rotation, _OVT.VelocityLocal,
                          _OVT.AngularVelocityLocal)}
OUTPUT_KINDS["contact"] = OUTPUT_KINDS["rigid"]      # railmbs.engines.exudyn.contact
"""Exudyn's outputs of each kind of connector that are its user function's inputs
(recorded by sensors for the link channels, read for the internal states' rates)."""


@dataclass
class _Output:
    """A connector's link channels: how to evaluate them from its recorded inputs."""

    kind: str                    # "cartesian", "coordinate", "rigid" or "contact"
    item: int                    # Exudyn object number
    prepared: list = field(default_factory=list)   # translate._Prepared of its links
    link: Link | None = None     # the link of a coordinate connector
    curve: int | None = None     # its curve input, if any
    nominal: np.ndarray | None = None      # rigid: nominal p1 − p0, m
    rotation_node: int | None = None   # rigid, marker 0 on a body: that body's node,
    #                            whose rotation matrix turns the joint frame to the fixed axes
    sensors: list[int] = field(default_factory=list)
    evaluate: Any = None         # contact: (d, v, rot, ops, var) -> {link: (Δ, S)}


def _law_force(law: Any, p: dict, delta: Any, rate: Any, ops: Any,
               friction: Any) -> Any:
    """S of a link whose law needs no other link's force: its law at Δ, Δ' (dry friction
    with its constant normal force times the ``friction`` switch)."""
    if isinstance(law, DryFrictionLaw):
        return DryFrictionLaw._evaluate(p, delta, rate, ops, law.normal_force * friction)
    return type(law)._evaluate(p, delta, rate, ops)


def joint_rotation(mbs: Any, node: int) -> list[list[float]]:
    """The rotation matrix (a = R·a_local) of a body's node at the solver's current
    configuration (the stage or iterate it evaluates), as nested lists.

    A rigid-body connector whose marker 0 is on a body gets its inputs in that body's
    rotating frame and applies its outputs in it: its user function receives as
    ``rotJ0`` the constant ``rotationMarker0`` (identity), not the body's rotation
    (checked: a body rolled by 0.1 rad gives the displacement (0, sin 0.1, cos 0.1) of
    a point 1 m above it, and rotJ0 = I). Read literally, the forces of such a group
    (the loaded gondola's centre-bowl halves, 200 kN each) turn with the bolster's roll,
    a lateral force F·θ that the fixed axes of the equations do not have: a first-order
    difference between the engines (the rear bogie's lateral motion 2 % apart over ORE
    B176, falling only as the amplitude^1.0)."""
    a = mbs.GetNodeOutput(node, _OVT.RotationMatrix, configuration=_CURRENT).tolist()
    return [a[0:3], a[3:6], a[6:9]]


def _joint_kinematics(dl: list, rot: list, vl: list, wl: list, R: list | None,
                      nominal: np.ndarray) -> tuple[list, list, list]:
    """A rigid-body connector's inputs (joint frame of marker 0) on the fixed axes.

    Parameters
    ----------
    dl, vl, wl : list of 3, m, m/s, rad/s
        Displacement of marker 1 from marker 0, its velocity and the relative
        angular velocity, in the joint frame.
    rot : list of 3, rad
        Relative rotation (Exudyn's, passed on unchanged).
    R : 3×3 nested list or None
        Rotation of the joint frame (a = R·a_local); None: parallel to the fixed axes.
    nominal : ndarray (3,), m
        Nominal p1 − p0, taken off the displacement.

    Returns
    -------
    d, v, rot : lists
        Δ along x, y, z (m); velocities and angular velocities (6, m/s and rad/s);
        the relative rotation.
    """
    if R is None:
        return [dl[i] - float(nominal[i]) for i in range(3)], vl + wl, rot
    d = [R[i][0] * dl[0] + R[i][1] * dl[1] + R[i][2] * dl[2] - float(nominal[i])
         for i in range(3)]
    v = [R[i][0] * vl[0] + R[i][1] * vl[1] + R[i][2] * vl[2] for i in range(3)]
    om = [R[i][0] * wl[0] + R[i][1] * wl[1] + R[i][2] * wl[2] for i in range(3)]
    return d, v + om, rot



def link_channels(xm: Any, times: np.ndarray, read: Callable[[int], np.ndarray]
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The link channels as the connectors apply them, at recorded states.

    Each connector's inputs (its relative displacement, velocity and, for a
    rigid-body connector, rotation and angular velocity, from Exudyn's exact
    marker kinematics) are recorded by sensors; from them the connector's own
    code path (:func:`_joint_kinematics`, :meth:`ExudynModel._group_forces`,
    :meth:`ExudynModel._coordinate_force`) evaluates every law at once over all states with
    numpy, with the dynamic run's switches (friction and creep on) and the
    track inputs at ``times``.

    Parameters
    ----------
    xm : ExudynModel
        The translated model (:mod:`railmbs.engines.exudyn.translate`).
    times : ndarray (nt,), s
        Times of the states.
    read : callable
        ``read(sensor)`` → ndarray (nt, m) of a sensor of :attr:`link_sensors`
        at those states (without the time column).

    Returns
    -------
    deform, force : ndarray (nt, n_channels)
        Δ (m, rad; creepage for creep channels) and S (N, N·m) of every channel
        of ``eq.channels``.
    """
    eq = xm.eq
    times = np.asarray(times, dtype=float)
    deform = np.zeros((times.size, eq.n_channels))
    force = np.zeros_like(deform)
    u, ud = xm.excitation(times)

    def var(name: str) -> Any:
        if name == "V":
            return eq.speed
        if name in ("friction", "creep"):
            return 1.0
        return (ud if name.startswith("ud") else u)[:, int(name.lstrip("ud"))]

    def columns(a: np.ndarray) -> list[np.ndarray]:
        return [a[:, i] for i in range(a.shape[1])]

    states = None
    if xm.state_sensor is not None:
        states = xm._state_reader(columns(np.asarray(read(xm.state_sensor), dtype=float)
                                          .reshape(times.size, -1)))
    for out in xm._outputs:
        data = [np.asarray(read(k), dtype=float).reshape(times.size, -1)
                for k in out.sensors]
        record: dict = {}
        _output_forces(xm, out, [columns(a) for a in data], ArrayOps, var, record, states)
        for name, (delta, s) in record.items():
            link = eq.links[[l.name for l in eq.links].index(name)]
            if len(link.components) > 1:
                for k, comp in enumerate(link.components):
                    c = eq.channel_index(f"{name}.{comp}")
                    deform[:, c], force[:, c] = delta[k], s[k]
            else:
                c = eq.channel_index(name)
                deform[:, c], force[:, c] = delta, s
    return deform, force


def _output_forces(xm: Any, out: _Output, data: list[list], ops: Any,
                   var: Callable[[str], Any], record: dict | None,
                   states: Callable[[str], tuple] | None = None,
                   rates: dict | None = None) -> None:
    """A connector's links evaluated from its inputs ``data`` (one list of components
    per kind of :data:`OUTPUT_KINDS`: arrays over output steps, or floats) by the
    connectors' code path; ``record`` receives (Δ, S) by link, ``rates`` the internal
    states' rates (``states(link)`` their values)."""
    if out.kind == "coordinate":
        r = xm._coordinate_force(out.link, out.curve, data[0][0], data[1][0], ops, var,
                                 states, rates)
        if record is not None:
            record[out.link.name] = r
    elif out.kind == "contact":              # railmbs.engines.exudyn.contact
        d, v, rot = _joint_kinematics(data[0], data[1], data[2], data[3], None, out.nominal)
        forces = out.evaluate(d, v, rot, ops, var)
        if record is not None:
            record.update(forces)
    elif out.kind == "cartesian":
        xm._group_forces(out.prepared, data[0], data[1], None, ops, var, record, states, rates)
    else:
        # marker 0 on a body: its rotation matrix (row by row) follows the kinds' data
        R = None if out.rotation_node is None else [data[4][3 * i:3 * i + 3] for i in range(3)]
        d, v, rot = _joint_kinematics(data[0], data[1], data[2], data[3], R, out.nominal)
        xm._group_forces(out.prepared, d, v, rot, ops, var, record, states, rates)
