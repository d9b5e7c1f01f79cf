"""Compiled (numba) kernels of the kinematics: one section's transform and the chain product.

These are the hot paths of the simulator. They take plain float64 arrays, write into ``out``
arrays, allocate nothing, and are callable from other ``@njit`` functions. The NumPy reference
implementation in :mod:`tendrilsim.kinematics._constant_curvature` is what they are tested
against.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim._validation import TRANSFORM_TOL, is_rigid_transform


@njit(cache=True, inline="always")
def sinc(x: float) -> float:  # pragma: no cover - compiled
    """Unnormalised sinc, ``sin(x) / x`` with ``sinc(0) = 1`` (exact for every float)."""
    if x == 0.0:
        return 1.0
    return math.sin(x) / x


@njit(cache=True, inline="always")
def _fill_section(
    sh: float, ch: float, d: float, cp: float, sp: float, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Write a section transform from ``sin h, cos h``, the chord ``d`` and ``cos phi, sin phi``."""
    vm = -2.0 * sh * sh  # cos(2h) - 1
    st = 2.0 * sh * ch  # sin(2h)
    out[0, 0] = cp * cp * vm + 1.0
    out[0, 1] = sp * cp * vm
    out[0, 2] = cp * st
    out[0, 3] = d * sh * cp
    out[1, 0] = sp * cp * vm
    out[1, 1] = sp * sp * vm + 1.0
    out[1, 2] = sp * st
    out[1, 3] = d * sh * sp
    out[2, 0] = -cp * st
    out[2, 1] = -sp * st
    out[2, 2] = vm + 1.0
    out[2, 3] = d * ch
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True, inline="always")
def section_into(k: float, l: float, phi: float, out: np.ndarray) -> None:  # pragma: no cover
    """Write the Webster-Jones section transform (4, 4) into ``out``.

    ``p = l sinc(h) (sin h cos phi, sin h sin phi, cos h)``, ``R = Rz(phi) Ry(2h) Rz(-phi)``
    with ``h = k l / 2``. Uses four trigonometric calls.
    """
    h = 0.5 * k * l
    sh = math.sin(h)
    ch = math.cos(h)
    cp = math.cos(phi)
    sp = math.sin(phi)
    d = l * (sh / h if h != 0.0 else 1.0)  # chord length
    _fill_section(sh, ch, d, cp, sp, out)


@njit(cache=True, inline="always")
def _section_cached(
    k: float, l: float, phi: float, st: np.ndarray, A: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``A`` = the section's transform; the trigonometry of the bending angle is shared by runs
    of equal sections (a coil, the straight part): ``st`` = (k, l, sin h, cos h, chord) of the
    last one, recomputed only when (k, l) changes (start with NaN)."""
    if k != st[0] or l != st[1]:
        st[0] = k
        st[1] = l
        h = 0.5 * k * l
        st[2] = math.sin(h)
        st[3] = math.cos(h)
        st[4] = l * (st[2] / h if h != 0.0 else 1.0)
    _fill_section(st[2], st[3], st[4], math.cos(phi), math.sin(phi), A)


@njit(cache=True, inline="always")
def _compose_into(P: np.ndarray, A: np.ndarray, Q: np.ndarray) -> None:  # pragma: no cover
    """``Q[:3] = (P @ A)[:3]`` for rigid transforms (the last row of ``Q`` is not written)."""
    for r in range(3):
        p0 = P[r, 0]
        p1 = P[r, 1]
        p2 = P[r, 2]
        for c in range(4):
            Q[r, c] = p0 * A[0, c] + p1 * A[1, c] + p2 * A[2, c]
        Q[r, 3] += P[r, 3]


@njit(cache=True)
def chain_frames_into(
    k: np.ndarray, l: np.ndarray, phi: np.ndarray, base: np.ndarray, out: np.ndarray
) -> bool:  # pragma: no cover - compiled
    """Frames of a chain of sections: ``out[0] = base``, ``out[i + 1] = out[i] @ A_i``.

    Parameters
    ----------
    k, l, phi : ndarray, shape (n,)
        Curvature (1/m), length (m) and bending-plane angle (rad) of each section.
    base : ndarray, shape (4, 4)
    out : ndarray, shape (n + 1, 4, 4)
        Written in place.

    Returns
    -------
    valid : bool
        Whether every ``k``, ``l``, ``phi`` is finite and every ``l >= 0``. The test costs
        nothing: it is made where a value changes (NaN never equals the previous value). At the
        first invalid value the kernel stops and returns False, with ``out`` unfinished.
    """
    for r in range(4):
        for c in range(4):
            out[0, r, c] = base[r, c]
    return chain_between(k, l, phi, 0, k.shape[0], out, out[0, :3, :], True)


@njit(cache=True, inline="always")
def _step(
    out: np.ndarray, i: int, sh: float, ch: float, d: float, cp: float, sp: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Rotation (and last row) of frame ``i + 1`` from frame ``i`` and section ``i``, written into
    ``out``; returns the position increment ``c = R_i a`` (``T_{i+1} = c + T_i``).

    The section is given by ``sin h, cos h``, its chord ``d`` and ``cos phi, sin phi``
    (:func:`_fill_section`); its entries are scalars, and a straight one (``h = 0``, ``A = (I,
    (0, 0, d))``) is a copy and ``c = z d``: what the full product gives, to the last bit (its
    other terms are signed zeros), at a fraction of the cost.
    """
    if sh == 0.0 and ch == 1.0:
        for r in range(3):
            out[i + 1, r, 0] = out[i, r, 0]
            out[i + 1, r, 1] = out[i, r, 1]
            out[i + 1, r, 2] = out[i, r, 2]
        c0 = out[i, 0, 2] * d
        c1 = out[i, 1, 2] * d
        c2 = out[i, 2, 2] * d
    else:
        vm = -2.0 * sh * sh  # cos(2h) - 1
        st = 2.0 * sh * ch  # sin(2h)
        a00 = cp * cp * vm + 1.0
        a01 = sp * cp * vm
        a02 = cp * st
        a03 = d * sh * cp
        a11 = sp * sp * vm + 1.0
        a12 = sp * st
        a13 = d * sh * sp
        a22 = vm + 1.0
        a23 = d * ch
        for r in range(3):
            p0 = out[i, r, 0]
            p1 = out[i, r, 1]
            p2 = out[i, r, 2]
            out[i + 1, r, 0] = p0 * a00 + p1 * a01 + p2 * -a02
            out[i + 1, r, 1] = p0 * a01 + p1 * a11 + p2 * -a12
            out[i + 1, r, 2] = p0 * a02 + p1 * a12 + p2 * a22
        c0 = out[i, 0, 0] * a03 + out[i, 0, 1] * a13 + out[i, 0, 2] * a23
        c1 = out[i, 1, 0] * a03 + out[i, 1, 1] * a13 + out[i, 1, 2] * a23
        c2 = out[i, 2, 0] * a03 + out[i, 2, 1] * a13 + out[i, 2, 2] * a23
    out[i + 1, 3, 0] = 0.0
    out[i + 1, 3, 1] = 0.0
    out[i + 1, 3, 2] = 0.0
    out[i + 1, 3, 3] = 1.0
    return c0, c1, c2


@njit(cache=True)
def chain_between(
    k: np.ndarray,
    l: np.ndarray,
    phi: np.ndarray,
    start: int,
    stop: int,
    out: np.ndarray,
    inc: np.ndarray,
    positions: bool,
) -> bool:  # pragma: no cover - compiled
    """:func:`chain_frames_into` for sections ``start .. stop - 1`` only, from frame ``start``
    (already in ``out``): the rotations of frames ``start + 1 .. stop`` always; their positions
    if ``positions``, else (positions left as they are) the increments ``inc[i]``, shape (n, 3),
    with ``T_{i+1} = inc[i] + T_i``. Used to recompute only the part of a chain that changed.
    """
    k_prev = math.nan
    l_prev = math.nan
    p_prev = math.nan
    sh = ch = d = cp = sp = 0.0
    for i in range(start, stop):
        # the trigonometry of the bending angle is shared by runs of equal sections (a coil, the
        # straight part): recompute it only when (k, l) changes
        if k[i] != k_prev or l[i] != l_prev:
            k_prev = k[i]
            l_prev = l[i]
            if not (math.isfinite(k_prev) and math.isfinite(l_prev) and l_prev >= 0.0):
                return False
            h = 0.5 * k_prev * l_prev
            sh = math.sin(h)
            ch = math.cos(h)
            d = l_prev * (sh / h if h != 0.0 else 1.0)
        if phi[i] != p_prev:  # likewise the bending plane (the straight part has phi = 0)
            p_prev = phi[i]
            if not math.isfinite(p_prev):
                return False
            cp = math.cos(p_prev)
            sp = math.sin(p_prev)
        c0, c1, c2 = _step(out, i, sh, ch, d, cp, sp)
        if positions:
            out[i + 1, 0, 3] = c0 + out[i, 0, 3]
            out[i + 1, 1, 3] = c1 + out[i, 1, 3]
            out[i + 1, 2, 3] = c2 + out[i, 2, 3]
        else:
            inc[i, 0] = c0
            inc[i, 1] = c1
            inc[i, 2] = c2
    return True


@njit(cache=True)
def chain_frames_checked(
    k: np.ndarray, l: np.ndarray, phi: np.ndarray, base: np.ndarray, out: np.ndarray
) -> bool:  # pragma: no cover - compiled
    """:func:`chain_frames_into` after the checks of the public ``chain_frames``, fused.

    Returns False unless ``k``, ``l``, ``phi`` have one length ``n``, ``out`` has ``n + 1``
    frames, ``base`` is (4, 4) and passes :func:`~tendrilsim._validation.is_rigid_transform`
    with the default tolerance of ``check_transform``, and :func:`chain_frames_into` finds every
    value valid; the caller then runs the checks that raise the error. The arrays may have any
    strides.
    """
    n = k.shape[0]
    if l.shape[0] != n or phi.shape[0] != n or out.shape[0] != n + 1:
        return False
    if base.shape[0] != 4 or base.shape[1] != 4 or not is_rigid_transform(base, TRANSFORM_TOL):
        return False
    return chain_frames_into(k, l, phi, base, out)


@njit(cache=True)
def chain_frames_at_into(
    k: np.ndarray,
    l: np.ndarray,
    phi: np.ndarray,
    base: np.ndarray,
    at: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Like :func:`chain_frames_into`, but only the frames ``at`` (ascending indices in 0..n).

    ``out[j]`` is frame ``at[j]``; memory is O(len(at)), not O(n) (for drawing long chains).
    """
    n = k.shape[0]
    P = base.copy()
    Q = base.copy()  # its last row stays [0, 0, 0, 1]
    A = np.empty((4, 4))
    st = np.full(5, np.nan)
    j = 0
    m = at.shape[0]
    for i in range(n + 1):
        while j < m and at[j] == i:
            out[j] = P
            j += 1
        if j >= m or i == n:
            break
        _section_cached(k[i], l[i], phi[i], st, A)
        _compose_into(P, A, Q)
        P[:3] = Q[:3]


@njit(cache=True)
def section_transforms_into(
    k: np.ndarray, l: np.ndarray, phi: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Batch of independent section transforms, ``out[i] = A(k[i], l[i], phi[i])``."""
    for i in range(k.shape[0]):
        section_into(k[i], l[i], phi[i], out[i])


@njit(cache=True)
def hinge_chain_into(
    frames: np.ndarray,
    start: int,
    theta: np.ndarray,
    hinge: np.ndarray,
    upper: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Frames of a chain of rigid modules with hinges, from module ``start`` on (in place).

    Module ``m`` starts at ``F = frames[2 m]``; its hinge sits ``hinge[m]`` along F's z axis and
    turns the rest by ``R_m``; the upper element runs ``upper[m]`` along the turned z axis::

        frames[2 m + 1] = F Tz(hinge[m]) R_m,   frames[2 m + 2] = frames[2 m + 1] Tz(upper[m])

    ``R_m = Ry(theta[m, 0])`` (one hinge, bending toward +x) or ``Ry(theta[m, 0]) Rx(-theta[m,
    1])`` (two), each the rotation of a constant-curvature section of that bending angle in the
    plane 0 (or pi/2), written as :func:`_fill_section` writes it. Tested against the product
    of :func:`~tendrilsim.kinematics.section_transforms` (``tests/test_robot_kernels.py``).

    Parameters
    ----------
    frames : ndarray, shape (2 n + 1, 4, 4)
        ``frames[2 start]`` is read; the frames after it are written.
    start : int
    theta : ndarray, shape (n, H), rad
    hinge, upper : ndarray, shape (n,), m
        Each module's basal and upper element lengths.
    """
    n = theta.shape[0]
    two = theta.shape[1] == 2
    cq = math.cos(0.5 * math.pi)  # the plane pi/2 as section_transforms evaluates it
    for m in range(start, n):
        h = 0.5 * theta[m, 0]
        sh = math.sin(h)
        ch = math.cos(h)
        vm = -2.0 * sh * sh
        st = 2.0 * sh * ch
        # R = Ry: rows (vm + 1, 0, st), (0, 1, 0), (-st, 0, vm + 1)
        r00, r01, r02 = vm + 1.0, 0.0, st
        r10, r11, r12 = 0.0, 1.0, 0.0
        r20, r21, r22 = -st, 0.0, vm + 1.0
        if two:
            hb = 0.5 * theta[m, 1]
            sb = math.sin(hb)
            cb = math.cos(hb)
            wm = -2.0 * sb * sb
            sc = 2.0 * sb * cb
            b00 = cq * cq * wm + 1.0
            b01 = cq * wm
            b02 = cq * sc
            b11 = wm + 1.0
            b12 = sc
            b22 = wm + 1.0
            # R = Ra @ Rb (Rb rows: (b00, b01, b02), (b01, b11, b12), (-b02, -b12, b22))
            a0, a1, a2 = r00, r01, r02
            r00 = a0 * b00 + a1 * b01 - a2 * b02
            r01 = a0 * b01 + a1 * b11 - a2 * b12
            r02 = a0 * b02 + a1 * b12 + a2 * b22
            a0, a1, a2 = r10, r11, r12
            r10 = a0 * b00 + a1 * b01 - a2 * b02
            r11 = a0 * b01 + a1 * b11 - a2 * b12
            r12 = a0 * b02 + a1 * b12 + a2 * b22
            a0, a1, a2 = r20, r21, r22
            r20 = a0 * b00 + a1 * b01 - a2 * b02
            r21 = a0 * b01 + a1 * b11 - a2 * b12
            r22 = a0 * b02 + a1 * b12 + a2 * b22
        q = 2 * m
        hm = hinge[m]
        um = upper[m]
        for r in range(3):
            f0 = frames[q, r, 0]
            f1 = frames[q, r, 1]
            f2 = frames[q, r, 2]
            x0 = f0 * r00 + f1 * r10 + f2 * r20
            x1 = f0 * r01 + f1 * r11 + f2 * r21
            x2 = f0 * r02 + f1 * r12 + f2 * r22
            p = f2 * hm + frames[q, r, 3]
            frames[q + 1, r, 0] = x0
            frames[q + 1, r, 1] = x1
            frames[q + 1, r, 2] = x2
            frames[q + 1, r, 3] = p
            frames[q + 2, r, 0] = x0
            frames[q + 2, r, 1] = x1
            frames[q + 2, r, 2] = x2
            frames[q + 2, r, 3] = x2 * um + p
        for k in range(1, 3):
            frames[q + k, 3, 0] = 0.0
            frames[q + k, 3, 1] = 0.0
            frames[q + k, 3, 2] = 0.0
            frames[q + k, 3, 3] = 1.0
