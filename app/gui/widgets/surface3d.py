"""The ride-index surface R(τ1, τ2) in 3-D (paper Figs. 23, 25), drawn with pyqtgraph.opengl.

The surface is shaded by W with a colour scale beside it; the reference (passive) plane W = W_ref is
semi-transparent; their intersection, the boundary curve, is drawn on the surface and projected onto the
floor. pyqtgraph's GL axes carry no numbers, so the box's three axes are drawn here with ticks, tick
labels and titles with units. The data live in a unit box (τ1 and τ2 across 0..BOX, W across 0..HEIGHT)
so that any grid and any range of W look alike. Drag to rotate, wheel to zoom, ``reset_view()`` for the
first view; a click picks the nearest grid point (``pointPicked(i, j)``: the row of τ1, the column of τ2).
``export_png`` renders the view off screen at a chosen size.

Redrawn often. A running study shows more cases every second or so, and under software GL each new
GL item costs its buffers and each text item its own painter: the surface, the plane, the boundary lines,
the axes and their labels are made once and updated in place (``set_surface``); the axes' lines, labels
and colour scale only when the grids, the range of W or the title changed. The first picture of a
process compiles the shaders and the text painter's engine: ``warm_up()`` draws one off screen in two
event-loop turns, so that a study's first surface does not pay for them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyqtgraph as pg
import pyqtgraph.opengl as gl
from pyqtgraph.opengl.GLGraphicsItem import GLGraphicsItem
from PySide6.QtCore import QCoreApplication, QRectF, Qt, QTimer, Signal
from PySide6.QtGui import QColor, QFont, QImage, QMatrix4x4, QPainter, QVector3D

from core.errors import InputError

BOX = 10.0
"""Length of the τ1 and τ2 sides of the drawing box [GL units]."""
HEIGHT = 6.0
"""Height of the W side of the drawing box [GL units]."""
PICK_RADIUS_PX = 20.0
"""A click picks the nearest grid point within this many pixels."""
_COLORMAP = "viridis"

# pyqtgraph.opengl compiles each shader once per process, in the first GL context: every GL widget must
# share that context's objects (a second window's surface would otherwise draw nothing). Qt takes this
# only before the QApplication exists, so the GUI imports this module before creating it.
if QCoreApplication.instance() is None:
    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
_INK = (0.13, 0.13, 0.13, 1.0)
_GLYPHS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ abcdefghijklmnopqrstuvwxyz 0123456789 .,:;+-=±()[]/%τ"
"""The characters the axes' labels and titles are made of (warm_up draws them once)."""


def nice_ticks(lo: float, hi: float, count: int = 5) -> np.ndarray:
    """About ``count`` round tick values covering [lo, hi] (steps of 1, 2 or 5 times a power of ten)."""
    if not hi > lo:
        return np.array([lo])
    raw = (hi - lo) / max(1, count - 1)
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw * 0.999)
    first = math.ceil(lo / step - 1e-9) * step
    return np.arange(first, hi + step * 1e-6, step)


class _Labels(GLGraphicsItem):
    """Texts at points of the box, drawn with one painter (a GLTextItem begins and ends one per text)."""

    def __init__(self):
        super().__init__()
        self.setGLOptions("additive")
        self._texts: list = []   # (pos (3,) [GL units], text, QFont)

    def set_texts(self, texts: list) -> None:
        """Show ``texts``: (pos, text, QFont) each, the text's bottom left at pos."""
        self._texts = list(texts)
        self.update()

    @property
    def texts(self) -> list[str]:
        """The texts shown."""
        return [text for _pos, text, _font in self._texts]

    def paint(self):
        if not self._texts:
            return
        self.setupGLState()
        rect = QRectF(self.view().rect())
        to_viewport = QMatrix4x4()
        to_viewport.viewport(rect.left(), rect.bottom(), rect.width(), -rect.height())
        project = to_viewport * self.mvpMatrix()
        painter = QPainter(self.view())
        painter.setPen(QColor(30, 30, 30))
        painter.setRenderHints(QPainter.RenderHint.Antialiasing | QPainter.RenderHint.TextAntialiasing)
        for pos, text, font in self._texts:
            painter.setFont(font)
            painter.drawText(project.map(QVector3D(*pos)).toPointF(), text)
        painter.end()


class SurfaceView(gl.GLViewWidget):
    """R over (τ1, τ2) with the reference plane, the boundary and labelled axes."""

    pointPicked = Signal(int, int)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setBackgroundColor("w")
        self.setMinimumSize(320, 240)
        self._grid = None            # (tau1 [ms] (m,), tau2 [ms] (n,), R (m, n), W_ref)
        self._z_range = (0.0, 1.0)
        self._frame_key = None       # what the axes, their labels and the colour scale show now
        self._warmed = False         # whether a picture was drawn (shaders and text painter ready)
        self._showing_dummy = False  # warm_up's surface is set, between its two turns
        self._press = None
        self._font, self._title_font = QFont("DejaVu Sans", 9), QFont("DejaVu Sans", 10)
        # made once and updated in place: (re)making GL items is what a redraw would cost most
        self._faces = self._add(gl.GLSurfacePlotItem(shader=None, smooth=False, glOptions="opaque"))
        self._wire = self._add(gl.GLSurfacePlotItem(drawFaces=False, drawEdges=True,
                                                    edgeColor=(0.15, 0.15, 0.15, 0.35), glOptions="translucent"))
        self._plane = self._add(gl.GLSurfacePlotItem(color=(0.55, 0.55, 0.6, 0.35), shader=None,
                                                     glOptions="translucent"))
        self._boundary_top = self._add(gl.GLLinePlotItem(mode="lines", color=(0.85, 0.1, 0.1, 1.0), width=3.0,
                                                         antialias=True))
        self._boundary_floor = self._add(gl.GLLinePlotItem(mode="lines", color=(0.85, 0.1, 0.1, 0.8), width=2.0,
                                                           antialias=True))
        self._labels = self._add(_Labels())
        self._axes = self._add(gl.GLLinePlotItem(mode="lines", color=_INK, width=1.0, antialias=True))
        self._scale = self._add(gl.GLGradientLegendItem(pos=(12, 30), size=(14, 140),
                                                        gradient=pg.colormap.get(_COLORMAP), fontColor=(30, 30, 30)))
        self._marker = self._add(gl.GLScatterPlotItem(size=12.0, color=(1.0, 0.45, 0.0, 1.0)))
        self.reset_view()

    @property
    def gl_items(self) -> tuple:
        """The GL items that draw the view (the same objects for as long as the view lives)."""
        return (self._faces, self._wire, self._plane, self._boundary_top, self._boundary_floor, self._labels,
                self._axes, self._scale, self._marker)

    # ------------------------------------------------------------------ data
    @property
    def has_data(self) -> bool:
        """Whether a surface is shown (warm_up's dummy is not one)."""
        return self._grid is not None and not self._showing_dummy

    def clear_surface(self) -> None:
        """Show nothing (the axes go too)."""
        for item in self.gl_items:
            item.setVisible(False)
        self._frame_key = None
        self._grid = None

    def set_surface(self, tau1_ms: np.ndarray, tau2_ms: np.ndarray, R: np.ndarray, W_ref: float,
                    boundary_ms: np.ndarray, title: str = "") -> None:
        """Show R (m, n) over the grids tau1_ms (m,) and tau2_ms (n,) [ms], the plane W = W_ref and the
        boundary segments (k, 4) [τ1a, τ2a, τ1b, τ2b] [ms]; NaN cells (cases not run yet) are left out.
        The point marked (``mark``) is unmarked."""
        self._warmed, self._showing_dummy = True, False   # a warm-up half-way must not draw over these
        self._show(tau1_ms, tau2_ms, R, W_ref, boundary_ms, title)

    def _show(self, tau1_ms, tau2_ms, R, W_ref: float, boundary_ms: np.ndarray, title: str) -> None:
        tau1_ms, tau2_ms, R = np.asarray(tau1_ms, float), np.asarray(tau2_ms, float), np.asarray(R, float)
        finite = R[np.isfinite(R)]
        if finite.size == 0 or tau1_ms.size < 2 or tau2_ms.size < 2:
            self.clear_surface()
            return
        values = np.append(finite, W_ref) if math.isfinite(W_ref) else finite
        lo, hi = float(values.min()), float(values.max())
        pad = 0.05 * (hi - lo) if hi > lo else 0.05 * max(abs(hi), 1.0)
        self._z_range = (lo - pad, hi + pad)
        self._grid = (tau1_ms, tau2_ms, R, W_ref)
        x, y = self._x(tau1_ms), self._y(tau2_ms)
        z = self._z(np.where(np.isfinite(R), R, np.nan))
        colours = pg.colormap.get(_COLORMAP).map((R - lo) / (hi - lo) if hi > lo else np.zeros_like(R),
                                                 mode="float")
        colours[~np.isfinite(R)] = (0.0, 0.0, 0.0, 0.0)
        self._faces.setData(x=x, y=y, z=np.nan_to_num(z, nan=self._z(lo)), colors=colours.reshape(-1, 4))
        self._wire.setData(x=x, y=y, z=_wire_z(z))
        for item in (self._faces, self._wire):
            item.setVisible(True)
        reference = math.isfinite(W_ref)
        if reference:
            self._plane.setData(x=x, y=y, z=np.full((x.size, y.size), self._z(W_ref)))
        self._plane.setVisible(reference)
        crossing = reference and boundary_ms.size > 0
        if crossing:
            self._boundary_top.setData(pos=self._boundary_points(boundary_ms, self._z(W_ref)))
            self._boundary_floor.setData(pos=self._boundary_points(boundary_ms, 0.0))
        for item in (self._boundary_top, self._boundary_floor):
            item.setVisible(crossing)
        key = (tuple(tau1_ms), tuple(tau2_ms), self._z_range, lo, hi, title)
        if key != self._frame_key:
            self._frame_key = key
            self._set_axes(tau1_ms, tau2_ms, title)
            self._set_colour_scale(lo, hi)
        for item in (self._labels, self._axes, self._scale):
            item.setVisible(True)
        self._marker.setVisible(False)

    @property
    def label_texts(self) -> list[str]:
        """The texts on the axes (tick labels, titles) as drawn now."""
        return self._labels.texts if self._labels.visible() else []

    def _add(self, item):
        item.setVisible(False)   # shown once it has data
        self.addItem(item)
        return item

    def _x(self, tau1_ms):
        t = self._grid[0]
        return (np.asarray(tau1_ms, float) - t[0]) / (t[-1] - t[0]) * BOX

    def _y(self, tau2_ms):
        t = self._grid[1]
        return (np.asarray(tau2_ms, float) - t[0]) / (t[-1] - t[0]) * BOX

    def _z(self, w):
        lo, hi = self._z_range
        return (np.asarray(w, float) - lo) / (hi - lo) * HEIGHT

    def _boundary_points(self, segments_ms: np.ndarray, z: float) -> np.ndarray:
        points = np.empty((2 * len(segments_ms), 3))
        points[0::2, 0], points[0::2, 1] = self._x(segments_ms[:, 0]), self._y(segments_ms[:, 1])
        points[1::2, 0], points[1::2, 1] = self._x(segments_ms[:, 2]), self._y(segments_ms[:, 3])
        points[:, 2] = z + 0.02  # just above what it lies on, so the depth test keeps it visible
        return points

    def _set_axes(self, tau1_ms, tau2_ms, title: str) -> None:
        """The three axes along the box's edges with ticks, tick labels and titles with units."""
        font, big = self._font, self._title_font
        lines = [((0, 0, 0), (BOX, 0, 0)), ((0, 0, 0), (0, BOX, 0)), ((0, BOX, 0), (0, BOX, HEIGHT)),
                 ((BOX, 0, 0), (BOX, BOX, 0)), ((0, BOX, 0), (BOX, BOX, 0))]
        texts = []
        tick = 0.25
        for value in nice_ticks(tau1_ms[0], tau1_ms[-1]):
            x = float(self._x(value))
            lines.append(((x, 0, 0), (x, -tick, 0)))
            texts.append(((x, -3 * tick, 0), f"{value:g}", font))
        for value in nice_ticks(tau2_ms[0], tau2_ms[-1]):
            y = float(self._y(value))
            lines.append(((0, y, 0), (-tick, y, 0)))
            texts.append(((-4 * tick, y, 0), f"{value:g}", font))
        for value in nice_ticks(*self._z_range):
            z = float(self._z(value))
            lines.append(((0, BOX, z), (-tick, BOX + tick, z)))
            texts.append(((-4 * tick, BOX + 2 * tick, z), f"{value:.3g}", font))
        texts.append(((BOX / 2, -7 * tick, 0), "τ1 [ms]", big))
        texts.append(((-9 * tick, BOX / 2, 0), "τ2 [ms]", big))
        texts.append(((-3 * tick, BOX + 3 * tick, HEIGHT + 0.6), "W [-]", big))
        if title:
            texts.append(((0, BOX, HEIGHT + 1.5), title, big))
        self._labels.set_texts(texts)
        self._axes.setData(pos=np.array([p for segment in lines for p in segment], dtype=float))

    def _set_colour_scale(self, lo: float, hi: float) -> None:
        ticks = nice_ticks(lo, hi, 4)
        labels = {f"{t:.3g}": float((t - lo) / (hi - lo)) for t in ticks} if hi > lo else {f"{lo:.3g}": 0.0}
        self._scale.setData(labels=labels)

    def warm_up(self) -> None:
        """Draw a small dummy surface off screen in two event-loop turns (the shaded items and lines, then
        the texts), so that the first real picture does not compile the shaders and start the text
        painter in one long turn. Nothing once the view has been shown or has data."""
        if self._warmed:
            return
        if not self._showing_dummy:
            if self.isVisible() or self.has_data:
                self._warmed = True
                return
            grid = np.array([0.0, 1.0])
            self._show(grid, grid, np.array([[0.0, 1.0], [1.0, 2.0]]), 1.0, np.array([[0.5, 0.0, 0.0, 0.5]]),
                       "warm-up")
            self._showing_dummy = True
            for item in (self._labels, self._scale):
                item.setVisible(False)
            self.grabFramebuffer()
            QTimer.singleShot(0, self, self.warm_up)
            return
        self._warmed, self._showing_dummy = True, False
        if not self.isVisible():
            # every glyph the labels use, in both fonts: a glyph is rasterised and uploaded on first use
            self._labels.set_texts([((0.0, 0.0, 0.0), _GLYPHS, font) for font in (self._font, self._title_font)])
            self._scale.setData(labels={_GLYPHS: 0.5})
            for item in (self._labels, self._scale):
                item.setVisible(True)
            self.grabFramebuffer()
        self.clear_surface()

    def showEvent(self, event):
        if self._showing_dummy:   # shown between warm_up's turns: its dummy surface is not to be seen
            self._showing_dummy = False
            self.clear_surface()
        self._warmed = True       # drawn on screen from now on: a warm-up would add nothing
        super().showEvent(event)

    # ------------------------------------------------------------------ view
    def reset_view(self) -> None:
        """The first view: from the side of low delays, looking at the box from above (about Fig. 23's)."""
        self.setCameraPosition(pos=pg.Vector(BOX / 2, BOX / 2, HEIGHT / 2), distance=24.0, elevation=28.0,
                               azimuth=-135.0)

    # ------------------------------------------------------------------ picking
    def screen_points(self) -> np.ndarray:
        """The grid points' positions on the widget (m, n, 2) [logical pixels] as drawn now."""
        tau1, tau2, R, _ = self._grid
        x, y = np.meshgrid(self._x(tau1), self._y(tau2), indexing="ij")
        z = np.nan_to_num(self._z(R), nan=0.0)
        w, h = self.width(), self.height()
        matrix = self.projectionMatrix((0, 0, w, h), (0, 0, w, h)) * self.viewMatrix()
        m = np.array(matrix.data(), dtype=float).reshape(4, 4).T   # Qt stores it column by column
        clip = np.stack([x, y, z, np.ones_like(x)], axis=-1) @ m.T
        ndc = clip[..., :2] / clip[..., 3:4]
        return np.stack([(ndc[..., 0] + 1.0) / 2.0 * w, (1.0 - ndc[..., 1]) / 2.0 * h], axis=-1)

    def pick(self, px: float, py: float) -> tuple[int, int] | None:
        """The grid point (i, j) nearest to the widget position (px, py), within PICK_RADIUS_PX."""
        if not self.has_data:
            return None
        distance = np.hypot(*(self.screen_points() - np.array([px, py])).transpose(2, 0, 1))
        i, j = np.unravel_index(int(np.argmin(distance)), distance.shape)
        return (int(i), int(j)) if distance[i, j] <= PICK_RADIUS_PX else None

    def mark(self, i: int, j: int) -> None:
        """Mark the grid point (i, j) on the surface."""
        tau1, tau2, R, _ = self._grid
        z = float(self._z(R[i, j])) if math.isfinite(R[i, j]) else 0.0
        self._marker.setData(pos=np.array([[float(self._x(tau1[i])), float(self._y(tau2[j])), z + 0.05]]))
        self._marker.setVisible(True)

    def mousePressEvent(self, event):
        self._press = event.position()
        super().mousePressEvent(event)

    def mouseReleaseEvent(self, event):
        super().mouseReleaseEvent(event)
        moved = self._press is None or (event.position() - self._press).manhattanLength() > 4
        if event.button() == Qt.MouseButton.LeftButton and not moved:
            found = self.pick(event.position().x(), event.position().y())
            if found is not None:
                self.mark(*found)
                self.pointPicked.emit(*found)

    # ------------------------------------------------------------------ export
    def render_image(self, width: int, height: int) -> QImage:
        """The view drawn at width × height pixels (the widget's framebuffer at that size, then back to
        its own: the picture is drawn at the size asked for, not scaled from the window)."""
        if not (16 <= width <= 8000 and 16 <= height <= 8000):
            raise InputError(f"picture size {width} × {height} px: each side must be 16 to 8000 px")
        size, ratio = self.size(), self.devicePixelRatioF()
        self.resize(round(width / ratio), round(height / ratio))
        try:
            return self.grabFramebuffer()
        finally:
            self.resize(size)

    def export_png(self, path: str | Path, width: int, height: int) -> None:
        """Write the view as a PNG of width × height pixels (InputError/OSError say why not)."""
        if Path(path).suffix.lower() != ".png":
            raise InputError(f"the 3-D view exports as PNG, not {Path(path).suffix or 'no suffix'}")
        if not self.has_data:
            raise InputError("the surface has nothing to export yet")
        if not self.render_image(width, height).save(str(path), "PNG"):
            raise OSError(f"cannot write {path}")


def _wire_z(z: np.ndarray) -> np.ndarray:
    """The wire grid's heights: a hair above the surface (NaN cells sink out of sight)."""
    return np.nan_to_num(z, nan=-1.0) + 0.01
