"""Starting the GUI: the application object, the first project, the main window."""

from __future__ import annotations

import sys
from pathlib import Path

from core.paths import EXAMPLE_PROJECT, RESOURCES_DIR

ORGANIZATION = "SemiRail"
APPLICATION = "SemiRail"


def start_project(project_path: str | None) -> Path | None:
    """The project to open first: the one given, else the most recent one, else the example.

    None when there is none of these (the window then starts on a new project).
    """
    from app.gui.recent import recent_projects

    if project_path:
        return Path(project_path)
    recent = recent_projects()
    if recent:
        return Path(recent[0])
    return EXAMPLE_PROJECT if EXAMPLE_PROJECT.is_file() else None


def open_main_window(project_path: str | None):
    """Show the main window on the first project (``start_project``); needs a QApplication."""
    from app.gui.main_window import MainWindow

    window = MainWindow()
    first = start_project(project_path)
    if first is not None:
        window.open_path(first, ask=False)
    window.show()
    return window


def run_gui(project_path: str | None) -> int:
    """Run the desktop application on ``project_path`` (see ``start_project``); the exit code."""
    import pyqtgraph as pg
    from PySide6.QtGui import QIcon
    from PySide6.QtWidgets import QApplication

    from app.gui.widgets import surface3d  # noqa: F401 - its GL setting must come before the QApplication
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    # the installed desktop entry's name (packaging/semirail.desktop): Wayland compositors and task bars
    # match the window to it for its icon and grouping
    app.setDesktopFileName("semirail")
    app.setWindowIcon(QIcon(str(RESOURCES_DIR / "icons" / "semirail.svg")))
    pg.setConfigOptions(antialias=True)
    window = open_main_window(project_path)
    window.raise_()  # the reference also keeps the window alive while the event loop runs
    return app.exec()
