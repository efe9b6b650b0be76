"""A wheel or rail profile: checked, resampled on a fine uniform grid, with slope and curvature.

Shape: the smoothest cubic spline through the points within their stated accuracy (a smoothing
spline whose rms distance from the points is ``accuracy``; 0 interpolates), sampled on the grid.
Slope: that spline's. Curvature: the rate of turn of its tangent, dθ/ds, from a least-squares line
through θ(s) over ``CURVATURE_LENGTH`` of arc length. The second derivative of the points themselves
is not used: between points 0.34 mm apart and rounded to 0.1 µm (the LMA table) it swings by
±0.45 1/m, a sixth of the rail crown's 3.3 1/m, and the Hertz semi-axes followed it (issue 13).
Standard profiles are chains of tangent arcs and lines, so their curvature steps at each joint; a fit
centred on a point near a joint would smear the step over the window and lend the point its
neighbour's curvature (where that neighbour is conformal with the rail, a negative relative
curvature). Near a joint the fit is therefore taken over the window that ends or starts at the point
on its own side of the joint, which fits clearly better (``_SIDE_FIT_RATIO``): the step stays a step,
at the joint. A corner (a turn of the tangent between two points) keeps the centred fit, which
spreads its turn over the window (``_CORNER_TURN``).

Profile frame (every profile, wheel or rail, left or right side):
    y  lateral [m], positive toward the FIELD side (away from the track centre);
       wheel: y = 0 at the taping line (nominal rolling circle), flange at y < 0;
       rail:  y = 0 at the rail's own reference (head centre line for the built-in heads).
    z  vertical [m], UP. Wheel: z = -(r - r0), so the flange tip is at z < 0 and the
       rolling radius at y is r0 - z(y); the profile is shifted so z(0) = 0.
       Rail: as read (0 at the top of the head for the built-in heads).
The track frame (x forward, y left, z up) is reached in core.contact.geometry by
placing these profiles; the left side uses y_track = +offset + y, the right side
the mirror image.

Only the part that can touch is kept: a wheel from its flange tip (lowest point)
to the field side, a rail down to ``RAIL_DEPTH`` below its highest point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import make_interp_spline, make_splrep

from core.errors import InputError

GRID_STEP = 1e-5
"""Default resampling step [m] (0.01 mm)."""

RAIL_DEPTH = 0.035
"""Depth [m] below the highest point down to which a rail profile is kept."""

POINT_ACCURACY = 1e-7
"""Default accuracy [m] (rms) of a profile's points: 0.1 µm, the last digit of the LMA table (a
table rounded to 0.1 µm is within 0.029 µm rms of its profile). A measured profile should state its
own (e.g. a few µm): with too small a value its measurement noise reaches the curvature."""

CURVATURE_LENGTH = 3e-3
"""Arc length [m] over which the curvature is fitted: long enough that the LMA table's last digit moves
it by about 0.02 1/m at most (1 % of the Hertz curvature on its tread), short against the contact patch
(lateral semi-axis 4.8–8.3 mm on the tread at the reference load) and the arcs of the standard
profiles (10 mm and more)."""

_SIDE_FIT_RATIO = 0.25
"""A one-sided curvature window replaces the centred one when its mean-square residual is below this
fraction of the centred one's: at a joint the centred window's residual grows with the curvature step
squared, while in a smooth stretch the three windows fit alike (ratios near 1)."""

_CORNER_TURN = 0.02
"""[rad] A turn of the tangent that the one-sided curvatures miss by more than this across the centred
window is a corner's, kept by the centred fit: the LMA's 1:40/1:15 knee turns by 0.039 rad within one
point spacing (its one-sided curvatures miss 0.042–0.048 rad of it), while at the joints of the
shipped profiles' arcs they miss at most 0.007 rad (the spline rounds a step of up to 140 1/m)."""

MAX_POINT_GAP = 3e-3
"""Largest lateral gap [m] between consecutive profile points accepted."""

SPIKE_HEIGHT = 2e-4
"""A point standing off its neighbours' chord by more than this [m], with both
neighbours bent the other way, is a spike."""

KINDS = ("wheel", "rail")


@dataclass(frozen=True, eq=False)
class Profile:
    """A resampled profile in its own frame (see the module docstring), SI units.

    name: what the user calls it ("LMA", a file name). kind: "wheel" or "rail".
    y: shape (n,), uniform grid [m], increasing. z: shape (n,) [m], up.
    slope: dz/dy [-], shape (n,). curvature: signed curvature of the curve
    z(y) [1/m] = z'' / (1 + z'^2)^1.5, shape (n,) (positive where z is convex
    from below, e.g. a convex wheel tread; a convex rail head is negative).
    points: the accepted input points, shape (m, 2) [m], sorted by y (for plots).
    source: the file or generator it came from.
    """

    name: str
    kind: str
    y: np.ndarray
    z: np.ndarray
    slope: np.ndarray
    curvature: np.ndarray
    points: np.ndarray
    source: str

    @property
    def step(self) -> float:
        """The grid step [m]."""
        return float(self.y[1] - self.y[0])

    def height(self, y) -> np.ndarray:
        """z [m] at lateral positions ``y`` [m] (linear interpolation on the grid)."""
        return np.interp(y, self.y, self.z)


def make_profile(name: str, kind: str, y, z, *, source: str = "", lines=None,
                 step: float = GRID_STEP, accuracy: float = POINT_ACCURACY) -> Profile:
    """Check, trim and resample profile points given in the profile frame [m].

    y, z: shape (m,), any order. lines: the file line of each point (for
    messages), or None. step: grid step [m]. accuracy: the points' rms accuracy
    [m]; the profile is the smoothest cubic spline within it of the points (0:
    the interpolating spline, for points computed from a profile's definition).
    Raises InputError naming the source and, where it can, the line.
    """
    if kind not in KINDS:
        raise InputError(f"{source or name}: profile kind must be 'wheel' or 'rail', got {kind!r}")
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    lines = np.arange(1, y.size + 1) if lines is None else np.asarray(lines)
    where = source or name
    if y.size < 10:
        raise InputError(f"{where}: a profile needs at least 10 points, got {y.size}")
    order = np.argsort(y, kind="stable")
    y, z, lines = y[order], z[order], lines[order]
    y, z, lines = _trim(kind, y, z, lines, where)
    _check_points(y, z, lines, where)
    _check_spacing(y, lines, where)
    _check_spikes(y, z, lines, where)
    if not (np.isfinite(accuracy) and accuracy >= 0.0):
        raise InputError(f"{where}: the points' accuracy must be a length >= 0, got {accuracy!r}")
    if kind == "wheel":
        _check_wheel_monotonic(y, z, lines, where)
    shape = _shape(y, z, accuracy)
    grid = y[0] + step * np.arange(int(np.floor((y[-1] - y[0]) / step)) + 1)
    heights = shape(grid)
    slope = shape.derivative()(grid)
    if kind == "wheel":
        shift = float(np.interp(0.0, grid, heights))   # Profile.height(0) = 0 exactly
        heights, z = heights - shift, z - shift
    curvature = _curvature(grid, slope, CURVATURE_LENGTH)
    return Profile(name=name, kind=kind, y=grid, z=heights, slope=slope, curvature=curvature,
                   points=np.column_stack([y, z]), source=where)


def _check_points(y, z, lines, where: str) -> None:
    """Refuse repeated lateral positions with different heights (folds, vertical steps)."""
    dy = np.diff(y)
    same = np.flatnonzero(dy < 1e-9)
    for i in same:
        if abs(z[i + 1] - z[i]) > 1e-9:
            raise InputError(
                f"{where}: lines {lines[i]} and {lines[i + 1]} give two heights "
                f"({z[i] * 1e3:.4f} and {z[i + 1] * 1e3:.4f} mm) at the same lateral position "
                f"{y[i] * 1e3:.4f} mm: the profile folds back or has a vertical step")


def _trim(kind: str, y, z, lines, where: str):
    """Keep the part that can touch: a wheel from its flange tip, a rail its head."""
    if kind == "wheel":
        if not (y[0] < 0.0 < y[-1]):
            raise InputError(f"{where}: a wheel profile must span the taping line y = 0 "
                             f"(it covers {y[0] * 1e3:.2f} … {y[-1] * 1e3:.2f} mm)")
        tip = int(np.argmin(z))
        if y[tip] >= 0.0:
            raise InputError(f"{where}: the wheel's lowest point (flange tip) is at y = "
                             f"{y[tip] * 1e3:.2f} mm; it must be on the flange side y < 0 "
                             f"(mirror the profile)")
        keep = slice(tip, None)
    else:
        top = z.max()
        inside = np.flatnonzero(z >= top - RAIL_DEPTH)
        keep = slice(inside[0], inside[-1] + 1)
        if np.any(z[keep] < top - RAIL_DEPTH - 1e-9):
            bad = keep.start + int(np.argmax(z[keep] < top - RAIL_DEPTH))
            raise InputError(f"{where}, line {lines[bad]}: the rail head dips below "
                             f"{RAIL_DEPTH * 1e3:.0f} mm under its top between its flanks: "
                             f"not a rail head")
    return y[keep], z[keep], lines[keep]


def _check_spacing(y, lines, where: str) -> None:
    gaps = np.diff(y)
    i = int(np.argmax(gaps))
    if gaps[i] > MAX_POINT_GAP:
        raise InputError(f"{where}: lines {lines[i]} and {lines[i + 1]} are "
                         f"{gaps[i] * 1e3:.2f} mm apart laterally (at most "
                         f"{MAX_POINT_GAP * 1e3:.0f} mm allowed): points are missing")


def _check_spikes(y, z, lines, where: str) -> None:
    """Refuse a point that stands off the chord of its neighbours while they bend back."""
    if y.size < 5:
        return
    span = y[2:] - y[:-2]
    spanned = span > 0.0  # three points at one y (a vertical run) have no chord to stand off: not checked
    safe = np.where(spanned, span, 1.0)
    t = (y[1:-1] - y[:-2]) / safe
    chord = z[:-2] + t * (z[2:] - z[:-2])
    cos_chord = 1.0 / np.hypot(1.0, (z[2:] - z[:-2]) / safe)
    off = np.where(spanned, (z[1:-1] - chord) * cos_chord, 0.0)   # distance from the chord, signed
    for k in np.flatnonzero(np.abs(off) > SPIKE_HEIGHT):
        if 0 < k < off.size - 1 and off[k - 1] * off[k] < 0 and off[k + 1] * off[k] < 0:
            raise InputError(f"{where}, line {lines[k + 1]}: spike: the point "
                             f"({y[k + 1] * 1e3:.3f}, {z[k + 1] * 1e3:.3f}) mm stands "
                             f"{abs(off[k]) * 1e3:.3f} mm off its neighbours")


def _shape(y, z, accuracy: float):
    """The profile's cubic spline z(y): interpolating for accuracy 0, else smoothing to it.

    The smoothing spline (FITPACK's knot placement, scipy's make_splrep) has the fewest knots that
    bring the sum of squared distances to the points down to m accuracy², so it places knots where
    the shape needs them (flange, joints) and few on a straight tread.
    """
    distinct = np.concatenate([[True], np.diff(y) >= 1e-9])   # a repeated point (checked equal) once
    y, z = y[distinct], z[distinct]
    if accuracy == 0.0:
        return make_interp_spline(y, z, k=3)
    return make_splrep(y, z, k=3, s=y.size * accuracy**2)


def _curvature(y, slope, length: float) -> np.ndarray:
    """Curvature dθ/ds [1/m] on the grid ``y`` from the tangent angle θ = atan(slope).

    Per grid point, three least-squares lines through θ(s) over an arc length ``length``: centred
    on the point, ending at it and starting at it. The centred one is used unless a one-sided one
    fits with less than ``_SIDE_FIT_RATIO`` of its mean-square residual (a joint within the centred
    window; see the module docstring). Weighted by arc length, so the fit does not depend on how the
    curve is parameterised (the flanks are steep in y).
    """
    theta = np.arctan(slope)
    ds = np.hypot(1.0, slope) * (y[1] - y[0])
    s = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]))])
    s -= 0.5 * s[-1]                        # moments about the middle: less cancellation below
    weight = np.gradient(s)
    sums = [np.concatenate([[0.0], np.cumsum(weight * v)])
            for v in (np.ones_like(s), s, s * s, theta, theta * s, theta * theta)]

    def fit(lo, hi):
        a = np.searchsorted(s, lo, side="left")
        b = np.searchsorted(s, hi, side="right")
        w0, w1, w2, t0, t1, t2 = (c[b] - c[a] for c in sums)
        spread = w0 * w2 - w1 * w1
        ok = spread > w0 * w0 * (0.25 * (hi - lo)) ** 2 / 12.0   # covers a quarter of its length
        # (the variance of s over a covered length l is l²/12: a window past the profile's end is not used)
        safe = np.where(ok, spread, 1.0)
        rate = np.where(ok, (w0 * t1 - w1 * t0) / safe, np.nan)
        offset = (t0 - rate * w1) / np.where(w0 > 0.0, w0, 1.0)
        residual = np.maximum(t2 - offset * t0 - rate * t1, 0.0) / np.where(w0 > 0.0, w0, 1.0)
        return rate, np.where(ok, residual, np.inf)

    centred, r_centred = fit(s - 0.5 * length, s + 0.5 * length)
    before, r_before = fit(s - length, s)
    after, r_after = fit(s, s + length)
    side = np.where(r_before <= r_after, before, after)
    r_side = np.minimum(r_before, r_after)
    use_side = (r_side < _SIDE_FIT_RATIO * r_centred) | ~np.isfinite(centred)
    chosen = np.where(use_side, side, centred)
    # A corner (the tangent turning within a point spacing, as at the LMA's 1:40/1:15 knee) also
    # leaves one-sided windows that fit, on either side of it, and their curvature would drop its
    # turn. The turn is the curvature's integral: where the chosen curvature misses the tangent's
    # turn across the centred window by more than _CORNER_TURN, the centred fit is kept, which
    # spreads the corner's turn over the window.
    turned = np.concatenate([[0.0], np.cumsum(0.5 * (chosen[1:] + chosen[:-1]) * np.diff(s))])
    lo = np.clip(s - 0.5 * length, s[0], s[-1])
    hi = np.clip(s + 0.5 * length, s[0], s[-1])
    missed = np.abs((np.interp(hi, s, theta) - np.interp(lo, s, theta))
                    - (np.interp(hi, s, turned) - np.interp(lo, s, turned)))
    corner = missed > _CORNER_TURN
    return np.where(corner & np.isfinite(centred), centred, chosen)


def _check_wheel_monotonic(y, z, lines, where: str) -> None:
    """A wheel's height must rise from the flange tip to the field side (the points are checked)."""
    drop = np.flatnonzero(np.diff(z) < -1e-9)
    if drop.size:
        i = drop[0]
        raise InputError(f"{where}, line {lines[i + 1]}: the wheel profile falls at y = "
                         f"{y[i] * 1e3:.3f} mm between its flange tip and its field side (the tread "
                         f"must rise monotonically toward the field side)")
