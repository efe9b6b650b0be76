"""The controller of the lateral damper slots as the time loop runs it: its compiled model (constant
during a run), its run data (delay lines, held commands, α's RMS window), and the kernel of one
controller sample.

At controller sample k (time k/rate), for every slot i (``control_sample``):
  1. the sensors' signals (core.sim.equations.SLOT_SENSORS) enter the collection delay line; the
     controller sees them n1 = τ1·rate samples later (before t = 0 the sensors read rest: zeros);
  2. the strategy's law (core.control.laws) gives c, the desired damper force F_d = c·v with v the
     slot's velocity along its axis as seen (−c·(ẋ2 − ẋ1) on the car body);
  3. realisation "ideal": the command is F_d. "mr": the damper's own loop (Fig. 16) reads the damper's
     stroke x, velocity v and force F where it is, at this sample (its driver measures them locally:
     the collection delay is the vehicle sensors' way to the strategy, not the damper's): F_in = F_d +
     k_e·(F_d − F) (the force-error feedback; F is the force of the current now acting, the one-step
     memory that breaks the algebraic loop), the inverse model gives the current I_k from
     (x, v, F_in, I_(k−1)), clipped to the damper's range (passive-low / -high: I_min / I_max, no
     inverse). So τ1 delays the decision and τ2 its realisation, and the two are not interchangeable;
  4. the command enters the execution delay line and acts n2 = τ2·rate samples later (before that:
     I_min, or no force);
  5. an MR damper's coil lag (a first-order lag of the current, core.damper.bouc_wen) acts on the
     delayed command; the current held over the next interval is the lagged current at its middle
     (second order in the interval), and the damper's coefficients at it are held for the rhs.
Every quantity of the sample is kept in ``signals`` (CONTROL_SIGNALS) for the time loop to record.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from core.control.description import RMS_UNITS, STRATEGIES, ControlSettings
from core.control.laws import PASSIVE_HIGH, PASSIVE_LOW, SH_ADD, switching_damping
from core.damper.bouc_wen import BoucWenDamper, P_UMAX, P_UMIN, coil_control_step, compile_damper
from core.damper.held import N_HELD, held_coefficients, relaxation_table
from core.damper.inverse import InverseModel, compile_inverse, inverse_currents_into, no_inverse, scratch
from core.errors import InputError

CONTROL_SIGNALS = ("v_body_seen", "v_frame_seen", "a_body_seen", "desired_force", "command", "applied", "alpha",
                   "rule")
"""Per slot and controller sample: the car body's and frame's lateral velocity [m/s] and the car
body's acceleration [m/s²] as the controller saw them (τ1 late), the desired damper force [N], the
command (current [A] for "mr", force [N] for "ideal") and what acts at the damper (τ2 later, after
the coil lag), SH-ADD's α [rad/s] and which rule acted (0 SH, 1 ADD)."""
N_CONTROL_SIGNALS = len(CONTROL_SIGNALS)
_SENSE = 6  # core.sim.equations.N_SLOT_SENSORS (v_body, v_frame, a_body, x, v, force)

ControlModel = namedtuple("ControlModel", (
    "enabled", "strategy", "mr", "c_min", "c_max", "n1", "n2", "interval", "adaptive", "alpha_fixed",
    "alpha_slope", "alpha_offset", "alpha_min", "rms_per_unit", "gain", "body_end", "damper", "relaxation",
    "inverse"))
"""The controller as the kernels read it (``compile_control``); constant during a run. enabled 0 for
a passive run; strategy: index in STRATEGIES; mr 1 for the MR realisation; n1, n2 the delays in samples;
interval [s] the controller's sampling interval; adaptive 1 for eq. (15); rms_per_unit the
acceleration unit of eq. (15) in m/s²; gain k_e; body_end (n_slots,) 1 where a slot's end b is on the
car body; damper: core.damper.bouc_wen.compile_damper, relaxation its core.damper.held.relaxation_table;
inverse: core.damper.inverse.compile_inverse."""

ControlData = namedtuple("ControlData", ("seen", "commands", "window", "window_sum", "current", "held", "signals",
                                         "asked", "answer", "work"))
"""The controller's run data (``control_data``): seen (n1 + 1, n_slots, 6) the collection delay line,
commands (n2 + 1, n_slots) the execution delay line, window (w, n_slots) the squared accelerations of
α's RMS window and window_sum (n_slots,) their sum, current (n_slots,) the coil's current, held
(n_slots,) the current the slots' coefficients were last evaluated at, signals (n_slots,
N_CONTROL_SIGNALS) the last sample's CONTROL_SIGNALS, asked (4, n_slots) the inverse model's inputs
(x, v, F_in, I_(k−1): its last row is the previous sample's commands), answer (n_slots,) its
currents, work its scratch (core.damper.inverse.scratch)."""


def compile_control(settings: ControlSettings | None, damper: BoucWenDamper, inverse: InverseModel | None,
                    body_end: np.ndarray) -> ControlModel:
    """The ControlModel of ``settings`` (None: a passive run, the controller disabled) with the MR damper
    ``damper`` and its inverse model (needed for the "mr" realisation of a switching strategy; its
    sample rate must be the controller's, since I_(k−1) is one of its samples back)."""
    body_end = np.ascontiguousarray(body_end, dtype=np.int64)
    if settings is None or not settings.controlled:
        settings, enabled = ControlSettings(strategy="passive-low", damper="ideal"), 0
    else:
        enabled = 1
    mr = settings.damper == "mr"
    needs_inverse = settings.needs_inverse
    if needs_inverse:
        if inverse is None:
            raise InputError("ControlSettings: the MR damper needs an inverse model (core.damper.inverse)")
        if abs(inverse.sample_rate - settings.rate) > 1e-9 * settings.rate:
            raise InputError(f"the inverse model was trained at {inverse.sample_rate:g} Hz but the controller samples at "
                             f"{settings.rate:g} Hz: its I(k-1) input is one sample back, so train it at the controller's "
                             f"rate (semirail damper train-inverse --fs {settings.rate:g})")
    n1, n2 = settings.delay_samples()
    net = compile_inverse(inverse) if needs_inverse else no_inverse()
    return ControlModel(enabled, STRATEGIES.index(settings.strategy), int(mr), float(settings.c_min),
                        float(settings.c_max), n1, n2, 1.0 / settings.rate, int(settings.alpha == "adaptive"),
                        settings.fixed_alpha(), float(settings.alpha_slope), float(settings.alpha_offset),
                        float(settings.alpha_min), RMS_UNITS[settings.rms_unit], float(settings.feedback_gain),
                        body_end, compile_damper(damper), relaxation_table(damper), net)


def control_data(model: ControlModel, settings: ControlSettings | None) -> ControlData:
    """Fresh run data for ``model``: the delay lines at rest (the MR command at its lowest control)."""
    n_slots = model.body_end.size
    window = int(round(settings.rms_window * settings.rate)) if settings is not None and model.adaptive else 1
    rest = model.damper[P_UMIN] if model.mr else 0.0
    asked = np.zeros((4, n_slots))
    asked[3] = rest
    return ControlData(np.zeros((model.n1 + 1, n_slots, _SENSE)), np.full((model.n2 + 1, n_slots), rest),
                       np.zeros((max(window, 1), n_slots)), np.zeros(n_slots), np.full(n_slots, rest),
                       np.full(n_slots, rest), np.zeros((n_slots, N_CONTROL_SIGNALS)), asked, np.zeros(n_slots),
                       scratch(model.inverse, n_slots))


@njit(cache=True, nogil=True, error_model="numpy")
def control_sample(k, model, data, sensors, slot_command, slot_held):
    """Controller sample k: read ``sensors`` (n_slots, 6), update ``data``, write the held commands
    (slot_command (n_slots,) for "ideal", slot_held (n_slots, N_HELD) for "mr"). Module docstring."""
    seen, commands, window, signals, asked = data.seen, data.commands, data.window, data.signals, data.asked
    damper = model.damper
    lines1, lines2, width = seen.shape[0], commands.shape[0], window.shape[0]
    n_slots = sensors.shape[0]
    switching = model.mr == 1 and model.strategy != PASSIVE_LOW and model.strategy != PASSIVE_HIGH
    # the ring buffers' places of this sample, once (not per slot): written at k, read back a line later
    new1, old1, new2, old2, in_window = k % lines1, (k + 1) % lines1, k % lines2, (k + 1) % lines2, k % width
    for i in range(n_slots):
        # 1. collection delay: written at k, read back n1 samples later (zeros before the first write)
        for j in range(sensors.shape[1]):
            seen[new1, i, j] = sensors[i, j]
        v_body, v_frame, a_body = seen[old1, i, 0], seen[old1, i, 1], seen[old1, i, 2]
        v = seen[old1, i, 4]  # the damper's velocity the desired force is made of, as the strategy saw it
        # α: fixed (eq. 14) or from the RMS of the seen acceleration over the window (eq. 15)
        alpha = model.alpha_fixed
        if model.adaptive == 1:
            square = (a_body / model.rms_per_unit) ** 2
            data.window_sum[i] += square - window[in_window, i]
            window[in_window, i] = square
            rms = math.sqrt(max(data.window_sum[i], 0.0) / width) if k + 1 >= width else 0.0
            alpha = max(model.alpha_min, model.alpha_slope * rms + model.alpha_offset)
        # 2. the strategy's law
        c, rule = switching_damping(model.strategy, v_body, v_frame, a_body, alpha, model.c_min, model.c_max)
        desired = c * v
        signals[i, 0], signals[i, 1], signals[i, 2], signals[i, 3] = v_body, v_frame, a_body, desired
        signals[i, 6] = alpha if model.strategy == SH_ADD else math.nan
        signals[i, 7] = rule
        # the damper's own loop reads its stroke, velocity and force where it is, at this sample
        asked[0, i], asked[1, i] = sensors[i, 3], sensors[i, 4]
        asked[2, i] = desired + model.gain * (desired - sensors[i, 5])
    # 3. the commands: the inverse model for every slot at once (its activations in vector lanes)
    if switching:
        inverse_currents_into(asked, model.inverse, data.work, data.answer)
    for i in range(n_slots):
        if model.mr == 0:
            command = signals[i, 3]
        elif model.strategy == PASSIVE_LOW:
            command = damper[P_UMIN]
        elif model.strategy == PASSIVE_HIGH:
            command = damper[P_UMAX]
        else:
            command = min(max(data.answer[i], damper[P_UMIN]), damper[P_UMAX])
        asked[3, i] = command  # I_(k−1) of the next sample
        # 4. execution delay
        commands[new2, i] = command
        applied = commands[old2, i]
        # 5. the damper: an ideal force, or the MR damper's coil and coefficients
        if model.mr == 0:
            slot_command[i] = applied
        else:
            middle = coil_control_step(data.current[i], applied, 0.5 * model.interval, damper)
            data.current[i] = coil_control_step(data.current[i], applied, model.interval, damper)
            if middle != data.held[i]:  # the laws in the current only when it changed (often saturated)
                held_coefficients(middle, damper, model.relaxation, slot_held, i)
                data.held[i] = middle
            applied = middle
        signals[i, 4], signals[i, 5] = command, applied


def held_at_rest(model: ControlModel, n_slots: int) -> np.ndarray:
    """The MR slots' coefficients at the damper's lowest control, (n_slots, N_HELD) (before the first
    sample acts)."""
    held = np.zeros((n_slots, N_HELD))
    for i in range(n_slots):
        held_coefficients(model.damper[P_UMIN], model.damper, model.relaxation, held, i)
    return held
