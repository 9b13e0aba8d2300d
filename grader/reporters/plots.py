"""The report's charts, drawn by pygal as SVG from the grading's numbers (its text kept as
text, no script): for a position part that went wrong, the trajectory in the three
projections, the student's against the reference's, the keys marked and numbered; for an
orientation part, the angle between the student's rotation and the reference's over the
animation time, a mark at each key. From the dense samples of motion.py (32 a segment).
pygal is imported only when there is a chart to draw (60 ms)."""

from __future__ import annotations

import re

import numpy as np

from .. import catalogue, geometry
from ..result import Trace
from ..rubric import POSITION_PARTS

STUDENT_COLOUR, REFERENCE_COLOUR, KEY_COLOUR = "#c0392b", "#2c7bb6", "#333333"
FONTS = "IPAPGothic, IPAGothic, 'DejaVu Sans', sans-serif"  # the Japanese font ci/setup.sh installs first
# (horizontal, vertical) axes of each view, by coordinate index, and the view's name
PROJECTIONS = (((0, 2), "picture_top"), ((0, 1), "picture_front"), ((2, 1), "picture_side"))  # axes, catalogue title
VIEW_SIZE = (300, 300)  # px, each projection
# pygal's chart carries its configuration as a script (for its tooltips, which we do not use):
# the report runs no script of a chart's, so it is left out
_SCRIPT = re.compile(r"<script\b.*?</script>", re.S)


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
    """pygal's points, None where the line breaks (a jump, or a value that is not finite)."""
    out: list = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        if i in breaks:
            out.append(None)
        out.append((float(x), float(y)) if np.isfinite(x) and np.isfinite(y) else None)
    return out


def _style(colors=(REFERENCE_COLOUR, STUDENT_COLOUR, KEY_COLOUR)):
    from pygal.style import Style

    return Style(font_family=FONTS, background="white", plot_background="white", foreground="#222",
                 foreground_strong="#222", foreground_subtle="#ccc", guide_stroke_color="#ddd",
                 major_guide_stroke_color="#ccc", colors=colors,
                 title_font_size=13, label_font_size=10, legend_font_size=11, value_label_font_size=10)


def _render(chart) -> str:
    return _SCRIPT.sub("", chart.render(is_unicode=True))


def _square(lows: np.ndarray, highs: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    """Ranges of equal length on both axes around the data, so that a projection is not stretched."""
    centre, half = (lows + highs) / 2, max(float((highs - lows).max()) / 2 * 1.1, 0.5)
    return (float(centre[0] - half), float(centre[0] + half)), (float(centre[1] - half), float(centre[1] + half))


def trajectory_svg(trace: Trace, lang: str) -> str:
    """The three projections of a position task's trajectory, with the keys numbered: an SVG
    of three square views side by side, titled with the method."""
    import pygal

    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    keys = np.array([k.pos for k in trace.keys], dtype=float) if trace.keys else np.zeros((0, 3))
    breaks = set(jumps_at_keys(got, trace.times, trace.keys))
    shown = np.concatenate([a[np.isfinite(a).all(axis=1)] for a in (got, expected, keys)])
    views = []
    for (h, v), title in PROJECTIONS:
        x_range, y_range = _square(shown[:, [h, v]].min(axis=0), shown[:, [h, v]].max(axis=0))
        chart = pygal.XY(width=VIEW_SIZE[0], height=VIEW_SIZE[1], style=_style(), js=[], show_legend=False,
                         title=catalogue.phrase(title, lang), x_title="xyz"[h], y_title="xyz"[v], xrange=x_range,
                         range=y_range, show_dots=False, stroke=True, print_labels=True, include_x_axis=False,
                         disable_xml_declaration=True, margin=6, spacing=6, truncate_label=-1,
                         allow_interruptions=True)
        chart.add(catalogue.phrase("picture_reference", lang), chart_points(expected[:, h], expected[:, v]),
                  stroke_style={"width": 1.5, "dasharray": "6, 3"})
        chart.add(catalogue.phrase("picture_yours", lang), chart_points(got[:, h], got[:, v], breaks),
                  stroke_style={"width": 1.5})
        chart.add(catalogue.phrase("picture_keys", lang),
                  [{"value": (float(k[h]), float(k[v])), "label": str(i)} for i, k in enumerate(keys)],
                  stroke=False, show_dots=True, dots_size=3)
        views.append(_render(chart))
    legend = _legend(lang, keys=True)
    width, height = 3 * VIEW_SIZE[0], VIEW_SIZE[1] + 48
    title = catalogue.part_title(trace.part, lang)
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
            f'font-family="{FONTS}"><title>{_escape(title)}</title>'
            f'<text x="{width / 2}" y="16" text-anchor="middle" font-size="14">{_escape(title)}</text>'
            + "".join(f'<svg x="{i * VIEW_SIZE[0]}" y="24" width="{VIEW_SIZE[0]}" height="{VIEW_SIZE[1]}">{view}</svg>'
                      for i, view in enumerate(views))
            + f'<g transform="translate(12 {VIEW_SIZE[1] + 32})">{legend}</g></svg>')


def _escape(text: str) -> str:
    import html

    return html.escape(text)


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
        out.append(f'<g transform="translate({x} 0)">{mark}<text x="30" y="4" font-size="12">{_escape(label)}</text></g>')
        x += 40 + 13 * len(label)
    return "".join(out)


def orientation_error_svg(trace: Trace, lang: str) -> str:
    """The angle between the student's and the reference's rotation over time, a mark at each key."""
    import pygal

    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    finite = np.isfinite(got).all(axis=(1, 2))
    angles = np.full(len(got), np.nan)
    angles[finite] = np.degrees(geometry.rotation_angle_between(got[finite], expected[finite]))
    times = np.asarray(trace.times, dtype=float)
    label = catalogue.phrase("picture_angle_off", lang)
    top = float(np.nanmax(angles)) if np.isfinite(angles).any() else 1.0
    top = max(top * 1.1, 1.0)
    jumps = set(jumps_at_keys(np.nan_to_num(angles)[:, None], trace.times, trace.keys))
    chart = pygal.XY(width=800, height=320, style=_style((STUDENT_COLOUR, "#999999")), js=[], show_legend=False,
                     title=catalogue.part_title(trace.part, lang), x_title="t (s)", y_title=label,
                     range=(0.0, top), xrange=(float(times[0]), float(times[-1])), show_dots=False, stroke=True,
                     print_labels=True, disable_xml_declaration=True, margin=6, truncate_label=-1,
                     allow_interruptions=True)
    chart.add(label, chart_points(times, angles, jumps), stroke_style={"width": 1.5})
    marks: list = []  # a dotted line up at each key, named at its top
    for i, k in enumerate(trace.keys):
        marks += [(float(k.time), 0.0), {"value": (float(k.time), top), "label": catalogue.phrase("picture_key", lang, n=i)},
                  None]
    chart.add(catalogue.phrase("picture_keys", lang), marks, stroke_style={"width": 0.8, "dasharray": "2, 3"},
              show_dots=True, dots_size=1)
    return _render(chart)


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
