"""The model's error in model units, measured without trimesh (which the grading path no
longer imports), agrees with trimesh's own transform of the same mesh, for random poses
(broken copy tried: the rotation applied transposed: the errors differ)."""

from __future__ import annotations

import numpy as np
import trimesh

from grader.model_mesh import load_model, pose, transform_points, vertex_error


def _random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def test_the_vertex_error_is_trimeshs():
    mesh = load_model()
    reference = trimesh.Trimesh(np.array(mesh.vertices), np.array(mesh.faces), process=False)
    rng = np.random.default_rng(20261224)
    for _ in range(50):
        got, expected = (pose(_random_rotation(rng), rng.normal(size=3) * 3) for _ in range(2))
        np.testing.assert_allclose(transform_points(mesh.vertices, got),
                                   trimesh.transform_points(reference.vertices, got), atol=1e-12)
        theirs = np.linalg.norm(trimesh.transform_points(reference.vertices, got)
                                - trimesh.transform_points(reference.vertices, expected), axis=1).max()
        assert abs(vertex_error(got, expected) - theirs) < 1e-12


def test_the_mesh_is_the_templates_plane():
    mesh = load_model()
    assert mesh.vertices.shape[1] == 3 and mesh.faces.shape[1] == 3 and len(mesh.faces) >= 4
    assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.vertices)
    assert not mesh.vertices.flags.writeable, "the cached mesh cannot be changed by a caller"
