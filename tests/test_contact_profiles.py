"""Profiles: the readers, the refusal of bad files, S1002 from its analytic definition."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from railmbs.contact.profiles import read_profile, read_text
from railmbs.contact.s1002 import FLANGE_SLOPE, s1002, s1002_mm
from railmbs.errors import InputFileError

REF = Path(__file__).parent / "reference" / "contact"
SHIPPED = Path(__file__).parent.parent / "vehicles" / "profiles"


class TestS1002:
    def test_matches_the_benchmark_table(self):
        """EN 13715's analytic S1002 against the Manchester benchmark's published table
        (eve70a/CONTACT examples/MBench_S1002_v3.prw): within 0.01 mm everywhere."""
        table = read_profile(REF / "MBench_S1002_v3.prw")
        s = table.y * 1e3
        inside = (s >= -70) & (s <= 60)
        err = np.abs(s1002_mm(s[inside]) - table.z[inside] * 1e3)
        assert inside.sum() > 390
        assert err.max() < 0.01, err.max()

    def test_flange_angle_is_70_degrees(self):
        """Section E's slope, and the steepest slope of the sampled profile."""
        assert math.degrees(math.atan(FLANGE_SLOPE)) == pytest.approx(70.0, abs=0.01)
        p = s1002(0.01)
        flank = p.y > -0.055                      # from the flange tip to the field side
        slope = np.abs(np.diff(p.z[flank]) / np.diff(p.y[flank]))
        assert math.degrees(math.atan(slope.max())) == pytest.approx(70.0, abs=0.01)

    def test_flange_height_is_28_mm(self):
        p = s1002(0.01)
        assert (p.z.max() - np.interp(0.0, p.y, p.z)) * 1e3 == pytest.approx(28.0, abs=1e-6)
        assert p.y[np.argmax(p.z)] * 1e3 == pytest.approx(-55.0, abs=0.01)

    def test_shipped_file_is_the_analytic_profile(self):
        p = read_profile(SHIPPED / "S1002.csv")
        # within the definition's own mismatch at its breakpoints (1.2e-4 mm)
        assert np.max(np.abs(p.z * 1e3 - s1002_mm(p.y * 1e3))) < 2e-4
        assert p.flange_back == pytest.approx(-0.070)


def test_reference_points_can_be_set():
    """Moving the taping line 5 mm to the field side re-references s and f; the flange
    back moves with it unless given."""
    p = read_profile(SHIPPED / "S1002.csv")
    q = p.with_reference(taping_line_shift=0.005)
    assert q.flange_back == pytest.approx(-0.075)
    assert np.interp(0.0, q.y, q.z) == pytest.approx(0.0, abs=1e-12)
    assert np.interp(-0.005, q.y, q.z) == pytest.approx(-np.interp(0.005, p.y, p.z), abs=1e-9)
    assert p.with_reference(flange_back=-0.071).flange_back == pytest.approx(-0.071)


class TestReaders:
    def test_simpack_rail(self):
        p = read_profile(REF / "MBench_UIC60_v3.prr")
        assert p.kind == "rail"
        assert p.z.max() == pytest.approx(0.0, abs=1e-6)          # top at 0, z up
        assert p.inclination == pytest.approx(math.atan(1 / 40))   # "already canted"

    def test_miniprof_rail_is_the_simpack_rail(self):
        """The benchmark ships its UIC60 in both formats: the readers' conventions agree."""
        a = read_profile(REF / "MBench_UIC60_v3.prr")
        b = read_profile(REF / "MBench_UIC60_v3.ban")
        za = np.interp(b.y, *zip(*sorted(zip(a.y, a.z))))
        inside = (b.y > a.y.min() + 1e-3) & (b.y < a.y.max() - 1e-3)
        assert inside.sum() > 300
        assert np.max(np.abs(za[inside] - b.z[inside])) < 2e-6

    def test_miniprof_wheel(self):
        p = read_profile(REF / "avg_wheel.whl")
        assert p.kind == "wheel" and p.flange_back == pytest.approx(-0.070)
        assert np.interp(0.0, *zip(*sorted(zip(p.y, p.z)))) == pytest.approx(0.0, abs=2e-5)

    @pytest.mark.parametrize("name", ["S1002", "UIC60_mbench", "wheel_1520_gost_new",
                                      "wheel_1520_worn_shape", "R65_head"])
    def test_shipped_profiles_read_and_say_their_source(self, name):
        p = read_profile(SHIPPED / f"{name}.csv")
        assert p.source
        assert p.confirmed == (name in ("S1002", "UIC60_mbench"))


def _write(tmp_path: Path, rows: list[str], kind: str = "rail") -> Path:
    f = tmp_path / "p.csv"
    f.write_text("\n".join([f"# kind: {kind}"] + rows) + "\n")
    return f


def _arc(n: int = 60, scale: float = 1.0) -> list[tuple[float, float]]:
    u = np.linspace(-30, 30, n)
    return [(a * scale, (math.sqrt(300.0 ** 2 - a * a) - 300.0 - 0.01 * a * a) * scale)
            for a in u]


BAD = {
    "too few points": (lambda: ["0,0", "1,0", "2,0"], "3 profile points; expected at least"),
    "NaN": (lambda: [f"{a},{b}" for a, b in _arc()[:30]] + ["nan,0"] +
            [f"{a},{b}" for a, b in _arc()[31:]], r"line 32: coordinate is not a finite"),
    "metres": (lambda: [f"{a},{b}" for a, b in _arc(scale=1e-3)], "metres read as mm"),
    "turns back": (lambda: [f"{a},{b}" for a, b in _arc()[:30]] +
                   [f"{_arc()[29][0] - 0.5},{_arc()[29][1] + 0.5}"] +
                   [f"{a},{b}" for a, b in _arc()[30:]],
                   r"line 32: the rail profile turns back on itself"),
    "self-intersection": (lambda: [f"{a},{b}" for a, b in _arc()] +
                          ["30,-40", "-10,-40", "0,5", "5,6"], "crosses itself"),
    "not numbers": (lambda: ["0,0", "1,x"], r"line 3: '1,x' is not 2 numbers"),
}


class TestBadFiles:
    @pytest.mark.parametrize("case", list(BAD))
    def test_refused_with_file_and_line(self, tmp_path, case):
        rows, match = BAD[case]
        f = _write(tmp_path, rows())
        with pytest.raises(InputFileError, match=match) as err:
            read_profile(f)
        assert str(f) in str(err.value)

    def test_text_without_kind(self, tmp_path):
        f = tmp_path / "p.txt"
        f.write_text("0 0\n1 1\n")
        with pytest.raises(InputFileError, match="no '# kind: wheel|rail' line"):
            read_text(f)

    def test_simpack_without_type(self, tmp_path):
        f = tmp_path / "p.prr"
        f.write_text("  spline.begin\n    point.begin\n 0 0\n 1 0\n    point.end\n")
        with pytest.raises(InputFileError, match="no 'type = 0|1' in the header"):
            read_profile(f)

    def test_wrong_kind(self):
        with pytest.raises(InputFileError, match="a rail profile where a wheel profile"):
            read_profile(REF / "MBench_UIC60_v3.prr", "wheel")

    def test_missing_file(self, tmp_path):
        with pytest.raises(InputFileError, match="no such profile file"):
            read_profile(tmp_path / "none.prw")


def _first_crossing_all_pairs(x: np.ndarray, z: np.ndarray) -> tuple[int, int] | None:
    """The first crossing pair of non-adjacent segments (i, then j ascending), every pair
    tested (the brute force the pruned check must agree with)."""
    segments = list(zip(x[:-1], z[:-1], x[1:], z[1:]))

    def orient(px, pz, qx, qz, rx, rz):
        return (qx - px) * (rz - pz) - (qz - pz) * (rx - px)

    for i, (ax, az, bx, bz) in enumerate(segments):
        for j in range(i + 2, len(segments)):
            cx, cz, ex, ez = segments[j]
            scale = math.hypot(bx - ax, bz - az) * math.hypot(ex - cx, ez - cz) * 1e-12
            if (orient(ax, az, bx, bz, cx, cz) * orient(ax, az, bx, bz, ex, ez) < -scale and
                    orient(cx, cz, ex, ez, ax, az) * orient(cx, cz, ex, ez, bx, bz) < -scale):
                return i, j
    return None


@pytest.mark.parametrize("seed", range(6))
def test_self_intersection_check_finds_the_first_crossing(seed):
    """The check tests only the segment pairs whose lateral extents overlap; on random
    polylines (walks, scatters and grid-rounded ones with shared and collinear points) it
    reports the same first crossing as testing every pair, and passes where there is none."""
    from railmbs.contact.profiles import Profile, _check_self_intersection
    rng = np.random.default_rng(seed)
    found = 0
    for case in range(150):
        n = int(rng.integers(3, 40))
        x = rng.normal(size=n).cumsum() if case % 3 else rng.normal(size=n)
        z = rng.normal(size=n) * (0.05 if case % 2 else 1.0)
        if case % 5 == 0:
            x, z = np.round(x, 1), np.round(z, 1)
        expected = _first_crossing_all_pairs(x, z)
        p = Profile("rail", x, z, path="p.csv", lines=np.arange(n) + 2)
        if expected is None:
            _check_self_intersection(p)
            continue
        i, j = expected
        with pytest.raises(InputFileError, match=(
                rf"p.csv, line {j + 3}: the rail profile crosses itself \(segment of points "
                rf"{i + 1}-{i + 2} and {j + 1}-{j + 2}\)")):
            _check_self_intersection(p)
        found += 1
    assert 20 < found < 150        # both verdicts occur
