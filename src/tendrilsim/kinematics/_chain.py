"""Chains of constant-curvature sections: frames of every section end."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._validation import FLOAT64, check_transform
from tendrilsim.kinematics._constant_curvature import _broadcast
from tendrilsim.kinematics._kernels import (
    chain_frames_at_into,
    chain_frames_checked,
    chain_frames_into,
)

__all__ = ["chain_frames"]

_empty = np.empty
_IDENTITY = np.eye(4)
_IDENTITY.setflags(write=False)


def _chain_inputs(
    curvature: ArrayLike, length: ArrayLike, phi: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    k, l, p = _broadcast(curvature, length, phi)
    if k.ndim > 1:
        raise ValueError(
            "curvature, length and phi must be scalars or 1-d (one value per section), "
            f"got shape {k.shape}"
        )
    k, l, p = (np.ascontiguousarray(np.atleast_1d(a), dtype=np.float64) for a in (k, l, p))
    return k, l, p


def chain_frames(
    curvature: ArrayLike,
    length: ArrayLike,
    phi: ArrayLike,
    base: ArrayLike | None = None,
    *,
    out: NDArray[np.float64] | None = None,
    at: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """Frames of a chain of sections, from the base to the tip.

    Section ``i`` starts at frame ``i`` and ends at frame ``i + 1``; its ``phi`` is measured in
    frame ``i``. ``frames[i + 1] = frames[i] @ section_transform(k[i], l[i], phi[i])``.

    Parameters
    ----------
    curvature : array-like, shape (n,) or scalar
        1/m, one per section (a scalar is broadcast to the other arguments).
    length : array-like, shape (n,) or scalar
        Section arc lengths in m, ``>= 0``.
    phi : array-like, shape (n,) or scalar
        Bending-plane angles in rad.
    base : array-like, shape (4, 4), optional
        Pose of the chain's base in the world (the stem frame); identity by default.
    out : ndarray, shape (n + 1, 4, 4), optional
        Array to write into (float64, C-contiguous).
    at : array-like of int, shape (m,), optional
        Only these frames (indices in ``0..n``, ascending): the result has shape (m, 4, 4) and
        the memory used is O(m) (drawing a chain of a million sections). ``out`` is ignored.

    Returns
    -------
    frames : ndarray, shape (n + 1, 4, 4) (or (m, 4, 4) with ``at``)
        ``frames[0]`` is ``base``; ``frames[i + 1]`` the end of section ``i``.
    """
    # fast path: float64 arrays (any strides) are used as they are, and the checks are fused into
    # the kernel (shapes, finiteness, l >= 0, the base); if one fails, the general path below
    # raises its error
    kk: Any = curvature
    ll: Any = length
    pp: Any = phi
    B: Any = _IDENTITY if base is None else base
    if (
        type(kk) is type(ll) is type(pp) is type(B) is np.ndarray
        and kk.dtype is ll.dtype is pp.dtype is B.dtype is FLOAT64
        and kk.ndim == ll.ndim == pp.ndim == 1
        and B.ndim == 2
        and (out is None or _good_out(out, kk.shape[0]))
        and at is None
    ):
        F = _empty((kk.shape[0] + 1, 4, 4)) if out is None else out
        if chain_frames_checked(kk, ll, pp, B, F):
            return F
    k, l, p = _chain_inputs(curvature, length, phi)
    B = _IDENTITY if base is None else check_transform(base, "base")
    n = k.shape[0]
    if at is not None:
        idx = np.ascontiguousarray(at, dtype=np.int64).reshape(-1)
        if idx.size and (idx[0] < 0 or idx[-1] > n or np.any(np.diff(idx) < 0)):
            raise ValueError(f"at must be ascending frame indices in 0..{n}")
        sel = np.empty((idx.shape[0], 4, 4))
        chain_frames_at_into(k, l, p, np.ascontiguousarray(B), idx, sel)
        return sel
    if out is None:
        out = np.empty((n + 1, 4, 4))
    elif not _good_out(out, n):
        raise ValueError(
            f"out must be a C-contiguous float64 array of shape {(n + 1, 4, 4)}, got "
            f"{out.dtype} {out.shape}"
        )
    chain_frames_into(k, l, p, B, out)
    return out


def _good_out(out: NDArray[np.float64], n: int) -> bool:
    """Whether ``out`` can hold the frames of ``n`` sections."""
    return out.shape == (n + 1, 4, 4) and out.dtype == np.float64 and out.flags.c_contiguous
