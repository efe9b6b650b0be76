"""core.project: round trip, provenance, atomic save, and every kind of bad file."""

from __future__ import annotations

import dataclasses
import hashlib

import h5py
import numpy as np
import pytest

from core.evaluate.records import AccelerationRecord
from core.project import (FORMAT_NAME, SCHEMA_VERSION, ProjectFileError, load_project,
                          new_project, save_project)
from core.project import io as project_io
from core.track import GermanSpectrum, IrregularitySettings, TrackLayout


def _edited_project():
    project = new_project()
    return dataclasses.replace(
        project,
        irregularity=IrregularitySettings(spectrum=GermanSpectrum.high(), seed=42, length=2000.0),
        layout=TrackLayout.paper_curve(),
        ride_record=AccelerationRecord(source="run.csv", column="ay", fs=100.0,
                                       values=np.sin(np.arange(500) / 10.0)),
    )


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_round_trip_keeps_every_section(tmp_path):
    path = tmp_path / "p.h5"
    project = _edited_project()
    save_project(project, path)
    back = load_project(path)
    assert back.irregularity == project.irregularity
    assert back.layout == project.layout
    assert back.ride_index == project.ride_index
    np.testing.assert_array_equal(back.ride_record.values, project.ride_record.values)
    assert back.ride_record.column == "ay" and back.ride_record.fs == 100.0


def test_provenance_written_and_created_kept(tmp_path):
    path = tmp_path / "p.h5"
    first = save_project(new_project(), path)
    again = save_project(load_project(path), path)
    assert again.provenance.created == first.provenance.created
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == FORMAT_NAME
        assert f.attrs["schema_version"] == SCHEMA_VERSION
        assert f.attrs["app_version"]
        assert f.attrs["modified"] >= f.attrs["created"]


def test_units_are_attributes_in_the_file(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    with h5py.File(path, "r") as f:
        assert f["irregularity/length"].attrs["unit"] == "m"
        assert f["ride_record/fs"].attrs["unit"] == "Hz"


@pytest.mark.parametrize("content, message", [
    (b"", "not a readable HDF5"),
    (b"this is a text file\n" * 20, "not a readable HDF5"),
    (bytes(range(256)) * 40, "not a readable HDF5"),
])
def test_garbage_files_are_refused_and_left_alone(tmp_path, content, message):
    path = tmp_path / "bad.h5"
    path.write_bytes(content)
    before = _digest(path)
    with pytest.raises(ProjectFileError, match=message):
        load_project(path)
    assert _digest(path) == before


def test_truncated_file_is_refused(tmp_path):
    path = tmp_path / "p.h5"
    save_project(_edited_project(), path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    before = _digest(path)
    with pytest.raises(ProjectFileError, match="p.h5"):
        load_project(path)
    assert _digest(path) == before


def test_foreign_hdf5_file_is_refused(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as f:
        f["data"] = np.arange(3)
    with pytest.raises(ProjectFileError, match="not a SemiRail project"):
        load_project(path)


def test_newer_schema_is_refused(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    with h5py.File(path, "a") as f:
        f.attrs["schema_version"] = SCHEMA_VERSION + 1
    with pytest.raises(ProjectFileError, match="newer SemiRail"):
        load_project(path)


def test_damaged_section_names_the_member(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    with h5py.File(path, "a") as f:
        f["irregularity/dx"][()] = -1.0
    with pytest.raises(ProjectFileError, match="irregularity.*dx"):
        load_project(path)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(ProjectFileError, match="no such file"):
        load_project(tmp_path / "nope.h5")


def test_failed_save_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    before = _digest(path)

    def broken(group, obj):
        raise OSError("disk full")

    monkeypatch.setattr(project_io, "write_description", broken)
    with pytest.raises(ProjectFileError, match="could not save"):
        save_project(_edited_project(), path)
    assert _digest(path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.h5"]


def test_results_are_carried_over_on_save(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    with h5py.File(path, "a") as f:
        f.create_dataset("results/run1/W", data=1.88)
    save_project(_edited_project(), path)
    copy = tmp_path / "copy.h5"
    save_project(load_project(path), copy, carry_from=path)
    for p in (path, copy):
        with h5py.File(p, "r") as f:
            assert f["results/run1/W"][()] == 1.88


def test_save_into_a_missing_folder_names_the_folder_not_a_temporary_file(tmp_path):
    target = tmp_path / "no such folder" / "p.h5"
    with pytest.raises(ProjectFileError) as info:
        save_project(new_project(), target)
    message = str(info.value)
    assert "does not exist" in message and str(target.parent) in message
    assert ".tmp" not in message and "synchronously" not in message and "errno" not in message


def test_saving_over_a_read_only_file_is_refused_and_changes_nothing(tmp_path):
    import os
    import stat
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    os.chmod(path, 0o444)
    before = _digest(path)
    with pytest.raises(ProjectFileError, match="read-only"):
        save_project(_edited_project(), path)
    assert _digest(path) == before and stat.S_IMODE(path.stat().st_mode) == 0o444
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.h5"]


def test_saving_keeps_the_files_permissions(tmp_path):
    import os
    import stat
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    os.chmod(path, 0o640)
    save_project(_edited_project(), path)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_a_write_error_is_told_in_words_without_hdf5_internals(tmp_path, monkeypatch):
    """h5py reports a failed create as 'Unable to synchronously create file (unable to open file: name
    = '<temporary>', errno = 28, ...)': the message shows the system's words for errno 28 instead."""
    import errno
    import os

    def no_space(*args, **kwargs):
        raise OSError(f"Unable to synchronously create file (unable to open file: name = "
                      f"'{tmp_path}/.p.h5.1.tmp', errno = {errno.ENOSPC}, error message = 'x')")

    monkeypatch.setattr(project_io.h5py, "File", no_space)
    with pytest.raises(ProjectFileError) as info:
        save_project(new_project(), tmp_path / "p.h5")
    assert str(info.value).endswith(os.strerror(errno.ENOSPC)) and ".tmp" not in str(info.value)


def _edited_controller():
    from core.control import ControlSettings
    return ControlSettings(strategy="sh", damper="ideal", c_max=8e4, tau1=0.02, tau2=0.005, alpha="fixed",
                           f_cross=3.0, feedback_gain=0.3)


def test_the_controller_round_trips_with_its_units(tmp_path):
    path = tmp_path / "p.h5"
    save_project(dataclasses.replace(new_project(), control=_edited_controller()), path)
    assert load_project(path).control == _edited_controller()
    with h5py.File(path, "r") as f:
        units = {name: f[f"control/{name}"].attrs["unit"] for name in ("c_max", "tau1", "rate", "feedback_gain")}
    assert units == {"c_max": "N s/m", "tau1": "s", "rate": "Hz", "feedback_gain": "1"}


def test_a_schema_2_file_without_the_control_section_opens_with_the_default_controller(tmp_path):
    """Files written before the control section existed (schema 2 without /control) stay readable."""
    from core.control import ControlSettings
    path = tmp_path / "p.h5"
    project = dataclasses.replace(_edited_project(), control=_edited_controller())
    save_project(project, path)
    with h5py.File(path, "a") as f:
        del f["control"]
        assert f.attrs["schema_version"] == 2
    back = load_project(path)
    assert back.control == ControlSettings()
    assert back.irregularity == project.irregularity and back.layout == project.layout


def test_a_delay_that_is_not_whole_controller_samples_is_refused_naming_it(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    with h5py.File(path, "a") as f:
        f["control/tau1"][()] = 0.0205     # 20.5 samples of the default 1 kHz controller
    with pytest.raises(ProjectFileError, match="control.*tau1 = 20.5 ms"):
        load_project(path)


# ---------------------------------------------------------------------- the study page's drafts
def _two_drafts():
    from core.studies.results import StudyDraft
    return (StudyDraft("delay-map", '{"kind": "delay-map", "tau1_stop": 0.1, "strategies": ["sh", "sh-add"]}'),
            StudyDraft("sweep τ", '{"kind": "speed-sweep", "control": null, "name": "sweep τ"}'))


def test_study_drafts_round_trip_in_their_order(tmp_path):
    path = tmp_path / "p.h5"
    project = new_project()
    studies = dataclasses.replace(project.studies, drafts=_two_drafts())
    save_project(dataclasses.replace(project, studies=studies), path)
    back = load_project(path).studies.drafts
    assert back == _two_drafts()               # names, JSON text (non-ASCII too) and order
    with h5py.File(path, "r") as f:
        assert f["studies/drafts"].attrs["kind"] == "sequence" and len(f["studies/drafts"]) == 2


def test_a_file_saved_before_drafts_were_kept_opens_with_none(tmp_path):
    """A schema 2 file without /studies/drafts (all files before drafts were saved) needs no migration."""
    path = tmp_path / "p.h5"
    project = new_project()
    save_project(dataclasses.replace(project, studies=dataclasses.replace(project.studies, drafts=_two_drafts())),
                 path)
    with h5py.File(path, "a") as f:
        del f["studies/drafts"]
        assert f.attrs["schema_version"] == SCHEMA_VERSION == 2
    assert load_project(path).studies.drafts == ()


@pytest.mark.parametrize("definition, message", [
    ("not json", r"studies/drafts/0000.*study draft d: definition is not JSON"),
    ("[1, 2]", r"studies/drafts/0000.*must be a JSON object, got list"),
])
def test_a_damaged_draft_is_refused_naming_it(tmp_path, definition, message):
    path = tmp_path / "p.h5"
    from core.studies.results import StudyDraft
    project = new_project()
    save_project(dataclasses.replace(project, studies=dataclasses.replace(
        project.studies, drafts=(StudyDraft("d", "{}"),))), path)
    with h5py.File(path, "a") as f:
        del f["studies/drafts/0000/definition"]
        f["studies/drafts/0000"].create_dataset("definition", data=definition, dtype=h5py.string_dtype())
    with pytest.raises(ProjectFileError, match=message):
        load_project(path)


def test_draft_names_must_be_given_and_unique():
    from core.errors import InputError
    from core.studies.results import StudyDraft, StudyResults
    with pytest.raises(InputError, match="name must not be empty"):
        StudyDraft(" ", "{}")
    with pytest.raises(InputError, match=r"names repeat \(a\)"):
        StudyResults(drafts=(StudyDraft("a", "{}"), StudyDraft("a", '{"kind": "x"}')))
