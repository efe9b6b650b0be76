"""core.damper.held: the held-control form of Bouc–Wen against core.damper.bouc_wen's own force and its
displacement-stepped hysteresis (a second method: z integrated in x instead of in time)."""

from __future__ import annotations

import dataclasses

import numpy as np

from core.damper.bouc_wen import BoucWenDamper, bouc_wen_force, compile_damper, hysteresis_advance
from core.damper.held import (N_HELD, RELAXATION_CELLS, held_coefficients, held_force_and_rate, relaxation_rates,
                              relaxation_table)

PAPER = BoucWenDamper.paper()
TABLE = relaxation_table(PAPER)


def test_the_held_force_is_eq_16_at_that_control():
    params = compile_damper(BoucWenDamper.paper())
    rng = np.random.default_rng(3)
    row = np.zeros(N_HELD)
    for current in (0.0, 0.7, 2.5, 3.0):  # 3 A is clipped to 2.5 A by both
        held_coefficients(current, params, TABLE, row[None], 0)
        for x, v, z in rng.normal(size=(50, 3)) * [0.01, 0.1, 3e-4]:
            np.testing.assert_allclose(held_force_and_rate(x, v, z, row[None], 0)[0], bouc_wen_force(x, v, z, current, params),
                                       rtol=1e-12, atol=1e-9)


def test_the_hysteresis_rate_integrated_in_time_follows_the_displacement_stepped_model():
    # a 10 mm, 1 Hz sine stroke at 1.5 A: ż = ẋ·g(z) by RK4 in time (10 µs steps) against
    # hysteresis_advance along the same displacement increments (RK4 in x, its own sub-steps)
    params = compile_damper(BoucWenDamper.paper())
    row = np.zeros(N_HELD)
    held_coefficients(1.5, params, TABLE, row[None], 0)
    h, w = 1e-5, 2 * np.pi
    t = np.arange(0, 2.0, h)
    x = 0.01 * np.sin(w * t)
    z_time, z_space = 0.0, 0.0
    worst = 0.0
    for k in range(t.size - 1):
        def rate(tk, z):
            return held_force_and_rate(0.0, 0.01 * w * np.cos(w * tk), z, row[None], 0)[1]
        k1 = rate(t[k], z_time)
        k2 = rate(t[k] + h / 2, z_time + h / 2 * k1)
        k3 = rate(t[k] + h / 2, z_time + h / 2 * k2)
        k4 = rate(t[k] + h, z_time + h * k3)
        z_time += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        z_space = hysteresis_advance(z_space, x[k + 1] - x[k], 1.5, params)
        worst = max(worst, abs(z_time - z_space))
    z_max = abs(z_space)
    assert z_max > 1e-4  # the loop saturates (z_max ≈ 0.5 mm at 1.5 A)
    assert worst < 1e-3 * z_max


def test_the_relaxation_rate_is_the_derivative_of_the_hysteresis_rate_on_its_branch():
    # reference: a central difference of ż in z (a second method) at the branch z_b, where ż = 0:
    # |z_b·scale|^n = A/|β ± γ|; it is proportional to |v| and the same for any z of that sign of v·z
    params = compile_damper(PAPER)
    row = np.zeros(N_HELD)
    for current in (0.0, 1.0, 2.5):   # n = 0.76, 1.63, 5.45
        held_coefficients(current, params, TABLE, row[None], 0)
        gamma, beta, a, n, scale = row[5:10]
        rates = relaxation_rates(current, params)
        for shape, loading, rate in ((beta + gamma, True, rates[0]), (beta - gamma, False, rates[1])):
            z_branch = (a / abs(shape)) ** (1.0 / n) / scale
            for v in (0.05, -0.3, 1.0):
                z = z_branch * np.sign(v) * (1.0 if loading else -1.0)
                dz = 1e-5 * z_branch
                slope = (held_force_and_rate(0.0, v, z + dz, row[None], 0)[1]
                         - held_force_and_rate(0.0, v, z - dz, row[None], 0)[1]) / (2 * dz)
                # the difference's truncation (dz/z)²·n³/6 < 1e-8; its rounding a few eps·|v·A|/dz
                np.testing.assert_allclose(abs(v) * rate, abs(slope), rtol=1e-6)
                # the held row carries the cell's bound (next test), in proportion to |v| at any z of the sign
                held_rate = held_force_and_rate(0.0, v, z, row[None], 0)[2]
                assert held_rate == held_force_and_rate(0.0, v, 0.3 * z, row[None], 0)[2] == abs(v) * row[10 if loading else 11]
        np.testing.assert_allclose(rates[0], n * a / ((a / (beta + gamma)) ** (1.0 / n) / scale), rtol=1e-12)
    # the figure quoted in core.damper.held and core.sim.run: 2.5 A, 1 m/s
    assert 8.4e3 < relaxation_rates(2.5, params)[0] < 8.6e3


def test_the_held_relaxation_rate_bounds_the_rate_over_its_cell():
    # reference: relaxation_rates on a grid 50 times finer than the table's sampling. The held rate
    # (the cell's largest) is never below the rate at the current (to the sampling: the rates are
    # smooth, so a maximum between two samples exceeds them by a second-order amount, < 1e-4 here),
    # and it is no more than the cell's rise above it (the paper damper's rates change by up to 4.8 % over a cell)
    params = compile_damper(PAPER)
    row = np.zeros(N_HELD)
    worst_low, worst_high = 0.0, 0.0
    for current in np.linspace(PAPER.control_min, PAPER.control_max, RELAXATION_CELLS * 8 * 50 + 1):
        held_coefficients(current, params, TABLE, row[None], 0)
        for held, exact in zip(row[10:12], relaxation_rates(current, params)):
            worst_low = max(worst_low, (exact - held) / exact)
            worst_high = max(worst_high, (held - exact) / exact)
    assert worst_low < 1e-4
    assert worst_high < 0.06


def test_the_relaxation_bound_includes_a_laws_breakpoint_inside_a_cell():
    # a table law for n with its peak at a breakpoint (1.01 A) inside a cell (0.977–1.016 A): the
    # rate's largest over that cell is there, not at a sampled point; reference: relaxation_rates at
    # the breakpoint itself
    from core.damper.laws import CurrentLaw

    damper = dataclasses.replace(PAPER, n=CurrentLaw.table((0.0, 1.01, 2.5), (0.8, 3.0, 1.0)))
    params, table = compile_damper(damper), relaxation_table(damper)
    row = np.zeros((1, N_HELD))
    held_coefficients(1.01, params, table, row, 0)
    exact = relaxation_rates(1.01, params)
    assert row[0, 10] >= exact[0] and row[0, 11] >= exact[1]
    # and at the cell's ends the rate is lower (so the sampled points alone would miss the peak)
    for end in (2.5 * 25 / RELAXATION_CELLS, 2.5 * 26 / RELAXATION_CELLS):
        assert max(relaxation_rates(end, params)) < max(exact)
