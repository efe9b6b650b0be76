"""Two programs on one project file take turns: HDF5 locks a file while a process has it open (a reader
shares it, a writer holds it alone), so a study's writer and a reader in another process (``semirail
study summary``, the GUI) wait for each other (core.project.io.open_h5) instead of one of them failing."""

from __future__ import annotations

import subprocess
import sys

from core.project import load_project, new_project, save_project
from core.project.results_store import Column, ResultsWriter, content_key, read_study

_HOLD = """
import sys, time, h5py
f = h5py.File(sys.argv[1], sys.argv[2])
print("open", flush=True)
time.sleep(float(sys.argv[3]))
f.close()
"""


def _held(path, mode: str, seconds: float) -> subprocess.Popen:
    """A child process that has ``path`` open in ``mode`` for ``seconds`` (returns once it has it)."""
    child = subprocess.Popen([sys.executable, "-c", _HOLD, str(path), mode, str(seconds)], stdout=subprocess.PIPE,
                             text=True)
    assert child.stdout.readline().strip() == "open"
    return child


def test_a_reader_waits_for_a_writer_in_another_process(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    child = _held(path, "a", 0.6)
    try:
        # with HDF5's file locking on (its default) this read fails at once without the wait
        # (LOCK_WAIT_S = 0 makes it a ProjectFileError)
        assert load_project(path).layout == new_project().layout
    finally:
        child.wait()
        child.stdout.close()


def test_an_append_waits_for_a_reader_in_another_process(tmp_path):
    path = tmp_path / "p.h5"
    save_project(new_project(), path)
    writer = ResultsWriter(path, "s", {"kind": "test"}, (Column("x", "1"),))
    child = _held(path, "r", 0.6)
    try:
        writer.append(content_key({"case": 1}), "ok", {"x": 1.0})
    finally:
        child.wait()
        child.stdout.close()
    assert read_study(path, "s").values["x"].tolist() == [1.0]
