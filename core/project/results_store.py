"""The append-only results area of a project file: the cases of each study, one at a time.

Layout and crash rule: core.project.schema. A study is created with its
definition (JSON) and its value columns; ``ResultsWriter.append`` then stores
one finished case. Each append opens the file, writes the case in HDF5's SWMR
mode (the file on disk stays consistent whatever moment the process dies at),
makes it count by writing its key last, flushes and closes, all under
``project_lock``: so a kill loses at most the case being written, and a save
of the project (which holds the same lock) never interleaves with an append.
Reading takes the first ``len(key)`` rows and so never sees a half-written case.

One writer per study: the study engine's single writer. Appending to a file
that another program is writing at the same time is refused by HDF5's locking.
``delete_study`` removes a study's group by rewriting the file without it (a
temporary file moved over the old one under ``project_lock``, as a save does),
and refuses a study that a writer of this process has open.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import h5py
import numpy as np

from core.errors import InputError
from core.project.io import (LOCK_WAIT_S, ProjectFileError, check_header, copy_content, held_by_another_program,
                             open_h5, open_readonly, project_lock, replace_file, writer_left_open)
from core.project.schema import LIBVER, SCHEMA_VERSION

RESULTS = "results"
KEY_LENGTH = 64       # ASCII characters of a case key (a SHA-256 in hex fits)
STATUS_LENGTH = 32    # ASCII characters of a case status
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.\-]{0,63}")
_RESERVED = ("key", "status")


@dataclass(frozen=True)
class Column:
    """One value column of a study: its name, its unit ("1" if dimensionless) and the values per case."""

    name: str
    unit: str
    width: int = 1

    def __post_init__(self):
        if not _NAME.fullmatch(self.name) or self.name in _RESERVED:
            raise InputError(f"results column {self.name!r}: a name of letters, digits, '_', '.' or '-' "
                             f"(starting with a letter or digit, at most 64) other than {', '.join(_RESERVED)}")
        if not self.unit:
            raise InputError(f"results column {self.name!r}: a unit is required (\"1\" if dimensionless)")
        if self.width < 1:
            raise InputError(f"results column {self.name!r}: width must be at least 1")

    @property
    def row_shape(self) -> tuple[int, ...]:
        """The shape of one case's value: () for width 1, else (width,)."""
        return () if self.width == 1 else (self.width,)


@dataclass(frozen=True, eq=False)
class StudyCases:
    """The stored cases of one study, in the order they were appended.

    keys, status: one entry per case; values[name]: shape (n,) or (n, width)
    float64, in units[name]; cases_total: how many cases the study has in all
    (None for a study stored without its plan).
    """

    study: str
    definition: str
    keys: tuple[str, ...]
    status: tuple[str, ...]
    values: dict[str, np.ndarray]
    units: dict[str, str]
    cases_total: int | None = None


def content_key(data: Any) -> str:
    """A stable key of JSON-serialisable ``data``: the SHA-256 (hex) of its canonical JSON."""
    return key_of_canonical(canonical_json(data))


def canonical_json(data: Any) -> str:
    """The canonical JSON text of ``data`` that content_key hashes (sorted keys, no spaces, ASCII)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=True)


def key_of_canonical(text: str) -> str:
    """content_key of the data whose canonical JSON is ``text`` (for a caller that assembles it)."""
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def check_study_key(study: str) -> None:
    """InputError unless ``study`` can name a study of the results area (its group's name)."""
    if not isinstance(study, str) or not _NAME.fullmatch(study):
        raise InputError(f"study key {study!r}: letters, digits, '_', '.' or '-' (starting with a letter "
                         f"or digit), at most 64")


def list_studies(path: str | os.PathLike) -> tuple[str, ...]:
    """The keys of the studies stored in the project file at ``path`` (none in a schema-1 file)."""
    with open_readonly(Path(path)) as f:
        check_header(f, Path(path))
        group = f.get(RESULTS)
        if group is None:
            return ()
        return tuple(sorted(name for name in group if group[name].attrs.get("kind") == "study"))


def read_study(path: str | os.PathLike, study: str) -> StudyCases:
    """Every complete case of ``study`` in the project file at ``path``."""
    path = Path(path)
    with open_readonly(path) as f:
        group = _study_group(f, path, study)
        n = group["key"].shape[0]
        columns = _columns(group)
        return StudyCases(
            study=study, definition=_text(group.attrs["definition"]),
            keys=tuple(_text(k) for k in group["key"][:n]),
            status=tuple(_text(s) for s in group["status"][:n]),
            values={c.name: np.array(group[c.name][:n], dtype=np.float64) for c in columns},
            units={c.name: c.unit for c in columns},
            cases_total=int(group.attrs["cases_total"]) if "cases_total" in group.attrs else None)


def stored_keys(path: str | os.PathLike, study: str) -> frozenset[str]:
    """The keys of the cases of ``study`` already stored (what a resume skips)."""
    path = Path(path)
    with open_readonly(path) as f:
        group = _study_group(f, path, study)
        return frozenset(_text(k) for k in group["key"][: group["key"].shape[0]])


def is_being_written(path: str | os.PathLike, study: str) -> bool:
    """Whether a ResultsWriter of this process has ``study`` of the project file at ``path`` open."""
    where = os.path.realpath(path)
    return any(w.study == study and os.path.realpath(w.path) == where for w in list(_OPEN_WRITERS))


def delete_study(path: str | os.PathLike, study: str) -> int:
    """Remove ``study`` and all its cases from the project file at ``path``; returns how many cases it had.

    The file is rewritten without the study's group and moved over the old one in one step (like a
    save: a failure leaves the file as it was), under ``project_lock``, so no append or save interleaves.
    Refused (InputError) while a writer of this process has the study open (it is running); the last
    study gone, the results area goes too, as in a file before any study.
    """
    path = Path(path)
    with project_lock(path):
        if is_being_written(path, study):
            raise InputError(f"{path}: study {study} is running; stop it before deleting it")
        with open_readonly(path) as f:
            cases = int(_study_group(f, path, study)["key"].shape[0])
        replace_file(path, lambda target: _copy_without_study(path, study, target))
    return cases


_OPEN_WRITERS: "weakref.WeakSet[ResultsWriter]" = weakref.WeakSet()
"""The writers of this process not yet closed; held weakly so that a writer dropped without close() does not
block deleting its study forever."""


class ResultsWriter:
    """The one writer of a study's cases into the project file at ``path``.

    Opening creates the study (an atomic rewrite of the file, like a save) unless
    it is stored already with the same definition and columns. The file must be
    of the current schema (save an older project with this version first).

    ``planned``: the keys of every case the study needs. A new study stores their
    number (``cases_total``) and a digest of them; a stored study with a digest is
    resumed only with the same planned keys, so that a study begun on other inputs
    (another vehicle, damper, inverse model or engine version: the keys hash them)
    never mixes its stored cases with new ones.
    """

    def __init__(self, path: str | os.PathLike, study: str, definition: str | Mapping,
                 columns: Sequence[Column], planned: Sequence[str] | None = None):
        self.path = Path(path)
        self.study = study
        self.definition = definition if isinstance(definition, str) else json.dumps(definition, sort_keys=True)
        self.columns = tuple(columns)
        self.planned = None if planned is None else (len(planned), _digest_of_keys(planned))
        check_study_key(study)
        if len({c.name for c in self.columns}) != len(self.columns):
            raise InputError(f"study {study}: column names repeat")
        with project_lock(self.path):
            self._open_study()
        self._keys = set(stored_keys(self.path, study))
        _OPEN_WRITERS.add(self)

    def close(self) -> None:
        """End this writer: its study may then be deleted (a writer also ends when it is garbage-collected)."""
        _OPEN_WRITERS.discard(self)

    def __enter__(self) -> "ResultsWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def keys(self) -> frozenset[str]:
        """The keys of the cases stored so far."""
        return frozenset(self._keys)

    def append(self, key: str, status: str, values: Mapping[str, Any]) -> None:
        """Store one finished case: its ``key``, ``status`` and a value for every column.

        Nothing is written when an argument is wrong; a case whose key is stored
        already is refused (a resume skips those keys).
        """
        rows = self._checked(key, status, values)
        with project_lock(self.path):
            with self._open_for_append() as f:
                group = f[RESULTS][self.study]
                n = group["key"].shape[0]
                if n != len(self._keys):      # written since we looked: know every stored key
                    self._keys = {_text(k) for k in group["key"][:n]}
                if key in self._keys:
                    raise InputError(f"study {self.study}: case {key} is stored already")
                for column in self.columns:
                    _put_row(group[column.name], n, rows[column.name])
                _put_row(group["status"], n, status.encode("ascii"))
                f.flush()                     # the values are on disk before the key makes them count
                _put_row(group["key"], n, key.encode("ascii"))
                f.flush()
        self._keys.add(key)

    # ------------------------------------------------------------------ internals
    def _checked(self, key: str, status: str, values: Mapping[str, Any]) -> dict[str, np.ndarray]:
        for what, text, limit in (("case key", key, KEY_LENGTH), ("status", status, STATUS_LENGTH)):
            if not (isinstance(text, str) and 0 < len(text) <= limit and text.isascii()):
                raise InputError(f"study {self.study}: {what} {text!r} must be 1 to {limit} ASCII characters")
        names = {c.name for c in self.columns}
        if set(values) != names:
            raise InputError(f"study {self.study}: a case needs values for exactly {', '.join(sorted(names))}; "
                             f"got {', '.join(sorted(values)) or 'none'}")
        rows = {}
        for column in self.columns:
            row = np.asarray(values[column.name], dtype=np.float64)
            if row.shape != column.row_shape:
                raise InputError(f"study {self.study}: {column.name} must have shape {column.row_shape}, "
                                 f"got {row.shape}")
            rows[column.name] = row
        return rows

    def _open_study(self) -> None:
        """Create the study group, or check that the stored one is this study (under the lock)."""
        with open_readonly(self.path) as f:
            if check_header(f, self.path) < SCHEMA_VERSION:
                raise ProjectFileError(f"{self.path}: a project of schema {int(f.attrs['schema_version'])}; "
                                       f"save it with this version before storing study results")
            group = f.get(f"{RESULTS}/{self.study}")
            if group is not None:
                self._check_same(group)
                return
        replace_file(self.path, self._copy_with_new_study)

    def _check_same(self, group: h5py.Group) -> None:
        if _text(group.attrs["definition"]) != self.definition:
            raise InputError(f"{self.path}: study {self.study} is stored with another definition")
        if _columns(group) != self.columns:
            raise InputError(f"{self.path}: study {self.study} is stored with other columns")
        if self.planned is not None and "cases_digest" in group.attrs \
                and _text(group.attrs["cases_digest"]) != self.planned[1]:
            raise InputError(f"{self.path}: study {self.study} was started on other inputs (the project's "
                             f"vehicle, track, damper or inverse model, or the engine's version, changed since): "
                             f"its stored cases would mix with new ones; run it under a new name")

    def _copy_with_new_study(self, target: h5py.File) -> None:
        with open_readonly(self.path) as source:
            copy_content(source, target)
        group = target.require_group(RESULTS).create_group(self.study)
        group.attrs["kind"] = "study"
        group.attrs["definition"] = self.definition
        group.attrs["columns"] = [c.name for c in self.columns]
        group.attrs["created"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        if self.planned is not None:
            group.attrs["cases_total"] = self.planned[0]
            group.attrs["cases_digest"] = self.planned[1]
        _growing(group, "key", (), f"S{KEY_LENGTH}")
        _growing(group, "status", (), f"S{STATUS_LENGTH}")
        for column in self.columns:
            _growing(group, column.name, column.row_shape, np.float64).attrs["unit"] = column.unit

    def _open_for_append(self) -> h5py.File:
        """The file open for writing in SWMR mode; a file a killed writer left flagged is first rewritten."""
        try:
            f = open_h5(self.path, "a", libver=LIBVER)
        except OSError as exc:
            if not writer_left_open(exc):
                why = (f"another program has held it open for {LOCK_WAIT_S:g} s" if held_by_another_program(exc)
                       else str(exc).splitlines()[0])
                raise ProjectFileError(f"{self.path}: cannot store results: {why}") from None
            replace_file(self.path, self._copy_as_is)
            f = open_h5(self.path, "a", libver=LIBVER)
        f.swmr_mode = True
        return f

    def _copy_as_is(self, target: h5py.File) -> None:
        with open_readonly(self.path) as source:
            copy_content(source, target)


def _copy_without_study(path: Path, study: str, target: h5py.File) -> None:
    """Copy the project file at ``path`` into the empty ``target``, leaving out the group of ``study``."""
    with open_readonly(path) as source:
        for key, value in source.attrs.items():
            target.attrs[key] = value
        for name in source:
            if name != RESULTS:
                source.copy(source[name], target, name=name)
        others = [name for name in source[RESULTS] if name != study]
        if not others:
            return
        results = target.create_group(RESULTS)
        for key, value in source[RESULTS].attrs.items():
            results.attrs[key] = value
        for name in others:
            source.copy(source[RESULTS][name], results, name=name)


def _digest_of_keys(keys: Sequence[str]) -> str:
    """A SHA-256 (hex) of a set of case keys, whatever their order."""
    return hashlib.sha256("\n".join(sorted(set(keys))).encode("ascii")).hexdigest()


def _growing(group: h5py.Group, name: str, row: tuple[int, ...], dtype) -> h5py.Dataset:
    """An empty dataset of rows of shape ``row`` that grows along its first axis."""
    return group.create_dataset(name, shape=(0, *row), maxshape=(None, *row), chunks=(256, *row), dtype=dtype)


def _put_row(ds: h5py.Dataset, index: int, value) -> None:
    """Write row ``index`` of ``ds``, making the dataset exactly index + 1 rows long."""
    ds.resize(index + 1, axis=0)
    ds[index] = value


def _study_group(f: h5py.File, path: Path, study: str) -> h5py.Group:
    check_header(f, path)
    group = f.get(f"{RESULTS}/{study}")
    if group is None or group.attrs.get("kind") != "study":
        raise ProjectFileError(f"{path}: no study {study!r} in the results")
    return group


def _columns(group: h5py.Group) -> tuple[Column, ...]:
    """The value columns of a stored study, in the order they were declared."""
    names = [_text(name) for name in group.attrs["columns"]]
    return tuple(Column(name, _text(group[name].attrs["unit"]), int(np.prod(group[name].shape[1:], dtype=int)))
                 for name in names)


def _text(value) -> str:
    return value.decode("ascii") if isinstance(value, bytes) else str(value)
