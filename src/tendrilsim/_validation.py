"""Input checks shared by the maths layer.

Every public function of tendrilsim validates its array arguments through these helpers so that a
bad input raises a :class:`ValueError` that names the argument, the value received and what is
allowed.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._jit import njit

__all__ = ["check_finite", "check_nonnegative", "check_points", "check_transform"]


FLOAT64 = np.dtype(np.float64)  # `a.dtype is FLOAT64`: the cheap test of the fast paths
TRANSFORM_TOL = 1e-9  # check_transform's default tolerance


def _describe(a: NDArray[np.float64]) -> str:
    if a.size <= 6:
        return np.array2string(a, precision=6)
    return f"array of shape {a.shape}"


def check_finite(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """Return ``value`` as a float64 array, raising if any element is NaN or infinite.

    Parameters
    ----------
    value : array-like
        Any numeric array.
    name : str
        The argument's name, used in the error message.

    Returns
    -------
    a : ndarray of float64
        The same values, at least 0-d.

    Raises
    ------
    ValueError
        If ``value`` is not numeric, or contains NaN or inf.
    """
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if not np.isfinite(a).all():  # (the method: half the cost of np.all for small arrays)
        raise ValueError(f"{name} must be finite (no NaN or inf), got {_describe(a)}")
    return a


def check_nonnegative(value: ArrayLike, name: str, *, strict: bool = False) -> NDArray[np.float64]:
    """Like :func:`check_finite`, and also require ``value >= 0`` (``> 0`` if ``strict``)."""
    a = check_finite(value, name)
    bad = a <= 0 if strict else a < 0
    if bad.any():
        rule = "> 0" if strict else ">= 0"
        raise ValueError(f"{name} must be {rule}, got {_describe(a)}")
    return a


def check_points(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """Return ``value`` as a finite float64 array (n, 3); a single point (3,) becomes (1, 3)."""
    a = check_finite(value, name)
    if a.ndim == 1 and a.shape[0] == 3:
        a = a[np.newaxis, :]
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n, 3) or (3,), got shape {a.shape}")
    return a


@njit(cache=True)
def is_rigid_transform(a: np.ndarray, tol: float) -> bool:  # pragma: no cover - compiled
    """Whether the (4, 4) array ``a`` passes :func:`check_transform` (one fused pass, no arrays).

    The same tests, in the same arithmetic as the checks of :func:`check_transform`: every entry
    finite, ``|a[3] - (0, 0, 0, 1)| <= tol``, ``|R^T R - I| <= tol`` entrywise and ``det R >= 0``.
    """
    for i in range(4):
        for j in range(4):
            if not math.isfinite(a[i, j]):
                return False
    if abs(a[3, 0]) > tol or abs(a[3, 1]) > tol or abs(a[3, 2]) > tol or abs(a[3, 3] - 1.0) > tol:
        return False
    for i in range(3):
        for j in range(3):
            g = a[0, i] * a[0, j] + a[1, i] * a[1, j] + a[2, i] * a[2, j]
            if abs(g - (1.0 if i == j else 0.0)) > tol:
                return False
    det = (
        a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
        - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
        + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0])
    )
    return det >= 0.0


def check_transform(
    value: ArrayLike, name: str, *, tol: float = TRANSFORM_TOL
) -> NDArray[np.float64]:
    """Return ``value`` as a (4, 4) homogeneous rigid transform, or raise.

    Checks the shape, finiteness, the last row ``[0, 0, 0, 1]`` and that the rotation block is
    orthonormal with determinant +1 to within ``tol``. A float64 (4, 4) array that passes is
    returned as it is, after one compiled check (:func:`is_rigid_transform`).
    """
    if (
        type(value) is np.ndarray
        and value.dtype is FLOAT64
        and value.shape == (4, 4)
        and is_rigid_transform(value, tol)
    ):
        return value
    a = check_finite(value, name)
    if a.shape != (4, 4):
        raise ValueError(f"{name} must have shape (4, 4), got shape {a.shape}")
    if not np.allclose(a[3], [0.0, 0.0, 0.0, 1.0], atol=tol, rtol=0.0):
        raise ValueError(f"{name} must have last row [0, 0, 0, 1], got {a[3]}")
    R = a[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=tol, rtol=0.0) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} must have an orthonormal rotation block with determinant +1")
    return a
