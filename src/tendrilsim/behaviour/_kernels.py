"""Compiled kernels of the simulator: contact queries against a table of shapes, the tendril's
moving pieces during circumnutation and coiling, and a guaranteed first-root finder.

Shapes are packed in a float64 table, one row each (:data:`SHAPE_COLUMNS`)::

    kind (0 cylinder, 1 sphere, 2 plane), obstacle (0 support, 1 obstacle),
    px, py, pz (centre / point), ux, uy, uz (unit axis / normal), radius, half_length

The key simplification is exact, not an approximation: in circumnutation the whole tendril is
straight, and while section ``b`` bends every later section is still straight and aligned, so the
union of their chords is one segment and the smallest clearance over those chords is the clearance
of that one segment. A query costs O(1), whatever the number of sections.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tendrilsim.geometry._kernels import (
    segment_cylinder_contact,
    segment_cylinder_min,
    segment_plane_contact,
    segment_plane_min,
    segment_sphere_contact,
    segment_sphere_min,
)
from tendrilsim.kinematics._kernels import chain_frames_into, section_into

SHAPE_COLUMNS = ("kind", "obstacle", "px", "py", "pz", "ux", "uy", "uz", "radius", "half_length")
CYLINDER, SPHERE, PLANE = 0, 1, 2

_jit = njit(cache=True, error_model="numpy")


@_jit
def segment_shape_min(
    shapes: np.ndarray, i: int, p0: np.ndarray, p1: np.ndarray
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) of segment ``p0 -> p1`` to shape ``i`` of the table, and its parameter t."""
    s = shapes[i]
    kind = int(s[0])
    if kind == CYLINDER:
        return segment_cylinder_min(
            p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]
        )
    if kind == SPHERE:
        return segment_sphere_min(p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], s[2], s[3], s[4], s[8])
    return segment_plane_min(
        p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], s[2], s[3], s[4], s[5], s[6], s[7]
    )


@_jit
def segment_min_all(
    shapes: np.ndarray, p0: np.ndarray, p1: np.ndarray
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Smallest clearance over all shapes: ``(clearance, t, shape index)``; ``inf`` if none."""
    best = math.inf
    best_t = 0.0
    best_i = -1
    for i in range(shapes.shape[0]):
        c, t = segment_shape_min(shapes, i, p0, p1)
        if c < best:
            best = c
            best_t = t
            best_i = i
    return best, best_t, best_i


@_jit
def chords_clearance_into(
    frames: np.ndarray, shapes: np.ndarray, start: int, out: np.ndarray, shape_out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Clearance of every chord ``frames[i] -> frames[i + 1]`` (i >= start) to all shapes.

    Reads the chord ends and the shape columns as scalars and calls the geometry kernels directly
    (no per-chord arrays or views: this is the hot loop of the general inner step).
    """
    n = frames.shape[0] - 1
    for i in range(start, n):
        ax, ay, az = frames[i, 0, 3], frames[i, 1, 3], frames[i, 2, 3]
        bx, by, bz = frames[i + 1, 0, 3], frames[i + 1, 1, 3], frames[i + 1, 2, 3]
        best = math.inf
        bi = -1
        for j in range(shapes.shape[0]):
            kind = int(shapes[j, 0])
            if kind == CYLINDER:
                c, _ = segment_cylinder_min(
                    ax, ay, az, bx, by, bz, shapes[j, 2], shapes[j, 3], shapes[j, 4],
                    shapes[j, 5], shapes[j, 6], shapes[j, 7], shapes[j, 8], shapes[j, 9],
                )  # fmt: skip
            elif kind == SPHERE:
                c, _ = segment_sphere_min(
                    ax, ay, az, bx, by, bz, shapes[j, 2], shapes[j, 3], shapes[j, 4], shapes[j, 8]
                )
            else:
                c, _ = segment_plane_min(
                    ax, ay, az, bx, by, bz, shapes[j, 2], shapes[j, 3], shapes[j, 4],
                    shapes[j, 5], shapes[j, 6], shapes[j, 7],
                )  # fmt: skip
            if c < best:
                best = c
                bi = j
        out[i] = best
        shape_out[i] = bi


@_jit
def frames_and_clearance(
    k: np.ndarray,
    l: np.ndarray,
    phi: np.ndarray,
    base: np.ndarray,
    shapes: np.ndarray,
    frames: np.ndarray,
    clearance: np.ndarray,
    shape_index: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The general inner step: frames of all sections, then each chord's clearance to the shapes.

    Parameters
    ----------
    k, l, phi : ndarray, shape (n,)
    base : ndarray, shape (4, 4)
    shapes : ndarray, shape (m, 10)
    frames : ndarray, shape (n + 1, 4, 4)
        Written.
    clearance : ndarray, shape (n,)
        Written: smallest clearance of chord i over the shapes (m).
    shape_index : ndarray of int64, shape (n,)
        Written: the shape that gives it.
    """
    chain_frames_into(k, l, phi, base, frames)
    chords_clearance_into(frames, shapes, 0, clearance, shape_index)


# --------------------------------------------------------------------------------------------------
# circumnutation: the straight tendril on the moving base


@_jit
def base_pose(
    t: float,
    mode: int,
    cone0: float,
    growth: float,
    period: float,
    start: float,
    sign: float,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Base rotation of the circumnutation at time ``t`` (writes the (4, 4) pose, origin 0).

    3d (mode 0): azimuth ``psi = start + sign 2 pi t / T``, tilt ``alpha = cone0 + growth t / T``,
    ``R = Rz(psi) Ry(alpha) Rz(-psi)`` (the tendril's axis sweeps the cone without twisting).
    2d (mode 1): tilt ``alpha = (cone0 + growth t / T) sin(start + sign 2 pi t / T)`` about y.
    """
    w = 2.0 * math.pi / period
    amp = cone0 + growth * t / period
    if mode == 0:
        psi = start + sign * w * t
        alpha = amp
    else:
        psi = 0.0
        alpha = amp * math.sin(start + sign * w * t)
    # a section of bending angle alpha toward psi has exactly this rotation; reuse its kernel
    section_into(alpha, 1.0, psi, out)
    out[0, 3] = 0.0
    out[1, 3] = 0.0
    out[2, 3] = 0.0


@_jit
def length_at(t: float, params: np.ndarray, length: float) -> float:  # pragma: no cover
    """Tendril length at time ``t`` of the search: ``min(L0 + g t, L_max)`` when it grows.

    ``params[6:9]`` are the growth rate ``g`` (m/s), ``L0`` and ``L_max`` (m); without growth
    (``g = 0``) it is ``length``.
    """
    if params.shape[0] > 8 and params[6] > 0.0:
        return min(params[7] + params[6] * t, params[8])
    return length


@_jit
def straight_clearance(
    t: float,
    params: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    length: float,
    R: np.ndarray,
    p1: np.ndarray,
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Clearance of the straight tendril at time ``t`` of the circumnutation."""
    base_pose(t, int(params[0]), params[1], params[2], params[3], params[4], params[5], R)
    L = length_at(t, params, length)
    for r in range(3):
        p1[r] = origin[r] + L * R[r, 2]
    return segment_min_all(shapes, origin, p1)


# --------------------------------------------------------------------------------------------------
# coiling: section b bends by theta toward phi_b, carrying the straight rest


@_jit
def bent_end(
    theta: float, Fb: np.ndarray, phi: float, ls: float, A: np.ndarray, end: np.ndarray,
    tangent: np.ndarray,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    """End point and unit tangent (world) of section b bent by ``theta`` toward ``phi``.

    ``Fb`` is the section's start frame; ``A`` is scratch (receives the section transform).
    """
    section_into(theta / ls, ls, phi, A)
    for r in range(3):
        acc = Fb[r, 3]
        z = 0.0
        for c in range(3):
            acc += Fb[r, c] * A[c, 3]
            z += Fb[r, c] * A[c, 2]
        end[r] = acc
        tangent[r] = z


@_jit
def bend_pieces(
    theta: float,
    Fb: np.ndarray,
    phi: float,
    ls: float,
    rest: float,
    shapes: np.ndarray,
    A: np.ndarray,
    F1: np.ndarray,
    p0: np.ndarray,
    p1: np.ndarray,
    p2: np.ndarray,
) -> tuple[float, float, int, float, float, int]:  # pragma: no cover - compiled
    """Clearances of the bending section's chord and of the straight rest after it.

    Returns ``(c_chord, t_chord, shape_chord, c_rest, t_rest, shape_rest)``; the rest's clearance
    is ``inf`` when there is no rest (``rest == 0``).
    """
    bent_end(theta, Fb, phi, ls, A, p1, F1)
    for r in range(3):
        p0[r] = Fb[r, 3]
    cc, tc, sc = segment_min_all(shapes, p0, p1)
    if rest <= 0.0:
        return cc, tc, sc, math.inf, 0.0, -1
    for r in range(3):
        p2[r] = p1[r] + rest * F1[r]
    cr, tr, sr = segment_min_all(shapes, p1, p2)
    return cc, tc, sc, cr, tr, sr


# --------------------------------------------------------------------------------------------------
# the first root of a Lipschitz function

STRAIGHT, CHORD, REST = 0, 1, 2


@_jit
def _piece_value(
    kind: int,
    x: float,
    target: float,
    params: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    s_a: float,
    s_b: float,
    Fb: np.ndarray,
    phi: float,
    ls: float,
    A: np.ndarray,
    w3: np.ndarray,
    w4: np.ndarray,
) -> float:  # pragma: no cover - compiled
    """Clearance minus ``target`` of one piece of the tendril at parameter ``x``.

    kind STRAIGHT: ``x`` is the time of the search, the piece is ``[s_a, s_b]`` of arc length of
    the straight tendril; CHORD: ``x`` is the bending angle of section b, the piece its chord;
    REST: the piece ``[s_a, s_b]`` of the straight rest after section b.
    """
    p0 = w3[0]
    p1 = w3[1]
    if kind == STRAIGHT:
        # a piece not grown yet is the tip point: continuous in x, as the root search needs
        L = length_at(x, params, s_b)
        s_0 = min(s_a, L)
        s_1 = min(s_b, L)
        base_pose(x, int(params[0]), params[1], params[2], params[3], params[4], params[5], A)
        for r in range(3):
            p0[r] = origin[r] + s_0 * A[r, 2]
            p1[r] = origin[r] + s_1 * A[r, 2]
        c, _, _ = segment_min_all(shapes, p0, p1)
        return c - target
    end = w3[2]
    z = w4
    bent_end(x, Fb, phi, ls, A, end, z)
    for r in range(3):
        if kind == CHORD:
            p0[r] = Fb[r, 3]
            p1[r] = end[r]
        else:
            p0[r] = end[r] + s_a * z[r]
            p1[r] = end[r] + s_b * z[r]
    c, _, _ = segment_min_all(shapes, p0, p1)
    return c - target


#: evaluations one root search may spend (about a second); then it returns GAVE_UP
MAX_EVALUATIONS = 20_000_000
#: what a root search returns when it reached MAX_EVALUATIONS
GAVE_UP = -1.0


@_jit
def first_root(
    kind: int,
    a: float,
    b: float,
    h: float,
    lip: float,
    xtol: float,
    target: float,
    params: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    s_a: float,
    s_b: float,
    Fb: np.ndarray,
    phi: float,
    ls: float,
) -> float:  # pragma: no cover - compiled
    """Smallest ``x`` in ``[a, b]`` where a piece comes within ``target`` of a shape.

    ``g(x) = clearance(x) - target`` is Lipschitz with constant ``lip`` (the largest speed of a
    point of the piece per unit ``x``), so on an interval ``[x0, x1]`` with ``g > 0`` at both ends
    ``g >= (g0 + g1 - lip (x1 - x0)) / 2``: an interval where this bound is positive holds no root
    and is discarded, any other is halved, leftmost first. The search is therefore guaranteed to
    find the first root, grazing (tangent) contacts included, to within ``xtol``; it returns the
    right end of the final bracket (where ``g <= 0``), or NaN if there is no root in ``[a, b]``.

    Work is bounded: after :data:`MAX_EVALUATIONS` evaluations of ``g`` it gives up and returns
    :data:`GAVE_UP` (negative, never a root).
    """
    A = np.empty((4, 4))
    evaluations = 0
    w3 = np.empty((3, 3))
    w4 = np.empty(3)
    ga = _piece_value(kind, a, target, params, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4)
    if ga <= 0.0:
        return a
    stack = np.empty((256, 4))
    x = a
    gx = ga
    while x < b:
        y = min(x + h, b)
        evaluations += 1
        if evaluations > MAX_EVALUATIONS:
            return GAVE_UP
        gy = _piece_value(kind, y, target, params, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4)
        stack[0, 0] = x
        stack[0, 1] = gx
        stack[0, 2] = y
        stack[0, 3] = gy
        top = 1
        while top > 0:
            top -= 1
            x0 = stack[top, 0]
            g0 = stack[top, 1]
            x1 = stack[top, 2]
            g1 = stack[top, 3]
            if g1 > 0.0 and g0 + g1 - lip * (x1 - x0) > 0.0:
                continue  # no root here
            if x1 - x0 <= xtol:
                if g1 <= 0.0:
                    return x1
                continue  # within tolerance of touching but not touching
            m = 0.5 * (x0 + x1)
            evaluations += 1
            if evaluations > MAX_EVALUATIONS:
                return GAVE_UP
            gm = _piece_value(
                kind, m, target, params, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4
            )
            if top + 2 > stack.shape[0]:
                return x1 if g1 <= 0.0 else m  # pathological depth: stop at the bracket found
            # push the right half first so that the left half is processed first
            stack[top, 0] = m
            stack[top, 1] = gm
            stack[top, 2] = x1
            stack[top, 3] = g1
            top += 1
            stack[top, 0] = x0
            stack[top, 1] = g0
            stack[top, 2] = m
            stack[top, 3] = gm
            top += 1
        x = y
        gx = gy
    return math.nan


@_jit
def _xtol(tol: float, lip: float, scale: float) -> float:
    return max(tol / (2.0 * lip) if tol > 0.0 else 0.0, 1e-13 * scale)


@_jit
def split_first_root(
    kind: int,
    b: float,
    h: float,
    rate: float,
    offset: float,
    extra: float,
    total: float,
    first_piece: float,
    tol: float,
    target: float,
    params: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    Fb: np.ndarray,
    phi: float,
    ls: float,
    start: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """First root over a long straight piece ``[0, total]``, split into pieces of doubling length.

    The root is searched in ``[start, b]`` (the caller goes through a long interval in windows,
    so that it can answer Ctrl-C between them).

    A point at arc length ``s`` moves at most ``rate (offset + s)`` per unit ``x``, so the piece
    ``[s_a, s_b]`` has Lipschitz constant ``rate (offset + s_b) + extra`` (``extra``: how fast a
    growing piece's end advances): the near pieces, which are the
    ones close to the support, get a small constant and the far ones, which are far from it, a
    large one. Each later piece is searched only up to the best root found so far.

    Returns ``(x, s_a, s_b)`` of the first root, ``x`` NaN if none.
    """
    best = math.nan
    best_a = 0.0
    best_b = 0.0
    s_a = 0.0
    s_b = min(first_piece, total)
    while True:
        lip = rate * (offset + s_b) + extra
        upper = b if math.isnan(best) else best
        x = first_root(
            kind, start, upper, h, lip, _xtol(tol, lip, b), target, params, shapes, origin,
            s_a, s_b, Fb, phi, ls,
        )  # fmt: skip
        if x < 0.0:
            return GAVE_UP, s_a, s_b
        if not math.isnan(x) and (math.isnan(best) or x < best):
            best = x
            best_a = s_a
            best_b = s_b
        if s_b >= total:
            break
        s_a = s_b
        s_b = min(2.0 * s_b, total)
    return best, best_a, best_b


@_jit
def segment_contact_all(
    shapes: np.ndarray, p0: np.ndarray, p1: np.ndarray
) -> tuple[float, float, int, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter, shape index and outward surface normal of the nearest shape."""
    best = math.inf
    bt = 0.0
    bi = -1
    nx = ny = nz = 0.0
    for i in range(shapes.shape[0]):
        s = shapes[i]
        kind = int(s[0])
        if kind == CYLINDER:
            c, t, _, _, _, ax, ay, az = segment_cylinder_contact(
                p0[0], p0[1], p0[2], p1[0], p1[1], p1[2],
                s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9],
            )  # fmt: skip
        elif kind == SPHERE:
            c, t, _, _, _, ax, ay, az = segment_sphere_contact(
                p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], s[2], s[3], s[4], s[8]
            )
        else:
            c, t, _, _, _, ax, ay, az = segment_plane_contact(
                p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], s[2], s[3], s[4], s[5], s[6], s[7]
            )
        if c < best:
            best = c
            bt = t
            bi = i
            nx = ax
            ny = ay
            nz = az
    return best, bt, bi, nx, ny, nz


# --------------------------------------------------------------------------------------------------
# the paper's method: fixed small steps


@_jit
def step_search(
    dt: float,
    t_max: float,
    target: float,
    params: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    length: float,
    m_start: int,
) -> float:  # pragma: no cover - compiled
    """First step ``m dt <= t_max`` (``m >= m_start``) where the tendril is within ``target``."""
    R = np.empty((4, 4))
    p1 = np.empty(3)
    m = m_start
    while True:
        t = m * dt
        if t > t_max:
            return math.nan
        c, _, _ = straight_clearance(t, params, shapes, origin, length, R, p1)
        if c <= target:
            return t
        m += 1


@_jit
def step_bend(
    dtheta: float,
    limit: float,
    target: float,
    Fb: np.ndarray,
    phi: float,
    ls: float,
    rest: float,
    shapes: np.ndarray,
    use_chord: bool,
    use_rest: bool,
) -> tuple[float, int]:  # pragma: no cover - compiled
    """Bend by steps of ``dtheta`` up to ``limit`` until a piece comes within ``target``.

    Returns ``(theta, which)`` with ``which`` 1 for the bending chord, 2 for the rest; ``(nan,
    0)`` if the limit is reached without touching.
    """
    A = np.empty((4, 4))
    w = np.empty((4, 3))
    m = 1
    while True:
        theta = m * dtheta
        if theta > limit * (1.0 + 1e-12):
            return math.nan, 0
        cc, _, _, cr, _, _ = bend_pieces(
            theta, Fb, phi, ls, rest, shapes, A, w[0], w[1], w[2], w[3]
        )
        hit_c = use_chord and cc <= target
        hit_r = use_rest and cr <= target
        if hit_c or hit_r:
            if hit_c and hit_r:
                return theta, 1 if cc <= cr else 2
            return theta, 1 if hit_c else 2
        m += 1


# --------------------------------------------------------------------------------------------------
# the state of a result at any time (used by Result.state_at and the sampling of a run)


@_jit
def state_into(
    t: float,
    search_params: np.ndarray,
    search_end: float,
    base_after: np.ndarray,
    curvature: np.ndarray,
    section_length: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    fc: np.ndarray,
    base_out: np.ndarray,
    k_out: np.ndarray,
    l_out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Write the stem pose, curvatures and lengths of a result's chain at time ``t``.

    See :meth:`tendrilsim.result.Result.state_at` for the rules.
    """
    n = curvature.shape[0]
    for i in range(n):
        s0 = bend_start[i]
        if math.isnan(s0) or t <= s0:
            k_out[i] = 0.0
        else:
            d = bend_end[i] - s0
            f = 1.0 if (d <= 0.0 or t >= bend_end[i]) else (t - s0) / d
            k_out[i] = curvature[i] * f
        l_out[i] = section_length[i]
    if t < search_end:
        p = search_params
        if p.shape[0] > 8 and p[6] > 0.0:
            lt = length_at(t, p, 0.0) / n
            for i in range(n):
                l_out[i] = lt
        base_pose(t, int(p[0]), p[1], p[2], p[3], p[4], p[5], base_out)
        for r in range(3):
            base_out[r, 3] = base_after[r, 3]
    else:
        for r in range(4):
            for c in range(4):
                base_out[r, c] = base_after[r, c]
    m = int(fc[0])
    t0 = fc[1]
    t1 = fc[2]
    if m > 0 and not math.isnan(t0) and t > t0:
        s = 1.0 if t >= t1 else (t - t0) / (t1 - t0)
        short = fc[3] * s / m
        for i in range(m):
            l_out[i] -= short
        for r in range(3):
            base_out[r, 3] += fc[4 + r] * fc[3] * s


@_jit
def tips_into(
    times: np.ndarray,
    search_params: np.ndarray,
    search_end: float,
    base_after: np.ndarray,
    curvature: np.ndarray,
    phi: np.ndarray,
    section_length: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    fc: np.ndarray,
    base_out: np.ndarray,
    tip_out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Stem pose (N, 4, 4) and tip position (N, 3) of a result at each of ``times``."""
    n = curvature.shape[0]
    k = np.empty(n)
    l = np.empty(n)
    frames = np.empty((n + 1, 4, 4))
    for j in range(times.shape[0]):
        state_into(
            times[j], search_params, search_end, base_after, curvature, section_length,
            bend_start, bend_end, fc, base_out[j], k, l,
        )  # fmt: skip
        chain_frames_into(k, l, phi, base_out[j], frames)
        for r in range(3):
            tip_out[j, r] = frames[n, r, 3]


# --------------------------------------------------------------------------------------------------
# reflex coiling, section by section

GRASPED, LIMIT_REACHED, OBSTRUCTED, PAUSED, WORK_LIMIT = 0, 1, 2, 3, 4
#: columns of the touch table written by coil_loop
TOUCH_COLUMNS = ("time", "section", "shape", "px", "py", "pz", "nx", "ny", "nz", "arclength")


@_jit
def _record(
    touches: np.ndarray, m: int, t: float, section: int, shape: int, p0: np.ndarray,
    p1: np.ndarray, tt: float, nx: float, ny: float, nz: float, s: float,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    row = touches[m]
    row[0] = t
    row[1] = section
    row[2] = shape
    for r in range(3):
        row[3 + r] = p0[r] + tt * (p1[r] - p0[r])
    row[6] = nx
    row[7] = ny
    row[8] = nz
    row[9] = s


@_jit
def coil_loop(
    F_in: np.ndarray,
    normal_in: np.ndarray,
    touched_in: int,
    support: int,
    n: int,
    ls: float,
    limit: float,
    target: float,
    tol: float,
    shapes: np.ndarray,
    stepping: bool,
    dtheta: float,
    planar: bool,
    rate: float,
    t0: float,
    k: np.ndarray,
    phi: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    touches: np.ndarray,
    m0: int,
    b_pause: int,
) -> tuple[int, int, float, int]:  # pragma: no cover - compiled
    """Reflex coiling from a touch on section ``touched_in``.

    ``F_in`` is the frame at the start of the section after the touched one, ``normal_in`` the
    outward surface normal at the touch. The section after the touched one bends toward the
    support (in the plane of its tangent and the contact normal), carrying the straight rest,
    until a piece touches (exactly, by :func:`first_root`, or by steps of ``dtheta``); the section
    after the newly touched one bends next. A section that reaches ``limit`` without touching
    stops the coiling (``LIMIT_REACHED``; ``GRASPED`` if it is the last one). A touch on an
    obstacle, or on another shape than ``support`` (the one being coiled), stops it too
    (``OBSTRUCTED``). Sections whose chord
    is already within ``target`` when their turn comes (possible after a step that overshot) are
    recorded as touching and skipped.

    Writes ``k``, ``phi``, ``bend_start``, ``bend_end`` and the rows of ``touches`` (columns
    :data:`TOUCH_COLUMNS`) from row ``m0``; returns ``(status, touches written, end time,
    touched section)``. When the next section to bend is ``b_pause`` or beyond it returns
    ``PAUSED`` with its state written back into ``F_in`` and ``normal_in``: call it again with
    ``touched_in`` = the touched section and ``t0`` = the time returned to go on (this is how
    the caller shows progress).
    """
    F = F_in
    F1 = np.empty((4, 4))
    A = np.empty((4, 4))
    nx, ny, nz = normal_in[0], normal_in[1], normal_in[2]
    touched = touched_in
    t = t0
    m = m0
    p0 = np.empty(3)
    p1 = np.empty(3)
    w = np.empty((4, 3))
    dummy_params = np.zeros(6)
    while True:
        b = touched + 1
        if b >= b_pause and b < n:
            normal_in[0] = nx
            normal_in[1] = ny
            normal_in[2] = nz
            return PAUSED, m, t, touched
        # skip sections whose straight chord already touches
        while b < n:
            for r in range(3):
                p0[r] = F[r, 3]
                p1[r] = F[r, 3] + ls * F[r, 2]
            c, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
            if c > target:
                break
            _record(touches, m, t, b, sh, p0, p1, tt, ax, ay, az, (b + tt) * ls)
            m += 1
            if shapes[sh, 1] > 0.5 or sh != support:
                return OBSTRUCTED, m, t, touched
            nx, ny, nz = ax, ay, az
            touched = b
            for r in range(3):
                F[r, 3] = p1[r]
            b += 1
        if b >= n:
            return GRASPED, m, t, touched
        # bending direction: toward the support, normal to the section's start tangent
        dx = -(F[0, 0] * nx + F[1, 0] * ny + F[2, 0] * nz)
        dy = -(F[0, 1] * nx + F[1, 1] * ny + F[2, 1] * nz)
        if planar:
            ph = 0.0 if dx >= 0.0 else math.pi
        elif math.hypot(dx, dy) < 1e-12:
            ph = 0.0
        else:
            ph = math.atan2(dy, dx)
        rest = (n - b - 1) * ls
        c0, _, _, r0, _, _ = bend_pieces(0.0, F, ph, ls, rest, shapes, A, w[0], w[1], w[2], w[3])
        use_chord = c0 > target
        use_rest = r0 > target
        theta = math.nan
        which = 0
        s_a = 0.0
        s_b = rest
        if stepping:
            theta, which = step_bend(
                dtheta, limit, target, F, ph, ls, rest, shapes, use_chord, use_rest
            )
        else:
            h = limit / 16.0
            if use_chord:
                theta = first_root(
                    CHORD, 0.0, limit, h, ls, _xtol(tol, ls, limit), target, dummy_params,
                    shapes, p0, 0.0, 0.0, F, ph, ls,
                )  # fmt: skip
                if theta < 0.0:
                    return WORK_LIMIT, m, t, touched
                if not math.isnan(theta):
                    which = CHORD
            if use_rest and rest > 0.0:
                upper = limit if math.isnan(theta) else theta
                x, sa, sb = split_first_root(
                    REST, upper, h, 1.0, ls, 0.0, rest, 4.0 * ls, tol, target, dummy_params, shapes,
                    p0, F, ph, ls, 0.0,
                )  # fmt: skip
                if x < 0.0:
                    return WORK_LIMIT, m, t, touched
                if not math.isnan(x) and (math.isnan(theta) or x < theta):
                    theta = x
                    which = REST
                    s_a = sa
                    s_b = sb
        done = math.isnan(theta)
        th = limit if done else theta
        k[b] = th / ls
        phi[b] = ph
        bend_start[b] = t
        t = t + th / rate
        bend_end[b] = t
        section_into(k[b], ls, ph, A)
        for r in range(3):
            for c in range(4):
                acc = 0.0
                for q in range(4):
                    acc += F[r, q] * A[q, c]
                F1[r, c] = acc
        F1[3, 0] = 0.0
        F1[3, 1] = 0.0
        F1[3, 2] = 0.0
        F1[3, 3] = 1.0
        if done:
            return (GRASPED if b == n - 1 else LIMIT_REACHED), m, t, touched
        if which == CHORD:
            for r in range(3):
                p0[r] = F[r, 3]
                p1[r] = F1[r, 3]
            c, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
            section = b
            s = (b + tt) * ls
        else:
            for r in range(3):
                p0[r] = F1[r, 3] + s_a * F1[r, 2]
                p1[r] = F1[r, 3] + s_b * F1[r, 2]
            c, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
            s_rest = s_a + tt * (s_b - s_a)
            section = min(b + 1 + int(s_rest / ls), n - 1)
            s = (b + 1) * ls + s_rest
        _record(touches, m, t, section, sh, p0, p1, tt, ax, ay, az, s)
        m += 1
        if shapes[sh, 1] > 0.5 or sh != support:
            return OBSTRUCTED, m, t, touched
        nx, ny, nz = ax, ay, az
        touched = section
        for r in range(4):
            for c in range(4):
                F[r, c] = F1[r, c]
        for r in range(3):
            F[r, 3] += F1[r, 2] * (section - b) * ls
