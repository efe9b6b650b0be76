"""Rail heads built from their arcs: CHN60 (TB/T 2344) and 60E1 (EN 13674-1, ex UIC 60).

Rail frame (profile frame of core.contact.profile): y lateral [m], positive toward
the field side, 0 on the head's centre line; z up [m], 0 at the top of the head.
The rail inclination is NOT applied here (core.contact.geometry places the rail).

Each head side is a chain of tangent arcs — crown R300 centred on (0, -R300),
then R80, then R13 — from the joint positions of the standards
(rail_arc_definitions.md of the project data). The centres are not taken from
printed (rounded) values: each next centre lies on the radius of the previous
arc through the joint, at the difference of the radii, so consecutive arcs are
exactly tangent (profile and slope continuous). The R13 corner is followed until
its tangent has the flank slope 1:20 (|dz/dy| = 20), then a straight 1:20 flank
runs down to ``FLANK_DEPTH`` below the top, deep enough for flange contact.
"""

from __future__ import annotations

import math

import numpy as np

from core.contact.profile import GRID_STEP, Profile, make_profile

FLANK_SLOPE = 20.0
"""The head flank's |dz/dy| [-] (a 1:20 flank)."""

FLANK_DEPTH = 0.040
"""How far below the top of the head [m] the built flank reaches."""

_POINT_STEP = 5e-6  # spacing [m] of the generated points before resampling

# (crown radius, [(next radius, lateral position of the joint)]) [m]
HEADS = {
    "CHN60": (0.300, [(0.080, 0.010), (0.013, 0.02535)]),
    "60E1": (0.300, [(0.080, 0.010228), (0.013, 0.0260265)]),
}


def arc_chain(name: str) -> list[tuple[float, float, float, float, float]]:
    """The arcs of one head side: (R, centre y, centre z, y start, y end) [m], field side.

    The last arc ends where its tangent reaches the flank slope.
    """
    radius, joints = HEADS[name]
    centre = (0.0, -radius)
    start = 0.0
    arcs = []
    for next_radius, joint in joints:
        arcs.append((radius, centre[0], centre[1], start, joint))
        # the joint point's direction from the current centre; the next centre
        # lies on that radius, (R - R_next) from the current centre
        sin_a = (joint - centre[0]) / radius
        cos_a = math.sqrt(1.0 - sin_a**2)
        centre = (centre[0] + (radius - next_radius) * sin_a,
                  centre[1] + (radius - next_radius) * cos_a)
        radius, start = next_radius, joint
    flank_angle = math.atan(FLANK_SLOPE)
    arcs.append((radius, centre[0], centre[1], start, centre[0] + radius * math.sin(flank_angle)))
    return arcs


def head_points(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Points (y, z) [m] of the whole head, both sides, from flank bottom to flank bottom."""
    arcs = arc_chain(name)
    ys, zs = [], []
    for radius, cy, cz, y0, y1 in arcs:
        y = np.arange(y0, y1, _POINT_STEP)
        ys.append(y)
        zs.append(cz + np.sqrt(radius**2 - (y - cy) ** 2))
    radius, cy, cz, _, y_end = arcs[-1]
    z_end = cz + math.sqrt(radius**2 - (y_end - cy) ** 2)
    z_flank = np.arange(z_end, -FLANK_DEPTH, -_POINT_STEP * FLANK_SLOPE)
    ys.append(y_end + (z_end - z_flank) / FLANK_SLOPE)
    zs.append(z_flank)
    y = np.concatenate(ys)
    z = np.concatenate(zs)
    return np.concatenate([-y[:0:-1], y]), np.concatenate([z[:0:-1], z])


def rail_head(name: str, *, step: float = GRID_STEP) -> Profile:
    """The built-in head ``name`` ("CHN60" or "60E1") as a resampled rail Profile."""
    y, z = head_points(name)
    # the points are computed from the arcs, exact to round-off: interpolated, not smoothed
    return make_profile(name, "rail", y, z, source=f"built-in {name} head (arcs)", step=step,
                        accuracy=0.0)
