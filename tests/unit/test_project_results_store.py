"""core.project.results_store: append-only study results that survive a kill, a save and a resume."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import h5py
import numpy as np
import pytest

from core.errors import InputError
from core.project import ProjectFileError, load_project, new_project, save_project
from core.project.results_store import (Column, ResultsWriter, content_key, list_studies, read_study,
                                        stored_keys)

COLUMNS = (Column("W_lateral", "1", 2), Column("speed", "m/s"))
DEFINITION = {"kind": "speed sweep", "speeds": [50.0, 60.0]}
ROOT = Path(__file__).resolve().parents[2]


def _case(i: int) -> tuple[str, dict]:
    """Case i: its key and its values (made from i, so that a stored row can be checked)."""
    return content_key({"case": i}), {"W_lateral": [1.0 + i, 2.0 + i], "speed": 10.0 * i}


def _project(tmp_path) -> Path:
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    return path


def _assert_cases_are_whole(cases) -> list[int]:
    """Every stored case holds the values of its own key; returns the case numbers."""
    by_key = {_case(i)[0]: i for i in range(5000)}
    numbers = [by_key[k] for k in cases.keys]
    for row, i in enumerate(numbers):
        np.testing.assert_array_equal(cases.values["W_lateral"][row], [1.0 + i, 2.0 + i])
        assert cases.values["speed"][row] == 10.0 * i and cases.status[row] == "ok"
    return numbers


def test_cases_are_read_back_in_order_with_their_units(tmp_path):
    path = _project(tmp_path)
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    for i in range(3):
        key, values = _case(i)
        writer.append(key, "ok", values)
    cases = read_study(path, "sweep")
    assert _assert_cases_are_whole(cases) == [0, 1, 2]
    assert cases.units == {"W_lateral": "1", "speed": "m/s"}
    assert list_studies(path) == ("sweep",) and stored_keys(path, "sweep") == set(cases.keys)
    assert load_project(path).layout == new_project().layout  # the project itself is untouched


def test_a_resume_sees_the_stored_keys_and_refuses_a_repeat(tmp_path):
    path = _project(tmp_path)
    key, values = _case(0)
    ResultsWriter(path, "sweep", DEFINITION, COLUMNS).append(key, "ok", values)
    again = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    assert again.keys == {key}
    with pytest.raises(InputError, match="stored already"):
        again.append(key, "ok", values)
    with pytest.raises(InputError, match="another definition"):
        ResultsWriter(path, "sweep", {"kind": "other"}, COLUMNS)
    with pytest.raises(InputError, match="other columns"):
        ResultsWriter(path, "sweep", DEFINITION, COLUMNS[:1])


def test_a_bad_case_writes_nothing(tmp_path):
    path = _project(tmp_path)
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    key, values = _case(0)
    with pytest.raises(InputError, match="W_lateral must have shape"):
        writer.append(key, "ok", dict(values, W_lateral=[1.0]))
    with pytest.raises(InputError, match="exactly"):
        writer.append(key, "ok", {"speed": 1.0})
    with pytest.raises(InputError, match="status"):
        writer.append(key, "x" * 40, values)
    assert read_study(path, "sweep").keys == ()


def test_a_case_cut_off_after_its_values_is_ignored_and_overwritten(tmp_path):
    """A crash between a case's values and its key leaves longer value columns: simulated here."""
    path = _project(tmp_path)
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    for i in range(2):
        writer.append(*_case(i)[:1], "ok", _case(i)[1])
    with h5py.File(path, "a") as f:  # the half-written third case: values and status, no key
        group = f["results/sweep"]
        for name in ("W_lateral", "speed", "status"):
            group[name].resize(3, axis=0)
        group["speed"][2] = -1.0
    assert _assert_cases_are_whole(read_study(path, "sweep")) == [0, 1]
    key, values = _case(7)
    ResultsWriter(path, "sweep", DEFINITION, COLUMNS).append(key, "ok", values)
    assert _assert_cases_are_whole(read_study(path, "sweep")) == [0, 1, 7]


_WRITER = textwrap.dedent("""
    import sys
    sys.path.insert(0, sys.argv[2])
    from tests.unit.test_project_results_store import COLUMNS, DEFINITION, _case
    from core.project.results_store import ResultsWriter
    writer = ResultsWriter(sys.argv[1], "sweep", DEFINITION, COLUMNS)
    for i in range(5000):
        key, values = _case(i)
        writer.append(key, "ok", values)
        print(i, flush=True)   # acknowledged: this case is stored
""")


def test_a_writer_killed_mid_study_loses_at_most_the_case_in_flight(tmp_path):
    path = _project(tmp_path)
    ResultsWriter(path, "sweep", DEFINITION, COLUMNS)  # the study exists before the writer starts
    child = subprocess.Popen([sys.executable, "-c", _WRITER, str(path), str(ROOT)], stdout=subprocess.PIPE,
                             text=True, cwd=ROOT)
    acknowledged = -1
    try:
        while acknowledged < 40:   # kill it somewhere inside its 42nd case or later
            line = child.stdout.readline()
            assert line, "the writer stopped on its own"
            acknowledged = int(line)
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait()
        child.stdout.close()
    # whatever instant the kill hit: the file opens, every acknowledged case is there and whole,
    # and at most the one case in flight beyond them
    numbers = _assert_cases_are_whole(read_study(path, "sweep"))
    assert numbers[: acknowledged + 1] == list(range(acknowledged + 1))
    assert len(numbers) - (acknowledged + 1) in (0, 1)
    assert load_project(path).ride_index == new_project().ride_index
    # a resume skips the stored keys and goes on in the same file
    resumed = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    key, values = _case(4999)
    resumed.append(key, "ok", values)
    assert _assert_cases_are_whole(read_study(path, "sweep"))[-1] == 4999


def test_saving_carries_the_results_over_and_never_races_an_append(tmp_path):
    """Saves replace the file while another thread appends: no case appended before a save may be
    lost (an append that went into the file a save was about to replace would be)."""
    path = _project(tmp_path)
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    errors = []

    def append_many():
        try:
            for i in range(12):
                writer.append(*_case(i)[:1], "ok", _case(i)[1])
        except Exception as exc:  # reported below; a thread's exception would otherwise vanish
            errors.append(exc)

    thread = threading.Thread(target=append_many)
    thread.start()
    project = load_project(path)
    while thread.is_alive():
        project = save_project(project, path)
    thread.join()
    save_project(project, path)
    assert errors == []
    assert _assert_cases_are_whole(read_study(path, "sweep")) == list(range(12))
    copy = tmp_path / "copy.h5"
    save_project(project, copy, carry_from=path)   # Save As takes the results along
    assert read_study(copy, "sweep").keys == read_study(path, "sweep").keys


def test_results_need_a_current_project(tmp_path):
    old = Path(__file__).resolve().parents[1] / "data" / "project_schema1.h5"
    with pytest.raises(ProjectFileError, match="schema 1"):
        ResultsWriter(old, "sweep", DEFINITION, COLUMNS)
    with pytest.raises(ProjectFileError, match="no study"):
        read_study(_project(tmp_path), "sweep")
    with pytest.raises(InputError, match="unit is required"):
        Column("W", "")


def test_content_key_is_the_sha256_of_canonical_json():
    """Reference: hashlib's SHA-256 of the JSON text written out by hand (sorted keys, no spaces)."""
    import hashlib
    expected = hashlib.sha256(b'{"a":[1,2.5],"b":"x"}').hexdigest()
    assert content_key({"b": "x", "a": [1, 2.5]}) == expected


_HOLDER = textwrap.dedent("""
    import sys, time
    import h5py
    f = h5py.File(sys.argv[1], "a", libver=("v110", "v110"))
    f.swmr_mode = True
    print("open", flush=True)
    time.sleep(60)
""")


def test_a_file_left_flagged_by_a_killed_writer_still_opens_and_takes_appends(tmp_path):
    path = _project(tmp_path)
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)
    writer.append(*_case(0)[:1], "ok", _case(0)[1])
    child = subprocess.Popen([sys.executable, "-c", _HOLDER, str(path)], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "open"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait()
        child.stdout.close()
    with pytest.raises(OSError, match="consistency flags"):  # the state this test is about
        h5py.File(path, "r")
    assert load_project(path).layout == new_project().layout
    assert _assert_cases_are_whole(read_study(path, "sweep")) == [0]
    writer.append(*_case(1)[:1], "ok", _case(1)[1])          # rewrites the file clean, then appends
    assert _assert_cases_are_whole(read_study(path, "sweep")) == [0, 1]
    with h5py.File(path, "r") as f:                           # and the flag is gone
        assert f["results/sweep/key"].shape == (2,)


def test_a_planned_study_keeps_its_total_and_refuses_other_inputs(tmp_path):
    # a study written with its plan knows how many cases it has; reopening it with the same keys (in any
    # order) resumes, with other keys (another vehicle: every key changes) is refused before any write
    path = _project(tmp_path)
    planned = [_case(i)[0] for i in range(4)]
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS, planned=planned)
    writer.append(*[_case(0)[0], "ok", _case(0)[1]])
    assert read_study(path, "sweep").cases_total == 4
    assert ResultsWriter(path, "sweep", DEFINITION, COLUMNS, planned=planned[::-1]).keys == {planned[0]}
    other = [content_key({"case": i, "vehicle": "another"}) for i in range(4)]
    before = path.read_bytes()
    with pytest.raises(InputError, match="started on other inputs"):
        ResultsWriter(path, "sweep", DEFINITION, COLUMNS, planned=other)
    assert path.read_bytes() == before
    # a study stored without a plan has no total and resumes unchecked
    ResultsWriter(path, "old", DEFINITION, COLUMNS)
    assert read_study(path, "old").cases_total is None
    assert ResultsWriter(path, "old", DEFINITION, COLUMNS, planned=other).keys == frozenset()


# ---------------------------------------------------------------------- deleting a study
def _two_studies(tmp_path) -> Path:
    """A project with study "sweep" of cases 0–2 and study "other" of cases 10–11, every writer closed."""
    path = _project(tmp_path)
    for study, numbers in (("sweep", range(3)), ("other", range(10, 12))):
        with ResultsWriter(path, study, DEFINITION, COLUMNS) as writer:
            for i in numbers:
                writer.append(*_case(i)[:1], "ok", _case(i)[1])
    return path


def test_deleting_a_study_removes_its_group_and_keeps_everything_else(tmp_path):
    from core.project.results_store import delete_study
    path = _two_studies(tmp_path)
    with h5py.File(path, "r") as f:
        root = dict(f.attrs)
    assert delete_study(path, "sweep") == 3                      # how many cases went with it
    assert list_studies(path) == ("other",)
    assert _assert_cases_are_whole(read_study(path, "other")) == [10, 11]
    assert read_study(path, "other").units == {"W_lateral": "1", "speed": "m/s"}
    assert load_project(path).layout == new_project().layout    # the project's sections untouched
    with h5py.File(path, "r") as f:
        assert dict(f.attrs).keys() == root.keys() and f.attrs["created"] == root["created"]
    assert [p.name for p in tmp_path.iterdir()] == ["p.h5"]     # no temporary file left
    # the other study takes appends as before; the last study gone, the results area goes too
    ResultsWriter(path, "other", DEFINITION, COLUMNS).append(*_case(12)[:1], "ok", _case(12)[1])
    assert _assert_cases_are_whole(read_study(path, "other")) == [10, 11, 12]
    assert delete_study(path, "other") == 3
    assert list_studies(path) == ()
    with h5py.File(path, "r") as f:
        assert "results" not in f


def test_a_running_study_or_an_unknown_one_is_not_deleted(tmp_path):
    from core.project.results_store import delete_study, is_being_written
    path = _two_studies(tmp_path)
    before = path.read_bytes()
    writer = ResultsWriter(path, "sweep", DEFINITION, COLUMNS)   # a study running in this process
    assert is_being_written(path, "sweep") and not is_being_written(path, "other")
    with pytest.raises(InputError, match="study sweep is running; stop it"):
        delete_study(path, "sweep")
    with pytest.raises(ProjectFileError, match="no study 'nothing'"):
        delete_study(path, "nothing")
    assert path.read_bytes() == before
    assert delete_study(path, "other") == 2                      # another study may go meanwhile
    writer.append(*_case(3)[:1], "ok", _case(3)[1])              # and the running one goes on
    writer.close()
    assert delete_study(path, "sweep") == 4


def test_a_failed_delete_leaves_the_file_as_it_was(tmp_path, monkeypatch):
    from core.project import results_store
    path = _two_studies(tmp_path)
    before = path.read_bytes()

    def disk_full(_path, _study, target):
        target.create_group("half-written")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(results_store, "_copy_without_study", disk_full)
    with pytest.raises(ProjectFileError, match="No space left on device"):
        results_store.delete_study(path, "sweep")
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["p.h5"]
