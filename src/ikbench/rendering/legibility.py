"""Can a reader read a figure? Its drawn texts, their overlaps and the ones the figure edge cuts.

:func:`drawn_texts` draws a figure once (Agg, at its own size: the print size for the report's
figures) and returns every text artist matplotlib actually drew (titles, axis labels, tick
labels, offset texts, legend texts, annotations, 3-D axis texts) with its box in points from the
figure's lower-left corner, as the reader sees it: a rotated text is the rotated rectangle
(its unrotated width and height turned by its angle about the centre of its drawn box), not the
larger axis-aligned box around it. :func:`problems` lists each pair of texts printed over each
other (the rectangles intersect by more than ``tolerance_pt``; matplotlib's
``Path.intersects_path`` tests the shrunk rectangles) and each text the figure edge cuts.
:func:`overlong_axis_labels` lists the axis labels longer than the side of the panel they name
(a label that runs past its panel reads as its neighbour's).

Hand-written only in collecting the texts: matplotlib draws tick labels of ticks outside the
view, invisible artists and empty strings nowhere, and only the draw knows which it drew, so
:meth:`matplotlib.text.Text.draw` is wrapped for the one draw to record them.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.path import Path
from matplotlib.text import Text

__all__ = [
    "DrawnText",
    "Problem",
    "drawn_texts",
    "problems",
    "overlong_axis_labels",
    "TOLERANCE_PT",
]

TOLERANCE_PT = 0.5  # boxes may touch or overlap by less than this (glyph boxes carry padding)


@dataclass(frozen=True)
class DrawnText:
    """One drawn text: its string, where it sits (a short description of its owner) and its
    rectangle's corners (4 x 2, points from the figure's lower-left corner)."""

    text: str
    owner: str
    corners: np.ndarray

    def __str__(self) -> str:
        return f"{self.text!r} ({self.owner})"

    def shrunk(self, by: float) -> Path:
        """The rectangle moved inwards by `by` points on every side, as a closed Path."""
        centre = self.corners.mean(axis=0)
        u = self.corners[1] - self.corners[0]
        v = self.corners[3] - self.corners[0]
        w, h = np.linalg.norm(u), np.linalg.norm(v)
        u_hat = u / w if w else np.array([1.0, 0.0])
        v_hat = v / h if h else np.array([0.0, 1.0])
        hw, hh = max(w / 2 - by, 0.0), max(h / 2 - by, 0.0)
        corners = [centre + sx * hw * u_hat + sy * hh * v_hat
                   for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]  # fmt: skip
        return Path(np.vstack([corners, corners[:1]]), closed=True)


@dataclass(frozen=True)
class Problem:
    """A pair of texts printed over each other (``other`` set) or a text the edge cuts."""

    first: DrawnText
    other: DrawnText | None = None

    def __str__(self) -> str:
        if self.other is None:
            return f"{self.first} is cut by the figure edge"
        return f"{self.first} overlaps {self.other}"


@contextmanager
def _recording() -> Iterator[list[Text]]:
    drawn: list[Text] = []
    original = Text.draw

    def draw(self, renderer):
        if self.get_visible() and self.get_text().strip():
            drawn.append(self)
        return original(self, renderer)

    Text.draw = draw
    try:
        yield drawn
    finally:
        Text.draw = original


def _owners(fig) -> dict[int, str]:
    """id(text) -> 'axes <i> <title>' for every text under one of the figure's axes."""
    owners = {}
    for index, axes in enumerate(fig.axes):
        title = axes.get_title() or axes.get_title("left") or ""
        name = f"axes {index}" + (f" {title!r}" if title else "")
        for text in axes.findobj(Text):
            owners.setdefault(id(text), name)
    return owners


def _corners(text: Text, renderer, scale: float) -> np.ndarray:
    box = text.get_window_extent(renderer)
    angle = text.get_rotation() % 180.0
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    if angle % 90.0:  # the unrotated size, turned by the angle about the drawn box's centre
        rotation = text.get_rotation()
        text.set_rotation(0.0)
        flat = text.get_window_extent(renderer)
        text.set_rotation(rotation)
        w, h = flat.width, flat.height
    elif angle:
        w, h = box.height, box.width
    else:
        w, h = box.width, box.height
    theta = math.radians(angle)
    u = np.array([math.cos(theta), math.sin(theta)]) * w / 2
    v = np.array([-math.sin(theta), math.cos(theta)]) * h / 2
    centre = np.array([cx, cy])
    corners = [centre - u - v, centre + u - v, centre + u + v, centre - u + v]
    return np.array(corners) * scale


def drawn_texts(fig) -> list[DrawnText]:
    """Every text the figure draws at its own size (module docstring), in drawing order."""
    canvas = FigureCanvasAgg(fig)  # whatever canvas the figure had (a closed one has none)
    with _recording() as drawn:
        canvas.draw()
    renderer = canvas.get_renderer()
    scale = 72.0 / fig.dpi
    owners = _owners(fig)
    out, seen = [], set()
    for text in drawn:
        if id(text) in seen:
            continue
        seen.add(id(text))
        owner = owners.get(id(text), "figure")
        out.append(DrawnText(text.get_text(), owner, _corners(text, renderer, scale)))
    return out


def problems(fig, tolerance_pt: float = TOLERANCE_PT) -> list[Problem]:
    """Each pair of drawn texts printed over each other and each text the figure edge cuts. A
    negative tolerance_pt is a gap required instead: texts closer than -tolerance_pt count."""
    texts = drawn_texts(fig)
    width, height = (float(x) * 72.0 for x in fig.get_size_inches())
    found = []
    for t in texts:
        lo, hi = t.corners.min(axis=0), t.corners.max(axis=0)
        past = hi - np.array([width, height])
        if (lo < -tolerance_pt).any() or (past > tolerance_pt).any():
            found.append(Problem(t))
    paths = [t.shrunk(tolerance_pt / 2) for t in texts]
    boxes = [(t.corners.min(axis=0), t.corners.max(axis=0)) for t in texts]
    slack = max(-tolerance_pt, 0.0)
    for i in range(len(texts)):
        for j in range(i + 1, len(texts)):
            (lo_i, hi_i), (lo_j, hi_j) = boxes[i], boxes[j]
            if (lo_i - hi_j > slack).any() or (lo_j - hi_i > slack).any():
                continue  # the axis-aligned boxes are apart: so are the rectangles
            if paths[i].intersects_path(paths[j], filled=True):
                found.append(Problem(texts[i], texts[j]))
    return found


def overlong_axis_labels(fig, tolerance_pt: float = TOLERANCE_PT) -> list[str]:
    """'<label> (axes <i>)' of each drawn x label wider than its axes and y label taller than
    its axes (points, as drawn at the figure's size)."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    found = []
    for index, axes in enumerate(fig.axes):
        box = axes.get_window_extent(renderer)
        for label, side, room in ((axes.xaxis.label, "width", box.width),
                                  (axes.yaxis.label, "height", box.height)):  # fmt: skip
            if not (label.get_visible() and label.get_text().strip()):
                continue
            extent = getattr(label.get_window_extent(renderer), side)
            if extent > room + tolerance_pt * fig.dpi / 72.0:
                found.append(f"{label.get_text()!r} (axes {index})")
    return found
