"""The indices of one run: Sperling ride index at the measuring points, Q/P and ΔP/P by the rules of
core.evaluate.safety (the raw maxima among them), how far the run got and, if it ended early, where."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from core.evaluate import RideIndexSettings, sperling_index
from core.evaluate.safety import EVALUATIONS, SafetyIndex, evaluate_safety
from core.sim.run import MEASURING_POINTS, RunResult
from core.studies.results import RunSummary

RIDE_POINT = MEASURING_POINTS.index("floor_bogie_1")
"""The default measuring point of the ride index: the floor above the leading bogie (issue 5)."""
TOWARD_CENTRE = np.array([-1.0, 1.0])
"""Per side (left, right): the sign that turns a wheel's lateral force along +y into the force toward the
track centre (y points to the left), as RunResult.derailment_coefficient takes it."""


RAW_ONLY = tuple(e for e in EVALUATIONS if e.rule == "raw")
"""The safety rules a sweep case keeps (max_derailment, max_unloading): the standards' filters and
statistics of the other rules cost about a fifth of a 20 s case and a study stores none of them."""


def summarize_run(result: RunResult, ride: RideIndexSettings = RideIndexSettings(),
                  evaluations=EVALUATIONS) -> RunSummary:
    """The indices of a run: Sperling W lateral/vertical at every measuring point (18 s sections
    after the run's settling time), Q/P and ΔP/P after settling by every rule of ``evaluations``
    (core.evaluate.safety; they must include the raw ones: max_derailment and max_unloading are the raw
    maxima), status, where the run ended and timing.

    W is NaN when the run ended before one section was complete (a diverged run, say).
    """
    settings = result.settings
    after = result.t > settings.settling_time
    lateral, vertical = [], []
    for point in range(len(result.measuring_points)):
        for axis, direction, out in ((1, "lateral", lateral), (2, "vertical", vertical)):
            signal = result.body_acceleration[after, point, axis]
            out.append(_ride_index(signal, settings.output_rate, direction, ride, result.status))
    safety = _safety(result, evaluations)
    raw = {index.index: index.value for index in safety if index.rule == "raw"}
    return RunSummary(
        speed=settings.speed, duration=settings.duration, seed=settings.irregularity.seed,
        status=result.status, event_time=result.event_time, event_position=_event_position(result),
        simulated_time=float(result.t[-1]) if result.t.size else 0.0,
        measuring_points=tuple(result.measuring_points),
        ride_lateral=tuple(lateral), ride_vertical=tuple(vertical),
        max_derailment=raw["derailment"], max_unloading=raw["unloading"], safety=safety,
        wall_time_s=result.wall_time_s)


def _ride_index(signal: np.ndarray, fs: float, direction: str, ride: RideIndexSettings, status: str) -> float:
    """W of one channel, NaN when the run stopped early or left less than one section."""
    if status != "ok" or signal.size < ride.section_length * fs:
        return math.nan
    return sperling_index(signal, fs, direction, dataclasses.replace(ride, settling_time=0.0)).W


def _safety(result: RunResult, evaluations):
    """Q/P and ΔP/P of every wheel by every rule of ``evaluations``, from the contact forces of the run."""
    columns = result.contact_columns
    load = result.contact[..., columns.index("P")]
    lateral = result.contact[..., columns.index("Q")] * TOWARD_CENTRE
    return evaluate_safety(result.t, result.s, load, lateral, result.unloading_ratio,
                           result.settings.settling_time, evaluations)


def _event_position(result: RunResult) -> float:
    """Track position [m] of the vehicle's reference when the run ended early (NaN for a complete run):
    the last sample's position carried on at the last sample's speed to the event time."""
    if not math.isfinite(result.event_time):
        return math.nan
    if not result.t.size:
        return result.settings.start_position + result.settings.speed * result.event_time
    return float(result.s[-1] + result.speed[-1] * (result.event_time - result.t[-1]))


def failure_text(summary: RunSummary) -> str:
    """What ended a failed run, when and where, in one line ("" for a run that ran its course)."""
    if not summary.failed:
        return ""
    when = (f" at t = {summary.event_time:.2f} s, s = {summary.event_position:.1f} m"
            if math.isfinite(summary.event_time) else "")
    return (f"{summary.status.replace('_', ' ')}{when}: the run stopped after {summary.simulated_time:.2f} s "
            f"of {summary.duration:g} s")


def exceedance_text(index: SafetyIndex, wheelsets: tuple[str, ...] = ()) -> str:
    """An index above its limit in one line: value, limit, rule, and where (time, track position, wheel)
    as far as it is known.

    wheelsets: the wheelsets' names in contact order (their numbers from 1 when not given)."""
    where = []
    if math.isfinite(index.time):
        where.append(f"t = {index.time:.2f} s, s = {index.position:.1f} m")
    if index.wheelset >= 0:
        name = wheelsets[index.wheelset] if index.wheelset < len(wheelsets) else f"wheelset {index.wheelset + 1}"
        where.append(f"{name} {index.side}")
    return f"{index.symbol} {index.value:.3f} > {index.limit:g} ({index.rule})" + (
        f" at {', '.join(where)}" if where else "")
