"""The report's interactive 3D view (viewer/src/viewer.js, three.js, bundled at set-up into
viewer/dist/viewer.js): the paper plane flying along the student's curve and the
reference's, per graded method. The report holds the bundle as its one script, allowed by
its hash in the report's Content-Security-Policy, and the numbers it shows as a JSON data
block: samples of the grading, never text or code of the submission's."""

from __future__ import annotations

import base64
import hashlib
import html
import json
import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import catalogue, geometry
from ..model_mesh import load_model
from ..result import Report
from .method_strip import PARTS_SHOWN, poses
from .plots import jumps_at_keys
from .words import stub_parts

BUNDLE = Path(__file__).resolve().parents[2] / "viewer" / "dist" / "viewer.js"
WORDS = ("play", "pause", "time", "method", "legend", "no_webgl", "title", "largest", "reset")


@lru_cache(maxsize=1)
def bundle() -> str | None:
    """The viewer's script as ci/setup.sh built it, or None where it was not built (a bare
    `pip install .`: the report then has no 3D view)."""
    try:
        script = BUNDLE.read_text(encoding="utf-8")
    except OSError:
        return None
    return None if "</script" in script.lower() else script  # inline, it must not end its own element


def script_hash() -> str | None:
    """The bundle's CSP source ('sha256-...'), or None."""
    script = bundle()
    if script is None:
        return None
    return "'sha256-" + base64.b64encode(hashlib.sha256(script.encode("utf-8")).digest()).decode() + "'"


def _numbers(rows: np.ndarray, digits: int = 5) -> list:
    """Rows of floats for JSON: non-finite values become null (the view hides the plane there)."""
    return [[round(float(x), digits) if math.isfinite(x) else None for x in row] for row in rows]


def _quaternions(rotations: np.ndarray) -> np.ndarray:
    """three.js's (x, y, z, w) of each rotation (rows of NaN where it is none)."""
    out = np.full((len(rotations), 4), np.nan)
    for i, m in enumerate(rotations):
        if np.isfinite(m).all():
            w, x, y, z = geometry.quat_cast(m)
            out[i] = (x, y, z, w)
    return out


def motion_data(report: Report, lang: str) -> dict | None:
    """What the view shows: each graded method's samples (the student's and the reference's
    poses), the model, the keys, the words; None without samples."""
    by_part = {t.part: t for t in report.motion}
    stubs = set(stub_parts(report))
    shown = [p for p in PARTS_SHOWN if p in by_part and p not in stubs]
    if not shown:
        return None
    lost = [p.id for p in report.parts if p.score < p.max_score]
    shown.sort(key=lambda p: p not in lost)  # a method that lost points first
    methods = []
    for part in shown:
        p_got, r_got, p_ref, r_ref = poses(by_part[part], by_part)
        methods.append({"part": part, "title": catalogue.part_title(part, lang),
                        "times": [round(float(t), 5) for t in by_part[part].times],
            "student": {"positions": _numbers(p_got), "quaternions": _numbers(_quaternions(r_got)),
                        "breaks": jumps_at_keys(p_got, by_part[part].times, by_part[part].keys)},
            "reference": {"positions": _numbers(p_ref), "quaternions": _numbers(_quaternions(r_ref))}})
    mesh = load_model()
    keys = by_part[shown[0]].keys
    return {"methods": methods, "duration": round(float(by_part[shown[0]].times[-1]), 5),
            "keys": [list(k.pos) for k in keys], "key_times": [round(float(k.time), 5) for k in keys],
            "model": {"vertices": _numbers(np.asarray(mesh.vertices)), "faces": np.asarray(mesh.faces).tolist()},
            "words": {w: catalogue.phrase(f"viewer_{w}", lang) for w in WORDS}}


def viewer_html(report: Report, lang: str) -> str:
    """The view's container, its data and its script ('' where there is no bundle or no data)."""
    script, data = bundle(), motion_data(report, lang)
    if script is None or data is None:
        return ""
    text = json.dumps(data, ensure_ascii=False, allow_nan=False, separators=(",", ":")).replace("<", "\\u003c")
    title = html.escape(catalogue.phrase("viewer_title", lang))
    return (f'<h2>{title}</h2><div class="kf-viewer" data-kf-viewer></div>'
            f'<script type="application/json" id="kf-motion">{text}</script><script>{script}</script>')
