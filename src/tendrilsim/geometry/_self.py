"""Self-distance of a chain of segments: how close a tendril comes to itself.

A coil must not pass through itself: the centre lines of chords that are far apart along the
tendril (more than ``min_separation`` of arc length, e.g. half a turn) must stay at least a
tendril diameter apart. :func:`chain_self_distance` finds the smallest such distance exactly for
segments, culling with a bounding chord per block of about ``sqrt(n)`` chords (the nearest
blocks first): about O(n) for a chain that does not fold onto itself everywhere.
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
def _point_seg(P: np.ndarray, k: int, a: int, b: int) -> float:  # pragma: no cover - compiled
    """Distance from node ``k`` to the segment from node ``a`` to node ``b``."""
    d0, d1, d2 = P[b, 0] - P[a, 0], P[b, 1] - P[a, 1], P[b, 2] - P[a, 2]
    w0, w1, w2 = P[k, 0] - P[a, 0], P[k, 1] - P[a, 1], P[k, 2] - P[a, 2]
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0 if dd <= 1e-300 else min(max((w0 * d0 + w1 * d1 + w2 * d2) / dd, 0.0), 1.0)
    q0, q1, q2 = w0 - t * d0, w1 - t * d1, w2 - t * d2
    return math.sqrt(q0 * q0 + q1 * q1 + q2 * q2)


@njit(cache=True)
def _seg_seg_nodes(P: np.ndarray, a0: int, a1: int, b0: int, b1: int) -> float:  # pragma: no cover
    """Closest distance between the segments ``P[a0] P[a1]`` and ``P[b0] P[b1]`` (the arithmetic
    of :func:`_seg_seg_st`, in scalars: no temporary arrays)."""
    d10, d11, d12 = P[a1, 0] - P[a0, 0], P[a1, 1] - P[a0, 1], P[a1, 2] - P[a0, 2]
    d20, d21, d22 = P[b1, 0] - P[b0, 0], P[b1, 1] - P[b0, 1], P[b1, 2] - P[b0, 2]
    r0, r1, r2 = P[a0, 0] - P[b0, 0], P[a0, 1] - P[b0, 1], P[a0, 2] - P[b0, 2]
    a = d10 * d10 + d11 * d11 + d12 * d12
    e = d20 * d20 + d21 * d21 + d22 * d22
    f = d20 * r0 + d21 * r1 + d22 * r2
    if a <= 1e-300 and e <= 1e-300:
        s = 0.0
        t = 0.0
    elif a <= 1e-300:
        s = 0.0
        t = min(max(f / e, 0.0), 1.0)
    else:
        c = d10 * r0 + d11 * r1 + d12 * r2
        if e <= 1e-300:
            t = 0.0
            s = min(max(-c / a, 0.0), 1.0)
        else:
            b = d10 * d20 + d11 * d21 + d12 * d22
            den = a * e - b * b
            s = min(max((b * f - c * e) / den, 0.0), 1.0) if den > 1e-300 * a * e else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t = 0.0
                s = min(max(-c / a, 0.0), 1.0)
            elif t > 1.0:
                t = 1.0
                s = min(max((b - c) / a, 0.0), 1.0)
    x0 = r0 + s * d10 - t * d20
    x1 = r1 + s * d11 - t * d21
    x2 = r2 + s * d12 - t * d22
    return math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)


@njit(cache=True)
def _self_distance_brute(
    P: np.ndarray, arclength: np.ndarray, min_sep: float, reach: float
) -> tuple[float, int, int]:  # pragma: no cover - compiled
    """The reference of :func:`_self_distance`: every pair, by :func:`_seg_seg`, the first
    (smallest ``i``, then ``j``) of the nearest. O(m^2): for the tests."""
    m = P.shape[0] - 1
    best = math.inf
    bi = -1
    bj = -1
    for i in range(m):
        for j in range(i + 1, m):
            if arclength[j] - arclength[i + 1] < min_sep:
                continue
            d = _seg_seg(P[i], P[i + 1], P[j], P[j + 1])
            if d < best:
                best = d
                bi = i
                bj = j
    if best > reach:
        return math.inf, -1, -1
    return best, bi, bj


@njit(cache=True)
def _self_distance(
    P: np.ndarray, arclength: np.ndarray, min_sep: float, reach: float
) -> tuple[float, int, int]:  # pragma: no cover - compiled
    """As :func:`_self_distance_brute` (the same distance to the bit, the same pair), with
    bounding chords: the chain in blocks of ``B`` chords, each bounded by the chord of its end
    nodes and the largest distance of its nodes from it (every point of the block lies within
    that of the chord: the distance to a segment is convex). A pair of blocks, then a chord
    against a block, is skipped where that bound is above the nearest distance found (or
    ``reach``); the pairs of blocks are visited nearest bound first."""
    m = P.shape[0] - 1
    if m < 2:
        return math.inf, -1, -1
    B = max(16, int(math.sqrt(m)))
    nb = (m + B - 1) // B
    start = np.empty(nb, dtype=np.int64)
    stop = np.empty(nb, dtype=np.int64)  # the block's last node (its chords end there)
    dev = np.empty(nb)
    scale = 0.0
    for i in range(m + 1):
        for r in range(3):
            scale = max(scale, abs(P[i, r]))
    for k in range(nb):
        a = k * B
        b = min(m, (k + 1) * B)
        start[k] = a
        stop[k] = b
        w = 0.0
        for i in range(a + 1, b):
            w = max(w, _point_seg(P, i, a, b))
        dev[k] = w
    # a margin for the rounding of the bounds (their error is a few ulps of the coordinates)
    eps = 1e-12 * (scale + reach) + 1e-300
    cap = max(reach, 0.0) + eps
    # the pairs of blocks within reach, by their bound
    npair = 0
    pa = np.empty(nb * (nb + 1) // 2 if nb < 4096 else 16 * nb, dtype=np.int64)
    pb = np.empty(pa.shape[0], dtype=np.int64)
    pl = np.empty(pa.shape[0])
    for ka in range(nb):
        for kb in range(ka, nb):
            # the farthest apart of the two blocks' chords along the chain
            if arclength[stop[kb] - 1] - arclength[start[ka] + 1] < min_sep:
                continue
            lb = _seg_seg_nodes(P, start[ka], stop[ka], start[kb], stop[kb]) - dev[ka] - dev[kb]
            if lb > cap:
                continue
            if npair == pa.shape[0]:
                grow = 2 * npair
                qa = np.empty(grow, dtype=np.int64)
                qb = np.empty(grow, dtype=np.int64)
                ql = np.empty(grow)
                qa[:npair] = pa
                qb[:npair] = pb
                ql[:npair] = pl
                pa, pb, pl = qa, qb, ql
            pa[npair] = ka
            pb[npair] = kb
            pl[npair] = lb
            npair += 1
    order = np.argsort(pl[:npair], kind="mergesort")
    best = math.inf
    bi = -1
    bj = -1
    for q in range(npair):
        p = order[q]
        lim = min(best, reach) + eps
        if pl[p] > lim:
            break  # the bounds are sorted: no later pair can be nearer
        ka = pa[p]
        kb = pb[p]
        for i in range(start[ka], stop[ka]):
            if arclength[stop[kb] - 1] - arclength[i + 1] < min_sep:
                continue
            lim = min(best, reach) + eps
            if _seg_seg_nodes(P, i, i + 1, start[kb], stop[kb]) - dev[kb] > lim:
                continue
            for j in range(max(i + 1, start[kb]), stop[kb]):
                if arclength[j] - arclength[i + 1] < min_sep:
                    continue
                d = _seg_seg_nodes(P, i, i + 1, j, j + 1)
                if d < best or (d == best and (i < bi or (i == bi and j < bj))):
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
