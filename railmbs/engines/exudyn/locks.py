"""The locked coordinates of a translated body held at zero by Exudyn constraints to
ground (:meth:`railmbs.engines.exudyn.translate.ExudynModel._lock`), each with a
phantom mass :data:`LOCKED_MASS` for Exudyn's explicit solvers (see there)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

os.environ.setdefault("EXUDYN_SUPPRESS_UI_WINDOW_OPEN", "1")

from railmbs.engines.solver_output import captured  # noqa: E402

with captured("import exudyn"):      # its NOTE about EXUDYN_SUPPRESS_UI_WINDOW_OPEN
    import exudyn  # noqa: E402,F401
from exudyn.itemInterface import (  # noqa: E402
    MarkerNodeCoordinate,
    MarkerNodeCoordinates,
    ObjectConnectorCoordinate,
    ObjectConnectorCoordinateVector,
    ObjectGenericODE2,
)

LOCKED_MASS = 1.0e12
"""kg (kg·m² on a rotation): a phantom mass added on every locked coordinate, so that
Exudyn's explicit solvers (RK44) hold it within a step as the implicit ones do.

Why: Exudyn's explicit solver with ``eliminateConstraints`` computes every stage's
accelerations as M⁻¹·f over *all* coordinates, the locked ones included (their
constraint force is not in f), lets them move within the stages and sets them back to
zero only at the end of each step (CSolverExplicit.cpp, ``Newton``:
``EliminateCoordinateConstraints`` after the final RK update). A track node's locked x
has mass 1 kg (the node's ObjectGenericODE2 gives its free coordinates their masses,
the others 1) and carries the reaction of the longitudinal creep damper f11/V = 5.2e5
N·s/m (loaded gondola, 20 m/s): an eigenvalue of -5.2e5 1/s inside the stages, far beyond
RK44's limit at 1e-4 s (2.78/dt = 2.8e4 1/s), which the creep coupling
(-4.1e5 N·m·s on the wheelset's yaw row) feeds into the wheelset's yaw. Measured on
the loaded gondola at rest on perfect track from statics: RK44 at 1e-4 s gave wheelset
yaw accelerations of 0.2 rad/s² after 2 ms (its creep forces saturated at f·N by 0.5
ms), generalized-alpha 1e-12; stable only below 1e-5 s. Over ORE B176 low (20 m/s,
0.5 s from statics) RK44 against the equations' RK4 differed by a relative RMS of 184
(ws2.x); with this mass 0.056, as generalized-alpha (0.056). With the mass, M⁻¹
decouples the locked rows (the free coordinates' accelerations tend to those of the
constrained system, M_ff⁻¹·f_f, also where a body's rotational mass matrix couples a
locked rotation to a free one) and a stage moves a locked coordinate by at most
f·dt²/LOCKED_MASS (1e6 N: 1e-14 m at 1e-4 s). The implicit solvers and the static
solver hold the locked coordinates by the constraints exactly (their accelerations are
zero), so the mass only enters their reaction forces, and linearisation takes the free
coordinates only."""

GROUPED_LOCKS = False
"""Hold a node's locked coordinates by one ObjectConnectorCoordinateVector (rows
selecting them) instead of one ObjectConnectorCoordinate each: the same algebraic
equations, fewer constraint objects (loaded gondola: 18 instead of 42). A lever of issue
20, measured by validation/bench_exudyn_levers.py (report/bench_exudyn_levers.json; the
loaded gondola 2 s from statics at the default step, 4 runs alternated with the
baseline, load 7.4-9.0 on 2 shared cores): Exudyn's timers give the constraints'
residual (AERHS) 1.6 % of a step instead of 2.4 % and their reaction forces 5.7 %
instead of 7.3 %, at the same 3.13 Newton iterations a step; the run's CPU time, median
1.37 s against 1.38 s, shows no gain beyond the noise. The runs agree to 5e-11 (q),
2e-9 (q'), 5e-8 (q'') and 1.4e-9 (link forces) relative to each column's largest value:
the same equations, factorised in another order, leave Newton (relative tolerance 1e-4)
at a slightly different iterate. Off by default: no real gain."""


def lock_coordinates(mbs: Any, ground_node: int, ground_marker: int, node: int,
                     coordinates: list[int]) -> None:
    """Hold coordinates of a node at zero (their reference values), with a phantom mass
    :data:`LOCKED_MASS` on each (for the explicit solvers).

    Parameters
    ----------
    mbs : exudyn MainSystem
        The system.
    ground_node : int
        Exudyn's ground node (NodePointGround).
    ground_marker : int
        A coordinate marker on it (MarkerNodeCoordinate, coordinate 0).
    node : int
        The node.
    coordinates : list of int
        Indices (0-5: x, y, z, roll, pitch, yaw) of its locked coordinates.
    """
    if coordinates and LOCKED_MASS > 0.0:
        phantom = np.zeros(6)
        phantom[list(coordinates)] = LOCKED_MASS
        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.diag(phantom)))
    if GROUPED_LOCKS and coordinates:
        n = len(coordinates)
        select = np.zeros((n, 6))
        select[np.arange(n), coordinates] = 1.0
        mbs.AddObject(ObjectConnectorCoordinateVector(
            markerNumbers=[mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=ground_node)),
                           mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=node))],
            scalingMarker0=np.zeros((n, 0)), scalingMarker1=select, offset=np.zeros(n)))
        return
    for c in coordinates:
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=c))
        mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[ground_marker, m]))
