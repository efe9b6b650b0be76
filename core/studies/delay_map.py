"""What a delay map's stored cases say (paper Sec. 5, Figs. 23–28): the ride-index matrix R over
(τ1, τ2), the reference plane, the boundary curve where R equals the reference, the effective region
and its area, the permissible delays and the improvement at named points; with several seeds, the
mean over seeds and a confidence band. Pure functions of the stored cases (core.studies.sweep).

Grid: rows m follow τ1 (collection delay), columns n τ2 (execution delay), as in the paper's eq. (20)
(errata). D = R − W_ref; the effective region is D < 0 (the control beats the reference). Between grid
points D is taken bilinear: the boundary is its zero contour (contourpy, straight within a cell; a saddle
cell is split by its centre value), the area is the measure of D < 0 (each cell sampled at 32 × 32 points), and a
permissible delay is where D first reaches zero along a grid line starting from zero delay (linear
between grid points; the largest delay of the grid when D stays negative, flagged as "at least").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import contourpy
import numpy as np
from scipy import stats

from core.control import STRATEGIES
from core.errors import InputError
from core.studies.sweep import StoredStudy

CONFIDENCE = 0.95
NAMED_POINTS = ((0.0, 0.0), (0.02, 0.01), (0.0, 0.04), (0.02, 0.0), (0.0, 0.02))
"""(τ1, τ2) [s] where the improvement is reported when on the grid (the paper's Sec. 5.3 points)."""
PERMISSIBLE_TAU2 = (0.0, 0.01, 0.04)
"""τ2 [s] at which the permissible τ1 is reported (no delay, the MR damper's, an ordinary damper's)."""


@dataclass(frozen=True, eq=False)
class DelayMap:
    """One strategy at one speed: R (m, n) mean W over seeds and its confidence half width (m, n),
    the reference's mean W_ref and half width, the grids tau1 (m,), tau2 (n,) [s], the number of
    seeds, boundary segments (k, 4) [τ1a, τ2a, τ1b, τ2b] [s] of the mean and of the band's two edges
    (the CONFIDENCE interval of the paired difference R − W_ref, seed by seed: ``_one_map``),
    the same boundary of the mean as polylines (each (k, 2) [τ1, τ2] [s]), the effective area [s²] (of the mean, and of the band's edges: lower, upper), permissible delays
    [s] {"tau1_at_tau2=X": (value, at_least)}, and improvements {(τ1, τ2): fraction}."""

    strategy: str
    speed: float
    tau1: np.ndarray
    tau2: np.ndarray
    R: np.ndarray
    R_half_width: np.ndarray
    W_ref: float
    W_ref_half_width: float
    seeds: int
    failed: int
    boundary: np.ndarray
    band: tuple
    boundary_lines: tuple
    area: float
    area_band: tuple
    permissible: dict
    improvement: dict


def delay_maps(stored: StoredStudy, point: int = 0, direction: str = "lateral") -> list[DelayMap]:
    """A DelayMap for every (strategy, speed) of a stored delay map, W at measuring point ``point``."""
    if stored.definition.get("kind") != "delay-map":
        raise InputError(f"study {stored.definition.get('name')!r} is a {stored.definition.get('kind')}, not a delay map")
    axes = {a["name"]: a["values"] for a in stored.definition["axes"]}
    reference = STRATEGIES.index(stored.definition["reference"])
    v = stored.values
    ok = np.array([s == "ok" for s in stored.status])
    w = v[f"W_{direction}"][:, point]
    w = np.where(ok, w, np.nan)
    tau1, tau2 = np.array(axes["tau1"], dtype=float), np.array(axes["tau2"], dtype=float)
    out = []
    for strategy in axes["strategy"]:
        code = STRATEGIES.index(strategy)
        for speed in axes["speed"]:
            at_speed = np.isclose(v["speed"], speed)
            ref = np.full(len(axes["seed"]), np.nan)
            cube = np.full((len(axes["seed"]), tau1.size, tau2.size), np.nan)
            for s, seed in enumerate(axes["seed"]):
                at_seed = at_speed & (v["seed"] == seed)
                own = np.flatnonzero(at_seed & (v["strategy"] == reference) & (v["tau1"] == 0.0) & (v["tau2"] == 0.0))
                if own.size:
                    ref[s] = w[own[-1]]
                for r in np.flatnonzero(at_seed & (v["strategy"] == code)):
                    i, j = np.flatnonzero(np.isclose(tau1, v["tau1"][r])), np.flatnonzero(np.isclose(tau2, v["tau2"][r]))
                    if i.size and j.size:
                        cube[s, i[0], j[0]] = w[r]
            out.append(_one_map(strategy, float(speed), tau1, tau2, cube, ref, int((~ok[at_speed]).sum())))
    return out


def _mean_and_half_width(samples: np.ndarray, axis: int = 0):
    """Mean over ``axis`` and the half width of its CONFIDENCE interval (Student's t; 0 for one sample)."""
    n = samples.shape[axis]
    mean = np.mean(samples, axis=axis)
    if n < 2:
        return mean, np.zeros_like(mean)
    t = stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1)
    return mean, t * np.std(samples, axis=axis, ddof=1) / math.sqrt(n)


def _one_map(strategy, speed, tau1, tau2, cube, ref, failed) -> DelayMap:
    """cube (seeds, m, n): W of every case; ref (seeds,): the reference's W on each seed (NaN: not run).

    The band is that of the paired difference: a case and its reference run on the same track, so the
    track's own roughness, which moves both W alike, cancels in R − W_ref seed by seed; the interval of
    the mean difference is what says whether the control beats the reference (the two W's own
    intervals, taken as if independent, would be several times wider)."""
    R, hw = _mean_and_half_width(cube)
    known = ~np.isnan(ref)
    w_ref, w_hw = _mean_and_half_width(ref[known]) if known.any() else (math.nan, math.nan)
    w_ref, w_hw = float(w_ref), float(w_hw)
    D = R - w_ref
    if known.all():
        d_mean, d_hw = _mean_and_half_width(cube - ref[:, None, None])
        edges = (d_mean - d_hw, d_mean + d_hw)  # optimistic and pessimistic differences
    else:  # a reference missing on some seed: nothing to pair, the unpaired (wider) band
        edges = (R - hw - (w_ref + w_hw), R + hw - (w_ref - w_hw))
    permissible = {}
    for t2 in PERMISSIBLE_TAU2:
        if tau2[0] <= t2 <= tau2[-1]:
            permissible[f"tau1_at_tau2={t2 * 1e3:g}ms"] = first_zero(tau1, _column_at(D, tau2, t2))
    permissible["tau2_at_tau1=0ms"] = first_zero(tau2, D[0, :])
    improvement = {}
    for t1, t2 in NAMED_POINTS:
        i, j = np.flatnonzero(np.isclose(tau1, t1)), np.flatnonzero(np.isclose(tau2, t2))
        if i.size and j.size:
            improvement[(t1, t2)] = float((w_ref - R[i[0], j[0]]) / w_ref)
    return DelayMap(strategy, speed, tau1, tau2, R, hw, w_ref, w_hw, cube.shape[0], failed,
                    zero_contour(tau1, tau2, D), tuple(zero_contour(tau1, tau2, e) for e in edges),
                    tuple(zero_contour_lines(tau1, tau2, D)),
                    effective_area(tau1, tau2, D), tuple(effective_area(tau1, tau2, e) for e in edges),
                    permissible, improvement)


def _column_at(D: np.ndarray, grid: np.ndarray, value: float) -> np.ndarray:
    """D along τ2 = value (linear between the grid's columns)."""
    j = int(np.clip(np.searchsorted(grid, value) - 1, 0, grid.size - 2)) if grid.size > 1 else 0
    if grid.size == 1 or np.isclose(grid[j], value):
        return D[:, j]
    w = (value - grid[j]) / (grid[j + 1] - grid[j])
    return (1 - w) * D[:, j] + w * D[:, j + 1]


def first_zero(grid: np.ndarray, d: np.ndarray) -> tuple[float, bool]:
    """(where d first reaches zero along ``grid`` from its start, at_least): linear between samples;
    0 where d ≥ 0 at the start (no effective delay at all); the grid's end with at_least True where d
    stays negative; NaN where d is NaN before a crossing."""
    if not d[0] < 0.0:
        return (0.0, False) if d[0] >= 0.0 else (math.nan, False)
    for i in range(grid.size - 1):
        if math.isnan(d[i + 1]):
            return math.nan, False
        if d[i + 1] >= 0.0:
            return float(grid[i] + (grid[i + 1] - grid[i]) * d[i] / (d[i] - d[i + 1])), False
    return float(grid[-1]), True


def zero_contour_lines(x: np.ndarray, y: np.ndarray, f: np.ndarray) -> list[np.ndarray]:
    """The zero contour of the bilinear interpolant of f (len(x), len(y)) as polylines, each (k, 2)
    [x, y] (a closed one repeats its first point at its end): contourpy's serial algorithm, straight
    within a cell; a cell whose corners alternate in sign is split by its centre value (the mean of its
    corners); a cell with a NaN corner has no contour."""
    if x.size < 2 or y.size < 2:
        return []
    generator = contourpy.contour_generator(x, y, np.ma.masked_invalid(np.asarray(f, dtype=float).T),
                                            name="serial", corner_mask=False, line_type=contourpy.LineType.Separate)
    return [np.asarray(line, dtype=float) for line in generator.lines(0.0) if len(line) >= 2]


def zero_contour(x: np.ndarray, y: np.ndarray, f: np.ndarray) -> np.ndarray:
    """The zero contour (``zero_contour_lines``) as segments (k, 4) [xa, ya, xb, yb]."""
    segments = [np.hstack((line[:-1], line[1:])) for line in zero_contour_lines(x, y, f)]
    return np.vstack(segments) if segments else np.zeros((0, 4))


def effective_area(x: np.ndarray, y: np.ndarray, f: np.ndarray, samples: int = 32) -> float:
    """The measure of {f < 0} of the bilinear interpolant of f (len(x), len(y)) over the grid's
    rectangle, each cell sampled at samples × samples cell-centred points [unit of x · unit of y]."""
    u = (np.arange(samples) + 0.5) / samples
    a, b = np.meshgrid(u, u, indexing="ij")
    total = 0.0
    for i in range(x.size - 1):
        for j in range(y.size - 1):
            c00, c10, c01, c11 = f[i, j], f[i + 1, j], f[i, j + 1], f[i + 1, j + 1]
            if any(math.isnan(v) for v in (c00, c10, c01, c11)):
                continue
            values = c00 * (1 - a) * (1 - b) + c10 * a * (1 - b) + c01 * (1 - a) * b + c11 * a * b
            total += np.mean(values < 0.0) * (x[i + 1] - x[i]) * (y[j + 1] - y[j])
    return float(total)
