"""Bouc–Wen forward model of an MR damper, eqs. (16)–(17) of the paper.

    F  = c0 ẋ + k0 (x − x0) + α z + f0                                  (16)
    ż  = −γ |ẋ| z |z|^(n−1) − β ẋ |z|^n + A ẋ                          (17)

x is the relative displacement of the damper's heads (extension positive, m),
ẋ its rate (m/s), F the damper force in the same sense (N; positive when the
damper resists extension), z the hysteresis displacement (m). Every parameter
is a law in the control signal u (coil current I [A], or voltage [V] for a
voltage-driven damper), clipped to the control range.

The parameters are given in the damper's *model units*: length in
``length_unit`` (the paper's eq. (18) works in mm and mm/s, force in N — see
the errata), so α, k0 are N/unit, c0 N·s/unit, x0 in units, γ and β in
unit^(−n); A is dimensionless. The kernels take SI inputs and convert.

Why the step is stable: ż = ẋ g(z) with g(z) = A − (β + γ sgn(ẋ z))|z|^n, so
in the space of the displacement the state obeys dz/dx = g(z), independent of
the rate (Bouc–Wen is rate-independent). The stiff part is the attraction to
z_max = (A/(β+γ))^(1/n) with rate |g'(z_max)| = n A / z_max per length; on
|z| ≤ z_max the speed is |g| ≤ A (1 + |γ−β|/(β+γ)). A displacement step Δx
is split into m RK4 sub-steps with |Δx|/m · R ≤ 1/2,
R = A max(n, 1 + |γ−β|/(β+γ)) / z_max: each sub-step sees the attraction with
h·|g'| ≤ 1/2, where RK4's amplification lies in (0, 1) (no overshoot, no
oscillation), and moves z by at most z_max/2, whatever Δx = ẋ·dt the vehicle
step gives. A step longer than the saturation length (below) is cut to it, so
the work per step is bounded too. When a drop of the control leaves z outside
the new bound, the flow brings |z| back down; sub-steps sized from the local
rate R (|z|/z_max)^n follow it until z is inside. (With β > γ and |z| above
(A/(β−γ))^(1/n) the exact flow runs away when the motion drives |z| up; the
state is then put on the bound instead, as if the control had been the new one
all along.) tests/unit/test_damper_bouc_wen.py checks the bound |z| ≤ z_max
and the convergence to a fine reference.

Compiled layout (``compile_damper``), float64:
    [0] model length units per metre   [1] u_min   [2] u_max   [3] coil lag τ [s]
    [4] f0 [N]   [5..12] offsets of the laws of α, c0, k0, γ, β, A, n, x0
    [13..] the law blocks of core.damper.laws
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numba import njit

from core.damper.laws import CurrentLaw, compile_law, law_value
from core.errors import InputError
from core.params import check_ranges, param

LAW_NAMES = ("alpha", "c0", "k0", "gamma", "beta", "A", "n", "x0")
LENGTH_UNITS = {"mm": 1e3, "cm": 1e2, "m": 1.0}
CONTROL_KINDS = {"current": "A", "voltage": "V"}

P_LENGTH_SCALE, P_UMIN, P_UMAX, P_LAG, P_F0, P_LAWS = 0, 1, 2, 3, 4, 5
_HEADER = P_LAWS + len(LAW_NAMES)
_KAPPA = 0.5          # sub-step size times the local rate R (see the module docstring)
_SATURATION_E_FOLDS = 40.0   # e^-40 < 2^-53: the approach to z_max is complete to rounding


@dataclass(frozen=True)
class BoucWenDamper:
    """An MR damper described by Bouc–Wen laws in the control signal.

    The default is the paper's identified damper, eq. (18) (``paper()``).
    Laws are in model units (``length_unit``; see the module docstring).
    ``control_kind`` says whether u is the coil current [A] or the coil
    voltage [V]; ``control_min``/``control_max`` is its range (u is clipped to
    it). ``coil_lag`` is the time constant of a first-order lag between the
    commanded and the effective control signal (0: none). ``f0`` is a force
    offset [N] (e.g. the gas spring of a rig damper).
    """

    alpha: CurrentLaw = CurrentLaw.linear(2.21e3, 31.58)
    c0: CurrentLaw = CurrentLaw.linear(5.62, 7.21)
    k0: CurrentLaw = CurrentLaw.constant(0.92)
    gamma: CurrentLaw = CurrentLaw.exponential(1.14, 0.026, 6.90, 2.13e-5)
    beta: CurrentLaw = CurrentLaw.constant(2.01e-3)
    A: CurrentLaw = CurrentLaw.constant(1.08)
    n: CurrentLaw = CurrentLaw.exponential(0.34, 0.95, 0.42, 0.58)
    x0: CurrentLaw = CurrentLaw.constant(0.59)
    length_unit: str = "mm"
    control_kind: str = "current"
    control_min: float = param(0.0, "A", -1e3, 1e3, doc="lowest control signal (A, or V for voltage)",
                               label="control min")
    control_max: float = param(2.5, "A", -1e3, 1e3,
                               doc="highest control signal (A, or V for voltage)", label="control max")
    coil_lag: float = param(0.0, "s", 0.0, 10.0, doc="first-order coil lag time constant, 0 = none",
                            label="coil lag", display_unit="ms")
    f0: float = param(0.0, "N", -1e6, 1e6, doc="force offset", label="force offset")

    def __post_init__(self):
        check_ranges(self)
        if self.length_unit not in LENGTH_UNITS:
            raise InputError(f"BoucWenDamper.length_unit {self.length_unit!r} must be one of "
                             f"{', '.join(LENGTH_UNITS)}")
        if self.control_kind not in CONTROL_KINDS:
            raise InputError(f"BoucWenDamper.control_kind {self.control_kind!r} must be 'current' or 'voltage'")
        if not self.control_max > self.control_min:
            raise InputError("BoucWenDamper: control_max must be greater than control_min")
        for name in LAW_NAMES:
            if not isinstance(getattr(self, name), CurrentLaw):
                raise InputError(f"BoucWenDamper.{name} must be a CurrentLaw")
        self._check_hysteresis_laws()

    def _check_hysteresis_laws(self):
        """A > 0, n > 0, γ > 0 and β + γ > 0 over the control range keep z bounded."""
        u = self.control_samples()
        a, n, gamma = self.A.value(u), self.n.value(u), self.gamma.value(u)
        s = self.beta.value(u) + gamma
        for name, values in (("A", a), ("n", n), ("gamma", gamma), ("beta + gamma", s)):
            bad = np.flatnonzero(~(values > 0))
            if bad.size:
                raise InputError(f"BoucWenDamper: {name} must be > 0 over the control range; "
                                 f"it is {values[bad[0]]:g} at u = {u[bad[0]]:g}")

    def control_samples(self, count: int = 101) -> np.ndarray:
        """``count`` control values spanning the range, plus the laws' breakpoints inside it."""
        u = np.linspace(self.control_min, self.control_max, count)
        kinks = [b for name in LAW_NAMES for b in getattr(self, name).breakpoints()
                 if self.control_min < b < self.control_max]
        return np.unique(np.concatenate([u, kinks]))

    @classmethod
    def paper(cls) -> "BoucWenDamper":
        """The paper's damper, eq. (18): x in mm, ẋ in mm/s, F in N, I in A, 0–2.5 A."""
        return cls()

    def parameters_at(self, u: float) -> dict[str, float]:
        """The Bouc–Wen parameters (model units) at control value ``u`` (clipped)."""
        uc = min(max(float(u), self.control_min), self.control_max)
        return {name: float(getattr(self, name).value(uc)) for name in LAW_NAMES}

    def laws(self) -> dict[str, CurrentLaw]:
        """The eight laws by name."""
        return {name: getattr(self, name) for name in LAW_NAMES}

    def control_unit(self) -> str:
        """'A' or 'V'."""
        return CONTROL_KINDS[self.control_kind]


def damper_field_names() -> tuple[str, ...]:
    """The field names of BoucWenDamper in order (for front ends)."""
    return tuple(f.name for f in fields(BoucWenDamper))


def compile_damper(desc: BoucWenDamper) -> np.ndarray:
    """The flat float64 parameter array of ``desc`` the kernels read (layout in the module docstring)."""
    blocks = [compile_law(getattr(desc, name)) for name in LAW_NAMES]
    header = np.zeros(_HEADER)
    header[P_LENGTH_SCALE] = LENGTH_UNITS[desc.length_unit]
    header[P_UMIN], header[P_UMAX] = desc.control_min, desc.control_max
    header[P_LAG], header[P_F0] = desc.coil_lag, desc.f0
    offset = _HEADER
    for i, block in enumerate(blocks):
        header[P_LAWS + i] = offset
        offset += block.size
    return np.concatenate([header, *blocks])


@njit(cache=True, nogil=True, inline="always")
def clip_control(u, params):
    """``u`` clipped to the damper's control range."""
    return min(max(u, params[P_UMIN]), params[P_UMAX])


@njit(cache=True, nogil=True, inline="always")
def _law(params, index, u):
    return law_value(params, int(params[P_LAWS + index]), u)


@njit(cache=True, nogil=True)
def bouc_wen_force(x, v, z, I, params):
    """Damper force F [N], eq. (16), at displacement x [m], velocity v [m/s], state z [m], control I."""
    u = clip_control(I, params)
    s = params[P_LENGTH_SCALE]
    return (_law(params, 1, u) * v * s + _law(params, 2, u) * (x * s - _law(params, 7, u))
            + _law(params, 0, u) * z * s + params[P_F0])


@njit(cache=True, nogil=True)
def z_bound(I, params):
    """The analytic bound z_max = (A/(β+γ))^(1/n) [m] at control I."""
    u = clip_control(I, params)
    a, n = _law(params, 5, u), _law(params, 6, u)
    return (a / (_law(params, 4, u) + _law(params, 3, u))) ** (1.0 / n) / params[P_LENGTH_SCALE]


@njit(cache=True, nogil=True)
def _dz_dx(z, sign_dx, a, beta, gamma, n):
    """dz/dx of eq. (17) in model units, for motion in the direction ``sign_dx``."""
    s = 1.0 if sign_dx * z > 0.0 else -1.0
    return a - (beta + gamma * s) * abs(z) ** n


@njit(cache=True, nogil=True)
def _rk4(zm, h, sgn, a, beta, gamma, n):
    """One classical RK4 step of dz/dx in model units."""
    k1 = _dz_dx(zm, sgn, a, beta, gamma, n)
    k2 = _dz_dx(zm + 0.5 * h * k1, sgn, a, beta, gamma, n)
    k3 = _dz_dx(zm + 0.5 * h * k2, sgn, a, beta, gamma, n)
    k4 = _dz_dx(zm + h * k3, sgn, a, beta, gamma, n)
    return zm + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


@njit(cache=True, nogil=True)
def hysteresis_advance(z, dx, I, params):
    """z [m] after a displacement increment dx [m] at control I (RK4 in x, sub-stepped)."""
    if dx == 0.0:
        return z
    u = clip_control(I, params)
    scale = params[P_LENGTH_SCALE]
    gamma, beta = _law(params, 3, u), _law(params, 4, u)
    a, n = _law(params, 5, u), _law(params, 6, u)
    zmax = (a / (beta + gamma)) ** (1.0 / n)
    rate = a * max(n, 1.0 + abs(gamma - beta) / (beta + gamma)) / zmax
    # Past the saturation length the exact flow sits at ±z_max to rounding: cross zero at a
    # speed >= A min(1, 2γ/(β+γ)), then approach z_max with |1 - w| <= e^(-min(n,1) ξ), ξ = A x / z_max.
    saturation = zmax / a * (1.0 / min(1.0, 2.0 * gamma / (beta + gamma)) + _SATURATION_E_FOLDS / min(n, 1.0))
    sgn = 1.0 if dx > 0.0 else -1.0
    remaining = abs(dx * scale)
    zm = z * scale
    # Outside the bound (the control just lowered z_max) the rate grows as (|z|/z_max)^n:
    # sub-steps from the local rate bring z back inside before the even sub-steps below.
    while remaining > 0.0 and abs(zm) > zmax:
        if _dz_dx(zm, sgn, a, beta, gamma, n) * sgn * zm > 0.0:
            # only when β > γ: the exact flow runs away to infinity; take the state to the bound
            zm = zmax if zm > 0.0 else -zmax
            break
        h = min(remaining, _KAPPA / (rate * (abs(zm) / zmax) ** n))
        zm = _rk4(zm, sgn * h, sgn, a, beta, gamma, n)
        remaining -= h
    span = min(remaining, saturation)
    if span > 0.0:
        m = max(1, int(math.ceil(span * rate / _KAPPA)))
        h = sgn * span / m
        for _ in range(m):
            zm = _rk4(zm, h, sgn, a, beta, gamma, n)
    return zm / scale


@njit(cache=True, nogil=True)
def bouc_wen_step(x, v, z, I, dt, params):
    """z [m] after a step dt [s] with the velocity v [m/s] held over the step (the vehicle's step).

    ``x`` [m] is part of the damper-model signature; Bouc–Wen's z does not use it.
    """
    return hysteresis_advance(z, v * dt, I, params)


@njit(cache=True, nogil=True, inline="always")
def coil_control_step(u_eff, u_cmd, dt, params):
    """Effective control after dt [s] of the first-order coil lag, command held (exact)."""
    target = clip_control(u_cmd, params)
    tau = params[P_LAG]
    if tau <= 0.0:
        return target
    return target + (u_eff - target) * math.exp(-dt / tau)


@njit(cache=True, nogil=True)
def _simulate(t, x, v, u_cmd, params, force, z, u_eff):
    """Fill ``force``, ``z`` and the effective control ``u_eff`` over a record.

    z is advanced by the exact displacement increments.
    """
    zk = 0.0
    uk = clip_control(u_cmd[0], params)
    for k in range(t.shape[0]):
        z[k] = zk
        u_eff[k] = uk
        force[k] = bouc_wen_force(x[k], v[k], zk, uk, params)
        if k + 1 < t.shape[0]:
            zk = hysteresis_advance(zk, x[k + 1] - x[k], uk, params)
            uk = coil_control_step(uk, u_cmd[k], t[k + 1] - t[k], params)


def simulate_compiled(params: np.ndarray, t, x, v, u) -> tuple[np.ndarray, np.ndarray]:
    """``simulate_loop`` on an already compiled parameter array."""
    force, z, _ = simulate_states(params, t, x, v, u)
    return force, z


def simulate_states(params: np.ndarray, t, x, v, u) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Force F [N], state z [m] and the effective control (after the coil lag, clipped), each (N,).

    ``params`` compiled by ``compile_damper``; t, x, v, u as in ``simulate_loop``
    (u the commanded control, shape (N,)).
    """
    t, x, v, u = (np.ascontiguousarray(a, dtype=np.float64) for a in (t, x, v, u))
    force, z, u_eff = np.empty_like(t), np.empty_like(t), np.empty_like(t)
    _simulate(t, x, v, u, params, force, z, u_eff)
    return force, z, u_eff


def simulate_loop(desc: BoucWenDamper, t, x, v, I) -> tuple[np.ndarray, np.ndarray]:
    """Force F [N] and state z [m] along a record, each shape (N,).

    ``t`` [s], ``x`` [m], ``v`` [m/s], ``I`` (control, A or V; scalar or
    shape (N,)). z starts at 0; between samples z follows the displacement
    increment x[k+1] − x[k] exactly in x (rate independence) with the control
    of sample k held; the coil lag, if any, acts on the commanded control.
    """
    t = np.asarray(t, dtype=np.float64)
    n = t.shape[0]
    arrays = [np.asarray(a, dtype=np.float64) for a in (x, v)]
    u = np.broadcast_to(np.asarray(I, dtype=np.float64), (n,))
    if any(a.shape != (n,) for a in arrays) or n < 1:
        raise InputError("simulate_loop: t, x, v (and I) must be 1-D arrays of one length")
    return simulate_compiled(compile_damper(desc), t, arrays[0], arrays[1], u)


def sine_loop(desc: BoucWenDamper, current: float, amplitude: float, frequency: float,
              cycles: float = 2.0, fs: float = 1000.0):
    """A sine test x = a sin(2π f t) at constant control: (t, x, v, F), each shape (N,).

    ``amplitude`` [m], ``frequency`` [Hz], ``cycles`` number of periods,
    ``fs`` sampling rate [Hz], ``current`` control value (A or V).
    """
    for name, value in (("amplitude", amplitude), ("frequency", frequency), ("cycles", cycles), ("fs", fs)):
        if not (value > 0 and math.isfinite(value)):
            raise InputError(f"sine_loop: {name} must be a positive number, got {value:g}")
    count = int(round(cycles * fs / frequency)) + 1
    t = np.arange(count) / fs
    omega = 2.0 * math.pi * frequency
    x = amplitude * np.sin(omega * t)
    v = amplitude * omega * np.cos(omega * t)
    force, _ = simulate_loop(desc, t, x, v, current)
    return t, x, v, force


def dissipated_energy(x, force) -> float:
    """∮F dx [J] along a closed path x [m], F [N] (trapezoidal), positive when dissipating."""
    x = np.asarray(x, dtype=np.float64)
    force = np.asarray(force, dtype=np.float64)
    return float(np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(x)))
