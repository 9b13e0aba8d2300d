"""Comparators: pure functions from two sample arrays to errors, in the units the
tolerances use (relative distance for positions, radians for orientations)."""

from __future__ import annotations

import numpy as np

from . import geometry
from .rubric import POSITION_PARTS, Tolerance


def as_rotations(samples: np.ndarray) -> np.ndarray:
    """(q, 9) samples in GLM order as (q, 3, 3) [row, col] matrices."""
    return samples.reshape(-1, 3, 3).transpose(0, 2, 1)


def position_errors(got: np.ndarray, expected: np.ndarray, size: float) -> np.ndarray:
    """Distance relative to the scenario's extent; inf where got is not finite."""
    err = np.linalg.norm(got - expected, axis=-1) / size
    return np.where(np.isfinite(got).all(axis=-1), err, np.inf)


def orientation_errors(got: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Angle between the rotations, radians; inf where got is not finite."""
    finite = np.isfinite(got).all(axis=(-2, -1))
    safe = np.where(finite[..., None, None], got, 0.0)
    return np.where(finite, geometry.rotation_angle_between(safe, expected), np.inf)


def not_rotation(got: np.ndarray, tol: Tolerance) -> np.ndarray:
    """True where a finite matrix is no rotation."""
    finite = np.isfinite(got).all(axis=(-2, -1))
    safe = np.where(finite[..., None, None], got, np.eye(3))
    return geometry.orthonormality_error(safe) > tol.orthonormality


def sample_errors(part: str, got: np.ndarray, expected: np.ndarray, size: float) -> np.ndarray:
    """Errors of a function part's samples, (q,)."""
    if part in POSITION_PARTS:
        return position_errors(got, expected, size)
    return orientation_errors(as_rotations(got), as_rotations(expected))


def tolerance_of(part: str, tol: Tolerance) -> float:
    """The tolerance that sample_errors is held to."""
    return tol.position_relative if part in POSITION_PARTS else tol.orientation_rad


def samples_pass(part: str, got: np.ndarray, expected: np.ndarray, size: float, tol: Tolerance) -> np.ndarray:
    """Which samples are right: close enough, and for orientations a rotation."""
    ok = sample_errors(part, got, expected, size) <= tolerance_of(part, tol)
    if part not in POSITION_PARTS:
        ok &= ~not_rotation(as_rotations(got), tol)
    return ok


def same_behaviour(part: str, a: np.ndarray, b: np.ndarray, size: float, tol: Tolerance) -> bool:
    """Whether two implementations agree on every sample (non-finite agrees with non-finite)."""
    finite_a, finite_b = np.isfinite(a).all(axis=-1), np.isfinite(b).all(axis=-1)
    if not np.array_equal(finite_a, finite_b):
        return False
    both = finite_a
    if not both.any():
        return True
    errors = sample_errors(part, a[both], b[both], size)
    return bool((errors <= tol.same_mistake_factor * tolerance_of(part, tol)).all())
