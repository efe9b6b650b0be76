"""Contact geometry tables and their numba lookup (core.contact.geometry, core.contact.lookup).

Track frame: x forward, y left, z up; y is the wheelset centre's lateral displacement.
"""

import math

import numpy as np
import pytest

from core.contact.geometry import _side_gap
from core.contact.hertz import hertz_contact
from core.paths import RESOURCES_DIR
from core.contact import (COLUMNS, ContactSetup, build_contact_table, contact_lookup,
                          contact_lookup_row, contact_penetration, make_profile, place)

LAMBDA = 0.05
R0 = 0.43


@pytest.fixture(scope="module")
def cone():
    s = np.linspace(-0.05, 0.06, 2201)
    return make_profile("cone", "wheel", s, LAMBDA * s)


@pytest.fixture(scope="module", params=[("LMA", "CHN60"), ("S1002", "UIC60")])
def table(request):
    wheel, rail = request.param
    return build_contact_table(ContactSetup(wheel=wheel, rail=rail, table_range=0.012,
                                            table_step=1e-4))


def test_delta_r_antisymmetric_and_sides_mirror_each_other(table):
    y = table.y
    assert np.array_equal(y, -y[::-1])
    dr = table.column("delta_r")
    assert np.max(np.abs(dr + dr[::-1])) < 1e-9
    assert np.max(np.abs(table.column("roll") + table.column("roll")[::-1])) < 1e-12
    assert np.max(np.abs(table.column("z") - table.column("z")[::-1])) < 1e-12
    for name in ("r", "gamma", "s_wheel", "a", "b", "two_point"):
        left, right = table.column(f"{name}_left"), table.column(f"{name}_right")
        assert np.allclose(left, right[::-1], atol=1e-12, equal_nan=True), name
    assert np.allclose(table.column("y_left"), -table.column("y_right")[::-1], atol=1e-12)


def test_flange_contact_is_reached_and_raises_the_angle(table):
    gamma = table.column("gamma_left")
    assert gamma[table.y.size // 2] < 0.06           # tread near the centre
    assert gamma.max() > 1.0                          # flange (~60-70 deg) within 12 mm


def test_cone_on_knife_edge_closed_form(cone):
    # knife edges at u_p: Δr = 2λ(y + r0 φ) and φ = Δr / (2 u_p)  =>  Δr = 2λy / (1 - λ r0 / u_p)
    s = np.linspace(-0.007, 0.007, 281)
    knife = make_profile("knife", "rail", s, -5.0 * np.abs(s))
    setup = ContactSetup(inclination=0.0, table_range=0.006, table_step=1e-4, gauge_depth=0.014)
    tab = build_contact_table(setup, wheel=cone, rail=knife)
    u_p = place(setup, cone, knife).rail_origin[0]
    y, dr = tab.y, tab.column("delta_r")
    moved = np.abs(y) > 1e-3
    expected = 2 * LAMBDA * y / (1 - LAMBDA * R0 / u_p)
    assert np.allclose(dr[moved], expected[moved], rtol=2e-4)
    assert np.allclose(tab.column("roll")[moved], dr[moved] / (2 * u_p), rtol=1e-6)
    assert np.allclose(tab.column("y_left"), u_p, atol=1e-9)   # contact stays on the edge


def test_cone_on_circular_rail_touches_where_slopes_match(cone):
    # the contact on a crown of radius R sits where the crown's slope equals the cone's
    # (rolled by φ): s_r = -R sin(atan λ + φ); to first order in φ, Δr = 2λ(y + (r0 + R cos α) φ)
    radius = 0.3
    s = np.linspace(-0.02, 0.02, 801)
    crown = make_profile("crown", "rail", s, np.sqrt(radius**2 - s**2) - radius)
    setup = ContactSetup(inclination=0.0, table_range=0.006, table_step=1e-4, gauge_depth=5e-4)
    tab = build_contact_table(setup, wheel=cone, rail=crown)
    alpha = math.atan(LAMBDA)
    phi = tab.column("roll")
    assert np.allclose(tab.column("s_rail_left"), -radius * np.sin(alpha + phi), atol=3e-5)
    y, dr = tab.y, tab.column("delta_r")
    moved = np.abs(y) > 1e-3
    expected = 2 * LAMBDA * (y + (R0 + radius * math.cos(alpha)) * phi)
    assert np.allclose(dr[moved], expected[moved], rtol=1e-2)
    # Hertz curvatures: A = cos γ / 2r, B = (0 + 1/R) / 2
    assert np.allclose(tab.column("B_left"), 0.5 / radius, rtol=0.02)


def test_lookup_interpolates_the_table(table):
    y = np.array([-0.0111, -0.00337, 0.0, 0.00421, 0.0119])
    row = np.empty(len(COLUMNS))
    for value in y:
        r_l, r_r, g_l, g_r, roll, z = contact_lookup(value, table.y0, table.dy, table.data)
        assert r_l == pytest.approx(np.interp(value, table.y, table.column("r_left")), abs=1e-12)
        assert roll == pytest.approx(np.interp(value, table.y, table.column("roll")), abs=1e-15)
        contact_lookup_row(value, table.y0, table.dy, table.data, row)
        assert row[COLUMNS.index("gamma_right")] == pytest.approx(g_r, abs=1e-15)
        assert row[COLUMNS.index("z")] == pytest.approx(z, abs=1e-15)


def _vertical_gaps(setup, y, z, roll):
    """Minimum vertical gaps (left, right) [m] of the wheelset at (y, z, roll), by the search."""
    pair = place(setup)
    w = pair.wheel
    buffers = [np.empty(pair.rail_z.size) for _ in range(2)]
    gaps = []
    for sign in (1.0, -1.0):
        g, _ = _side_gap(sign * y, sign * roll, pair.b, pair.r0, w.y[0], w.step, w.z,
                         pair.rail_u0, pair.step, pair.rail_z, *buffers)
        gaps.append(g + z + pair.r0)
    return gaps


def test_penetration_matches_moving_the_wheelset_rigidly(table):
    # the linearised penetration against a new contact search at the moved pose:
    # the overlap's vertical depth times cos(gamma) is its normal depth
    row = np.empty(len(COLUMNS))
    y = 0.002
    contact_lookup_row(y, table.y0, table.dy, table.data, row)
    z0, roll0 = row[COLUMNS.index("z")], row[COLUMNS.index("roll")]
    g_l, g_r = row[COLUMNS.index("gamma_left")], row[COLUMNS.index("gamma_right")]
    for dz, droll in ((-2e-5, 0.0), (0.0, 2e-5), (-2e-5, -1e-5)):
        d_l, d_r, _, _ = contact_penetration(row, z0 + dz, roll0 + droll, R0)
        gap_l, gap_r = _vertical_gaps(table.setup, y, z0 + dz, roll0 + droll)
        assert d_l == pytest.approx(-gap_l * math.cos(g_l), abs=2e-7)
        assert d_r == pytest.approx(-gap_r * math.cos(g_r), abs=2e-7)


def test_arc_wheel_on_arc_rail_has_their_curvatures_and_the_hertz_semi_axes():
    # Closed form: two circular arcs, a convex wheel tread of radius Rw (its lowest point 10 mm on
    # the flange side) on a rail crown of radius Rr (no inclination): B = (1/Rw + 1/Rr) / 2 at
    # every contact point; the rolling radius and contact angle of the contact point are the
    # circles' (r = r0 - zw(s_wheel), tan γ = -s_rail / sqrt(Rr² - s_rail²)), A = cos(γ - φ) / 2r,
    # and a, b the Hertz solution of these A, B (core.contact.hertz, checked against Johnson's
    # closed forms and a quadrature in test_contact_hertz.py).
    rw, rr = 0.5, 0.3
    def tread(s):
        return rw - np.sqrt(rw**2 - (s + 0.01) ** 2)

    s = np.linspace(-0.01, 0.05, 3001)
    wheel = make_profile("arc", "wheel", s, tread(s), accuracy=0.0)   # shifted to zw(0) = 0
    s = np.linspace(-0.02, 0.02, 2001)
    crown = make_profile("crown", "rail", s, np.sqrt(rr**2 - s**2) - rr, accuracy=0.0)
    inside = (wheel.y > wheel.y[0] + 0.002) & (wheel.y < wheel.y[-1] - 0.002)
    assert wheel.curvature[inside] == pytest.approx(1 / rw, rel=1e-5)
    assert crown.curvature[np.abs(crown.y) < 0.018] == pytest.approx(-1 / rr, rel=1e-5)
    setup = ContactSetup(inclination=0.0, table_range=0.004, table_step=2e-4, gauge_depth=5e-4)
    tab = build_contact_table(setup, wheel=wheel, rail=crown)
    b_exact = 0.5 * (1 / rw + 1 / rr)
    assert tab.column("B_left") == pytest.approx(b_exact, rel=1e-4)
    s_w, s_r = tab.column("s_wheel_left"), tab.column("s_rail_left")
    r = R0 - (tread(s_w) - tread(0.0))
    gamma = np.arctan(-s_r / np.sqrt(rr**2 - s_r**2))
    assert tab.column("r_left") == pytest.approx(r, abs=1e-9)
    assert tab.column("gamma_left") == pytest.approx(gamma, abs=1e-6)
    a_exact = np.cos(gamma - tab.column("roll")) / (2 * r)
    a, b, _ = hertz_contact(a_exact, b_exact, setup.reference_load, setup.young_modulus, setup.poisson)
    assert tab.column("a_left") == pytest.approx(a, rel=1e-4)
    assert tab.column("b_left") == pytest.approx(b, rel=1e-4)


def _lma_line_and_arc():
    """The LMA tread's 1:40 line and the hollow arc on its flange side, fitted to the points of
    resources/profiles/LMA_wheel_mm.txt (independent of the profile's spline and curvature fit):
    (curvature of the arc [1/m] (< 0, hollow), lateral position of their tangent point [m])."""
    pts = np.loadtxt(RESOURCES_DIR / "profiles" / "LMA_wheel_mm.txt") * 1e-3
    y, z = pts[:, 0], -pts[:, 1]                                  # z up (the table has the flange up)
    on_line = (y > 0.006) & (y < 0.028)
    slope = np.polyfit(y[on_line], z[on_line], 1)[0]
    on_arc = (y > -0.008) & (y < 0.002)
    # Kasa's circle fit: y² + z² + D y + E z + F = 0 by linear least squares
    design = np.column_stack([y[on_arc], z[on_arc], np.ones(on_arc.sum())])
    d, e, f = np.linalg.lstsq(design, -(y[on_arc] ** 2 + z[on_arc] ** 2), rcond=None)[0]
    centre = np.array([-d / 2, -e / 2])
    radius = math.sqrt(centre @ centre - f)
    # the point of the arc (below its centre: a hollow tread) whose tangent has the line's slope
    joint = centre[0] - radius * slope / math.hypot(1.0, slope)
    return -1.0 / radius, joint


def test_the_lma_on_chn60_lateral_semi_axis_follows_the_tread_without_ripple():
    # Issue 13: b jumped between 4.5 and 10.2 mm within |y| <= 5 mm, rippling with the LMA table's
    # point spacing. What the shape calls for (left wheel, y growing toward the flange): on the 1:40
    # line the Hertz b of κw = 0, on the hollow arc beyond the tangent point (fitted to the raw
    # points: R ≈ 450 mm, joint at ≈ 4.3 mm) the b of its curvature, both on the CHN60 crown's R300
    # (TB/T 2344), and one step up between them where the contact crosses the joint. Criteria:
    # b within 1.5 % of those Hertz values away from the joint (0.5 mm on the wheel; before: 9 % on
    # the line, 23 % on the arc; now 1.1 %), never falling by more than 2 % as y grows (before: 32 %;
    # now 1.4 %, where the smoothing spline rounds the joint), a total variation within |y| <= 1.5 mm
    # of less than 3 % of its mean (before: 76 %; now 1.5 %; the joint is reached at y = 1.6 mm).
    setup = ContactSetup(table_range=0.005)
    tab = build_contact_table(setup)
    kappa_arc, joint = _lma_line_and_arc()
    assert -1 / kappa_arc == pytest.approx(0.450, rel=0.02) and joint == pytest.approx(0.0043, abs=3e-4)
    y, s_w, s_r = tab.y, tab.column("s_wheel_left"), tab.column("s_rail_left")
    b, a_curv = tab.column("b_left"), tab.column("A_left")
    assert np.all(np.abs(s_r) < 0.008)                             # on the crown's R300 throughout
    for stretch, kappa_w in ((s_w > joint + 5e-4, 0.0), (s_w < joint - 5e-4, kappa_arc)):
        _, b_hertz, _ = hertz_contact(a_curv[stretch], 0.5 * (kappa_w + 1 / 0.3), setup.reference_load,
                                      setup.young_modulus, setup.poisson)
        assert b[stretch] == pytest.approx(b_hertz, rel=0.015)
    assert np.min(b / np.maximum.accumulate(b)) > 0.98
    central = np.abs(y) <= 1.5e-3 + 1e-12
    assert np.abs(np.diff(b[central])).sum() < 0.03 * b[central].mean()
    assert 4.5e-3 < b.min() and b.max() < 9e-3


def test_a_contact_on_a_joint_takes_the_curvature_of_its_touching_side():
    # S1002's throat is a hollow arc about as tight as the UIC60 corner's R13 (κ -77.0 against
    # -76.9 1/m). At y = 4.79 mm (gauge 1432 mm, fine steps) the contact has left the throat for
    # the flange's straight flank and sits on their joint: the point-wise curvatures there take
    # the throat's side and make B ≈ -0.03 < 0, which no gap minimum has (the Hertz solution
    # refuses it: the table could not be built). The flank's side is the touching one, so
    # B ≈ (0 + 76.9) / 2, a patch as small as the flange's.
    setup = ContactSetup(wheel="S1002", rail="UIC60", gauge=1.432, table_range=0.006, table_step=1e-5)
    tab = build_contact_table(setup)
    assert np.all(tab.column("B_left") > 0.0)
    row = np.argmin(np.abs(tab.y - 0.00479))
    assert tab.column("B_left")[row] == pytest.approx(0.5 / 0.013, rel=0.02)
    assert tab.column("b_left")[row] < 1e-3
