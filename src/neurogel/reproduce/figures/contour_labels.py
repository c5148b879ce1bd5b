"""Contour labels set along their lines where no other line, marker or text crosses them.

Matplotlib's automatic placement picks a spot on each line before the axes have their final
scale and size, and does not look at the other artists: on a log axis labelled before the
scale is set, the gaps it cuts fall where the line is not, and a label may sit on another
line.  Here the labels are placed once the figure is laid out (:func:`label_contours`, called
last), in display coordinates: along each contour line the candidate spots are those where the
line is straight over the label's width and the label lies inside the axes; a spot is free
when no segment of another line (other levels, other contour sets, boundaries, dose paths)
and no marker touches the label's box, turned along the line; no spot covers a text already
placed.  Each
level gets a label at its freest spot nearest the middle of a line, and a second one, free, on
another line long enough to carry one; matplotlib then cuts the gap and turns the text
(``clabel`` with these spots, ``inline=True``).  Where no spot of a level is free (a crowded
corner of the plane), its label sits on a light ground of its own above the lines, so that
no line prints over it; a level whose lines inside the axes are all shorter than its label
(less than :data:`CARRY` times as long), or have no spot left clear of the other labels, has
it upright beside its line.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.contour import ContourSet
from matplotlib.font_manager import FontProperties

from ...plotting import _renderer

__all__ = ["BESIDE", "CARRY", "Labelling", "label_contours", "label_box_hits", "contour_polylines"]

#: Free margin kept around a label's box, in pixels.
PAD = 1.5
#: Labels per level at most.
PER_LEVEL = 2
#: A line carries its label inline when it is this many times as long as the label.
CARRY = 1.5
#: The ``gid`` of a label set beside a line too short to carry it.
BESIDE = "contour label beside its line"


@dataclass(frozen=True)
class Labelling:
    """A contour set to label, with the format of its labels (``"%g um/h"``)."""

    contours: ContourSet
    fmt: str
    fontsize: float = 6.0


def contour_polylines(ax: Axes, cs: ContourSet) -> list[tuple[int, np.ndarray]]:
    """The lines of ``cs`` in display coordinates, each with the index of its level."""
    out = []
    for i, path in enumerate(cs.get_paths()):
        for poly in path.to_polygons(closed_only=False):
            if len(poly) > 1:
                out.append((i, ax.transData.transform(poly)))
    return out


def _obstacles(ax: Axes, skip: ContourSet | None = None) -> tuple[list[np.ndarray], np.ndarray]:
    """Every line of ``ax`` but those of ``skip`` as display polylines, and the markers as
    ``(x, y, radius)`` rows."""
    lines: list[np.ndarray] = []
    markers: list[tuple[float, float, float]] = []
    px = ax.figure.dpi / 72.0
    for artist in ax.collections:
        if isinstance(artist, ContourSet) and artist is not skip:
            lines += [p for _, p in contour_polylines(ax, artist)]
    for line in ax.lines:
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.column_stack(line.get_data()).astype(float))
        if line.get_linestyle() not in ("None", "", " ") and len(xy) > 1:
            lines.append(xy)
        if line.get_marker() not in ("None", "", " ", None):
            r = 0.5 * line.get_markersize() * px + line.get_markeredgewidth() * px
            markers += [(x, y, r) for x, y in xy]
    return lines, np.array(markers, dtype=float).reshape(-1, 3)


def _segments(polylines: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of all segments of ``polylines``."""
    if not polylines:
        return np.empty((0, 2)), np.empty((0, 2))
    return (np.concatenate([p[:-1] for p in polylines]),
            np.concatenate([p[1:] for p in polylines]))


def _box_segments(box: Any) -> tuple[np.ndarray, np.ndarray]:
    """The four edges of an axis-aligned display box (a text already placed)."""
    c = np.array([[box.x0, box.y0], [box.x1, box.y0], [box.x1, box.y1], [box.x0, box.y1]])
    return c, np.roll(c, -1, axis=0)


def _count_hits(centre: np.ndarray, angle: float, half: np.ndarray, a: np.ndarray,
                b: np.ndarray, markers: np.ndarray) -> int:
    """How many segments ``a -> b`` and markers touch the box of half-sizes ``half`` centred
    on ``centre`` and turned by ``angle`` (Liang-Barsky clipping in the box's frame)."""
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, s], [-s, c]])
    hits = 0
    if len(a):
        p0, p1 = (a - centre) @ rot.T, (b - centre) @ rot.T
        d = p1 - p0
        t0, t1 = np.zeros(len(d)), np.ones(len(d))
        ok = np.ones(len(d), dtype=bool)
        for k in (0, 1):
            for p, q in ((-d[:, k], p0[:, k] + half[k]), (d[:, k], half[k] - p0[:, k])):
                ok &= ~((p == 0) & (q < 0))
                with np.errstate(divide="ignore", invalid="ignore"):
                    r = q / p
                t0 = np.where(p < 0, np.maximum(t0, r), t0)
                t1 = np.where(p > 0, np.minimum(t1, r), t1)
        hits += int((ok & (t0 <= t1)).sum())
    if len(markers):
        m = (markers[:, :2] - centre) @ rot.T
        gap = np.maximum(np.abs(m) - half, 0.0)
        hits += int((np.hypot(gap[:, 0], gap[:, 1]) < markers[:, 2]).sum())
    return hits


def label_box_hits(ax: Axes, text: Any, cs: ContourSet, level: float) -> int:
    """How many segments of the lines of ``ax`` and markers touch the box of a placed label
    ``text`` of ``level`` of ``cs``, turned along its line (0: nothing crosses the label);
    the label's own line, in whose gap it sits, is left out."""
    renderer = _renderer(ax.figure)
    lines, markers = _obstacles(ax, skip=cs)
    i = list(cs.levels).index(level)
    a, b = _segments(lines + [p for k, p in contour_polylines(ax, cs) if k != i])
    w, h, _ = renderer.get_text_width_height_descent(
        text.get_text(), text.get_fontproperties(), ismath=False)
    centre = ax.transData.transform(text.get_position())
    return _count_hits(centre, np.radians(text.get_rotation()), np.array([w / 2, h / 2]), a, b,
                       markers)


def _candidates(line: np.ndarray, w: float, h: float, inside: Any
                ) -> list[tuple[float, np.ndarray, float]]:
    """Spots along a display polyline where it is straight over the label's width ``w``
    (within a third of its height ``h``) and the label lies inside the box ``inside``:
    ``(distance from the nearer end, centre, angle)``."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    length = s[-1]
    out = []
    if length < CARRY * w:
        return out
    step = max(3.0, w / 6)
    for sc in np.arange(w / 2, length - w / 2 + 1e-9, step):
        lo, hi = sc - w / 2, sc + w / 2
        p_lo = np.array([np.interp(lo, s, line[:, 0]), np.interp(lo, s, line[:, 1])])
        p_hi = np.array([np.interp(hi, s, line[:, 0]), np.interp(hi, s, line[:, 1])])
        centre = np.array([np.interp(sc, s, line[:, 0]), np.interp(sc, s, line[:, 1])])
        chord = p_hi - p_lo
        norm = np.hypot(*chord)
        if norm < 0.8 * w:
            continue
        inner = line[(s > lo) & (s < hi)]
        if len(inner):
            rel = inner - p_lo
            off = np.abs(chord[0] * rel[:, 1] - chord[1] * rel[:, 0]) / norm
            if off.max() > h / 3:
                continue
        angle = float(np.arctan2(chord[1], chord[0]))
        if angle > np.pi / 2:
            angle -= np.pi
        elif angle < -np.pi / 2:
            angle += np.pi
        c, sn = abs(np.cos(angle)), abs(np.sin(angle))
        ex, ey = (w * c + h * sn) / 2 + PAD, (w * sn + h * c) / 2 + PAD
        if (inside.x0 <= centre[0] - ex and centre[0] + ex <= inside.x1
                and inside.y0 <= centre[1] - ey and centre[1] + ey <= inside.y1):
            out.append((min(sc, length - sc), centre, angle))
    return out


def _label_one(ax: Axes, job: Labelling, placed: list[Any]) -> list[Any]:
    """Place the labels of one contour set; ``placed`` (display boxes of the texts so far)
    grows with them.  Returns the label texts."""
    renderer = _renderer(ax.figure)
    cs = job.contours
    inside = ax.get_window_extent(renderer)
    others, markers = _obstacles(ax, skip=cs)
    own = contour_polylines(ax, cs)
    font = FontProperties(size=job.fontsize)
    spots: list[tuple[np.ndarray, int]] = []
    levels: list[float] = []
    stubs: list[tuple[int, float, np.ndarray, int]] = []
    for i, level in enumerate(cs.levels):
        mine = sorted((p for k, p in own if k == i), key=_arc, reverse=True)
        w, h, _ = renderer.get_text_width_height_descent(job.fmt % level, font, ismath=False)
        half = np.array([w / 2 + PAD, h / 2 + PAD])
        scored = []
        for rank, line in enumerate(mine):
            rest = others + [p for k, p in own if k != i] + [p for p in mine if p is not line]
            a, b = _segments(rest)
            for box in placed:
                ea, eb = _box_segments(box)
                a, b = np.vstack([a, ea]), np.vstack([b, eb])
            for centrality, centre, angle in _candidates(line, w, h, inside):
                outline = _turned_box(centre, angle, w + 2 * PAD, h + 2 * PAD)
                covered = sum(outline.overlaps(box) for box in placed)
                hits = _count_hits(centre, angle, half, a, b, markers)
                scored.append((covered, hits, -centrality, rank, centre, angle))
        scored.sort(key=lambda c: c[:4])
        if not scored or scored[0][0] > 0:   # no spot inline that leaves the texts uncovered
            if mine:
                hits, centre = _beside(mine[0], w, h, inside, others + [p for _, p in own],
                                       markers, placed)
                stubs.append((i, float(level), centre, hits))
                placed.append(_turned_box(centre, 0.0, w, h))
            continue
        chosen = [scored[0]]
        for cand in scored[1:]:
            if len(chosen) >= PER_LEVEL or cand[0] + cand[1] > 0:
                break
            if (cand[3] not in {c[3] for c in chosen} and _arc(mine[cand[3]]) >= 4 * w
                    and all(np.hypot(*(cand[4] - c[4])) > 2 * w for c in chosen)):
                chosen.append(cand)
        for _, hits, _, _, centre, angle in chosen:
            spots.append((centre, hits))
            levels.append(float(level))
            placed.append(_turned_box(centre, angle, w, h))
    if not spots and not stubs:
        return []
    data = ax.transData.inverted().transform(np.array([c for c, _ in spots]).reshape(-1, 2))
    texts = list(cs.clabel(sorted(set(levels) | {lv for _, lv, _, _ in stubs}), fmt=job.fmt,
                           fontsize=job.fontsize, inline=True, inline_spacing=2,
                           manual=[tuple(p) for p in data]))
    for i, level, centre, hits in stubs:   # a line too short to carry its label: beside it
        cs.add_label(*centre, 0.0, level, cs.cvalues[i])
        cs.labelTexts[-1].set_gid(BESIDE)
        spots.append((centre, hits))
    texts = list(cs.labelTexts)
    for text, (_, hits) in zip(texts, spots, strict=True):
        if hits:  # no free spot on any line of the level: the label keeps its own ground
            text.set_bbox({"boxstyle": "square,pad=0.1", "facecolor": "white", "alpha": 0.8,
                           "edgecolor": "none"})
            text.set_zorder(max(a.get_zorder() for a in ax.get_children()) + 1)
    return texts


def _beside(line: np.ndarray, w: float, h: float, inside: Any, lines: list[np.ndarray],
            markers: np.ndarray, placed: list[Any]) -> tuple[int, np.ndarray]:
    """Centre of an upright label beside the visible middle of a line too short to carry it
    inline, and how many lines and markers touch it there.  Of the spots around the middle
    (one to four label sizes away) inside the axes, the first by: no text covered, within
    two label sizes, fewest lines and markers touched (the line itself counts: the label must
    not cover it), nearest."""
    shown = line[(line[:, 0] >= inside.x0) & (line[:, 0] <= inside.x1)
                 & (line[:, 1] >= inside.y0) & (line[:, 1] <= inside.y1)]
    mid = (shown if len(shown) else line).mean(axis=0)
    a, b = _segments(lines)
    half = np.array([w / 2 + PAD, h / 2 + PAD])
    best = None
    for reach in (1, 2, 3, 4):
        for dx, dy in ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (-1, 1), (1, -1), (-1, -1)):
            centre = mid + reach * np.array([dx * (w / 2 + 3), dy * (h / 2 + 3)])
            centre = np.clip(centre, [inside.x0 + half[0], inside.y0 + half[1]],
                             [inside.x1 - half[0], inside.y1 - half[1]])
            box = _turned_box(centre, 0.0, w + 2 * PAD, h + 2 * PAD)
            covered = sum(box.overlaps(other) for other in placed)
            hits = _count_hits(centre, 0.0, half, a, b, markers)
            key = (covered, reach > 2, hits, reach)
            if best is None or key < best[0]:
                best = (key, hits, centre)
    return best[1], best[2]


def _arc(line: np.ndarray) -> float:
    return float(np.hypot(*np.diff(line, axis=0).T).sum())


def _turned_box(centre: np.ndarray, angle: float, w: float, h: float) -> Any:
    """The axis-aligned display box around a label of size ``w x h`` turned by ``angle``."""
    from matplotlib.transforms import Bbox

    c, s = abs(np.cos(angle)), abs(np.sin(angle))
    ex, ey = (w * c + h * s) / 2, (w * s + h * c) / 2
    return Bbox.from_extents(centre[0] - ex, centre[1] - ey, centre[0] + ex, centre[1] + ey)


def label_contours(ax: Axes, jobs: Sequence[Labelling]) -> list[Any]:
    """Label the contour sets ``jobs`` of ``ax`` (module docstring); call once the figure is
    laid out.  Returns the label texts."""
    placed = [t.get_window_extent(_renderer(ax.figure)) for t in ax.texts if t.get_visible()]
    texts: list[Any] = []
    for job in jobs:
        texts += _label_one(ax, job, placed)
    return texts
