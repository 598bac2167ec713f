"""Profile contact links (railmbs.model.wheelrail) on a curved track, both engines.

The closed forms are those of tests/test_curving.py for the Carter link, with the
rolling radii of the contact table in place of the constant conicity. The rail under
the wheel on side σ (+1 right, Y = σ·b) moves backwards in the track frame of a curve
κ at V·(1 − σ·κ·b·cos φt); the wheel, spinning at the nominal V/r0 (the link's r0 is
that of the centred wheelset, railmbs.model.wheelrail.wheel_columns), slips at

    ξ_σ = −(r_σ(y) − r_c)/r0 − σ·κ·b·cos φt          (rates zero)

so the pure-rolling line (ξ = 0 on both wheels) is the lateral displacement y0 of the
wheelset where the table's rolling-radius difference is

    r_L(y0) − r_R(y0) = 2·r0·b·κ·cos φt

(on a right curve, κ > 0, the left wheel is the outer one). A wheelset free in y and
yaw without springs, at the balance speed (no lateral pseudo-force), runs there: its
yaw equilibrium needs equal longitudinal creep forces on both wheels, which is ξ = 0
on both up to the common creepage −(r_R + r_L − 2·r_c)/(2·r0) (second order in y0,
1.4e-6 here against κ·b = 4e-4) times the wheels' load difference (3 %): a shift of y0
below 1e-4 of itself; 1e-3 is the tolerance. The table is piecewise linear in y, as the
link's lookup, so y0 is found on it exactly. (The compiled code against numpy on a
transition: tests/test_curving.py, parametrized over both kinds of wheel link.)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import railmbs
from railmbs.analysis.curving import curve_track, quasi_static
from railmbs.engines.equations import Equations
from test_curving import rig as edited

VEHICLES = Path(__file__).resolve().parent.parent / "vehicles"
G = 9.81
R0, B = 0.475, 0.79


def rig(tmp_path: Path, **values: float) -> railmbs.Model:
    """The wheelset rig on profiles with some parameters changed (value: lines)."""
    return edited(tmp_path, "wheelset_rig_profiles.yaml", **values)


def pure_rolling_line(model: railmbs.Model, kappa: float, phi: float) -> float:
    """y0 (m) where r_L − r_R = 2·r0·b·κ·cos φt on the rig's contact table."""
    table = model.link("wheel_R").law.table
    y = np.asarray(table["y"])
    d = (np.asarray(table["r_left"]) - np.asarray(table["r_right"])
         - 2.0 * R0 * B * kappa * math.cos(phi))
    (k,) = np.flatnonzero(np.diff(np.sign(d)))
    return float(y[k] - d[k] * (y[k + 1] - y[k]) / (d[k + 1] - d[k]))


@pytest.mark.parametrize("engine", ["equations", "exudyn"])
@pytest.mark.parametrize("direction", ["right", "left"])
def test_valid_profile_wheelset_on_the_pure_rolling_line(tmp_path, direction, engine):
    # no lateral spring, a yaw spring of 1e5 N·m/rad (0.7 N·m at the 7 µrad the spin's
    # lateral force turns the wheelset by), creep unsaturated (μ = 1e6)
    model = rig(tmp_path, k_lateral=0.0, f_rail=1e6)
    R, h, S = 2000.0, 0.1, 1.6
    phi = math.asin(h / S)
    v_balance = math.sqrt(G * R * math.tan(phi))
    state = quasi_static(model, v_balance, curve_track(R, h, S, direction), engine=engine)
    sign = 1.0 if direction == "right" else -1.0
    y0 = pure_rolling_line(model, sign / R, phi)
    assert -sign * y0 == pytest.approx(1.586e-3, abs=1e-6)      # 1.586 mm outwards
    (ws,) = state.wheelsets
    assert ws.y == pytest.approx(y0, rel=1e-3)


def test_valid_profile_creepages_and_yaw_rate_of_a_centred_wheelset_in_a_curve():
    """The centred wheelset (q = 0, at rest in the frame) in a right curve: ξ_σ = −σ·κ·b·cos φt
    (its centred radii are r_c) and the yaw channel's rate, the wheel's turning against
    the rail that its spin creepage sees, is the frame's V·κ·cos φt."""
    model = railmbs.load(VEHICLES / "wheelset_rig_profiles.yaml")
    R, h, S, V = 300.0, 0.12, 1.6, 15.0
    phi = math.asin(h / S)
    eq = Equations(model, V, curve_track(R, h, S))
    q = np.zeros(eq.n_dof)
    delta, rate, _, _ = eq.link_state(0.0, q, q)
    for name, sigma in (("wheel_R", 1.0), ("wheel_L", -1.0)):
        x, _, _, _, yaw = eq._ch_of[name]
        # abs 1e-9: the computed table's wheels differ by 1.5e-10 m in radius when centred
        assert delta[x] == pytest.approx(-sigma * B * math.cos(phi) / R, abs=1e-9)
        assert rate[yaw] == pytest.approx(V * math.cos(phi) / R, rel=1e-12)


def test_valid_centred_profile_wheelset_rolls_without_slip_on_straight_track():
    """The centred wheelset's wheels roll on r_c (0.516 mm above the 1520 new profile's
    taping-line radius r0): no longitudinal creepage at q = 0 (−1.09e-3 before)."""
    model = railmbs.load(VEHICLES / "wheelset_rig_profiles.yaml")
    eq = Equations(model, 20.0)
    q = np.zeros(eq.n_dof)
    delta, _, _, _ = eq.link_state(0.0, q, q)
    for name in ("wheel_R", "wheel_L"):
        assert abs(delta[eq._ch_of[name][0]]) < 1e-9


@pytest.mark.parametrize("engine", ["equations", "exudyn"])
def test_valid_profile_wheel_forces_balance_the_pseudo_forces(tmp_path, engine):
    """Above the balance speed, with no lateral spring: the wheels' Y sum to the lateral
    pseudo-force on the wheelset, m_w·(g·sin φt − V²κ·cos φt) (the dead load is free in
    z only: its lateral share goes to the ground), and their Q to the normal one on
    wheelset and dead load, (m_w + m_d)·(g·cos φt + V²κ·sin φt)."""
    model = rig(tmp_path, k_lateral=0.0, f_rail=1e6)
    R, h, S = 2000.0, 0.1, 1.6
    phi = math.asin(h / S)
    v = 1.3 * math.sqrt(G * R * math.tan(phi))
    state = quasi_static(model, v, curve_track(R, h, S), engine=engine)
    m_w, m_d = model.body("wheelset").mass, model.body("dead_load").mass
    (ws,) = state.wheelsets
    # Exudyn's state (its exact rotations) read by the equations' formula (small
    # rotations): the wheelset rolls by θ = 2.5e-4 rad on the pure-rolling line, and the
    # second-order b·θ²/2 = 2.5e-8 m of the contact's height is 1.5·b·θ²/(2·δ_n) = 2.6e-4
    # of the Hertz force (δ_n = 1.4e-4 m); Y within 1e-6 of the loads (solver tolerance)
    q_sum = (m_w + m_d) * (G * math.cos(phi) + v * v / R * math.sin(phi))
    assert sum(w.Y for w in ws.wheels) == pytest.approx(
        m_w * (G * math.sin(phi) - v * v / R * math.cos(phi)), abs=1e-6 * q_sum)
    assert sum(w.Q for w in ws.wheels) == pytest.approx(
        q_sum, rel=1e-6 if engine == "equations" else 4e-4)
    assert all(w.wear_number > 0.0 and w.Y == pytest.approx(w.creep_y + w.flange)
               for w in ws.wheels)


def test_valid_curving_command_reports_profile_wheels(tmp_path):
    """``railmbs curving`` on the profile rig (R 650 m shipped track): one row per wheel
    (it skipped profile wheels before), their Q summing to the normal pseudo-force on the
    wheelset and the dead load, (m_w + m_d)·(g·cos φt + V²κ·sin φt)."""
    import json

    from railmbs.cli import main

    vehicle = VEHICLES / "wheelset_rig_profiles.yaml"
    track = VEHICLES / "tracks" / "curve_r650_1520.yaml"
    v = 18.0
    assert main(["curving", str(vehicle), "--track", str(track), "--speeds", str(v),
                 "--out", str(tmp_path / "c")]) == 0
    rows = json.loads((tmp_path / "c" / "curving.json").read_text())["studies"][0]["rows"]
    assert sorted(r["wheel"] for r in rows) == ["left", "right"]
    model = railmbs.load(vehicle)
    m = model.body("wheelset").mass + model.body("dead_load").mass
    phi = math.asin(0.070 / 1.6)
    assert sum(r["Q_kN"] for r in rows) * 1e3 == pytest.approx(
        m * (G * math.cos(phi) + v * v / 650.0 * math.sin(phi)), rel=1e-6)
    assert all(r["wear_number_N"] > 0.0 and math.isfinite(r["Y/Q"]) for r in rows)
