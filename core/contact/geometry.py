"""Rigid contact geometry of a wheelset on its track, tabulated over the lateral displacement.

Frames and conventions
- Track frame: x forward, y to the LEFT, z UP; roll is right-handed about x
  (positive roll lifts the left wheel).
- y (the table's variable) is the lateral displacement of the wheelset CENTRE
  relative to the track centre line (not measured at rail level).
- Roll and vertical position follow from the rigid two-point constraint: for
  each y the wheelset's roll and height are those at which the minimum vertical
  gap between wheel and rail is zero on BOTH sides (no yaw; the same profile
  left and right, mirrored).
- "Outward" coordinate u of a side: u = +y_track on the left, -y_track on the
  right; u grows toward that side's field side. A side is computed in u with
  the wheelset displaced by +y (left) or -y (right) and rolled by +roll (left)
  or -roll (right); the two sides are mirror images of one computation.
- Placement: the rail profile is rotated by atan(inclination) about its own
  origin so that its top leans toward the track centre, its highest point is
  put at z = 0 and its gauge point (on the gauge face, ``gauge depth`` below
  that top) at u = gauge / 2. The wheel's taping line is at u = back_to_back/2
  + taping_line_offset (= b, half the rolling-circle distance) from the
  wheelset centre, its radius there ``wheel_radius`` (r0).
- Contact search: the minimum of the vertical gap between the wheel surface and
  the rail, sampled on the rail's fine uniform grid (wheel interpolated onto
  it), refined by a parabola through the three lowest samples. At a touching
  point the vertical gap and the normal distance vanish together, so the
  contact point is exact to the grid's resolution; the gap of a second point
  is a vertical gap (the normal gap is about gap * cos(gamma)).
- Contact angle gamma: the angle of the rail surface at the contact point in
  the track frame, measured in the outward sense, positive when the surface
  rises toward the field side (tread: a few hundredths; flange: ~1.2 rad).
- Rolling radius r = r0 - z_wheel(s_w) at the wheel profile coordinate s_w of
  the contact point. delta_r = r_left - r_right.
- Curvatures (Hertz): A = cos(gamma - roll_side) / (2 r) in the rolling
  direction, B = (kappa_wheel - kappa_rail) / 2 laterally, with the signed
  profile curvatures of core.contact.profile; both in 1/m (Johnson's A, B).
  A profile's curvature steps at a joint of its arcs. The gap has its minimum
  where it is convex (B > 0), so a contact point that comes out with B <= 0
  lies on a joint, on its conformal side by less than the search's and the
  curvature's resolution: it takes the largest B within ``_JOINT_REACH`` on
  either profile (the joint's other side), as the touching side has it.
- Second point: another local minimum of the same side's gap function, at
  least ``_SECOND_SEPARATION`` away from the first and behind a rise of the gap;
  it is reported (gap, position, angle, radius) when its gap is below
  ``_SECOND_REPORT`` and counts as a two-point contact when its gap is at most
  the setup's ``two_point_tolerance``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from core.contact.builtin import rail_profile, wheel_profile
from core.contact.description import ContactSetup
from core.contact.hertz import hertz_contact
from core.contact.profile import Profile
from core.errors import InputError

_SECOND_SEPARATION = 2e-3   # [m] between the first and a second contact point
_SECOND_WINDOW = 5e-4       # [m] half-width within which a second point is the lowest
_SECOND_REPORT = 5e-3       # [m] second points with a larger gap are not reported
_ROLL_TOLERANCE = 1e-12     # [m] left-right gap difference accepted
_JOINT_REACH = 1e-4         # [m] how far from a contact point on a joint its touching side is sought

SIDE_COLUMNS = ("y", "z", "s_wheel", "s_rail", "r", "gamma", "A", "B", "a", "b",
                "hertz_k", "gap2", "y2", "z2", "s_wheel2", "r2", "gamma2", "two_point")
"""Per-side quantities of a ContactTable (suffixed _left / _right):
y, z contact point in the track frame [m]; s_wheel, s_rail the contact point's
lateral coordinate in the wheel's and the (upright) rail's profile frame [m];
r rolling radius [m]; gamma contact angle [rad]; A, B relative curvatures
[1/m]; a, b Hertz semi-axes (rolling, lateral) at the reference load [m];
hertz_k the Hertz constant K of N = K delta^1.5 [N/m^1.5]; gap2 the vertical
gap at a second point [m] (NaN when there is none), y2, z2, s_wheel2, r2,
gamma2 its position, wheel coordinate, radius and angle; two_point 1.0 when
gap2 <= two_point_tolerance, else 0.0."""

COLUMNS = ("y", "roll", "z", "delta_r") + tuple(
    f"{name}_{side}" for side in ("left", "right") for name in SIDE_COLUMNS)
"""Columns of ``ContactTable.data``: y the wheelset's lateral displacement [m];
roll [rad]; z the wheelset centre height minus r0 [m] (rail tops at z = 0);
delta_r = r_left - r_right [m]; then the per-side columns (SIDE_COLUMNS)."""

INDEX = {name: i for i, name in enumerate(COLUMNS)}


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Rigid contact geometry over the wheelset's lateral displacement.

    data: shape (n, len(COLUMNS)) float64, rows at y = y0 + i * dy (uniform,
    symmetric about 0), columns COLUMNS (SI). setup: what it was built from.
    rolling_circle_half: b, half the rolling-circle distance [m].
    """

    setup: ContactSetup
    data: np.ndarray
    rolling_circle_half: float

    @property
    def y(self) -> np.ndarray:
        """The lateral displacements [m], shape (n,)."""
        return self.data[:, 0]

    @property
    def y0(self) -> float:
        """The first displacement [m] (for the kernels of core.contact.lookup)."""
        return float(self.data[0, 0])

    @property
    def dy(self) -> float:
        """The displacement step [m] (for the kernels of core.contact.lookup)."""
        return float(self.data[1, 0] - self.data[0, 0])

    def column(self, name: str) -> np.ndarray:
        """One column by name (see COLUMNS), shape (n,)."""
        try:
            return self.data[:, INDEX[name]]
        except KeyError:
            raise InputError(f"no contact-table column {name!r}; available: "
                             f"{', '.join(COLUMNS)}") from None


@dataclass(frozen=True, eq=False)
class PlacedPair:
    """Wheel and rail placed for one side, in that side's outward coordinate u.

    Rail: heights ``rail_z`` [m] on the uniform grid u = rail_u0 + i * step,
    surface angle ``rail_angle`` [rad] and signed curvature ``rail_curvature``
    [1/m] there; ``rail_origin`` (u, z) [m] of the rail profile's origin and
    ``rail_rotation`` [rad], to map points back to the upright rail frame.
    Wheel: the wheel profile; ``b`` the taping line's distance from the wheelset
    centre [m]; ``r0`` [m].
    """

    wheel: Profile
    rail: Profile
    rail_u0: float
    step: float
    rail_z: np.ndarray
    rail_angle: np.ndarray
    rail_curvature: np.ndarray
    rail_origin: tuple[float, float]
    rail_rotation: float
    b: float
    r0: float

    def rail_frame_y(self, u) -> np.ndarray:
        """Upright rail-profile lateral coordinate [m] of track points at outward u [m]."""
        du = np.asarray(u) - self.rail_origin[0]
        dz = np.interp(u, self.rail_u(), self.rail_z) - self.rail_origin[1]
        c, s = math.cos(self.rail_rotation), math.sin(self.rail_rotation)
        return c * du + s * dz

    def rail_u(self) -> np.ndarray:
        """The rail grid u [m], shape (n,)."""
        return self.rail_u0 + self.step * np.arange(self.rail_z.size)


def place(setup: ContactSetup, wheel: Profile | None = None, rail: Profile | None = None) -> PlacedPair:
    """Place the setup's wheel and rail for one side (see the module docstring)."""
    wheel = wheel_profile(setup.wheel) if wheel is None else wheel
    rail = rail_profile(setup.rail) if rail is None else rail
    theta = math.atan(setup.inclination)
    c, s = math.cos(theta), math.sin(theta)
    y_rot = c * rail.y - s * rail.z
    z_rot = s * rail.y + c * rail.z
    keep = np.concatenate([[True], np.diff(y_rot) > 0.0])   # 1:20 on 1:20 may stand vertical
    y_rot, z_rot = y_rot[keep], z_rot[keep]
    angle = np.arctan(rail.slope[keep]) + theta
    top = int(np.argmax(z_rot))
    depth = setup.effective_gauge_depth
    gauge_y = _gauge_point(y_rot[: top + 1], z_rot[: top + 1] - z_rot[top], depth, rail.source)
    u_shift = setup.gauge / 2.0 - gauge_y
    step = rail.step
    u0 = y_rot[0] + u_shift
    n = int(np.floor((y_rot[-1] - y_rot[0]) / step)) + 1
    grid = y_rot[0] + step * np.arange(n)
    b = setup.effective_back_to_back / 2.0 + setup.taping_line_offset
    return PlacedPair(wheel=wheel, rail=rail, rail_u0=u0, step=step,
                      rail_z=np.interp(grid, y_rot, z_rot) - z_rot[top],
                      rail_angle=np.interp(grid, y_rot, angle),
                      rail_curvature=np.interp(grid, y_rot, rail.curvature[keep]),
                      rail_origin=(u_shift, -z_rot[top]), rail_rotation=theta,
                      b=b, r0=setup.wheel_radius)


def _gauge_point(y, depth_z, depth: float, source: str) -> float:
    """Lateral position [m] where the gauge face is ``depth`` below the top (gauge side)."""
    below = np.flatnonzero(depth_z <= -depth)
    if below.size == 0:
        raise InputError(f"{source}: the rail's gauge face does not reach {depth * 1e3:.1f} mm "
                         f"below its top, where the gauge is measured")
    i = below[-1]
    return float(np.interp(-depth, [depth_z[i], depth_z[i + 1]], [y[i], y[i + 1]]))


# --- kernels --------------------------------------------------------------------

@njit(cache=True, nogil=True)
def _side_gap(y_side, roll, b, r0, w_y0, w_dy, w_z, r_u0, r_du, r_z, gap, s_wheel):
    """Vertical gap wheel - rail [m] on the rail grid for one side, wheelset centre at z = 0.

    y_side, roll: the wheelset's displacement and roll in this side's outward
    sense [m, rad]. Fills gap[i] (inf where the wheel does not cover the rail
    point) and s_wheel[i] (the wheel profile coordinate above rail point i).
    Returns (refined minimum gap [m], refined index of the minimum [grid units]).
    """
    c, s = math.cos(roll), math.sin(roll)
    n_w = w_z.size
    j = 0
    u_j = y_side + (b + w_y0) * c - (w_z[0] - r0) * s
    u_next = y_side + (b + w_y0 + w_dy) * c - (w_z[1] - r0) * s
    best = 0
    for i in range(r_z.size):
        u = r_u0 + i * r_du
        while u_next < u and j < n_w - 2:
            j += 1
            u_j = u_next
            u_next = y_side + (b + w_y0 + (j + 1) * w_dy) * c - (w_z[j + 1] - r0) * s
        if u < u_j or u > u_next:
            gap[i] = np.inf
            s_wheel[i] = np.nan
            continue
        t = (u - u_j) / (u_next - u_j)
        y_w = b + w_y0 + (j + t) * w_dy
        z_w = w_z[j] + t * (w_z[j + 1] - w_z[j]) - r0
        gap[i] = y_w * s + z_w * c - r_z[i]
        s_wheel[i] = w_y0 + (j + t) * w_dy
        if gap[i] < gap[best]:
            best = i
    return _refine(gap, best)


@njit(cache=True, nogil=True)
def _refine(gap, k):
    """Minimum value and position of a sampled function near its lowest sample k."""
    if 0 < k < gap.size - 1 and np.isfinite(gap[k - 1]) and np.isfinite(gap[k + 1]):
        curv = gap[k - 1] - 2.0 * gap[k] + gap[k + 1]
        if curv > 0.0:
            d = 0.5 * (gap[k - 1] - gap[k + 1]) / curv
            d = min(0.5, max(-0.5, d))
            return gap[k] - 0.25 * (gap[k - 1] - gap[k + 1]) * d, k + d
    return gap[k], float(k)


@njit(cache=True, nogil=True)
def _second_minimum(gap, k_main, separation, window):
    """Index of the lowest other local minimum of ``gap`` behind a rise, or -1."""
    best = -1
    n = gap.size
    for i in range(1, n - 1):
        if abs(i - k_main) < separation or not np.isfinite(gap[i]):
            continue
        if not (gap[i] <= gap[i - 1] and gap[i] <= gap[i + 1]):
            continue
        if best >= 0 and gap[i] >= gap[best]:
            continue
        lo, hi = max(0, i - window), min(n, i + window + 1)
        lowest = True
        for m in range(lo, hi):
            if gap[m] < gap[i]:
                lowest = False
                break
        if not lowest:
            continue
        a, e = (i, k_main) if i < k_main else (k_main, i)
        hump = -np.inf
        for m in range(a, e + 1):
            hump = max(hump, gap[m])
        if hump > gap[i] + 1e-7:
            best = i
    return best


@njit(cache=True, nogil=True)
def _solve_roll(y, roll, b, r0, w_y0, w_dy, w_z, r_u0, r_du, r_z, gl, sl, gr, sr):
    """Roll [rad] with equal minimum gaps left and right, starting from ``roll``.

    The left gap grows and the right gap shrinks with roll, so their difference
    is increasing: a secant iteration with a fixed-slope fallback converges.
    Returns (roll, common gap, left index, right index).
    """
    f_prev = 0.0
    roll_prev = 0.0
    for it in range(60):
        g_l, k_l = _side_gap(y, roll, b, r0, w_y0, w_dy, w_z, r_u0, r_du, r_z, gl, sl)
        g_r, k_r = _side_gap(-y, -roll, b, r0, w_y0, w_dy, w_z, r_u0, r_du, r_z, gr, sr)
        f = g_l - g_r
        if abs(f) < _ROLL_TOLERANCE:
            break
        slope = 2.0 * b
        if it > 0 and roll != roll_prev:
            secant = (f - f_prev) / (roll - roll_prev)
            if 0.5 * b < secant < 4.0 * b:
                slope = secant
        roll_prev, f_prev = roll, f
        roll = roll - f / slope
    return roll, 0.5 * (g_l + g_r), k_l, k_r


@njit(cache=True, nogil=True)
def _build_kernel(ys, b, r0, w_y0, w_dy, w_z, r_u0, r_du, r_z, separation, window, out):
    """For each y: roll, common gap, refined contact index left/right, second index left/right."""
    n_r = r_z.size
    gl = np.empty(n_r)
    gr = np.empty(n_r)
    sl = np.empty(n_r)
    sr = np.empty(n_r)
    i0 = ys.size // 2
    order = np.concatenate((np.arange(i0, ys.size), np.arange(i0 - 1, -1, -1)))
    roll = 0.0
    for i in order:
        if i == i0 - 1:
            roll = out[i0, 0]
        roll, gap, k_l, k_r = _solve_roll(ys[i], roll, b, r0, w_y0, w_dy, w_z, r_u0, r_du,
                                          r_z, gl, sl, gr, sr)
        out[i, 0] = roll
        out[i, 1] = gap
        out[i, 2] = k_l
        out[i, 3] = k_r
        for side in range(2):
            g = gl if side == 0 else gr
            sw = sl if side == 0 else sr
            k = int(round(k_l if side == 0 else k_r))
            k2 = _second_minimum(g, k, separation, window)
            out[i, 4 + side] = -1.0 if k2 < 0 else k2
            out[i, 6 + side] = np.nan if k2 < 0 else g[k2] - gap
            out[i, 8 + side] = np.nan if k2 < 0 else sw[k2]
            out[i, 10 + side] = np.interp(k_l if side == 0 else k_r,
                                          np.arange(n_r) * 1.0, sw)


# --- table ------------------------------------------------------------------------

def build_contact_table(setup: ContactSetup, *, wheel: Profile | None = None,
                        rail: Profile | None = None) -> ContactTable:
    """Tabulate the rigid contact geometry of ``setup`` over y in ±table_range.

    wheel, rail: profiles to use instead of the setup's names (tests, GUI).
    Returns a ContactTable (see COLUMNS for what is in it).
    """
    pair = place(setup, wheel, rail)
    n_half = int(round(setup.table_range / setup.table_step))
    ys = setup.table_step * np.arange(-n_half, n_half + 1)
    w = pair.wheel
    raw = np.empty((ys.size, 12))
    step = pair.step
    _build_kernel(ys, pair.b, pair.r0, w.y[0], w.step, w.z, pair.rail_u0, step, pair.rail_z,
                  int(round(_SECOND_SEPARATION / step)), int(round(_SECOND_WINDOW / step)), raw)
    data = np.full((ys.size, len(COLUMNS)), np.nan)
    data[:, INDEX["y"]] = ys
    data[:, INDEX["roll"]] = raw[:, 0]
    data[:, INDEX["z"]] = -raw[:, 1] - pair.r0
    for side, sign in ((0, 1.0), (1, -1.0)):
        _fill_side(data, setup, pair, ys, raw, side, sign)
    data[:, INDEX["delta_r"]] = data[:, INDEX["r_left"]] - data[:, INDEX["r_right"]]
    return ContactTable(setup=setup, data=data, rolling_circle_half=pair.b)


def _most_within_reach(values: np.ndarray, step: float) -> np.ndarray:
    """The largest of ``values`` (on a grid of ``step``) within ``_JOINT_REACH`` of each sample."""
    half = int(round(_JOINT_REACH / step))
    padded = np.pad(values, half, mode="edge")
    return np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1).max(axis=1)


def _fill_side(data, setup: ContactSetup, pair: PlacedPair, ys, raw, side: int, sign: float):
    """The per-side columns of one side from the kernel's indices (sign +1 left, -1 right)."""
    name = "left" if side == 0 else "right"
    col = {c: INDEX[f"{c}_{name}"] for c in SIDE_COLUMNS}
    u_grid = pair.rail_u()
    k = raw[:, 2 + side]
    u = pair.rail_u0 + k * pair.step
    s_w = raw[:, 10 + side]
    roll_side = sign * raw[:, 0]
    gamma = np.interp(k, np.arange(u_grid.size), pair.rail_angle)
    r = pair.r0 - pair.wheel.height(s_w)
    data[:, col["y"]] = sign * u
    data[:, col["z"]] = np.interp(u, u_grid, pair.rail_z)
    data[:, col["s_wheel"]] = s_w
    data[:, col["s_rail"]] = pair.rail_frame_y(u)
    data[:, col["r"]] = r
    data[:, col["gamma"]] = gamma
    kappa_w = np.interp(s_w, pair.wheel.y, pair.wheel.curvature)
    kappa_r = np.interp(k, np.arange(u_grid.size), pair.rail_curvature)
    a_curv = np.cos(gamma - roll_side) / (2.0 * r)
    b_curv = 0.5 * (kappa_w - kappa_r)
    on_joint = ~(b_curv > 0.0)
    if np.any(on_joint):
        wheel_most = _most_within_reach(pair.wheel.curvature, pair.wheel.step)
        rail_least = -_most_within_reach(-pair.rail_curvature, pair.step)
        touching = 0.5 * (np.interp(s_w, pair.wheel.y, wheel_most)
                          - np.interp(k, np.arange(u_grid.size), rail_least))
        b_curv = np.where(on_joint, touching, b_curv)
    data[:, col["A"]] = a_curv
    data[:, col["B"]] = b_curv
    a, b, delta = hertz_contact(a_curv, b_curv, setup.reference_load, setup.young_modulus,
                                setup.poisson)
    data[:, col["a"]] = a
    data[:, col["b"]] = b
    data[:, col["hertz_k"]] = setup.reference_load / delta**1.5
    k2 = raw[:, 4 + side]
    gap2 = raw[:, 6 + side]
    found = (k2 >= 0) & (gap2 < _SECOND_REPORT)
    u2 = pair.rail_u0 + np.where(found, k2, 0.0) * pair.step
    s_w2 = raw[:, 8 + side]
    data[:, col["gap2"]] = np.where(found, gap2, np.nan)
    data[:, col["y2"]] = np.where(found, sign * u2, np.nan)
    data[:, col["z2"]] = np.where(found, np.interp(u2, u_grid, pair.rail_z), np.nan)
    data[:, col["s_wheel2"]] = np.where(found, s_w2, np.nan)
    data[:, col["r2"]] = np.where(found, pair.r0 - pair.wheel.height(np.nan_to_num(s_w2)), np.nan)
    data[:, col["gamma2"]] = np.where(found, np.interp(u2, u_grid, pair.rail_angle), np.nan)
    data[:, col["two_point"]] = (found & (gap2 <= setup.two_point_tolerance)).astype(float)
