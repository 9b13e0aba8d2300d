"""Pictures of the graded methods: for each part that went wrong, the paper plane where the
submission's function puts it, over the reference's (ghosted), at the moments where the two
differ most. Drawn with matplotlib (Agg) from the dense samples of motion.py, as PNG, with
the scene's up (y) up: a view's axes are x, -z and y, which keeps the plane unmirrored."""

from __future__ import annotations

import io

import numpy as np

from .. import catalogue
from ..model_mesh import load_model
from ..motion import moments
from ..result import Trace
from ..rubric import POSITION_PARTS
from .matplotlib_setup import matplotlib_agg

PARTS_SHOWN = ("hermite", "bezier", "bspline", "slerp", "euler", "linear")  # the four tasks first
MOMENTS = 4
STUDENT_COLOUR, REFERENCE_COLOUR = "#c0392b", "#2c7bb6"
FONTS = ["IPAPGothic", "IPAGothic", "DejaVu Sans"]  # the Japanese font ci/setup.sh installs, then matplotlib's


def poses(trace: Trace, by_part: dict[str, Trace]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(the submission's positions, its rotations, the reference's positions, its rotations) at
    every sample: a position part turns the plane as the reference's Euler angles do, an
    orientation part places it where the reference's linear interpolation does."""
    n = len(trace.times)
    if trace.part in POSITION_PARTS:
        rotations = np.asarray(by_part["euler"].expected) if "euler" in by_part else np.repeat(np.eye(3)[None], n, 0)
        return np.asarray(trace.got), rotations, np.asarray(trace.expected), rotations
    positions = np.asarray(by_part["linear"].expected) if "linear" in by_part else np.zeros((n, 3))
    return positions, np.asarray(trace.got), positions, np.asarray(trace.expected)


def placed(vertices: np.ndarray, rotation: np.ndarray, position: np.ndarray) -> np.ndarray:
    return vertices @ rotation.T + position


def shown(points: np.ndarray) -> np.ndarray:
    """Scene coordinates (y up) as a view's (x, -z, y): matplotlib's third axis is up."""
    return points[..., [0, 2, 1]] * np.array([1.0, -1.0, 1.0])


def strip_png(trace: Trace, by_part: dict[str, Trace], lang: str) -> bytes:
    """The part's strip: MOMENTS views (each about 330 x 280 px) where the submission and the
    reference differ most, titled with the method and the time."""
    matplotlib = matplotlib_agg()
    from matplotlib import pyplot as plt
    from matplotlib.patches import Patch
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    mesh = load_model()
    vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    radius = float(np.linalg.norm(vertices, axis=1).max())
    p_got, r_got, p_ref, r_ref = poses(trace, by_part)
    times = np.asarray(trace.times)
    finite = np.isfinite(p_got).all(axis=1) & np.isfinite(r_got).all(axis=(1, 2))
    errors = np.array([np.linalg.norm(placed(vertices, r_got[i], p_got[i]) - placed(vertices, r_ref[i], p_ref[i]),
                                      axis=1).max() if finite[i] else np.inf for i in range(len(times))])
    chosen = moments(errors, times, MOMENTS) or [int(np.argmax(np.nan_to_num(errors, nan=np.inf)))]
    method = catalogue.part_title(trace.part, lang)
    mine, reference = catalogue.phrase("picture_yours", lang), catalogue.phrase("picture_reference", lang)
    with matplotlib.rc_context({"font.family": FONTS, "font.size": 9}):
        fig = plt.figure(figsize=(6.6, 5.6), dpi=100)
        for cell, i in enumerate(chosen):
            ax = fig.add_subplot(2, 2, cell + 1, projection="3d")
            centre = shown(p_ref[i] if not finite[i] else (p_got[i] + p_ref[i]) / 2)
            half = max(1.1 * radius, (np.linalg.norm(p_got[i] - p_ref[i]) / 2 + 1.1 * radius) if finite[i] else 0)
            ax.add_collection3d(Poly3DCollection(shown(placed(vertices, r_ref[i], p_ref[i]))[faces],
                                                 facecolor=REFERENCE_COLOUR, alpha=0.3, edgecolor="#1f4e79"))
            if finite[i]:
                ax.add_collection3d(Poly3DCollection(shown(placed(vertices, r_got[i], p_got[i]))[faces],
                                                     facecolor=STUDENT_COLOUR, alpha=0.85, edgecolor="#7b241c"))
            for axis, c, label in zip("xyz", centre, ("x", "-z", "y")):
                getattr(ax, f"set_{axis}lim")(c - half, c + half)
                getattr(ax, f"set_{axis}label")(label)
            ax.set_box_aspect((1, 1, 1))
            ax.view_init(elev=25, azim=-60)
            ax.tick_params(labelsize=7)
            ax.set_title(f"t = {times[i]:.2f} s")
        handles = [Patch(color=STUDENT_COLOUR, label=mine), Patch(color=REFERENCE_COLOUR, alpha=0.3, label=reference)]
        fig.suptitle(method, fontsize=11)
        fig.legend(handles=handles, loc="upper right", fontsize=9)
        fig.tight_layout(rect=(0, 0, 1, 0.94))
        out = io.BytesIO()
        fig.savefig(out, format="png")
        plt.close(fig)
    return out.getvalue()


def drawable(trace: Trace) -> bool:
    """Whether there is something wrong to draw on these keys: a finite value of the
    submission's that is not the reference's (a mistake that shows only in other scenarios,
    or only as NaN, has no picture here; its diagnosis says where it is)."""
    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    rows = tuple(range(1, got.ndim))
    finite = np.isfinite(got).all(axis=rows)
    return bool(finite.any() and (np.abs(got - expected).max(axis=rows)[finite] > 1e-4).any())


def method_strips(motion: tuple[Trace, ...], wrong: set[str], lang: str) -> list[tuple[str, bytes]]:
    """(part, PNG) for each method in ``wrong`` (that lost points or was diagnosed) that has
    samples with values to draw."""
    by_part = {t.part: t for t in motion}
    return [(part, strip_png(by_part[part], by_part, lang)) for part in PARTS_SHOWN
            if part in by_part and part in wrong and drawable(by_part[part])]
