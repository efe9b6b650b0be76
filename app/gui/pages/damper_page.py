"""The MR-damper page: rig records, the Bouc–Wen fit, the damper's range, the inverse model.

Sign conventions of core.damper: x is the extension of the damper, F > 0
resists extension, the control is the coil current [A] (or voltage [V]).
The user loads test-rig CSVs (column mapping in RigRecordDialog), fits the
Bouc–Wen model (eqs. (16)–(17)) with progress and Cancel, compares measured
and model force (Figs. 11–12) with the NRMSE of the fit and held-out parts,
edits the model's laws in current, sees sine loops at several controls, trains
the inverse model of eq. (19) (Fig. 14) and sees the closed-loop force
tracking of Fig. 16 (Fig. 18). Everything the project keeps goes through
``set_section("damper", ...)``: records, model, fit, inverse. A change of the
model drops the inverse (it was trained for the old one); undo brings it back.
A finished fit changes nothing by itself: the tab "New fit?" shows it beside
the model in use (NRMSE of both on the same samples, residuals of both, as the
fit's worker computed them) until the user accepts it (one undoable edit) or
keeps the model in use (no edit). A change of the records or of the model in
use meanwhile drops the waiting fit: its comparison no longer holds.
"""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
from PySide6.QtWidgets import (
    QComboBox, QFileDialog, QFormLayout, QGroupBox, QHBoxLayout, QLabel, QLineEdit, QListWidget, QMessageBox,
    QProgressBar, QPushButton, QScrollArea, QSplitter, QTabWidget, QVBoxLayout, QWidget,
)

from app.gui.pages.base import Page
from app.gui.pages.damper_compare import FitComparisonView
from app.gui.pages.damper_dialog import RigRecordDialog
from app.gui.pages.damper_laws import LawTable
from app.gui.pages.damper_views import (
    FitCandidate, FitSettings, InverseSettings, LoopSettings, describe_record, fit_curves, inverse_curves, loops,
    parse_numbers, run_fit, run_training, tracking,
)
from app.gui.widgets.param_form import ParamForm
from app.gui.widgets.plot_panel import PlotPanel
from core.damper.bouc_wen import BoucWenDamper
from core.damper.identify import LAW_FORMS
from core.damper.inverse import TrainResult
from core.damper.rig import read_rig_record
from core.errors import InputError
from core.tables import preview_lines, read_table

PREVIEW_LINES = 15
DEFAULT_CONTROLS = "0, 0.5, 1, 1.5, 2, 2.5"
_ERROR_STYLE = "color: #c00000;"
MAX_LOOP_POINTS = 50000
"""Force–displacement and force–velocity plots of longer records show every k-th sample."""


def _read_csv(path: str):
    """The path, table and first lines of a CSV (run in the background)."""
    return path, read_table(path), preview_lines(path, PREVIEW_LINES)


def _progress_bar() -> QProgressBar:
    bar = QProgressBar(minimum=0, maximum=1000)
    bar.setTextVisible(False)
    bar.hide()
    return bar


class DamperPage(Page):
    """Editor of the ``damper`` section: records, model, fit and inverse."""

    sections = ("damper",)

    def __init__(self, model, parent: QWidget | None = None):
        super().__init__(model, parent)
        self.fit_settings, self.loop_settings, self.inverse_settings = FitSettings(), LoopSettings(), InverseSettings()
        self.loops: list = []
        self.fit_view = None
        self.inverse_view = None
        self.tracking_view = None
        self.pending_fit: FitCandidate | None = None
        self._fit_cancel = threading.Event()
        self._train_cancel = threading.Event()
        self._training_for: BoucWenDamper | None = None
        self.reader = self.make_runner("Reading CSV…")
        self.reader.finished.connect(lambda loaded, _s: self.choose_record(*loaded))
        self.reader.failed.connect(lambda msg: QMessageBox.warning(self, "Cannot read the file", msg))
        self.loader = self.make_runner("Reading test-rig record…")
        self.loader.finished.connect(lambda record, _s: self._add_record(record))
        self.loader.failed.connect(lambda msg: QMessageBox.warning(self, "Cannot read the record", msg))
        self.fit_runner = self.make_runner("Fitting the damper model…")
        self.fit_runner.finished.connect(self._fit_done)
        self.fit_runner.failed.connect(self._fit_failed)
        self.train_runner = self.make_runner("Training the inverse model…")
        self.train_runner.finished.connect(self._training_done)
        self.train_runner.failed.connect(self._training_failed)
        splitter = QSplitter()
        splitter.addWidget(self._build_controls())
        splitter.addWidget(self._build_plots())
        splitter.setStretchFactor(1, 1)
        splitter.setSizes([600, 800])
        QVBoxLayout(self).addWidget(splitter)
        self.refresh()

    # ------------------------------------------------------------------ building
    def _build_controls(self) -> QWidget:
        column = QWidget()
        layout = QVBoxLayout(column)
        for box in (self._build_records(), self._build_fit(), self._build_model(), self._build_loops(),
                    self._build_inverse()):
            layout.addWidget(box)
        layout.addStretch(1)
        scroll = QScrollArea(widgetResizable=True)
        scroll.setWidget(column)
        scroll.setMinimumWidth(560)
        return scroll

    def _build_records(self) -> QGroupBox:
        self.records_list = QListWidget()
        self.records_list.setMaximumHeight(70)
        self.records_list.currentRowChanged.connect(lambda _row: self._show_fit())
        self.records_list.currentRowChanged.connect(lambda row: self.comparison.set_shown(row))
        self.remove_button = QPushButton("Remove", clicked=self.remove_record)
        buttons = QHBoxLayout()
        buttons.addWidget(QPushButton("Load test-rig CSV…", clicked=self.ask_csv))
        buttons.addWidget(self.remove_button)
        buttons.addStretch(1)
        box = QGroupBox("Test-rig records")
        layout = QVBoxLayout(box)
        layout.addLayout(buttons)
        layout.addWidget(self.records_list)
        return box

    def _build_fit(self) -> QGroupBox:
        self.fit_form = ParamForm(self.fit_settings)
        self.fit_form.edited.connect(self._fit_settings_edited)
        self.fit_form.refused.connect(self.statusMessage)
        self.law_form_box = QComboBox()
        self.law_form_box.addItems(LAW_FORMS)
        self.fit_button = QPushButton("Fit", clicked=self.fit)
        self.fit_cancel_button = QPushButton("Cancel", clicked=self.cancel_fit)
        self.fit_cancel_button.hide()
        self.fit_progress = _progress_bar()
        self.fit_runner.progress.connect(lambda f: self.fit_progress.setValue(int(1000 * f)))
        self.fit_runner.busyChanged.connect(self._fit_busy)
        self.fit_label = QLabel(wordWrap=True)
        buttons = QHBoxLayout()
        buttons.addWidget(self.fit_button)
        buttons.addWidget(self.fit_progress, 1)
        buttons.addWidget(self.fit_cancel_button)
        box = QGroupBox("Identification (Bouc–Wen, eqs. (16)–(17))")
        layout = QVBoxLayout(box)
        form = QFormLayout()
        form.addRow("Laws in the control", self.law_form_box)
        layout.addWidget(self.fit_form)
        layout.addLayout(form)
        layout.addLayout(buttons)
        layout.addWidget(self.fit_label)
        return box

    def _build_model(self) -> QGroupBox:
        section = self.model.section("damper")
        self.model_label = QLabel(wordWrap=True)
        self.damper_form = ParamForm(section.model)
        self.damper_form.edited.connect(lambda new: self.set_model(new, "Edit damper model"))
        self.damper_form.refused.connect(self.statusMessage)
        self.law_table = LawTable(section.model)
        self.law_table.edited.connect(lambda new: self.set_model(new, "Edit damper law"))
        self.law_table.refused.connect(self.statusMessage)
        paper = QPushButton("Use the paper's damper (eq. 18)",
                            clicked=lambda: self.set_model(BoucWenDamper.paper(), "Paper damper"))
        box = QGroupBox("Model in use")
        layout = QVBoxLayout(box)
        layout.addWidget(self.model_label)
        layout.addWidget(self.law_table)
        layout.addWidget(self.damper_form)
        layout.addWidget(paper)
        return box

    def _build_loops(self) -> QGroupBox:
        self.loop_form = ParamForm(self.loop_settings)
        self.loop_form.edited.connect(self._loop_settings_edited)
        self.loop_form.refused.connect(self.statusMessage)
        self.controls_edit = QLineEdit(DEFAULT_CONTROLS)
        self.controls_edit.editingFinished.connect(self._show_loops)
        self.loops_label = QLabel(wordWrap=True)
        box = QGroupBox("Range: sine loops at several controls")
        layout = QVBoxLayout(box)
        layout.addWidget(self.loop_form)
        form = QFormLayout()
        form.addRow("Controls (A or V)", self.controls_edit)
        layout.addLayout(form)
        layout.addWidget(self.loops_label)
        return box

    def _build_inverse(self) -> QGroupBox:
        self.inverse_form = ParamForm(self.inverse_settings)
        self.inverse_form.edited.connect(self._inverse_settings_edited)
        self.inverse_form.refused.connect(self.statusMessage)
        self.train_button = QPushButton("Train inverse model", clicked=self.train_inverse)
        self.train_cancel_button = QPushButton("Cancel", clicked=self.cancel_training)
        self.train_cancel_button.hide()
        self.train_progress = _progress_bar()
        self.train_runner.progress.connect(lambda f: self.train_progress.setValue(int(1000 * f)))
        self.train_runner.busyChanged.connect(self._training_busy)
        self.inverse_label = QLabel(wordWrap=True)
        self.tracking_label = QLabel(wordWrap=True)
        buttons = QHBoxLayout()
        buttons.addWidget(self.train_button)
        buttons.addWidget(self.train_progress, 1)
        buttons.addWidget(self.train_cancel_button)
        box = QGroupBox("Inverse model (ANN, eq. (19)) and force tracking")
        layout = QVBoxLayout(box)
        layout.addWidget(self.inverse_form)
        layout.addLayout(buttons)
        layout.addWidget(self.inverse_label)
        layout.addWidget(self.tracking_label)
        return box

    def _build_plots(self) -> QWidget:
        self.comparison = FitComparisonView()
        self.comparison.acceptRequested.connect(self.accept_fit)
        self.comparison.keepRequested.connect(self.keep_model)
        self.time_panel = PlotPanel("Force over time: measured vs model (Fig. 11)")
        self.time_panel.set_axes(("Time t", "s"), ("Force F", "kN"))
        self.fx_panel = PlotPanel("Force–displacement (Fig. 12)")
        self.fx_panel.set_axes(("Displacement x", "mm"), ("Force F", "kN"))
        self.fv_panel = PlotPanel("Force–velocity (Fig. 12)")
        self.fv_panel.set_axes(("Velocity ẋ", "mm/s"), ("Force F", "kN"))
        self.loop_fx_panel = PlotPanel("Loops: force–displacement")
        self.loop_fx_panel.set_axes(("Displacement x", "mm"), ("Force F", "kN"))
        self.loop_fv_panel = PlotPanel("Loops: force–velocity")
        self.loop_fv_panel.set_axes(("Velocity ẋ", "mm/s"), ("Force F", "kN"))
        self.inverse_panel = PlotPanel("Inverse model vs data (Fig. 14)")
        self.inverse_panel.set_axes(("Time t", "s"), ("Control", "A"))
        self.tracking_panel = PlotPanel("Desired vs actual force (Fig. 18)")
        self.tracking_panel.set_axes(("Time t", "s"), ("Force F", "kN"))
        for panel in (self.fx_panel, self.fv_panel, self.loop_fx_panel, self.loop_fv_panel):
            # x goes back and forth on these: pyqtgraph's clip-to-view and peak downsampling assume a
            # sorted x (and with them Qt's painting of two such plots stalled); the page thins instead
            panel.plot_item.setClipToView(False)
            panel.plot_item.setDownsampling(auto=False)
        for panel in (self.time_panel, self.fx_panel, self.fv_panel):
            panel.set_placeholder("No test-rig record yet: load one (Load test-rig CSV…) to fit the model to it.")
        self.inverse_panel.set_placeholder("No inverse model yet: press Train inverse model.")
        self.tracking_panel.set_placeholder("Force tracking needs an inverse model: press Train inverse model.")
        self.report_exports(*self.plot_panels)
        self.tabs = QTabWidget()
        for title, panels in (("Fit", (self.time_panel, self.fx_panel, self.fv_panel)),
                              ("Range", (self.loop_fx_panel, self.loop_fv_panel)),
                              ("Inverse model", (self.inverse_panel, self.tracking_panel))):
            tab = QWidget()
            layout = QVBoxLayout(tab)
            for panel in panels:
                layout.addWidget(panel)
            self.tabs.addTab(tab, title)
        self.tabs.addTab(self.comparison, "New fit?")
        return self.tabs

    @property
    def plot_panels(self) -> tuple[PlotPanel, ...]:
        """Every plot of the page."""
        return (self.time_panel, self.fx_panel, self.fv_panel, self.loop_fx_panel, self.loop_fv_panel,
                self.inverse_panel, self.tracking_panel, self.comparison.residual_panel)

    # ------------------------------------------------------------------ model -> view
    def refresh(self) -> None:
        section = self.model.section("damper")
        row = self.records_list.currentRow()
        self.records_list.blockSignals(True)
        self.records_list.clear()
        for record in section.records:
            self.records_list.addItem(describe_record(record))
            self.records_list.item(self.records_list.count() - 1).setToolTip(describe_record(record))
        self.records_list.setCurrentRow(min(max(row, 0), len(section.records) - 1))
        self.records_list.blockSignals(False)
        self.remove_button.setEnabled(bool(section.records))
        self.fit_button.setEnabled(bool(section.records) and not self.fit_runner.busy)
        self.law_table.set_value(section.model)
        self.damper_form.set_value(section.model)
        self.model_label.setText(self._model_origin(section))
        if self.pending_fit is not None and not self.pending_fit.still_applies(section.model, section.records):
            self._drop_pending("The waiting fit was dropped: the records or the model in use changed after it "
                               "was compared. Fit again to compare.")
        self._show_fit()
        self._show_loops()
        self._show_inverse()

    def _model_origin(self, section) -> str:
        d = section.model
        if d == BoucWenDamper.paper():
            origin = "The paper's damper, eq. (18)"
        elif section.fit is not None and d == section.fit.damper:
            origin = "Fitted to the test-rig records"
        else:
            origin = "Edited"
        return (f"{origin}: laws in {d.control_kind} [{d.control_unit()}], model units {d.length_unit} and N, "
                f"control {d.control_min:g}–{d.control_max:g} {d.control_unit()}.")

    def _show_fit(self) -> None:
        section = self.model.section("damper")
        for panel in (self.time_panel, self.fx_panel, self.fv_panel):
            panel.clear()
        self.fit_view = None
        self.fit_label.setStyleSheet("")
        if not section.records:
            self.fit_label.setText("Load a test-rig record to fit the model.")
            return
        fit = section.fit
        fraction = fit.validate_fraction if fit is not None else self.fit_settings.validate_fraction
        shown = max(0, self.records_list.currentRow())
        view = fit_curves(section.model, section.records, shown, fraction)
        self.fit_view = view
        self.time_panel.add_line("measured", view.t, view.measured_kN, color="#404040", width=1.0)
        self.time_panel.add_line("model", view.t, view.model_kN, color="#d62728", width=1.0)
        if 0 < view.split < view.t.size:
            lo, hi = float(np.min(view.measured_kN)), float(np.max(view.measured_kN))
            self.time_panel.add_line("validation from here", [view.t[view.split]] * 2, [lo, hi],
                                     color="#1f77b4", dashed=True)
        thin = slice(None, None, -(-view.t.size // MAX_LOOP_POINTS))
        for panel, x in ((self.fx_panel, view.x_mm), (self.fv_panel, view.v_mm_s)):
            panel.add_line("measured", x[thin], view.measured_kN[thin], color="#404040", width=1.0)
            panel.add_line("model", x[thin], view.model_kN[thin], color="#d62728", width=1.0)
        self.fit_label.setText(self._fit_text(section, view))
        if self.pending_fit is not None:
            self.fit_label.setText(self.fit_label.text() + "\nA new fit waits for your choice in the tab "
                                   "'New fit?': accept it or keep the model in use.")

    @staticmethod
    def _fit_text(section, view) -> str:
        fit = section.fit
        lines = []
        if fit is not None:
            lines.append(f"Fit: NRMSE {fit.nrmse_fit:.4f} on the fit part, {fit.nrmse_validation:.4f} on the "
                         f"held-out last {fit.validate_fraction:.0%} ({fit.n_starts} start(s), "
                         f"{fit.n_evaluations} simulations, {fit.elapsed_s:.1f} s).")
            lines.append(f"Baseline (viscous + Coulomb friction, same samples): NRMSE {fit.nrmse_baseline_fit:.4f} "
                         f"on the fit part, {fit.nrmse_baseline_validation:.4f} held out.")
            if fit.left_out:
                lines.append(f"Left out: {fit.left_out}.")
        if fit is None or section.model != fit.damper:
            lines.append(f"Model in use: NRMSE {view.nrmse_fit:.4f} (fit part), {view.nrmse_validation:.4f} "
                         f"(held-out part).")
        return "\n".join(lines)

    def _show_loops(self) -> None:
        damper = self.model.section("damper").model
        for panel in (self.loop_fx_panel, self.loop_fv_panel):
            panel.clear()
        self.loops = []
        try:
            controls = parse_numbers(self.controls_edit.text(), "controls")
            self.loops = loops(damper, controls, self.loop_settings)
        except InputError as exc:
            self.loops_label.setStyleSheet(_ERROR_STYLE)
            self.loops_label.setText(str(exc))
            return
        unit = damper.control_unit()
        for loop in self.loops:
            name = f"{loop.control:g} {unit}"
            self.loop_fx_panel.add_line(name, loop.x_mm, loop.force_kN)
            self.loop_fv_panel.add_line(name, loop.v_mm_s, loop.force_kN)
        self.loops_label.setStyleSheet("")
        self.loops_label.setText("Peak force: " + ", ".join(f"{l.peak_kN:.3g} kN at {l.control:g} {unit}"
                                                             for l in self.loops)
                                 + f" (controls outside {damper.control_min:g}–{damper.control_max:g} {unit} "
                                   f"are clipped).")

    def _show_inverse(self) -> None:
        section = self.model.section("damper")
        for panel in (self.inverse_panel, self.tracking_panel):
            panel.clear()
        self.inverse_view = self.tracking_view = None
        for label in (self.inverse_label, self.tracking_label):
            label.setStyleSheet("")
        inverse = section.inverse
        if inverse is None:
            self.inverse_label.setText("No inverse model: train one for the model in use.")
            self.tracking_label.setText("")
            return
        unit = section.model.control_unit()
        self.inverse_label.setText(
            f"Inverse model (trained on {inverse.data}): rms error {inverse.rms_train:.3g} {unit} ({inverse.relative_train:.1%} of the "
            f"range) on the training data, {inverse.rms_validation:.3g} {unit} "
            f"({inverse.relative_validation:.1%}) on the validation data; {inverse.iterations} iterations, "
            f"{inverse.elapsed_s:.1f} s.")
        try:
            self.inverse_view = inverse_curves(section.model, inverse, self.inverse_settings.duration,
                                               section.records)
            self.tracking_view = tracking(section.model, inverse, self.inverse_settings)
        except InputError as exc:
            self.tracking_label.setStyleSheet(_ERROR_STYLE)
            self.tracking_label.setText(str(exc))
            return
        self.inverse_panel.set_axes(("Time t", "s"), ("Control", unit))
        self.inverse_panel.add_line("data", self.inverse_view.t, self.inverse_view.data, color="#404040", width=1.0)
        self.inverse_panel.add_line("inverse model", self.inverse_view.t, self.inverse_view.model,
                                    color="#d62728", width=1.0)
        tr = self.tracking_view
        self.tracking_panel.add_line("sky-hook demand (before the clip)", tr.t, tr.F_requested * 1e-3,
                                     color="#b0b0b0", width=1.0)
        self.tracking_panel.add_line("desired", tr.t, tr.F_desired * 1e-3, color="#404040", width=1.0)
        self.tracking_panel.add_line("actual", tr.t, tr.F_actual * 1e-3, color="#d62728", width=1.0)
        self.tracking_label.setText(
            f"Force tracking (Fig. 18; sky-hook demand clipped to the damper's reach at its state, "
            f"{tr.share_clipped:.1%} of the samples clipped): NRMSE {tr.nrmse_all:.3f} over all samples, "
            f"{tr.nrmse:.3f} where the desired force is within reach, {tr.nrmse_band:.3f} inside the passive "
            f"envelope; desired force out of reach {tr.share_out_of_reach:.1%}, outside the envelope "
            f"{tr.share_outside_band:.1%} of the time; against the unclipped demand {tr.nrmse_requested:.3f}. "
            f"NRMSE = rms(actual − desired)/rms(desired).")

    def _inverse_settings_edited(self, settings: InverseSettings) -> None:
        """Keep the new settings; c_sky and k_e change the tracking view at once."""
        self.inverse_settings = settings
        if self.model.section("damper").inverse is not None:
            self._show_inverse()

    # ------------------------------------------------------------------ records
    def ask_csv(self) -> None:
        """Ask for a test-rig CSV and read it in the background."""
        path, _ = QFileDialog.getOpenFileName(self, "Test-rig record", "",
                                              "CSV tables (*.csv *.txt *.dat);;All files (*)")
        if path:
            self.read_csv(path)

    def read_csv(self, path: str) -> None:
        """Read the CSV ``path`` in the background; then the column-mapping dialog opens."""
        self.reader.submit(_read_csv, path=path)

    def choose_record(self, path: str, table, preview: list[str]) -> bool:
        """Let the user map the columns; the record is then read in the background."""
        dialog = RigRecordDialog(table, preview, self)
        if dialog.exec() != RigRecordDialog.DialogCode.Accepted or dialog.arguments is None:
            return False
        self.loader.submit(read_rig_record, path=path, **dialog.arguments)
        return True

    def _add_record(self, record) -> None:
        section = self.model.section("damper")
        self.model.set_section("damper", dataclasses.replace(section, records=section.records + (record,)),
                               f"Load rig record {record.source}")
        self.records_list.setCurrentRow(len(section.records))
        self.statusMessage.emit(f"Loaded {describe_record(record)}")

    def remove_record(self) -> None:
        """Remove the selected record from the project."""
        section = self.model.section("damper")
        row = self.records_list.currentRow()
        if 0 <= row < len(section.records):
            records = section.records[:row] + section.records[row + 1:]
            self.model.set_section("damper", dataclasses.replace(section, records=records),
                                   f"Remove rig record {section.records[row].source}")

    # ------------------------------------------------------------------ model
    def set_model(self, damper: BoucWenDamper, text: str) -> None:
        """Use ``damper``; the inverse trained for the previous model is dropped (undo restores it)."""
        section = self.model.section("damper")
        if damper != section.model:
            self.model.set_section("damper", dataclasses.replace(section, model=damper, inverse=None), text)

    def _fit_settings_edited(self, settings: FitSettings) -> None:
        self.fit_settings = settings
        if self.model.section("damper").fit is None:
            self._show_fit()

    def _loop_settings_edited(self, settings: LoopSettings) -> None:
        self.loop_settings = settings
        self._show_loops()

    # ------------------------------------------------------------------ fit
    def fit(self) -> None:
        """Fit the model to every record in the background (progress, Cancel)."""
        records = self.model.section("damper").records
        if not records:
            return
        self._fit_cancel = threading.Event()
        self.fit_progress.setValue(0)
        self.fit_runner.submit(run_fit, records=records, settings=self.fit_settings,
                               law_form=self.law_form_box.currentText(), current=self.model.section("damper").model,
                               cancel=self._fit_cancel)

    def cancel_fit(self) -> None:
        """Stop the running fit; the project keeps its model."""
        self._fit_cancel.set()
        self.fit_runner.cancel()
        self.statusMessage.emit("Fit cancelled")

    def _fit_busy(self, busy: bool) -> None:
        self.fit_button.setEnabled(not busy and bool(self.model.section("damper").records))
        self.fit_progress.setVisible(busy)
        self.fit_cancel_button.setVisible(busy)

    def _still_applies(self, candidate: FitCandidate) -> bool:
        """Whether a fit was made of the records and the model the project holds now."""
        section = self.model.section("damper")
        return candidate.still_applies(section.model, section.records)

    def _fit_done(self, candidate: FitCandidate | None, _seconds: float) -> None:
        """Show the finished fit beside the model in use; the project is left as it is."""
        if candidate is None:
            return
        if not self._still_applies(candidate):
            self._fit_failed("the records or the model in use changed while fitting; fit again")
            return
        self.pending_fit = candidate
        self.comparison.show_candidate(candidate, max(0, self.records_list.currentRow()))
        self.tabs.setCurrentWidget(self.comparison)
        self._show_fit()
        c = candidate.comparison
        part = 0 if c.judged_on == "fit" else 1
        self.statusMessage.emit(f"Fitted in {candidate.result.elapsed_s:.1f} s: NRMSE {c.nrmse_candidate[part]:.4f} "
                                f"on the {c.judged_on} part against {c.nrmse_current[part]:.4f} of the model in use; "
                                f"accept or keep it (tab 'New fit?')")
        self.resultsShown.emit()

    def accept_fit(self) -> None:
        """Make the waiting fit the model in use: one edit, undone by Undo (the inverse is dropped with it)."""
        candidate = self.pending_fit
        if candidate is None:
            return
        if not self._still_applies(candidate):
            self._drop_pending("The waiting fit no longer applies: the records or the model in use changed.")
            return
        section = self.model.section("damper")
        self.pending_fit = None
        self.comparison.show_candidate(None, note="The new fit was accepted: it is the model in use (Undo "
                                                  "restores the previous one).")
        result = candidate.result
        self.model.set_section("damper", dataclasses.replace(section, model=result.damper, fit=result, inverse=None),
                               "Accept fitted damper model")
        self.statusMessage.emit(f"Accepted the new fit: NRMSE {result.nrmse_fit:.4f} (fit), "
                                f"{result.nrmse_validation:.4f} (held out)")

    def keep_model(self) -> None:
        """Drop the waiting fit; the project is not changed."""
        if self.pending_fit is None:
            return
        self._drop_pending("The new fit was dropped: the model in use was kept, nothing changed.")
        self._show_fit()
        self.statusMessage.emit("Kept the model in use")

    def _drop_pending(self, note: str) -> None:
        self.pending_fit = None
        self.comparison.show_candidate(None, note=note)

    def _fit_failed(self, message: str) -> None:
        self.fit_label.setStyleSheet(_ERROR_STYLE)
        self.fit_label.setText(f"Cannot fit: {message}")
        self.statusMessage.emit(message)

    # ------------------------------------------------------------------ inverse
    def train_inverse(self) -> None:
        """Train the inverse model of the model in use in the background (progress, Cancel)."""
        self._train_cancel = threading.Event()
        self._training_for = self.model.section("damper").model
        self.train_progress.setValue(0)
        self.train_runner.submit(run_training, damper=self._training_for, settings=self.inverse_settings,
                                 records=self.model.section("damper").records, cancel=self._train_cancel)

    def cancel_training(self) -> None:
        """Stop the running training; the project keeps its inverse model."""
        self._train_cancel.set()
        self.train_runner.cancel()
        self.statusMessage.emit("Training cancelled")

    def _training_busy(self, busy: bool) -> None:
        self.train_button.setEnabled(not busy)
        self.train_progress.setVisible(busy)
        self.train_cancel_button.setVisible(busy)

    def _training_done(self, result: TrainResult | None, _seconds: float) -> None:
        section = self.model.section("damper")
        if result is None:
            return
        if section.model != self._training_for:
            self._training_failed("the model changed while training; train again")
            return
        self.model.set_section("damper", dataclasses.replace(section, inverse=result), "Train inverse model")
        self.statusMessage.emit(f"Inverse model trained: validation rms {result.rms_validation:.3g} in "
                                f"{result.elapsed_s:.1f} s")
        self.resultsShown.emit()

    def _training_failed(self, message: str) -> None:
        self.inverse_label.setStyleSheet(_ERROR_STYLE)
        self.inverse_label.setText(f"Cannot train: {message}")
        self.statusMessage.emit(message)
