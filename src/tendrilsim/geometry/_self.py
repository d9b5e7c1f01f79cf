"""Self-distance of a chain of segments: how close a tendril comes to itself.

A coil must not pass through itself: the centre lines of chords that are far apart along the
tendril (more than ``min_separation`` of arc length, e.g. half a turn) must stay at least a
tendril diameter apart. :func:`chain_self_distance` finds the smallest such distance with a
uniform grid (O(n) for a chain that does not fold onto itself everywhere), exactly for segments.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._jit import njit

__all__ = [
    "chain_close_pairs",
    "chain_self_distance",
    "segment_pairs_closest",
    "segment_segment_distance",
]


@njit(cache=True)
def _seg_seg_st(
    p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Parameters ``(s, t)`` of the closest points ``p0 + s (p1 - p0)``, ``q0 + t (q1 - q0)`` of
    two segments (Ericson, Real-Time Collision Detection, 5.1.9, with the degenerate cases)."""
    d1 = p1 - p0
    d2 = q1 - q0
    r = p0 - q0
    a = np.dot(d1, d1)
    e = np.dot(d2, d2)
    f = np.dot(d2, r)
    if a <= 1e-300 and e <= 1e-300:
        return 0.0, 0.0
    if a <= 1e-300:
        s = 0.0
        t = min(max(f / e, 0.0), 1.0)
    else:
        c = np.dot(d1, r)
        if e <= 1e-300:
            t = 0.0
            s = min(max(-c / a, 0.0), 1.0)
        else:
            b = np.dot(d1, d2)
            den = a * e - b * b
            s = min(max((b * f - c * e) / den, 0.0), 1.0) if den > 1e-300 * a * e else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t = 0.0
                s = min(max(-c / a, 0.0), 1.0)
            elif t > 1.0:
                t = 1.0
                s = min(max((b - c) / a, 0.0), 1.0)
    return s, t


@njit(cache=True)
def _seg_seg(
    p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray
) -> float:  # pragma: no cover - compiled
    """Closest distance between segments p0p1 and q0q1."""
    s, t = _seg_seg_st(p0, p1, q0, q1)
    w = (p0 - q0) + s * (p1 - p0) - t * (q1 - q0)
    return math.sqrt(np.dot(w, w))


@njit(cache=True)
def _pairs_st(
    p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray
) -> np.ndarray:  # pragma: no cover - compiled
    out = np.empty((p0.shape[0], 2))
    for k in range(p0.shape[0]):
        s, t = _seg_seg_st(p0[k], p1[k], q0[k], q1[k])
        out[k, 0] = s
        out[k, 1] = t
    return out


@njit(cache=True)
def _close_pairs(
    P: np.ndarray, arclength: np.ndarray, min_sep: float, within: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Every pair of chords ``i < j`` at least ``min_sep`` apart along the chain whose distance is
    at most ``within[i] + within[j]``: the pairs (k, 2), the distances (k,), the closest points'
    parameters (k, 2). Brute force: for the short chains of a robot (tens of links)."""
    m = P.shape[0] - 1
    cap = max(1, m * m)
    pairs = np.empty((cap, 2), dtype=np.int64)
    dist = np.empty(cap)
    st = np.empty((cap, 2))
    k = 0
    for i in range(m):
        for j in range(i + 1, m):
            if arclength[j] - arclength[i + 1] < min_sep:
                continue
            s, t = _seg_seg_st(P[i], P[i + 1], P[j], P[j + 1])
            w = (P[i] - P[j]) + s * (P[i + 1] - P[i]) - t * (P[j + 1] - P[j])
            d = math.sqrt(np.dot(w, w))
            if d <= within[i] + within[j]:
                pairs[k, 0] = i
                pairs[k, 1] = j
                dist[k] = d
                st[k, 0] = s
                st[k, 1] = t
                k += 1
    return pairs[:k], dist[:k], st[:k]


@njit(cache=True)
def _self_distance(
    P: np.ndarray, arclength: np.ndarray, min_sep: float, reach: float
) -> tuple[float, int, int]:  # pragma: no cover - compiled
    m = P.shape[0] - 1
    best = math.inf
    bi = -1
    bj = -1
    if m < 2:
        return best, bi, bj
    lmax = 0.0
    for i in range(m):
        d = P[i + 1] - P[i]
        lmax = max(lmax, math.sqrt(np.dot(d, d)))
    h = max(reach + lmax, 1e-300)
    lo = P[0].copy()
    for i in range(m + 1):
        for r in range(3):
            lo[r] = min(lo[r], P[i, r])
    # cell of each segment's midpoint, sorted so that each cell's segments are contiguous
    keys = np.empty(m, dtype=np.int64)
    cells = np.empty((m, 3), dtype=np.int64)
    span = np.zeros(3, dtype=np.int64)
    for i in range(m):
        for r in range(3):
            c = math.floor((0.5 * (P[i, r] + P[i + 1, r]) - lo[r]) / h)
            cells[i, r] = c
            span[r] = max(span[r], c + 1)
    for i in range(m):
        keys[i] = (cells[i, 0] * (span[1] + 2) + cells[i, 1]) * (span[2] + 2) + cells[i, 2]
    order = np.argsort(keys)
    sk = keys[order]
    for i in range(m):
        for dx in range(-1, 2):
            for dy in range(-1, 2):
                for dz in range(-1, 2):
                    cx = cells[i, 0] + dx
                    cy = cells[i, 1] + dy
                    cz = cells[i, 2] + dz
                    if cx < 0 or cy < 0 or cz < 0:
                        continue
                    key = (cx * (span[1] + 2) + cy) * (span[2] + 2) + cz
                    k = np.searchsorted(sk, key)
                    while k < m and sk[k] == key:
                        j = order[k]
                        k += 1
                        if j <= i or arclength[j] - arclength[i + 1] < min_sep:
                            continue
                        d = _seg_seg(P[i], P[i + 1], P[j], P[j + 1])
                        if d < best:
                            best = d
                            bi = i
                            bj = j
    if best > reach:
        return math.inf, -1, -1
    return best, bi, bj


def segment_segment_distance(p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike) -> float:
    """Closest distance between two segments, m.

    Parameters
    ----------
    p0, p1, q0, q1 : array-like, shape (3,)
        The segments' ends.

    Examples
    --------
    Two skew unit segments one apart:

    >>> segment_segment_distance([0, 0, 0], [1, 0, 0], [0.5, -0.5, 1], [0.5, 0.5, 1])
    1.0
    """
    a = [np.asarray(x, dtype=np.float64).reshape(3) for x in (p0, p1, q0, q1)]
    return float(_seg_seg(*a))


def chain_self_distance(
    points: ArrayLike, min_separation: float, reach: float
) -> tuple[float, int, int]:
    """Smallest distance between the chords of a chain that are far apart along it.

    Parameters
    ----------
    points : array-like, shape (m + 1, 3)
        The chain's nodes, m: chord ``i`` runs from node ``i`` to node ``i + 1``.
    min_separation : float
        Only chords at least this far apart in arc length (measured along the chords, from the
        end of the earlier one to the start of the later one) count, m.
    reach : float
        Distances above this are not searched for (the grid's cell size), m.

    Returns
    -------
    distance : float
        The smallest distance, m; ``inf`` if none is within ``reach``.
    i, j : int
        The two chords (-1 if none).

    Examples
    --------
    A straight chain is as far from itself as the arc between its chords; a hairpin is not:

    >>> line = [[0, 0, z] for z in range(5)]
    >>> chain_self_distance(line, 1.5, 10.0)
    (2.0, 0, 3)
    >>> chain_self_distance(line, 1.5, 1.0)  # nothing within reach
    (inf, -1, -1)
    >>> pin = [[0, 0, 0], [0, 0, 1], [0, 0, 2], [0.3, 0, 2], [0.3, 0, 1], [0.3, 0, 0]]
    >>> d, i, j = chain_self_distance(pin, 1.5, 10.0)
    >>> round(d, 12), i, j
    (0.3, 0, 4)
    """
    P = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    if not np.all(np.isfinite(P)):
        raise ValueError("points must be finite")
    if not (min_separation >= 0 and reach > 0):
        raise ValueError(
            f"min_separation >= 0 and reach > 0 required, got {min_separation}, {reach}"
        )
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    d, i, j = _self_distance(P, s, float(min_separation), float(reach))
    return float(d), int(i), int(j)


def chain_close_pairs(
    points: ArrayLike, min_separation: float, within: ArrayLike
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Every pair of chords of a chain, far apart along it, that come within a given distance.

    Parameters
    ----------
    points : array-like, shape (m + 1, 3)
        The chain's nodes, m: chord ``i`` runs from node ``i`` to node ``i + 1``.
    min_separation : float
        Only chords at least this far apart in arc length count (as
        :func:`chain_self_distance`), m.
    within : array-like, shape (m,)
        Per chord, m: a pair ``(i, j)`` is returned where its distance is at most
        ``within[i] + within[j]`` (for bodies of radius ``r``: ``r + tolerance``).

    Returns
    -------
    pairs : ndarray of int, shape (k, 2)
        The chords ``i < j``.
    distance : ndarray, shape (k,)
        Their distances, m.
    near_i, near_j : ndarray, shape (k, 3)
        The closest points on chord ``i`` and on chord ``j``, m.

    Examples
    --------
    A hairpin's two legs, 0.3 apart (chords 1 and 3 are too near along the chain to count):

    >>> pin = [[0, 0, 0], [0, 0, 1], [0, 0, 2], [0.3, 0, 2], [0.3, 0, 1], [0.3, 0, 0]]
    >>> pairs, d, a, b = chain_close_pairs(pin, 1.5, [0.2] * 5)
    >>> pairs.tolist(), [round(float(x), 12) for x in d]
    ([[0, 4]], [0.3])
    """
    P = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    w = np.ascontiguousarray(within, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(P)):
        raise ValueError("points must be finite")
    if w.shape[0] != P.shape[0] - 1:
        raise ValueError(
            f"within must have one value per chord ({P.shape[0] - 1}), got {w.shape[0]}"
        )
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    pairs, d, st = _close_pairs(P, s, float(min_separation), w)
    i, j = pairs[:, 0], pairs[:, 1]
    near_i = P[i] + st[:, :1] * (P[i + 1] - P[i])
    near_j = P[j] + st[:, 1:] * (P[j + 1] - P[j])
    return pairs, d, near_i, near_j


def segment_pairs_closest(
    p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Closest points of pairs of segments, ``p0 p1`` against ``q0 q1`` row by row.

    Parameters
    ----------
    p0, p1, q0, q1 : array-like, shape (k, 3)
        The segments' ends, m.

    Returns
    -------
    distance : ndarray, shape (k,)
        m.
    near_p, near_q : ndarray, shape (k, 3)
        The closest point on each ``p`` segment and on each ``q`` segment, m.

    Examples
    --------
    >>> d, a, b = segment_pairs_closest([[0, 0, 0]], [[1, 0, 0]], [[0.5, -0.5, 1]], [[0.5, 0.5, 1]])
    >>> float(d[0]), a[0].tolist(), b[0].tolist()
    (1.0, [0.5, 0.0, 0.0], [0.5, 0.0, 1.0])
    """
    a = [np.ascontiguousarray(x, dtype=np.float64).reshape(-1, 3) for x in (p0, p1, q0, q1)]
    st = _pairs_st(*a)
    near_p = a[0] + st[:, :1] * (a[1] - a[0])
    near_q = a[2] + st[:, 1:] * (a[3] - a[2])
    return np.linalg.norm(near_q - near_p, axis=1), near_p, near_q
