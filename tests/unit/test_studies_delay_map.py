"""core.studies.delay_map against closed forms: the zero contour, area and first crossing of fields whose
bilinear interpolant is exact, and the derived results of a synthetic stored delay map."""

from __future__ import annotations

import json

import numpy as np
import pytest

from core.control import STRATEGIES
from core.studies.delay_map import delay_maps, effective_area, first_zero, zero_contour, zero_contour_lines
from core.studies.sweep import StoredStudy

T = np.linspace(0.0, 0.2, 21)  # 0–200 ms in 10 ms


def test_the_zero_contour_of_a_linear_field_lies_on_its_line():
    # f = τ1 + 2 τ2 − 0.2: linear, so the bilinear interpolant is exact and every contour point is on the line
    f = T[:, None] + 2 * T[None, :] - 0.2
    segments = zero_contour(T, T, f)
    assert len(segments) >= 10
    for xa, ya, xb, yb in segments:
        assert xa + 2 * ya == pytest.approx(0.2, abs=1e-12)
        assert xb + 2 * yb == pytest.approx(0.2, abs=1e-12)


def test_the_zero_contour_of_a_cone_is_one_closed_line_on_its_circle():
    # D = |τ − (0.1, 0.1)| − 0.05 s: the circle of radius 50 ms about the grid's centre. The bilinear
    # interpolant of the cone departs from it by at most about h² / (8 r) = (10 ms)² / 400 ms = 0.25 ms
    # between grid points, so every contour point lies within 0.5 ms of the circle; the region D < 0 is
    # its disc, π r² = 7.854e-3 s², to the same order (a 1 % band: 2 π r · 0.25 ms / π r² = 1 %).
    D = np.hypot(T[:, None] - 0.1, T[None, :] - 0.1) - 0.05
    (line,) = zero_contour_lines(T, T, D)
    assert np.allclose(line[0], line[-1])  # closed
    assert np.abs(np.hypot(line[:, 0] - 0.1, line[:, 1] - 0.1) - 0.05).max() < 5e-4
    assert len(line) > 20
    assert effective_area(T, T, D) == pytest.approx(np.pi * 0.05 ** 2, rel=0.01)
    # the segments are the polyline's consecutive pairs
    assert zero_contour(T, T, D).shape == (len(line) - 1, 4)


def test_a_saddle_cell_keeps_the_centres_side_connected():
    # corners +1 at (0, 0), (1, 1), −1 at (1, 0), (0, 1), plus c: the centre value is c, so for c > 0 the
    # positive corners connect through the centre and the two lines cut off the negative corners
    x = np.array([0.0, 1.0])
    for c in (0.2, -0.2):
        lines = zero_contour_lines(x, x, np.array([[1.0, -1.0], [-1.0, 1.0]]) + c)
        assert len(lines) == 2
        corners = {(1, 0), (0, 1)} if c > 0 else {(0, 0), (1, 1)}
        cut = {min(corners, key=lambda k: np.hypot(*(line.mean(axis=0) - k))) for line in lines}
        assert cut == corners


def test_a_grid_without_a_sign_change_or_with_nan_cells_has_no_contour_there():
    assert zero_contour_lines(T, T, np.ones((21, 21))) == []
    f = T[:, None] + 2 * T[None, :] - 0.2
    f[:, :] = np.where(T[None, :] > 0.05, np.nan, f)  # only τ2 ≤ 50 ms known
    for line in zero_contour_lines(T, T, f):
        assert line[:, 1].max() <= 0.05 + 1e-12


def test_the_effective_area_of_a_linear_field_is_its_triangle():
    # {τ1 + 2 τ2 < 0.2}: the triangle of legs 0.2 and 0.1, area 0.01 s²; 32 × 32 samples per cell make
    # the cells the line cuts exact to about a cell's area / 32 (4e-4 / 32 · 20 cells ≈ 2.5e-4 relative)
    f = T[:, None] + 2 * T[None, :] - 0.2
    assert effective_area(T, T, f) == pytest.approx(0.01, rel=2e-3)
    assert effective_area(T, T, -np.ones((21, 21))) == pytest.approx(0.04)


def test_first_zero_is_the_linear_crossing_and_says_when_there_is_none():
    assert first_zero(T, T - 0.137) == (pytest.approx(0.137), False)
    assert first_zero(T, T - 0.5) == (0.2, True)
    assert first_zero(T, T + 0.01) == (0.0, False)


def test_a_synthetic_delay_map_gives_its_permissible_delays_and_improvements():
    # W = W_ref · (0.8 + 2 τ1 + τ2) [τ in s]: the boundary is 2 τ1 + τ2 = 0.2, so the permissible τ1 at
    # τ2 = 0, 10, 40 ms is 100, 95, 80 ms, the permissible τ2 at τ1 = 0 is 200 ms (the grid's end, reached
    # exactly), the area 0.01 s², the improvement at (0, 0) 20 % and at (20, 10) ms 20 − 5 = 15 %
    w_ref = 2.4
    rows = [(STRATEGIES.index("passive"), 0.0, 0.0, w_ref)]
    rows += [(STRATEGIES.index("sh-add"), t1, t2, w_ref * (0.8 + 2 * t1 + t2)) for t1 in T for t2 in T]
    rows = np.array(rows)
    n = rows.shape[0]
    values = {"strategy": rows[:, 0], "speed": np.full(n, 250 / 3.6), "seed": np.ones(n), "tau1": rows[:, 1],
              "tau2": rows[:, 2], "W_lateral": np.repeat(rows[:, 3:4], 3, axis=1), "W_vertical": np.ones((n, 3))}
    definition = {"name": "s", "kind": "delay-map", "reference": "passive",
                  "axes": [{"name": "strategy", "values": ["sh-add"]}, {"name": "speed", "values": [250 / 3.6]},
                           {"name": "seed", "values": [1]}, {"name": "tau1", "values": T.tolist()},
                           {"name": "tau2", "values": T.tolist()}]}
    stored = StoredStudy(json.loads(json.dumps(definition)), tuple(str(i) for i in range(n)), ("ok",) * n, values)
    (m,) = delay_maps(stored)
    assert m.W_ref == pytest.approx(w_ref)
    assert m.permissible["tau1_at_tau2=0ms"] == (pytest.approx(0.1), False)
    assert m.permissible["tau1_at_tau2=10ms"] == (pytest.approx(0.095), False)
    assert m.permissible["tau1_at_tau2=40ms"] == (pytest.approx(0.08), False)
    assert m.permissible["tau2_at_tau1=0ms"][0] == pytest.approx(0.2)
    assert m.area == pytest.approx(0.01, rel=2e-3)
    assert m.improvement[(0.0, 0.0)] == pytest.approx(0.2)
    assert m.improvement[(0.02, 0.01)] == pytest.approx(0.15)


def _seeded_map(w_of_seed, ref_of_seed, seeds=(1, 2, 3, 4)):
    """A stored SH-ADD delay map over T × T on several seeds: W(seed, τ1, τ2) and the reference's W(seed)."""
    rows = []
    for seed in seeds:
        rows.append((STRATEGIES.index("passive"), seed, 0.0, 0.0, ref_of_seed(seed)))
        rows += [(STRATEGIES.index("sh-add"), seed, t1, t2, w_of_seed(seed, t1, t2)) for t1 in T for t2 in T]
    rows = np.array(rows)
    n = rows.shape[0]
    values = {"strategy": rows[:, 0], "speed": np.full(n, 300 / 3.6), "seed": rows[:, 1], "tau1": rows[:, 2],
              "tau2": rows[:, 3], "W_lateral": np.repeat(rows[:, 4:5], 3, axis=1), "W_vertical": np.ones((n, 3))}
    definition = {"name": "s", "kind": "delay-map", "reference": "passive",
                  "axes": [{"name": "strategy", "values": ["sh-add"]}, {"name": "speed", "values": [300 / 3.6]},
                           {"name": "seed", "values": list(seeds)}, {"name": "tau1", "values": T.tolist()},
                           {"name": "tau2", "values": T.tolist()}]}
    (m,) = delay_maps(StoredStudy(definition, tuple(str(i) for i in range(n)), ("ok",) * n, values))
    return m


def test_the_seed_band_is_that_of_the_paired_difference():
    # each seed's track makes every W on it rougher by the same c_s (W and the reference alike: common
    # random numbers), so the difference R − W_ref is the same on every seed: its band has no width and
    # its edges are the mean's boundary, 2 τ1 + τ2 = 0.2 s (area 0.01 s²), though W itself spreads by
    # ±0.3 between seeds (its own interval, R_half_width, is wide)
    rough = {1: 0.0, 2: 0.3, 3: -0.2, 4: 0.25}
    m = _seeded_map(lambda s, t1, t2: 2.0 * (0.8 + 2 * t1 + t2) + rough[s], lambda s: 2.0 + rough[s])
    assert m.area == pytest.approx(0.01, rel=2e-3)
    assert m.area_band == (pytest.approx(m.area, rel=1e-9), pytest.approx(m.area, rel=1e-9))
    assert m.R_half_width.min() > 0.2 and m.W_ref_half_width > 0.2
    # a difference that does vary from seed to seed, by ±d: D_s = 2 (2 τ1 + τ2 − 0.2) + d_s, so the band's
    # edges, where D̄ ∓ h = 0 with h = t·sd(d)/√n (Student's t, 3 degrees of freedom), are the lines
    # 2 τ1 + τ2 = c = 0.2 ± h/2; {2 τ1 + τ2 < c} within the grid is the triangle c²/4, less the corner
    # with τ2 beyond 0.2 s, (c − 0.2)²/4, when c > 0.2
    from scipy import stats
    d = {1: 0.05, 2: -0.05, 3: 0.05, 4: -0.05}
    m = _seeded_map(lambda s, t1, t2: 2.0 * (0.8 + 2 * t1 + t2) + rough[s] + d[s], lambda s: 2.0 + rough[s])
    h = stats.t.ppf(0.975, 3) * np.std(list(d.values()), ddof=1) / 2.0
    for area, c in zip(m.area_band, (0.2 + h / 2, 0.2 - h / 2)):
        expected = (c * c - max(c - 0.2, 0.0) ** 2) / 4.0
        assert area == pytest.approx(expected, rel=5e-3)
