"""Profile readers, checks and the arc-built rail heads (core.contact.profile/readers/rail_heads).

Profile frame: y toward the field side, z up, SI (see core.contact.profile).
"""

import math

import numpy as np
import pytest

from core.contact import make_profile, rail_head, read_profile, read_profile_table, read_simpack_profile
from core.contact.builtin import WHEELS
from core.contact.profile import POINT_ACCURACY
from core.contact.rail_heads import arc_chain, head_points
from core.errors import InputError
from core.paths import RESOURCES_DIR

PROFILES = RESOURCES_DIR / "profiles"
LMA = PROFILES / "LMA_wheel_mm.txt"


def _lma_points():
    return np.loadtxt(LMA)


def test_lma_table_reads_in_si_with_flange_down():
    p = read_profile_table(LMA, "wheel")
    # README: flange tip +28.0 mm (radius increase) at y = -53.6 mm, y = 0 at the taping line
    assert p.z.min() == pytest.approx(-0.0280, abs=1e-4)
    assert p.y[np.argmin(p.z)] == pytest.approx(-0.0536, abs=1e-4)
    assert p.height(0.0) == pytest.approx(0.0, abs=1e-12)
    # measured tread slopes of the README: 1:40 near 10 mm, 1:15 near 45 mm
    assert np.interp(0.012, p.y, p.slope) == pytest.approx(1 / 40, rel=0.05)
    assert np.interp(0.045, p.y, p.slope) == pytest.approx(1 / 15, rel=0.05)


def test_units_orientation_order_and_transposition_do_not_matter(tmp_path):
    pts = _lma_points()
    ref = read_profile_table(LMA, "wheel")
    rng = np.random.default_rng(3)
    shuffled = pts[rng.permutation(len(pts))]
    metres = tmp_path / "m.csv"
    np.savetxt(metres, shuffled * 1e-3, delimiter=",", header="y,z", comments="")
    swapped = tmp_path / "zy.csv"
    np.savetxt(swapped, shuffled[:, ::-1], delimiter=";", header="z;y", comments="")
    rows = tmp_path / "rows.txt"
    np.savetxt(rows, pts.T)
    mirrored = tmp_path / "mirror.txt"
    np.savetxt(mirrored, pts * [-1.0, 1.0])
    for path in (metres, swapped, rows, mirrored):
        p = read_profile_table(path, "wheel")
        assert np.allclose(np.interp(ref.y, p.y, p.z), ref.z, atol=1e-9), path.name


def test_s1002_prw_is_mirrored_to_flange_at_negative_y():
    p = read_simpack_profile(WHEELS["S1002"])
    assert p.kind == "wheel"
    # EN 13715 S1002: flange height 28 mm, flange at y < 0 after mirror.y = 1
    assert p.z.min() == pytest.approx(-0.028, abs=2e-4)
    assert p.y[np.argmin(p.z)] < -0.04


def test_simpack_rail_and_kind_check():
    p = read_profile(PROFILES / "UIC60_rail_mbench_v3_canted.prr", "rail")
    assert p.kind == "rail" and p.z.max() == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(InputError, match="rail profile"):
        read_simpack_profile(PROFILES / "UIC60_rail_mbench_v3_canted.prr", "wheel")


def _prw(tmp_path, text):
    path = tmp_path / "bad.prw"
    path.write_text(text)
    return path


_GOOD_POINTS = "\n".join(f"{y:.4f} {0.001 * y * y:.6f}" for y in np.linspace(-60, 60, 41))


@pytest.mark.parametrize("text, message", [
    ("spline.begin\nspline.end\npoint.begin\n" + _GOOD_POINTS + "\npoint.end\n", "header"),
    ("header.begin\ntype = 1\nheader.end\n", "point"),
    ("header.begin\ntype = 7\nheader.end\npoint.begin\n" + _GOOD_POINTS + "\npoint.end\n", "type"),
    ("header.begin\ntype = 1\nheader.end\npoint.begin\n" + _GOOD_POINTS, "never closed"),
    ("header.begin\ntype = 1\nheader.end\npoint.begin\n1.0 abc\npoint.end\n", "line 5"),
    ("header.begin\ntype = 1\nheader.end\nspline.begin\nunits.len.f = 0\nspline.end\n"
     "point.begin\n" + _GOOD_POINTS + "\npoint.end\n", "units.len.f"),
    ("header.begin\ntype = 1\nheader.end\nspline.begin\nmirror.y = 2\nspline.end\n"
     "point.begin\n" + _GOOD_POINTS + "\npoint.end\n", "mirror.y"),
    ("header.begin\ntype = 1\nheader.end\npoint.begin\n1 2\n3 4\npoint.end\n", "at least 10"),
    ("header.begin\ntype = 1\nheader.end\nstray text\n", "line 4"),
    ("header.begin\ntype = 1\nheader.end\npoint.begin\n" + _GOOD_POINTS + "\n0.0 5.0\n"
     "point.end\n", "turns back"),
])
def test_bad_simpack_files_say_what_is_wrong(tmp_path, text, message):
    with pytest.raises(InputError, match=message):
        read_simpack_profile(_prw(tmp_path, text))


def _table(tmp_path, pts, name="bad.txt"):
    path = tmp_path / name
    np.savetxt(path, pts)
    return path


def test_bad_tables_say_what_is_wrong(tmp_path):
    pts = _lma_points()
    spike = pts[np.argsort(pts[:, 0])].copy()
    spike[250, 1] += 1.0
    with pytest.raises(InputError, match="spike"):
        read_profile_table(_table(tmp_path, spike), "wheel")
    gap = pts[(pts[:, 0] < 10) | (pts[:, 0] > 20)]
    with pytest.raises(InputError, match="apart"):
        read_profile_table(_table(tmp_path, gap), "wheel")
    hollow = pts.copy()
    hollow[:, 1] += 0.5 * np.exp(-((hollow[:, 0] - 15.0) / 3.0) ** 2)
    with pytest.raises(InputError, match="falls"):
        read_profile_table(_table(tmp_path, hollow), "wheel")
    with pytest.raises(InputError, match="taping line"):
        read_profile_table(_table(tmp_path, pts[pts[:, 0] > 1.0]), "wheel")
    with pytest.raises(InputError, match="two columns"):
        read_profile_table(_table(tmp_path, np.column_stack([pts, pts[:, 0]])), "wheel")
    ambiguous = pts * 0.005
    with pytest.raises(InputError, match="mm from m"):
        read_profile_table(_table(tmp_path, ambiguous), "wheel")
    with pytest.raises(InputError, match="same lateral position"):
        twice = np.vstack([pts, [[10.0, 5.0]], [[10.0, 6.0]]])
        read_profile_table(_table(tmp_path, twice), "wheel")
    (tmp_path / "text.txt").write_text("y z\n1 2\n3 x\n")
    with pytest.raises(InputError, match="line 3"):
        read_profile_table(tmp_path / "text.txt", "wheel")


def test_arc_centres_make_every_joint_tangent():
    # rail_arc_definitions.md: centres derived from tangency move by < 0.035 mm from the print
    printed = {"CHN60": [(0.0, -300.0), (7.30, -80.12), (22.42, -14.85)]}
    for name in ("CHN60", "60E1"):
        arcs = arc_chain(name)
        for (r1, y1, z1, _, e1), (r2, y2, z2, s2, _) in zip(arcs, arcs[1:]):
            assert e1 == s2
            za = z1 + math.sqrt(r1**2 - (e1 - y1) ** 2)
            zb = z2 + math.sqrt(r2**2 - (s2 - y2) ** 2)
            slope_a = -(e1 - y1) / math.sqrt(r1**2 - (e1 - y1) ** 2)
            slope_b = -(s2 - y2) / math.sqrt(r2**2 - (s2 - y2) ** 2)
            assert za == pytest.approx(zb, abs=1e-12)
            assert slope_a == pytest.approx(slope_b, abs=1e-12)
        if name in printed:
            for (_, cy, cz, _, _), (py, pz) in zip(arcs, printed[name]):
                assert math.hypot(cy * 1e3 - py, cz * 1e3 - pz) < 0.035


def test_heads_continuous_and_deep_enough_for_flange_contact():
    for name, half_width in (("CHN60", 0.03542), ("60E1", 0.036)):
        y, z = head_points(name)
        # continuous: no gap between consecutive points; slope continuous: the
        # turning angle per segment stays below segment length / R13
        seg = np.hypot(np.diff(y), np.diff(z))
        turn = np.abs(np.diff(np.arctan2(np.diff(z), np.diff(y))))
        assert seg.max() < 2e-4
        assert np.all(turn <= 1.01 * np.maximum(seg[1:], seg[:-1]) / 0.013 + 1e-9)
        p = rail_head(name)
        assert p.z.min() <= -0.01485 - 0.015                  # flank >= 15 mm below the R13 centre
        # at the R13 centre height the head's half width is the corner's vertical tangent
        assert np.interp(-0.01485, p.z[p.y > 0][::-1], p.y[p.y > 0][::-1]) == \
            pytest.approx(half_width, abs=2e-4)
        # the crown: R300 at the top
        assert -p.curvature[np.argmin(np.abs(p.y))] == pytest.approx(1 / 0.3, rel=0.01)


@pytest.mark.parametrize("encoding", ["utf-8-sig", "utf-16", "cp1252"])
def test_simpack_file_in_other_encodings_reads_the_same(tmp_path, encoding):
    # re-saved by an editor with a BOM, as UTF-16 or in the Windows code page: the same points
    path = tmp_path / "wheel.prw"
    path.write_text("! Radprofil für Tests\n" + WHEELS["S1002"].read_text(encoding="utf-8"), encoding=encoding)
    got, want = read_simpack_profile(path), read_simpack_profile(WHEELS["S1002"])
    np.testing.assert_array_equal(got.z, want.z)


def test_the_spike_check_skips_three_points_at_one_lateral_position_without_dividing_by_zero():
    # a vertical run (three points at one y) has no chord; a spike elsewhere is still found
    import warnings

    from core.contact.profile import SPIKE_HEIGHT, _check_spikes

    y = np.array([0.0, 1.0, 2.0, 2.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e-3
    z = np.zeros_like(y)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _check_spikes(y, z, np.arange(y.size) + 1, "profile")
        z[6] = 3 * SPIKE_HEIGHT
        with pytest.raises(InputError, match="line 7: spike"):
            _check_spikes(y, z, np.arange(y.size) + 1, "profile")


def _crown_and_r80(y):
    """Heights [m] of the CHN60 head's first two arcs (TB/T 2344): the R300 crown to |y| = 10 mm,
    then the tangent R80 (its centre on the crown's radius through the joint)."""
    r1, r2, joint = 0.3, 0.08, 0.01
    sin_a = joint / r1
    cy, cz = (r1 - r2) * sin_a, -r1 + (r1 - r2) * math.sqrt(1.0 - sin_a**2)
    ay = np.abs(y)
    return np.where(ay <= joint, np.sqrt(r1**2 - y**2) - r1, cz + np.sqrt(r2**2 - (ay - cy) ** 2))


@pytest.mark.parametrize("noise, crown_tolerance, r80_tolerance, step_tolerance, overshoot", [
    (0.0, 1e-5, 1e-5, 5e-5, 0.01),      # points computed from the arcs: interpolated
    (1e-7, 0.01, 0.01, 5e-5, 0.1),      # noise like the LMA table's last digit (0.1 µm)
    (2e-6, 0.2, 0.1, 5e-4, 0.25),       # a measurement with 2 µm noise, its accuracy stated
])
def test_an_arc_chains_curvature_is_its_radii_and_steps_at_the_joint(noise, crown_tolerance,
                                                                     r80_tolerance, step_tolerance,
                                                                     overshoot):
    # Reference: the radii the points are drawn from (closed form). Points 0.34 mm apart as in the
    # LMA table; the curvature window (3 mm) and the noise set what the points can tell: relative
    # 1e-5 for exact points, 1 % at the LMA table's last digit, 20 % (crown) at 2 µm noise.
    y = np.arange(-0.03, 0.03 + 1e-9, 0.34e-3)
    z = _crown_and_r80(y) + np.random.default_rng(7).normal(0.0, noise, y.size) * (noise > 0)
    p = make_profile("chain", "rail", y, z, accuracy=noise)
    crown = np.abs(p.y) < 0.008
    r80 = (np.abs(p.y) > 0.012) & (np.abs(p.y) < 0.028)
    assert p.curvature[crown] == pytest.approx(-1 / 0.3, rel=crown_tolerance, abs=0.0)
    assert p.curvature[r80] == pytest.approx(-1 / 0.08, rel=r80_tolerance, abs=0.0)
    # The step is a step at the joint, not a ramp across the 3 mm window (a centred fit would put
    # the half-way value 1.5 mm either side). Beside it the smoothing spline rounds the step over
    # less than 0.5 mm, which may overshoot the crown's curvature by the last column's fraction.
    for sign in (1.0, -1.0):
        outward = np.argsort(sign * p.y)                     # from the crown outward on this side
        u, kappa = sign * p.y[outward], p.curvature[outward]
        side = (u > 0.005) & (u < 0.015)
        half_way = u[side][np.argmax(kappa[side] < -0.5 * (1 / 0.3 + 1 / 0.08))]
        assert half_way == pytest.approx(0.010, abs=step_tolerance)
    joints = (np.abs(p.y) > 0.008) & (np.abs(p.y) < 0.012)
    assert p.curvature[joints].max() < -1 / 0.3 * (1 - overshoot)
    assert p.curvature[joints].min() > -1 / 0.08 * (1 + max(overshoot, r80_tolerance))


@pytest.mark.parametrize("path, kind", [(LMA, "wheel"), (WHEELS["S1002"], "wheel"),
                                        (PROFILES / "UIC60_rail_mbench_v3_canted.prr", "rail")])
def test_the_profile_passes_within_its_accuracy_of_the_points(path, kind):
    # The shipped files at the default accuracy (0.1 µm rms): every point within 1 µm of the profile
    # (a hundredth of the 0.01 mm a profile measurement is good to), rms at most 0.1 µm (the
    # smoothing spline's vertical rms is the accuracy by its definition). Distances normal to the
    # profile: on a flank as steep as 1:40 rising (UIC60's gauge face) a vertical offset is no
    # measure. Points past the grid's last node (less than a grid step) are left out.
    p = read_profile(path, kind)
    assert POINT_ACCURACY == 1e-7
    pts = p.points[p.points[:, 0] <= p.y[-1]]
    normal = (p.height(pts[:, 0]) - pts[:, 1]) / np.hypot(1.0, np.interp(pts[:, 0], p.y, p.slope))
    assert np.abs(normal).max() < 1e-6
    assert np.sqrt(np.mean(normal**2)) < 1.05 * POINT_ACCURACY


def test_a_noisy_measurement_stays_within_a_hundredth_of_a_millimetre_of_its_points():
    # 2 µm noise stated as the points' accuracy: rms distance 2 µm, every point within 0.01 mm
    y = np.arange(-0.03, 0.03 + 1e-9, 0.34e-3)
    z = _crown_and_r80(y) + np.random.default_rng(11).normal(0.0, 2e-6, y.size)
    p = make_profile("measured", "rail", y, z, accuracy=2e-6)
    inside = y <= p.y[-1]
    normal = (p.height(y[inside]) - z[inside]) / np.hypot(1.0, np.interp(y[inside], p.y, p.slope))
    assert np.abs(normal).max() < 1e-5
    assert np.sqrt(np.mean(normal**2)) == pytest.approx(2e-6, rel=0.05)
    with pytest.raises(InputError, match="accuracy"):
        make_profile("measured", "rail", y, z, accuracy=-1e-6)


def test_a_corner_keeps_its_turn_in_the_curvature():
    # The LMA's 1:40/1:15 knee near y = 30 mm is a corner of its points (the slope turns from
    # 0.0249 to 0.0642 between two points 0.34 mm apart): its curvature integrates to that turn
    # (atan 1/15 - atan 1/40 = 0.0416 rad within the 1:40 and 1:15 stretches' ends) instead of
    # being dropped for the straight stretches beside it
    p = read_profile_table(LMA, "wheel")
    knee = (p.y > 0.025) & (p.y < 0.035)
    s = np.cumsum(np.hypot(1.0, p.slope[knee])) * p.step
    turn = np.trapezoid(p.curvature[knee], s)
    assert turn == pytest.approx(math.atan(1 / 15) - math.atan(1 / 40), rel=0.05)
    assert np.abs(p.curvature[(p.y > 0.006) & (p.y < 0.027)]).max() < 0.03   # the 1:40 line itself
