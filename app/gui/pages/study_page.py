"""The study page: define, run, cancel and resume sweeps of controlled runs in the background, and look at
their results as they come in: the delay map with boundary curves, effective regions and permissible
delays (Figs. 24, 26–28), the 3-D ride-index surface with the passive plane (Figs. 23, 25), W against
speed (Fig. 19), the summary table; and export every view and one report PDF.

Where a study lives. A study's cases go to the project file's results area (core.project.results_store)
as they finish, so a study needs the project saved to a file first, and it runs on the inputs saved
there (the page refuses to start while the project has unsaved changes, so that the stored cases always
belong to the file's vehicle, track and controller). Saving later carries every stored case over
(core.project.io.save_project under the lock an append holds), so a save during a study and the study
never lose each other's data. A study that has not been started is a draft: the drafts are part of the
project (its ``studies`` section, core.studies.results.StudyDraft, each the JSON of its StudySetup), so
making, editing, duplicating and deleting one is an edit of the project like any other: undoable (Edit ▸
Undo, or the page's Undo / Redo), it makes the project modified, and it is saved with it and back when the
project is opened. Starting a draft takes it out of the drafts and saves the project at once (its study
runs on the file, which must hold the project as it is); its definition is then the stored study's, in the
results area, and the undo history ends there, since undoing past the start would bring back a draft of a
study that exists. A started study keeps its definition (Duplicate makes an editable draft of it); Delete
study removes it and its cases from the file, after a confirmation saying how many cases go (not
undoable; refused while it runs). Closing the window stops a running study after the cases in flight;
Start on the same study resumes it (the stored cases are skipped).

Staying responsive. On local cores the cases run in worker processes (core.studies.sweep's "processes"
executor): a case's Python work (its model, track and indices) would otherwise share this process's
interpreter lock with the GUI thread. A running study's views are redrawn at most every
study_jobs.VIEW_INTERVAL_S, and only the tab in view; the others when their tab is shown. A redraw
gives the items already drawn the new data (the map's plot items, the surface's GL items) instead of
making them anew, and the surface's first picture is drawn off screen when the page is first shown
(tests/benchmarks/bench_gui_study.py measures the largest pause while a study runs).

Reading a case. A click on a grid point of the map or the surface (hovering, on the map) shows its τ1,
τ2, W and the improvement; *Open as run* runs that case (its strategy, speed, delays and first seed) on
the run page, with its time histories (``openRun(study_jobs.CaseRun)``, which the main window hands to
the run page).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
from PySide6.QtCore import QCoreApplication, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox, QComboBox, QFileDialog, QFormLayout, QGridLayout, QGroupBox, QHBoxLayout, QLabel, QLineEdit,
    QListWidget, QListWidgetItem, QMessageBox, QProgressBar, QPushButton, QScrollArea, QSpinBox, QSplitter,
    QTableWidget, QTableWidgetItem, QTabWidget, QVBoxLayout, QWidget,
)

from app.gui.pages import study_figures as figures
from app.gui.pages.base import Page
from app.gui.pages.study_jobs import CaseRun, StudyState, read_studies, run_study_job
from app.gui.pages.study_report import write_report
from app.gui.pages.study_setup import KIND_TEXT, StudySetup
from app.gui.widgets.figure import Band, Bars, Figure, HeatMap, Line, Polygon
from app.gui.widgets.param_form import ParamForm
from app.gui.widgets.plot_panel import PlotPanel
from app.gui.widgets.surface3d import SurfaceView
from core.control import REFERENCES, STRATEGIES
from core.errors import InputError
from core.paths import EXAMPLE_PROJECT
from core.project import save_project
from core.project import results_store
from core.studies.batch import default_workers
from core.studies.results import StudyDraft

_ERROR_STYLE = "color: #c00000;"
_NOTE_STYLE = "color: #505050;"
_FIELDS_OF_KIND = {
    "delay-map": {"speed_start", "speed_stop", "speed_step", "tau1_start", "tau1_stop", "tau1_step", "tau2_start",
                  "tau2_stop", "tau2_step"},
    "speed-sweep": {"speed_start", "speed_stop", "speed_step"},
    "seed-ensemble": {"speed_start", "tau1_start", "tau2_start"},
    "parameter-sweep": {"speed_start", "tau1_start", "tau2_start", "parameter_start", "parameter_stop",
                        "parameter_step"},
}
"""The grid fields each kind of study uses (the seeds, the run's length and rails: every kind)."""
_COMMON_FIELDS = {"first_seed", "seeds", "duration", "settling_time", "rigid_rails"}
MAP_TAB, SURFACE_TAB, RIDE_TAB = 0, 1, 2
"""The view tabs: the delay map with its table, the 3-D surface, W against speed or the parameter."""


def format_duration(seconds: float) -> str:
    """'45 s', '12 min', '3.5 h' (NaN: '?')."""
    if not math.isfinite(seconds):
        return "?"
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class _Relay(QObject):
    """Carries a running study's reports from the worker thread to the GUI thread (a queued signal)."""

    state = Signal(object)


class StudyPage(Page):
    """Studies ▸ Sweeps: the project's studies and their views."""

    sections = ()
    openRun = Signal(object)
    """A case to open as a run on the run page (study_jobs.CaseRun)."""

    def __init__(self, model, parent: QWidget | None = None):
        super().__init__(model, parent)
        self.undo_stack = model.undo_stack   # the drafts are the project's: one history with its other edits
        self.drafts: dict[str, StudySetup] = {}
        """The project's drafts this page can show, by name (read from its ``studies`` section)."""
        self.unreadable: dict[str, str] = {}
        """The project's drafts this page cannot read (a newer SemiRail's, a damaged one): name → why. They are
        listed and kept in the project as they are; only Delete changes them."""
        self._shown_drafts: tuple[StudyDraft, ...] | None = None   # the section's drafts the page shows
        self._starting: tuple[StudySetup, str] | None = None
        """A draft started (and its file) until its study is seen in the file: if the start fails before
        that, the draft goes back to the drafts."""
        self.states: dict[str, StudyState] = {}
        self.current = ""
        self.running = ""          # the study running ("" when none)
        self._running_path = ""
        self._picked = None        # (index of the map, i of τ1, j of τ2) of the grid point read
        self._stale: set[int] = set()  # the tabs whose views wait to be drawn
        self.loader = self.make_runner("Reading the project's studies…")
        self.loader.finished.connect(self._on_loaded)
        self.loader.failed.connect(self._on_load_failed)
        self.run_runner = self.make_runner("Running a study…")
        self.run_runner.finished.connect(self._on_run_finished)
        self.run_runner.failed.connect(self._on_run_failed)
        self.run_runner.cancelled.connect(self._on_run_cancelled)
        self.run_runner.busyChanged.connect(lambda _busy: self._update_buttons())
        self.report_runner = self.make_runner("Writing the study report…")
        self.report_runner.finished.connect(lambda path, s: self.statusMessage.emit(f"Exported {path} ({s:.1f} s)"))
        self.report_runner.failed.connect(lambda msg: QMessageBox.warning(self, "Export failed", msg))
        self._relay = _Relay(self)
        self._relay.state.connect(self._on_running_state)
        self.set_controls_and_plots(self._build_controls(), self._build_views())
        model.pathChanged.connect(lambda _path: self.reload())
        model.modifiedChanged.connect(lambda _modified: self._update_buttons())
        model.sectionChanged.connect(self._on_section_changed_here)
        QCoreApplication.instance().aboutToQuit.connect(self.run_runner.cancel)
        self._take_drafts(follow_changes=False)
        self.current = next(iter(self.drafts or self.unreadable), "")
        self.reload()

    def showEvent(self, event):
        super().showEvent(event)
        # the surface's first picture compiles GL shaders: drawn off screen now, not during a study
        QTimer.singleShot(0, self.surface, self.surface.warm_up)

    # ------------------------------------------------------------------ building
    def _build_controls(self) -> QWidget:
        self.study_list = QListWidget()
        self.study_list.setMaximumHeight(150)
        self.study_list.currentItemChanged.connect(self._on_list_item)
        buttons = QGridLayout()
        self.new_button = QPushButton("New", clicked=self.new_draft, toolTip="A new delay-map draft")
        self.duplicate_button = QPushButton("Duplicate", clicked=self.duplicate,
                                            toolTip="An editable draft with this study's definition")
        self.delete_button = QPushButton("Delete draft", clicked=self.delete_current,
                                         toolTip="Delete the draft shown (undoable), or the started study shown "
                                                 "and its stored cases (after a confirmation; not undoable)")
        self.undo_button = QPushButton("Undo", clicked=self.undo_stack.undo,
                                       toolTip="Undo the project's last edit (as Edit ▸ Undo)",
                                       enabled=self.undo_stack.canUndo())
        self.redo_button = QPushButton("Redo", clicked=self.undo_stack.redo,
                                       toolTip="Redo the project's edit undone last (as Edit ▸ Redo)",
                                       enabled=self.undo_stack.canRedo())
        self.undo_stack.canUndoChanged.connect(self.undo_button.setEnabled)
        self.undo_stack.canRedoChanged.connect(self.redo_button.setEnabled)
        for k, button in enumerate((self.new_button, self.duplicate_button, self.delete_button, self.undo_button,
                                    self.redo_button)):
            buttons.addWidget(button, k // 3, k % 3)
        studies_box = QGroupBox("Studies of the project")
        layout = QVBoxLayout(studies_box)
        layout.addWidget(self.study_list)
        layout.addLayout(buttons)

        self.kind_box = QComboBox()
        for kind, text in KIND_TEXT.items():
            self.kind_box.addItem(text, kind)
        self.kind_box.activated.connect(lambda _i: self._edit(kind=self.kind_box.currentData()))
        self.name_edit = QLineEdit(toolTip="Letters, digits, '_', '.', '-' (the study's key in the project file)")
        self.name_edit.editingFinished.connect(self._rename)
        self.strategy_boxes = {}
        strategies = QGridLayout()
        for k, strategy in enumerate(STRATEGIES):
            box = QCheckBox(figures.STRATEGY_TEXT[strategy])
            box.toggled.connect(self._on_strategies)
            self.strategy_boxes[strategy] = box
            strategies.addWidget(box, k // 3, k % 3)
        self.reference_box = QComboBox(toolTip="What W is compared with: the passive plane of the maps")
        for reference in REFERENCES:
            self.reference_box.addItem(figures.STRATEGY_TEXT[reference], reference)
        self.reference_box.activated.connect(lambda _i: self._edit(reference=self.reference_box.currentData()))
        self.parameter_edit = QLineEdit(toolTip="A numeric field: control.c_max, run.duration, "
                                                "vehicle.<element>.<field>… (SI)")
        self.parameter_edit.editingFinished.connect(lambda: self._edit(parameter=self.parameter_edit.text().strip()))
        self.form = ParamForm(StudySetup())
        self.form.edited.connect(lambda new: self._replace_setup(new, "Edit study grid"))
        self.form.refused.connect(self.statusMessage)
        self.definition_note = QLabel(wordWrap=True, styleSheet=_NOTE_STYLE)
        definition_box = QGroupBox("Definition")
        form_layout = QFormLayout(definition_box)
        form_layout.addRow("Kind", self.kind_box)
        form_layout.addRow("Name", self.name_edit)
        form_layout.addRow("Strategies", strategies)
        form_layout.addRow("Reference", self.reference_box)
        form_layout.addRow("Parameter", self.parameter_edit)
        form_layout.addRow(self.form)
        form_layout.addRow(self.definition_note)

        self.executor_box = QComboBox()
        self.executor_box.addItem("Local cores", "local")
        self.executor_box.addItem("Dask scheduler", "dask")
        self.executor_box.activated.connect(lambda _i: self._update_estimate())
        self.address_edit = QLineEdit("local", toolTip="tcp://HOST:8786, or 'local' for a LocalCluster here "
                                                       "(needs semirail[dask])")
        self.workers_box = QSpinBox(minimum=1, maximum=512, value=default_workers())
        self.workers_box.valueChanged.connect(lambda _v: self._update_estimate())
        self.estimate_label = QLabel(wordWrap=True)
        self.start_button = QPushButton("Start", clicked=self.start)
        self.cancel_button = QPushButton("Cancel", clicked=self.cancel)
        self.progress_bar = QProgressBar(maximum=1000, textVisible=False)
        self.progress_label = QLabel(wordWrap=True)
        self.file_label = QLabel(wordWrap=True, styleSheet=_NOTE_STYLE)
        run_box = QGroupBox("Run")
        run_layout = QFormLayout(run_box)
        run_layout.addRow("Executor", self.executor_box)
        run_layout.addRow("Scheduler", self.address_edit)
        run_layout.addRow("Workers", self.workers_box)
        run_layout.addRow(self.estimate_label)
        row = QHBoxLayout()
        row.addWidget(self.start_button)
        row.addWidget(self.cancel_button)
        run_layout.addRow(row)
        run_layout.addRow(self.progress_bar)
        run_layout.addRow(self.progress_label)
        run_layout.addRow(self.file_label)

        column = QWidget()
        layout = QVBoxLayout(column)
        for widget in (studies_box, definition_box, run_box):
            layout.addWidget(widget)
        layout.addStretch(1)
        scroll = QScrollArea(widgetResizable=True)
        scroll.setWidget(column)
        scroll.setMinimumWidth(400)
        return scroll

    def _build_views(self) -> QWidget:
        self.tabs = QTabWidget()
        # the map, its choices and the summary table
        self.map_panel = PlotPanel("Time-delay map")
        self.map_panel.set_placeholder("The delay map appears here as a delay-map study's cases come in.")
        self.heat_box, self.quantity_box = QComboBox(), QComboBox()
        self.quantity_box.addItem("ride index R", "R")
        self.quantity_box.addItem("improvement", "improvement")
        for box in (self.heat_box, self.quantity_box):
            box.activated.connect(lambda _i: self._show_map())
        self.overlay_list = QListWidget(maximumHeight=70)
        self.overlay_list.itemChanged.connect(lambda _item: self._show_map())
        self.region_box = QCheckBox("effective regions", checked=True)
        self.region_box.toggled.connect(lambda _on: self._show_map())
        self.table = QTableWidget(0, len(figures.SUMMARY_COLUMNS))
        self.table.setHorizontalHeaderLabels(figures.SUMMARY_COLUMNS)
        self.table.verticalHeader().hide()
        self.table.setMaximumHeight(150)
        choices = QHBoxLayout()
        choices.addWidget(QLabel("Heat map of"))
        choices.addWidget(self.heat_box, 1)
        choices.addWidget(self.quantity_box)
        choices.addWidget(self.region_box)
        map_tab = QWidget()
        layout = QVBoxLayout(map_tab)
        layout.addLayout(choices)
        layout.addWidget(QLabel("Boundary curves of:"))
        layout.addWidget(self.overlay_list)
        layout.addWidget(self.map_panel, 1)
        self.hover_label = QLabel(styleSheet=_NOTE_STYLE)
        layout.addWidget(self.hover_label)
        layout.addWidget(self.table)
        self.tabs.addTab(map_tab, "Delay map")
        # the surface
        self.surface = SurfaceView()
        self.surface.pointPicked.connect(self._on_point_picked)
        self.surface_box = QComboBox()
        self.surface_box.activated.connect(lambda _i: self._show_surface())
        self.png_width = QSpinBox(minimum=16, maximum=8000, value=1600, suffix=" px")
        self.png_height = QSpinBox(minimum=16, maximum=8000, value=1200, suffix=" px")
        bar = QHBoxLayout()
        bar.addWidget(self.surface_box, 1)
        bar.addWidget(QPushButton("Reset view", clicked=self.surface.reset_view))
        bar.addWidget(self.png_width)
        bar.addWidget(QLabel("×"))
        bar.addWidget(self.png_height)
        bar.addWidget(QPushButton("Export PNG…", clicked=self.ask_surface_png))
        surface_tab = QWidget()
        layout = QVBoxLayout(surface_tab)
        layout.addLayout(bar)
        layout.addWidget(self.surface, 1)
        self.tabs.addTab(surface_tab, "Surface")
        # W against speed or a parameter
        self.ride_panel = PlotPanel("Ride index against speed (Fig. 19)")
        self.ride_panel.set_placeholder("W against speed appears here for a speed sweep (and W against the "
                                        "parameter for a parameter sweep, W per seed for a seed ensemble).")
        self.tabs.addTab(self.ride_panel, "Ride index")
        self.tabs.currentChanged.connect(lambda _index: self._draw_stale())
        scene = self.map_panel.plot_item.scene()
        scene.sigMouseClicked.connect(self._on_map_clicked)
        scene.sigMouseMoved.connect(self._on_map_hovered)
        self.pick_label = QLabel("Click a grid point of the map or the surface to read it.", wordWrap=True)
        self.open_run_button = QPushButton("Open as run", clicked=self.open_picked_run, enabled=False,
                                           toolTip="Run the case picked (its strategy, speed, delays and first "
                                                   "seed) on the run page, with its time histories")
        pick_bar = QHBoxLayout()
        pick_bar.addWidget(self.pick_label, 1)
        pick_bar.addWidget(self.open_run_button)
        self.report_exports(self.map_panel, self.ride_panel)
        self.report_button = QPushButton("Export report…", clicked=self.ask_report,
                                         toolTip="One PDF: the definition, the summary table and every view")
        top = QHBoxLayout()
        self.view_title = QLabel()
        top.addWidget(self.view_title, 1)
        top.addWidget(self.report_button)
        views = QWidget()
        layout = QVBoxLayout(views)
        layout.addLayout(top)
        layout.addWidget(self.tabs, 1)
        layout.addLayout(pick_bar)
        return views

    # ------------------------------------------------------------------ the project's studies
    def refresh(self) -> None:
        """Another project (New / Open): a running study stops (it resumes with Start); its drafts show and
        its studies load."""
        self.run_runner.cancel()
        self._take_drafts(follow_changes=False)
        self.current = next(iter(self.drafts or self.unreadable), "")
        self.reload()

    def reload(self) -> None:
        """Read the studies of the project's file in the background (none while it has no file)."""
        self.states = {}
        if self._project_file():
            self.loader.submit(read_studies, path=self.model.path)
        self._fill_list()

    def _project_file(self) -> str:
        """The project's file if a study can be stored in it ("" for none or the bundled example)."""
        path = self.model.path
        if not path or Path(path).resolve() == EXAMPLE_PROJECT.resolve():
            return ""
        return path

    def _on_loaded(self, states: list, _seconds: float) -> None:
        running = self.states.get(self.running) if self.running else None
        self.states = {s.name: s for s in states}
        if running is not None:  # the running study's reports are newer than the file read
            self.states[running.name] = running
        if not self.current and self.states:
            self.current = next(iter(self.states))
        self._fill_list()
        self._rename_drafts_named_like_studies()

    def _on_load_failed(self, message: str) -> None:
        self.states = {}
        self._fill_list()
        self.statusMessage.emit(f"Cannot read the project's studies: {message}")

    def _fill_list(self) -> None:
        self.study_list.blockSignals(True)
        self.study_list.clear()
        for name, state in self.states.items():
            setup = state.setup
            total = setup.case_count() if setup is not None else 0
            label = f"{name} — {state.done}/{total or '?'} cases" + (" (running)" if name == self.running else "")
            self._list_item(label, name)
        for name in self.drafts:
            self._list_item(f"{name} — draft", name)
        for name in self.unreadable:
            self._list_item(f"{name} — draft (cannot be read)", name)
        self.study_list.blockSignals(False)
        for row in range(self.study_list.count()):
            if self.study_list.item(row).data(Qt.ItemDataRole.UserRole) == self.current:
                self.study_list.setCurrentRow(row)
        self._show_current()

    def _list_item(self, label: str, name: str) -> None:
        item = QListWidgetItem(label)
        item.setData(Qt.ItemDataRole.UserRole, name)
        self.study_list.addItem(item)

    def _on_list_item(self, item, _previous=None) -> None:
        if item is not None:
            self.current = item.data(Qt.ItemDataRole.UserRole)
            self._set_picked(None)
            self._show_current()

    # ------------------------------------------------------------------ drafts (the project's, undoable)
    def _on_section_changed_here(self, name: str) -> None:
        # the run page stores its results in the same section: only a change of the drafts matters here
        if name == "studies" and self.model.section("studies").drafts is not self._shown_drafts:
            self._take_drafts(follow_changes=True)
            self._fill_list()

    def _take_drafts(self, follow_changes: bool) -> None:
        """Read the project's drafts into ``drafts`` and ``unreadable``. Following changes (an edit, an undo,
        a redo), the study shown becomes the first draft that is new or changed, so the user sees what
        the step did; a study shown that is gone gives way to the first one left."""
        records = self.model.section("studies").drafts
        before = {r.name: r.definition for r in self._shown_drafts or ()}
        self._shown_drafts = records
        self.drafts, self.unreadable = {}, {}
        for record in records:
            try:
                setup = StudySetup.from_json(record.definition)
            except InputError as exc:
                self.unreadable[record.name] = str(exc)
                continue
            self.drafts[record.name] = setup if setup.name == record.name else dataclasses.replace(
                setup, name=record.name)
        changed = [r.name for r in records if before.get(r.name) != r.definition]
        if follow_changes and changed:
            self.current = changed[0]
        elif follow_changes and self.current not in self.drafts and self.current not in self.unreadable \
                and self.current not in self.states:
            self.current = next(iter(self.states or self.drafts or self.unreadable), "")

    def _change_drafts(self, new: dict, text: str) -> None:
        """Make ``new`` (name → StudySetup, in order) the project's readable drafts as one undoable edit
        called ``text``; the drafts this page cannot read stay as they are (after them)."""
        kept = {r.name: r for r in self.model.section("studies").drafts}
        records = [kept[name] if name in kept and self.drafts.get(name) == setup else StudyDraft(name, setup.to_json())
                   for name, setup in new.items()]   # an unchanged draft keeps its record: its JSON as read
        records += [r for r in kept.values() if r.name in self.unreadable and r.name not in new]
        self._put_drafts(tuple(records), text)

    def _put_drafts(self, records: tuple, text: str) -> None:
        studies = self.model.section("studies")
        if records != studies.drafts:
            self.model.set_section("studies", dataclasses.replace(studies, drafts=records), text)

    def _free_name(self, base: str, taken: set | None = None) -> str:
        """``base``, or ``base-2``, ``base-3``… the first not in ``taken`` (default: every study and draft)."""
        taken = set(self.drafts) | set(self.unreadable) | set(self.states) if taken is None else taken
        name, k = base, 2
        while name in taken:
            name, k = f"{base}-{k}", k + 1
        return name

    def _rename_drafts_named_like_studies(self) -> None:
        """A draft named like a stored study (one the command line started in a file saved with that draft)
        gets a free name, as an edit of the project, so that neither hides the other."""
        records = self.model.section("studies").drafts
        clashing = [r.name for r in records if r.name in self.states]
        if not clashing:
            return
        taken = {r.name for r in records} | set(self.states)
        renamed = []
        for record in records:
            if record.name not in self.states:
                renamed.append(record)
                continue
            name = self._free_name(record.name, taken)
            taken.add(name)
            setup = self.drafts.get(record.name)
            renamed.append(StudyDraft(name, record.definition if setup is None
                                      else dataclasses.replace(setup, name=name).to_json()))
        self._put_drafts(tuple(renamed), f"Rename drafts named like started studies ({', '.join(clashing)})")
        self.statusMessage.emit(f"Drafts renamed: a started study has the name of {', '.join(clashing)}")

    def new_draft(self) -> None:
        """A new draft: the paper's 300 km/h SH / SH-ADD delay map on the 21 × 21 grid, on the project's track
        seed (as ``semirail study … --seeds N`` starts from it)."""
        setup = StudySetup(name=self._free_name("delay-map"), first_seed=self.model.section("irregularity").seed)
        self._change_drafts(self.drafts | {setup.name: setup}, "New study")

    def duplicate(self) -> None:
        """A draft with the definition of the study shown (its controller: the project's at start)."""
        setup = self.current_setup()
        if setup is None:
            return
        copy = dataclasses.replace(setup, name=self._free_name(setup.name), control=None)
        self._change_drafts(self.drafts | {copy.name: copy}, f"Duplicate {setup.name}")

    def delete_current(self) -> None:
        """Delete the draft shown, or the started study shown (delete_study)."""
        if self.current in self.drafts or self.current in self.unreadable:
            self.delete_draft()
        elif self.current in self.states:
            self.delete_study()

    def delete_draft(self) -> None:
        """Delete the draft shown (undoable; a started study stays in the project file)."""
        if self.current in self.drafts or self.current in self.unreadable:
            records = tuple(r for r in self.model.section("studies").drafts if r.name != self.current)
            self._put_drafts(records, f"Delete {self.current}")

    def delete_study(self) -> None:
        """Delete the started study shown and its stored cases from the project file, once the user
        confirms how many cases go. Not undoable (the cases are gone from the file); refused while it runs."""
        name, path = self.current, self._project_file()
        state = self.states.get(name)
        if state is None or name in self.drafts or not path:
            return
        if name == self.running:
            QMessageBox.information(self, "The study is running",
                                    f"Study {name} is running: cancel it, then delete it.")
            return
        cases = f"{state.done} stored case{'' if state.done == 1 else 's'}"
        answer = QMessageBox.warning(
            self, "Delete study", f"Delete study {name} from {Path(path).name}? Its {cases} will be lost; "
                                  f"this cannot be undone.",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.Cancel, QMessageBox.StandardButton.Cancel)
        if answer != QMessageBox.StandardButton.Yes:
            return
        try:
            removed = results_store.delete_study(path, name)
        except InputError as exc:
            QMessageBox.warning(self, "Cannot delete the study", str(exc))
            return
        self.states.pop(name, None)
        self.current = next(iter(self.states or self.drafts or self.unreadable), "")
        self._fill_list()
        self.loader.submit(read_studies, path=path)   # the file as it is now (a read in flight saw the study)
        self.statusMessage.emit(f"Study {name} deleted with its {removed} stored case{'' if removed == 1 else 's'}")

    def current_setup(self) -> StudySetup | None:
        """The setup of the study shown (a draft's or a stored study's), None if none."""
        if self.current in self.drafts:
            return self.drafts[self.current]
        state = self.states.get(self.current)
        return state.setup if state is not None else None

    def _replace_setup(self, new: StudySetup, text: str) -> None:
        if self.current in self.drafts and new != self.drafts[self.current]:
            self._change_drafts(self.drafts | {self.current: new}, text)

    def _edit(self, **changes) -> None:
        """Change fields of the draft shown; a refused change says why and changes nothing."""
        setup = self.drafts.get(self.current)
        if setup is None:
            return
        try:
            new = dataclasses.replace(setup, **changes)
        except InputError as exc:
            self.statusMessage.emit(str(exc))
            self._show_current()
            return
        self._replace_setup(new, f"Edit study {', '.join(changes)}")

    def _rename(self) -> None:
        name = self.name_edit.text().strip()
        setup = self.drafts.get(self.current)
        if setup is None or name == setup.name:
            return
        why = "empty" if not name else "taken" if name in self.drafts or name in self.unreadable or \
            name in self.states else ""
        if not why:
            try:
                results_store.check_study_key(name)   # the name is the study's group in the file once started
            except InputError as exc:
                why = str(exc)
        if why:
            self.statusMessage.emit(f"study name {name!r}: {why}; kept {setup.name}")
            self.name_edit.setText(setup.name)
            return
        renamed = {(name if k == setup.name else k): (dataclasses.replace(v, name=name) if k == setup.name else v)
                   for k, v in self.drafts.items()}
        self._change_drafts(renamed, f"Rename study {setup.name} to {name}")

    def _on_strategies(self) -> None:
        chosen = tuple(s for s, box in self.strategy_boxes.items() if box.isChecked())
        self._edit(strategies=chosen)

    # ------------------------------------------------------------------ showing the current study
    def _show_current(self) -> None:
        setup = self.current_setup()
        draft = self.current in self.drafts
        state = self.states.get(self.current)
        for widget in (self.kind_box, self.name_edit, self.reference_box, self.parameter_edit, self.form,
                       *self.strategy_boxes.values()):
            widget.setEnabled(draft)
        if setup is not None:
            for widget in (self.kind_box, self.reference_box, *self.strategy_boxes.values()):
                widget.blockSignals(True)
            self.kind_box.setCurrentIndex(self.kind_box.findData(setup.kind))
            self.name_edit.setText(setup.name)
            self.reference_box.setCurrentIndex(self.reference_box.findData(setup.reference))
            self.parameter_edit.setText(setup.parameter)
            for strategy, box in self.strategy_boxes.items():
                box.setChecked(strategy in setup.strategies)
            for widget in (self.kind_box, self.reference_box, *self.strategy_boxes.values()):
                widget.blockSignals(False)
            self.form.set_value(setup)
            used = _FIELDS_OF_KIND[setup.kind] | _COMMON_FIELDS
            for f in dataclasses.fields(StudySetup):
                try:
                    self.form.editor(f.name).setEnabled(draft and f.name in used)
                except KeyError:
                    continue  # not a number of the form
            self.parameter_edit.setEnabled(draft and setup.kind == "parameter-sweep")
        if draft:
            note = ("A draft, saved with the project; starting it stores its definition with its cases in the "
                    "project file.")
        elif self.current in self.unreadable:
            note = (f"This page cannot read draft {self.current} ({self.unreadable[self.current]}); it is kept "
                    f"in the project as it is (Delete draft removes it).")
        elif state is not None:
            note = state.note or ("Started studies keep their definition: Duplicate makes an editable draft. "
                                  + (f"Its controller: {setup.control.strategy}, rate {setup.control.rate:g} Hz."
                                     if setup is not None and setup.control is not None else ""))
        else:
            note = "No study yet: New makes a draft of the paper's 300 km/h SH / SH-ADD delay map."
        self.definition_note.setText(note)
        self.view_title.setText(f"<b>{self.current}</b>" if self.current else "")
        self._update_estimate()
        self._update_buttons()
        self._show_progress(state)
        self._show_views(state)

    def _workers(self) -> int:
        return self.workers_box.value()

    def _update_estimate(self) -> None:
        setup = self.current_setup()
        if setup is None:
            self.estimate_label.setText("")
            return
        state = self.states.get(self.current)
        total = setup.case_count()
        done = state.done if state is not None else 0
        per_case = state.seconds_per_case() if state is not None else None
        seconds = setup.estimated_seconds(self._workers(), per_case) * (total - done) / max(total, 1)
        sizes = " × ".join(f"{n} {axis}" for axis, n in setup.axis_sizes().items() if n > 1) or "one case"
        self.estimate_label.setText(f"{total} runs ({sizes}, with the reference runs); {total - done} to run, "
                                    f"about {format_duration(seconds)} on {self._workers()} workers"
                                    + ("" if per_case else " (a first guess until cases are timed)"))

    def _update_buttons(self) -> None:
        busy = self.run_runner.busy
        setup = self.current_setup()
        state = self.states.get(self.current)
        self.start_button.setText("Resume" if state is not None and state.done else "Start")
        self.start_button.setEnabled(not busy and setup is not None)
        self.cancel_button.setEnabled(busy)
        self.duplicate_button.setEnabled(setup is not None)
        draft = self.current in self.drafts or self.current in self.unreadable
        self.delete_button.setText("Delete study" if not draft and state is not None else "Delete draft")
        self.delete_button.setEnabled(draft or (state is not None and self.current != self.running
                                                and bool(self._project_file())))
        self.report_button.setEnabled(state is not None and state.stored is not None and state.done > 0)
        path = self._project_file()
        if not path:
            self.file_label.setText("A study is stored in the project file: save the project first "
                                    "(File ▸ Save As).")
            self.file_label.setStyleSheet(_ERROR_STYLE)
        elif self.model.modified:
            self.file_label.setText(f"Save the project before starting: a study runs on the inputs saved in "
                                    f"{Path(path).name}.")
            self.file_label.setStyleSheet(_ERROR_STYLE)
        else:
            where = self._running_path if busy else path
            self.file_label.setText(f"Cases are stored in {Path(where).name} as they finish; a study that "
                                    f"stopped resumes with Start.")
            self.file_label.setStyleSheet(_NOTE_STYLE)

    def _set_progress_value(self, value: int) -> None:
        """QProgressBar.setValue repaints at once, which with the 3-D surface in view composes the whole
        window through GL each time: with updates off it is painted with the rest of the turn's changes."""
        self.progress_bar.setUpdatesEnabled(False)
        self.progress_bar.setValue(value)
        self.progress_bar.setUpdatesEnabled(True)

    def _show_progress(self, state: StudyState | None) -> None:
        setup = state.setup if state is not None else self.current_setup()
        if state is not None and state.progress is not None:
            p = state.progress
            self._set_progress_value(int(round(1000 * p.fraction)))
            self.progress_label.setText(f"{p.done + p.skipped} of {p.total} cases ({p.skipped} stored before), "
                                        f"{p.failed} failed, ETA {format_duration(p.eta_s)}")
        elif state is not None and setup is not None:
            total = setup.case_count()
            self._set_progress_value(int(round(1000 * state.done / max(total, 1))))
            self.progress_label.setText(f"{state.done} of {total} cases stored, {state.failed} failed"
                                        + (" (running: preparing the cases…)" if self.current == self.running
                                           else ""))
        else:
            self._set_progress_value(0)
            self.progress_label.setText("")

    # ------------------------------------------------------------------ views
    def _show_views(self, state: StudyState | None) -> None:
        maps = state.maps if state is not None else []
        labels = [figures.map_label(m) for m in maps]
        if labels != [self.heat_box.itemText(i) for i in range(self.heat_box.count())]:
            for box in (self.heat_box, self.surface_box):
                box.clear()
                box.addItems(labels)
            self.overlay_list.blockSignals(True)
            self.overlay_list.clear()
            for label in labels:
                item = QListWidgetItem(label)
                item.setFlags(item.flags() | Qt.ItemFlag.ItemIsUserCheckable)
                item.setCheckState(Qt.CheckState.Checked)
                self.overlay_list.addItem(item)
            self.overlay_list.blockSignals(False)
        self._stale = {MAP_TAB, SURFACE_TAB, RIDE_TAB}
        self._draw_stale()
        self._show_pick()
        self.resultsShown.emit()

    def _draw_stale(self) -> None:
        """Draw the views of the tab in view if they wait to be drawn."""
        tab = self.tabs.currentIndex()
        if tab not in self._stale:
            return
        self._stale.discard(tab)
        if tab == MAP_TAB:
            self._show_map()
            self._show_table(self._maps()[0])
        elif tab == SURFACE_TAB:
            self._show_surface()
        else:
            self._show_ride(self.states.get(self.current))

    def _maps(self) -> tuple[list, list]:
        state = self.states.get(self.current)
        return (state.maps, state.regions) if state is not None else ([], [])

    def _show_map(self) -> None:
        maps, regions = self._maps()
        chosen = [k for k in range(self.overlay_list.count())
                  if self.overlay_list.item(k).checkState() == Qt.CheckState.Checked and k < len(maps)]
        heat = maps[self.heat_box.currentIndex()] if maps and self.heat_box.currentIndex() >= 0 else None
        figure = figures.map_figure([maps[k] for k in chosen], heat, self.quantity_box.currentData(),
                                    [regions[k] for k in chosen] if self.region_box.isChecked() else None,
                                    title=f"Time-delay map: {self.current}")
        show_figure(self.map_panel, figure if maps else None)

    def _show_surface(self) -> None:
        maps, _ = self._maps()
        index = self.surface_box.currentIndex()
        if not maps or index < 0:
            self.surface.clear_surface()
            return
        m = maps[index]
        self.surface.set_surface(m.tau1 * 1e3, m.tau2 * 1e3, m.R, m.W_ref, m.boundary * 1e3,
                                 f"R of {figures.map_label(m)}, reference W = {m.W_ref:.3f}")
        if self._picked is not None and self._picked[0] == index:
            self.surface.mark(*self._picked[1:])

    # ------------------------------------------------------------------ reading a grid point
    def _on_point_picked(self, i: int, j: int) -> None:
        """A grid point clicked on the surface (of the map in its box)."""
        if self._maps()[0] and self.surface_box.currentIndex() >= 0:
            self._set_picked((self.surface_box.currentIndex(), i, j))

    def _map_point_at(self, scene_pos) -> tuple[int, int] | None:
        """The grid point (i, j) of the heat map's map nearest to a scene position, None off its grid."""
        maps, _ = self._maps()
        index = self.heat_box.currentIndex()
        view = self.map_panel.plot_item.vb
        if not maps or index < 0 or not view.sceneBoundingRect().contains(scene_pos):
            return None
        m, point = maps[index], view.mapSceneToView(scene_pos)
        found = []
        for grid, at in ((m.tau1 * 1e3, point.x()), (m.tau2 * 1e3, point.y())):
            half = (grid[-1] - grid[0]) / max(grid.size - 1, 1) / 2 if grid.size > 1 else 0.5
            if not grid[0] - half <= at <= grid[-1] + half:
                return None
            found.append(int(np.argmin(np.abs(grid - at))))
        return found[0], found[1]

    def _on_map_clicked(self, event) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            return
        found = self._map_point_at(event.scenePos())
        if found is not None:
            self._set_picked((self.heat_box.currentIndex(), *found))

    def _on_map_hovered(self, scene_pos) -> None:
        found = self._map_point_at(scene_pos)
        maps, _ = self._maps()
        self.hover_label.setText(self._point_text(maps[self.heat_box.currentIndex()], *found)
                                 if found is not None else "")

    @staticmethod
    def _point_text(m, i: int, j: int) -> str:
        """'SH 300 km/h, τ1 = 30 ms, τ2 = 20 ms: W = 2.250 (reference 2.325), improvement 3.2 %'."""
        where = f"{figures.map_label(m)}, τ1 = {m.tau1[i] * 1e3:g} ms, τ2 = {m.tau2[j] * 1e3:g} ms"
        w = m.R[i, j]
        if not math.isfinite(w):
            return f"{where}: not run yet"
        seeds = f", mean of {m.seeds} seeds" if m.seeds > 1 else ""
        gain = (m.W_ref - w) / m.W_ref if math.isfinite(m.W_ref) else math.nan
        return (f"{where}: W = {w:.3f}{seeds} (reference {m.W_ref:.3f}), improvement "
                + (f"{gain * 100:.1f} %" if math.isfinite(gain) else "– (no reference yet)"))

    def _set_picked(self, picked: tuple[int, int, int] | None) -> None:
        self._picked = picked
        if (picked is not None and self.surface_box.currentIndex() == picked[0] and self.surface.has_data
                and SURFACE_TAB not in self._stale):
            self.surface.mark(*picked[1:])
        self._show_pick()

    def _show_pick(self) -> None:
        """The grid point read, and whether it can be opened as a run."""
        maps, _ = self._maps()
        if self._picked is None or self._picked[0] >= len(maps):
            self.pick_label.setText("Click a grid point of the map or the surface to read it.")
            self.open_run_button.setEnabled(False)
            return
        index, i, j = self._picked
        self.pick_label.setText(self._point_text(maps[index], i, j))
        state = self.states.get(self.current)
        self.open_run_button.setEnabled(state is not None and state.setup is not None)

    def open_picked_run(self) -> None:
        """Open the grid point read as a run on the run page (its strategy, speed, delays, first seed)."""
        state = self.states.get(self.current)
        maps, _ = self._maps()
        if self._picked is None or state is None or state.setup is None or self._picked[0] >= len(maps):
            return
        index, i, j = self._picked
        m, project = maps[index], self.model.project
        try:
            study = state.setup.study(project)
        except InputError as exc:
            QMessageBox.warning(self, "Cannot open the case", str(exc))
            return
        values = {"strategy": m.strategy, "speed": float(m.speed), "seed": state.setup.first_seed,
                  "tau1": float(m.tau1[i]), "tau2": float(m.tau2[j])}
        trained = project.damper.inverse.model if project.damper.inverse is not None else None
        stored = frozenset(state.stored.keys) if state.stored is not None else frozenset()
        self.openRun.emit(CaseRun(study, values, project.vehicle, project.damper.model, trained, stored,
                                  point_stored=bool(math.isfinite(m.R[i, j]))))

    def _show_ride(self, state: StudyState | None) -> None:
        stored = state.stored if state is not None else None
        if stored is None or not stored.keys or stored.definition["kind"] == "delay-map":
            show_figure(self.ride_panel, None)
            return
        kind = stored.definition["kind"]
        figure = figures.seed_figure(stored) if kind == "seed-ensemble" else figures.ride_figure(stored)
        self.ride_panel.set_title(figure.title)
        show_figure(self.ride_panel, figure)

    def _show_table(self, maps: list) -> None:
        rows = figures.summary_rows(maps)
        self.table.setRowCount(len(rows))
        for r, row in enumerate(rows):
            for c, text in enumerate(row):
                self.table.setItem(r, c, QTableWidgetItem(text))
        self.table.resizeColumnsToContents()

    # ------------------------------------------------------------------ running
    def start(self) -> None:
        """Start (or resume) the study shown, in the background."""
        setup = self.current_setup()
        path = self._project_file()
        if setup is None or self.run_runner.busy:
            return
        if not path or self.model.modified:
            QMessageBox.information(self, "Save the project first", self.file_label.text())
            return
        project = self.model.project
        try:
            study = setup.study(project)
        except InputError as exc:
            QMessageBox.warning(self, "Cannot start the study", str(exc))
            return
        state = self.states.get(setup.name)
        if state is not None and state.stored is not None:
            stored_definition = state.stored.definition
            if not setup.matches(study, stored_definition):
                QMessageBox.warning(self, "Cannot resume the study", (
                    f"Study {setup.name} was started on other inputs than the project has now (track, run or "
                    f"controller settings). Duplicate it to run it on the project as it is now."))
                return
        if self.current in self.drafts and not self._take_out_started_draft(setup, study, path):
            return
        executor = ("processes" if self.executor_box.currentData() == "local"
                    else f"dask:{self.address_edit.text().strip()}")
        trained = project.damper.inverse.model if project.damper.inverse is not None else None
        self.running, self._running_path = setup.name, path
        self.current = setup.name
        self.run_runner.submit(run_study_job, study=study, path=path, vehicle=project.vehicle,
                               damper=project.damper.model, trained_inverse=trained, executor=executor,
                               workers=self._workers(), resume=state is not None and state.done > 0,
                               report=self._relay.state.emit)
        self.statusMessage.emit(f"Study {setup.name} started: {setup.case_count()} runs")
        self._fill_list()

    def _take_out_started_draft(self, setup: StudySetup, study, path: str) -> bool:
        """Before a draft's study starts: save the project without the draft (the file holds the project
        as it is, which a start requires) and end the undo history; False, the draft kept, if that fails."""
        try:
            results_store.check_study_key(setup.name)
        except InputError as exc:
            QMessageBox.warning(self, "Cannot start the study", f"{exc}. Rename the draft first.")
            return False
        studies = self.model.section("studies")
        studies = dataclasses.replace(studies, drafts=tuple(r for r in studies.drafts if r.name != setup.name))
        ok, saved = self._save_in_background(dataclasses.replace(self.model.project, studies=studies), path)
        if not ok:
            QMessageBox.warning(self, "Cannot start the study", f"{saved}\nThe draft is kept.")
            return False
        # shown as a study from here on, so that the draft leaving the list does not change the study shown
        self.states[setup.name] = StudyState(setup.name, setup=dataclasses.replace(setup, control=study.control))
        self._starting = (setup, path)
        self.model.set_section("studies", studies, f"Start study {setup.name}")
        self.model.mark_saved(saved, path)
        self.undo_stack.clear()
        return True

    def _save_in_background(self, project, path: str) -> tuple[bool, object]:
        """(True, the saved project) or (False, why): saved off the GUI thread by the main window's file
        task (a save takes up to a second; the window keeps drawing); here, in a page without one."""
        run = getattr(self.window(), "run_file_task", None)
        if run is not None:
            return run("Saving the project…", save_project, project=project, path=path)
        try:
            return True, save_project(project, path)
        except InputError as exc:
            return False, str(exc)

    def _keep_unstarted_draft(self) -> None:
        """After a study started from a draft stopped: if it never reached the file (it failed before its
        first write), its draft goes back to the project's drafts, so that the definition is not lost."""
        starting, self._starting = self._starting, None
        if starting is None:
            return
        setup, path = starting
        try:
            if setup.name in results_store.list_studies(path):
                return
        except InputError:
            pass   # the file cannot be read: the definition is only here, keep it
        self.states.pop(setup.name, None)
        if path != self.model.path:
            QMessageBox.warning(self, "The study did not start", (
                f"Study {setup.name} did not start and its project {path} is no longer open; its definition "
                f"was: {setup.to_json()}"))
            return
        name = self._free_name(setup.name)
        self._change_drafts(self.drafts | {name: dataclasses.replace(setup, name=name)},
                            f"Keep draft {name} (its study did not start)")
        self.statusMessage.emit(f"Study {name} did not start: it is a draft again (save the project to keep it)")

    def cancel(self) -> None:
        """Stop the running study after the cases in flight (they are stored; Start resumes)."""
        self.run_runner.cancel()
        self.progress_label.setText(self.progress_label.text() + " — stopping after the cases in flight…")

    def _on_running_state(self, state: StudyState) -> None:
        if state.name != self.running:
            return
        if state.stored is not None:
            self._starting = None   # the study is in the file
            self.states[state.name] = state
        elif state.name in self.states:
            self.states[state.name] = dataclasses.replace(self.states[state.name], progress=state.progress)
        if state.name == self.current:  # the progress, and the views when the report carries the cases
            self._show_progress(self.states.get(state.name))
            if state.stored is not None:
                self._show_views(state)
                self._update_estimate()

    def _on_run_finished(self, state: StudyState, seconds: float) -> None:
        name = self.running
        self.running = ""
        self._starting = None
        self.states[name] = state
        self.statusMessage.emit(f"Study {name}: {state.done} cases stored, {state.failed} failed "
                                f"({format_duration(seconds)})")
        self._fill_list()

    def _on_run_failed(self, message: str) -> None:
        name = self.running
        self.running = ""
        QMessageBox.warning(self, "The study stopped", message)
        self._keep_unstarted_draft()
        self.reload()
        self.statusMessage.emit(f"Study {name} stopped: {message}")

    def _on_run_cancelled(self) -> None:
        name = self.running
        self.running = ""
        self.statusMessage.emit(f"Study {name} stopped; its finished cases are stored (Start resumes it)")
        self._keep_unstarted_draft()
        self.reload()

    # ------------------------------------------------------------------ exports
    def ask_surface_png(self) -> None:
        """Ask for a file and write the 3-D view there as a PNG of the size chosen."""
        path, _ = QFileDialog.getSaveFileName(self, "Export the surface", "", "PNG picture (*.png)")
        if path:
            self.export_surface(path if Path(path).suffix else path + ".png")

    def export_surface(self, path: str | Path) -> bool:
        """Write the 3-D view to ``path`` (PNG, the size in the page's boxes); False (and a message) if not."""
        if SURFACE_TAB in self._stale:  # drawn for the picture even while its tab is not in view
            self._stale.discard(SURFACE_TAB)
            self._show_surface()
        try:
            self.surface.export_png(path, self.png_width.value(), self.png_height.value())
        except (InputError, OSError) as exc:
            QMessageBox.warning(self, "Export failed", f"Export to {path} failed: {exc}")
            return False
        self.statusMessage.emit(f"Exported {path}")
        return True

    def ask_report(self) -> None:
        """Ask for a file and write the study's report there (in the background)."""
        path, _ = QFileDialog.getSaveFileName(self, "Export the study report", f"{self.current}.pdf",
                                              "PDF document (*.pdf)")
        if path:
            self.export_report(path if Path(path).suffix else path + ".pdf")

    def export_report(self, path: str | Path) -> None:
        """Write the report of the study shown to ``path`` in the background."""
        state = self.states.get(self.current)
        if state is None or state.stored is None:
            return
        self.report_runner.submit(_report_job, path=str(path), state=state)


def _report_job(path: str, state: StudyState) -> str:
    write_report(path, state.stored, state.maps)
    return path


def show_figure(panel: PlotPanel, figure: Figure | None) -> None:
    """Draw a one-panel figure description on ``panel`` (None: its placeholder); on the same axes, the
    items already drawn are given the new data (PlotPanel.set_items: a running study's map redrawn)."""
    if figure is None:
        panel.clear()
        return
    axes = (figure.x.name, figure.x.unit), (figure.panels[0].y.name, figure.panels[0].y.unit)
    if panel.has_axes(*axes):
        panel.set_items(list(figure.panels[0].items))
        _set_limits(panel, figure)
        return
    panel.set_axes(*axes)
    for item in figure.panels[0].items:
        if isinstance(item, HeatMap):
            panel.add_heat_map(item.name, item.x, item.y, item.values, item.label, item.colormap)
        elif isinstance(item, Polygon):
            panel.add_polygon(item.name, item.x, item.y, item.edge, item.fill, item.alpha, holes=item.holes)
        elif isinstance(item, Band):
            panel.add_band(item.name, item.x, item.lower, item.upper, item.color, item.alpha)
        elif isinstance(item, Bars):
            panel.add_bars(item.name, item.x, item.height, item.width)
        elif isinstance(item, Line):
            panel.add_line(item.name, item.x, item.y, item.color, item.width, item.dashed, item.marker,
                           item.marker_size, item.connect, item.legend)
    _set_limits(panel, figure)


def _set_limits(panel: PlotPanel, figure: Figure) -> None:
    if figure.x.limits is not None and figure.panels[0].y.limits is not None:
        panel.plot_item.setRange(xRange=figure.x.limits, yRange=figure.panels[0].y.limits, padding=0.02)
