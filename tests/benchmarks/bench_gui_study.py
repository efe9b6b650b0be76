"""Benchmark (not a test): how long the window stops answering while a study runs on the Sweeps page.

The example project is saved to a temporary file, a delay map (300 km/h, SH and SH-ADD, τ1 and τ2 over
0..--stop ms in --step ms, 20 s on rigid rails) is started from the page, and a 10 ms QTimer on the GUI
thread measures the event loop's largest gap (bench_gui_responsiveness.GapMeter) while the study runs,
with the views redrawn as cases come in and the surface tab shown half-way. Prints the largest gap per
phase (the Start click's own time apart), the cases and the wall time; with --screenshots DIR, writes
the map and surface screenshots of the finished study there (the README's
packaging/screenshot-study-*.png). Goal: < 100 ms.

    QT_QPA_PLATFORM=xcb LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1600x1000x24" \\
        .venv/bin/python tests/benchmarks/bench_gui_study.py [--stop 40 --step 10] [--screenshots packaging]
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

from bench_gui_responsiveness import GapMeter, wait


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stop", type=float, default=40.0, help="the delay grids' last value [ms]")
    parser.add_argument("--step", type=float, default=10.0, help="the delay grids' step [ms]")
    parser.add_argument("--screenshots", type=Path, help="write screenshot-study-map.png / -surface.png here")
    args = parser.parse_args()

    from app.gui.widgets import surface3d  # noqa: F401 - its GL setting comes before the QApplication
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance() or QApplication([])
    from app.gui.main_window import MainWindow
    from app.gui.project_model import ProjectModel
    from core.project import load_project, save_project
    from core.project.example import build_example_project

    folder = Path(tempfile.mkdtemp(prefix="semirail-bench-"))
    path = folder / "study.h5"
    save_project(build_example_project(), path)
    window = MainWindow(ProjectModel(load_project(path), path))
    window.resize(1500, 950)
    window.show()
    window.show_page("Sweeps")
    page = window.page("Sweeps")
    wait(app, 10.0, lambda: not page.loader.busy)
    page.new_draft()
    page.name_edit.setText("paper-300")   # renamed as typed: a draft's name is its key in the project
    page._rename()
    assert page.current == "paper-300", page.current
    page._replace_setup(dataclasses.replace(page.current_setup(), tau1_stop=args.stop * 1e-3,
                                            tau1_step=args.step * 1e-3, tau2_stop=args.stop * 1e-3,
                                            tau2_step=args.step * 1e-3), "bench grid")
    assert window.save_to(path)   # a draft is part of the project: a study starts only on a saved one
    total = page.current_setup().case_count()
    meter = GapMeter()
    wait(app, 0.2)
    meter.phase()
    start = time.perf_counter()
    page.start()
    start_click = (time.perf_counter() - start) * 1e3
    during_click = meter.phase()   # the study runs from here: the click itself is reported on its own
    wait(app, 3600.0, lambda: page.states.get("paper-300") is not None and page.states["paper-300"].done >= total // 2
         or not page.run_runner.busy)
    first = meter.phase()
    page.tabs.setCurrentIndex(1)      # the surface, redrawn as the rest of the cases come in
    wait(app, 3600.0, lambda: not page.run_runner.busy)
    second = meter.phase()
    wall = time.perf_counter() - start
    print(f"cases: {total}, wall {wall:.1f} s ({wall / total:.2f} s per case on {page.workers_box.value()} workers)")
    print(f"the Start click itself (saves the project with the draft taken out, off the GUI thread): "
          f"{start_click:.0f} ms, the event loop's largest gap in it {during_click[0]:.0f} ms")
    print(f"largest event-loop gap, first half (map tab): {first[0]:.0f} ms over {first[1]} ticks")
    print(f"largest event-loop gap, second half (surface tab): {second[0]:.0f} ms over {second[1]} ticks")
    if args.screenshots is not None:
        page.tabs.setCurrentIndex(0)
        wait(app, 1.0)
        window.grab().save(str(args.screenshots / "screenshot-study-map.png"))
        page.tabs.setCurrentIndex(1)
        page.surface_box.setCurrentIndex(1)
        page._show_surface()
        wait(app, 1.0)
        page.surface.export_png(args.screenshots / "screenshot-study-surface.png", 1200, 800)
    window.model.undo_stack.setClean()
    window.close()


if __name__ == "__main__":
    main()
