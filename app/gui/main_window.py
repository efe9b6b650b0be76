"""The main window: the project's parts in a tree, a page per part, menus, status bar.

File: New / Open / Open Recent / Save / Save As / Quit, with an unsaved-changes
prompt before anything that would lose edits; Edit: Undo / Redo from the
project model's undo stack; Help: About. Bad files and failed saves are shown
as messages and change nothing (saving is atomic in core.project).

Opening and saving run in a background task (``file_runner``) while the window
keeps drawing: like a modal dialog, the file action waits for it in a local
event loop, with the window's controls disabled so that nothing can be edited
half-way. Closing the window meanwhile is deferred until the file action is
done. A save writes a snapshot of the project (frozen data); if a page's own
background task changes a section during the save, the project stays modified.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QEventLoop, Qt, QTimer
from PySide6.QtGui import QAction, QCloseEvent, QKeySequence
from PySide6.QtWidgets import (
    QFileDialog, QLabel, QMainWindow, QMessageBox, QProgressBar, QSplitter, QStackedWidget,
    QTreeWidget, QTreeWidgetItem,
)

from app.gui.pages.base import Page
from app.gui.project_model import ProjectModel
from app.gui.recent import add_recent_project, recent_projects
from app.gui.registry import PageSpec, available_pages
from app.gui.widgets.worker import TaskRunner
from core import __version__
from core.errors import InputError
from core.paths import EXAMPLE_PROJECT, PROJECTS_DIR
from core.project import SCHEMA_VERSION, load_project, new_project, save_project

_FILE_FILTER = "SemiRail projects (*.h5 *.hdf5);;All files (*)"
_PAGE_ROLE = Qt.ItemDataRole.UserRole


class MainWindow(QMainWindow):
    """The application window on one ``ProjectModel``."""

    def __init__(self, model: ProjectModel | None = None):
        super().__init__()
        self.model = model or ProjectModel(new_project())
        self._specs: list[PageSpec] = []
        self._activities: dict[object, str] = {}
        self.file_runner = TaskRunner(self)
        self._file_action = ""        # what the running file task does ("" when none)
        self._close_when_done = False
        self.tree = QTreeWidget(headerHidden=True)
        self.tree.setMinimumWidth(170)
        self.tree.currentItemChanged.connect(self._on_tree_item)
        self.stack = QStackedWidget()
        splitter = QSplitter()
        splitter.addWidget(self.tree)
        splitter.addWidget(self.stack)
        splitter.setStretchFactor(1, 1)
        splitter.setSizes([200, 1200])
        self.setCentralWidget(splitter)
        self._build_status_bar()
        self._build_menus()
        self._build_pages()
        self.model.modifiedChanged.connect(self._update_title)
        self.model.pathChanged.connect(self._update_title)
        self.model.projectReplaced.connect(self._on_project_replaced)
        self._update_title()
        self.resize(1400, 900)

    # ------------------------------------------------------------------ pages
    @property
    def pages(self) -> list[Page]:
        """The pages, in the order of the tree."""
        return [self.stack.widget(i) for i in range(self.stack.count())]

    def page(self, title: str) -> Page:
        """The page called ``title`` in the tree (e.g. "Irregularity")."""
        for spec, page in zip(self._specs, self.pages):
            if spec.title == title:
                return page
        raise KeyError(title)

    def show_page(self, title: str) -> None:
        """Select the page called ``title`` in the tree (and so show it)."""
        items = self.tree.findItems(title, Qt.MatchFlag.MatchExactly | Qt.MatchFlag.MatchRecursive)
        leaves = [item for item in items if item.data(0, _PAGE_ROLE) is not None]
        if not leaves:
            raise KeyError(title)
        self.tree.setCurrentItem(leaves[0])

    def _build_pages(self):
        self.tree.clear()
        for page in self.pages:
            self.stack.removeWidget(page)
            page.deleteLater()
        self._activities.clear()
        self._specs = available_pages(self.model.project)
        groups: dict[str, QTreeWidgetItem] = {}
        for index, spec in enumerate(self._specs):
            page = spec.page(self.model)
            page.activity.connect(lambda text, p=page: self._on_activity(p, text))
            page.statusMessage.connect(lambda text: self.statusBar().showMessage(text, 10000))
            self.stack.addWidget(page)
            if spec.group not in groups:
                groups[spec.group] = QTreeWidgetItem(self.tree, [spec.group])
                groups[spec.group].setFlags(Qt.ItemFlag.ItemIsEnabled)
                font = groups[spec.group].font(0)
                font.setBold(True)
                groups[spec.group].setFont(0, font)
            leaf = QTreeWidgetItem(groups[spec.group], [spec.title])
            leaf.setData(0, _PAGE_ROLE, index)
        self.tree.expandAll()
        self._connect_pages()
        if self._specs:
            self.show_page(self._specs[0].title)

    def _connect_pages(self) -> None:
        """What one page hands another: a study's case opened as a run goes to the run page, shown."""
        titles = [spec.title for spec in self._specs]
        if "Sweeps" in titles and "Runs" in titles:
            runs = self.page("Runs")
            self.page("Sweeps").openRun.connect(lambda request: (runs.open_case(request),
                                                                 self.show_page("Runs")))

    def _on_tree_item(self, item: QTreeWidgetItem | None, _previous=None):
        index = item.data(0, _PAGE_ROLE) if item is not None else None
        if index is not None:
            self.stack.setCurrentIndex(index)

    def _on_project_replaced(self):
        if [s.title for s in available_pages(self.model.project)] != [s.title for s in self._specs]:
            self._build_pages()

    # ------------------------------------------------------------------ menus
    def _action(self, text: str, slot, shortcut=None) -> QAction:
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        action.triggered.connect(slot)
        return action

    def _build_menus(self):
        file_menu = self.menuBar().addMenu("&File")
        file_menu.addAction(self._action("&New", self.new_project, QKeySequence.StandardKey.New))
        file_menu.addAction(self._action("&Open…", self.open_dialog, QKeySequence.StandardKey.Open))
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.aboutToShow.connect(self._fill_recent_menu)
        file_menu.addSeparator()
        file_menu.addAction(self._action("&Save", self.save, QKeySequence.StandardKey.Save))
        file_menu.addAction(self._action("Save &As…", self.save_as, "Ctrl+Shift+S"))
        file_menu.addSeparator()
        file_menu.addAction(self._action("&Quit", self.close, "Ctrl+Q"))
        edit_menu = self.menuBar().addMenu("&Edit")
        undo = self.model.undo_stack.createUndoAction(self, "&Undo")
        undo.setShortcut(QKeySequence("Ctrl+Z"))
        redo = self.model.undo_stack.createRedoAction(self, "&Redo")
        redo.setShortcut(QKeySequence("Ctrl+Shift+Z"))
        edit_menu.addActions([undo, redo])
        help_menu = self.menuBar().addMenu("&Help")
        help_menu.addAction(self._action("&About SemiRail", self.about))

    def _fill_recent_menu(self):
        self.recent_menu.clear()
        entries = recent_projects()
        for path in entries:
            action = self._action(Path(path).name, lambda _=False, p=path: self.open_path(p))
            action.setStatusTip(path)
            self.recent_menu.addAction(action)
        if not entries:
            self.recent_menu.addAction("(none)").setEnabled(False)

    def _build_status_bar(self):
        self._activity_label = QLabel()
        self._busy = QProgressBar(maximumWidth=120, maximumHeight=14, textVisible=False)
        self._busy.setRange(0, 0)  # indeterminate: "working"
        self._busy.hide()
        self.statusBar().addPermanentWidget(self._activity_label)
        self.statusBar().addPermanentWidget(self._busy)

    def _on_activity(self, source: object, text: str):
        """Show what ``source`` (a page or the file runner) is doing; "" when it stopped."""
        self._activities[source] = text
        running = [t for t in self._activities.values() if t]
        self._activity_label.setText(" · ".join(running))
        self._busy.setVisible(bool(running))

    # ------------------------------------------------------------------ title
    def _update_title(self, *_):
        name = Path(self.model.path).name if self.model.path else "Untitled"
        self.setWindowTitle(f"{name}[*] — SemiRail")
        self.setWindowModified(self.model.modified)

    # ------------------------------------------------------------------ file actions
    def new_project(self) -> bool:
        """Replace the project by a new one (after the unsaved-changes prompt)."""
        if self._file_action or not self.maybe_save():
            return False
        self.model.replace_project(new_project(), None)
        self.statusBar().showMessage("New project", 5000)
        return True

    def open_dialog(self) -> bool:
        """Ask for a project file and open it."""
        if self._file_action or not self.maybe_save():
            return False
        start = str(Path(self.model.path).parent) if self.model.path else str(PROJECTS_DIR)
        path, _ = QFileDialog.getOpenFileName(self, "Open project", start, _FILE_FILTER)
        return bool(path) and self.open_path(path, ask=False)

    def open_path(self, path: str | Path, ask: bool = True) -> bool:
        """Open the project at ``path``; a bad file is reported and changes nothing."""
        if self._file_action or (ask and not self.maybe_save()):
            return False
        ok, outcome = self._run_file_task("Opening the project…", load_project, path=path)
        if not ok:
            QMessageBox.critical(self, "Cannot open project", outcome)
            return False
        self.model.replace_project(outcome, path)
        add_recent_project(path)
        self.statusBar().showMessage(f"Opened {path}", 5000)
        return True

    def save(self) -> bool:
        """Save to the project's file (asks for one if it has none, or if it is the bundled example)."""
        if self._needs_new_file():
            return self.save_as()
        return self.save_to(self.model.path)

    def save_as(self) -> bool:
        """Ask for a file name and save there."""
        start = str(Path.home() / "project.h5") if self._needs_new_file() else self.model.path
        path, _ = QFileDialog.getSaveFileName(self, "Save project as", start, _FILE_FILTER)
        if not path:
            return False
        if not Path(path).suffix:
            path += ".h5"
        return self.save_to(path)

    def _needs_new_file(self) -> bool:
        """True when Save must ask for a file: never saved, or the bundled example (kept pristine)."""
        return not self.model.path or Path(self.model.path).resolve() == EXAMPLE_PROJECT.resolve()

    def save_to(self, path: str | Path) -> bool:
        """Save the project to ``path`` (atomically); a failure is reported, the old file kept."""
        if self._file_action:
            return False
        carry = self.model.path or None
        ok, outcome = self._run_file_task("Saving the project…", save_project, project=self.model.project,
                                          path=path, carry_from=carry)
        if not ok:
            QMessageBox.critical(self, "Cannot save project", outcome)
            return False
        self.model.mark_saved(outcome, path)
        add_recent_project(path)
        self.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def run_file_task(self, doing: str, fn, **kwargs) -> tuple[bool, object]:
        """A page's own file work (the Sweeps page saves the project before a study starts): as the
        window's open and save, off the GUI thread with the controls disabled; (ok, result or message).
        (False, message) while another file action runs."""
        if self._file_action:
            return False, f"{self._file_action} is still running"
        return self._run_file_task(doing, fn, **kwargs)

    def _run_file_task(self, doing: str, fn, **kwargs) -> tuple[bool, object]:
        """Run ``fn(**kwargs)`` in ``file_runner`` and wait for it with the window's controls disabled.

        Returns (True, result) or (False, message). The local event loop keeps the
        window drawing and the other pages' tasks reporting while the file is read
        or written off the GUI thread.
        """
        outcome: list[tuple[bool, object]] = []
        loop = QEventLoop()

        def on_done(result, _seconds):
            outcome.append((True, result))
            loop.quit()

        def on_failed(message):
            outcome.append((False, message))
            loop.quit()

        self.file_runner.finished.connect(on_done)
        self.file_runner.failed.connect(on_failed)
        self._file_action = doing
        self._set_controls_enabled(False)
        self._on_activity(self.file_runner, doing)
        try:
            self.file_runner.submit(fn, **kwargs)
            loop.exec()
        finally:
            self.file_runner.finished.disconnect(on_done)
            self.file_runner.failed.disconnect(on_failed)
            self._file_action = ""
            self._set_controls_enabled(True)
            self._on_activity(self.file_runner, "")
        if self._close_when_done:
            self._close_when_done = False
            QTimer.singleShot(0, self.close)
        return outcome[0]

    def _set_controls_enabled(self, enabled: bool) -> None:
        """Enable or disable the tree, the pages and the menus.

        A shortcut may still reach an action: the file actions refuse while a file
        task runs, and an undo or a page's own result during a save leaves the
        project modified (ProjectModel.mark_saved), so nothing is lost either way.
        """
        self.centralWidget().setEnabled(enabled)
        self.menuBar().setEnabled(enabled)

    def maybe_save(self) -> bool:
        """Offer to save unsaved changes; False when the user cancels (or saving failed)."""
        if not self.model.modified:
            return True
        answer = QMessageBox.warning(
            self, "Unsaved changes", "The project has unsaved changes. Save them?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel, QMessageBox.StandardButton.Save)
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def about(self) -> None:
        """Show the program's version and the project schema version."""
        QMessageBox.about(self, "About SemiRail",
                          f"<b>SemiRail {__version__}</b><br>Semi-active MR-damper lateral suspensions "
                          f"for high-speed railway vehicles.<br>Project file schema version {SCHEMA_VERSION}.")

    def closeEvent(self, event: QCloseEvent) -> None:
        if self._file_action:  # the file is being read or written: close when that is done
            self._close_when_done = True
            self.statusBar().showMessage(f"{self._file_action} The window closes when it is done.")
            event.ignore()
        elif self.maybe_save():
            event.accept()
        else:
            event.ignore()
