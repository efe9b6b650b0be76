"""Readers of wheel and rail profile files: two-column tables and SIMPACK .prw/.prr.

Both return a ``Profile`` in the profile frame of core.contact.profile (y toward
the field side, z up, SI). Units are converted here, at the edge.

Two-column tables (read with core.tables.read_table): columns y and z (or, with a
header naming them, in either order; a table of two rows is read transposed), any
point order, in mm or m (``unit``; None = decided by magnitude: a profile's
lateral extent is ~0.1 m, so values beyond 1 are mm). Wheel tables are usually
drawn with the flange pointing up (z = r - r0, flange tip ~ +28 mm, as in the
shipped LMA table); ``flange_up=None`` detects that (the largest |z| is the flange)
and turns the profile to z up. A wheel whose flange lies at y > 0 is mirrored.

SIMPACK profile text files (.prw wheel, .prr rail): '!' starts a comment;
``header.begin … header.end`` holds ``type`` (0 rail, 1 wheel);
``spline.begin … spline.end`` holds the processing settings, of which these are
applied, in SIMPACK's order: ``shift.y``, ``shift.z``, ``rotate`` (about x),
``bound.y/z.min/max`` (active when min < max), ``mirror.y``, ``mirror.z``;
``units.len.f`` (user length per metre) and ``units.ang.f`` convert to SI; and
``point.begin … point.end`` holds the points "y z [weight]". SIMPACK's profile z
points DOWN, so z is negated on reading. ``inversion`` (point order) and
``approx.smooth`` do not change the curve and are ignored.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np

from core.contact.profile import GRID_STEP, POINT_ACCURACY, Profile, make_profile
from core.errors import InputError
from core.tables import TableError, read_table, read_text

_UNITS = {"mm": 1e-3, "m": 1.0}


def read_profile(path: str | os.PathLike, kind: str, *, unit: str | None = None,
                 flange_up: bool | None = None, name: str | None = None,
                 step: float = GRID_STEP, accuracy: float = POINT_ACCURACY) -> Profile:
    """Read a profile file of either format (by suffix: .prw/.prr are SIMPACK).

    kind: "wheel" or "rail". The other arguments: see ``read_profile_table``.
    """
    suffix = Path(path).suffix.lower()
    if suffix in (".prw", ".prr"):
        return read_simpack_profile(path, kind, name=name, step=step, accuracy=accuracy)
    return read_profile_table(path, kind, unit=unit, flange_up=flange_up, name=name,
                              step=step, accuracy=accuracy)


def read_profile_table(path: str | os.PathLike, kind: str, *, unit: str | None = None,
                       flange_up: bool | None = None, name: str | None = None,
                       step: float = GRID_STEP, accuracy: float = POINT_ACCURACY) -> Profile:
    """Read a two-column y, z profile table (see the module docstring).

    unit: "mm", "m" or None (detect). flange_up: wheels only; True if z is the
    radius increase (flange up), False if z is already up, None to detect.
    step, accuracy: grid step and the points' rms accuracy, as in
    core.contact.profile.make_profile [m].
    Raises InputError (TableError) naming the file, line and column.
    """
    table = read_table(path)
    source = table.source
    data, lines = _two_columns(table)
    factor = _unit_factor(data, unit, source)
    y, z = data[:, 0] * factor, data[:, 1] * factor
    if kind == "wheel":
        if flange_up is None:
            flange_up = z.max() > -z.min()
        if flange_up:
            z = -z
        if y[np.argmin(z)] > 0.0:
            y = -y
    return make_profile(name or Path(path).stem, kind, y, z, source=source, lines=lines,
                        step=step, accuracy=accuracy)


def _two_columns(table) -> tuple[np.ndarray, np.ndarray]:
    """The (y, z) columns of a table, and the file line of each point (every cell must be a number)."""
    table.require_complete()
    data = table.data
    if table.n_cols == 2:
        names = [c.strip().lower() for c in table.columns]
        if names[0].startswith("z") and names[1].startswith("y"):
            data = data[:, ::-1]
        return data, table.row_lines
    if table.n_rows == 2 and table.n_cols > 2:
        return data.T.copy(), np.full(table.n_cols, table.line_of_row(0))
    raise TableError(f"{table.source}: a profile table needs exactly two columns (y, z), "
                     f"this one has {table.n_cols}", line=table.first_data_line)


def _unit_factor(data: np.ndarray, unit: str | None, source: str) -> float:
    if unit is not None:
        if unit not in _UNITS:
            raise InputError(f"{source}: profile unit must be 'mm' or 'm', got {unit!r}")
        return _UNITS[unit]
    biggest = float(np.abs(data).max())
    if biggest > 1.0:
        return 1e-3
    if biggest < 0.2:
        return 1.0
    raise InputError(f"{source}: cannot tell mm from m (largest value {biggest:g}); "
                     f"give the unit")


# --- SIMPACK .prw / .prr ---------------------------------------------------------

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][+-]?\d+)?"
_POINT = re.compile(rf"^\s*({_NUMBER})[\s,;]+({_NUMBER})(?:[\s,;]+({_NUMBER}))?\s*$")
_SETTING = re.compile(r"^\s*([A-Za-z][\w.]*)\s*=\s*(.*?)\s*$")
_BLOCKS = ("header", "spline", "point")


def read_simpack_profile(path: str | os.PathLike, kind: str | None = None, *,
                         name: str | None = None, step: float = GRID_STEP,
                         accuracy: float = POINT_ACCURACY) -> Profile:
    """Read a SIMPACK .prw (wheel) or .prr (rail) profile text file.

    kind: "wheel", "rail", or None to take it from the header's ``type``; a
    file whose type contradicts ``kind`` is refused. See the module docstring
    for what is applied. step, accuracy: as in core.contact.profile.make_profile [m].
    Raises InputError naming the file and line.
    """
    source = str(path)
    text = read_text(path)      # UTF-8 (BOM or not), UTF-16 with a BOM, or Windows-1252
    blocks, points, point_lines = _parse_simpack(text, source)
    file_kind = _simpack_kind(blocks["header"], source)
    if kind is not None and kind != file_kind:
        raise InputError(f"{source}: header says this is a {file_kind} profile, "
                         f"a {kind} profile is needed here")
    y, z, keep = _apply_simpack_settings(points, blocks["spline"], source)
    _check_order(y, point_lines[keep], source)
    return make_profile(name or Path(path).stem, file_kind, y, z, source=source,
                        lines=point_lines[keep], step=step, accuracy=accuracy)


def _check_order(y: np.ndarray, lines: np.ndarray, source: str) -> None:
    """An ordered profile whose lateral position turns back folds over itself."""
    direction = np.sign(y[-1] - y[0])
    back = np.flatnonzero(np.diff(y) * direction < 0.0)
    if back.size:
        i = back[0] + 1
        raise InputError(f"{source}, line {lines[i]}: the profile turns back laterally "
                         f"(y = {y[i - 1] * 1e3:.4f} then {y[i] * 1e3:.4f} mm): it folds "
                         f"over itself or its points are out of order")


def _strip_comment(line: str) -> str:
    """The line without its '!' comment (a '!' inside quotes is kept)."""
    quoted = False
    for i, ch in enumerate(line):
        if ch == "'":
            quoted = not quoted
        elif ch == "!" and not quoted:
            return line[:i]
    return line


def _parse_simpack(text: str, source: str):
    """The settings of each block {block: {key: (value, line)}} and the points."""
    blocks: dict[str, dict[str, tuple[str, int]]] = {}
    open_blocks: list[tuple[str, int]] = []
    points: list[tuple[float, float]] = []
    point_lines: list[int] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = _strip_comment(raw).strip()
        if not line:
            continue
        low = line.lower()
        if low.endswith(".begin") and low[:-6] in _BLOCKS:
            block = low[:-6]
            if block in blocks:
                raise InputError(f"{source}, line {number}: second '{block}.begin' block")
            blocks[block] = {}
            open_blocks.append((block, number))
            continue
        if low.endswith(".end") and low[:-4] in _BLOCKS:
            block = low[:-4]
            if not open_blocks or open_blocks[-1][0] != block:
                raise InputError(f"{source}, line {number}: '{block}.end' without a matching "
                                 f"'{block}.begin'")
            open_blocks.pop()
            continue
        if not open_blocks:
            raise InputError(f"{source}, line {number}: text outside any block: {raw.strip()!r}")
        block = open_blocks[-1][0]
        if block == "point":
            match = _POINT.match(line)
            if match is None:
                raise InputError(f"{source}, line {number}: a point must be 'y z [weight]' "
                                 f"numbers, got {raw.strip()!r}")
            y, z = (float(match.group(k).replace("d", "e").replace("D", "e")) for k in (1, 2))
            points.append((y, z))
            point_lines.append(number)
            continue
        match = _SETTING.match(line)
        if match is None:
            raise InputError(f"{source}, line {number}: expected 'key = value' in the "
                             f"{block} block, got {raw.strip()!r}")
        blocks[block][match.group(1).lower()] = (match.group(2), number)
    if open_blocks:
        block, number = open_blocks[-1]
        raise InputError(f"{source}, line {number}: '{block}.begin' is never closed "
                         f"('{block}.end' missing)")
    for block in ("header", "point"):
        if block not in blocks:
            raise InputError(f"{source}: no '{block}.begin … {block}.end' block: "
                             f"not a SIMPACK profile file")
    blocks.setdefault("spline", {})
    if len(points) < 10:
        raise InputError(f"{source}: the point block holds {len(points)} points, "
                         f"at least 10 are needed")
    return blocks, np.array(points), np.array(point_lines)


def _number(settings: dict, key: str, default: float, source: str) -> float:
    if key not in settings:
        return default
    text, line = settings[key]
    try:
        value = float(text.replace("d", "e").replace("D", "e"))
    except ValueError:
        raise InputError(f"{source}, line {line}: {key} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{source}, line {line}: {key} must be finite, got {text!r}")
    return value


def _simpack_kind(header: dict, source: str) -> str:
    if "type" not in header:
        raise InputError(f"{source}: the header has no 'type' (0 = rail, 1 = wheel)")
    value = _number(header, "type", 0.0, source)
    if value not in (0.0, 1.0):
        raise InputError(f"{source}, line {header['type'][1]}: header type must be 0 (rail) "
                         f"or 1 (wheel), got {header['type'][0]!r}")
    return "wheel" if value == 1.0 else "rail"


def _flag(settings: dict, key: str, source: str) -> bool:
    value = _number(settings, key, 0.0, source)
    if value not in (0.0, 1.0):
        raise InputError(f"{source}, line {settings[key][1]}: {key} must be 0 or 1, "
                         f"got {settings[key][0]!r}")
    return value == 1.0


def _apply_simpack_settings(points: np.ndarray, spline: dict, source: str):
    """Points in the user unit and SIMPACK frame → profile frame [m], z up."""
    length = _number(spline, "units.len.f", 1.0, source)
    angle = _number(spline, "units.ang.f", 1.0, source)
    for key, value in (("units.len.f", length), ("units.ang.f", angle)):
        if value <= 0.0:
            raise InputError(f"{source}, line {spline[key][1]}: {key} must be > 0, got {value:g}")
    y = points[:, 0] + _number(spline, "shift.y", 0.0, source)
    z = points[:, 1] + _number(spline, "shift.z", 0.0, source)
    rotate = _number(spline, "rotate", 0.0, source) / angle
    if rotate != 0.0:
        c, s = math.cos(rotate), math.sin(rotate)
        y, z = c * y - s * z, s * y + c * z
    keep = np.ones(y.size, dtype=bool)
    for axis, values in (("y", y), ("z", z)):
        lo = _number(spline, f"bound.{axis}.min", 1.0, source)
        hi = _number(spline, f"bound.{axis}.max", 0.0, source)
        if lo < hi:
            keep &= (values >= lo) & (values <= hi)
    if _flag(spline, "mirror.y", source):
        y = -y
    if _flag(spline, "mirror.z", source):
        z = -z
    if keep.sum() < 10:
        raise InputError(f"{source}: the bounds leave {int(keep.sum())} points, at least 10 needed")
    return y[keep] / length, -z[keep] / length, keep
