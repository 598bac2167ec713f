"""The shipped stick–slip gondolas (issue 24): the empty one's repeated parameters and
laws stay equal to their originals, and the statics of both hold the friction limits."""

import math
from pathlib import Path

import pytest
import yaml

import railmbs
from railmbs.engines.equations import Equations
from railmbs.engines.integrate import static_equilibrium
from railmbs.engines.statics import static_states

VEHICLES = Path(__file__).resolve().parents[1] / "vehicles"


def _block(name: str, key: str) -> dict:
    return yaml.safe_load((VEHICLES / name).read_text(encoding="utf-8"))[key]


@pytest.mark.parametrize("key, original", [("parameters", "gondola_empty.yaml"),
                                           ("laws", "gondola_loaded_stick.yaml")])
def test_valid_empty_stick_repeats_its_originals(key, original):
    # a variant's base has no base, so gondola_empty_stick.yaml repeats the empty car's
    # parameters and the stick laws: every entry (value, unit, source) as the original's
    assert _block("gondola_empty_stick.yaml", key) == _block(original, key)


# the empty car's spring-set force: (m_body/2 + m_bolster)·g/2 = 39.5 kN per set
EMPTY_SPRING_SET = (14390.0 / 2 + 865.0) * 9.81 / 2


@pytest.mark.parametrize("vehicle, phi, spring_set", [
    ("gondola_loaded_stick.yaml", 0.10, None),              # phi_wedge of gondola_loaded.yaml
    ("gondola_empty_stick.yaml", 0.13, EMPTY_SPRING_SET)])  # and of gondola_empty.yaml
def test_valid_stick_statics_within_limits(vehicle, phi, spring_set):
    # wedges as friction circles, bowls as stick-slip elements; in statics (loaded from
    # the unloaded state) each wedge's resultant is within phi·(spring set force) (a stuck
    # wedge 10x stiffer than the springs would carry most of the load: it slips to the
    # limit), the bowls stuck with no yaw moment (z = 0)
    m = railmbs.load(VEHICLES / vehicle)
    assert m.link("b1_wedge_y_L").law.kind == "friction_circle"
    assert m.link("b2_bowl_yaw_R").law.kind == "stick_slip"
    eq = Equations(m, 20.0)
    st = static_equilibrium(eq)
    z = static_states(eq, st.q)
    _, _, force, _ = eq.link_state(0.0, st.q, 0.0 * st.q, z=z)
    s = dict(zip(eq.channels, force))
    zs = dict(zip(eq.state_names, z))
    for b in ("b1", "b2"):
        for side in ("R", "L"):
            if spring_set is not None:
                spring = s[f"{b}_spring_z_{side}"] + s[f"{b}_wedge_z_{side}"]
                assert spring == pytest.approx(spring_set, rel=2e-2)
            limit = m.link(f"{b}_wedge_z_{side}").law.limit(s[f"{b}_spring_z_{side}"])
            assert limit == pytest.approx(phi * s[f"{b}_spring_z_{side}"], rel=1e-12)
            resultant = math.hypot(s[f"{b}_wedge_z_{side}"], s[f"{b}_wedge_y_{side}"])
            assert resultant <= limit * (1.0 + 1e-9)
            assert zs[f"{b}_bowl_yaw_{side}.slip"] == pytest.approx(0.0, abs=1e-12)
