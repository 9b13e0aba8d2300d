"""The report's charts, SVG written from the grading's numbers (its text kept as text, no
script): for a position part that went wrong, the trajectory in the three projections, the
student's against the reference's, the keys marked and numbered; for an orientation part,
the angle between the student's rotation and the reference's over the animation time, a
dotted line at each key. From the dense samples of motion.py (32 a segment). Written here,
not by a charting library: pygal took 130 ms of a report's 140 ms budget, most of it its
import and its per-point configuration (bench/verdict_first.py); these are line charts
with axes, ticks, a grid and a legend, nothing more."""

from __future__ import annotations

import html
import math

import numpy as np

from .. import catalogue, geometry
from ..result import Trace
from ..rubric import POSITION_PARTS

STUDENT_COLOUR, REFERENCE_COLOUR, KEY_COLOUR = "#c0392b", "#2c7bb6", "#333333"
FONTS = "IPAPGothic, IPAGothic, 'DejaVu Sans', sans-serif"  # the Japanese font ci/setup.sh installs first
# (horizontal, vertical) axes of each view, by coordinate index, and the view's name
PROJECTIONS = (((0, 2), "picture_top"), ((0, 1), "picture_front"), ((2, 1), "picture_side"))  # axes, catalogue title
VIEW_SIZE = (300, 300)  # px, each projection
PLOT_MARGIN = (46, 14, 30, 42)  # px around a plot: left, right, top, bottom (its ticks, its titles)
def jumps_at_keys(points: np.ndarray, times, keys) -> list[int]:
    """The samples where the path jumps: the first sample of a segment whose step from the
    last one is much longer than the steps on either side of it (a function that holds a
    key within each segment must not look like straight lines between keys)."""
    points = np.asarray(points, dtype=float)
    if not keys or len(points) < 3:
        return []
    times = np.asarray(times)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    rows = []
    for k in keys[1:-1]:
        i = int(np.searchsorted(times, k.time))  # the first sample of the segment that starts at this key
        if 1 <= i < len(steps):
            near = np.concatenate([steps[max(0, i - 4):i - 1], steps[i:i + 3]])
            if steps[i - 1] > 1e-6 and steps[i - 1] > 3 * (near.max() if near.size else 0):
                rows.append(i)
    return rows


def chart_points(xs, ys, breaks=()) -> list:
    """A line's points, None where it breaks (a jump, or a value that is not finite)."""
    out: list = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        if i in breaks:
            out.append(None)
        out.append((float(x), float(y)) if np.isfinite(x) and np.isfinite(y) else None)
    return out


def nice_ticks(low: float, high: float, count: int = 5) -> list[float]:
    """Round values from low to high, about ``count`` of them, a step of 1, 2 or 5 times a power of ten."""
    span = high - low
    if not span > 0:
        return [low]
    raw = span / count
    power = 10 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw)
    first = math.ceil(low / step - 1e-9) * step
    return [round(first + i * step, 10) for i in range(int((high - first) / step + 1e-9) + 1)]


def _number(value: float) -> str:
    return f"{value:g}" if abs(value) >= 1e-9 else "0"


class Plot:
    """One plot's frame: data ranges mapped onto a box of the SVG, its axes, grid and titles."""

    def __init__(self, x: float, y: float, width: float, height: float, x_range, y_range):
        left, right, top, bottom = PLOT_MARGIN
        self.box = (x + left, y + top, width - left - right, height - top - bottom)
        self.x_range, self.y_range = x_range, y_range

    def at(self, px: float, py: float) -> tuple[float, float]:
        bx, by, bw, bh = self.box
        (x0, x1), (y0, y1) = self.x_range, self.y_range
        return bx + (px - x0) / (x1 - x0) * bw, by + bh - (py - y0) / (y1 - y0) * bh

    def frame(self, title: str, x_title: str, y_title: str) -> str:
        bx, by, bw, bh = self.box
        out = [f'<rect x="{bx:.1f}" y="{by:.1f}" width="{bw:.1f}" height="{bh:.1f}" fill="white" stroke="#bbb"/>']
        for tick in nice_ticks(*self.x_range):
            px, _ = self.at(tick, self.y_range[0])
            out.append(f'<line x1="{px:.1f}" y1="{by:.1f}" x2="{px:.1f}" y2="{by + bh:.1f}" stroke="#e4e4e4"/>'
                       f'<text x="{px:.1f}" y="{by + bh + 13:.1f}" text-anchor="middle" font-size="10">'
                       f'{_number(tick)}</text>')
        for tick in nice_ticks(*self.y_range):
            _, py = self.at(self.x_range[0], tick)
            out.append(f'<line x1="{bx:.1f}" y1="{py:.1f}" x2="{bx + bw:.1f}" y2="{py:.1f}" stroke="#e4e4e4"/>'
                       f'<text x="{bx - 4:.1f}" y="{py + 3.5:.1f}" text-anchor="end" font-size="10">'
                       f'{_number(tick)}</text>')
        out.append(f'<text x="{bx + bw / 2:.1f}" y="{by - 8:.1f}" text-anchor="middle" font-size="12">'
                   f'{html.escape(title)}</text>'
                   f'<text x="{bx + bw / 2:.1f}" y="{by + bh + 30:.1f}" text-anchor="middle" font-size="11">'
                   f'{html.escape(x_title)}</text>'
                   f'<text x="{bx - 34:.1f}" y="{by + bh / 2:.1f}" text-anchor="middle" font-size="11" '
                   f'transform="rotate(-90 {bx - 34:.1f} {by + bh / 2:.1f})">{html.escape(y_title)}</text>')
        return "".join(out)

    def line(self, points: list, colour: str, width: float = 1.5, dash: str = "") -> str:
        """A polyline a run of points between breaks (None), clipped to the box."""
        runs, run = [], []
        for p in points + [None]:
            if p is None:
                if len(run) > 1:
                    runs.append(run)
                run = []
            else:
                run.append(self.at(*p))
        dashed = f' stroke-dasharray="{dash}"' if dash else ""
        return "".join(f'<polyline points="{" ".join(f"{x:.1f},{y:.1f}" for x, y in r)}" fill="none" '
                       f'stroke="{colour}" stroke-width="{width}" stroke-linejoin="round"{dashed}/>' for r in runs)


def _square(lows: np.ndarray, highs: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    """Ranges of equal length on both axes around the data, so that a projection is not stretched."""
    centre, half = (lows + highs) / 2, max(float((highs - lows).max()) / 2 * 1.1, 0.5)
    return (float(centre[0] - half), float(centre[0] + half)), (float(centre[1] - half), float(centre[1] + half))


def _svg(width: float, height: float, title: str, body: str) -> str:
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
            f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="{FONTS}" role="img">'
            f'<title>{html.escape(title)}</title><rect width="100%" height="100%" fill="white"/>{body}</svg>')


def _legend(lang: str, keys: bool) -> str:
    """The legend in one row: the submission's line, the reference's (dashed), the keys."""
    items = [(catalogue.phrase("picture_yours", lang), f'<line x1="0" y1="0" x2="24" y2="0" stroke="{STUDENT_COLOUR}" '
              'stroke-width="2"/>'),
             (catalogue.phrase("picture_reference", lang), f'<line x1="0" y1="0" x2="24" y2="0" '
              f'stroke="{REFERENCE_COLOUR}" stroke-width="2" stroke-dasharray="6 3"/>')]
    if keys:
        items.append((catalogue.phrase("picture_keys", lang), f'<circle cx="12" cy="0" r="3" fill="{KEY_COLOUR}"/>'))
    out, x = [], 0
    for label, mark in items:
        out.append(f'<g transform="translate({x} 0)">{mark}<text x="30" y="4" font-size="12">'
                   f'{html.escape(label)}</text></g>')
        x += 40 + 13 * len(label)
    return "".join(out)


def trajectory_svg(trace: Trace, lang: str) -> str:
    """The three projections of a position task's trajectory, with the keys numbered: an SVG
    of three square views side by side, titled with the method, the legend below."""
    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    keys = np.array([k.pos for k in trace.keys], dtype=float) if trace.keys else np.zeros((0, 3))
    breaks = set(jumps_at_keys(got, trace.times, trace.keys))
    shown = np.concatenate([a[np.isfinite(a).all(axis=1)] for a in (got, expected, keys)])
    width, height = 3 * VIEW_SIZE[0], VIEW_SIZE[1] + 52
    title = catalogue.part_title(trace.part, lang)
    body = [f'<text x="{width / 2}" y="16" text-anchor="middle" font-size="14">{html.escape(title)}</text>']
    for i, ((h, v), name) in enumerate(PROJECTIONS):
        x_range, y_range = _square(shown[:, [h, v]].min(axis=0), shown[:, [h, v]].max(axis=0))
        plot = Plot(i * VIEW_SIZE[0], 20, VIEW_SIZE[0], VIEW_SIZE[1], x_range, y_range)
        body.append(plot.frame(catalogue.phrase(name, lang), "xyz"[h], "xyz"[v]))
        body.append(plot.line(chart_points(expected[:, h], expected[:, v]), REFERENCE_COLOUR, dash="6 3"))
        body.append(plot.line(chart_points(got[:, h], got[:, v], breaks), STUDENT_COLOUR))
        for n, key in enumerate(keys):
            kx, ky = plot.at(key[h], key[v])
            body.append(f'<circle cx="{kx:.1f}" cy="{ky:.1f}" r="3" fill="{KEY_COLOUR}"/>'
                        f'<text x="{kx + 4:.1f}" y="{ky - 4:.1f}" font-size="10">{n}</text>')
    body.append(f'<g transform="translate(12 {VIEW_SIZE[1] + 36})">{_legend(lang, keys=True)}</g>')
    return _svg(width, height, title, "".join(body))


def orientation_error_svg(trace: Trace, lang: str) -> str:
    """The angle between the student's and the reference's rotation over time, a dotted line at each key."""
    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    finite = np.isfinite(got).all(axis=(1, 2))
    angles = np.full(len(got), np.nan)
    angles[finite] = np.degrees(geometry.rotation_angle_between(got[finite], expected[finite]))
    times = np.asarray(trace.times, dtype=float)
    label = catalogue.phrase("picture_angle_off", lang)
    top = max(float(np.nanmax(angles)) * 1.1 if np.isfinite(angles).any() else 1.0, 1.0)
    jumps = set(jumps_at_keys(np.nan_to_num(angles)[:, None], trace.times, trace.keys))
    width, height = 800, 320
    title = catalogue.part_title(trace.part, lang)
    plot = Plot(0, 6, width, height - 6, (float(times[0]), float(times[-1])), (0.0, top))
    body = [plot.frame(title, "t (s)", label)]
    for n, key in enumerate(trace.keys):
        kx, top_y = plot.at(key.time, top)
        _, foot_y = plot.at(key.time, 0.0)
        near_end = kx > plot.box[0] + plot.box[2] - 40  # its name on the line's left, inside the box
        anchor = ' text-anchor="end"' if near_end else ""
        body.append(f'<line x1="{kx:.1f}" y1="{top_y:.1f}" x2="{kx:.1f}" y2="{foot_y:.1f}" stroke="#999" '
                    f'stroke-width="0.8" stroke-dasharray="2 3"/><text x="{kx - 3 if near_end else kx + 3:.1f}" '
                    f'y="{top_y + 11:.1f}" font-size="10"{anchor}>'
                    f'{html.escape(catalogue.phrase("picture_key", lang, n=n))}</text>')
    body.append(plot.line(chart_points(times, angles, jumps), STUDENT_COLOUR))
    return _svg(width, height, title, "".join(body))


def charts(motion: tuple[Trace, ...], wrong: set[str], lang: str) -> list[tuple[str, str, str]]:
    """(part, SVG, caption) for each part in ``wrong`` whose samples have values to draw."""
    from .method_strip import drawable

    out = []
    for t in motion:
        if t.part in wrong and drawable(t):
            position = t.part in POSITION_PARTS
            caption = catalogue.phrase("chart_path" if position else "chart_angle", lang,
                                       method=catalogue.part_title(t.part, lang))
            out.append((t.part, trajectory_svg(t, lang) if position else orientation_error_svg(t, lang), caption))
    return out
