"""The profile rig on a constant cross level (issue 23): the law's static lateral position
of the wheelset against the exact rigid contact of the profiles with the right rail
lowered (validation/crosslevel_rig.py: the profile curves placed directly, not the
contact table nor the law's approach; the rig's potential minimised)."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "validation"))
import crosslevel_rig as xl  # noqa: E402


@pytest.fixture(scope="module")
def geometry():
    return xl.RigidWheelset(radius=xl.rig_parameters()["r_wheel"])


@pytest.mark.parametrize("h, shear_factor, tolerance", [
    # Hertz's approach (0.13 mm) against the rigid contact: measured 2.1e-3, 2.8e-3
    (5e-5, 1.0, 5e-3), (2.5e-4, 1.0, 5e-3),
    # steel a hundred times stiffer: measured 7e-4 (0.2 µm), 6e-5
    (5e-5, 100.0, 2e-3), (2.5e-4, 100.0, 5e-4)])
def test_valid_cross_level_shift_is_the_rigid_contacts(geometry, tmp_path, h, shear_factor,
                                                       tolerance):
    """The wheelset moves towards the lower rail (1.47 mm at h = 0.25 mm): the dead load
    moves in z only, so its loading springs resist the wheelset's roll (1.04e7 N·m/rad)
    and the wheelset goes where its rigid-contact roll takes back most of the cross
    level's h/2b; the law's equilibrium is the exact rigid one (elastic: within Hertz)."""
    path = xl.RIG
    if shear_factor != 1.0:
        path = xl.variant(xl.RIG.read_text(encoding="utf-8"), "G_steel: {value: 8.2e+10",
                          f"G_steel: {{value: {8.2e10 * shear_factor:.6g}", str(tmp_path),
                          "stiff.yaml")
    rigid = xl.rigid_equilibrium(geometry, h, xl.rig_parameters())
    law = xl.law_equilibrium(h, path)
    assert rigid["y"] > 5.0 * h            # towards the lower rail, several times h
    assert law["y"] == pytest.approx(rigid["y"], rel=tolerance)
