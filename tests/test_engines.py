"""The engine interface: engines looked up by name, a user engine registered, settings
checked before a run, and each engine's own linearisation."""

from __future__ import annotations

import numpy as np
import pytest

import railmbs as rm
from railmbs.engines.base import MAX_SPEED, Engine, get_engine, register_engine

K_Z, C_Z, MASS = 4.0e6, 2.0e4, 500.0


def box() -> rm.Model:
    """A box on four vertical corner springs, a lateral and a yaw spring (linear)."""
    m = rm.Model("box on springs")
    m.add_body(rm.Body("box", "generic", MASS, (50.0, 60.0, 70.0), (0.0, 0.0, -1.0)))
    for i, (x, y) in enumerate(((1.0, 0.6), (1.0, -0.6), (-1.0, 0.6), (-1.0, -0.6))):
        m.add_link(rm.Link(f"spring_{i}", "ground", "box", "z", rm.LinearLaw(K_Z, C_Z),
                           (x, y, -0.5)))
    m.add_link(rm.Link("lateral", "ground", "box", "y", rm.LinearLaw(2.0e6, 1.0e4),
                       (0.0, 0.0, -0.5)))
    m.add_link(rm.Link("longitudinal", "ground", "box", "x", rm.LinearLaw(3.0e6, 1.0e4),
                       (0.0, 0.0, -1.0)))
    m.add_link(rm.Link("yaw", "ground", "box", "yaw", rm.LinearLaw(1.0e6, 2.0e3),
                       (0.0, 0.0, -1.0)))
    return m


class TestRegistry:
    @pytest.mark.parametrize("name", ["equations", "exudyn", "equations-exudyn"])
    def test_valid_builtin_engines_by_name(self, name):
        engine = get_engine(name)
        assert isinstance(engine, Engine) and engine.name == name

    def test_invalid_unknown_engine_lists_the_names(self):
        with pytest.raises(rm.ModelError, match="unknown engine 'warp'; expected one of "
                                                "equations, exudyn, equations-exudyn"):
            get_engine("warp")

    def test_valid_user_engine_runs_through_simulate(self, monkeypatch):
        calls = []

        class Recording(Engine):
            name = "recording"
            solvers = ("only",)

            def _run(self, model, track, settings, progress):
                calls.append((model.name, settings.solver))
                return "results"

        monkeypatch.setitem(rm.ENGINES, "recording", Recording)
        register_engine("recording", Recording)
        settings = rm.RunSettings(duration=0.1, dt=1e-3, output_interval=1e-2,
                                  engine="recording", solver="only")
        assert rm.simulate(box(), settings) == "results"
        assert calls == [("box on springs", "only")]

    def test_invalid_register_not_an_engine(self):
        with pytest.raises(TypeError, match="subclass of railmbs.engines.base.Engine"):
            register_engine("bad", dict)

    @pytest.mark.parametrize("field, value, match", [
        ("speed", MAX_SPEED + 1.0, "speed must be between 0 and 150 m/s"),
        ("speed", -1.0, "speed must be between 0 and 150 m/s"),
        ("solver", "euler", "unknown solver 'euler' for the engine 'equations'"),
        ("start", "moving", "unknown start 'moving'"),
        ("dt", 0.0, "dt must be a positive number"),
    ])
    def test_invalid_settings_refused_before_the_run(self, field, value, match):
        settings = rm.RunSettings(duration=0.1, dt=1e-3, output_interval=1e-2)
        setattr(settings, field, value)
        with pytest.raises(rm.ModelError, match=match):
            get_engine("equations").run(box(), None, settings)


class TestLinearize:
    """Each engine linearises its own formulation; on a linear model they agree."""

    def test_valid_equations_engine_matches_the_springs(self):
        M, K, D = get_engine("equations").linearize(box(), 0.0)
        eq = rm.Equations(box())
        i = eq.dof_names.index("box.z")
        assert M[i, i] == pytest.approx(MASS, rel=1e-12)
        assert K[i, i] == pytest.approx(4 * K_Z, rel=1e-6)
        assert D[i, i] == pytest.approx(4 * C_Z, rel=1e-6)

    def test_valid_exudyn_eigenvalues_equal_the_equations(self):
        model = box()
        eq = rm.Equations(model)
        q0 = rm.static_equilibrium(eq).q
        lam = {}
        for name in ("equations", "exudyn"):
            M, K, D = get_engine(name).linearize(model, 0.0, q0)
            lam[name] = np.sort_complex(np.linalg.eigvals(
                rm.engines.equations.state_matrix(np.diag(np.diag(M)), K, D)))
            assert np.allclose(M, np.diag(np.diag(M)), atol=1e-9 * np.abs(M).max()), name
        scale = np.abs(lam["equations"]).max()
        assert np.abs(lam["exudyn"] - lam["equations"]).max() < 1e-6 * scale

    def test_invalid_exudyn_state_of_wrong_size(self):
        with pytest.raises(rm.ModelError, match=r"q0 must have the shape \(6,\)"):
            get_engine("exudyn").linearize(box(), 0.0, np.zeros(5))


def test_versions_are_the_installed_distributions():
    """The run record's versions, read from the dist-info directories' names (without
    importlib.metadata), equal importlib.metadata's; a distribution with no dist-info beside
    it falls back to importlib.metadata (pyyaml: its package is 'yaml')."""
    from importlib import metadata

    from railmbs.engines.base import versions
    from railmbs.version import installed_version
    v = versions()
    for name in ("llvmlite", "exudyn"):
        assert v[name] == metadata.version(name), name
    assert v["numpy"] == metadata.version("numpy")
    assert installed_version("pyyaml") == metadata.version("pyyaml")
