"""A single run of the vehicle: settings, the time loop (numba; velocity Verlet or RK4) and its
decimated results.

Frames: each body's own track frame (core.sim.equations) — x forward, y to the left, z up.

Step. The default step (``RunSettings.dt`` = 0) is min(1.25 ms, 2.25e-5 s²/m · V), V the lowest
speed of the run: the wheelset's spin and longitudinal creep mode, whose eigenvalue −62000/V [1/s]
(V in m/s; tests/benchmarks/bench_vehicle_rhs.py) limits RK4 to ≈ 4.5e-5·V s at low speed (half of it
is taken), and the wheelsets' roll and bounce on the Hertz stiffness (|λ| ≈ 1450 1/s, RK4 stable step
1.92 ms) above ≈ 200 km/h (0.65 of it is taken).
With the flexible track (``RunSettings.track_support``, the default; core.sim.track_support) the
stiffest modes are the rail masses': on the wheels' Hertz springs |λ| ≈ 4735 1/s (−560 ± 4735j at
200–450 km/h, RK4 stable step 0.62 ms) and, at low speed, the lateral rail mass against the creep
forces, a real eigenvalue ∝ 1/V (−7100 1/s at 100 km/h, −13100 at 50 km/h: stable steps 1.41e-5 and
1.53e-5 s²/m times V; tests/benchmarks/bench_vehicle_rhs.py). The step is
min(0.4 ms, 0.7e-5 s²/m · V). At 300 km/h the wheel loads at 0.385 ms
differ from a 0.05 ms run by 1.3 % of their standard deviation (rms; rigid rails at the 1 ms step:
27 %, so wheel-load studies on rigid rails want ``dt`` ≤ 0.2 ms). The step is then shortened so that
a whole number of steps fits an output interval.

Schemes (``RunSettings.integrator``). "verlet" (the default): velocity Verlet with a predicted
velocity, one right-hand side per step, at half RK4's automatic step (0.625 ms on rigid rails, 0.2 ms
on the flexible track at 300 km/h): stable for the undamped oscillator to h·ω < 2 against RK4's 2.83
with four right-hand sides, so it costs about half. It is as accurate where it matters (20 s at
300 km/h, German low disturbance, against RK4 at 0.25 ms): lateral and vertical ride index within
0.05 %; on the flexible track Q/P and ΔP/P within 0.3 %; the critical speed by speed reduction on the
flexible track the same (605.5 km/h); the flange-to-flange limit cycle's amplitude within 0.5 %. On
rigid rails the wheel loads depend on the step with either scheme (the stiff Hertz mode is under-
resolved at any affordable step): use the flexible track for them. "rk4": classical Runge–Kutta, the
reference (it agrees with core.sim.integrate.rk4 to rounding). Both are only second order against an
exact solution, because the right-hand side is piecewise smooth (tests/unit/test_sim_reference.py).
The step rules above are RK4's; Verlet takes half the automatic step and 2/2.83 of the flange bound.

Flanges. Where a wheel climbs its flange the contact geometry couples the wheelset's lateral motion
to the stiff Hertz spring through the slope of the rigid contact solution (a wheel rises steeply on
its flange, and by millimetres where the contact jumps up the flange's face; core.sim.wheel_rail,
SLOPE): the stiffest mode then outruns any step chosen for the tread (LMA/CHN60 at 450 km/h, hunting
against the flanges without yaw dampers: RK4 diverges at 1 ms, not at 0.5 ms). Before every step the
loop reads the steepest slope s at the wheels and splits the step into substeps no longer than
``RunSettings.stable_step()`` / √(1 + s) (0.8 × the stable step of the Hertz mode on the tread).
The √(1 + s) was found by experiment on that case (√(1 + s²), the bound if the slope acted on the
Hertz spring as a lever, is far stricter than needed: the wheel meets the steep cells only at their
edge): base steps of 0.5–1.67 ms then all run, with the same limit cycle as a 0.1 ms run
(tests/unit/test_sim_run.py). On the tread (s ≈ 0.05) no step is split.

MR dampers. The hysteresis z of an MR damper relaxes onto its branch at a rate |∂ż/∂z| proportional
to the stroke velocity (core.damper.held): at 2.5 A on the paper's damper about 8.5e3 1/s per m/s, so
a stroke faster than about 0.5 m/s outruns a step of 0.5 ms (seen with long control delays, where the
delayed control drives the car into large motions). The loop splits such a step too, so that each
piece times that rate stays within 0.8 × the scheme's stable limit (_RELAXATION_BOUND). The rate it
reads is the largest over the held current's cell of the control range (core.damper.held,
relaxation_table: at most 4.8 % above the rate itself on the paper's damper), so a split is never
later than the rate at the current would ask for.

Controller. A controller (core.control.controller) samples on its own clock, at t_k = k / rate
exactly, whatever the step: the step is the passive run's, only kept no longer than the controller's
interval (RunSettings.step), so that a step holds at most one sample. A sample that falls inside a
step reads its sensors from the state at t_k, the cubic Hermite interpolant between the step's ends
(``_state_between``: error O(h⁴), below the scheme's O(h²)); its commands act from the end of that
step. So between the sample and the actuation lies a computation latency of 0 to one step (0–0.625
ms at the automatic step on rigid rails, 0.31 ms on average, repeating every 5 ms at 1 kHz): the
paper puts its processor's at about 0.7 ms and neglects it (Sec. 5.1); τ1 and τ2 come on top, in
whole samples. Where the step divides the interval every sample falls on a step's end and the
latency is zero. Sampling at step ends instead (a step of 0.5 ms for 1 kHz) cost 25 % more steps
than the passive run for the same accuracy.

Status. A run ends early as "diverged" at a non-finite state or where a step would need more than
MAX_SUBSTEPS pieces (a state running away), "wheel_lift" when a wheel has
risen above its rail by more than ``wheel_lift_limit`` (the main point's penetration below minus
that), "flange_climb" when a wheelset has moved laterally relative to a rail by more than
``flange_climb_limit`` (the flange is then riding up its rail); these checks run at every output
sample, after the settling time. A run never goes on outside its models: "outside_contact_table"
ends it when a wheel is evaluated beyond the contact table's lateral range (±20 mm by default),
where the geometry would be clamped at the table's last row; that check runs after every step,
from the start.

Recording does not change the path: the derivative Verlet carries from step to step and the number
of substeps of the next step come from the scheme's own evaluations only, never from the extra
right-hand side that fills the outputs at an output sample. With the same step, any output rate gives
the same states at the common sample times, bit for bit (tests/unit/test_sim_run.py).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from core.contact import build_contact_table
from core.contact.description import CREEP_LAWS
from core.errors import InputError
from core.params import check_ranges, param
from core.control.controller import (CONTROL_SIGNALS, N_CONTROL_SIGNALS, compile_control, control_data, control_sample,
                                     held_at_rest)
from core.sim.equations import (N_SLOT_SENSORS, element_order, model_arrays, rail_base, rhs, rhs_inlined, run_inputs,
                                slot_sensors)
from core.sim.track_support import TrackSupport
from core.sim.wheel_rail import OUT, OUT_COLUMNS
from core.track import IrregularitySettings, TrackLayout, generate_irregularity
from core.vehicle.compile import compile_vehicle
from core.vehicle.description import VehicleDescription

STATUSES = ("ok", "diverged", "wheel_lift", "flange_climb", "outside_contact_table")
INITIAL_PATTERNS = ("uniform", "antisymmetric")
INTEGRATORS = ("rk4", "verlet")
"""The time loop's schemes: classical RK4 (four rhs per step) and velocity Verlet with a predicted
velocity (one rhs per step, core.sim.run._verlet_step), at half RK4's step."""
_VERLET_STEP = 0.5      # Verlet's step per RK4 step: two rhs per RK4 step's four
_VERLET_BOUND = 2.0 / 2.83  # Verlet's stable step per RK4's on the imaginary axis
MEASURING_POINTS = ("floor_bogie_1", "mid_car", "floor_bogie_2")
"""Car-body measuring points: the floor above the leading bogie's centre, mid-car, above the trailing one."""

_SPIN_STEP = 2.25e-5   # [s² / m] half the stable step of the spin/creep mode per m/s of speed
_MAX_STEP = 1.25e-3    # [s] 0.65 × the stable step of the Hertz roll/bounce modes (flanges: substeps)
_RAIL_SPIN_STEP = 0.7e-5  # [s² / m] flexible track: half the stable step of the rail masses' creep mode
_RAIL_STEP = 0.4e-3    # [s] flexible track: the stable step of the rail-mass-on-Hertz mode over √2·1.1
_DELTA1 = OUT["delta1"]  # the main point's penetration in the contact output
_Y_REL = OUT["y_rel"]    # the wheelset's lateral displacement over the rail in the contact output
_SLOPE = OUT["slope"]    # the contact geometry's climb slope in the contact output
_HERTZ_BOUND = 1.5e-3    # [s] 0.8 × RK4's stable step (1.92 ms) of the wheels' Hertz roll/bounce, rigid rails
_RAIL_HERTZ_BOUND = 0.5e-3  # [s] 0.8 × RK4's stable step (0.62 ms) of the rail masses on the Hertz springs
_RELAXATION_BOUND = (0.8 * 2.785, 0.8 * 1.0)
"""0.8 × the stable h·|λ| of each scheme (INTEGRATORS) for a decaying first-order state ż = λ·z (λ < 0).
RK4: |1 + x + x²/2 + x³/6 + x⁴/24| ≤ 1 reaches x = −2.785. Verlet: a first-order state takes an Euler
predictor with the derivative carried from the last step's predicted state, then the trapezoid; with
x = h·λ and e = h·ż the step is [z, e] → [[1 + x/2, (1 + x)/2], [x, x]]·[z, e], whose eigenvalues stay
in the unit circle only for −1 < x < 0 (trace 1 + 3x/2, determinant x/2: Jury's conditions;
tests/unit/test_sim_run.py checks it against the scheme itself)."""
MAX_SUBSTEPS = 64
"""A step split into more pieces ends the run as "diverged": an MR damper's hysteresis would need
them only at a stroke velocity of about 30 m/s at the step of 0.5 ms (core.damper.held), far beyond
any motion of a car on its rails; it stops a runaway state from slowing the loop without end."""


@dataclass(frozen=True)
class RunSettings:
    """What one run does: speed, duration, step, outputs, track and contact law."""

    speed: float = param(300 / 3.6, "m/s", 0.0, 250.0, lo_open=True, doc="running speed (at t = 0)",
                         display_unit="km/h")
    deceleration: float = param(0.0, "m/s2", 0.0, 10.0, doc="constant deceleration of the prescribed speed "
                                "(speed-reduction method; its longitudinal inertia is left out)")
    duration: float = param(20.0, "s", 0.0, 3600.0, lo_open=True, doc="simulated time")
    dt: float = param(0.0, "s", 0.0, 0.01, doc="integration step (0 = automatic, see core.sim.run; steps longer than the contact's "
                      "stable step are split)",
                      display_unit="ms")
    output_rate: float = param(200.0, "Hz", 1.0, 10000.0, doc="rate of the recorded time histories")
    settling_time: float = param(2.0, "s", 0.0, 3600.0,
                                 doc="initial transient: the irregularity fades in over its first half; "
                                     "status checks and indices start after it")
    irregularity: IrregularitySettings = field(default_factory=IrregularitySettings)
    irregular: bool = True
    layout: TrackLayout = field(default_factory=lambda: TrackLayout.straight(20000.0))
    start_position: float = param(0.0, "m", 0.0, 1e6, doc="track position of the vehicle's reference at t = 0")
    creep_law: str = ""
    initial_lateral: float = param(0.0, "m", -0.01, 0.01, doc="initial lateral displacement of the wheelsets "
                                   "(signs by initial_pattern)",
                                   display_unit="mm")
    initial_pattern: str = "uniform"
    """How initial_lateral is applied: "uniform" (every wheelset to the same side) or "antisymmetric"
    (in each bogie the leading wheelset one way, the trailing one the other: a bogie yawed in its track,
    the shape of a hunting cycle)."""
    floor_height: float = param(1.26, "m", 0.0, 5.0, doc="car-body floor height above the rail top "
                                "(measuring points; assumed 1.26 m for the CRH380A)", display_unit="mm")
    wheel_lift_limit: float = param(2e-3, "m", 0.0, 0.05, lo_open=True, doc="wheel lift that ends a run",
                                    display_unit="mm")
    flange_climb_limit: float = param(0.015, "m", 0.0, 0.04, lo_open=True,
                                      doc="lateral wheelset displacement over its rail that ends a run",
                                      display_unit="mm")
    track_support: TrackSupport = field(default_factory=TrackSupport)
    integrator: str = "verlet"
    """The time loop's scheme, one of INTEGRATORS."""

    def __post_init__(self):
        check_ranges(self)
        if self.integrator not in INTEGRATORS:
            raise InputError(f"RunSettings.integrator must be one of {', '.join(INTEGRATORS)}, "
                             f"got {self.integrator!r}")
        if self.initial_pattern not in INITIAL_PATTERNS:
            raise InputError(f"RunSettings.initial_pattern must be one of {', '.join(INITIAL_PATTERNS)}, "
                             f"got {self.initial_pattern!r}")
        if self.creep_law and self.creep_law not in CREEP_LAWS:
            raise InputError(f"RunSettings.creep_law must be empty (the vehicle's) or one of "
                             f"{', '.join(CREEP_LAWS)}, got {self.creep_law!r}")
        if self.final_speed <= 0.0:
            raise InputError(f"RunSettings: the deceleration ({self.deceleration:g} m/s²) stops the vehicle "
                             f"before the end of the run ({self.duration:g} s)")
        if self.settling_time >= self.duration:
            raise InputError(f"RunSettings: settling_time ({self.settling_time:g} s) must be shorter than "
                             f"duration ({self.duration:g} s)")

    @property
    def final_speed(self) -> float:
        """The speed at the end of the run [m/s]."""
        return self.speed - self.deceleration * self.duration

    def stable_step(self) -> float:
        """[s] The step the wheels' contact allows on level tread (0.8 × RK4's stable step of the stiffest
        Hertz mode); near a flange a step is split to this bound over √(1 + slope²) (core.sim.run)."""
        bound = _RAIL_HERTZ_BOUND if self.track_support.enabled else _HERTZ_BOUND
        return bound * (_VERLET_BOUND if self.integrator == "verlet" else 1.0)

    def step(self, control_rate: float = 0.0) -> tuple[float, int]:
        """(step h [s], steps per output sample): ``dt`` or the automatic step (for the lowest speed of
        the run), fitted to the output interval. Where a controller samples at ``control_rate`` [Hz]
        (0: none), its interval must divide the output interval and no step is longer than it (so a
        step holds at most one controller sample; module docstring, Controller)."""
        if self.dt > 0.0:
            target = self.dt
        elif self.track_support.enabled:
            target = min(_RAIL_STEP, _RAIL_SPIN_STEP * self.final_speed)
        else:
            target = min(_MAX_STEP, _SPIN_STEP * self.final_speed)
        if self.dt <= 0.0 and self.integrator == "verlet":
            target *= _VERLET_STEP
        interval = 1.0 / self.output_rate
        if control_rate > 0.0:
            per_output = interval * control_rate
            if abs(per_output - round(per_output)) > 1e-9 * per_output or round(per_output) < 1:
                raise InputError(f"the controller's rate ({control_rate:g} Hz) must be a whole multiple of the "
                                 f"output rate ({self.output_rate:g} Hz)")
            target = min(target, 1.0 / control_rate)
        every = max(1, math.ceil(interval / target - 1e-9))
        return interval / every, every


def control_schedule(every: int, per_output: int) -> tuple[np.ndarray, np.ndarray]:
    """Where the controller samples of an output interval of ``every`` steps fall when ``per_output``
    samples divide it evenly (every ≥ per_output: at most one sample per step): per step of the
    interval, the sample j (1 … per_output, 0 for none) that falls in it and its place in the step as
    a fraction w of the step (0 < w ≤ 1; 1 at the step's end). Exact integer arithmetic: sample j lies
    at j·every/per_output steps from the interval's start."""
    if every < per_output:
        raise ValueError("control_schedule: more controller samples than steps in an output interval")
    sample = np.zeros(every, dtype=np.int64)
    place = np.zeros(every)
    for j in range(1, per_output + 1):
        end = -(-j * every // per_output)  # the step (1-based) whose end is at or after the sample
        sample[end - 1] = j
        place[end - 1] = (j * every - (end - 1) * per_output) / per_output
    return sample, place


@dataclass(frozen=True, eq=False)
class RunResult:
    """Decimated time histories of one run (n samples at the output rate, after t = 0).

    status: one of STATUSES; event_time [s] when it ended early (NaN for "ok").
    t (n,) [s]; s (n,) track position of the vehicle's reference [m]; speed (n,) [m/s].
    q, v (n, n_dof): displacements/rotations and their rates (names ``dof_names``), each in its
    body's track frame; acc (n, n_dof) their second derivatives; strokes (n, n_internal) the damper
    strokes [m] of the series dampers (element order), then of the slots.
    element_forces (n, n_elements, 6): force [N] and moment [N m] of each element (``element_names``)
    on its end b.
    contact (n, n_wheelsets, 2, len(OUT_COLUMNS)): per wheel (left, right) the columns
    ``contact_columns`` (core.sim.wheel_rail.OUT_COLUMNS: P, Q, normal forces, creep forces, creepages).
    derailment_coefficient (n, w, 2): Q/P with Q the rail's lateral force on the wheel toward the
    track centre (positive when the rail holds the flange back); unloading_ratio (n, w, 2): ΔP/P =
    (P_static − P) / P_static.
    rail_displacement (n, n_wheelsets, 2, 2): each wheel's rail mass, [z, y] from its unloaded position
    [m] (core.sim.track_support; zeros on rigid rails).
    body_acceleration (n, 3, 3): car-body acceleration [m/s²] x, y, z at MEASURING_POINTS (floor height).
    Slots (n, n_slots): slot_displacement [m] and slot_velocity [m/s] of end b relative to end a
    along the slot's axis; slot_body_velocity, slot_frame_velocity [m/s] the lateral velocities of
    the car-body and frame points of the slot; slot_body_acceleration [m/s²] the car body's there.
    wall_time_s: seconds the time loop took (compilation excluded); steps: RK4 steps it took (more than
    duration / step where steps near a flange were split).
    control: the run's ControlSettings (None: the car's own dampers); control_signals (n, n_slots,
    len(control_columns)): per slot the controller's CONTROL_SIGNALS of the last controller sample at
    each output sample (core.control.controller; empty without a controller). The slots' actual
    damper forces are their element forces. model_flags: where a model was used outside what it was made
    for without ending the run, the share of samples [-] by name, for an MR run:
    "inverse_motion_outside_training" (the inverse model given a slot displacement or velocity more
    than INVERSE_RANGE standard deviations from its training data's mean: the model extrapolates) and
    "desired_force_outside_training" (a desired force that far out: mostly beyond what the damper can
    give, where the current saturates, clipped to the damper's range).
    """

    status: str
    event_time: float
    settings: RunSettings
    t: np.ndarray
    s: np.ndarray
    speed: np.ndarray
    dof_names: tuple
    q: np.ndarray
    v: np.ndarray
    acc: np.ndarray
    strokes: np.ndarray
    element_names: tuple
    element_forces: np.ndarray
    contact_columns: tuple
    contact: np.ndarray
    derailment_coefficient: np.ndarray
    unloading_ratio: np.ndarray
    measuring_points: tuple
    body_acceleration: np.ndarray
    slot_names: tuple
    slot_displacement: np.ndarray
    slot_velocity: np.ndarray
    slot_body_velocity: np.ndarray
    slot_frame_velocity: np.ndarray
    slot_body_acceleration: np.ndarray
    wall_time_s: float
    rail_displacement: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2, 2)))
    steps: int = 0
    control: object = None
    control_signals: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, N_CONTROL_SIGNALS)))
    control_columns: tuple = CONTROL_SIGNALS
    model_flags: dict = field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the time loop."""
        return float(self.t[-1] / self.wall_time_s) if self.t.size and self.wall_time_s > 0 else float("nan")


# The same scheme as core.sim.integrate.rk4, bound to the vehicle's rhs: a kernel that receives its
# right-hand side as an argument cannot be cached by numba, and this one is compiled once per install.
# The four stages share one call site, so that rhs can be inlined once: a call that is not inlined
# passes the model's and the inputs' tuples (some forty arrays) by value, which cost about a third
# of the right-hand side itself.
_STAGE_TIME = np.array([0.0, 0.5, 0.5, 1.0])     # c_i of the classical RK4 tableau
_STAGE_WEIGHT = np.array([1.0, 2.0, 2.0, 1.0]) / 6.0  # b_i


@njit(cache=True, nogil=True, error_model="numpy")
def _rk4_step(t, y, h, m, inputs, k, tmp, total):
    """One classical Runge–Kutta step of the vehicle's rhs, y advanced in place; False if non-finite.

    k: (n,) stage derivative, tmp: (n,) stage state, total: (n,) the weighted sum of the stages.
    """
    n = y.shape[0]
    for i in range(n):
        tmp[i] = y[i]
        total[i] = 0.0
    for stage in range(4):
        rhs_inlined(t + _STAGE_TIME[stage] * h, tmp, k, m, inputs)
        weight = _STAGE_WEIGHT[stage]
        step_to_next = h * _STAGE_TIME[stage + 1] if stage < 3 else 0.0
        for i in range(n):
            total[i] += weight * k[i]
            tmp[i] = y[i] + step_to_next * k[i]
    finite = True
    for i in range(n):
        y[i] += h * total[i]
        finite = finite and math.isfinite(y[i])
    return finite


@njit(cache=True, nogil=True, error_model="numpy")
def _verlet_step(t, y, h, m, inputs, d, tmp, new, n, base, n_rail):
    """One step of velocity Verlet with a predicted velocity (one rhs per step), y advanced in place;
    False if non-finite.

    d: dy/dt at y on entry (at the predicted state of the last step, or exact after an output sample),
    dy/dt of this step's evaluation on return. Pairs (position i, rate j): the n DOFs (i, n + i) and
    the n_rail rail-mass coordinates (base + k, base + n_rail + k); every other state (the dampers'
    strokes, 2n … base − 1) is first order. With a = dv/dt:
        q₁ = q + h·v + h²/2·a,   ṽ = v + h·a,   z̃ = z + h·ż,   then (a₁, ż₁) = f(t + h, q₁, ṽ, z̃) and
        v₁ = v + h/2·(a + a₁),   z₁ = z + h/2·(ż + ż₁).
    Second order for forces of the positions; the velocity-dependent forces (dampers, creep) are taken
    at the predicted velocity. Stable for the undamped oscillator to h·ω < 2 (RK4: 2.83 with four rhs).
    """
    size = y.shape[0]
    for i in range(size):
        tmp[i] = y[i] + h * d[i]  # velocities, strokes: Euler predictor; positions: replaced below
    for i in range(n):
        tmp[i] = y[i] + h * y[n + i] + 0.5 * h * h * d[n + i]
    for k in range(n_rail):
        tmp[base + k] = y[base + k] + h * y[base + n_rail + k] + 0.5 * h * h * d[base + n_rail + k]
    rhs_inlined(t + h, tmp, new, m, inputs)
    finite = True
    for i in range(size):
        y[i] = y[i] + 0.5 * h * (d[i] + new[i])
        d[i] = new[i]
    for i in range(n):
        y[i] = tmp[i]
    for k in range(n_rail):
        y[base + k] = tmp[base + k]
    for i in range(size):
        finite = finite and math.isfinite(y[i])
    return finite


@njit(cache=True, nogil=True, error_model="numpy")
def _substeps(contact, relaxation, h, bound, relaxation_bound):
    """How many substeps the next step of length h [s] takes: ``bound`` [s] (0.8 × the stable step of
    the wheels' Hertz mode on the tread) over √(1 + slope) at the wheel whose contact geometry climbs
    most steeply (core.sim.wheel_rail.SLOPE) must not be exceeded (module docstring, Flanges), nor may
    a piece times the fastest relaxation of an MR damper's hysteresis (``relaxation`` [1/s] per slot,
    core.damper.held) exceed ``relaxation_bound`` (the scheme's stable h·|λ| with a margin)."""
    steepest, fastest, finite = 0.0, 0.0, True
    for w in range(contact.shape[0]):
        for j in range(2):
            steepest = max(steepest, contact[w, j, _SLOPE])
            finite = finite and math.isfinite(contact[w, j, _SLOPE])
    for i in range(relaxation.shape[0]):
        fastest = max(fastest, relaxation[i])
        finite = finite and math.isfinite(relaxation[i])
    need = max(h * math.sqrt(1.0 + steepest) / bound, h * fastest / relaxation_bound)
    if not (finite and need <= MAX_SUBSTEPS):  # a runaway (or NaN): above the limit, and the loop stops
        return MAX_SUBSTEPS + 1
    return max(1, int(math.ceil(need)))


@njit(cache=True, nogil=True, error_model="numpy")
def _outside_table(contact, reach):
    """True when a wheel was last evaluated beyond the contact table's lateral range ``reach`` [m],
    where the table's geometry is clamped at its last row and no longer describes the contact."""
    for w in range(contact.shape[0]):
        for j in range(2):
            if abs(contact[w, j, _Y_REL]) > reach:
                return True
    return False


def sensed_states(model) -> np.ndarray:
    """The states the slots' sensors read (core.sim.equations.slot_sensors) in the VehicleModel
    ``model``, sorted: the position and velocity of every DOF of the slots' nodes (translations and
    rotations) and each slot's own state."""
    n = model.mass.shape[0]
    nodes = np.unique(model.slot_nodes)
    dofs = np.unique(np.concatenate([model.node_t[nodes].ravel(), model.node_r[nodes].ravel()]))
    return np.unique(np.concatenate([dofs, n + dofs, model.slot_state])).astype(np.int64)


@njit(cache=True, nogil=True, error_model="numpy")
def _state_between(y0, d0, y1, d1, w, h, n, which, y_at, d_at):
    """The states ``which`` and their derivatives at t0 + w·h (0 ≤ w ≤ 1) inside a step of length h [s]
    from (y0, d0) at t0 to (y1, d1) at t0 + h, into y_at and d_at (the other entries left as they are):
    each state by the cubic Hermite interpolant of its end values and rates (a DOF's position, i < n,
    with its velocity, which is a state itself; every other state with its derivative), the derivative
    linearly. The interpolant is exact for a cubic in time (error O(h⁴), below the scheme's own), the
    derivative for a linear one."""
    v = 1.0 - w
    b00, b01 = v * v * (1.0 + 2.0 * w), w * w * (3.0 - 2.0 * w)
    b10, b11 = h * w * v * v, -h * w * w * v
    for q in range(which.shape[0]):
        i = which[q]
        if i < n:
            r0, r1 = y0[n + i], y1[n + i]
        else:
            r0, r1 = d0[i], d1[i]
        y_at[i] = b00 * y0[i] + b01 * y1[i] + b10 * r0 + b11 * r1
        d_at[i] = v * d0[i] + w * d1[i]


@njit(cache=True, nogil=True, error_model="numpy")
def _time_loop(y, h, every, bound, scheme, n_out, m, inputs, slot_schedule, check_from, lift_limit, climb_limit,
               table_reach, ws_dof, rec_y, rec_dy, rec_contact, rec_forces, control, control_run, control_at,
               control_place, sensed, rec_control):
    """Integrate n_out output intervals of ``every`` steps h [s] by ``scheme`` (index in INTEGRATORS); at
    each output sample record y, dy/dt, contact and element forces. A step near a flange wall is split
    into substeps (``_substeps``, with the stable step ``bound`` [s]).

    slot_schedule (n_out, n_slots): damper forces of "force" slots, held over each output interval
    (when no controller runs); table_reach [m]: the contact table's lateral range (checked after every
    step, from the start); control, control_run: core.control.controller's ControlModel and
    ControlData when control.enabled: its samples at t = 0 and where ``control_schedule`` puts them
    (control_at, control_place (every,): per step of an output interval the sample in it, 1 … P, and its
    place in the step; sample k = P·output sample + j; inside a step the sensors read the states
    ``sensed`` (``sensed_states``) interpolated), its signals recorded into rec_control (n_out,
    n_slots, N_CONTROL_SIGNALS). Returns (samples recorded, status code (index in STATUSES), event time
    [s], steps taken).
    """
    n = y.shape[0]
    k1, tmp, total = np.empty(n), np.empty(n), np.empty(n)
    y_start, d_start, y_at, d_at = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    n_dof = m[0].shape[0]
    slot_force, work = inputs[1], inputs[4]
    contact, forces, relaxation = work[1], work[5], work[7]
    relaxation_bound = _RELAXATION_BOUND[scheme]
    support = inputs[3][4][0]
    base = int(support[7])
    n_rail = 4 * ws_dof.shape[0] if support[0] > 0.0 else 0
    per_output = 0
    for local in range(every):
        per_output = max(per_output, control_at[local])
    steps = 0
    # The scheme's path must not depend on what is recorded: the derivative Verlet carries and the
    # substeps of the next step come from the scheme's own evaluations, never from the extra rhs that
    # fills the outputs at each sample (so any output rate with the same step gives the same path).
    sensors = np.zeros((slot_force.shape[0], N_SLOT_SENSORS))
    rhs(0.0, y, total, m, inputs)  # Verlet's derivative at the start (``total`` holds it)
    k1[:] = total  # RK4's derivative at a step's start, until its stages overwrite it
    # the derivative the scheme leaves at a step's end: RK4's last stage, Verlet's step evaluation
    # (chosen once for the run, not at every step: the scheme does not change)
    d_end = k1 if scheme == 0 else total
    if control.enabled == 1:  # the first sample acts from t = 0
        slot_sensors(y, total, m, inputs, control.body_end, sensors)
        control_sample(0, control, control_run, sensors, slot_force, inputs.slot_held)
        rhs(0.0, y, total, m, inputs)
    pieces = _substeps(contact, relaxation, h, bound, relaxation_bound)
    for sample in range(n_out):
        changed = False
        for i in range(slot_force.shape[0] if control.enabled == 0 else 0):
            changed = changed or slot_force[i] != slot_schedule[sample, i]
            slot_force[i] = slot_schedule[sample, i]
        if scheme == 1 and changed:  # Verlet's stored derivative must see the interval's slot forces
            rhs(sample * every * h, y, total, m, inputs)
            pieces = _substeps(contact, relaxation, h, bound, relaxation_bound)
        for step in range(sample * every, (sample + 1) * every):
            local = step - sample * every
            sampled = control.enabled == 1 and control_at[local] > 0
            place = control_place[local]
            if sampled and place < 1.0:  # a sample inside the step: keep where the step starts
                for q in range(sensed.shape[0]):
                    i = sensed[q]
                    y_start[i] = y[i]
                    d_start[i] = d_end[i]
            if pieces > MAX_SUBSTEPS:
                return sample, 1, step * h, steps
            piece = h / pieces
            for p in range(pieces):
                t = step * h + p * piece  # times from the step count, never summed: any output rate, same path
                if scheme == 0:
                    finite = _rk4_step(t, y, piece, m, inputs, k1, tmp, total)
                else:
                    finite = _verlet_step(t, y, piece, m, inputs, total, tmp, k1, n_dof, base, n_rail)
                if not finite:
                    return sample, 1, t + piece, steps + 1
                steps += 1
            t = (step + 1) * h
            pieces = _substeps(contact, relaxation, h, bound, relaxation_bound)
            if _outside_table(contact, table_reach):
                return sample, 4, t, steps
            if sampled:
                # the sensors read the state at the sample's instant: the step's end (with the scheme's
                # own last derivative: RK4 its last stage, Verlet the step's evaluation) or, inside the
                # step, its Hermite interpolant; the new commands act from the step's end (module
                # docstring, Controller)
                if place < 1.0:
                    _state_between(y_start, d_start, y, d_end, place, h, n_dof, sensed, y_at, d_at)
                    slot_sensors(y_at, d_at, m, inputs, control.body_end, sensors)
                else:
                    slot_sensors(y, d_end, m, inputs, control.body_end, sensors)
                control_sample(sample * per_output + control_at[local], control, control_run, sensors, slot_force,
                               inputs.slot_held)
        t = (sample + 1) * every * h
        rhs(t, y, k1, m, inputs)  # fills the contact and element outputs at the recorded state
        rec_y[sample, :] = y
        rec_dy[sample, :] = k1
        rec_contact[sample] = contact
        rec_forces[sample] = forces
        rec_control[sample] = control_run.signals
        if _outside_table(contact, table_reach):
            return sample + 1, 4, t, steps
        if t < check_from:
            continue
        for w in range(ws_dof.shape[0]):
            for j in range(2):
                if contact[w, j, _DELTA1] < -lift_limit:
                    return sample + 1, 2, t, steps
                if abs(contact[w, j, _Y_REL]) > climb_limit:
                    return sample + 1, 3, t, steps
    return n_out, 0, math.nan, steps


def table_reach(table) -> float:
    """[m] The lateral displacement over a rail up to which ``table`` (a ContactTable) describes the
    contact, on either side: beyond it the table's geometry is clamped at its end row."""
    return float(min(-table.y[0], table.y[-1]))


def track_rails(vehicle: VehicleDescription, settings: RunSettings) -> tuple[np.ndarray, float, float]:
    """(rails (4, M) [m] rows z_left, z_right, y_left, y_right, s0 [m], ds [m]) for the run.

    The irregularity is generated long enough for the run (its length raised if needed) and faded
    in with a half-cosine over V·settling_time/2 from where the leading wheelset starts, so every
    wheelset starts on perfect track.
    """
    if not settings.irregular:
        return np.zeros((4, 2)), 0.0, 1.0
    front = settings.start_position + max(b.position[0] for b in vehicle.bodies_with_role("wheelset"))
    last = front + settings.speed * settings.duration
    spec = settings.irregularity
    length = max(spec.length, last + spec.max_wavelength)
    rails = generate_irregularity(dataclasses.replace(spec, length=length)).rails()
    ramp = max(0.5 * settings.speed * settings.settling_time, spec.dx)
    fade = np.clip((rails.s - front) / ramp, 0.0, 1.0)
    fade = 0.5 - 0.5 * np.cos(np.pi * fade)
    data = np.array([rails.z_left, rails.z_right, rails.y_left, rails.y_right]) * fade
    return np.ascontiguousarray(data), float(rails.s[0]), float(rails.s[1] - rails.s[0])


def initial_state(compiled, table, lateral: float = 0.0, rails: tuple | None = None,
                  signs: np.ndarray | None = None) -> np.ndarray:
    """The rest state with every wheelset moved laterally by ``lateral`` [m] (times its sign in
    ``signs``, one per entry of compiled.wheelset_dof; None: all +1) onto its rigid contact position
    there (the table's height change and roll), shape (n_state,) plus the rail states.

    rails: the (support, rest) member of ``run_inputs``' contact (inputs[3][4]); with an enabled
    support the rail masses start at their static deflections, at rest (None: rigid rails).
    """
    y = compiled.initial_state()
    if rails is not None and rails[0][0] > 0.0:
        rest = rails[1].reshape(-1)  # [z_r0, y_r0] per wheel, in the rail-state order
        y = np.concatenate([y, rest, np.zeros_like(rest)])
    rest = np.interp(0.0, table.y, table.column("z"))
    signs = np.ones(compiled.wheelset_dof.size) if signs is None else signs
    for k, sign in zip(compiled.wheelset_dof, signs):
        shift = sign * lateral
        y[k + 1] = shift
        y[k + 2] = np.interp(shift, table.y, table.column("z")) - rest
        y[k + 3] = np.interp(shift, table.y, table.column("roll"))
    return y


def disturbance_signs(vehicle: VehicleDescription, compiled, pattern: str) -> np.ndarray:
    """Sign of each wheelset's initial displacement (order of compiled.wheelset_dof) for ``pattern``
    (INITIAL_PATTERNS): "antisymmetric" alternates from the front (+ leading, − trailing wheelset of
    each two-axle bogie)."""
    if pattern == "uniform":
        return np.ones(compiled.wheelset_dof.size)
    order = sorted(vehicle.bodies_with_role("wheelset"), key=lambda body: -body.position[0])
    sign = {body.name: 1.0 if i % 2 == 0 else -1.0 for i, body in enumerate(order)}
    return np.array([sign[compiled.dof_names[k].split(".")[0]] for k in compiled.wheelset_dof])


@dataclass(frozen=True, eq=False)
class PreparedRun:
    """A run made ready for an integrator: the compiled vehicle, its contact table, the rails
    (4, M) with their start s0 and spacing ds [m], the rhs's model and inputs tuples, and the
    initial state y0 (n_state,)."""

    compiled: object
    table: object
    rails: np.ndarray
    model: tuple
    inputs: tuple
    y0: np.ndarray


def prepare_run(vehicle: VehicleDescription, settings: RunSettings, table=None,
                slot_device: str = "passive") -> PreparedRun:
    """Everything ``rhs`` needs for ``settings``, the same for the engine and the SciPy reference.

    table: a prebuilt ContactTable of the vehicle's wheel–rail setup (built here if None);
    slot_device: what acts in the lateral damper slots (core.vehicle.compile.SLOT_DEVICES).
    """
    setup = vehicle.wheel_rail
    if settings.creep_law:
        setup = dataclasses.replace(setup, creep_law=settings.creep_law)
    compiled = compile_vehicle(vehicle, slot_device)
    table = build_contact_table(setup) if table is None else table
    rails, s0, ds = track_rails(vehicle, settings)
    inputs = run_inputs(compiled, settings.speed, setup, rails=rails, s0=s0, ds=ds,
                        s_start=settings.start_position, layout=settings.layout.compile(), table=table,
                        acceleration=-settings.deceleration, support=settings.track_support)
    y0 = initial_state(compiled, table, settings.initial_lateral, inputs[3][4],
                       disturbance_signs(vehicle, compiled, settings.initial_pattern))
    return PreparedRun(compiled=compiled, table=table, rails=rails, model=model_arrays(compiled),
                       inputs=inputs, y0=y0)


@dataclass(frozen=True, eq=False)
class Controller:
    """A controller for a run (core.control): its settings, the MR damper in the slots and its inverse
    model. damper None: the paper's eq. (18) damper; inverse None: the shipped inverse model of that
    damper (core.control.defaults), trained at the controller's default rate."""

    settings: object
    damper: object = None
    inverse: object = None


def simulate(vehicle: VehicleDescription, settings: RunSettings, slot_forces: np.ndarray | None = None,
             table=None, controller: Controller | None = None) -> RunResult:
    """Run ``vehicle`` under ``settings`` and return its decimated time histories.

    slot_forces: (n_out, n_slots) [N] damper forces of the slots per output interval (zero-order hold;
    positive resisting extension), which then act instead of the car's own lateral dampers; None: the
    car's own dampers. table: a prebuilt ContactTable of the vehicle's wheel–rail setup (built here if
    None). controller: the slots' semi-active controller (its strategy "passive" or None: the car's
    own dampers); it cannot be combined with slot_forces.
    """
    from core.control.defaults import default_damper, default_inverse

    control = controller.settings if controller is not None and controller.settings.controlled else None
    if control is not None and slot_forces is not None:
        raise InputError("simulate: slot_forces and a controller cannot act in the slots at once")
    device = "passive" if control is None and slot_forces is None else "force"
    if control is not None and control.damper == "mr":
        device = "mr"
    run = prepare_run(vehicle, settings, table, device)
    compiled, inputs = run.compiled, run.inputs
    h, every = settings.step(control.rate if control is not None else 0.0)
    n_out = int(round(settings.duration * settings.output_rate))
    n_slots = compiled.slot_state.size
    schedule = np.zeros((n_out, n_slots)) if slot_forces is None else np.asarray(slot_forces, dtype=np.float64)
    if schedule.shape != (n_out, n_slots):
        raise InputError(f"simulate: slot_forces must have shape ({n_out}, {n_slots}), got {schedule.shape}")
    damper = (controller.damper if controller is not None and controller.damper is not None else default_damper())
    inverse = None
    if control is not None and control.needs_inverse:
        inverse = controller.inverse if controller.inverse is not None else default_inverse(control.rate)
    model = compile_control(control, damper, inverse, compiled.slot_body_end)
    per_output = int(round(control.rate / settings.output_rate)) if control is not None else 1
    control_at, control_place = control_schedule(every, per_output)
    sensed = sensed_states(run.model)
    if device == "mr":
        inputs.slot_held[:] = held_at_rest(model, n_slots)
    y = run.y0.copy()
    n_state, n_ws = y.size, compiled.wheelset_dof.size
    rec_y, rec_dy = np.zeros((n_out, n_state)), np.zeros((n_out, n_state))
    rec_contact = np.zeros((n_out, n_ws, 2, len(OUT_COLUMNS)))
    rec_forces = np.zeros((n_out,) + inputs[4][5].shape)
    rec_control = np.zeros((n_out, n_slots, N_CONTROL_SIGNALS))

    def loop(state, steps_h, samples):
        # a fresh copy of the changing data for each call (the compile call below must not leave its state)
        run_data = inputs._replace(slot_command=inputs.slot_command.copy(), slot_held=inputs.slot_held.copy())
        return _time_loop(state, steps_h, every, settings.stable_step(), INTEGRATORS.index(settings.integrator),
                          samples, run.model, run_data, schedule, settings.settling_time, settings.wheel_lift_limit,
                          settings.flange_climb_limit, table_reach(run.table), compiled.wheelset_dof, rec_y, rec_dy,
                          rec_contact, rec_forces, model, control_data(model, control), control_at, control_place,
                          sensed, rec_control)

    loop(y.copy(), h, 0)  # compile (or load from the cache) outside the timing
    start = time.perf_counter()
    done, code, event, steps = loop(y, h, n_out)
    wall = time.perf_counter() - start
    result = _result(vehicle, compiled, settings, code, event, done, every * h, steps, rec_y, rec_dy, rec_contact,
                     rec_forces, wall, control, rec_control)
    if inverse is not None:
        motion = (result.slot_displacement, result.slot_velocity)
        force = (result.control_signals[:, :, CONTROL_SIGNALS.index("desired_force")],)
        result.model_flags["inverse_motion_outside_training"] = _outside_training(motion, (0, 1), inverse)
        result.model_flags["desired_force_outside_training"] = _outside_training(force, (2,), inverse)
    return result


INVERSE_RANGE = 4.0
"""Standard deviations of the training data beyond which an inverse model's input counts as outside it."""


def _outside_training(signals, inputs, inverse) -> float:
    """Share of the recorded samples at which some slot's signal (n, n_slots) of ``signals``, the inverse
    model's inputs ``inputs``, lies outside its training data (INVERSE_RANGE standard deviations from
    its mean)."""
    if not signals[0].size:
        return 0.0
    outside = np.zeros(signals[0].shape[0], dtype=bool)
    for values, k in zip(signals, inputs):
        outside |= np.any(np.abs(values - inverse.input_mean[k]) > INVERSE_RANGE * inverse.input_std[k], axis=1)
    return float(outside.mean())


def _result(vehicle, compiled, settings, code, event, done, interval, steps, rec_y, rec_dy, rec_contact, rec_forces,
            wall, control=None, rec_control=None):
    """Assemble a RunResult from the recorded arrays (first ``done`` samples)."""
    n = compiled.n_dof
    t = interval * (np.arange(done) + 1)
    q, v, acc = rec_y[:done, :n], rec_y[:done, n:2 * n], rec_dy[:done, n:2 * n]
    contact = rec_contact[:done]
    p, lateral = contact[..., OUT["P"]], contact[..., OUT["Q"]]
    toward_centre = np.array([-1.0, 1.0])  # left wheel: −y is toward the centre; right: +y
    with np.errstate(divide="ignore", invalid="ignore"):
        derailment = np.where(p > 0.0, lateral * toward_centre / p, np.nan)
    unloading = (compiled.wheel_load - p) / compiled.wheel_load
    slots = _slot_kinematics(vehicle, compiled, q, v, acc)
    return RunResult(
        status=STATUSES[code], event_time=float(event), settings=settings, t=t,
        s=settings.start_position + t * (settings.speed - 0.5 * settings.deceleration * t),
        speed=settings.speed - settings.deceleration * t, dof_names=compiled.dof_names, q=q, v=v, acc=acc,
        strokes=rec_y[:done, 2 * n:rail_base(compiled)],
        element_names=element_order(compiled), element_forces=rec_forces[:done], contact_columns=OUT_COLUMNS,
        contact=contact, derailment_coefficient=derailment, unloading_ratio=unloading,
        measuring_points=MEASURING_POINTS, body_acceleration=_measuring_points(vehicle, compiled, settings, acc),
        slot_names=compiled.element_names["LateralDamperSlot"], **slots, wall_time_s=wall, steps=int(steps),
        rail_displacement=_rails(compiled, settings, rec_y[:done]), control=control,
        control_signals=(rec_control[:done] if control is not None else np.zeros((done, 0, N_CONTROL_SIGNALS))))


def _rails(compiled, settings, rec_y) -> np.ndarray:
    """Rail-mass displacements (n, n_wheelsets, 2 sides, [z, y]) [m] from their unloaded positions (zero
    for rigid rails)."""
    n_ws = compiled.wheelset_dof.size
    if not settings.track_support.enabled:
        return np.zeros((rec_y.shape[0], n_ws, 2, 2))
    base = rail_base(compiled)
    return rec_y[:, base:base + 4 * n_ws].reshape(-1, n_ws, 2, 2)


def _point_motion(x, node_t, node_r, node, p):
    """Motion (n, 3) of point p (3,) of ``node`` from the DOF history x (n, n_dof): x[t] + x[r] × p."""
    t, r = x[:, node_t[node]], x[:, node_r[node]]
    return t + np.cross(r, p)


def _measuring_points(vehicle, compiled, settings, acc) -> np.ndarray:
    """Car-body accelerations (n, 3 points, 3) at the floor above each bogie centre and mid-car.

    Kinematic accelerations of the floor points in the body's track frame (ü + (rotations)¨ × p), as
    most ride-comfort simulations report them. A floor accelerometer would also sense gravity through
    the body's roll, +g·φ laterally; at 300 km/h on German low-disturbance track that changes the
    lateral Sperling index above bogie 1 by −0.001 (2.489 → 2.488), so the kinematic value is kept.
    """
    body = vehicle.bodies_with_role("car_body")[0]
    node = compiled.node_names.index(body.name)
    frames = sorted((f.position[0] for f in vehicle.bodies_with_role("bogie_frame")), reverse=True)
    height = settings.floor_height - body.position[2]
    xs = (frames[0] - body.position[0], 0.0, frames[-1] - body.position[0])
    return np.stack([_point_motion(acc, compiled.node_t, compiled.node_r, node, np.array([x, 0.0, height]))
                     for x in xs], axis=1)


def _slot_kinematics(vehicle, compiled, q, v, acc) -> dict:
    """Relative displacement and velocity of each slot along its axis (end b minus end a, as the element
    sees it), and the lateral motions of its car-body and frame ends."""
    out = {key: np.zeros((q.shape[0], compiled.slot_axis.size)) for key in (
        "slot_displacement", "slot_velocity", "slot_body_velocity", "slot_frame_velocity",
        "slot_body_acceleration")}
    body = vehicle.bodies_with_role("car_body")[0].name
    for i, axis in enumerate(compiled.slot_axis):
        (na, nb), (pa, pb) = compiled.slot_nodes[i], compiled.slot_points[i]
        da = _point_motion(q, compiled.node_t, compiled.node_r, na, pa)
        db = _point_motion(q, compiled.node_t, compiled.node_r, nb, pb)
        va = _point_motion(v, compiled.node_t, compiled.node_r, na, pa)
        vb = _point_motion(v, compiled.node_t, compiled.node_r, nb, pb)
        out["slot_displacement"][:, i] = db[:, axis] - da[:, axis]
        out["slot_velocity"][:, i] = vb[:, axis] - va[:, axis]
        # which end is on the car body: the one whose node is the car body (the other is on the frame)
        if compiled.node_names[na] == body:
            (na, pa, va), (nb, pb, vb) = (nb, pb, vb), (na, pa, va)
        out["slot_body_velocity"][:, i] = vb[:, 1]
        out["slot_frame_velocity"][:, i] = va[:, 1]
        out["slot_body_acceleration"][:, i] = _point_motion(acc, compiled.node_t, compiled.node_r, nb, pb)[:, 1]
    return out
