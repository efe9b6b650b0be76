"""What a semi-active controller is: its strategy, gains, delays, sampling rate and damper realisation
(the description the user edits; core.control.compile turns it into the arrays the time loop reads).

Signals (paper Sec. 3.1, eqs. 11–15): ẋ2 the car body's absolute lateral velocity at a damper's
car-body attachment point, ẋ1 the bogie frame's at its frame point, ẍ2 the car body's lateral
acceleration there, all in the track frame [m/s, m/s²]. The desired force on the car body is
−c·(ẋ2 − ẋ1) with c switched between c_max and c_min:
    sh (eq. 11)       c_max where ẋ2·(ẋ2 − ẋ1) ≥ 0
    add (eq. 12)      c_max where ẍ2·(ẋ2 − ẋ1) ≥ 0
    sh-add (eq. 13)   the sh rule where ẍ2² − α²·ẋ2² ≤ 0, the add rule elsewhere; α fixed by eq. (14),
                      α = 2π·f_cross, or adaptive by eq. (15), α = a·RMS(ẍ2) + b over the last
                      ``rms_window`` seconds (RMS = 0 before a whole window has passed), RMS in
                      ``rms_unit`` (the paper's errata: g, with which α stays near 30–55 rad/s), and
                      α clamped to at least ``alpha_min``
    ground-hook       c_max where −ẋ1·(ẋ2 − ẋ1) ≥ 0 (the frame's absolute velocity damped)
    passive-low/-high the MR damper held at its lowest / highest control (an ideal damper: c_min / c_max)
    passive           the car's own lateral dampers (no controller)

Delays: the sensors' signals reach the controller τ1 later (collection delay), its command reaches
the damper τ2 later (execution delay). Both are whole samples of the controller's rate: a τ that is not
is refused with a message (rather than rounded, so a delay study gets the delays it names). The
controller samples on its own clock, between the vehicle's integration steps where they fall; its
commands act from the end of the step a sample falls in, a computation latency of 0 to one step (0–0.625
ms at the automatic step) on top of τ1 and τ2 (core.sim.run, Controller).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from core.errors import InputError
from core.params import check_ranges, param

STRATEGIES = ("passive", "passive-low", "passive-high", "sh", "add", "sh-add", "ground-hook")
"""Control strategies by name; the index is the kernel's strategy number (core.control.laws)."""
CONTROLLED = STRATEGIES[1:]
"""The strategies that put the controllable damper into the slots (all but the car's own dampers)."""
REALISATIONS = ("ideal", "mr")
"""How the desired force is produced: "ideal" exactly (an ideal actuator, for checking controllers apart
from the damper), "mr" by the MR damper through its inverse model with force feedback (Fig. 16)."""
ALPHA_MODES = ("fixed", "adaptive")
RMS_UNITS = {"g": 9.80665, "m/s2": 1.0}
"""Units of the acceleration RMS in eq. (15), with their size in m/s²."""
REFERENCES = ("passive", "passive-low", "passive-high")
"""What an improvement is measured against: (W_ref − W) / W_ref on the same track and seed."""


@dataclass(frozen=True)
class ControlSettings:
    """A semi-active controller of the four secondary lateral damper slots."""

    strategy: str = "sh-add"
    damper: str = "mr"
    c_max: float = param(1e5, "N s/m", 0.0, 1e7, doc="damping of the 'on' state (paper: 1e5)",
                         label="c_max", display_unit="kN s/m")
    c_min: float = param(100.0, "N s/m", 0.0, 1e7, doc="damping of the 'off' state (paper: 100)",
                         label="c_min", display_unit="kN s/m")
    tau1: float = param(0.0, "s", 0.0, 0.5, doc="collection delay, sensors to controller", label="τ1",
                        display_unit="ms")
    tau2: float = param(0.0, "s", 0.0, 0.5, doc="execution delay, controller to damper", label="τ2",
                        display_unit="ms")
    rate: float = param(1000.0, "Hz", 10.0, 20000.0, doc="the controller's sampling rate", label="rate")
    alpha: str = "adaptive"
    f_cross: float = param(5.0, "Hz", 0.01, 100.0, doc="crossover frequency of the fixed α = 2π·f_cross (eq. 14)",
                           label="f_cross")
    alpha_slope: float = param(-614.0, "rad/s", -1e5, 1e5, doc="a of eq. (15): α = a·RMS(ẍ2) + b, per unit of RMS",
                               label="a")
    alpha_offset: float = param(55.74, "rad/s", -1e5, 1e5, doc="b of eq. (15)", label="b")
    alpha_min: float = param(1.0, "rad/s", 0.0, 1e4, doc="the least α of eq. (15) (kept positive)", label="α_min")
    rms_window: float = param(10.0, "s", 0.001, 3600.0, doc="the RMS window of eq. (15)", label="RMS window")
    rms_unit: str = "g"
    feedback_gain: float = param(0.5, "", 0.0, 0.99, doc="force-error feedback k_e of the MR damper's loop "
                                 "(stable for k_e < 1; core.damper.tracking)", label="k_e")

    def __post_init__(self):
        check_ranges(self)
        for name, value, allowed in (("strategy", self.strategy, STRATEGIES), ("damper", self.damper, REALISATIONS),
                                     ("alpha", self.alpha, ALPHA_MODES), ("rms_unit", self.rms_unit, RMS_UNITS)):
            if value not in allowed:
                raise InputError(f"ControlSettings.{name} must be one of {', '.join(allowed)}, got {value!r}")
        if self.c_min > self.c_max:
            raise InputError(f"ControlSettings: c_min ({self.c_min:g} N s/m) must not exceed c_max "
                             f"({self.c_max:g} N s/m)")
        for name in ("tau1", "tau2"):
            samples = getattr(self, name) * self.rate
            if abs(samples - round(samples)) > 1e-6:
                raise InputError(f"ControlSettings.{name} = {getattr(self, name) * 1e3:g} ms is not a whole number "
                                 f"of controller samples ({1e3 / self.rate:g} ms at {self.rate:g} Hz)")

    @property
    def controlled(self) -> bool:
        """True when the slots hold the controllable damper (every strategy but "passive")."""
        return self.strategy != "passive"

    @property
    def needs_inverse(self) -> bool:
        """True when the controller turns desired forces into MR currents through an inverse model: an
        MR damper under a switching strategy (passive-low/high hold a current and need none)."""
        return self.damper == "mr" and self.strategy not in ("passive", "passive-low", "passive-high")

    def delay_samples(self) -> tuple[int, int]:
        """(τ1, τ2) in controller samples."""
        return int(round(self.tau1 * self.rate)), int(round(self.tau2 * self.rate))

    def reference(self, reference: str) -> "ControlSettings":
        """The settings of the reference run ``reference`` (REFERENCES) of a controlled case: that
        strategy, undelayed, on the same damper and gains."""
        if reference not in REFERENCES:
            raise InputError(f"reference must be one of {', '.join(REFERENCES)}, got {reference!r}")
        return dataclasses.replace(self, strategy=reference, tau1=0.0, tau2=0.0)

    def fixed_alpha(self) -> float:
        """α of eq. (14) [rad/s]."""
        return 2.0 * math.pi * self.f_cross
