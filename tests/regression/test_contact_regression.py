"""Named contact cases: the 60E1 head against the Manchester benchmark's canted UIC60, and
the equivalent conicity of the two default pairs.

Frames: profile frame of core.contact.profile (y toward the field side, z up), SI.
"""

import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from core.contact import (ContactSetup, build_contact_table, equivalent_conicity, kalker_coefficients,
                          kalker_table, rail_head, read_profile)
from core.paths import RESOURCES_DIR


def _fit(head, reference, theta):
    """RMS and largest normal distance [m] of the reference head's top 20 mm from ``head``
    rotated by theta, after the best lateral/vertical shift."""
    c, s = math.cos(theta), math.sin(theta)
    y = c * head.y - s * head.z
    z = s * head.y + c * head.z
    angle = np.arctan(head.slope) + theta
    pts = reference.points[reference.points[:, 1] > reference.points[:, 1].max() - 0.020]

    def normal_distance(shift):
        at = pts[:, 0] - shift[0]
        return (pts[:, 1] - np.interp(at, y, z) - shift[1]) * np.cos(np.interp(at, y, angle))

    fit = least_squares(normal_distance, [0.0, 0.0])
    return np.sqrt(np.mean(fit.fun**2)), np.abs(fit.fun).max()


def test_60e1_inclined_1_in_40_matches_the_canted_uic60_of_the_manchester_benchmark():
    # resources/profiles/UIC60_rail_mbench_v3_canted.prr (CONTACT, E. Vollebregt, Apache-2.0):
    # the project data's README: "inclined 1:40 it matches … to about 0.01 mm RMS"
    reference = read_profile(RESOURCES_DIR / "profiles" / "UIC60_rail_mbench_v3_canted.prr", "rail")
    head = rail_head("60E1")
    rms, worst = _fit(head, reference, math.atan(1 / 40))
    assert rms < 0.015e-3 and worst < 0.03e-3
    # the other sense of rotation does not fit: the placement's sense is the benchmark's
    assert _fit(head, reference, -math.atan(1 / 40))[0] > 0.3e-3


# Nominal equivalent conicity (EN 15302, 3 mm). No published value for these exact pairs and
# placements could be found to cite (searched for SemiRail issue 4: the Manchester/CONTACT benchmark,
# UIC 519 / EN 15302 and their benchmark cases, Polach's papers on contact geometry, Chinese papers
# on LMA/CHN60; the EN 15302 benchmark uses its own synthetic profiles, not S1002/UIC60): the
# ranges are the issue's, where such pairs are commonly quoted. Ours: 0.178 (S1002/UIC60) and
# 0.035 (LMA/CHN60; 0.036 with the gauge measured 14 mm down instead of 16).
@pytest.mark.parametrize("wheel, rail, low, high", [
    ("S1002", "UIC60", 0.15, 0.20),   # 1:40, gauge 1435 mm (14 mm down), back-to-back 1360 mm
    ("LMA", "CHN60", 0.03, 0.10),     # 1:40, gauge 1435 mm (16 mm down), back-to-back 1353 mm
])
def test_nominal_equivalent_conicity(wheel, rail, low, high):
    table = build_contact_table(ContactSetup(wheel=wheel, rail=rail, table_range=0.010))
    harmonic = equivalent_conicity(table, 3e-3)
    # EN 15302:2008 gives two methods: the Klingel integral (Annex B) and the linear
    # regression of the Δr function (Annex C, our harmonic form); they must agree
    assert equivalent_conicity(table, 3e-3, "klingel") == pytest.approx(harmonic, rel=0.03)
    assert low < harmonic < high


# The equivalent conicity (harmonic) of the two default pairs at 2, 3 and 4 mm before issue 13 changed
# how a profile is represented (commit 7a8c060: the points interpolated linearly, slope and curvature
# from a 1 mm cubic fit). The conicity follows the rolling radii, i.e. the heights, which the smoothing
# spline keeps within 1 µm of the points, so the nominal value (3 mm) must stay within 0.5 %. Near
# 2 mm LMA's contact crosses the joint of its 1:40 line and its hollow R450 arc on the R300 crown, a
# nearly conformal pair whose contact moves 3 mm along the wheel per mm of y: there the conicity
# moves by 1.8 % (0.026655 -> 0.027145; an interpolating spline through the same points gives 0.026556),
# as much as the representation of the joint between the table's points decides; 3 % is allowed.
CONICITY_BEFORE_ISSUE_13 = {
    ("LMA", "CHN60"): (0.026655, 0.034701, 0.041840),
    ("S1002", "UIC60"): (0.223472, 0.178480, 0.159431),
}


@pytest.mark.parametrize("pair", sorted(CONICITY_BEFORE_ISSUE_13))
def test_the_conicity_of_the_default_pairs_is_what_it_was_before_issue_13(pair):
    table = build_contact_table(ContactSetup(wheel=pair[0], rail=pair[1], table_range=0.010))
    got = equivalent_conicity(table, np.array([2e-3, 3e-3, 4e-3]))
    before = CONICITY_BEFORE_ISSUE_13[pair]
    assert got[1] == pytest.approx(before[1], rel=0.005)
    assert got[[0, 2]] == pytest.approx(np.array(before)[[0, 2]], rel=0.03)


def test_s1002_conicity_on_the_benchmarks_own_uic60_rail():
    # Second rail: CONTACT's canted UIC60 of the Manchester benchmark (already 1:40, so placed
    # without inclination) instead of our 60E1 head built from its arcs. The heads agree to
    # 0.01 mm RMS, but S1002 on UIC60 1:40 is nearly conformal on the tread: the contact points
    # move by ~0.5 mm for such differences, and the conicity at 3 mm by 3.5 % (0.1785 vs 0.1848);
    # 5 % is the agreement to expect of the same pair from two sources of the rail profile.
    benchmark = RESOURCES_DIR / "profiles" / "UIC60_rail_mbench_v3_canted.prr"
    ours = build_contact_table(ContactSetup(wheel="S1002", rail="UIC60", table_range=0.010))
    theirs = build_contact_table(ContactSetup(wheel="S1002", rail=str(benchmark), inclination=0.0,
                                              gauge_depth=0.014, table_range=0.010))
    for amplitude in (2e-3, 3e-3, 4e-3):
        assert equivalent_conicity(theirs, amplitude) == pytest.approx(
            equivalent_conicity(ours, amplitude), rel=0.05)


def test_a_narrower_gauge_raises_the_conicity_of_lma_on_chn60():
    # EN 15302 / UIC 519: the conicity depends on the track gauge (less flangeway clearance,
    # larger rolling-radius difference); LMA/CHN60 at 1433, 1435 and 1437 mm
    values = [equivalent_conicity(build_contact_table(ContactSetup(gauge=gauge, table_range=0.010)),
                                  3e-3) for gauge in (1.433, 1.435, 1.437)]
    assert values[0] > values[1] > values[2]


# Kalker 1990 ("Three-dimensional elastic bodies in rolling contact"), Table E.3, as tabulated in the
# open-source CONTACT code (E. Vollebregt, Apache-2.0, subroutine linrol): (a/b or b/a, nu) -> C11, C22, C23
KALKER_TABLE_E3 = {
    ("a<b", 0.1, 0.0): (2.51, 2.51, 0.334), ("a<b", 0.1, 0.5): (4.85, 2.53, 0.731),
    ("a<b", 0.5, 0.25): (3.62, 3.01, 0.929), ("a<b", 1.0, 0.25): (4.12, 3.67, 1.47),
    ("a>b", 0.5, 0.0): (4.37, 4.37, 2.35), ("a>b", 0.2, 0.25): (7.78, 8.14, 6.63),
    ("a>b", 0.1, 0.5): (12.9, 16.0, 18.0),
}


def _semi_axes(case, g):
    return (g, 1.0) if case == "a<b" else (1.0, g)


@pytest.mark.parametrize("key", sorted(KALKER_TABLE_E3))
def test_kalker_c11_c22_c23_are_those_of_kalkers_table(key):
    case, g, nu = key
    got = kalker_coefficients(*_semi_axes(case, g), nu, kalker_table())[:3]
    assert got == pytest.approx(KALKER_TABLE_E3[key], rel=1e-9)


@pytest.mark.parametrize("nu", [0.0, 0.25, 0.5])
def test_kalker_coefficients_approach_the_slender_ellipse_limits(nu):
    # For a/b -> 0 each lateral strip of the patch rolls like Carter's 2-D contact, whose linear
    # creep force per unit width is pi G a(y) xi / (2 (1 - nu)); the spin's creepage -phi y on the
    # strips then gives C33 = pi^2 / (16 (1 - nu) g), and Kalker (1967) gives C11 = pi^2 / (4 (1 - nu)),
    # C22 = pi^2 / 4, C23 = pi sqrt(g) / (3 (1 - nu)) (1 + nu (ln(16/g) - 5)) (the asymptotes
    # CONTACT's linrol uses below g = 0.1). At the table's slimmest row, g = 0.1, the tabulated
    # C11, C22, C23, C33 are within 6.5 % of them (further off at g = 0.2: the limits are approached).
    # A C33 column of the wrong ν or branch misses by more than 30 %.
    g = 0.1
    limits = (math.pi**2 / (4 * (1 - nu)), math.pi**2 / 4,
              math.pi * math.sqrt(g) / (3 * (1 - nu)) * (1 + nu * (math.log(16 / g) - 5)),
              math.pi**2 / (16 * (1 - nu) * g))
    got = kalker_coefficients(g, 1.0, nu, kalker_table())
    np.testing.assert_allclose(got, limits, rtol=0.065)
    # the C33 used at other ν follows the 1/(1 - ν) of the limit (it was the ν = 0.25 value for every ν)
    assert kalker_coefficients(g, 1.0, 0.3, kalker_table())[3] == pytest.approx(
        math.pi**2 / (16 * 0.7 * g), rel=0.02)
