"""The 1520 mm twisted-track case: the shipped track vehicles/tracks/twist_r150_1520.yaml,
its limits vehicles/norms/1520_twist.yaml, and a short low-speed run of the loaded gondola
(profile contact) into its R 150 m curve checked against the car's equilibrium.

The physical fact: at 10 km/h the car is in quasi-static equilibrium in the track frame, so
the lateral forces of its wheels on the rails (creep + flange from the contact links, +Y to
the right) add up to the net lateral pseudo-force of its masses (track masses excluded),
each body at its own station s_k = V·t + x_k: ΣY = Σ m_k·(g·sin φt(s_k) − V²·κ(s_k)·cos
φt(s_k)), φt = asin(h/S); on the steady curve (h = 60 mm, S = 1.6 m, κ = 1/150 1/m,
M = 93.5 t) that is +29.6 kN towards the inner (right) rail (cant excess 0.317 m/s²).
Their vertical forces add up to ΣQ = Σ m_k·(g·cos φt + V²·κ·sin φt). Neither depends on
how the bogies share the load, on the friction wedges or on the flange contacts. Checked
over t = 5 ... 15 s, as the car runs from the tangent through the entry transition into
the curve (ΣY rising from 3 to 29 kN): the mean of ΣY within 1 % of the curve's 29.6 kN
and its rms deviation within 5 % (what is left of the dynamics: the bogies' slow yaw and
the creep forces' settling), the mean of ΣQ within 0.02 %.
"""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from railmbs.analysis.curveindices import run_distance
from railmbs.analysis.layout import VehicleLayout
from railmbs.analysis.norms import load_norms
from railmbs.analysis.safety import wheel_forces
from railmbs.io.resultfiles import read_results
from railmbs.model.bodies import BodyKind
from railmbs.model.loader import load_vehicle
from railmbs.track.layout import MIN_RADII
from railmbs.track.loader import load_track

ROOT = Path(__file__).resolve().parents[1]
TRACK = ROOT / "vehicles/tracks/twist_r150_1520.yaml"
NORMS = ROOT / "vehicles/norms/1520_twist.yaml"
VEHICLE = ROOT / "vehicles/gondola_loaded_profiles.yaml"
G = 9.81
SPEED = 10.0 / 3.6          # m/s
RADIUS, CANT, BASE = 150.0, 0.060, 1.6
CURVE = (40.0, 70.0)        # m: the circular curve of the layout


class TestFiles:
    def test_valid_radius_twist_and_sources(self):
        lay = load_track(TRACK).layout
        assert [s.kind for s in lay.sections] == [
            "tangent", "transition", "curve", "transition", "tangent"]
        radius = 1 / lay.sections[2].curvature_start
        assert radius == RADIUS and radius >= MIN_RADII[1.520][0]
        assert lay.cant_rate(np.array([80.0]))[0] == pytest.approx(-0.003, rel=1e-12)
        assert lay.cant_rate(np.array([25.0]))[0] == pytest.approx(0.002, rel=1e-12)
        kappa = lay.curvature(np.array([CURVE[0] - 0.1, CURVE[0] + 0.1, CURVE[1] - 0.1,
                                        CURVE[1] + 0.1]))
        assert np.allclose(kappa[1:3], 1 / RADIUS, rtol=1e-12)
        assert kappa[0] < 1 / RADIUS and kappa[3] < 1 / RADIUS
        assert TRACK.read_text().count("[U") >= 4

    def test_valid_limits_are_unconfirmed_with_clauses(self):
        norms = load_norms(NORMS)
        assert set(norms.limits) == {"curve_k_ust", "curve_y_q", "curve_wheel_unloading"}
        assert not any(lim.confirmed for lim in norms.limits.values())
        assert all(lim.clause for lim in norms.limits.values())
        # the Y/Q limit is Nadal's for the K_уст's β and μ
        beta, mu = math.radians(60.0), 0.30
        nadal = (math.tan(beta) - mu) / (1 + mu * math.tan(beta))
        assert norms.limits["curve_y_q"].limit == pytest.approx(nadal, abs=5e-4)


@pytest.fixture(scope="module")
def curve_run(tmp_path_factory):
    """The loaded gondola (profile contact) at 10 km/h for 15 s (its leading wheelset
    enters the curve at 12.5 s), equations engine, implicit solver."""
    out = tmp_path_factory.mktemp("twist1520") / "run"
    env = {**os.environ, "EXUDYN_SUPPRESS_UI_WINDOW_OPEN": "1", "MPLBACKEND": "Agg"}
    subprocess.run([sys.executable, "-m", "railmbs.cli", "simulate", str(VEHICLE),
                    "--track", str(TRACK), "--speed-kmh", "10", "--duration", "15",
                    "--output-interval", "0.005", "--solver", "implicit", "--out", str(out)],
                   check=True, cwd=ROOT, env=env, capture_output=True, text=True)
    return read_results(out)


class TestCarEquilibrium:
    def test_valid_wheel_forces_balance_the_pseudo_forces(self, curve_run):
        model = load_vehicle(VEHICLE)
        layout = VehicleLayout.from_model(model)
        lay = load_track(TRACK).layout
        bodies = [b for b in model.bodies
                  if b.kind not in (BodyKind.TRACK_VERTICAL, BodyKind.TRACK_LATERAL)]
        mass = sum(b.mass for b in bodies)
        assert mass == pytest.approx(93.5e3, rel=1e-9)
        q, y = wheel_forces(curve_run, layout)
        t = np.asarray(curve_run.time)
        d = run_distance(curve_run)
        sel = (t >= 5.0) & (t <= 15.0)
        sum_y = np.zeros(np.count_nonzero(sel))
        sum_q = np.zeros_like(sum_y)
        for b in bodies:
            s = d[sel] + b.position[0]
            phi, kappa = lay.cant_angle(s), lay.curvature(s)
            sum_y += b.mass * (G * np.sin(phi) - SPEED**2 * kappa * np.cos(phi))
            sum_q += b.mass * (G * np.cos(phi) + SPEED**2 * kappa * np.sin(phi))
        phi_c = math.asin(CANT / BASE)
        curve_y = mass * (G * math.sin(phi_c) - SPEED**2 / RADIUS * math.cos(phi_c))
        assert curve_y == pytest.approx(29.6e3, rel=2e-3)    # the closed form itself
        assert sum_y[0] < 0.2 * curve_y and sum_y[-1] > 0.9 * curve_y   # the ramp is seen
        dy = y[sel].sum(axis=1) - sum_y
        assert abs(dy.mean()) < 0.01 * curve_y
        assert np.sqrt(np.mean(dy**2)) < 0.05 * curve_y
        assert q[sel].sum(axis=1).mean() == pytest.approx(sum_q.mean(), rel=2e-4)
