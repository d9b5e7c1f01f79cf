"""The paper's method: fixed small steps of the search time and of each section's bend (compiled).

``[coiling] method = "stepping"`` advances the circumnutation by the time the base takes to turn by
``angle_step`` and bends each section by ``angle_step`` at a time, stopping at the first step that
is within reach of a shape. The exact method (:mod:`tendrilsim.behaviour._roots`) finds the same
contacts without the steps' overshoot; ``docs/scenario.md`` compares them.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.behaviour._pieces import bend_pieces, straight_clearance

__all__ = ["step_bend", "step_search"]

_jit = njit(cache=True, error_model="numpy")


@_jit
def step_search(
    dt: float,
    t_max: float,
    target: float,
    law: np.ndarray,
    growth: np.ndarray,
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
        c, _, _ = straight_clearance(t, law, growth, shapes, origin, length, R, p1)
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
    """Bend by steps of ``dtheta`` up to ``limit`` (the last step ends there) until a piece comes
    within ``target``.

    Returns ``(theta, which)`` with ``which`` 1 for the bending chord, 2 for the rest; ``(nan,
    0)`` if the limit is reached without touching.
    """
    A = np.empty((4, 4))
    w = np.empty((4, 3))
    m = 1
    while True:
        theta = min(m * dtheta, limit)  # the last step ends at the limit itself
        cc, _, _, cr, _, _ = bend_pieces(
            theta, Fb, phi, ls, rest, shapes, A, w[0], w[1], w[2], w[3]
        )
        hit_c = use_chord and cc <= target
        hit_r = use_rest and cr <= target
        if hit_c or hit_r:
            if hit_c and hit_r:
                return theta, 1 if cc <= cr else 2
            return theta, 1 if hit_c else 2
        if theta >= limit:
            return math.nan, 0
        m += 1
