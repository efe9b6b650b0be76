"""What a SemiRail project file holds (schema version 2).

File layout (readable with plain h5py)::

    /                     attrs: format="semirail-project", schema_version, app_version,
                                 created, modified (ISO 8601, UTC)
    /irregularity         core.track.IrregularitySettings   (spectrum, band, seed, length)
    /layout               core.track.TrackLayout            (segments)
    /ride_index           core.evaluate.RideIndexSettings
    /ride_record          core.evaluate.records.AccelerationRecord (the signal the user loaded)
    /vehicle              core.vehicle.VehicleDescription   (bodies, elements, wheel-rail pair)
    /damper               core.damper.section.DamperSection (rig records, model, fit, inverse)
    /control              core.control.ControlSettings      (semi-active controller of the lateral dampers)
    /studies              core.studies.results.StudyResults  (latest run, speed sweep, critical speed, curve;
                          drafts: the study page's studies not started, each its name and definition JSON)
    /results              the cases of studies, appended one at a time (below); absent before any
    /results_v1           a schema-1 file's free-form /results, kept as it was (never read)

A section missing from a file (one written before the section existed, such as
/control in the first schema-2 files) reads as the section's default, as a member
missing from a section group does (core.project.codec); so adding a section, or a
member with a default, needs no migration. /studies/drafts is such a member: a
file saved before drafts were kept has none and reads as a project without
drafts, and the schema version stays 2. Each section group is a description
written by core.project.codec; every numeric dataset carries its unit in the
attribute ``unit`` (SI; "1" for a dimensionless number; core.project.units has
the conventions).

The results area (core.project.results_store) holds one group per study::

    /results/<study key>  attrs: kind="study", definition (the study's JSON), columns (their
                          names in order), created, cases_total (how many cases the study has),
                          cases_digest (a hash of their keys; absent in studies stored before)
        key      (n,)  ASCII, the case key: a hash of everything that makes the case's result
        status   (n,)  ASCII, "ok" or why the case failed
        <column> (n,) or (n, width) float64, attribute unit: the case's values

Every dataset is chunked and resizable along its first axis (maxshape None).
A case is appended by growing the value columns and ``status`` first, then
``key``: the number of stored cases is the length of ``key``, and rows of other
datasets beyond it (a case cut off by a crash) are ignored and overwritten by
the next append. The file is written in HDF5's 1.10 format (``LIBVER``) so that
an append runs in single-writer/multiple-reader (SWMR) mode, where the file on
disk stays consistent if the writer is killed. Saving the project copies the
results area over unchanged (core.project.io); deleting a study
(results_store.delete_study) rewrites the file without its group, atomically,
like a save. Schema 1 had no results area
(``MIGRATIONS`` in core.project.migrations reads it).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from core.control import ControlSettings
from core.damper.section import DamperSection
from core.evaluate.records import AccelerationRecord
from core.evaluate.ride_index import RideIndexSettings
from core.studies.results import StudyResults
from core.track import IrregularitySettings, TrackLayout
from core.vehicle import VehicleDescription

FORMAT_NAME = "semirail-project"
SCHEMA_VERSION = 2
LIBVER = ("v110", "v110")
"""HDF5 format bounds of the files written: the 1.10 format, readable by HDF5 1.10 and later, has SWMR."""


@dataclass(frozen=True)
class Provenance:
    """Where a project file came from: program and schema version, dates (ISO 8601, UTC)."""

    app_version: str = ""
    schema_version: int = SCHEMA_VERSION
    created: str = ""
    modified: str = ""


@dataclass(frozen=True, eq=False)
class Project:
    """Everything a project file holds that the user edits. Change it with dataclasses.replace."""

    irregularity: IrregularitySettings = field(default_factory=IrregularitySettings)
    layout: TrackLayout = field(default_factory=TrackLayout)
    ride_index: RideIndexSettings = field(default_factory=RideIndexSettings)
    ride_record: AccelerationRecord = field(default_factory=AccelerationRecord)
    vehicle: VehicleDescription = field(default_factory=VehicleDescription.crh380a)
    damper: DamperSection = field(default_factory=DamperSection)
    control: ControlSettings = field(default_factory=ControlSettings)
    studies: StudyResults = field(default_factory=StudyResults)
    provenance: Provenance = field(default_factory=Provenance, compare=False)


def section_names() -> tuple[str, ...]:
    """The names of the project's sections, i.e. its top-level groups (provenance excluded)."""
    return tuple(f.name for f in dataclasses.fields(Project) if f.name != "provenance")
