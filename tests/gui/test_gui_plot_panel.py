"""PlotPanel: report figures (PNG, SVG, PDF) checked by rendering them back, CSV data, long curves.

The pictures are checked with renderers independent of the one that wrote them
(matplotlib): PDFium (pypdfium2) reads the PDF's text and draws its page,
Cairo (cairosvg) draws the SVG. In the drawn page the axes' frame is found as
the long dark lines, and the curve as the pixels of its colour; they must lie
inside the frame, and be a line, not a filled area.
"""

from __future__ import annotations

import csv
import io

import cairosvg
import numpy as np
import pypdfium2
import pytest
from PIL import Image
from PySide6.QtWidgets import QFileDialog

from app.gui.widgets.figure import Axis, Band, Figure, HeatMap, Line, Panel, Polygon
from app.gui.widgets.plot_export import MM_PER_INCH, ExportStyle, write_figure
from app.gui.widgets.plot_panel import ANTIALIAS_MAX_POINTS, PlotPanel, export_style, set_export_style

POINTS_PER_INCH = 72.0
"""PDF user-space units per inch (PDF 1.7, 8.3.2.3)."""
BLUE, RED = (0x1F, 0x77, 0xB4), (0xD6, 0x27, 0x28)
STYLE = ExportStyle(width=160.0, height=100.0, dpi=100.0, font_pt=9.0)


@pytest.fixture
def panel(qtbot):
    p = PlotPanel("Test plot")
    qtbot.addWidget(p)
    p.resize(800, 500)
    p.show()
    p.set_axes(("Distance s", "m"), ("z", "mm"))
    x = np.linspace(0.0, 10.0, 51)
    p.add_line("left rail", x, np.sin(x))
    p.add_line("right rail", x, np.cos(x))
    return p


# ---------------------------------------------------------------------- reading pictures back
def pdf_page(path):
    """(text, RGB pixels (h, w, 3) at 2 px/pt, page size (w, h) [pt], largest character height [pt])."""
    page = pypdfium2.PdfDocument(str(path))[0]
    text_page = page.get_textpage()
    heights = [abs(box[3] - box[1]) for box in (text_page.get_charbox(i) for i in range(text_page.count_chars()))]
    pixels = page.render(scale=2).to_numpy()[:, :, ::-1]  # PDFium gives BGR
    return text_page.get_text_range(), pixels, page.get_size(), max(heights, default=0.0)


def svg_pixels(path) -> np.ndarray:
    """The SVG drawn by Cairo at 192 px/inch, RGB (h, w, 3) on white."""
    png = cairosvg.svg2png(url=str(path), background_color="white", scale=2.0)  # 2 px per CSS px
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def frames(pixels: np.ndarray) -> list[tuple[int, int, int, int]]:
    """The axes' frames: (top, bottom, left, right) of each box of long dark lines, top to bottom."""
    dark = np.all(pixels < 90, axis=2)
    rows = np.flatnonzero(dark.sum(axis=1) > 0.4 * pixels.shape[1])
    # a frame's edge is a few adjacent pixel rows; boxes are pairs of edges
    edges = [int(r) for i, r in enumerate(rows) if i == 0 or r - rows[i - 1] > 3]
    found = []
    for top, bottom in zip(edges[0::2], edges[1::2]):
        cols = np.flatnonzero(dark[top:bottom + 1].mean(axis=0) > 0.8)   # its left and right edges
        found.append((top, bottom, int(cols.min()), int(cols.max())))
    return found


def colour_mask(pixels: np.ndarray, colour) -> np.ndarray:
    return np.linalg.norm(pixels.astype(float) - np.array(colour, dtype=float), axis=2) < 60.0


def inside(mask: np.ndarray, frame) -> float:
    """The share of the mask's pixels inside ``frame``."""
    top, bottom, left, right = frame
    total = mask.sum()
    return mask[top:bottom + 1, left:right + 1].sum() / total if total else 0.0


def check_curve_in_frame(pixels, colour, frame) -> None:
    """The curve is drawn (inside the frame, bar its legend sample) and is a line, not a blob."""
    mask = colour_mask(pixels, colour)
    top, bottom, left, right = frame
    assert mask.sum() > 200, "the curve is not drawn"
    assert inside(mask, frame) > 0.9
    assert mask[top:bottom, left:right].mean() < 0.1, "the curve fills the axes: a blob, not a line"


# ---------------------------------------------------------------------- PDF
def test_pdf_has_tick_numbers_labels_legend_and_the_curves_inside_the_axes(panel, tmp_path):
    path = tmp_path / "plot.pdf"
    assert panel.export(path, STYLE)
    text, pixels, size, largest = pdf_page(path)
    # the page is the size chosen, whatever the window's shape: 160 mm x 100 mm
    assert size == pytest.approx((160.0 / MM_PER_INCH * POINTS_PER_INCH, 100.0 / MM_PER_INCH * POINTS_PER_INCH),
                                 abs=0.5)
    words = text.split()
    for tick in ("0", "2", "4", "6", "8", "10"):
        assert tick in words  # the x tick labels (the view spans 0..10 m)
    assert "Distance s [m]" in text and "z [mm]" in text and "left rail" in text and "Test plot" in text
    assert "1.00" in words and "0.50" in words and "−0.50" in words   # y ticks (a true minus sign)
    assert largest < 3 * STYLE.font_pt          # no page-sized label
    (frame,) = frames(pixels)
    check_curve_in_frame(pixels, BLUE, frame)
    check_curve_in_frame(pixels, RED, frame)


def test_log_log_pdf_labels_its_decades_and_no_label_is_page_sized(qtbot, tmp_path):
    p = PlotPanel("PSD")
    qtbot.addWidget(p)
    p.show()
    p.set_axes(("Wavenumber Ω", "rad/m"), ("PSD", "m²/(rad/m)"), log=(True, True))
    omega = np.logspace(-2, 0.5, 200)
    p.add_line("analytic", omega, 1e-7 / (omega ** 2 + 0.02))
    p.add_line("with a zero", [0.0, 0.1, 1.0], [1e-6, 0.0, 1e-8])  # not drawable on log axes: skipped there
    p.set_y_range(1e-9, 1e-4)
    path = tmp_path / "psd.pdf"
    assert p.export(path, STYLE)
    text, pixels, _, largest = pdf_page(path)
    flat = text.replace("\r\n", " ")
    for decade in ("10 −2", "10 −1", "10 −8", "10 −6"):  # 10^-2 ... as base and raised exponent
        assert decade in flat
    assert largest < 3 * STYLE.font_pt
    (frame,) = frames(pixels)
    check_curve_in_frame(pixels, BLUE, frame)


def test_reference_lines_sit_at_their_value_on_log_axes(qtbot):
    # pyqtgraph places items on a log axis at log10 of the value: a line at Ω = 0.1 rad/m lies at −1 in
    # the view, as the curve's point at 0.1 does; a line at a value ≤ 0 cannot be shown and is hidden
    p = PlotPanel("PSD")
    qtbot.addWidget(p)
    p.set_axes(("Wavenumber Ω", "rad/m"), ("PSD", "m²/(rad/m)"), log=(True, True))
    p.add_line("analytic", [0.01, 0.1, 1.0], [1e-5, 1e-6, 1e-8])
    vertical = p.add_ref_line("cut-off", 0.1)
    horizontal = p.add_ref_line("floor", 1e-7, vertical=False)
    lines = [drawn for _, drawn in p._rows[0].items[1:]]
    assert lines[0].value() == pytest.approx(-1.0) and lines[1].value() == pytest.approx(-7.0)
    p.move_ref_line(vertical, 1.0)
    assert lines[0].value() == pytest.approx(0.0) and lines[0].isVisible()
    p.move_ref_line(horizontal, 0.0)
    assert not lines[1].isVisible()
    p.set_axes(("t", "s"), ("y", "m"))           # linear axes: at the value itself
    p.add_ref_line("t0", 0.5)
    assert p._rows[0].items[-1][1].value() == pytest.approx(0.5)


def test_stacked_rows_share_the_time_axis_and_keep_their_units(qtbot, tmp_path):
    p = PlotPanel("Time histories")
    qtbot.addWidget(p)
    p.show()
    p.set_axes(("Time t", "s"), ("Acceleration", "m/s²"))
    p.set_rows([("Acceleration", "m/s²"), ("Displacement", "mm")])
    t = np.linspace(0.0, 20.0, 2001)
    p.add_line("floor lateral", t, 0.3 * np.sin(3 * t), row=0)
    p.add_line("wheelset y", t, 2.0 * np.cos(t), row=1, color="#d62728")
    assert p.row_count == 2 and [c.unit for c in p.curves()] == ["m/s²", "mm"]
    path = tmp_path / "history.pdf"
    assert p.export(path, STYLE)
    text, pixels, _, _ = pdf_page(path)
    assert "Acceleration [m/s²]" in text and "Displacement [mm]" in text and text.count("Time t [s]") == 1
    upper, lower = frames(pixels)
    assert upper[1] < lower[0]                                    # one above the other
    assert inside(colour_mask(pixels, BLUE), upper) > 0.9 and inside(colour_mask(pixels, RED), lower) > 0.9
    csv_path = tmp_path / "history.csv"
    assert p.export(csv_path)
    assert next(csv.reader(csv_path.open(encoding="utf-8"))) == [
        "Time t [s]", "floor lateral [m/s²]", "wheelset y [mm]"]


# ---------------------------------------------------------------------- SVG and PNG
def test_svg_draws_the_curves_as_lines_inside_the_axes(panel, tmp_path):
    path = tmp_path / "plot.svg"
    assert panel.export(path, STYLE)
    text = path.read_text(encoding="utf-8")
    assert "vector-effect" not in text           # widths in the drawing's own units, for every renderer
    for label in ("Distance s [m]", "z [mm]", "left rail", ">10<"):
        assert label in text                     # text stays text
    pixels = svg_pixels(path)
    (frame,) = frames(pixels)
    check_curve_in_frame(pixels, BLUE, frame)
    check_curve_in_frame(pixels, RED, frame)


def test_png_has_the_size_chosen_in_mm_or_pixels(panel, tmp_path):
    path = tmp_path / "plot.png"
    assert panel.export(path, STYLE)
    image = Image.open(path)
    # 160 mm x 100 mm at 100 dpi
    assert image.size == pytest.approx((160.0 / MM_PER_INCH * 100.0, 100.0 / MM_PER_INCH * 100.0), abs=1.0)
    pixels = np.asarray(image.convert("RGB"))
    (frame,) = frames(pixels)
    check_curve_in_frame(pixels, BLUE, frame)
    assert panel.export(path, ExportStyle(width=900.0, height=300.0, pixels=True, dpi=150.0))
    assert Image.open(path).size == (900, 300)


def test_heat_map_band_and_polygon_are_drawn(tmp_path):
    x, y = np.linspace(200.0, 450.0, 11), np.linspace(0.0, 0.2, 9)
    values = np.add.outer(y, x / 1000.0)
    values[0, 0] = np.nan
    figure = Figure("Ride index over speed and delay", Axis("Speed V", "km/h"), (
        Panel(Axis("Delay τ", "s"), (
            HeatMap("W", x, y, values, label="W [-]"),
            Band("95 % band", x, np.full(x.size, 0.05), np.full(x.size, 0.08), color="#ffffff", alpha=0.5),
            Polygon("region", np.array([250.0, 300.0, 300.0]), np.array([0.1, 0.1, 0.15]), edge="#d62728"),
            Line("boundary", x, 0.1 + 0.0002 * (x - 200.0), color="#000000"))),))
    path = tmp_path / "map.pdf"
    write_figure(path, figure, STYLE)
    text, pixels, _, _ = pdf_page(path)
    text = " ".join(text.split())  # PDFium breaks the line where the font changes (τ)
    assert "W [-]" in text and "Delay τ [s]" in text and "95 % band" in text and "boundary" in text
    # viridis runs from dark violet to yellow: both ends are in the picture
    assert colour_mask(pixels, (0x44, 0x01, 0x54)).sum() > 50 and colour_mask(pixels, (0xFD, 0xE7, 0x25)).sum() > 50


# ---------------------------------------------------------------------- the panel's figure
def test_the_figure_is_what_the_window_shows(panel):
    panel.plot_item.setXRange(2.0, 5.0, padding=0)
    panel.plot_item.invertX(True)
    figure = panel.figure()
    assert figure.title == "Test plot" and figure.x.label == "Distance s [m]" and figure.x.inverted
    assert figure.x.limits == pytest.approx((2.0, 5.0))
    (shown,) = figure.panels
    assert shown.y.label == "z [mm]" and [i.name for i in shown.items] == ["left rail", "right rail"]


def test_the_legend_sits_above_the_data(panel):
    legend, view = panel.plot_item.legend, panel.plot_item.getViewBox()
    assert [label.text for _, label in legend.items] == ["left rail", "right rail"]
    assert legend.sceneBoundingRect().bottom() <= view.sceneBoundingRect().top() + 1.0


def test_csv_export_has_named_columns_with_units_and_the_data(panel, tmp_path):
    path = tmp_path / "plot.csv"
    assert panel.export(path)
    rows = list(csv.reader(path.open(encoding="utf-8")))
    assert rows[0] == ["Distance s [m]", "left rail [mm]", "right rail [mm]"]
    data = np.array(rows[1:], dtype=float)
    x = np.linspace(0.0, 10.0, 51)
    np.testing.assert_allclose(data, np.column_stack([x, np.sin(x), np.cos(x)]), rtol=1e-9, atol=1e-12)


def test_csv_of_curves_on_different_x_gives_each_its_columns(qtbot, tmp_path):
    p = PlotPanel("Spectra")
    qtbot.addWidget(p)
    p.set_axes(("Wavenumber", "rad/m"), ("PSD", "m²/(rad/m)"), log=(True, True))
    p.add_line("Welch", [0.1, 0.2, 0.3], [1.0, 2.0, 3.0])
    p.add_line("analytic", [0.1, 0.5], [4.0, 5.0])
    assert p.export(tmp_path / "spectra.csv")
    rows = list(csv.reader((tmp_path / "spectra.csv").open(encoding="utf-8")))
    assert rows[0] == ["Welch: Wavenumber [rad/m]", "Welch [m²/(rad/m)]",
                       "analytic: Wavenumber [rad/m]", "analytic [m²/(rad/m)]"]
    assert rows[3] == ["0.3", "3", "", ""]


def test_an_unknown_format_and_a_missing_folder_are_refused_without_a_file(qtbot, panel, tmp_path):
    with qtbot.waitSignal(panel.exportFailed) as signal:
        assert not panel.export(tmp_path / "plot.txt")
    assert "use .png, .svg, .pdf or .csv" in signal.args[0]
    with qtbot.waitSignal(panel.exportFailed) as signal:
        assert not panel.export(tmp_path / "missing" / "plot.pdf")
    assert "cannot write" in signal.args[0] and "missing" in signal.args[0]
    assert list(tmp_path.iterdir()) == []


def test_an_empty_plot_is_not_exported_as_a_picture(qtbot, tmp_path):
    p = PlotPanel("Nothing yet")
    qtbot.addWidget(p)
    with qtbot.waitSignal(p.exportFailed) as signal:
        assert not p.export(tmp_path / "empty.png")
    assert "nothing to export" in signal.args[0] and not (tmp_path / "empty.png").exists()


def test_the_export_dialog_and_the_right_click_menu_export_in_the_background(qtbot, panel, monkeypatch, tmp_path):
    target = tmp_path / "chosen"
    monkeypatch.setattr(QFileDialog, "getSaveFileName",
                        staticmethod(lambda *a, **k: (str(target), "PDF document (*.pdf)")))
    with qtbot.waitSignal(panel.exported, timeout=30000) as signal:
        panel.plot_widget.scene().contextMenu[0].trigger()  # the right-click menu's Export...
    assert signal.args[0] == str(target) + ".pdf"
    assert "left rail" in pdf_page(tmp_path / "chosen.pdf")[0]


def test_the_chosen_style_is_kept(qtbot, panel, tmp_path):
    set_export_style(ExportStyle(width=85.0, height=60.0, dpi=200.0, font_pt=7.0))
    assert export_style() == ExportStyle(width=85.0, height=60.0, dpi=200.0, font_pt=7.0)
    assert panel.export(tmp_path / "column.png")  # the kept style is the default of an export
    assert Image.open(tmp_path / "column.png").size == pytest.approx((85 / MM_PER_INCH * 200, 60 / MM_PER_INCH * 200),
                                                                      abs=1.0)
    set_export_style(ExportStyle())


# ---------------------------------------------------------------------- long curves
def test_a_long_curve_is_drawn_with_a_bounded_number_of_points(qtbot):
    p = PlotPanel("92 s at 1 kHz")
    qtbot.addWidget(p)
    p.resize(900, 400)
    p.show()
    p.set_axes(("Time t", "s"), ("a", "m/s²"))
    t = np.linspace(0.0, 92.0, 92001)
    p.add_line("floor lateral", t, np.sin(40.0 * t))
    qtbot.wait(50)
    (item,) = p.plot_item.listDataItems()
    drawn_x, _ = item.getData()                  # what pyqtgraph hands to the painter
    width = p.plot_item.getViewBox().width()
    assert p.plot_item.ctrl.clipToViewCheck.isChecked() and item.opts["autoDownsample"]
    assert drawn_x.size <= 2 * width + 10        # peak downsampling: a minimum and a maximum per pixel column
    assert not item.opts["antialias"] and t.size > ANTIALIAS_MAX_POINTS
    p.plot_item.setXRange(10.0, 11.0, padding=0)  # zoomed in: only what is in view, at full resolution
    qtbot.wait(50)
    drawn_x, _ = item.getData()
    assert drawn_x.min() >= 9.9 and drawn_x.max() <= 11.1 and drawn_x.size >= 900


def test_a_placeholder_stands_in_for_empty_axes(qtbot):
    p = PlotPanel("Inverse model")
    qtbot.addWidget(p)
    p.show()
    p.set_placeholder("No inverse model yet")
    assert p.placeholder_shown and not p.plot_widget.isVisible()
    p.add_line("data", [0.0, 1.0], [0.0, 1.0])
    assert not p.placeholder_shown and p.plot_widget.isVisible()
    p.clear()
    assert p.placeholder_shown
