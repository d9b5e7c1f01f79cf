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

from tendrilsim._jit import njit
from tendrilsim.kinematics._kernels import chain_between
from tendrilsim.trajectory.circumnutation import base_rotation_into, length_at

__all__ = ["FC_WIDTH", "state_into", "tips_into"]

#: floats of the packed free-coiling record: sections, start (s), end (s), pull (m), direction (3)
FC_WIDTH = 7

_jit = njit(cache=True, error_model="numpy")


@njit(cache=True, error_model="numpy", inline="always")
def _curvature_at(t: float, s0: float, e: float, kappa: float) -> float:  # pragma: no cover
    """Curvature at time ``t`` of a section bent to ``kappa`` from ``s0`` to ``e`` (NaN: never)."""
    if math.isnan(s0) or t <= s0:
        return 0.0
    d = e - s0
    f = 1.0 if (d <= 0.0 or t >= e) else (t - s0) / d
    return kappa * f


@_jit
def _lengths_at(
    t: float, growth: np.ndarray, search_end: float, fc: np.ndarray, n: int
) -> tuple[float, int, float]:  # pragma: no cover - compiled
    """How the sections' lengths differ at time ``t`` from ``section_length``:
    ``(lt, m, short)``: every length is ``lt`` if ``lt`` is not NaN (the search grows the
    tendril), and sections ``0 .. m - 1`` are ``short`` shorter (free coiling)."""
    lt = math.nan
    if t < search_end and growth[0] > 0.0:
        lt = length_at(t, growth, 0.0) / n
    m = int(fc[0])
    t0 = fc[1]
    t1 = fc[2]
    short = 0.0
    if m > 0 and not math.isnan(t0) and t > t0:
        s = 1.0 if t >= t1 else (t - t0) / (t1 - t0)
        short = fc[3] * s / m
    else:
        m = 0
    return lt, m, short


@_jit
def _base_at(
    t: float,
    law: np.ndarray,
    search_end: float,
    base_after: np.ndarray,
    fc: np.ndarray,
    base_out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The stem pose at time ``t`` (see :func:`state_into`)."""
    if t < search_end:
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
        for r in range(3):
            base_out[r, 3] += fc[4 + r] * fc[3] * s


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
        k_out[i] = _curvature_at(t, bend_start[i], bend_end[i], curvature[i])
    lt, m, short = _lengths_at(t, growth, search_end, fc, n)
    for i in range(n):
        l_out[i] = section_length[i] if math.isnan(lt) else lt
    for i in range(m):
        l_out[i] -= short
    _base_at(t, law, search_end, base_after, fc, base_out)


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
    """Stem pose (N, 4, 4) and tip position (N, 3) of a result at each of ``times``.

    Exactly what :func:`state_into` and
    :func:`~tendrilsim.kinematics._kernels.chain_frames_into` give at each time, to the last
    bit, without their cost per section and sample: see :func:`_tips_general`. A run's samples
    (times in order, sections bent one after the other after the search, the free-coiling part
    straight) take :func:`_tips_in_order`, which also finds what changed between two samples
    without looking at every section.
    """
    n = curvature.shape[0]
    ordered = True
    for j in range(1, times.shape[0]):
        if times[j] < times[j - 1]:
            ordered = False
    s_prev = -math.inf
    e_prev = -math.inf
    for i in range(n):
        if not math.isnan(bend_start[i]):
            if bend_start[i] < s_prev or bend_end[i] < e_prev or bend_start[i] < search_end:
                ordered = False
            s_prev = bend_start[i]
            e_prev = bend_end[i]
    for i in range(min(int(fc[0]), n)):
        if not math.isnan(bend_start[i]):
            ordered = False
    args = (
        times, law, growth, search_end, base_after, curvature, phi, section_length,
        bend_start, bend_end, fc, base_out, tip_out,
    )  # fmt: skip
    if ordered:
        _tips_in_order(*args)
    else:
        _tips_general(*args)


@_jit
def _tips_in_order(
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
    """:func:`_tips_general` for times in order and sections bent in order after the search,
    with the free-coiling sections straight (what :func:`tips_into` checks).

    Then only bent sections have a curvature, their lengths never change, and between two
    samples the sections that changed are those still bending at the first whose bending had
    started by the second: the first of them is found by a pointer that only moves forward,
    and the last bent section by another. Every number is computed as in
    :func:`_tips_general`.
    """
    n = curvature.shape[0]
    bent = np.nonzero(~np.isnan(bend_start))[0]
    k = np.zeros(n)
    l = np.empty(n)
    frames = np.empty((n + 1, 4, 4))  # rotations (their positions column is not used)
    inc = np.empty((n, 3))
    pos = np.empty((n + 1, 3))
    valid = -1
    done = 0  # bent[:done] had finished bending by the previous sample (k final)
    started = 0  # bent[:started] have started bending (by this sample, after the update)
    t_prev = -math.inf
    lt_prev = math.nan
    short_prev = math.nan
    m_prev = 0
    for j in range(times.shape[0]):
        t = times[j]
        B = base_out[j]
        _base_at(t, law, search_end, base_after, fc, B)
        lt, m, short = _lengths_at(t, growth, search_end, fc, n)
        # bent[:started] had started by the previous sample, so their curvature is in k
        while done < started and bend_end[bent[done]] <= t_prev:
            done += 1
        while started < bent.shape[0] and bend_start[bent[started]] < t:
            started += 1
        s_rot = 0
        s_pos = 0
        if valid >= 0:
            turned = False
            moved = False
            for r in range(3):
                for c in range(3):
                    if B[r, c] != frames[0, r, c]:
                        turned = True
                if B[r, 3] != pos[0, r]:
                    moved = True
            lengths_changed = not (
                (lt == lt_prev or (math.isnan(lt) and math.isnan(lt_prev))) and short == short_prev
            )
            s_rot = 0 if turned else valid
            if done < started:  # bent[done] is the first section that bent since then
                s_rot = min(s_rot, bent[done])
            s_pos = 0 if (turned or moved or lengths_changed) else s_rot
        for r in range(4):
            for c in range(4):
                frames[0, r, c] = B[r, c]
        for r in range(3):
            pos[0, r] = B[r, 3]
        # the curvatures now: only the bent sections have one, and none after bent[started - 1]
        tail = 0
        if started > 0:
            for q in range(done, started):
                i = bent[q]
                k[i] = _curvature_at(t, bend_start[i], bend_end[i], curvature[i])
            tail = bent[started - 1] + 1
            while tail > 0 and k[tail - 1] == 0.0:
                tail -= 1
        # straight sections before s_rot whose length changed: new increments, same rotation
        # (without growth, only the free-coiling sections' lengths change)
        hi = min(s_rot, tail)
        if math.isnan(lt) and math.isnan(lt_prev):
            hi = min(hi, max(m, m_prev))
        for i in range(s_pos, hi):
            if k[i] == 0.0:
                li = section_length[i] if math.isnan(lt) else lt
                l[i] = li - short if i < m else li
                for r in range(3):
                    inc[i, r] = frames[i, r, 2] * l[i]
        for i in range(s_rot, tail):
            li = section_length[i] if math.isnan(lt) else lt
            l[i] = li - short if i < m else li
        if s_rot < tail:
            chain_between(k, l, phi, s_rot, tail, frames, inc, False)
        valid = tail
        t_prev = t
        lt_prev = lt
        short_prev = short
        m_prev = m
        # positions: T_{i+1} = c_i + T_i from s_pos, then the straight tail
        s0 = min(s_pos, tail)
        x0, x1, x2 = pos[s0, 0], pos[s0, 1], pos[s0, 2]
        for i in range(s0, tail):
            x0 = inc[i, 0] + x0
            x1 = inc[i, 1] + x1
            x2 = inc[i, 2] + x2
            pos[i + 1, 0] = x0
            pos[i + 1, 1] = x1
            pos[i + 1, 2] = x2
        z0, z1, z2 = frames[tail, 0, 2], frames[tail, 1, 2], frames[tail, 2, 2]
        for i in range(tail, n):
            li = section_length[i] if math.isnan(lt) else lt
            if i < m:
                li = li - short
            x0 = z0 * li + x0
            x1 = z1 * li + x1
            x2 = z2 * li + x2
        tip_out[j, 0] = x0
        tip_out[j, 1] = x1
        tip_out[j, 2] = x2


@_jit
def _tips_general(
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
    """:func:`tips_into` for any times and bending history.

    Incremental, and exactly :func:`~tendrilsim.kinematics._kernels.chain_frames_into` on the
    whole chain, to the last bit. That
    kernel computes frame ``i + 1`` as rotation ``R_{i+1} = R_i A_i`` and position
    ``T_{i+1} = c_i + T_i`` with the increment ``c_i = R_i a_i`` (``a_i`` the section's chord);
    this one keeps, from the previous sample, the frames and increments up to its last bent
    section, and recomputes

    - rotations and increments only from the first section whose curvature (or, if bent, length)
      changed, or from the stem if it turned;
    - the increments of straight sections whose length changed (``c_i = z_i l_i``), and the
      positions (one addition each) from the first section that changed, or from the stem if it
      moved (search, free coiling);
    - after the last bent section, only the tip: straight sections do not turn the frame.
    """
    n = curvature.shape[0]
    k = np.empty(n)
    l = np.empty(n)
    k_done = np.empty(n)  # the chain of sections 0 .. valid - 1 that `frames` and `inc` hold
    l_done = np.empty(n)
    frames = np.empty((n + 1, 4, 4))  # rotations (their positions column is not used)
    inc = np.empty((n, 3))
    pos = np.empty((n + 1, 3))
    valid = -1
    for j in range(times.shape[0]):
        B = base_out[j]
        state_into(
            times[j], law, growth, search_end, base_after, curvature, section_length,
            bend_start, bend_end, fc, B, k, l,
        )  # fmt: skip
        s_rot = 0  # first section whose rotation or increment must be recomputed
        s_pos = 0  # first section whose position must be recomputed
        if valid >= 0:
            turned = False
            moved = False
            for r in range(3):
                for c in range(3):
                    if B[r, c] != frames[0, r, c]:
                        turned = True
                if B[r, 3] != pos[0, r]:
                    moved = True
            s_rot = 0 if turned else valid
            s_pos = 0 if (turned or moved) else valid
            for i in range(s_rot):
                if k[i] != k_done[i] or (l[i] != l_done[i] and k[i] != 0.0):
                    s_rot = i
                    break
            for i in range(min(s_pos, s_rot)):
                if l[i] != l_done[i]:
                    s_pos = i
                    break
            s_pos = min(s_pos, s_rot)
        for r in range(4):
            for c in range(4):
                frames[0, r, c] = B[r, c]
        for r in range(3):
            pos[0, r] = B[r, 3]
        tail = n  # sections tail .. n - 1 are straight
        while tail > 0 and k[tail - 1] == 0.0:
            tail -= 1
        # straight sections before s_rot whose length changed: new increments, same rotation
        for i in range(s_pos, min(s_rot, tail)):
            if k[i] == 0.0 and l[i] != l_done[i]:
                for r in range(3):
                    inc[i, r] = frames[i, r, 2] * l[i]
        if s_rot < tail:
            chain_between(k, l, phi, s_rot, tail, frames, inc, False)
        for i in range(s_pos, tail):
            k_done[i] = k[i]
            l_done[i] = l[i]
        valid = tail
        # positions: T_{i+1} = c_i + T_i from s_pos, then the straight tail
        s0 = min(s_pos, tail)
        x0, x1, x2 = pos[s0, 0], pos[s0, 1], pos[s0, 2]
        for i in range(s0, tail):
            x0 = inc[i, 0] + x0
            x1 = inc[i, 1] + x1
            x2 = inc[i, 2] + x2
            pos[i + 1, 0] = x0
            pos[i + 1, 1] = x1
            pos[i + 1, 2] = x2
        z0, z1, z2 = frames[tail, 0, 2], frames[tail, 1, 2], frames[tail, 2, 2]
        for i in range(tail, n):
            x0 = z0 * l[i] + x0
            x1 = z1 * l[i] + x1
            x2 = z2 * l[i] + x2
        tip_out[j, 0] = x0
        tip_out[j, 1] = x1
        tip_out[j, 2] = x2
