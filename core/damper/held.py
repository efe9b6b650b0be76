"""The Bouc–Wen damper (core.damper.bouc_wen, eqs. 16–17) at a held control: its coefficients evaluated
once per control sample and the force and hysteresis rate the vehicle's right-hand side reads.

A vehicle simulation holds the current between controller samples, so the laws in the current
(exponentials, powers) are evaluated once per sample, not at every rhs call; the hysteresis z [m] is a
state of the vehicle, integrated by the vehicle's own scheme (with substeps where it relaxes fast) with ż = ẋ·g(z) (eq. 17 divided by |ẋ|:
dz/dx is dimensionless, so the model's length unit enters only through |z·scale|^n).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from core.damper.bouc_wen import (LAW_NAMES, P_F0, P_LENGTH_SCALE, P_UMAX, P_UMIN, BoucWenDamper, _law, clip_control,
                                  compile_damper)

HELD_COLUMNS = ("c0", "k0", "k0_x0", "alpha", "f0", "gamma", "beta", "A", "n", "scale", "relax_loading",
                "relax_unloading")
"""One row per damper: c0 [N s/m], k0 [N/m], k0·x0 [N], α [N/m], f0 [N] in SI; γ, β [unit^-n], A [-], n [-]
as the laws give them in the model's units; scale = model length units per metre; the relaxation rate
of z onto its branch per unit stroke velocity [1/m] (``held_force_and_rate``) when v·z > 0 and when
v·z ≤ 0, as bounded over the control's cell (``relaxation_table``)."""
N_HELD = len(HELD_COLUMNS)
RELAXATION_CELLS = 64
_CELL_SAMPLES = 8


@njit(cache=True, nogil=True)
def held_coefficients(I, params, relaxation, held, i):
    """Fill row i of ``held`` (n, N_HELD) with the coefficients of eqs. (16)–(17) at control I
    (clipped); params: core.damper.bouc_wen.compile_damper, relaxation: its ``relaxation_table``.
    (A row index, not a row: a row view would cost the time loop a reference count at every
    controller sample.)

    The relaxation rates only size the integrator's substeps (core.sim.run), so they are the table's
    largest over the control's cell instead of the rate at I itself: two powers fewer per damper and
    sample (a third of this function's time), at the price of a rate up to a cell's variation high."""
    u = clip_control(I, params)
    s = params[P_LENGTH_SCALE]
    held[i, 0] = _law(params, 1, u) * s
    k0 = _law(params, 2, u)
    held[i, 1] = k0 * s
    held[i, 2] = k0 * _law(params, 7, u)
    held[i, 3] = _law(params, 0, u) * s
    held[i, 4] = params[P_F0]
    held[i, 5], held[i, 6] = _law(params, 3, u), _law(params, 4, u)
    held[i, 7], held[i, 8] = _law(params, 5, u), _law(params, 6, u)
    held[i, 9] = s
    cell = _cell(u, params)
    held[i, 10], held[i, 11] = relaxation[0, cell], relaxation[1, cell]


@njit(cache=True, nogil=True, inline="always")
def _cell(u, params):
    """The cell of ``relaxation_table`` that holds control u (the range in RELAXATION_CELLS equal cells)."""
    low, high = params[P_UMIN], params[P_UMAX]
    cell = int((u - low) / (high - low) * RELAXATION_CELLS)
    return min(max(cell, 0), RELAXATION_CELLS - 1)


@njit(cache=True, nogil=True)
def relaxation_rates(I, params):
    """The relaxation rates per unit stroke velocity [1/m] at control I (clipped), when v·z > 0 and when
    v·z ≤ 0 (``_relaxation`` with the shapes β + γ and β − γ)."""
    u = clip_control(I, params)
    gamma, beta, a, n = _law(params, 3, u), _law(params, 4, u), _law(params, 5, u), _law(params, 6, u)
    s = params[P_LENGTH_SCALE]
    return _relaxation(beta + gamma, a, n, s), _relaxation(beta - gamma, a, n, s)


def relaxation_table(damper: BoucWenDamper) -> np.ndarray:
    """(2, RELAXATION_CELLS) [1/m]: for each of RELAXATION_CELLS equal cells of ``damper``'s control
    range, the largest ``relaxation_rates`` (row 0 loading, row 1 unloading) at its two ends, the
    _CELL_SAMPLES − 1 points between and the laws' breakpoints inside it. The rates are smooth between
    breakpoints, so that is their largest over the cell to within the sampling (checked on a dense
    grid in tests/unit/test_damper_held.py)."""
    params = compile_damper(damper)
    edges = np.linspace(damper.control_min, damper.control_max, RELAXATION_CELLS + 1)
    kinks = np.array([b for name in LAW_NAMES for b in getattr(damper, name).breakpoints()])
    table = np.zeros((2, RELAXATION_CELLS))
    for cell, (low, high) in enumerate(zip(edges[:-1], edges[1:])):
        inside = kinks[(kinks > low) & (kinks < high)]
        for u in np.concatenate([np.linspace(low, high, _CELL_SAMPLES + 1), inside]):
            table[:, cell] = np.maximum(table[:, cell], relaxation_rates(float(u), params))
    return table


@njit(cache=True, nogil=True, inline="always")
def _relaxation(shape, a, n, scale):
    """|∂ż/∂z| per unit |v| [1/m] of ż = v·(A − shape·|z·scale|^n) where |z·scale|^n = A/|shape| (for
    shape > 0 the branch ż = 0): n·A/|z_branch| = n·A·scale·(|shape|/A)^(1/n); 0 where A or shape is 0."""
    if a <= 0.0 or shape == 0.0:
        return 0.0
    return n * a * scale * (abs(shape) / a) ** (1.0 / n)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def held_force(x, v, z, held, i):
    """F [N] of eq. (16) alone (``held_force_and_rate``'s first value, without the power its rate needs)."""
    return held[i, 0] * v + held[i, 1] * x - held[i, 2] + held[i, 3] * z + held[i, 4]


@njit(cache=True, nogil=True, error_model="numpy")
def held_force_and_rate(x, v, z, held, i):
    """(F [N], dz/dt [m/s], relaxation [1/s]) at displacement x [m], velocity v [m/s], state z [m] with
    the coefficients in row i of ``held`` (``held_coefficients``): F = c0·v + k0·x − k0·x0 + α·z + f0
    (eq. 16) and ż = v·(A − (β + γ·sgn(v·z))·|z·scale|^n) (eq. 17); F > 0 resists extension.

    The relaxation is how fast z is drawn onto its branch at this stroke velocity: |∂ż/∂z| where
    ż = 0, |v|·n·A/|z_branch|, the eigenvalue an explicit scheme must resolve (core.sim.run splits
    its steps by it). It is taken on the branch, not at z itself: for n < 1 (the paper's damper at
    0 A) ∂ż/∂z is unbounded at z = 0, where the term it belongs to vanishes and limits nothing. At
    2.5 A on the paper's damper it is about 8.5e3 1/s per m/s of stroke velocity.
    """
    force = held_force(x, v, z, held, i)
    loading = v * z > 0.0
    sign = 1.0 if loading else -1.0
    rate = v * (held[i, 7] - (held[i, 6] + held[i, 5] * sign) * abs(z * held[i, 9]) ** held[i, 8])
    return force, rate, abs(v) * (held[i, 10] if loading else held[i, 11])
