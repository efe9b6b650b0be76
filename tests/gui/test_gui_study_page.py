"""Studies ▸ Sweeps: drafts with undo, saved with the project and back when it is opened; a tiny real
delay map started (its draft leaves the drafts), stopped as when the app closes, resumed from the file in
a new window; a stored study deleted after its confirmation; the views filling in as cases arrive; the 3-D surface drawn (under
Xvfb with Mesa); exports (map PNG/SVG/PDF/CSV, surface PNG, report PDF) opened back; saving during and
after a study keeps its cases.

The tiny study: SH at 300 km/h, τ1 and τ2 in {0, 20 ms}, one seed, 20 s on rigid rails: 4 cases and the
passive reference (about 1 s each on this machine).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from PySide6.QtCore import QCoreApplication, QPointF, Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QGraphicsPathItem, QMessageBox

from app.gui.main_window import MainWindow
from app.gui.pages.study_jobs import StudyState
from app.gui.pages.study_figures import region_outlines
from app.gui.pages.study_setup import StudySetup
from app.gui.project_model import ProjectModel
from app.gui.widgets.figure import HeatMap
from core.project import load_project, save_project
from core.project.example import build_example_project
from core.studies import sweep
from core.studies.delay_map import delay_maps
from tests.gui.test_study_views import holed_delay_map, synthetic_delay_map

TINY = dict(strategies=("sh",), tau1_stop=0.02, tau1_step=0.02, tau2_stop=0.02, tau2_step=0.02)


@pytest.fixture
def saved(tmp_path):
    """The example project saved to a file of the test's own."""
    path = tmp_path / "project.h5"
    save_project(build_example_project(), path)
    return path


def open_page(qtbot, path):
    window = MainWindow(ProjectModel(load_project(path), path))
    qtbot.addWidget(window)
    window.show()
    window.show_page("Sweeps")
    page = window.page("Sweeps")
    qtbot.waitUntil(lambda: not page.loader.busy, timeout=20000)
    return window, page


def tiny_draft(page):
    """A draft of the tiny study, saved with the project (a study starts only on a saved project)."""
    page.new_draft()
    page._replace_setup(dataclasses.replace(page.current_setup(), **TINY), "tiny grid")
    page.workers_box.setValue(1)  # one case in flight: a stop leaves cases to resume
    assert page.window().save_to(page.model.path)
    return page.current


def test_drafts_edit_with_undo_and_count_their_cases(qtbot, saved):
    window, page = open_page(qtbot, saved)
    assert page.study_list.count() == 0
    page.new_draft()
    name = page.current
    assert "883 runs" in page.estimate_label.text()   # 2 strategies × 21 × 21 + the passive reference
    page.form.editor("tau1_stop").setValue(100.0)      # ms, as typed
    page.form.editor("tau1_stop").editingFinished.emit()
    assert page.current_setup().tau1_stop == pytest.approx(0.1)
    assert "463 runs" in page.estimate_label.text()   # 2 × 11 × 21 + 1
    page.undo_stack.undo()
    assert page.current_setup().tau1_stop == pytest.approx(0.2)
    page.duplicate()
    assert len(page.drafts) == 2
    page.delete_draft()
    page.undo_stack.undo()
    assert len(page.drafts) == 2 and name in page.drafts
    window.model.undo_stack.setClean()


def test_a_study_needs_the_project_saved_first(qtbot, saved, messages):
    window, page = open_page(qtbot, saved)
    tiny_draft(page)
    window.model.set_section("control", dataclasses.replace(window.model.section("control"), c_max=9e4), "edit")
    assert "Save the project" in page.file_label.text()
    page.start()
    assert not page.run_runner.busy and messages.kinds() == ["information"]
    window.model.undo_stack.setClean()


def test_a_study_stopped_by_closing_resumes_in_a_new_window_and_saving_keeps_its_cases(qtbot, saved):
    window, page = open_page(qtbot, saved)
    name = tiny_draft(page)
    page.start()
    # started, the draft is a study of the file: out of the drafts, the project saved without it
    assert name not in page.drafts and load_project(saved).studies.drafts == ()
    assert not window.model.modified and not page.undo_stack.canUndo()
    qtbot.waitUntil(lambda: page.states[name].progress is not None, timeout=120000)
    QCoreApplication.instance().aboutToQuit.emit()          # what closing the application does
    qtbot.waitUntil(lambda: not page.run_runner.busy, timeout=60000)
    stopped = len(sweep.load_study(saved, name).keys)
    assert 0 < stopped < 5
    window.close()

    window, page = open_page(qtbot, saved)
    page.current = name
    page._fill_list()
    assert page.start_button.text() == "Resume" and f"{stopped}/5 cases" in page.study_list.item(0).text()
    page.start()
    qtbot.waitUntil(lambda: not page.run_runner.busy, timeout=120000)
    project = load_project(saved)
    stored = sweep.load_study(saved, name)
    expected = sweep.case_inputs(page.current_setup().study(project), project.vehicle, project.damper.model)
    assert sorted(stored.keys) == sorted(c.key for c in expected)   # every case once: the engine's expansion
    assert all(s == "ok" for s in stored.status)
    (m,) = page.states[name].maps
    assert np.all(np.isfinite(m.R)) and page.table.rowCount() == 1

    # an edit saved after the study keeps every case (the save carries the results area over)
    window.model.set_section("control", dataclasses.replace(window.model.section("control"), c_max=9e4), "edit")
    assert window.save_to(saved)
    assert sweep.load_study(saved, name).keys == stored.keys
    assert load_project(saved).control.c_max == 9e4


def test_the_views_fill_in_as_cases_arrive_and_the_surface_is_drawn(qtbot, saved):
    window, page = open_page(qtbot, saved)
    full = synthetic_delay_map()
    name = full.definition["name"]
    page.running = page.current = name
    blanks = []
    for cases in (30, 80, len(full.keys)):
        stored = synthetic_delay_map(cases)
        maps = delay_maps(stored)
        page._relay.state.emit(StudyState(name, stored, maps,
                                          [region_outlines(m.tau1, m.tau2, m.R - m.W_ref) for m in maps],
                                          progress=sweep.Progress(cases, 0, len(full.keys), 0, 1.0)))
        qtbot.waitUntil(lambda: page.table.rowCount() == 1)
        heat = next(i for i in page.map_panel.items() if isinstance(i, HeatMap))
        blanks.append(int(np.isnan(heat.values).sum()))
    assert blanks == [121 - 29, 121 - 79, 0]       # the cells not stored yet are blank
    assert f"{len(full.keys)} of {len(full.keys)} cases" in page.progress_label.text()
    assert not page.surface.has_data                   # a view not in view waits: only the map was drawn
    page.tabs.setCurrentIndex(1)
    assert page.surface.has_data
    qtbot.wait(200)
    image = page.surface.render_image(400, 300).convertToFormat(QImage.Format.Format_RGB32)
    pixels = np.frombuffer(image.constBits(), dtype=np.uint8).reshape(300, 400, 4)[:, :, :3]
    drawn = np.any(pixels < 235, axis=2)
    assert drawn.mean() > 0.05                                        # not a blank (white) picture
    assert len(np.unique(pixels[drawn].reshape(-1, 3), axis=0)) > 50  # shaded by W, not one flat colour
    i, j = 3, 2
    x, y = page.surface.screen_points()[i, j]
    assert page.surface.pick(x, y) == (i, j)
    page.surface.pointPicked.emit(i, j)
    assert "τ1 = 30 ms, τ2 = 20 ms: W = 2.250 (reference 2.325), improvement 3.2 %" in page.pick_label.text()
    page.running = ""


def test_exports_open_back(qtbot, saved, tmp_path):
    pdfium = pytest.importorskip("pypdfium2")
    window, page = open_page(qtbot, saved)
    stored = synthetic_delay_map(seeds=2)
    maps = delay_maps(stored)
    name = stored.definition["name"]
    page.states[name] = StudyState(name, stored, maps, [region_outlines(m.tau1, m.tau2, m.R - m.W_ref) for m in maps])
    page.current = name
    page._fill_list()
    for suffix in ("png", "svg", "pdf", "csv"):
        assert page.map_panel.export(tmp_path / f"map.{suffix}")
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (tmp_path / "map.svg").read_bytes()[:400]
    assert "Collection delay" in (tmp_path / "map.csv").read_text(encoding="utf-8").splitlines()[0]
    rendered = np.asarray(pdfium.PdfDocument(str(tmp_path / "map.pdf"))[0].render(scale=0.5).to_pil().convert("L"))
    assert (rendered < 200).mean() > 0.05
    page.png_width.setValue(640)
    page.png_height.setValue(480)
    assert page.export_surface(tmp_path / "surface.png")
    picture = QImage(str(tmp_path / "surface.png"))
    assert (picture.width(), picture.height()) == (640, 480)
    page.export_report(tmp_path / "report.pdf")
    qtbot.waitUntil(lambda: not page.report_runner.busy, timeout=60000)
    assert len(pdfium.PdfDocument(str(tmp_path / "report.pdf"))) == 4


def show_stored(page, stored):
    """Show a stored study (not run by the page) as the page's current study."""
    maps = delay_maps(stored)
    name = stored.definition["name"]
    page.states[name] = StudyState(name, stored, maps, [region_outlines(m.tau1, m.tau2, m.R - m.W_ref) for m in maps])
    page.current = name
    page._fill_list()
    return maps


def test_an_effective_region_with_a_hole_is_shaded_around_it(qtbot, saved):
    window, page = open_page(qtbot, saved)
    show_stored(page, holed_delay_map())
    (shape,) = [i for i in page.map_panel.plot_item.vb.addedItems if isinstance(i, QGraphicsPathItem)]
    assert shape.path().contains(QPointF(10.0, 10.0))         # the region around the hole: filled
    assert not shape.path().contains(QPointF(50.0, 50.0))     # the hole (D > 0 about 50, 50 ms): not
    page.region_box.setChecked(False)
    assert not [i for i in page.map_panel.plot_item.vb.addedItems if isinstance(i, QGraphicsPathItem)]


def click_map(qtbot, page, tau1_ms: float, tau2_ms: float) -> None:
    """A real left click on the map at (τ1, τ2) [ms] (once the map, shown when its first case came in, is
    laid out)."""
    qtbot.wait(300)
    view = page.map_panel.plot_item.vb
    widget = page.map_panel.plot_widget
    at = widget.mapFromScene(view.mapViewToScene(QPointF(tau1_ms, tau2_ms)))
    qtbot.mouseClick(widget.viewport(), Qt.MouseButton.LeftButton, pos=at)


def test_a_grid_point_clicked_on_the_map_opens_as_its_run_with_the_studys_W(qtbot, saved):
    # the tiny study run by the page (on worker processes); the (20, 0) ms point clicked on the map reads
    # its W; Open as run runs that case on the run page: the same inputs give the same W, bit for bit
    window, page = open_page(qtbot, saved)
    name = tiny_draft(page)
    page.workers_box.setValue(2)
    assert not page.open_run_button.isEnabled()
    page.start()
    qtbot.waitUntil(lambda: not page.run_runner.busy, timeout=300000)
    (m,) = page.states[name].maps
    assert np.all(np.isfinite(m.R))
    click_map(qtbot, page, 18.0, 1.5)                          # near the grid point (20, 0) ms
    gain = (m.W_ref - m.R[1, 0]) / m.W_ref * 100
    assert (f"SH 300 km/h, τ1 = 20 ms, τ2 = 0 ms: W = {m.R[1, 0]:.3f} (reference {m.W_ref:.3f}), "
            f"improvement {gain:.1f} %") in page.pick_label.text()
    click_map(qtbot, page, 500.0, 500.0)                       # off the grid: the point read stays
    assert "τ1 = 20 ms" in page.pick_label.text()
    assert page.open_run_button.isEnabled()
    page.open_run_button.click()
    runs = window.page("Runs")
    assert window.stack.currentWidget() is runs
    qtbot.waitUntil(lambda: runs.run_result is not None and not runs.run_runner.busy, timeout=300000)
    control = runs.controlled_run.result.control
    assert (control.strategy, control.tau1, control.tau2) == ("sh", 0.02, 0.0)
    assert runs.choice_form.value.speed == pytest.approx(300 / 3.6) and not runs.choice_form.value.flexible_track
    assert runs._run_summary.ride_lateral[0] == m.R[1, 0]       # the stored case's W, bit for bit
    assert "the study's stored case" in runs.case_label.text() and "τ1 = 20 ms" in runs.case_label.text()
    window.model.undo_stack.setClean()


# ---------------------------------------------------------------------- drafts in the project file
def test_a_draft_is_saved_with_the_project_and_back_when_it_is_opened(qtbot, saved):
    window, page = open_page(qtbot, saved)
    page.new_draft()
    name = page.current
    page._edit(tau1_stop=0.1, strategies=("sh",))
    assert window.model.modified and window.isWindowModified()     # a draft is an edit of the project
    assert window.save_to(saved) and not window.model.modified
    assert [d.name for d in load_project(saved).studies.drafts] == [name]
    edited = page.current_setup()
    window.close()

    window, page = open_page(qtbot, saved)                         # a new window on the file
    assert page.drafts == {name: edited} and page.current == name
    assert page.study_list.item(0).text() == f"{name} — draft" and not window.model.modified
    assert page.current_setup().tau1_stop == pytest.approx(0.1)
    # New and Open in the same window: the drafts go with their project and come back with it
    assert window.new_project()
    assert page.drafts == {} and page.study_list.count() == 0
    assert window.open_path(saved, ask=False)
    assert page.drafts == {name: edited} and page.current == name


def test_undoing_a_new_draft_takes_it_out_of_the_project(qtbot, saved):
    window, page = open_page(qtbot, saved)
    page.new_draft()
    name = page.current
    assert window.model.modified and page.study_list.count() == 1
    assert window.model.undo_stack.undoText() == "New study"      # Edit ▸ Undo names it
    page.undo_button.click()
    assert page.drafts == {} and page.study_list.count() == 0 and page.current == ""
    assert not window.model.modified and window.model.section("studies").drafts == ()
    window.model.undo_stack.redo()
    assert list(page.drafts) == [name] and page.current == name and window.model.modified
    window.model.undo_stack.setClean()


def test_a_started_draft_leaves_the_drafts_and_comes_back_if_its_study_never_started(qtbot, saved, monkeypatch,
                                                                                      messages):
    import app.gui.pages.study_page as study_page
    from core.errors import InputError

    def refused(**_kwargs):
        raise InputError("the file is in use by another program")

    monkeypatch.setattr(study_page, "run_study_job", refused)
    window, page = open_page(qtbot, saved)
    name = tiny_draft(page)
    page.start()
    assert load_project(saved).studies.drafts == () and not page.undo_stack.canUndo()
    qtbot.waitUntil(lambda: not page.run_runner.busy, timeout=20000)
    # the study never reached the file: its draft is back (an edit of the project, to be saved)
    assert messages.kinds() == ["warning"] and "in use by another program" in messages.calls[0][2]
    assert page.drafts[name] == dataclasses.replace(StudySetup(name=name), **TINY)
    assert window.model.modified and [d.name for d in window.model.section("studies").drafts] == [name]
    window.model.undo_stack.setClean()


def test_a_draft_this_page_cannot_read_is_listed_and_kept(qtbot, tmp_path):
    from core.studies.results import StudyDraft
    path = tmp_path / "future.h5"
    project = build_example_project()
    future = StudyDraft("future", '{"kind": "delay-map", "hologram": true}')    # a newer SemiRail's field
    save_project(dataclasses.replace(project, studies=dataclasses.replace(project.studies, drafts=(future,))), path)
    window, page = open_page(qtbot, path)
    assert page.study_list.item(0).text() == "future — draft (cannot be read)"
    assert "unknown field hologram" in page.definition_note.text()
    assert page.delete_button.text() == "Delete draft" and not page.start_button.isEnabled()
    page.new_draft()                                   # other edits keep it as it was
    assert window.save_to(path)
    assert load_project(path).studies.drafts[-1] == future
    page.current = "future"
    page.delete_current()
    assert [d.name for d in window.model.section("studies").drafts] == ["delay-map"]
    window.model.undo_stack.setClean()


# ---------------------------------------------------------------------- deleting a stored study
def store(path, stored: sweep.StoredStudy) -> str:
    """Write the cases of ``stored`` into the results area of the project file at ``path``; its name."""
    from core.project.results_store import ResultsWriter
    name = stored.definition["name"]
    with ResultsWriter(path, name, stored.definition, sweep.COLUMNS) as writer:
        for i, key in enumerate(stored.keys):
            writer.append(key, stored.status[i], {c.name: stored.values[c.name][i] for c in sweep.COLUMNS})
    return name


def test_deleting_a_stored_study_asks_with_its_case_count_and_removes_it_from_the_file(qtbot, saved, messages):
    from core.project.results_store import list_studies
    name = store(saved, synthetic_delay_map(30))
    window, page = open_page(qtbot, saved)
    assert page.current == name and page.delete_button.text() == "Delete study"
    page.running = name                                           # while it runs: refused
    page.delete_current()
    assert messages.kinds() == ["information"] and list_studies(saved) == (name,)
    page.running = ""
    page.delete_button.click()                                    # the user cancels: nothing changes
    kind, title, text = messages.calls[-1]
    assert (kind, title) == ("warning", "Delete study") and "Its 30 stored cases will be lost" in text
    assert list_studies(saved) == (name,)
    messages.answer = QMessageBox.StandardButton.Yes
    page.delete_button.click()
    assert list_studies(saved) == () and page.study_list.count() == 0 and page.current == ""
    qtbot.waitUntil(lambda: not page.loader.busy, timeout=20000)
    assert page.states == {} and not window.model.modified        # the project itself did not change
    assert load_project(saved).vehicle.name == build_example_project().vehicle.name


def test_a_draft_named_like_a_stored_study_is_renamed_when_the_file_opens(qtbot, saved):
    # the command line stored a study under the name of a draft the file holds: both stay, told apart
    name = store(saved, synthetic_delay_map(5))
    project = load_project(saved)
    draft = StudySetup(name=name, strategies=("sh",))
    from core.studies.results import StudyDraft
    save_project(dataclasses.replace(project, studies=dataclasses.replace(
        project.studies, drafts=(StudyDraft(name, draft.to_json()),))), saved)
    window, page = open_page(qtbot, saved)
    assert page.drafts == {f"{name}-2": dataclasses.replace(draft, name=f"{name}-2")} and name in page.states
    assert window.model.modified
    window.model.undo_stack.setClean()


def test_a_new_draft_starts_on_the_projects_track_seed(qtbot, tmp_path):
    # as `semirail study … --seeds N` does: N tracks from the project's seed on
    project = build_example_project()
    path = tmp_path / "seeded.h5"
    save_project(dataclasses.replace(project, irregularity=dataclasses.replace(project.irregularity, seed=7)), path)
    window, page = open_page(qtbot, path)
    page.new_draft()
    assert page.current_setup().seed_list() == (7,)
    window.model.undo_stack.setClean()


def report(page, stored):
    """Hand the page a running study's report of ``stored`` (as the worker's would come)."""
    maps = delay_maps(stored)
    page._relay.state.emit(StudyState(stored.definition["name"], stored, maps,
                                      [region_outlines(m.tau1, m.tau2, m.R - m.W_ref) for m in maps],
                                      progress=sweep.Progress(len(stored.keys), 0, 122, 0, 1.0)))


def surface_pixels(page) -> np.ndarray:
    image = page.surface.render_image(400, 300).convertToFormat(QImage.Format.Format_RGB32)
    return np.frombuffer(image.constBits(), dtype=np.uint8).reshape(300, 400, 4)[:, :, :3].copy()


def test_a_fill_in_redraws_the_surface_with_the_same_gl_items(qtbot, saved):
    # a running study's surface, redrawn with more cases, gives its kept GL items the new data (making
    # them anew costs a redraw most under software GL): the picture is the fuller surface
    window, page = open_page(qtbot, saved)
    name = synthetic_delay_map().definition["name"]
    page.running = page.current = name
    page.tabs.setCurrentIndex(1)
    report(page, synthetic_delay_map(40))
    qtbot.waitUntil(lambda: page.surface.has_data)
    qtbot.wait(100)
    items, in_view = page.surface.gl_items, list(page.surface.items)
    before = surface_pixels(page)
    x, y = page.surface.screen_points()[10, 10]
    assert page.surface.pick(x, y) == (10, 10)               # a cell not run yet is still a grid point
    report(page, synthetic_delay_map())
    qtbot.waitUntil(lambda: np.isfinite(page.surface._grid[2]).all())
    qtbot.wait(100)
    after = surface_pixels(page)
    assert all(a is b for a, b in zip(page.surface.gl_items, items)) and list(page.surface.items) == in_view
    drawn_before, drawn_after = (np.any(p < 235, axis=2).mean() for p in (before, after))
    assert drawn_after > drawn_before > 0.05                 # not blank, and more of the surface drawn
    assert np.abs(after.astype(int) - before).max(axis=2).astype(bool).mean() > 0.02
    assert "R of SH 300 km/h, reference W = 2.325" in page.surface.label_texts
    page.surface.clear_surface()                             # nothing shown, nothing to pick or export
    assert not page.surface.has_data and page.surface.pick(x, y) is None
    page.running = ""


def test_a_fill_in_redraws_the_map_with_the_same_plot_items(qtbot, saved):
    window, page = open_page(qtbot, saved)
    name = synthetic_delay_map().definition["name"]
    page.running = page.current = name
    report(page, synthetic_delay_map(80))
    qtbot.waitUntil(lambda: page.table.rowCount() == 1)
    drawn = [d for _item, d in page.map_panel._rows[0].items]
    report(page, synthetic_delay_map())
    heat_values = lambda: next(i for i in page.map_panel.items() if isinstance(i, HeatMap)).values  # noqa: E731
    qtbot.waitUntil(lambda: not np.isnan(heat_values()).any())
    assert [d for _item, d in page.map_panel._rows[0].items] == drawn   # the same pyqtgraph items
    (m,) = page.states[name].maps
    heat = drawn[0]
    assert np.array_equal(heat.image, m.R, equal_nan=True)               # the image shows the new R
    boundary = next(d for item, d in page.map_panel._rows[0].items if "area" in item.name)
    label = page.map_panel.plot_item.legend.getLabel(boundary)
    assert label.text == f"SH 300 km/h: area {m.area * 1e6:.0f} ms²"
    page.running = ""
