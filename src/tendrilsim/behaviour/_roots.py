"""The first root of a Lipschitz function: the contact-finding guarantee (compiled).

``g(x) = clearance(x) - target`` of a piece (:mod:`tendrilsim.behaviour._pieces`) is Lipschitz in
its parameter, with a known constant. :func:`first_root` finds its smallest root in an interval,
grazing (tangent) contacts included, to within a tolerance; :func:`split_first_root` does it for a
long straight piece split into pieces of doubling length, so that the near pieces (the ones close
to the support) get a small Lipschitz constant.

The bisection keeps a stack of pending intervals, one per level at most; it is sized from the
number of levels the tolerance allows (:func:`stack_levels`), and an interval that floating point
cannot halve any more counts as resolved, so the search never runs out of stack. Should it ever
(a bug), it raises :class:`RootSearchError` instead of returning a guess, so the first-contact
guarantee holds or the run fails loudly.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.behaviour._pieces import piece_value

__all__ = [
    "MAX_EVALUATIONS",
    "RootSearchError",
    "RootSearchLimit",
    "first_root",
    "split_first_root",
    "stack_levels",
    "xtol_for",
]

_jit = njit(cache=True, error_model="numpy")

#: halvings after which any float interval is at the resolution of floating point
_MAX_LEVELS = 1100


#: evaluations of ``g`` one root search may spend (about a second of work); then it raises
#: :class:`RootSearchLimit`, which the simulator reports as a work limit (exit 2)
MAX_EVALUATIONS = 20_000_000


class RootSearchError(RuntimeError):
    """The root finder could not keep its guarantee (it ran out of stack)."""


class RootSearchLimit(RootSearchError):
    """A root search reached :data:`MAX_EVALUATIONS` (a piece too fast for the tolerance)."""


@_jit
def stack_levels(h: float, xtol: float) -> int:  # pragma: no cover - compiled
    """Stack rows the bisection of an interval of width ``h`` to width ``xtol`` needs.

    A pending interval is pushed only while wider than ``xtol``, and at most one waits per level,
    so ``ceil(log2(h / xtol))`` levels plus the current pair suffice.
    """
    if not (xtol > 0.0) or not (h > 0.0) or not math.isfinite(h / xtol):
        return _MAX_LEVELS + 4
    return min(max(math.ceil(math.log2(max(h / xtol, 1.0))), 0), _MAX_LEVELS) + 4


@_jit
def first_root(
    kind: int,
    a: float,
    b: float,
    h: float,
    lip: float,
    xtol: float,
    target: float,
    law: np.ndarray,
    growth: np.ndarray,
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
    ``[a, b]`` is walked in windows of ``h``.

    Raises
    ------
    RootSearchError
        If the bisection ran out of stack (it cannot: see the module documentation).
    RootSearchLimit
        After :data:`MAX_EVALUATIONS` evaluations (bounded work).
    """
    A = np.empty((4, 4))
    w3 = np.empty((3, 3))
    w4 = np.empty(3)
    ga = piece_value(kind, a, target, law, growth, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4)
    if ga <= 0.0:
        return a
    evaluations = 0
    stack = np.empty((stack_levels(h, xtol), 4))
    x = a
    gx = ga
    while x < b:
        y = min(x + h, b)
        evaluations += 1
        if evaluations > MAX_EVALUATIONS:
            raise RootSearchLimit("first_root: work limit reached")
        gy = piece_value(
            kind, y, target, law, growth, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4
        )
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
            m = 0.5 * (x0 + x1)
            if x1 - x0 <= xtol or m <= x0 or m >= x1:  # resolved (or at float resolution)
                if g1 <= 0.0:
                    return x1
                continue  # within tolerance of touching but not touching
            evaluations += 1
            if evaluations > MAX_EVALUATIONS:
                raise RootSearchLimit("first_root: work limit reached")
            gm = piece_value(
                kind, m, target, law, growth, shapes, origin, s_a, s_b, Fb, phi, ls, A, w3, w4
            )
            if top + 2 > stack.shape[0]:
                raise RootSearchError("first_root: bisection stack exhausted")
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
def xtol_for(tol: float, lip: float, scale: float) -> float:  # pragma: no cover - compiled
    """Tolerance in ``x`` that gives ``tol`` in clearance (at least ``1e-13 scale``)."""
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
    law: np.ndarray,
    growth: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    Fb: np.ndarray,
    phi: float,
    ls: float,
    start: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """First root over a long straight piece ``[0, total]``, split into pieces of doubling length.

    The root is searched in ``[start, b]``: a caller goes through a long interval in windows, so
    that it can answer Ctrl-C between them.

    A point at arc length ``s`` moves at most ``rate (offset + s)`` per unit ``x``, so the piece
    ``[s_a, s_b]`` has Lipschitz constant ``rate (offset + s_b) + extra`` (``extra``: how fast a
    growing piece's end advances): the near pieces, which are the ones close to the support, get
    a small constant and the far ones, which are far from it, a large one. Each later piece is
    searched only up to the best root found so far.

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
            kind, start, upper, h, lip, xtol_for(tol, lip, b), target, law, growth, shapes,
            origin, s_a, s_b, Fb, phi, ls,
        )  # fmt: skip
        if not math.isnan(x) and (math.isnan(best) or x < best):
            best = x
            best_a = s_a
            best_b = s_b
        if s_b >= total:
            break
        s_a = s_b
        s_b = min(2.0 * s_b, total)
    return best, best_a, best_b
