"""A small self-contained SVG bar chart, for the class summary (the students' reports draw
theirs with matplotlib: plots.py)."""

from __future__ import annotations

import html

WIDTH, HEIGHT, MARGIN = 360, 220, 36


def bar_chart(title: str, labels: list[str], values: list[float], colour: str = "#4a7ab5",
              colours: list[str] | None = None) -> str:
    """An SVG of vertical bars, one per label (each in its own colour, if colours are given)."""
    top = max(values + [1])
    n = max(1, len(values))
    width = (WIDTH - MARGIN - 10) / n
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
             f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="9">',
             f'<text x="{WIDTH / 2}" y="14" text-anchor="middle" font-size="12">{html.escape(title)}</text>']
    for i, (label, value) in enumerate(zip(labels, values)):
        fill = colours[i] if colours else colour
        h = (HEIGHT - MARGIN - 30) * value / top
        x = MARGIN + i * width
        parts.append(f'<rect x="{x + 1:.1f}" y="{HEIGHT - MARGIN - h:.1f}" width="{width - 2:.1f}" height="{h:.1f}" '
                     f'fill="{fill}"/>')
        parts.append(f'<text x="{x + width / 2:.1f}" y="{HEIGHT - MARGIN - h - 3:.1f}" text-anchor="middle">'
                     f'{value:g}</text>')
        parts.append(f'<text x="{x + width / 2:.1f}" y="{HEIGHT - MARGIN + 12}" text-anchor="middle">'
                     f'{html.escape(label)}</text>')
    return "".join(parts) + "</svg>"
