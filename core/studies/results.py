"""What the studies of the passive vehicle return, as records the project file keeps.

Speeds in m/s, times in s, indices dimensionless; arrays shape (n,) over the
study's samples. Every record is plain data (core.project.codec stores it).
The drafts of the study page (``StudyDraft``: studies defined but not started)
are kept here too, so that they are saved with the project.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from core.errors import InputError
from core.evaluate.safety import SafetyIndex
from core.params import param

_EMPTY = lambda: np.zeros(0)  # noqa: E731 - a default factory


@dataclass(frozen=True)
class RunSummary:
    """One run's indices.

    status: "ok", or why the run ended early (core.sim.run.STATUSES) at event_time [s] and
    event_position [m] (track position of the vehicle's reference; both NaN for "ok");
    simulated_time [s]: how far it got. ride_lateral / ride_vertical: Sperling W at each of
    ``measuring_points`` (NaN when the run left no complete 18 s section); max_derailment: the
    largest Q/P of any wheel after settling; max_unloading: the largest ΔP/P; safety: Q/P and ΔP/P
    by each rule of core.evaluate.safety, the raw maxima among them, with their limits and where they
    were worst.
    """

    speed: float = param(0.0, "m/s", display_unit="km/h")
    duration: float = param(0.0, "s")
    seed: int = 0
    status: str = "ok"
    message: str = ""
    """What a case of a batch raised (status "error", core.studies.batch); empty otherwise."""
    event_time: float = param(math.nan, "s")
    measuring_points: tuple[str, ...] = ()
    ride_lateral: tuple[float, ...] = ()
    ride_vertical: tuple[float, ...] = ()
    max_derailment: float = math.nan
    max_unloading: float = math.nan
    wall_time_s: float = param(0.0, "s")
    event_position: float = param(math.nan, "m")
    simulated_time: float = param(0.0, "s")
    safety: tuple[SafetyIndex, ...] = ()

    @property
    def failed(self) -> bool:
        """True when the run ended early (any status but "ok")."""
        return self.status != "ok"

    @property
    def limits_exceeded(self) -> tuple[SafetyIndex, ...]:
        """The safety indices above their limits."""
        return tuple(index for index in self.safety if index.exceeded)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the time loop, over the time simulated (NaN unknown)."""
        return self.simulated_time / self.wall_time_s if self.simulated_time > 0 and self.wall_time_s > 0 else math.nan


@dataclass(frozen=True)
class SpeedSweepResult:
    """The passive vehicle's runs over a speed range (Fig. 19, first curve)."""

    speeds: tuple[float, ...] = ()
    runs: tuple[RunSummary, ...] = ()


@dataclass(frozen=True, eq=False)
class CriticalSpeedResult:
    """The speed-reduction method (Fig. 4).

    critical_speed [m/s]: where the last wheelset's limit cycle died out
    (NaN when it did not: see ``finding``). finding: "found", "stable_at_start"
    (no limit cycle even at the start speed: the critical speed is above it) or
    "hunting_at_end" (still hunting at the final speed: it is below that) or "ended_early" (the
    run stopped before its end speed, ``status`` says why: flange climb, wheel lift, diverged).
    t, speed, lateral, envelope: the time histories behind the finding
    (lateral displacement [m] of the wheelset whose cycle lasted longest, and its running peak [m]).
    """

    critical_speed: float = param(math.nan, "m/s", display_unit="km/h")
    finding: str = "found"
    start_speed: float = param(0.0, "m/s", display_unit="km/h")
    deceleration: float = param(0.0, "m/s2")
    threshold: float = param(0.0, "m", display_unit="mm")
    status: str = "ok"
    t: np.ndarray = field(default_factory=_EMPTY)
    speed: np.ndarray = field(default_factory=_EMPTY)
    lateral: np.ndarray = field(default_factory=_EMPTY)
    envelope: np.ndarray = field(default_factory=_EMPTY)


@dataclass(frozen=True, eq=False)
class CurveResult:
    """Curve negotiation (Fig. 6): safety indices over distance.

    s [m]: track position of the vehicle; derailment: the largest Q/P of the
    vehicle's wheels at each sample; unloading: the largest ΔP/P; curvature
    [1/m] of the layout at s; max_*: their maxima after settling.
    """

    speed: float = param(0.0, "m/s", display_unit="km/h")
    status: str = "ok"
    s: np.ndarray = field(default_factory=_EMPTY)
    curvature: np.ndarray = field(default_factory=_EMPTY)
    derailment: np.ndarray = field(default_factory=_EMPTY)
    unloading: np.ndarray = field(default_factory=_EMPTY)
    max_derailment: float = math.nan
    max_unloading: float = math.nan


@dataclass(frozen=True)
class StudyDraft:
    """A study defined on the study page but not started: its name and its definition as JSON text.

    The definition is the page's form (app.gui.pages.study_setup.StudySetup.to_json), not the
    engine's Study.definition: building that needs the project's inputs and a grid the engine
    accepts, and a draft must keep whatever the user typed, including "the project's controller at
    start". The core only checks that it is a JSON object; the page reads it. Started, the study
    leaves the drafts: its definition and cases go to the results area (core.project.results_store).
    """

    name: str
    definition: str

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError("study draft: name must not be empty")
        try:
            data = json.loads(self.definition)
        except (TypeError, ValueError) as exc:
            raise InputError(f"study draft {self.name}: definition is not JSON text ({exc})") from None
        if not isinstance(data, dict):
            raise InputError(f"study draft {self.name}: definition must be a JSON object, "
                             f"got {type(data).__name__}")


@dataclass(frozen=True, eq=False)
class StudyResults:
    """The latest result of each passive-vehicle study of a project (None before it ran), and the
    drafts of the study page in the order they were made (names unique)."""

    last_run: RunSummary | None = None
    speed_sweep: SpeedSweepResult | None = None
    critical_speed: CriticalSpeedResult | None = None
    curve: CurveResult | None = None
    drafts: tuple[StudyDraft, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "drafts", tuple(self.drafts))
        if not all(isinstance(d, StudyDraft) for d in self.drafts):
            raise InputError("study drafts: every draft must be a StudyDraft")
        names = [d.name for d in self.drafts]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise InputError(f"study drafts: names repeat ({', '.join(repeated)})")
