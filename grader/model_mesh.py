"""The animated model, read from the template's model_mesh.h, so that an error can be told
in model units (how far the model's vertices land) and the pictures can draw it. Plain
numpy: the grading path must not pay trimesh's half a second of import for a dozen
vertices (tests/test_model_mesh.py checks these against trimesh's own)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .build import Sources


@dataclass(frozen=True)
class Mesh:
    """The model's vertices (n x 3) and triangles (m x 3 vertex indices)."""

    vertices: np.ndarray
    faces: np.ndarray


def _array(text: str, name: str) -> np.ndarray:
    body = re.search(rf"{name}\[\]\[3\]\s*=\s*\{{(.*?)\}};", text, re.S)
    if not body:
        raise ValueError(f"model_mesh.h has no {name}")
    code = re.sub(r"//[^\n]*", "", body.group(1))
    numbers = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", code)]
    return np.array(numbers).reshape(-1, 3)


@lru_cache(maxsize=4)
def load_model(header: Path = Sources().template_dir / "model_mesh.h") -> Mesh:
    """The paper plane of model_mesh.h."""
    text = header.read_text(encoding="utf-8")
    vertices, faces = _array(text, "kModelVertices"), _array(text, "kModelFaces").astype(int)
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise ValueError("model_mesh.h has a face with a vertex it does not list")
    vertices.flags.writeable = faces.flags.writeable = False
    return Mesh(vertices, faces)


def pose(rotation: np.ndarray, position=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A 4x4 transform."""
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = position
    return t


def transform_points(points: np.ndarray, transform: np.ndarray) -> np.ndarray:
    """Points (n x 3) moved by a 4x4 transform."""
    return points @ transform[:3, :3].T + transform[:3, 3]


def vertex_error(got: np.ndarray, expected: np.ndarray, mesh: Mesh | None = None) -> float:
    """The largest distance between a vertex placed by ``got`` and by ``expected`` (4x4 poses)."""
    mesh = mesh or load_model()
    a = transform_points(mesh.vertices, got)
    b = transform_points(mesh.vertices, expected)
    return float(np.linalg.norm(a - b, axis=1).max())
