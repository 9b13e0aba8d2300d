"""The report's charts, drawn with matplotlib as SVG (its text kept as text): for a position
part that went wrong, the trajectory in the three projections, the student's against the
reference's, the keys marked and numbered; for an orientation part, the angle between the
student's rotation and the reference's over the animation time, the key times marked. From
the dense samples of motion.py (32 a segment)."""

from __future__ import annotations

import io

import numpy as np

from .. import catalogue, geometry
from ..result import Trace
from ..rubric import POSITION_PARTS
from .method_strip import FONTS, REFERENCE_COLOUR, STUDENT_COLOUR, drawable
from .matplotlib_setup import matplotlib_agg

# (horizontal, vertical) axes of each view, by coordinate index, and the view's name
PROJECTIONS = (((0, 2), "picture_top"), ((0, 1), "picture_front"), ((2, 1), "picture_side"))  # axes, catalogue title


def _svg(fig) -> str:
    out = io.StringIO()
    fig.savefig(out, format="svg")
    text = out.getvalue()
    return text[text.index("<svg"):]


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


def broken_at_jumps(points: np.ndarray, times, keys) -> np.ndarray:
    """The points with a row of NaN (where matplotlib breaks a line) before each jump."""
    rows = jumps_at_keys(points, times, keys)
    points = np.asarray(points, dtype=float)
    return np.insert(points, rows, np.nan, axis=0) if rows else points


def trajectory_svg(trace: Trace, lang: str) -> str:
    """The three projections of a position task's trajectory, with the keys numbered."""
    matplotlib = matplotlib_agg()
    from matplotlib import pyplot as plt

    got, expected = np.asarray(trace.got), np.asarray(trace.expected)
    mine, reference = catalogue.phrase("picture_yours", lang), catalogue.phrase("picture_reference", lang)
    keys = np.array([k.pos for k in trace.keys]) if trace.keys else np.zeros((0, 3))
    shown_got = broken_at_jumps(got, trace.times, trace.keys)
    with matplotlib.rc_context({"font.family": FONTS, "font.size": 9, "svg.fonttype": "none"}):
        fig, axes = plt.subplots(1, 3, figsize=(10, 3.6))
        for ax, ((h, v), title) in zip(axes, PROJECTIONS):
            ax.plot(expected[:, h], expected[:, v], "--", color=REFERENCE_COLOUR, label=reference, linewidth=1.5)
            ax.plot(shown_got[:, h], shown_got[:, v], "-", color=STUDENT_COLOUR, label=mine, linewidth=1.5)
            ax.plot(keys[:, h], keys[:, v], "o", color="#333", markersize=4, label=catalogue.phrase("picture_keys", lang))
            for i, key in enumerate(keys):
                ax.annotate(str(i), (key[h], key[v]), textcoords="offset points", xytext=(4, 4), fontsize=8)
            ax.set_title(catalogue.phrase(title, lang))
            ax.set_xlabel("xyz"[h])
            ax.set_ylabel("xyz"[v])
            ax.grid(True, alpha=0.4)
            ax.set_aspect("equal", adjustable="datalim")
        fig.suptitle(catalogue.part_title(trace.part, lang))
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="center right")
        fig.tight_layout(rect=(0, 0, 0.87, 1))
        svg = _svg(fig)
        plt.close(fig)
    return svg


def orientation_error_svg(trace: Trace, lang: str) -> str:
    """The angle between the student's and the reference's rotation over time, keys marked."""
    matplotlib = matplotlib_agg()
    from matplotlib import pyplot as plt

    got, expected = np.asarray(trace.got), np.asarray(trace.expected)
    finite = np.isfinite(got).all(axis=(1, 2))
    angles = np.full(len(got), np.nan)
    angles[finite] = np.degrees(geometry.rotation_angle_between(got[finite], expected[finite]))
    label = catalogue.phrase("picture_angle_off", lang)
    with matplotlib.rc_context({"font.family": FONTS, "font.size": 9, "svg.fonttype": "none"}):
        fig, ax = plt.subplots(figsize=(8, 3.2))
        jumps = jumps_at_keys(np.nan_to_num(angles)[:, None], trace.times, trace.keys)
        ax.plot(np.insert(np.asarray(trace.times, dtype=float), jumps, np.nan), np.insert(angles, jumps, np.nan),
                color=STUDENT_COLOUR, label=label)
        for i, key in enumerate(trace.keys):
            ax.axvline(key.time, color="#999", linewidth=0.8, linestyle=":")
            ax.annotate(catalogue.phrase("picture_key", lang, n=i), (key.time, 1), xycoords=("data", "axes fraction"),
                        xytext=(2, -10), textcoords="offset points", fontsize=8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.4)
        ax.set_title(catalogue.part_title(trace.part, lang))
        fig.tight_layout()
        svg = _svg(fig)
        plt.close(fig)
    return svg


def charts(motion: tuple[Trace, ...], wrong: set[str], lang: str) -> list[tuple[str, str, str]]:
    """(part, SVG, caption) for each part in ``wrong`` whose samples have values to draw."""
    out = []
    for t in motion:
        if t.part in wrong and drawable(t):
            position = t.part in POSITION_PARTS
            caption = catalogue.phrase("chart_path" if position else "chart_angle", lang,
                                       method=catalogue.part_title(t.part, lang))
            out.append((t.part, trajectory_svg(t, lang) if position else orientation_error_svg(t, lang), caption))
    return out
