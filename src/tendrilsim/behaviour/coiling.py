"""Reflex coiling, section by section (paper 3.2, 3.4; Fig. 3, Fig. 7): compiled.

Three layers, from the inside out:

1. **The coiling law** (:func:`bend_until_touch`): what ONE section does once its turn comes --
   which plane it bends in and by how much. Today's (the paper's) law: bend toward the support,
   in the plane of the section's start tangent and the last contact normal, until the next piece
   of the tendril (the bending chord or the straight rest after it) touches a shape, or up to the
   limit angle. A law returns ``(theta, phi, which, s_a, s_b)``; see its docstring.

   The ``geodesic`` and ``tight`` laws (:mod:`tendrilsim.behaviour._coil_laws`) are of the other
   kind: they follow a curve on the support's offset surface, so they plan every section's arc
   at the first touch and the reflex then bends them in turn.

   *Adding a per-section coiling law* (the seam for it): write another ``@njit`` function with
   the same parameters and return values next to :func:`bend_until_touch`, give it a code in
   :data:`COILING_LAWS`, and add one branch to :func:`apply_law`. Nothing
   else changes: :func:`coil_section` carries out whatever the law returns (sets the section's
   curvature and bending times, records the touch, moves the frame on), and every controller --
   the compiled reflex and the Python-driven ones -- goes through :func:`coil_section`.

2. **One section** (:func:`coil_section`): the section whose turn it is either already touches
   (recorded, not bent) or is bent by the law; a touch on an obstacle or another shape stops.

3. **The reflex loop** (:func:`coil_loop`): the paper's controller compiled -- a touch on section
   ``i`` bends section ``i + 1`` -- over :func:`coil_section`, returning now and then to Python
   to report progress. Other controllers (:mod:`tendrilsim.behaviour.control`) are driven from
   Python by :class:`tendrilsim.behaviour.simulator.Simulator`, one :func:`coil_section` per
   :class:`~tendrilsim.behaviour.control.Bend`.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim._registry import Registry
from tendrilsim.behaviour._body import body_add, body_first_touch
from tendrilsim.behaviour._dispatch import segment_contact_all
from tendrilsim.behaviour._pieces import CHORD, REST, bend_pieces
from tendrilsim.behaviour._roots import first_root, split_first_root, xtol_for
from tendrilsim.behaviour.stepping import step_bend
from tendrilsim.kinematics._kernels import section_into

__all__ = [
    "COILING_LAWS",
    "GRASPED",
    "LAW_ELASTIC",
    "LAW_GEODESIC",
    "LAW_TIGHT",
    "LAW_TOUCH",
    "LIMIT_REACHED",
    "OBSTRUCTED",
    "PAUSED",
    "SELF_CONTACT",
    "TOUCHED",
    "TOUCH_COLUMNS",
    "apply_law",
    "bend_until_touch",
    "body_stop",
    "coil_loop",
    "coil_section",
    "locate_touch",
    "set_bend",
]

#: statuses of :func:`coil_section` and :func:`coil_loop`
GRASPED, LIMIT_REACHED, OBSTRUCTED, PAUSED, TOUCHED, SELF_CONTACT = 0, 1, 2, 3, 4, 5
#: columns of the touch table written by :func:`coil_section`
TOUCH_COLUMNS = ("time", "section", "shape", "px", "py", "pz", "nx", "ny", "nz", "arclength")

#: the coiling laws' codes: ``touch`` is a per-section law of this module (bend until a piece
#: touches); ``geodesic``, ``tight`` and ``elastic`` plan the arcs of a whole coil on a cylinder
#: (:mod:`tendrilsim.behaviour._coil_laws`)
LAW_TOUCH, LAW_GEODESIC, LAW_TIGHT, LAW_ELASTIC = 0, 1, 2, 3
#: coiling laws by the name a scenario uses (``[coiling] law``)
COILING_LAWS: Registry[int] = Registry("coiling law")
COILING_LAWS.add("touch", LAW_TOUCH)
COILING_LAWS.add("geodesic", LAW_GEODESIC)
COILING_LAWS.add("tight", LAW_TIGHT)
COILING_LAWS.add("elastic", LAW_ELASTIC)

_jit = njit(cache=True, error_model="numpy")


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


# --------------------------------------------------------------------------------------------------
# 1. the coiling law of one section


@_jit
def set_bend(
    F: np.ndarray, b: int, theta: float, ph: float, ls: float, rate: float, t: float,
    k: np.ndarray, phi: np.ndarray, bend_start: np.ndarray, bend_end: np.ndarray, A: np.ndarray,
    F1: np.ndarray,
) -> float:  # pragma: no cover - compiled  # fmt: skip
    """Section ``b`` (starting at frame ``F``) bends by ``theta`` toward ``ph`` at ``rate`` from
    time ``t``: writes its curvature, plane and bending times, its end frame into ``F1`` (``A``
    scratch), and returns the time it ends bending. Every coiling law ends here."""
    k[b] = theta / ls
    phi[b] = ph
    bend_start[b] = t
    t = t + theta / rate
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
    return t


@_jit
def locate_touch(
    which: int, F: np.ndarray, F1: np.ndarray, s_a: float, s_b: float, b: int, n: int,
    ls: float, shapes: np.ndarray, p0: np.ndarray, p1: np.ndarray,
) -> tuple[float, int, float, float, float, int, float]:  # pragma: no cover - compiled  # fmt: skip
    """Where section ``b``, bent from frame ``F`` to ``F1``, touches: on its chord (``which`` is
    ``CHORD``) or on the span ``[s_a, s_b]`` of the straight rest after it (``REST``).

    Writes the touching segment into ``p0``, ``p1``; returns ``(t on it, shape, outward normal
    (3), touching section, arc length of the touch from the stem)``.
    """
    if which == CHORD:
        for r in range(3):
            p0[r] = F[r, 3]
            p1[r] = F1[r, 3]
        _, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
        return tt, sh, ax, ay, az, b, (b + tt) * ls
    for r in range(3):
        p0[r] = F1[r, 3] + s_a * F1[r, 2]
        p1[r] = F1[r, 3] + s_b * F1[r, 2]
    _, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
    s_rest = s_a + tt * (s_b - s_a)
    section = min(b + 1 + int(s_rest / ls), n - 1)
    return tt, sh, ax, ay, az, section, (b + 1) * ls + s_rest


@_jit
def first_touch_of_bend(
    upper: float,
    F: np.ndarray,
    ph: float,
    ls: float,
    rest: float,
    shapes: np.ndarray,
    target: float,
    tol: float,
    stepping: bool,
    dtheta: float,
    use_chord: bool,
    use_rest: bool,
    origin: np.ndarray,
) -> tuple[float, int, float, float]:  # pragma: no cover - compiled
    """The first bending angle in ``(0, upper]`` at which the section starting at frame ``F``,
    bending toward ``ph``, or the straight ``rest`` after it comes within ``target`` of a shape.

    By steps of ``dtheta`` (``stepping``) or by the guaranteed root search; ``use_chord`` /
    ``use_rest`` leave out a piece that already touches. Returns ``(theta, which, s_a, s_b)``:
    NaN if nothing touches; ``which`` is ``CHORD`` or ``REST``; for ``REST``, ``[s_a, s_b]`` is
    the span of the rest (m from its start) that holds the touch.
    """
    theta = math.nan
    which = 0
    s_a = 0.0
    s_b = rest
    if stepping:
        theta, which = step_bend(
            dtheta, upper, target, F, ph, ls, rest, shapes, use_chord, use_rest
        )
        return theta, which, s_a, s_b
    dummy_law = np.zeros(8)
    dummy_growth = np.zeros(3)
    h = upper / 16.0
    if use_chord:
        theta = first_root(
            CHORD, 0.0, upper, h, ls, xtol_for(tol, ls, upper), target, dummy_law,
            dummy_growth, shapes, origin, 0.0, 0.0, F, ph, ls,
        )  # fmt: skip
        if not math.isnan(theta):
            which = CHORD
    if use_rest and rest > 0.0:
        bound = upper if math.isnan(theta) else theta
        x, sa, sb = split_first_root(
            REST, bound, h, 1.0, ls, 0.0, rest, 4.0 * ls, tol, target, dummy_law,
            dummy_growth, shapes, origin, F, ph, ls, 0.0,
        )  # fmt: skip
        if not math.isnan(x) and (math.isnan(theta) or x < theta):
            theta = x
            which = REST
            s_a = sa
            s_b = sb
    return theta, which, s_a, s_b


@_jit
def bend_until_touch(
    F: np.ndarray,
    normal: np.ndarray,
    b: int,
    n: int,
    ls: float,
    limit: float,
    target: float,
    tol: float,
    shapes: np.ndarray,
    stepping: bool,
    dtheta: float,
    planar: bool,
    origin: np.ndarray,
) -> tuple[float, float, int, float, float]:  # pragma: no cover - compiled
    """The paper's coiling law: section ``b`` bends toward the support until a piece touches.

    Parameters
    ----------
    F : ndarray, shape (4, 4)
        World frame at the start of section ``b``.
    normal : ndarray, shape (3,)
        Outward surface normal at the last contact.
    b, n : int
        The section and the number of sections.
    ls, limit, target, tol : float
        Section length (m), limit angle (rad), contact distance (m: tendril radius plus the
        contact tolerance) and the contact tolerance (m).
    shapes : ndarray
        The shape table (:mod:`tendrilsim.behaviour._dispatch`).
    stepping, dtheta : bool, float
        The paper's stepping method with steps of ``dtheta`` (rad), or the exact root search.
    planar : bool
        Bend only in the section's x-z plane (2D circumnutation).
    origin : ndarray, shape (3,)
        Scratch.

    Returns
    -------
    theta : float
        The bending angle (rad) at which a piece touches; NaN if none up to ``limit``.
    phi : float
        The bending plane (rad): toward the support, normal to the section's start tangent.
    which : int
        What touched: ``CHORD`` (the section's own chord) or ``REST`` (the straight rest).
    s_a, s_b : float
        For ``REST``, the span of the rest (m from its start) that holds the touch.
    """
    nx, ny, nz = normal[0], normal[1], normal[2]
    A = np.empty((4, 4))
    w = np.empty((4, 3))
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
    theta, which, s_a, s_b = first_touch_of_bend(
        limit, F, ph, ls, rest, shapes, target, tol, stepping, dtheta, use_chord, use_rest, origin
    )
    return theta, ph, which, s_a, s_b


@_jit
def apply_law(
    law: int,
    F: np.ndarray,
    normal: np.ndarray,
    b: int,
    n: int,
    ls: float,
    limit: float,
    target: float,
    tol: float,
    shapes: np.ndarray,
    stepping: bool,
    dtheta: float,
    planar: bool,
    origin: np.ndarray,
) -> tuple[float, float, int, float, float]:  # pragma: no cover - compiled
    """The coiling law ``law`` (a code of :data:`COILING_LAWS`) for section ``b``.

    The one place that chooses between coiling laws: add a branch here for a new one.
    """
    if law == LAW_TOUCH:
        return bend_until_touch(
            F, normal, b, n, ls, limit, target, tol, shapes, stepping, dtheta, planar, origin
        )
    raise ValueError("unknown coiling law")


@_jit
def body_stop(
    F: np.ndarray, b: int, n: int, ls: float, ph: float, upper: float, body_P: np.ndarray,
    body_S: np.ndarray, body_cnt: np.ndarray, body_dev: np.ndarray,
    body: np.ndarray, hit: np.ndarray,
) -> float:  # pragma: no cover - compiled  # fmt: skip
    """The tendril's body (:mod:`tendrilsim.behaviour._body`): the angle in ``[0, upper]`` at
    which section ``b`` (from frame ``F``, bending toward ``ph``) must stop short of passing
    through the still part, or NaN if it can bend to ``upper``.

    ``body`` holds ``(thr, min_sep, res)`` (m; ``thr <= 0``: no body, nothing is checked); the
    node at the section's start is added to the still part first. On a touch ``hit`` gets
    ``(section, arc length of the moving point, arc length of the still chord's start and end)``.
    """
    if body[0] <= 0.0:
        return math.nan
    s_b = b * ls
    body_add(body_P, body_S, body_cnt, body_dev, F[:3, 3].copy(), s_b)
    rest = (n - b - 1) * ls
    x, ci, u = body_first_touch(
        F, ph, upper, ls, rest, s_b, body_P, body_S, body_cnt, body_dev, body[0],
        body[1], body[2],
    )  # fmt: skip
    if not math.isnan(x):
        hit[0] = b
        hit[1] = s_b + u
        hit[2] = body_S[ci] if ci >= 0 else math.nan
        hit[3] = body_S[ci + 1] if ci >= 0 else math.nan
    return x


# --------------------------------------------------------------------------------------------------
# 2. one section


@_jit
def coil_section(
    F: np.ndarray,
    normal: np.ndarray,
    b: int,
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
    law: int,
    t: float,
    k: np.ndarray,
    phi: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    touches: np.ndarray,
    m: int,
    body_P: np.ndarray,
    body_S: np.ndarray,
    body_cnt: np.ndarray,
    body_dev: np.ndarray,
    body: np.ndarray,
    hit: np.ndarray,
) -> tuple[int, int, float, int]:  # pragma: no cover - compiled
    """Section ``b``'s turn: it touches already, or the coiling law bends it.

    ``F`` is the world frame at the start of section ``b`` and ``normal`` the outward normal at
    the last contact; both are updated: on return ``F`` is the frame at the start of the section
    after the touched one and ``normal`` the new contact's normal. A section whose straight chord
    is already within ``target`` (possible after a step that overshot) is recorded as touching
    and not bent. A touch on an obstacle, or on another shape than ``support`` (the one being
    coiled), stops (``OBSTRUCTED``).

    Writes ``k[b]``, ``phi[b]``, ``bend_start[b]``, ``bend_end[b]`` (the section bends at ``rate``
    from ``t``) and the touch as row ``m`` of ``touches`` (columns :data:`TOUCH_COLUMNS`).
    The tendril's body (``body_*``, ``body``, ``hit``: :func:`body_stop`): where the bending
    section or the rest it turns would pass through the still part, the section stops short of
    it (``SELF_CONTACT``, ``hit`` says where).

    Returns
    -------
    status : int
        ``TOUCHED`` (go on), ``OBSTRUCTED``, ``SELF_CONTACT``, or, when the law reached the limit
        without touching, ``GRASPED`` if ``b`` is the last section and ``LIMIT_REACHED``
        otherwise.
    m : int
        Touch rows written so far.
    t : float
        The time now, s.
    touched : int
        The touched section (-1 if none).
    """
    p0 = np.empty(3)
    p1 = np.empty(3)
    F1 = np.empty((4, 4))
    A = np.empty((4, 4))
    # a section whose straight chord already touches is not bent
    for r in range(3):
        p0[r] = F[r, 3]
        p1[r] = F[r, 3] + ls * F[r, 2]
    c, tt, sh, ax, ay, az = segment_contact_all(shapes, p0, p1)
    if c <= target:
        _record(touches, m, t, b, sh, p0, p1, tt, ax, ay, az, (b + tt) * ls)
        m += 1
        if shapes[sh, 1] > 0.5 or sh != support:
            return OBSTRUCTED, m, t, b
        normal[0] = ax
        normal[1] = ay
        normal[2] = az
        for r in range(3):
            F[r, 3] = p1[r]
        return TOUCHED, m, t, b
    theta, ph, which, s_a, s_b = apply_law(
        law, F, normal, b, n, ls, limit, target, tol, shapes, stepping, dtheta, planar, p0
    )
    done = math.isnan(theta)
    th = limit if done else theta
    x = body_stop(F, b, n, ls, ph, th, body_P, body_S, body_cnt, body_dev, body, hit)
    if not math.isnan(x):
        t = set_bend(F, b, x, ph, ls, rate, t, k, phi, bend_start, bend_end, A, F1)
        for r in range(4):
            for c4 in range(4):
                F[r, c4] = F1[r, c4]
        return SELF_CONTACT, m, t, b
    t = set_bend(F, b, th, ph, ls, rate, t, k, phi, bend_start, bend_end, A, F1)
    if done:
        for r in range(4):
            for c4 in range(4):
                F[r, c4] = F1[r, c4]
        return (GRASPED if b == n - 1 else LIMIT_REACHED), m, t, -1
    tt, sh, ax, ay, az, section, s = locate_touch(which, F, F1, s_a, s_b, b, n, ls, shapes, p0, p1)
    _record(touches, m, t, section, sh, p0, p1, tt, ax, ay, az, s)
    m += 1
    if shapes[sh, 1] > 0.5 or sh != support:
        return OBSTRUCTED, m, t, section
    normal[0] = ax
    normal[1] = ay
    normal[2] = az
    if body[0] > 0.0:  # the bent section's end: a node of the still part from now on
        body_add(body_P, body_S, body_cnt, body_dev, F1[:3, 3].copy(), (b + 1) * ls)
    for r in range(4):
        for c4 in range(4):
            F[r, c4] = F1[r, c4]
    for r in range(3):
        F[r, 3] += F1[r, 2] * (section - b) * ls
    return TOUCHED, m, t, section


# --------------------------------------------------------------------------------------------------
# 3. the reflex, compiled


@_jit
def coil_loop(
    F: np.ndarray,
    normal: np.ndarray,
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
    law: int,
    t0: float,
    k: np.ndarray,
    phi: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    touches: np.ndarray,
    m0: int,
    b_pause: int,
    body_P: np.ndarray,
    body_S: np.ndarray,
    body_cnt: np.ndarray,
    body_dev: np.ndarray,
    body: np.ndarray,
    hit: np.ndarray,
) -> tuple[int, int, float, int]:  # pragma: no cover - compiled
    """The reflex (paper Fig. 3) from a touch on section ``touched_in``: a touch on section ``i``
    bends section ``i + 1``, until the tip (``GRASPED``), a section reaching the limit without
    touching (``LIMIT_REACHED``; ``GRASPED`` if it is the last one), a touch on something else
    (``OBSTRUCTED``) or on itself (``SELF_CONTACT``, :func:`body_stop`).

    ``F`` is the frame at the start of the section after the touched one and ``normal`` the
    outward surface normal at the touch (both updated in place, see :func:`coil_section`).
    Returns ``(status, touches written, end time, touched section)``. When the next section to
    bend is ``b_pause`` or beyond it returns ``PAUSED``: call it again with ``touched_in`` = the
    touched section and ``t0`` = the time returned to go on (this is how the caller shows
    progress).
    """
    touched = touched_in
    t = t0
    m = m0
    while True:
        b = touched + 1
        if b >= n:
            return GRASPED, m, t, touched
        if b >= b_pause:
            return PAUSED, m, t, touched
        status, m, t, now = coil_section(
            F, normal, b, support, n, ls, limit, target, tol, shapes, stepping, dtheta, planar,
            rate, law, t, k, phi, bend_start, bend_end, touches, m, body_P, body_S, body_cnt,
            body_dev, body, hit,
        )  # fmt: skip
        if status != TOUCHED:
            return status, m, t, touched if now < 0 else now
        touched = now
