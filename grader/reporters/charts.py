"""Small self-contained SVG charts (no plotting library): lines and markers over
two axes, and bars. Used by the HTML reports."""

from __future__ import annotations

import html
import math

WIDTH, HEIGHT, MARGIN = 360, 220, 36


def _scale(values: list[float], lo_px: float, hi_px: float):
    finite = [v for v in values if math.isfinite(v)]
    lo, hi = (min(finite), max(finite)) if finite else (0.0, 1.0)
    if hi - lo < 1e-12:
        lo, hi = lo - 0.5, hi + 0.5
    return (lambda v: lo_px + (v - lo) / (hi - lo) * (hi_px - lo_px)), lo, hi


def line_chart(title: str, x_label: str, y_label: str, series: list[tuple[str, str, list[float], list[float]]],
               dashed: tuple[str, ...] = ()) -> str:
    """An SVG of several (label, colour, xs, ys) lines with markers; non-finite points are left out."""
    xs = [x for _, _, sx, _ in series for x in sx]
    ys = [y for _, _, _, sy in series for y in sy]
    fx, x_lo, x_hi = _scale(xs, MARGIN, WIDTH - 10)
    fy, y_lo, y_hi = _scale(ys, HEIGHT - MARGIN, 24)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
             f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="10">',
             f'<text x="{WIDTH / 2}" y="14" text-anchor="middle" font-size="12">{html.escape(title)}</text>',
             f'<rect x="{MARGIN}" y="24" width="{WIDTH - MARGIN - 10}" height="{HEIGHT - MARGIN - 24}" '
             f'fill="none" stroke="#ccc"/>',
             f'<text x="{WIDTH / 2}" y="{HEIGHT - 6}" text-anchor="middle">{html.escape(x_label)} '
             f'({x_lo:.3g} … {x_hi:.3g})</text>',
             f'<text x="10" y="{HEIGHT / 2}" transform="rotate(-90 10 {HEIGHT / 2})" text-anchor="middle">'
             f'{html.escape(y_label)} ({y_lo:.3g} … {y_hi:.3g})</text>']
    for i, (label, colour, sx, sy) in enumerate(series):
        points = [(fx(x), fy(y)) for x, y in zip(sx, sy) if math.isfinite(x) and math.isfinite(y)]
        dash = ' stroke-dasharray="4 3"' if label in dashed else ""
        if len(points) > 1:
            path = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
            parts.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="1.5"{dash}/>')
        parts += [f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2" fill="{colour}"/>' for x, y in points]
        parts.append(f'<text x="{MARGIN + 6 + 120 * i}" y="36" fill="{colour}">{html.escape(label)}</text>')
    return "".join(parts) + "</svg>"


def bar_chart(title: str, labels: list[str], values: list[float], colour: str = "#4a7ab5") -> str:
    """An SVG of vertical bars, one per label."""
    top = max(values + [1])
    n = max(1, len(values))
    width = (WIDTH - MARGIN - 10) / n
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
             f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="9">',
             f'<text x="{WIDTH / 2}" y="14" text-anchor="middle" font-size="12">{html.escape(title)}</text>']
    for i, (label, value) in enumerate(zip(labels, values)):
        h = (HEIGHT - MARGIN - 30) * value / top
        x = MARGIN + i * width
        parts.append(f'<rect x="{x + 1:.1f}" y="{HEIGHT - MARGIN - h:.1f}" width="{width - 2:.1f}" height="{h:.1f}" '
                     f'fill="{colour}"/>')
        parts.append(f'<text x="{x + width / 2:.1f}" y="{HEIGHT - MARGIN - h - 3:.1f}" text-anchor="middle">'
                     f'{value:g}</text>')
        parts.append(f'<text x="{x + width / 2:.1f}" y="{HEIGHT - MARGIN + 12}" text-anchor="middle">'
                     f'{html.escape(label)}</text>')
    return "".join(parts) + "</svg>"
