"""A pyqtgraph plot with a title, axis labels with units, a legend above the data, and Export….

``PlotPanel`` keeps what it draws as a figure description (``app.gui.widgets.figure``,
in the units shown): the screen draws it with pyqtgraph, Export… writes the same
description as a report figure (PNG, SVG, PDF through ``plot_export``) or its
curves as CSV, and tests compare the plotted arrays. A panel has one row of axes,
or several stacked rows sharing the x axis (``set_rows``) for quantities in
different units. Log axes are a switch: the data stay linear, pyqtgraph draws
them logarithmically (non-positive values are not drawn on a log axis).

Long curves stay fast: each row draws only what is in view (clip to view) and at
most a few points per pixel column (peak-preserving downsampling), and long
curves are drawn without antialiasing (``ANTIALIAS_MAX_POINTS``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSettings, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QPainterPath
from PySide6.QtWidgets import (
    QDialog, QDialogButtonBox, QFileDialog, QGraphicsPathItem, QHBoxLayout, QLabel, QToolButton,
    QVBoxLayout, QWidget,
)

from app.gui.widgets.axis import EngineeringAxis
from app.gui.widgets.figure import Axis, Band, Bars, Figure, HeatMap, Item, Line, Panel, Polygon, RefLine
from app.gui.widgets.param_form import ParamForm
from app.gui.widgets.plot_export import CurveData, ExportStyle, write_csv, write_figure
from app.gui.widgets.worker import TaskRunner
from core.errors import InputError

_FILTERS = "PNG picture (*.png);;SVG drawing (*.svg);;PDF document (*.pdf);;CSV data (*.csv)"
PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b")
"""Colours of curves added without one, in turn."""
ANTIALIAS_MAX_POINTS = 5000
"""Curves with more points are drawn without antialiasing (its cost grows with the points drawn)."""
DOWNSAMPLE_FACTOR = 1.0
"""Automatic downsampling keeps this many blocks per pixel column, two points (min, max) each in peak mode."""
LEGEND_COLUMNS = 4
"""Legend entries per row above the data."""
_STYLE_KEY = "export/style"


def export_style() -> ExportStyle:
    """The report-figure style chosen last (QSettings), or the default one."""
    stored = QSettings().value(_STYLE_KEY)
    if isinstance(stored, dict):
        try:
            return ExportStyle(**{f.name: type(f.default)(stored[f.name]) for f in dataclasses.fields(ExportStyle)
                                  if f.name in stored})
        except (InputError, TypeError, ValueError):
            pass  # settings of another version: the default style
    return ExportStyle()


def set_export_style(style: ExportStyle) -> None:
    """Keep ``style`` for the next exports (also after a restart)."""
    QSettings().setValue(_STYLE_KEY, dataclasses.asdict(style))


def _outline_path(item: Polygon) -> QPainterPath:
    """The polygon's outline and its holes' as one path, filled odd-even: a hole's outline cuts it out."""
    path = QPainterPath()
    for xs, ys in ((item.x, item.y), *item.holes):
        path.moveTo(xs[0], ys[0])
        for px, py in zip(xs[1:], ys[1:]):
            path.lineTo(px, py)
        path.closeSubpath()
    return path


def _image_of(item: HeatMap) -> np.ndarray:
    """The heat map's values as pyqtgraph's image (x along the first axis), NaN where not finite."""
    return np.ma.filled(np.ma.masked_invalid(item.values.T), np.nan)


def _cells_rect(item: HeatMap) -> tuple[float, float, float, float]:
    """(left, bottom, width, height) of the cells centred on the heat map's grid points."""
    dx = (item.x[-1] - item.x[0]) / max(item.x.size - 1, 1)
    dy = (item.y[-1] - item.y[0]) / max(item.y.size - 1, 1)
    return item.x[0] - dx / 2, item.y[0] - dy / 2, dx * item.x.size, dy * item.y.size


class _Row:
    """One row of axes: its pyqtgraph PlotItem, its y axis, and the items drawn on it."""

    def __init__(self, plot_item: pg.PlotItem, y: Axis):
        self.plot_item = plot_item
        self.y = y
        self.items: list[tuple[Item, object]] = []   # (description, its pyqtgraph item)


class PlotPanel(QWidget):
    """One plot; ``exported(path)`` after a successful export, ``exportFailed(msg)`` else."""

    exported = Signal(str)
    exportFailed = Signal(str)
    legend_columns = LEGEND_COLUMNS

    def __init__(self, title: str, parent: QWidget | None = None):
        super().__init__(parent)
        self._title_text = title
        self._x = Axis("x")
        self.plot_widget = pg.GraphicsLayoutWidget()
        self.plot_widget.setBackground("w")
        self._rows: list[_Row] = []
        self._spare_rows: list[_Row] = []   # rows taken off by set_rows, for reuse
        self._add_row(Axis("y"))
        self.plot_item: pg.PlotItem = self._rows[0].plot_item
        self._title = QLabel(f"<b>{title}</b>")
        self._empty = QLabel(alignment=Qt.AlignmentFlag.AlignCenter, wordWrap=True, styleSheet="color: #707070;")
        self._empty.setMinimumSize(240, 180)
        self._empty.hide()
        self.export_runner = TaskRunner(self)
        self.export_runner.finished.connect(lambda path, _seconds: self.exported.emit(str(path)))
        self.export_runner.failed.connect(lambda message: self.exportFailed.emit(f"Export failed: {message}"))
        export = QToolButton(text="Export…", toolTip="Save this plot as a report figure (PNG, SVG, PDF) "
                                                      "or its data as CSV",
                             popupMode=QToolButton.ToolButtonPopupMode.MenuButtonPopup)
        export.clicked.connect(self.ask_export)
        style_action = QAction("Figure size and font…", export)
        style_action.triggered.connect(self.ask_export_style)
        export.addAction(style_action)
        self.export_button = export
        # the right-click menu's "Export..." opens ours too (pyqtgraph's dialog offers its own
        # exporters, which draw the screen's scene: see plot_export)
        scene_export = self.plot_widget.scene().contextMenu[0]
        scene_export.triggered.disconnect()
        scene_export.triggered.connect(self.ask_export)
        bar = QHBoxLayout()
        bar.addWidget(self._title)
        bar.addStretch(1)
        bar.addWidget(export)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addLayout(bar)
        layout.addWidget(self.plot_widget, 1)
        layout.addWidget(self._empty)
        self.plot_widget.setMinimumSize(240, 180)

    # ------------------------------------------------------------------ rows
    def _add_row(self, y: Axis) -> _Row:
        """A new row of axes below the others, styled and linked to the top row's x."""
        plot_item = self.plot_widget.addPlot(row=len(self._rows), col=0, axisItems={
            side: EngineeringAxis(side) for side in ("left", "bottom")})
        plot_item.showGrid(x=True, y=True, alpha=0.25)
        # long runs have 10^5 points a curve: draw only what is in view, peak-preserving
        plot_item.setClipToView(True)
        plot_item.setDownsampling(auto=True, mode="peak")
        for side in ("left", "bottom"):
            axis = plot_item.getAxis(side)
            axis.enableAutoSIPrefix(False)
            axis.setPen("#404040")
            axis.setTextPen("#202020")
        plot_item.getAxis("left").setWidth(62)  # stacked rows keep their data areas aligned
        # the legend in a row above the data (where pyqtgraph's unused title sits), never over it
        title = plot_item.titleLabel
        plot_item.layout.removeItem(title)
        title.hide()
        plot_item.legend = pg.LegendItem(colCount=self.legend_columns, brush=None, labelTextColor="#202020",
                                         horSpacing=16, verSpacing=-6)
        plot_item.layout.addItem(plot_item.legend, 0, 1)
        if self._rows:
            plot_item.setXLink(self._rows[0].plot_item)
        row = _Row(plot_item, y)
        self._rows.append(row)
        return row

    def set_rows(self, ys: list[tuple[str, str]], log: tuple[bool, bool] = (False, False),
                 x: tuple[str, str] | None = None) -> None:
        """Stack one row of axes per (name, unit) in ``ys``, sharing the x axis (``x``: its (name, unit),
        None: kept); removes every item. Rows are made or dropped only when their number changes."""
        self.clear()
        if x is not None:
            self._x = Axis(*x, log=log[0])
        while len(self._rows) > max(1, len(ys)):
            row = self._rows.pop()
            self.plot_widget.removeItem(row.plot_item)
            self._put_aside(row)  # kept: making a PlotItem costs tens of ms
        while len(self._rows) < len(ys):
            if self._spare_rows:
                row = self._spare_rows.pop()
                row.plot_item.show()
                self.plot_widget.addItem(row.plot_item, row=len(self._rows), col=0)
                self._rows.append(row)
            else:
                self._add_row(Axis("y"))
        for row, (name, unit) in zip(self._rows, ys):
            y = Axis(name, unit, log[1])
            if y != row.y or not row.plot_item.getAxis("left").labelText:  # a new label costs a text layout
                row.y = y
                row.plot_item.setLabel("left", y.label)
            row.plot_item.setLogMode(x=log[0], y=log[1])
        last = self._rows[-1]
        for row in self._rows:
            row.plot_item.getAxis("bottom").setStyle(showValues=row is last)
            label = self._x.label if row is last else ""
            if row.plot_item.getAxis("bottom").labelText != label:
                row.plot_item.setLabel("bottom", label or None)

    def _put_aside(self, row: _Row) -> None:
        """Keep ``row`` for reuse: hidden in the scene, outside the layout (the scene deletes it with
        itself; a PlotItem left outside any scene crashed the interpreter's exit)."""
        self.plot_widget.scene().addItem(row.plot_item)
        row.plot_item.hide()
        self._spare_rows.append(row)

    def prepare_rows(self, count: int) -> None:
        """Make rows ahead, one per pass of the event loop, until ``count`` rows exist (shown or spare).

        A new PlotItem costs tens of milliseconds; made while the window idles,
        the ``set_rows`` that needs it takes a spare one instead.
        """
        if len(self._rows) + len(self._spare_rows) >= count:
            return

        def make_one():
            if len(self._rows) + len(self._spare_rows) < count:
                row = self._add_row(Axis("y"))
                self._rows.remove(row)
                self.plot_widget.removeItem(row.plot_item)
                self._put_aside(row)
                QTimer.singleShot(0, self, make_one)

        QTimer.singleShot(0, self, make_one)

    @contextlib.contextmanager
    def rebuilding(self):
        """Set rows and items up inside this block: the plot is laid out once at its end and painted once.

        Without it each change may be painted on its own, the first paint before
        the rows are laid out again (pyqtgraph lays them out on the next pass).
        """
        self.plot_widget.setUpdatesEnabled(False)
        try:
            yield self
        finally:
            self.plot_widget.ci.layout.activate()       # the rows' geometry now, not on a later pass
            self.plot_widget.setUpdatesEnabled(True)    # one paint, of the finished plot

    @property
    def row_count(self) -> int:
        """How many rows of axes the panel shows."""
        return len(self._rows)

    def row_item(self, row: int) -> pg.PlotItem:
        """The pyqtgraph PlotItem of row ``row`` (0 at the top)."""
        return self._rows[row].plot_item

    # ------------------------------------------------------------------ setting up
    def set_y_range(self, lo: float, hi: float) -> None:
        """Show y from ``lo`` to ``hi`` (in data units, also on a log axis)."""
        if self._rows[0].y.log:
            lo, hi = np.log10(lo), np.log10(hi)
        self.plot_item.setYRange(lo, hi, padding=0)

    def set_title(self, title: str) -> None:
        """Change the title shown above the plot."""
        self._title_text = title
        self._title.setText(f"<b>{title}</b>")

    def set_axes(self, x: tuple[str, str], y: tuple[str, str], log: tuple[bool, bool] = (False, False)) -> None:
        """Label the axes with (name, unit) pairs; ``log`` makes x and/or y logarithmic (one row)."""
        self.set_rows([y], log, x)

    def set_placeholder(self, text: str) -> None:
        """Show ``text`` instead of empty axes while the panel draws nothing ("": show the axes)."""
        self._empty.setText(text)
        self._show_placeholder()

    @property
    def placeholder_shown(self) -> bool:
        """Whether the panel shows its placeholder text instead of its axes."""
        return not self._empty.isHidden()

    def _show_placeholder(self) -> None:
        empty = bool(self._empty.text()) and not any(row.items for row in self._rows)
        self._empty.setVisible(empty)
        self.plot_widget.setVisible(not empty)

    # ------------------------------------------------------------------ data
    def clear(self) -> None:
        """Remove every item of every row."""
        for row in self._rows:
            row.plot_item.clear()
            row.plot_item.legend.clear()
            row.items = []
        self._show_placeholder()

    def has_axes(self, x: tuple[str, str], y: tuple[str, str]) -> bool:
        """Whether the panel shows one row of linear axes labelled with these (name, unit) pairs (so that
        ``set_axes(x, y)`` would change nothing but remove the items)."""
        return (len(self._rows) == 1 and self._x == Axis(*x) and self._rows[0].y == Axis(*y)
                and bool(self.plot_item.getAxis("left").labelText))

    def set_items(self, items: list[Item], row: int = 0) -> None:
        """Make ``items`` the items of row ``row``, in order. Each that differs from the one shown at its
        place only in its data and name is drawn by the same pyqtgraph item, given the new data (a view
        redrawn as data come in lays out no new items); from the first that differs in kind or style on,
        the items are made anew."""
        target = self._rows[row]
        kept = 0
        while kept < min(len(items), len(target.items)) and self._update(target, kept, items[kept]):
            kept += 1
        for _item, drawn in target.items[kept:]:
            target.plot_item.removeItem(drawn)
            target.plot_item.legend.removeItem(drawn)
        del target.items[kept:]
        for item in items[kept:]:
            self._add(row, item)
        self._show_placeholder()

    def _update(self, row: _Row, index: int, item: Item) -> bool:
        """Give the pyqtgraph item at ``index`` of ``row`` the data of ``item`` if the two differ in data and
        name only; False (nothing changed) otherwise."""
        old, drawn = row.items[index]
        data = {Line: ("name", "x", "y"), HeatMap: ("name", "x", "y", "values", "label"),
                Polygon: ("name", "x", "y", "holes")}.get(type(item))
        if data is None or type(old) is not type(item) or bool(old.name) != bool(item.name):
            return False
        if any(getattr(item, f.name) != getattr(old, f.name) for f in dataclasses.fields(item) if f.name not in data):
            return False   # another style: its pen, brush or colours
        if isinstance(item, Line):
            if (item.x.size <= ANTIALIAS_MAX_POINTS) != (old.x.size <= ANTIALIAS_MAX_POINTS):
                return False
            drawn.setData(*self._drawable(item.x, item.y, row))
            label = row.plot_item.legend.getLabel(drawn) if item.legend and item.name else None
            if label is not None and item.name != old.name:
                label.setText(item.name)
        elif isinstance(item, HeatMap):
            drawn.setImage(_image_of(item), autoLevels=True)
            drawn.setRect(*_cells_rect(item))
        else:
            drawn.setPath(_outline_path(item))
        row.items[index] = (item, drawn)
        return True

    def add_line(self, name: str, x, y, color: str | None = None, width: float = 1.5,
                 dashed: bool = False, marker: str | None = None, marker_size: float = 7.0,
                 connect: bool = True, legend: bool = True, row: int = 0) -> None:
        """Add a line ``y(x)`` called ``name`` (arrays in the units of the axes) to row ``row``.

        ``marker`` puts a symbol on each point; ``connect`` False draws the symbols only.
        """
        n = sum(isinstance(item, Line) for r in self._rows for item, _ in r.items)
        self._add(row, Line(name, np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                            color or PALETTE[n % len(PALETTE)], width, dashed, marker, marker_size,
                            connect, legend))

    def add_bars(self, name: str, x, height, width: float = 0.8, colors=None, row: int = 0) -> None:
        """Add bars of ``height`` centred at ``x`` (``colors``: one per bar, optional)."""
        self._add(row, Bars(name, np.asarray(x, dtype=float), np.asarray(height, dtype=float), width,
                            PALETTE[0], None if colors is None else tuple(colors)))

    def add_band(self, name: str, x, lower, upper, color: str, alpha: float = 0.3, row: int = 0) -> None:
        """Fill the region between ``lower(x)`` and ``upper(x)``."""
        self._add(row, Band(name, np.asarray(x, dtype=float), np.asarray(lower, dtype=float),
                            np.asarray(upper, dtype=float), color, alpha))

    def add_heat_map(self, name: str, x, y, values, label: str = "", colormap: str = "viridis",
                     row: int = 0) -> None:
        """Show ``values`` (shape (len(y), len(x))) on the grid of cell centres x, y."""
        self._add(row, HeatMap(name, np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                               np.asarray(values, dtype=float), label, colormap))

    def add_polygon(self, name: str, x, y, edge: str, fill: str | None = None, alpha: float = 1.0,
                    row: int = 0, holes=()) -> None:
        """Draw the closed outline through (x, y), filled with ``fill`` (None: not), with the closed
        outlines ``holes`` (x, y) cut out of it."""
        holes = tuple((np.asarray(hx, dtype=float), np.asarray(hy, dtype=float)) for hx, hy in holes)
        self._add(row, Polygon(name, np.asarray(x, dtype=float), np.asarray(y, dtype=float), edge, fill, alpha,
                               holes=holes))

    def add_ref_line(self, name: str, value: float, vertical: bool = True, color: str = "#808080",
                     dashed: bool = True, row: int = 0) -> int:
        """A line across the row at ``value``; returns its handle for ``move_ref_line``."""
        self._add(row, RefLine(name, float(value), vertical, color, dashed))
        return len(self._rows[row].items) - 1

    def move_ref_line(self, handle: int, value: float, row: int = 0) -> None:
        """Move the reference line ``handle`` (from ``add_ref_line``) to ``value``."""
        items = self._rows[row].items
        item, drawn = items[handle]
        item = dataclasses.replace(item, value=float(value))
        items[handle] = (item, drawn)
        drawn.setValue(self._line_position(item, self._rows[row]))
        drawn.setVisible(self._line_drawable(item, self._rows[row]))

    def set_x_ticks(self, ticks: list[tuple[float, str]] | None) -> None:
        """Label the x axis at these (value, text) places; None for automatic ticks."""
        self._x = dataclasses.replace(self._x, ticks=None if ticks is None else tuple(ticks))
        self._rows[-1].plot_item.getAxis("bottom").setTicks(None if ticks is None else [ticks])

    def curves(self) -> list[CurveData]:
        """The lines and bars plotted, in the units shown, in the order added."""
        found = []
        for row in self._rows:
            for item, _ in row.items:
                if isinstance(item, Line):
                    found.append(CurveData(item.name, item.x, item.y, row.y.unit))
                elif isinstance(item, Bars):
                    found.append(CurveData(item.name, item.x, item.height, row.y.unit))
        return found

    def items(self, row: int = 0) -> list[Item]:
        """The figure items of row ``row``, in the order added."""
        return [item for item, _ in self._rows[row].items]

    def _add(self, row: int, item: Item) -> None:
        target = self._rows[row]
        drawn = self._draw(target, item)
        target.plot_item.addItem(drawn)
        if item.legend and item.name and isinstance(item, Line):
            target.plot_item.legend.addItem(drawn, item.name)
        target.items.append((item, drawn))
        if len(target.items) == 1:
            self._show_placeholder()

    def _draw(self, row: _Row, item: Item):
        """The pyqtgraph item that shows ``item`` on ``row``."""
        style = Qt.PenStyle.DashLine if getattr(item, "dashed", False) else Qt.PenStyle.SolidLine
        if isinstance(item, Line):
            x, y = self._drawable(item.x, item.y, row)
            pen = pg.mkPen(item.color, width=item.width, style=style) if item.connect else None
            symbols = {} if item.marker is None else {
                "symbol": item.marker, "symbolSize": item.marker_size, "symbolBrush": item.color,
                "symbolPen": pg.mkPen(item.color, width=1)}
            return pg.PlotDataItem(x, y, pen=pen, connect="finite", antialias=x.size <= ANTIALIAS_MAX_POINTS,
                                   autoDownsampleFactor=DOWNSAMPLE_FACTOR, **symbols)
        if isinstance(item, Bars):
            brushes = [pg.mkBrush(c) for c in item.colors] if item.colors is not None else None
            return pg.BarGraphItem(x=item.x, height=item.height, width=item.width, brush=item.color,
                                   brushes=brushes)
        if isinstance(item, Band):
            lower, upper = pg.PlotCurveItem(item.x, item.lower), pg.PlotCurveItem(item.x, item.upper)
            colour = pg.mkColor(item.color)
            colour.setAlphaF(item.alpha)
            return pg.FillBetweenItem(lower, upper, brush=pg.mkBrush(colour))
        if isinstance(item, Polygon):
            shape = QGraphicsPathItem(_outline_path(item))
            shape.setPen(pg.mkPen(item.edge, width=item.width))
            if item.fill is not None:
                fill = pg.mkColor(item.fill)
                fill.setAlphaF(item.alpha)
                shape.setBrush(pg.mkBrush(fill))
            return shape
        if isinstance(item, HeatMap):
            image = pg.ImageItem(_image_of(item))
            image.setColorMap(pg.colormap.get(item.colormap))
            image.setRect(*_cells_rect(item))
            return image
        line = pg.InfiniteLine(pos=self._line_position(item, row), angle=90 if item.vertical else 0,
                               pen=pg.mkPen(item.color, style=Qt.PenStyle.DotLine if item.dashed else style))
        line.setVisible(self._line_drawable(item, row))
        return line

    def _line_position(self, item: "RefLine", row: _Row) -> float:
        """Where a reference line lies in the view: pyqtgraph's log axes place items at log10 of the value."""
        log = self._x.log if item.vertical else row.y.log
        if not log:
            return item.value
        return math.log10(item.value) if item.value > 0.0 else 0.0

    def _line_drawable(self, item: "RefLine", row: _Row) -> bool:
        """A line at a value a log axis cannot show (≤ 0) is hidden, as a curve's point there is."""
        return not (self._x.log if item.vertical else row.y.log) or item.value > 0.0

    def _drawable(self, x: np.ndarray, y: np.ndarray, row: _Row):
        """The points a log axis can draw (others become gaps), finite or not."""
        keep = np.ones(x.shape, dtype=bool)
        if self._x.log:
            keep &= ~(x <= 0)
        if row.y.log:
            keep &= ~(y <= 0)
        if keep.all():
            return x, y
        return np.where(keep, x, np.nan), np.where(keep, y, np.nan)

    # ------------------------------------------------------------------ the figure
    def figure(self) -> Figure:
        """What the panel shows as a figure description: its items, axes and the ranges in view."""
        for row in self._rows:  # pyqtgraph fits a view to new data only when it next paints
            row.plot_item.getViewBox().updateAutoRange()
        x_range = self.plot_item.viewRange()[0]
        x = dataclasses.replace(self._x, limits=self._limits(x_range, self._x.log),
                                inverted=self.plot_item.getViewBox().xInverted())
        panels = tuple(Panel(dataclasses.replace(row.y, limits=self._limits(row.plot_item.viewRange()[1],
                                                                            row.y.log)),
                             tuple(item for item, _ in row.items),
                             equal_aspect=row.plot_item.getViewBox().state["aspectLocked"] is not False)
                       for row in self._rows)
        return Figure(self._title_text, x, panels)

    @staticmethod
    def _limits(view: list[float], log: bool) -> tuple[float, float]:
        lo, hi = (float(v) for v in view)
        return (10.0 ** lo, 10.0 ** hi) if log else (lo, hi)

    # ------------------------------------------------------------------ export
    def ask_export(self) -> None:
        """Ask for a file name and export to it in the background (the suffix picks the format)."""
        path, chosen = QFileDialog.getSaveFileName(self, "Export plot", "", _FILTERS)
        if path:
            if not Path(path).suffix:
                path += "." + chosen.split("*.")[1].rstrip(")")
            self.export_in_background(path)

    def ask_export_style(self) -> None:
        """Let the user choose the size, resolution and font size of report figures."""
        dialog = ExportStyleDialog(export_style(), self)
        dialog.accepted.connect(lambda: set_export_style(dialog.form.value))
        dialog.open()

    def _writer(self, path: str | Path, style: ExportStyle | None):
        """The function and arguments that write the plot to ``path`` (checked here, run anywhere)."""
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return write_csv, {"path": path, "curves": self.curves(), "x_label": (self._x.name, self._x.unit)}
        if suffix in (".png", ".svg", ".pdf"):
            return write_figure, {"path": path, "figure": self.figure(), "style": style or export_style()}
        raise InputError(f"cannot export to {Path(path).name}: use .png, .svg, .pdf or .csv")

    def export(self, path: str | Path, style: ExportStyle | None = None) -> bool:
        """Write the plot to ``path`` now: .png, .svg, .pdf (report figure in ``style``, default the
        chosen one) or .csv (data). True on success; on failure emits ``exportFailed`` and returns False."""
        try:
            write, arguments = self._writer(path, style)
            write(**arguments)
        except (InputError, OSError) as exc:
            self.exportFailed.emit(f"Export to {path} failed: {exc}")
            return False
        self.exported.emit(str(path))
        return True

    def export_in_background(self, path: str | Path, style: ExportStyle | None = None) -> None:
        """As ``export``, off the GUI thread; ``exported`` or ``exportFailed`` says how it went."""
        try:
            write, arguments = self._writer(path, style)
        except InputError as exc:
            self.exportFailed.emit(f"Export to {path} failed: {exc}")
            return

        def run():
            try:
                write(**arguments)
            except OSError as exc:  # a folder or disk the user chose: their problem to solve, in words
                raise InputError(str(exc)) from exc
            return str(path)

        self.export_runner.submit(run)


class ExportStyleDialog(QDialog):
    """Edits an ExportStyle (``form.value`` once accepted)."""

    def __init__(self, style: ExportStyle, parent: QWidget | None = None):
        super().__init__(parent, windowTitle="Report figures")
        self.form = ParamForm(style)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(QLabel("Size, resolution and lettering of exported PNG, SVG and PDF figures "
                                "(independent of the window's size)."))
        layout.addWidget(self.form)
        layout.addWidget(buttons)
