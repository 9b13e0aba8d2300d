"""A small self-contained SVG bar chart, for the class summary (the students' reports draw
theirs: plots.py)."""

from __future__ import annotations

import html
import math
import unicodedata

WIDTH, HEIGHT, MARGIN = 360, 220, 36
LABEL_SIZE = 9  # px, the labels under the bars
MAX_WIDTH = 720  # px a chart may grow to, so that its labels fit side by side; past it they stand upright


def text_width(text: str, size: float) -> float:
    """About how wide ``text`` is set in a sans-serif font of ``size`` px: a wide (CJK)
    character a full em, any other about 0.6 em (an estimate on the generous side)."""
    return sum(size if unicodedata.east_asian_width(c) in "WF" else 0.6 * size for c in text)


def bar_chart(title: str, labels: list[str], values: list[float], colour: str = "#4a7ab5",
              colours: list[str] | None = None) -> str:
    """An SVG of vertical bars, one per label (each in its own colour, if colours are given).
    The chart widens so that its labels fit side by side; where even MAX_WIDTH is too narrow,
    they stand upright, and the chart grows downwards to hold them."""
    top = max(values + [1])
    n = max(1, len(values))
    widest = max((text_width(label, LABEL_SIZE) for label in labels), default=0.0)
    chart_width = min(MAX_WIDTH, max(WIDTH, math.ceil(n * (widest + 8) + MARGIN + 10)))
    width = (chart_width - MARGIN - 10) / n
    upright = widest > width - 4
    height = HEIGHT + (widest + 4 if upright else 0.0)
    base = HEIGHT - MARGIN  # the bars' foot
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{chart_width}" height="{height:.0f}" '
             f'viewBox="0 0 {chart_width} {height:.0f}" font-family="sans-serif" font-size="{LABEL_SIZE}" '
             f'style="max-width:100%;height:auto">',  # narrower where the window is
             f'<title>{html.escape(title)}</title>',
             f'<text x="{chart_width / 2}" y="14" text-anchor="middle" font-size="12">{html.escape(title)}</text>']
    for i, (label, value) in enumerate(zip(labels, values)):
        fill = colours[i] if colours else colour
        h = (base - 30) * value / top
        x = MARGIN + i * width
        middle = x + width / 2
        parts.append(f'<rect x="{x + 1:.1f}" y="{base - h:.1f}" width="{width - 2:.1f}" height="{h:.1f}" '
                     f'fill="{fill}"/>')
        parts.append(f'<text x="{middle:.1f}" y="{base - h - 3:.1f}" text-anchor="middle">{value:g}</text>')
        if upright:  # read from below, its start under the bar's middle
            parts.append(f'<text x="{middle + 3:.1f}" y="{base + 4}" text-anchor="end" '
                         f'transform="rotate(-90 {middle + 3:.1f} {base + 4})">{html.escape(label)}</text>')
        else:
            parts.append(f'<text x="{middle:.1f}" y="{base + 12}" text-anchor="middle">{html.escape(label)}</text>')
    return "".join(parts) + "</svg>"
