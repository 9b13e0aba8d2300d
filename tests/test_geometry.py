"""The comparators: rotation distance, the rotation check, the long-arc test."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from grader import geometry
from grader.diagnose_functions import on_long_arc


def test_small_angles_are_resolved_where_acos_of_the_trace_fails():
    a = np.eye(3, dtype=np.float32)
    b = geometry.axis_angle([0, 1, 0], math.degrees(2e-4)).astype(np.float32)
    stable = geometry.rotation_angle_between(a.astype(float), b.astype(float))
    naive = math.acos(min(1.0, float(np.float32((np.trace(a.T @ b) - 1) / 2))))
    assert abs(stable - 2e-4) < 1e-6
    assert abs(naive - 2e-4) > 1e-5  # float32 cannot see it this way


def test_distance_is_the_rotation_angle_and_sign_free():
    rng = np.random.default_rng(0)
    for _ in range(50):
        ra, rb = Rotation.random(2, random_state=rng)
        expected = (ra.inv() * rb).magnitude()
        assert abs(geometry.rotation_angle_between(ra.as_matrix(), rb.as_matrix()) - expected) < 1e-9
        q = ra.as_quat()  # q and -q: one matrix, distance zero
        assert geometry.rotation_angle_between(Rotation.from_quat(q).as_matrix(),
                                               Rotation.from_quat(-q).as_matrix()) < 1e-9


def test_quat_cast_matches_scipy_up_to_sign_and_follows_glm_sign():
    rng = np.random.default_rng(1)
    for r in Rotation.random(100, random_state=rng):
        x, y, z, w = r.as_quat()
        q = geometry.quat_cast(r.as_matrix())
        assert min(np.abs(q - [w, x, y, z]).max(), np.abs(q + [w, x, y, z]).max()) < 1e-9
        assert q[np.argmax(np.abs(q))] > 0  # GLM makes the largest component positive
    half_turn = geometry.axis_angle([1, 0, 0], 180)
    assert np.allclose(geometry.quat_cast(half_turn), [0, 1, 0, 0], atol=1e-12)


def test_reflections_and_scaled_matrices_are_not_rotations():
    assert geometry.orthonormality_error(np.eye(3)) < 1e-12
    assert geometry.orthonormality_error(np.diag([1.0, 1.0, -1.0])) >= 2
    assert geometry.orthonormality_error(0.9 * np.eye(3)) > 0.1


def test_long_arc_is_told_from_the_short_arc_and_from_elsewhere():
    a, b = geometry.axis_angle([0, 0, 1], 0), geometry.axis_angle([0, 0, 1], 120)
    short = geometry.axis_angle([0, 0, 1], 60)
    long = geometry.axis_angle([0, 0, 1], -120)  # halfway along 240 degrees the other way
    elsewhere = geometry.axis_angle([1, 0, 0], 60)
    assert not on_long_arc(a, b, short, 1e-3)
    assert on_long_arc(a, b, long, 1e-3)
    assert not on_long_arc(a, b, elsewhere, 1e-3)
    assert not on_long_arc(a, a, a, 1e-3)
