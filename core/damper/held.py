"""The Bouc–Wen damper (core.damper.bouc_wen, eqs. 16–17) at a held control: its coefficients evaluated
once per control sample and the force and hysteresis rate the vehicle's right-hand side reads.

A vehicle simulation holds the current between controller samples, so the laws in the current
(exponentials, powers) are evaluated once per sample, not at every rhs call; the hysteresis z [m] is a
state of the vehicle, integrated by the vehicle's own scheme (with substeps where it relaxes fast) with ż = ẋ·g(z) (eq. 17 divided by |ẋ|:
dz/dx is dimensionless, so the model's length unit enters only through |z·scale|^n).
"""

from __future__ import annotations

from numba import njit

from core.damper.bouc_wen import P_F0, P_LENGTH_SCALE, _law, clip_control

HELD_COLUMNS = ("c0", "k0", "k0_x0", "alpha", "f0", "gamma", "beta", "A", "n", "scale", "relax_loading",
                "relax_unloading")
"""One row per damper: c0 [N s/m], k0 [N/m], k0·x0 [N], α [N/m], f0 [N] in SI; γ, β [unit^-n], A [-], n [-]
as the laws give them in the model's units; scale = model length units per metre; the relaxation rate
of z onto its branch per unit stroke velocity [1/m] (``held_force_and_rate``) when v·z > 0 and when
v·z ≤ 0."""
N_HELD = len(HELD_COLUMNS)


@njit(cache=True, nogil=True)
def held_coefficients(I, params, row):
    """Fill ``row`` (N_HELD,) with the coefficients of eqs. (16)–(17) at control I (clipped);
    params: core.damper.bouc_wen.compile_damper."""
    u = clip_control(I, params)
    s = params[P_LENGTH_SCALE]
    row[0] = _law(params, 1, u) * s
    row[1] = _law(params, 2, u) * s
    row[2] = _law(params, 2, u) * _law(params, 7, u)
    row[3] = _law(params, 0, u) * s
    row[4] = params[P_F0]
    row[5], row[6] = _law(params, 3, u), _law(params, 4, u)
    row[7], row[8] = _law(params, 5, u), _law(params, 6, u)
    row[9] = s
    row[10] = _relaxation(row[6] + row[5], row[7], row[8], s)
    row[11] = _relaxation(row[6] - row[5], row[7], row[8], s)


@njit(cache=True, nogil=True)
def _relaxation(shape, a, n, scale):
    """|∂ż/∂z| per unit |v| [1/m] of ż = v·(A − shape·|z·scale|^n) where |z·scale|^n = A/|shape| (for
    shape > 0 the branch ż = 0): n·A/|z_branch| = n·A·scale·(|shape|/A)^(1/n); 0 where A or shape is 0."""
    if a <= 0.0 or shape == 0.0:
        return 0.0
    return n * a * scale * (abs(shape) / a) ** (1.0 / n)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def held_force(x, v, z, row):
    """F [N] of eq. (16) alone (``held_force_and_rate``'s first value, without the power its rate needs)."""
    return row[0] * v + row[1] * x - row[2] + row[3] * z + row[4]


@njit(cache=True, nogil=True, error_model="numpy")
def held_force_and_rate(x, v, z, row):
    """(F [N], dz/dt [m/s], relaxation [1/s]) at displacement x [m], velocity v [m/s], state z [m] with
    the coefficients ``row`` of ``held_coefficients``: F = c0·v + k0·x − k0·x0 + α·z + f0 (eq. 16) and
    ż = v·(A − (β + γ·sgn(v·z))·|z·scale|^n) (eq. 17); F > 0 resists extension.

    The relaxation is how fast z is drawn onto its branch at this stroke velocity: |∂ż/∂z| where
    ż = 0, |v|·n·A/|z_branch|, the eigenvalue an explicit scheme must resolve (core.sim.run splits
    its steps by it). It is taken on the branch, not at z itself: for n < 1 (the paper's damper at
    0 A) ∂ż/∂z is unbounded at z = 0, where the term it belongs to vanishes and limits nothing. At
    2.5 A on the paper's damper it is about 8.5e3 1/s per m/s of stroke velocity.
    """
    force = held_force(x, v, z, row)
    loading = v * z > 0.0
    sign = 1.0 if loading else -1.0
    rate = v * (row[7] - (row[6] + row[5] * sign) * abs(z * row[9]) ** row[8])
    return force, rate, abs(v) * (row[10] if loading else row[11])
