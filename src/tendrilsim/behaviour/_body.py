"""The tendril's body while it coils: the moving part must not pass through the still part.

While section ``b`` bends, its chord and the straight rest after it turn about the coiling front;
everything before (the straight stem from the base to the first contact, and the sections coiled
so far) stays where it is. This module keeps the still part as a polyline (its nodes and their arc
lengths, with a bounding chord per block of chords) and finds the first bending angle at which the
moving part comes closer to it than a tendril diameter: the geometric rule of the modular robot
(``tendrilsim.robot``, its self gap), so that a thick tendril and ideal robot links stop at the
same place.

The rule
    Two chords count only if they are at least ``min_sep`` apart along the tendril (from the end of
    the earlier to the start of the later; the robot's ``2 pitch + width``, here ``2 l + pi r``):
    nearer chords cannot meet at the bending angles a section takes, and a tube of radius ``r``
    bent to a centre-line radius ``a >= r`` has points ``s`` apart along it at ``2 a sin(s / 2 a)``,
    at least ``2 r`` from ``s = pi r`` on (``2 a asin(r / a)`` is largest, ``pi r``, at
    ``a = r``), so a tight bend is not taken for a touch. A pair passes through itself when its
    centre lines are closer than ``thr`` (``2 r`` less the contact tolerance).

The search
    The moving part is the bending chord and the rest split into pieces of doubling length
    (``[0, l], [l, 3 l], [3 l, 7 l], ...`` from the chord's end): a point ``u`` from the chord's
    end moves at most ``l + u`` per radian of bending, so each piece's distance to the still part
    is Lipschitz in the angle with a constant of its own, small for the pieces near the front.
    :func:`body_first_touch` bisects ``[0, upper]`` left first and discards an interval where the
    Lipschitz bound keeps the distance above ``thr - res / 2`` (``res``, the resolution, is
    :data:`RESOLUTION` of the tendril radius): no configuration between the angles it evaluated
    comes closer than ``thr - res / 2``, and the angle it returns is one at which the distance
    was evaluated above ``thr`` (the configuration where the coiling stops is clear of itself).
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.kinematics._kernels import section_into

__all__ = [
    "BLOCK",
    "RESOLUTION",
    "body_add",
    "body_first_touch",
    "body_reset",
    "new_body",
]

_jit = njit(cache=True, error_model="numpy")

#: chords per block of the still part (one bounding chord each)
BLOCK = 32
#: chords per sub-block of a block (one bounding chord each, searched inside a block near enough)
SUB = 8
#: the search's resolution, a fraction of the tendril radius (see the module doc)
RESOLUTION = 0.01


def new_body(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Arrays for the still part of a tendril of ``n`` sections: nodes (n + 2, 3), their arc
    lengths (n + 2,), the node count (1,), and each block's deviation from its chord, then each
    sub-block's (nb + ns,)."""
    nb = (n + 2) // BLOCK + 1
    ns = (n + 2) // SUB + 1
    return np.zeros((n + 2, 3)), np.zeros(n + 2), np.zeros(1, dtype=np.int64), np.zeros(nb + ns)


@_jit
def _seg_seg_rows(
    p0: np.ndarray, p1: np.ndarray, Q: np.ndarray, i: int, j: int
) -> float:  # pragma: no cover - compiled
    """Closest distance between the segment ``p0 p1`` and ``Q[i] Q[j]`` (Ericson, Real-Time
    Collision Detection, 5.1.9), in scalars: no temporary arrays or views
    (``tendrilsim.geometry.segment_segment_distance`` is the reference, tested against it)."""
    d10, d11, d12 = p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]
    d20, d21, d22 = Q[j, 0] - Q[i, 0], Q[j, 1] - Q[i, 1], Q[j, 2] - Q[i, 2]
    r0, r1, r2 = p0[0] - Q[i, 0], p0[1] - Q[i, 1], p0[2] - Q[i, 2]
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


@_jit
def _seg_seg(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> float:
    """Closest distance between two segments (:func:`_seg_seg_rows`)."""  # pragma: no cover
    Q = np.empty((2, 3))
    for r in range(3):
        Q[0, r] = q0[r]
        Q[1, r] = q1[r]
    return _seg_seg_rows(p0, p1, Q, 0, 1)


@_jit
def _seg_point(e0: np.ndarray, e1: np.ndarray, c0: float, c1: float, c2: float) -> float:
    """Distance from the point ``c`` to the segment ``e0 e1``."""  # pragma: no cover
    d0, d1, d2 = e1[0] - e0[0], e1[1] - e0[1], e1[2] - e0[2]
    w0, w1, w2 = c0 - e0[0], c1 - e0[1], c2 - e0[2]
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0 if dd <= 1e-300 else min(max((w0 * d0 + w1 * d1 + w2 * d2) / dd, 0.0), 1.0)
    q0, q1, q2 = w0 - t * d0, w1 - t * d1, w2 - t * d2
    return math.sqrt(q0 * q0 + q1 * q1 + q2 * q2)


@_jit
def _block_deviation(
    P: np.ndarray, cnt: int, blk: int, size: int, dev: np.ndarray, at: int
) -> None:  # pragma: no cover - compiled
    """Largest distance of the nodes of block ``blk`` (of ``size`` chords) from the chord of its
    first and last nodes, into ``dev[at]``: every chord of the block lies within it of that
    chord (the distance to a segment is convex)."""
    i0 = blk * size
    i1 = min((blk + 1) * size, cnt - 1)
    worst = 0.0
    for i in range(i0 + 1, i1):
        worst = max(worst, _seg_point(P[i0], P[i1], P[i, 0], P[i, 1], P[i, 2]))
    dev[at] = worst


@_jit
def body_reset(
    P: np.ndarray, S: np.ndarray, cnt: np.ndarray, dev: np.ndarray, base: np.ndarray,
    start: np.ndarray, s_start: float,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    """The still part is the straight stem from ``base`` to ``start`` (arc ``s_start``, m)."""
    dev[:] = 0.0
    for r in range(3):
        P[0, r] = base[r]
        P[1, r] = start[r]
    S[0] = 0.0
    S[1] = s_start
    cnt[0] = 2


@_jit
def body_add(
    P: np.ndarray, S: np.ndarray, cnt: np.ndarray, dev: np.ndarray, p: np.ndarray, s: float
) -> None:  # pragma: no cover - compiled
    """Append the node ``p`` at arc length ``s`` (m) unless the last node is there already."""
    c = cnt[0]
    if c > 0 and s <= S[c - 1] + 1e-12 * max(s, 1e-300):
        return
    for r in range(3):
        P[c, r] = p[r]
    S[c] = s
    cnt[0] = c + 1
    # chord c - 1 (node c - 1 to node c) is in block (c - 1) // BLOCK, whose chord now ends at c
    # (and in sub-block (c - 1) // SUB, whose deviations follow the blocks')
    _block_deviation(P, c + 1, (c - 1) // BLOCK, BLOCK, dev, (c - 1) // BLOCK)
    nb = P.shape[0] // BLOCK + 1
    _block_deviation(P, c + 1, (c - 1) // SUB, SUB, dev, nb + (c - 1) // SUB)


@_jit
def _piece_at(
    x: float, F: np.ndarray, ph: float, ls: float, u0: float, u1: float, chord: bool,
    A: np.ndarray, e0: np.ndarray, e1: np.ndarray,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    """The moving piece at bending angle ``x``: the chord, or the rest's span ``[u0, u1]``."""
    section_into(x / ls, ls, ph, A)
    for r in range(3):
        end = F[r, 3] + F[r, 0] * A[0, 3] + F[r, 1] * A[1, 3] + F[r, 2] * A[2, 3]
        if chord:
            e0[r] = F[r, 3]
            e1[r] = end
        else:
            tz = F[r, 0] * A[0, 2] + F[r, 1] * A[1, 2] + F[r, 2] * A[2, 2]
            e0[r] = end + u0 * tz
            e1[r] = end + u1 * tz


@_jit
def _distance(
    e0: np.ndarray, e1: np.ndarray, P: np.ndarray, cnt: int, dev: np.ndarray, last: int,
    cap: float, lb: np.ndarray, cand: np.ndarray, ncand: int, eps: float,
) -> tuple[float, int]:  # pragma: no cover - compiled  # fmt: skip
    """Smallest distance from the segment ``e0 e1`` to chords ``0 .. last - 1`` of the still
    part, capped at ``cap``; and the nearest chord (-1 if none is nearer than ``cap``).

    A block's chord less its deviation bounds every chord of the block from below (``lb``,
    scratch): the block nearest by that bound is searched first, then only the blocks whose
    bound is below the distance found; inside a block, a sub-block of :data:`SUB` chords only
    where its own bound is. Only the blocks ``cand[:ncand]`` are searched (the others are known
    to be farther than ``cap``). The bounds are compared with a margin for their rounding, so
    the distance is the nearest chord's to the bit."""
    best = cap
    bi = -1
    nb = P.shape[0] // BLOCK + 1
    first = -1
    low = math.inf
    for q in range(ncand):
        blk = cand[q]
        i1 = min((blk + 1) * BLOCK, cnt - 1)
        v = _seg_seg_rows(e0, e1, P, blk * BLOCK, i1) - dev[blk] - eps
        lb[blk] = v
        if v < low:
            low = v
            first = blk
    if first < 0 or low >= best:
        return best, bi
    for k in range(-1, ncand):
        blk = first if k < 0 else cand[k]
        if (k >= 0 and blk == first) or lb[blk] >= best:
            continue
        stop = min(last, (blk + 1) * BLOCK)
        for sb in range(blk * (BLOCK // SUB), (blk + 1) * (BLOCK // SUB)):
            j0 = sb * SUB
            if j0 >= stop:
                break
            j1 = min(stop, j0 + SUB)
            v = _seg_seg_rows(e0, e1, P, j0, min(j0 + SUB, cnt - 1)) - dev[nb + sb] - eps
            if v >= best:
                continue
            for i in range(j0, j1):
                d = _seg_seg_rows(e0, e1, P, i, i + 1)
                if d < best:
                    best = d
                    bi = i
    return best, bi


@_jit
def _last_chord(S: np.ndarray, cnt: int, s_start: float, min_sep: float) -> int:
    """Chords ``0 .. k - 1`` end at least ``min_sep`` before ``s_start``: returns ``k``."""
    # the largest k <= cnt - 1 with s_start - S[k] >= min_sep (0 if none): S increases, so
    # a bisection finds it
    if s_start - S[cnt - 1] >= min_sep:
        return cnt - 1
    lo = 0  # lo: 0, or s_start - S[lo] >= min_sep
    hi = cnt - 1  # s_start - S[hi] < min_sep
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if s_start - S[mid] >= min_sep:
            lo = mid
        else:
            hi = mid
    return lo


@_jit
def body_first_touch(
    F: np.ndarray,
    ph: float,
    upper: float,
    ls: float,
    rest: float,
    s_b: float,
    P: np.ndarray,
    S: np.ndarray,
    cnt: np.ndarray,
    dev: np.ndarray,
    thr: float,
    min_sep: float,
    res: float,
) -> tuple[float, int, float]:  # pragma: no cover - compiled
    """The first bending angle in ``[0, upper]`` at which the section starting at frame ``F``
    (arc length ``s_b`` from the base, m), bending toward ``ph``, or its straight ``rest`` comes
    within ``thr`` of the still part (see the module doc).

    Returns ``(theta, chord, u)``: the last angle found clear before the touch (NaN if nothing
    comes within ``thr`` up to ``upper``), the still chord it meets, and where on the moving
    part (m of arc length from the start of the section).
    """
    A = np.empty((4, 4))
    e0 = np.empty(3)
    e1 = np.empty(3)
    c = cnt[0]
    best_x = math.nan
    best_i = -1
    best_u = 0.0
    bound = upper
    lb = np.empty(dev.shape[0])
    cand = np.empty(dev.shape[0], dtype=np.int64)
    ncand = 0
    # a margin for the rounding of the bounds: a few ulps of the coordinates (every node lies
    # within its arc length s_b of the section's start, and the moving part within ls + rest)
    scale = abs(F[0, 3]) + abs(F[1, 3]) + abs(F[2, 3])
    eps = 1e-12 * (scale + s_b + ls + rest)
    stack_a = np.empty(80)
    stack_b = np.empty(80)
    stack_ga = np.empty(80)
    stack_gb = np.empty(80)
    q = -1
    u0 = 0.0
    u1 = 0.0
    while u0 < rest or q < 0:
        if q < 0:
            chord = True
            s0 = s_b
            lip = ls
            span0 = 0.0
        else:
            chord = False
            u1 = min(rest, 2.0 * u0 + ls)
            s0 = s_b + ls + u0
            lip = ls + u1
            span0 = ls + u0
        q += 1
        last = _last_chord(S, c, s0, min_sep)
        if last > 0 and bound > 0.0:
            cap = thr + lip * bound + res + 1e-300
            _piece_at(0.0, F, ph, ls, u0, u1, chord, A, e0, e1)
            # the blocks that can come nearer than cap at an angle up to bound: a point of the
            # piece moves at most lip per radian, so a block farther than cap + lip bound at 0
            # never does (the bounds at 0 are those that the distance at 0 computes, into lb)
            nall = (last + BLOCK - 1) // BLOCK
            for blk in range(nall):
                cand[blk] = blk
            g0 = _distance(e0, e1, P, c, dev, last, cap, lb, cand, nall, eps)[0] - thr
            ncand = 0
            for blk in range(nall):
                if lb[blk] < cap + lip * bound:
                    cand[ncand] = blk
                    ncand += 1
            _piece_at(bound, F, ph, ls, u0, u1, chord, A, e0, e1)
            g1 = _distance(e0, e1, P, c, dev, last, cap, lb, cand, ncand, eps)[0] - thr
            if g0 <= 0.0:
                # already within thr where it starts: it may not bend at all
                best_x, bound = 0.0, 0.0
                _piece_at(0.0, F, ph, ls, u0, u1, chord, A, e0, e1)
                best_i = _distance(e0, e1, P, c, dev, last, cap, lb, cand, ncand, eps)[1]
                best_u = span0
            else:
                top = 0
                stack_a[0], stack_b[0], stack_ga[0], stack_gb[0] = 0.0, bound, g0, g1
                while top >= 0:
                    a, b, ga, gb = stack_a[top], stack_b[top], stack_ga[top], stack_gb[top]
                    top -= 1
                    if a >= bound:
                        continue
                    if gb > 0.0 and ga + gb > lip * (b - a) - res:
                        continue  # clear over [a, b] to within res / 2
                    if lip * (b - a) <= res or top >= 76:
                        # a touch in (a, b] (or, at the stack's depth, one not ruled out: stop
                        # early rather than pass through): a is the last angle found clear
                        best_x, bound = a, a
                        _piece_at(b, F, ph, ls, u0, u1, chord, A, e0, e1)
                        best_i = _distance(e0, e1, P, c, dev, last, cap, lb, cand, ncand, eps)[1]
                        best_u = span0
                        continue
                    m = 0.5 * (a + b)
                    _piece_at(m, F, ph, ls, u0, u1, chord, A, e0, e1)
                    gm = _distance(e0, e1, P, c, dev, last, cap, lb, cand, ncand, eps)[0] - thr
                    # the right half below, the left half on top: left first
                    top += 1
                    stack_a[top], stack_b[top], stack_ga[top], stack_gb[top] = m, b, gm, gb
                    top += 1
                    stack_a[top], stack_b[top], stack_ga[top], stack_gb[top] = a, m, ga, gm
        if not chord:
            u0 = u1
            if u1 >= rest:
                break
    return best_x, best_i, best_u
