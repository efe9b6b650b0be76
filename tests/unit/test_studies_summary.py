"""core.studies.summary: a run's safety indices, where a failed run ended, and what the project keeps.

References: the run's own derailment coefficient and unloading ratio (core.sim.run forms them from
the contact forces: a second path to the raw maxima and to the sign of Q toward the track centre);
at constant speed the track position is s = s0 + V·t.
"""

from __future__ import annotations

import math

import h5py
import numpy as np
import pytest

from core.evaluate.safety import EVALUATIONS, SafetyIndex
from core.project.codec import read_description, write_description
from core.sim.run import RunSettings
from core.studies import single_run
from core.studies.results import RunSummary, StudyResults
from core.track import IrregularitySettings


def _settings(**change):
    return RunSettings(speed=200 / 3.6, duration=3.0, settling_time=1.0, start_position=50.0,
                       irregularity=IrregularitySettings(seed=1, length=1000.0), **change)


def test_every_rule_is_evaluated_and_the_raw_maxima_are_the_runs_own(vehicle, table):
    result, summary = single_run(vehicle, _settings(), table=table)
    assert not summary.failed and math.isnan(summary.event_position)
    assert [(i.rule, i.index) for i in summary.safety] == [(e.rule, e.index) for e in EVALUATIONS]
    after = result.t > 1.0
    raw = {i.index: i for i in summary.safety if i.rule == "raw"}
    assert raw["derailment"].value == pytest.approx(np.nanmax(result.derailment_coefficient[after]), rel=1e-12)
    assert raw["unloading"].value == pytest.approx(np.nanmax(result.unloading_ratio[after]), rel=1e-12)
    assert summary.max_derailment == raw["derailment"].value and summary.max_unloading == raw["unloading"].value
    # where: the sample of the worst wheel, its time and the vehicle's position then
    worst = raw["unloading"]
    k = int(np.argmin(np.abs(result.t - worst.time)))
    assert result.unloading_ratio[k, worst.wheelset, ("left", "right").index(worst.side)] == worst.value
    assert worst.position == pytest.approx(50.0 + 200 / 3.6 * worst.time, rel=1e-12)
    assert summary.simulated_time == pytest.approx(3.0)
    assert summary.realtime_factor == pytest.approx(3.0 / summary.wall_time_s)


def test_a_sweep_cases_raw_only_summary_keeps_the_same_maxima_and_ride_indices(vehicle, table):
    # second path: the same run summarised by every rule; the raw-only summary a study case uses must
    # give the same W and raw maxima, bit for bit, and only the raw indices
    from core.studies.summary import RAW_ONLY, summarize_run

    result, full = single_run(vehicle, _settings(), table=table)
    raw_only = summarize_run(result, evaluations=RAW_ONLY)
    assert [(i.rule, i.index) for i in raw_only.safety] == [("raw", "derailment"), ("raw", "unloading")]
    assert (raw_only.max_derailment, raw_only.max_unloading) == (full.max_derailment, full.max_unloading)
    np.testing.assert_array_equal(raw_only.ride_lateral, full.ride_lateral)
    np.testing.assert_array_equal(raw_only.ride_vertical, full.ride_vertical)


def test_a_failed_run_says_when_and_where_it_ended(vehicle, table):
    # a flange-climb check of 10 µm trips at the first check, at the settling time
    result, summary = single_run(vehicle, _settings(flange_climb_limit=1e-5), table=table)
    assert summary.failed and summary.status == result.status != "ok"
    assert 1.0 <= summary.event_time < 1.1
    assert summary.event_position == pytest.approx(50.0 + 200 / 3.6 * summary.event_time, rel=1e-9)
    # the realtime factor is over the time the run got through, not its planned duration
    assert summary.simulated_time == pytest.approx(result.t[-1]) and summary.simulated_time < 1.1
    assert summary.realtime_factor == pytest.approx(result.t[-1] / summary.wall_time_s)


def test_the_project_keeps_the_indices_their_limits_and_places(vehicle, table, tmp_path):
    _, summary = single_run(vehicle, _settings(), table=table)
    with h5py.File(tmp_path / "p.h5", "w") as f:
        write_description(f.create_group("studies"), StudyResults(last_run=summary))
    with h5py.File(tmp_path / "p.h5") as f:
        kept = read_description(f["studies"], StudyResults).last_run
    assert kept.safety == summary.safety and kept.limits_exceeded == summary.limits_exceeded
    assert kept.simulated_time == summary.simulated_time


def test_limits_exceeded_are_the_indices_above_their_limits():
    over = SafetyIndex(index="unloading", value=1.0, limit=0.6)
    under = SafetyIndex(index="derailment", value=0.3, limit=0.8)
    assert RunSummary(safety=(over, under)).limits_exceeded == (over,)
    assert RunSummary().limits_exceeded == () and math.isnan(RunSummary().realtime_factor)
