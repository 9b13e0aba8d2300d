"""Pictures of the graded methods: for each part that went wrong, the paper plane where the
submission's function puts it, over the reference's (ghosted), at the moments where the two
differ most. An SVG written from the dense samples of motion.py: the model's triangles
seen from one fixed direction (orthographic, from above and to the side), the far ones
drawn first, each shaded by how it faces the light, with the scene's up (y) up and small
axes that say which way x, y and z point."""

from __future__ import annotations

import html

import numpy as np

from .. import catalogue
from ..model_mesh import load_model
from ..motion import moments
from ..result import Trace
from ..rubric import POSITION_PARTS
from .plots import FONTS, REFERENCE_COLOUR, STUDENT_COLOUR

PARTS_SHOWN = ("hermite", "bezier", "bspline", "slerp", "euler", "linear")  # the four tasks first
MOMENTS = 4
VIEW_SIZE = (330, 280)  # px, each of the (up to) four views
ELEVATION, AZIMUTH = np.radians(25.0), np.radians(-60.0)  # where the eye is, around the scene's up
LIGHT = np.array([0.3, 0.8, 0.5]) / np.linalg.norm([0.3, 0.8, 0.5])  # scene coordinates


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


def camera() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(right, up, towards the eye) in scene coordinates (y up): the screen's axes and depth."""
    # with z up, the eye at (cos e cos a, cos e sin a, sin e); the scene's (x, -z, y) is that frame's (x, y, z)
    eye = np.array([np.cos(ELEVATION) * np.cos(AZIMUTH), np.cos(ELEVATION) * np.sin(AZIMUTH), np.sin(ELEVATION)])
    right = np.array([-np.sin(AZIMUTH), np.cos(AZIMUTH), 0.0])
    up = np.cross(eye, right)
    to_scene = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # (x, -z, y) -> (x, y, z)
    return to_scene @ right, to_scene @ up, to_scene @ eye


def _hex(colour: str, light: float) -> str:
    rgb = [int(colour[i:i + 2], 16) for i in (1, 3, 5)]
    return "#" + "".join(f"{min(255, int(c * light + 255 * (1 - light) * 0.25)):02x}" for c in rgb)


def view_svg(planes: list[tuple[np.ndarray, str, float]], faces: np.ndarray, centre: np.ndarray, half: float,
             title: str) -> str:
    """One view: each (placed vertices, colour, opacity) plane's triangles, far ones first."""
    right, up, eye = camera()
    width, height = VIEW_SIZE
    scale = (min(width, height - 24) / 2 - 6) / half
    cx, cy = width / 2, 24 + (height - 24) / 2
    triangles = []
    for vertices, colour, opacity in planes:
        corners = vertices[faces]  # m x 3 x 3
        normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        lengths = np.linalg.norm(normals, axis=1)
        lit = np.abs(normals @ LIGHT) / np.where(lengths > 0, lengths, 1)
        for tri, depth, shade in zip(corners, (corners @ eye).mean(axis=1), lit):
            points = " ".join(f"{cx + scale * float((p - centre) @ right):.1f},{cy - scale * float((p - centre) @ up):.1f}"
                              for p in tri)
            triangles.append((float(depth), f'<polygon points="{points}" fill="{_hex(colour, 0.55 + 0.45 * shade)}" '
                                            f'fill-opacity="{opacity}" stroke="{colour}" stroke-width="0.6" '
                                            'stroke-linejoin="round"/>'))
    triangles.sort(key=lambda t: t[0])
    axes = []
    for name, direction in (("x", (1, 0, 0)), ("y", (0, 1, 0)), ("z", (0, 0, 1))):
        d = np.asarray(direction, dtype=float)
        x, y = 26 + 18 * float(d @ right), height - 22 - 18 * float(d @ up)
        axes.append(f'<line x1="26" y1="{height - 22}" x2="{x:.1f}" y2="{y:.1f}" stroke="#555" stroke-width="1.2"/>'
                    f'<text x="{x + 2 * (x - 26) / 18:.1f}" y="{y + 2 * (y - height + 22) / 18 + 4:.1f}" '
                    f'font-size="10" text-anchor="middle" fill="#555">{name}</text>')
    return (f'<rect x="0.5" y="0.5" width="{width - 1}" height="{height - 1}" fill="#fbfbfb" stroke="#ddd"/>'
            f'<text x="{width / 2}" y="17" text-anchor="middle" font-size="12">{html.escape(title)}</text>'
            + "".join(t for _, t in triangles) + "".join(axes))


def strip_svg(trace: Trace, by_part: dict[str, Trace], lang: str) -> str:
    """The part's strip: up to MOMENTS views where the submission and the reference differ
    most, two a row, titled with the method and the time, with a legend."""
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
    width, height = VIEW_SIZE
    columns = min(2, len(chosen))
    rows = (len(chosen) + 1) // 2
    total_w, total_h = columns * width + (columns - 1) * 8, 56 + rows * (height + 8)
    views = []
    for cell, i in enumerate(chosen):
        planes = [(placed(vertices, r_ref[i], p_ref[i]), REFERENCE_COLOUR, 0.3)]
        centre = p_ref[i]
        half = 1.1 * radius
        if finite[i]:
            planes.append((placed(vertices, r_got[i], p_got[i]), STUDENT_COLOUR, 0.85))
            centre = (p_got[i] + p_ref[i]) / 2
            half = float(np.linalg.norm(p_got[i] - p_ref[i])) / 2 + 1.1 * radius
        x, y = (cell % 2) * (width + 8), 56 + (cell // 2) * (height + 8)
        views.append(f'<g transform="translate({x} {y})">'
                     f'{view_svg(planes, faces, centre, half, f"t = {times[i]:.2f} s")}</g>')
    legend = (f'<rect x="0" y="30" width="14" height="10" fill="{STUDENT_COLOUR}" fill-opacity="0.85"/>'
              f'<text x="20" y="39" font-size="12">{html.escape(mine)}</text>'
              f'<rect x="{40 + 13 * len(mine)}" y="30" width="14" height="10" fill="{REFERENCE_COLOUR}" '
              f'fill-opacity="0.3" stroke="{REFERENCE_COLOUR}"/>'
              f'<text x="{60 + 13 * len(mine)}" y="39" font-size="12">{html.escape(reference)}</text>')
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{total_w}" height="{total_h}" '
            f'viewBox="0 0 {total_w} {total_h}" font-family="{FONTS}" role="img"><title>{html.escape(method)}</title>'
            f'<text x="{total_w / 2}" y="16" text-anchor="middle" font-size="14">{html.escape(method)}</text>'
            f'{legend}{"".join(views)}</svg>')


def drawable(trace: Trace) -> bool:
    """Whether there is something wrong to draw on these keys: a finite value of the
    submission's that is not the reference's (a mistake that shows only in other scenarios,
    or only as NaN, has no picture here; its diagnosis says where it is)."""
    got, expected = np.asarray(trace.got, dtype=float), np.asarray(trace.expected, dtype=float)
    rows = tuple(range(1, got.ndim))
    finite = np.isfinite(got).all(axis=rows)
    return bool(finite.any() and (np.abs(got - expected).max(axis=rows)[finite] > 1e-4).any())


def method_strips(motion: tuple[Trace, ...], wrong: set[str], lang: str) -> list[tuple[str, str]]:
    """(part, SVG) for each method in ``wrong`` (that lost points or was diagnosed) that has
    samples with values to draw."""
    by_part = {t.part: t for t in motion}
    return [(part, strip_svg(by_part[part], by_part, lang)) for part in PARTS_SHOWN
            if part in by_part and part in wrong and drawable(by_part[part])]
