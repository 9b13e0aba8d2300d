"""The animated model as a trimesh mesh, read from the template's model_mesh.h, so
that an error can be told in model units: how far the model's vertices land."""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

from typing import TYPE_CHECKING

import numpy as np

from .build import Sources

if TYPE_CHECKING:
    import trimesh


def _array(text: str, name: str) -> np.ndarray:
    body = re.search(rf"{name}\[\]\[3\]\s*=\s*\{{(.*?)\}};", text, re.S)
    if not body:
        raise ValueError(f"model_mesh.h has no {name}")
    code = re.sub(r"//[^\n]*", "", body.group(1))
    numbers = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", code)]
    return np.array(numbers).reshape(-1, 3)


@lru_cache(maxsize=4)
def load_model(header: Path = Sources().template_dir / "model_mesh.h") -> "trimesh.Trimesh":
    """The paper plane of model_mesh.h (trimesh is imported here: it takes half a second)."""
    import trimesh

    text = header.read_text(encoding="utf-8")
    return trimesh.Trimesh(_array(text, "kModelVertices"), _array(text, "kModelFaces").astype(int), process=False)


def pose(rotation: np.ndarray, position=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A 4x4 transform."""
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = position
    return t


def vertex_error(got: np.ndarray, expected: np.ndarray, mesh: "trimesh.Trimesh | None" = None) -> float:
    """The largest distance between a vertex placed by ``got`` and by ``expected`` (4x4 poses)."""
    import trimesh

    mesh = mesh or load_model()
    a = trimesh.transform_points(mesh.vertices, got)
    b = trimesh.transform_points(mesh.vertices, expected)
    return float(np.linalg.norm(a - b, axis=1).max())
