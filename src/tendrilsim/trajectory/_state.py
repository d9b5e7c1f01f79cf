"""The chain's state at any time, from a run's compact record (compiled).

A run is recorded compactly (``tendrilsim.result``): the circumnutation law, the growth, when the
search stopped and the stem pose after it, each section's final curvature, bending plane and
bending times, and the free-coiling pull. :func:`state_into` rebuilds the chain at any time
exactly from that record; :func:`tips_into` does it for many times at once. Both the simulator
(to sample its run) and :class:`tendrilsim.result.Result` (to answer ``state_at``) use them.

Rules (see :meth:`tendrilsim.result.Result.state_at`): a section bends at a constant rate between
its ``bend_start`` and ``bend_end``; during the search the stem turns by the law and the sections
have the grown length; during free coiling the sections from the stem to the first contact
shorten together while the stem moves by the pull.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tendrilsim.kinematics._kernels import chain_frames_into
from tendrilsim.trajectory.circumnutation import base_rotation_into, length_at

__all__ = ["FC_WIDTH", "state_into", "tips_into"]

#: floats of the packed free-coiling record: sections, start (s), end (s), pull (m), direction (3)
FC_WIDTH = 7

_jit = njit(cache=True, error_model="numpy")


@_jit
def state_into(
    t: float,
    law: np.ndarray,
    growth: np.ndarray,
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
    """Write the stem pose, curvatures and lengths of a recorded chain at time ``t``.

    Parameters
    ----------
    t : float
        s.
    law : ndarray, shape (8,)
        The packed circumnutation law (:meth:`~tendrilsim.trajectory.SearchLaw.pack`).
    growth : ndarray, shape (3,)
        The packed growth (:meth:`~tendrilsim.trajectory.Growth.pack`).
    search_end : float
        When the search stopped, s.
    base_after : ndarray, shape (4, 4)
        Stem pose from then until the free coiling.
    curvature, section_length, bend_start, bend_end : ndarray, shape (n,)
        Final curvature (1/m), length (m) and bending times (s, NaN: never bent).
    fc : ndarray, shape (7,)
        The packed free-coiling pull (:data:`FC_WIDTH`).
    base_out : ndarray, shape (4, 4)
        Written: stem pose.
    k_out, l_out : ndarray, shape (n,)
        Written: curvature (1/m) and length (m) of each section.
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
        if growth[0] > 0.0:
            lt = length_at(t, growth, 0.0) / n
            for i in range(n):
                l_out[i] = lt
        base_rotation_into(t, law, base_out)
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
    law: np.ndarray,
    growth: np.ndarray,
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
    """Stem pose (N, 4, 4) and tip position (N, 3) of a recorded chain at each of ``times``."""
    n = curvature.shape[0]
    k = np.empty(n)
    l = np.empty(n)
    frames = np.empty((n + 1, 4, 4))
    for j in range(times.shape[0]):
        state_into(
            times[j], law, growth, search_end, base_after, curvature, section_length,
            bend_start, bend_end, fc, base_out[j], k, l,
        )  # fmt: skip
        chain_frames_into(k, l, phi, base_out[j], frames)
        for r in range(3):
            tip_out[j, r] = frames[n, r, 3]
