"""Rotations and distances, in float64 numpy: the mathematics of CONTRACT.md.

Matrices are 3x3 arrays indexed [row, col]. The harness's wire format is GLM's
column-major order (ori[col][row]); ``from_glm`` and ``to_glm`` convert.
"""

from __future__ import annotations

import math

import numpy as np

SQRT8 = 2.0 * math.sqrt(2.0)


def from_glm(values) -> np.ndarray:
    """A [row, col] matrix from nine numbers in GLM's column-major order."""
    return np.asarray(values, dtype=np.float64).reshape(3, 3).T


def to_glm(matrix: np.ndarray) -> list[float]:
    """Nine numbers in GLM's column-major order."""
    return [float(v) for v in np.asarray(matrix).T.reshape(9)]


def axis_angle(axis, degrees: float) -> np.ndarray:
    """The rotation of ``degrees`` about ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    th = math.radians(degrees)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * (k @ k)


def euler_to_matrix(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """M = Ry(yaw) Rx(pitch) Rz(roll), radians (GLM's eulerAngleYXZ)."""
    cy, sy, cp, sp, cr, sr = (f(a) for a in (yaw, pitch, roll) for f in (math.cos, math.sin))
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
    rz = np.array([[cr, -sr, 0], [sr, cr, 0], [0, 0, 1]])
    return ry @ rx @ rz


def matrix_to_euler(m: np.ndarray) -> tuple[float, float, float]:
    """(yaw, pitch, roll) of CONTRACT.md: atan2(R02, R22), asin(-R12), atan2(R10, R11)."""
    return (
        math.atan2(m[0, 2], m[2, 2]),
        math.asin(max(-1.0, min(1.0, -m[1, 2]))),
        math.atan2(m[1, 0], m[1, 1]),
    )


def quat_cast(m: np.ndarray) -> np.ndarray:
    """(w, x, y, z) of a rotation matrix, with GLM's choice of sign (its quat_cast)."""
    traces = [m[0, 0] + m[1, 1] + m[2, 2], m[0, 0] - m[1, 1] - m[2, 2],
              m[1, 1] - m[0, 0] - m[2, 2], m[2, 2] - m[0, 0] - m[1, 1]]
    big = int(np.argmax(traces))
    v = math.sqrt(traces[big] + 1.0) * 0.5
    mult = 0.25 / v
    if big == 0:
        return np.array([v, (m[2, 1] - m[1, 2]) * mult, (m[0, 2] - m[2, 0]) * mult, (m[1, 0] - m[0, 1]) * mult])
    if big == 1:
        return np.array([(m[2, 1] - m[1, 2]) * mult, v, (m[1, 0] + m[0, 1]) * mult, (m[0, 2] + m[2, 0]) * mult])
    if big == 2:
        return np.array([(m[0, 2] - m[2, 0]) * mult, (m[1, 0] + m[0, 1]) * mult, v, (m[2, 1] + m[1, 2]) * mult])
    return np.array([(m[1, 0] - m[0, 1]) * mult, (m[0, 2] + m[2, 0]) * mult, (m[2, 1] + m[1, 2]) * mult, v])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """The rotation of a (w, x, y, z) quaternion (normalised first)."""
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotation_angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle of the rotation taking a to b, stably: 2 asin(||A - B||_F / 2 sqrt 2).

    Works on stacks (..., 3, 3). Sign-free by construction (a matrix has no sign),
    and exact to float precision for tiny angles, where acos of the trace is not.
    """
    d = np.linalg.norm(np.asarray(a) - np.asarray(b), axis=(-2, -1)) / SQRT8
    return 2.0 * np.arcsin(np.clip(d, 0.0, 1.0))


def nearest_rotation(m: np.ndarray) -> np.ndarray:
    """The rotation nearest to each matrix of a stack (..., 3, 3): U V^T of its SVD, with the
    sign that makes the determinant +1."""
    u, _, vt = np.linalg.svd(np.asarray(m, dtype=np.float64))
    d = np.sign(np.linalg.det(u @ vt))
    u = u * np.concatenate([np.ones(d.shape + (2,)), d[..., None]], axis=-1)[..., None, :]
    return u @ vt


def orthonormality_error(m: np.ndarray) -> np.ndarray:
    """||M^T M - I||_F, plus 2 where det M < 0 (a reflection is no rotation)."""
    m = np.asarray(m)
    gram = np.swapaxes(m, -1, -2) @ m
    err = np.linalg.norm(gram - np.eye(3), axis=(-2, -1))
    return err + 2.0 * (np.linalg.det(m) < 0)
