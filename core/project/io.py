"""Loading and saving project files: validation and migration on load, atomic replace on save.

One at a time: reading, saving and appending study results (core.project.results_store)
all hold ``project_lock(path)`` while they have the file open, so a save never
replaces the file in the middle of an append, it carries over every case
appended before it, and a read never meets a half-done write (HDF5 also refuses
to open a file for writing that the same process has open). The lock is per
process. Between programs HDF5's own file lock holds: a program that finds the
file open in another (a study's writer appending, ``semirail study summary``
reading) waits for it (``open_h5``, up to LOCK_WAIT_S); two programs must still
not write one project file at the same time.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as _dt
import errno as _errno
import os
import re
import stat
import threading
import typing
from time import monotonic as _monotonic
from time import sleep as _sleep
from pathlib import Path
from typing import Iterator

import h5py

from core import __version__
from core.errors import InputError
from core.project.codec import CodecError, read_description, write_description
from core.project.migrations import MIGRATIONS
from core.project.schema import (FORMAT_NAME, LIBVER, SCHEMA_VERSION, Project, Provenance,
                                 section_names)


class ProjectFileError(InputError):
    """A project file that cannot be read (corrupted, truncated, foreign, newer) or written."""


_LOCKS: dict[str, threading.RLock] = {}
_LOCKS_GUARD = threading.Lock()
LOCK_WAIT_S = 30.0
"""How long an open waits for another program that has the file open (HDF5's file lock): a study's
writer appends a case in milliseconds and a reader (``semirail study summary``, the GUI) reads in
well under a second, so they take turns instead of one of them failing."""


def project_lock(path: str | os.PathLike) -> threading.RLock:
    """The lock held by whoever has the project file at ``path`` open (one per file, reentrant)."""
    key = os.path.realpath(path)
    with _LOCKS_GUARD:
        return _LOCKS.setdefault(key, threading.RLock())


@contextlib.contextmanager
def _locked(*paths: Path) -> Iterator[None]:
    """Hold the locks of ``paths`` (taken in one global order, so two saves cannot deadlock)."""
    with contextlib.ExitStack() as stack:
        for key in sorted({os.path.realpath(p) for p in paths}):
            stack.enter_context(project_lock(key))
        yield


def new_project() -> Project:
    """A project with every section at its default."""
    return Project()


def load_project(path: str | os.PathLike) -> Project:
    """Read and validate the project file at ``path`` (opened read-only, never modified).

    A file of an older schema is read through ``MIGRATIONS`` (in memory; the file
    stays as it is until it is saved).
    """
    path = Path(path)
    try:
        with open_current(path) as f:
            return _read_project(f, path)
    except ProjectFileError:
        raise
    except CodecError as exc:
        raise ProjectFileError(f"{path}: damaged project: {exc}") from None
    except (OSError, KeyError, RuntimeError, ValueError) as exc:
        raise ProjectFileError(f"{path}: not a readable HDF5 project file "
                               f"(corrupted or truncated?): {_short(exc)}") from None


@contextlib.contextmanager
def open_current(path: str | os.PathLike) -> Iterator[h5py.File]:
    """The project file at ``path`` opened read-only in the current schema.

    For a file of the current schema that is the file itself; for an older one an
    in-memory copy brought up to date by ``MIGRATIONS``. Raises ProjectFileError
    for a missing, unreadable, foreign or newer file.
    """
    path = Path(path)
    with open_readonly(path) as f:
        version = check_header(f, path)
        if version == SCHEMA_VERSION:
            yield f
            return
        with h5py.File(f"migrating-{id(f)}", "w", driver="core", backing_store=False) as copy:
            copy_content(f, copy)
            for old in range(version, SCHEMA_VERSION):
                MIGRATIONS[old](copy)
            copy.attrs["migrated_from"] = version  # the schema of the file itself, for its provenance
            yield copy


@contextlib.contextmanager
def open_readonly(path: Path) -> Iterator[h5py.File]:
    """``path`` opened read-only with plain h5py, or ProjectFileError saying why it cannot be.

    A file whose last results writer was killed mid-append still carries HDF5's
    "open for writing" flag; it is read as the single-writer/multiple-reader
    mode allows (everything up to the last completed write).
    """
    with project_lock(path):
        if not path.is_file():
            raise ProjectFileError(f"{path}: no such file")
        with _open_file(path) as f:
            yield f


def _open_file(path: Path) -> h5py.File:
    try:
        return open_h5(path, "r")
    except OSError as exc:
        if held_by_another_program(exc):
            raise ProjectFileError(f"{path}: another program has held it open for writing for {LOCK_WAIT_S:g} s; "
                                   f"try again when it is done") from None
        if not writer_left_open(exc):
            raise ProjectFileError(f"{path}: not a readable HDF5 project file "
                                   f"(corrupted or truncated?): {_short(exc)}") from None
    try:
        return open_h5(path, "r", swmr=True, libver=LIBVER)
    except OSError as exc:
        raise ProjectFileError(f"{path}: not a readable HDF5 project file: {_short(exc)}") from None


def open_h5(path: Path, mode: str, **options) -> h5py.File:
    """h5py.File(path, mode, **options), waiting up to LOCK_WAIT_S while another program holds the
    file's lock; the last OSError after that (or any other at once)."""
    deadline, pause = None, 0.005
    while True:
        try:
            return h5py.File(path, mode, **options)
        except OSError as exc:
            if not held_by_another_program(exc):
                raise
            now = _monotonic()
            deadline = now + LOCK_WAIT_S if deadline is None else deadline
            if now >= deadline:
                raise
            _sleep(pause)
            pause = min(2 * pause, 0.1)


def held_by_another_program(exc: OSError) -> bool:
    """True when HDF5 refused a file because another process holds its lock."""
    return "unable to lock file" in str(exc)


def copy_content(source: h5py.File, target: h5py.File) -> None:
    """Copy every attribute of the root and every member of ``source`` into the empty ``target``."""
    for key, value in source.attrs.items():
        target.attrs[key] = value
    for name in source:
        source.copy(source[name], target, name=name)


def writer_left_open(exc: OSError) -> bool:
    """True when HDF5 refused a file because a writer's consistency flag is still set."""
    return "consistency flags" in str(exc)


def check_header(f: h5py.File, path: Path) -> int:
    """The schema version of the open file ``f`` (from ``path``), or ProjectFileError if it is
    not a project this version reads."""
    if _attr(f, "format") != FORMAT_NAME:
        raise ProjectFileError(f"{path}: an HDF5 file, but not a SemiRail project (no format tag)")
    version = f.attrs.get("schema_version")
    if version is None or int(version) < 1:
        raise ProjectFileError(f"{path}: SemiRail project without a valid schema version")
    if int(version) > SCHEMA_VERSION:
        raise ProjectFileError(f"{path}: written by a newer SemiRail (schema {int(version)}); "
                               f"this version reads schema {SCHEMA_VERSION} and older")
    return int(version)


def _read_project(f: h5py.File, path: Path) -> Project:
    hints = typing.get_type_hints(Project)
    sections = {}
    for name in section_names():
        if name in f:
            sections[name] = read_description(f[name], hints[name])
    version = int(f.attrs.get("migrated_from", f.attrs["schema_version"]))
    provenance = Provenance(app_version=_attr(f, "app_version"), schema_version=version,
                            created=_attr(f, "created"), modified=_attr(f, "modified"))
    return Project(**sections, provenance=provenance)


def save_project(project: Project, path: str | os.PathLike,
                 carry_from: str | os.PathLike | None = None) -> Project:
    """Write ``project`` to ``path`` atomically and return it with updated provenance.

    The file is written to a temporary file beside ``path`` and then moved over it,
    so a failure leaves any existing file untouched. Groups that are not sections
    (the study results) are copied from ``carry_from`` (default: ``path`` if it is a
    SemiRail project) so that saving never loses results; the copy and the
    replace happen under ``project_lock`` of both files. A read-only ``path`` is
    refused; an existing file's permissions are kept.
    """
    path = Path(path)
    source = Path(carry_from) if carry_from is not None else path
    _check_writable(path)
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    provenance = Provenance(app_version=__version__, schema_version=SCHEMA_VERSION,
                            created=project.provenance.created or now, modified=now)
    project = dataclasses.replace(project, provenance=provenance)
    with _locked(path, source):
        replace_file(path, lambda f: (_write_project(f, project), _carry_results(source, f)))
    return project


def replace_file(path: Path, fill: typing.Callable[[h5py.File], object]) -> None:
    """Write a new HDF5 file with ``fill(file)`` and move it over ``path`` in one step.

    The caller holds ``project_lock(path)``. The new file is fsynced before the
    replace; it keeps the old file's permission bits. Any failure removes the
    temporary file and raises ProjectFileError naming ``path`` only.
    """
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    try:
        with h5py.File(tmp, "w", libver=LIBVER) as f:
            fill(f)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        if path.exists():
            os.chmod(tmp, stat.S_IMODE(path.stat().st_mode))
        os.replace(tmp, path)
    except (OSError, TypeError) as exc:
        tmp.unlink(missing_ok=True)
        raise ProjectFileError(f"{path}: could not save the project: {_reason(exc, tmp, path)}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _check_writable(path: Path) -> None:
    """Refuse, before writing anything, a save that cannot or must not replace ``path``."""
    folder = path.parent
    if not folder.is_dir():
        raise ProjectFileError(f"{path}: could not save the project: the folder {folder} does not exist")
    if path.is_dir():
        raise ProjectFileError(f"{path}: could not save the project: that is a folder")
    if path.exists():
        mode = path.stat().st_mode
        if not os.access(path, os.W_OK) or not mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH):
            raise ProjectFileError(f"{path}: the file is read-only; save the project under another name")
    if not os.access(folder, os.W_OK):
        raise ProjectFileError(f"{path}: could not save the project: no permission to write in {folder}")


def _write_project(f: h5py.File, project: Project) -> None:
    f.attrs["format"] = FORMAT_NAME
    f.attrs["schema_version"] = SCHEMA_VERSION
    f.attrs["app_version"] = project.provenance.app_version
    f.attrs["created"] = project.provenance.created
    f.attrs["modified"] = project.provenance.modified
    for name in section_names():
        write_description(f.create_group(name), getattr(project, name))


def _carry_results(source: Path, f: h5py.File) -> None:
    """Copy the non-section groups (the results) of the project file ``source``, if any, into ``f``."""
    if not source.is_file():
        return
    try:
        with open_current(source) as old:
            for name in old.keys():
                if name not in section_names():
                    old.copy(old[name], f, name=name)
    except ProjectFileError:
        return  # not a project we can read (foreign, damaged): it holds no results of ours


def _attr(node, key: str) -> str:
    value = node.attrs.get(key, "")
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


def _short(exc: BaseException) -> str:
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def _reason(exc: BaseException, tmp: Path, path: Path) -> str:
    """Why a write failed, in the user's terms: no temporary file name, no HDF5 call stack."""
    code = getattr(exc, "errno", None)
    if code is None:  # h5py puts the system's reason inside its own message
        found = re.search(r"errno = (\d+)", str(exc))
        code = int(found.group(1)) if found else None
    if code in _errno.errorcode:
        return os.strerror(code)
    return _short(exc).replace(str(tmp), path.name).replace(tmp.name, path.name)
