"""The moving pieces of the tendril whose clearance the search and the coiling watch (compiled).

Three kinds of piece, each a straight segment whose clearance to the shapes is a Lipschitz
function of one parameter ``x`` (what :mod:`tendrilsim.behaviour._roots` needs):

``STRAIGHT``
    the arc-length span ``[s_a, s_b]`` of the straight tendril during circumnutation; ``x`` is
    the time (the law and the growth move it);
``CHORD``
    the chord of section ``b`` bent by ``x`` (rad) toward ``phi``;
``REST``
    the span ``[s_a, s_b]`` of the straight rest after section ``b`` bent by ``x``.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.behaviour._dispatch import segment_min_all
from tendrilsim.kinematics._kernels import section_into
from tendrilsim.trajectory.circumnutation import base_rotation_into, length_at

__all__ = [
    "CHORD",
    "REST",
    "STRAIGHT",
    "bend_pieces",
    "bent_end",
    "piece_value",
    "straight_clearance",
]

STRAIGHT, CHORD, REST = 0, 1, 2

_jit = njit(cache=True, error_model="numpy")


@_jit
def straight_clearance(
    t: float,
    law: np.ndarray,
    growth: np.ndarray,
    shapes: np.ndarray,
    origin: np.ndarray,
    length: float,
    R: np.ndarray,
    p1: np.ndarray,
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Clearance ``(c, t, shape)`` of the whole straight tendril at time ``t`` of the search."""
    base_rotation_into(t, law, R)
    L = length_at(t, growth, length)
    for r in range(3):
        p1[r] = origin[r] + L * R[r, 2]
    return segment_min_all(shapes, origin, p1)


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


@_jit
def piece_value(
    kind: int,
    x: float,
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
    A: np.ndarray,
    w3: np.ndarray,
    w4: np.ndarray,
) -> float:  # pragma: no cover - compiled
    """Clearance minus ``target`` of one piece of the tendril at parameter ``x``.

    kind STRAIGHT: ``x`` is the time of the search, the piece is ``[s_a, s_b]`` of arc length of
    the straight tendril; CHORD: ``x`` is the bending angle of section b, the piece its chord;
    REST: the piece ``[s_a, s_b]`` of the straight rest after section b. ``A``, ``w3`` (3, 3)
    and ``w4`` (3,) are scratch.
    """
    p0 = w3[0]
    p1 = w3[1]
    if kind == STRAIGHT:
        # a piece not grown yet is the tip point: continuous in x, as the root search needs
        L = length_at(x, growth, s_b)
        s_0 = min(s_a, L)
        s_1 = min(s_b, L)
        base_rotation_into(x, law, A)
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
