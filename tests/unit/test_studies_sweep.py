"""core.studies.sweep: case expansion and keys, a resumed study equal to an uninterrupted one whatever
the workers, shared reference runs, failed cases kept with their status."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from core.control import ControlSettings
from core.errors import InputError
from core.project import new_project, save_project
from core.sim.run import RunSettings
from core.sim.track_support import TrackSupport
from core.studies import sweep

BASE = dict(run=RunSettings(duration=20.0, settling_time=2.0, track_support=TrackSupport.rigid()),
            control=ControlSettings())


def _project(tmp_path, name="p.h5"):
    path = tmp_path / name
    save_project(new_project(), path)
    return path


def _small_map(name="dm"):
    return sweep.delay_map(name, [250 / 3.6], ["sh"], [0.0, 0.02], [0.0, 0.02], [1], **BASE)


def test_a_delay_map_expands_to_its_grid_plus_one_shared_reference(car):
    cases = sweep.case_inputs(_small_map(), car)
    assert len(cases) == 4 + 1
    reference = cases[0]
    assert reference.controller is None and not reference.reference_key
    assert {c.reference_key for c in cases[1:]} == {reference.key}
    # another grid on the same speed and seed needs the same reference run: the same key
    other = sweep.case_inputs(sweep.delay_map("x", [250 / 3.6], ["sh-add"], [0.05], [0.0], [1], **BASE), car)
    assert other[0].key == reference.key
    # the key follows what makes the result, and nothing else
    heavier = dataclasses.replace(car, bodies=tuple(dataclasses.replace(b, mass=b.mass + 1.0) if b.role == "car_body"
                                                    else b for b in car.bodies))
    assert sweep.case_inputs(_small_map(), heavier)[0].key != reference.key
    assert sweep.case_inputs(_small_map(name="renamed"), car)[0].key == reference.key


def test_a_resumed_study_stores_what_an_uninterrupted_one_does(tmp_path, car):
    # the first run is cancelled after two cases; the second skips them and runs the rest. Another
    # file runs the whole study at once on one worker: the stored values agree bit for bit, whatever
    # the order in which cases finished or the number of workers
    interrupted, whole = _project(tmp_path, "a.h5"), _project(tmp_path, "b.h5")
    study = _small_map()
    seen = []
    first = sweep.run_study(study, interrupted, car, workers=1, progress=seen.append, cancel=lambda: len(seen) >= 2)
    assert first["cancelled"] and first["run"] == 2
    second = sweep.run_study(study, interrupted, car, workers=2)
    assert second["skipped"] == 2 and second["run"] == 3 and not second["cancelled"]
    sweep.run_study(study, whole, car, workers=1)
    a, b = sweep.load_study(interrupted, study.name), sweep.load_study(whole, study.name)
    order_a, order_b = np.argsort(a.keys), np.argsort(b.keys)
    assert sorted(a.keys) == sorted(b.keys)
    for column in a.values:
        if column == "wall_time":
            continue
        np.testing.assert_array_equal(a.values[column][order_a], b.values[column][order_b])
    assert set(a.status) == {"ok"}
    lateral = a.values["W_lateral"][:, 0]
    assert np.all((lateral > 0.5) & (lateral < 5.0))  # one complete 18 s section each
    assert seen[-1].done == 2 and seen[-1].total == 5


def test_worker_processes_store_what_threads_do_and_stop_when_cancelled(tmp_path, car):
    # the "processes" executor (the GUI's: a case's Python work never holds the GUI's interpreter): a
    # first run on one process cancelled after two cases, resumed on two processes, agrees bit for bit
    # with the whole study on one thread
    spawned, threaded = _project(tmp_path, "p.h5"), _project(tmp_path, "t.h5")
    study = _small_map()
    seen = []
    first = sweep.run_study(study, spawned, car, executor="processes", workers=1, progress=seen.append,
                            cancel=lambda: len(seen) >= 2)
    assert first["cancelled"] and first["run"] == 2
    second = sweep.run_study(study, spawned, car, executor="processes", workers=2)
    assert second["skipped"] == 2 and second["run"] == 3
    sweep.run_study(study, threaded, car, executor="local", workers=1)
    a, b = sweep.load_study(spawned, study.name), sweep.load_study(threaded, study.name)
    order_a, order_b = np.argsort(a.keys), np.argsort(b.keys)
    assert sorted(a.keys) == sorted(b.keys) and set(a.status) == {"ok"}
    for column in ("W_lateral", "W_vertical", "max_derailment", "max_unloading", "tau1", "tau2"):
        np.testing.assert_array_equal(a.values[column][order_a], b.values[column][order_b])
    with pytest.raises(InputError, match="'local', 'processes' or 'dask:ADDRESS'"):
        sweep.run_study(study, threaded, car, executor="cores")


def test_a_failing_case_is_stored_with_its_status_and_the_study_goes_on(tmp_path, car):
    # passive-high as an ideal 1e5 N s/m damper acting 20 ms late destabilises the car: that case ends
    # early with its status; the undelayed one runs
    study = sweep.parameter_sweep("sweep", [("control.tau2", [0.0, 0.02])], [1],
                                  **(BASE | {"control": ControlSettings(damper="ideal", strategy="passive-high")}))
    path = _project(tmp_path)
    report = sweep.run_study(study, path, car)
    stored = sweep.load_study(path, "sweep")
    by_delay = {v: s for v, s in zip(stored.values["axes"][:, 0], stored.status)}
    assert report["failed"] == 1 and by_delay[0.0] == "ok" and by_delay[0.02] != "ok"


def test_parameters_name_their_field_and_bad_ones_are_refused(car):
    study = sweep.parameter_sweep("p", [("vehicle.lateral_damper_1a.device.c_low", [1e4, 2e4])], [1], **BASE)
    cases = sweep.case_inputs(study, car)
    lows = sorted(next(e for e in c.vehicle.elements if e.name == "lateral_damper_1a").device.c_low
                  for c in cases if c.values)
    assert lows == [1e4, 2e4]
    with pytest.raises(InputError, match="no element or body 'nothing'"):
        sweep.case_inputs(sweep.parameter_sweep("p", [("vehicle.nothing.mass", [1.0])], **BASE), car)
    with pytest.raises(InputError, match="not a numeric field"):
        sweep.case_inputs(sweep.parameter_sweep("p", [("control.strategy", [1.0])], **BASE), car)


def test_a_dask_cluster_stores_the_same_cases_as_local_threads(tmp_path, car):
    # the optional executor (semirail[dask]): a LocalCluster of two worker processes on this machine,
    # started by the CLI in a process of its own (a cluster's threads stay behind in the process that
    # started it, where they must not meet the GUI tests' Qt threads)
    pytest.importorskip("dask.distributed")
    local, cluster = _project(tmp_path, "local.h5"), _project(tmp_path, "dask.h5")
    options = ["--name", "seeds", "--seeds", "1,2", "--speed", "300", "--strategy", "sh-add", "--workers", "2"]
    command = [sys.executable, "-m", "app.cli", "study", "seeds", "--project", str(cluster), *options,
               "--scheduler", "local"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=Path(__file__).parents[2])
    assert done.returncode == 0, done.stderr[-2000:]
    report = json.loads(done.stdout)
    assert report["run"] == 4 and report["failed"] == 0  # two seeds, each with its reference
    from app.cli import main
    assert main(["study", "seeds", "--project", str(local), *options]) == 0
    a, b = sweep.load_study(local, "seeds"), sweep.load_study(cluster, "seeds")
    order_a, order_b = np.argsort(a.keys), np.argsort(b.keys)
    assert sorted(a.keys) == sorted(b.keys)
    for column in ("W_lateral", "W_vertical", "max_unloading", "seed"):
        np.testing.assert_array_equal(a.values[column][order_a], b.values[column][order_b])


def test_the_cli_runs_a_delay_map_and_shows_what_the_stored_cases_give(tmp_path, capsys):
    # second computation: the improvements `study summary` reports against W read back from the stored
    # cases (1 − W / W_reference); the speed is reported as typed (km/h), not as its m/s rounding
    from app.cli import main

    path = _project(tmp_path)
    assert main(["study", "delay-map", "--project", str(path), "--name", "dm", "--speeds", "250",
                 "--strategies", "sh", "--tau1", "0,20", "--tau2", "0", "--duration", "19", "--settling", "1",
                 "--workers", "1"]) == 0
    capsys.readouterr()
    assert main(["study", "summary", "--project", str(path), "--name", "dm"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["cases_total"], summary["cases_done"], summary["cases_failed"]) == (3, 3, 0)
    (shown,) = summary["results"]
    assert shown["strategy"] == "sh" and shown["speed_kmh"] == 250.0 and shown["failed_cases"] == 0
    stored = sweep.load_study(path, "dm")
    w = {(s, round(t1 * 1e3)): value[0] for s, t1, value in   # W at the first measuring point, as shown
         zip(stored.values["strategy"], stored.values["tau1"], stored.values["W_lateral"])}
    from core.control import STRATEGIES
    reference, sh = STRATEGIES.index("passive"), STRATEGIES.index("sh")
    assert shown["reference_W"] == pytest.approx(w[(reference, 0)], rel=1e-12)
    for tau1 in (0, 20):
        assert shown["improvement"][f"tau1={tau1}ms,tau2=0ms"] == pytest.approx(
            1.0 - w[(sh, tau1)] / w[(reference, 0)], rel=1e-9)
    # R: rows τ1, columns τ2, the stored W; the boundary is empty where every case beats the reference
    assert shown["tau1_ms"] == [0.0, 20.0] and shown["tau2_ms"] == [0.0]
    assert shown["R"] == [[w[(sh, 0)]], [w[(sh, 20)]]]
    assert shown["improvement_at_zero"] == shown["improvement"]["tau1=0ms,tau2=0ms"]
    assert shown["boundary"] == [] and shown["effective_share"] is None  # one τ2: the grid has no area
    assert shown["permissible_tau1_ms"] == {"tau2_0": 20.0} and shown["permissible_at_least"]["tau1_tau2_0"]
    assert main(["study", "show", "--project", str(path), "--name", "dm"]) == 0  # the older name
    assert json.loads(capsys.readouterr().out) == summary
    assert main(["study", "summary", "--project", str(path), "--name", "other"]) == 2
    assert "other" in capsys.readouterr().err   # a study that is not there is named

    # export: the same R in a CSV (9 significant digits), the boundary's file with its header
    assert main(["study", "export", "--project", str(path), "--name", "dm", "--csv", str(tmp_path / "csv")]) == 0
    files = json.loads(capsys.readouterr().out)["files"]
    assert sorted(Path(f).name for f in files) == ["dm_sh_250kmh_R.csv", "dm_sh_250kmh_boundary.csv",
                                                    "dm_sh_250kmh_improvement.csv"]
    exported = np.loadtxt(tmp_path / "csv" / "dm_sh_250kmh_R.csv", delimiter=",", skiprows=2, ndmin=2)
    np.testing.assert_allclose(exported[:, 1:], np.array(shown["R"]), rtol=1e-8)
    assert main(["study", "export", "--project", str(path), "--name", "dm", "--csv",
                 str(tmp_path / "missing" / "csv")]) == 2
    assert "does not exist" in capsys.readouterr().err

    # the same study on worker processes stores the same values, bit for bit
    other = _project(tmp_path, "processes.h5")
    assert main(["study", "delay-map", "--project", str(other), "--name", "dm", "--speeds", "250",
                 "--strategies", "sh", "--tau1", "0,20", "--tau2", "0", "--duration", "19", "--settling", "1",
                 "--workers", "2", "--processes"]) == 0
    again = sweep.load_study(other, "dm")
    assert sorted(again.keys) == sorted(stored.keys)
    order, order_again = np.argsort(stored.keys), np.argsort(again.keys)
    np.testing.assert_array_equal(stored.values["W_lateral"][order], again.values["W_lateral"][order_again])
    assert main(["study", "delay-map", "--project", str(other), "--name", "dm", "--processes",
                 "--scheduler", "local"]) == 2
    assert "choose one" in capsys.readouterr().err


def test_a_case_key_is_the_content_key_of_its_whole_inputs(car):
    # second computation: content_key (canonical JSON of the whole dict, sort_keys) of every part's plain
    # image, against the key put together from the parts' texts with the large ones serialised once
    from core import __version__
    from core.project.results_store import content_key

    for case in sweep.case_inputs(_small_map(), car)[:3]:
        c = case.controller
        whole = {"vehicle": sweep._plain(case.vehicle), "run": sweep._plain(case.run), "engine": __version__,
                 "controller": None if c is None else {"control": sweep._plain(c.settings),
                                                       "damper": sweep._plain(c.damper),
                                                       "inverse": sweep._plain(c.inverse)}}
        assert case.key == content_key(whole)


_KILLED_STUDY = ["study", "delay-map", "--speeds", "250", "--strategies", "sh", "--tau1", "0:40:10", "--tau2", "0",
                 "--duration", "19", "--settling", "1", "--workers", "1"]


def _stored_cases(path: Path) -> int:
    """How many cases the study file holds so far (0 while it is being written for the first time)."""
    from core.project import ProjectFileError
    from core.project.results_store import list_studies
    try:
        return len(sweep.load_study(path, "delay-map").keys) if path.is_file() and list_studies(path) else 0
    except (OSError, ProjectFileError):   # the file is being put in place, or the writer holds it this moment
        return 0


def test_a_study_file_killed_mid_study_resumes_to_the_uninterrupted_result(tmp_path, capsys):
    # `--out STUDY.h5` as a user runs it: a real kill -9 of the CLI process once it has stored two
    # cases, then the same command with --resume runs only the missing cases; a second file run in one
    # go stores the same values bit for bit (the case keys, the W of every case)
    import os
    import signal
    import time

    from app.cli import main

    root = Path(__file__).resolve().parents[2]
    killed, whole = tmp_path / "killed.h5", tmp_path / "whole.h5"
    child = subprocess.Popen([sys.executable, "-m", "app.cli", *_KILLED_STUDY, "--out", str(killed)], cwd=root,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 400
        while _stored_cases(killed) < 2:   # reading while it writes: the two take turns (LOCK_WAIT_S)
            assert child.poll() is None, f"the study ended before it could be killed: {child.stderr.read()}"
            assert time.monotonic() < deadline, "the study stored no two cases in 400 s"
            time.sleep(0.05)
    finally:
        if child.poll() is None:
            os.kill(child.pid, signal.SIGKILL)
        child.wait()
        child.stderr.close()
    done_before = _stored_cases(killed)
    assert 2 <= done_before < 6
    # without --resume an existing file is refused and left as it is
    before = killed.read_bytes()
    assert main([*_KILLED_STUDY, "--out", str(killed)]) == 2
    assert "--resume" in capsys.readouterr().err and killed.read_bytes() == before
    assert main([*_KILLED_STUDY, "--out", str(killed), "--resume"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["skipped"], report["run"], report["total"]) == (done_before, 6 - done_before, 6)
    assert main([*_KILLED_STUDY, "--out", str(whole)]) == 0
    capsys.readouterr()
    a, b = sweep.load_study(killed, "delay-map"), sweep.load_study(whole, "delay-map")
    assert sorted(a.keys) == sorted(b.keys) and a.cases_total == b.cases_total == 6
    order_a, order_b = np.argsort(a.keys), np.argsort(b.keys)
    for column in ("W_lateral", "W_vertical", "max_unloading", "tau1"):
        np.testing.assert_array_equal(a.values[column][order_a], b.values[column][order_b])
    # the summary of a study file needs no name when it holds one study
    assert main(["study", "summary", str(killed)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["cases_total"], summary["cases_done"]) == (6, 6)
    assert summary["results"][0]["tau1_ms"] == [0.0, 10.0, 20.0, 30.0, 40.0]
    # --resume of a file that does not exist, and a file with no study, are refused with a message
    assert main([*_KILLED_STUDY, "--out", str(tmp_path / "new.h5"), "--resume"]) == 2
    assert "does not exist" in capsys.readouterr().err and not (tmp_path / "new.h5").exists()
    assert main(["study", "summary", str(_project(tmp_path, "empty.h5"))]) == 2
    assert "holds no study" in capsys.readouterr().err


def test_seeds_are_n_from_the_projects_seed_or_a_list():
    from app.commands._common import CliError
    from app.commands.study import _seeds

    assert _seeds("3", 5) == (5, 6, 7)
    assert _seeds("1:4", 5) == (1, 2, 3, 4) and _seeds("2:8:3", 5) == (2, 5, 8)
    assert _seeds("2,9", 0) == (2, 9)
    for bad in ("0", "1.5,2", "-1,2", "x"):
        with pytest.raises(CliError, match="--seeds"):
            _seeds(bad, 1)
