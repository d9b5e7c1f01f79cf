"""Tendril perversion: two helices of opposite handedness joined so that the ends do not twist.

Model (paper §2, Fig. 2c; §4.2.2). The centreline of a free-coiled FC part of wire length ``l0``
is parametrised by arc length ``s`` in ``[0, l0]`` on a cylinder of radius ``R = D / 2`` about the
z axis:

.. math::

    r(s) = (R\\cos\\psi(s),\\; R\\sin\\psi(s),\\; z(s)), \\qquad
    \\psi'(s) = \\omega\\, g(s), \\qquad z'(s) = \\sqrt{1 - (R\\omega g(s))^2},

so that ``|r'(s)| = 1`` exactly (``s`` is arc length and the total arc length is ``l0``). The
handedness profile ``g`` is +1 on the first helix, -1 on the second and
``g = cos(pi (s - s1) / l_t)`` on the perversion, a transition of length ``l_t`` centred on the
wire, which makes ``psi'`` and so the curvature continuous. Both helices have the same length
``(l0 - l_t) / 2``, so ``psi(l0) = psi(0)``: equal turns of each handedness and zero net twist.
Both ends lie at the same azimuth, so the end-to-end vector is along z.

The one unknown, ``a = R omega = cos(alpha)`` (``alpha`` the helices' pitch angle), follows from the
end-to-end distance ``e``:

.. math::

    e = (l_0 - l_t)\\sqrt{1 - a^2} + \\frac{2 l_t}{\\pi} E(a^2),

with ``E`` the complete elliptic integral of the second kind, solved by Brent's method; ``z(s)``
on the transition uses the incomplete integral, so points are exact, not integrated numerically.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from tendrilsim.mechanics._common import positive

__all__ = ["Perversion", "perversion_centreline", "perversion_min_end_to_end"]


@dataclass(frozen=True)
class Perversion:
    """The centreline of a perverted helix (see :func:`perversion_centreline`). SI units.

    Attributes
    ----------
    s : ndarray, shape (n,), m
        Arc length of each point, from 0 to ``free_length``.
    points : ndarray, shape (n, 3), m
        Centreline points; the helix axis is z, the first point at ``(R, 0, 0)``.
    frames : ndarray, shape (n, 3, 3)
        Frenet frames as rotation matrices with columns (normal, binormal, tangent): the frame's
        z axis is the tangent, as for the tendril's section frames.
    azimuth : ndarray, shape (n,), rad
        ``psi(s)``, the angle about the helix axis (unwrapped).
    curvature, torsion : ndarray, shape (n,), 1/m
        Of the centreline.
    free_length, coil_diameter, end_to_end, transition_length : float, m
        The inputs (``transition_length`` is ``l_t``).
    pitch_angle : float, rad
        ``alpha`` of both helices (angle of the tangent above the plane normal to the axis).
    pitch : float, m
        Axial advance of a helix per turn, ``pi D tan(alpha)``.
    turns_per_helix : float
        Turns of each handedness (the helix and its half of the perversion).
    net_twist : float, rad
        ``psi(l0) - psi(0)``: the total signed rotation about the axis (0 up to rounding).
    first_handedness : str
        ``"right"`` or ``"left"``: the handedness of the helix at ``s = 0``.
    """

    s: NDArray[np.float64]
    points: NDArray[np.float64]
    frames: NDArray[np.float64]
    azimuth: NDArray[np.float64]
    curvature: NDArray[np.float64]
    torsion: NDArray[np.float64]
    free_length: float
    coil_diameter: float
    end_to_end: float
    transition_length: float
    pitch_angle: float
    pitch: float
    turns_per_helix: float
    net_twist: float
    first_handedness: str

    @property
    def tangents(self) -> NDArray[np.float64]:
        """Unit tangents, shape (n, 3)."""
        return self.frames[:, :, 2]

    @property
    def transforms(self) -> NDArray[np.float64]:
        """The frames as homogeneous transforms, shape (n, 4, 4)."""
        T = np.zeros((self.s.size, 4, 4))
        T[:, :3, :3] = self.frames
        T[:, :3, 3] = self.points
        T[:, 3, 3] = 1.0
        return T

    def polyline_length(self) -> float:
        """Length of the polyline through :attr:`points` (tends to ``free_length`` as n grows)."""
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))


def _end_to_end(a: float, l0: float, lt: float) -> float:
    """End-to-end distance for ``a = R omega`` in [0, 1]."""
    from scipy.special import ellipe

    return (l0 - lt) * math.sqrt(max(1.0 - a * a, 0.0)) + 2.0 * lt / math.pi * float(ellipe(a * a))


def perversion_min_end_to_end(
    free_length: float,
    coil_diameter: float,
    *,
    wire_diameter: float | None = None,
    transition_length: float | None = None,
) -> float:
    """Shortest end-to-end distance (m) a perverted spring can have: ``end_to_end`` must exceed it.

    Below it the coils would overlap (with ``wire_diameter``: axial advance per turn ``< d_t``) or
    the helices would be flat. Same parameters as :func:`perversion_centreline`; ``inf`` when
    ``coil_diameter <= wire_diameter`` or ``transition_length >= free_length`` (no spring fits).

    Examples
    --------
    >>> e = perversion_min_end_to_end(24.6e-3, 5e-3, wire_diameter=1.5e-3)
    >>> 0.0 < e < 24.6e-3
    True
    """
    l0 = float(positive(free_length, "free_length"))
    D = float(positive(coil_diameter, "coil_diameter"))
    lt = min(math.pi * D, 0.25 * l0) if transition_length is None else float(transition_length)
    if not 0.0 < lt < l0:
        return math.inf
    a_max = 1.0
    if wire_diameter is not None:
        d = float(positive(wire_diameter, "wire_diameter"))
        if D <= d:
            return math.inf
        a_max = 1.0 / math.sqrt(1.0 + (d / (math.pi * D)) ** 2)
    return _end_to_end(a_max, l0, lt)


def perversion_centreline(
    free_length: float,
    coil_diameter: float,
    end_to_end: float,
    *,
    wire_diameter: float | None = None,
    transition_length: float | None = None,
    n_points: int = 401,
    first_handedness: Literal["right", "left"] = "right",
) -> Perversion:
    """Centreline of a free-coiled FC part: two opposite helices joined by a perversion.

    Parameters
    ----------
    free_length : float, m
        Wire (arc) length ``l0`` > 0.
    coil_diameter : float, m
        Mean coil diameter ``D`` > 0 (helix radius ``D / 2``).
    end_to_end : float, m
        Distance between the two ends, ``0 < e < l0``.
    wire_diameter : float, m, optional
        If given, check that neighbouring coils do not overlap (axial advance per turn
        ``>= d_t``) and that ``D > d_t``.
    transition_length : float, m, optional
        Length ``l_t`` of the perversion; by default the length of one coil, ``pi D``, capped
        at ``l0 / 4``.
    n_points : int
        Number of points, >= 3, equally spaced in arc length.
    first_handedness : {"right", "left"}
        Handedness of the helix at ``s = 0``; the other helix has the opposite one.

    Returns
    -------
    Perversion

    Raises
    ------
    ValueError
        For non-positive lengths, ``end_to_end`` outside what the geometry allows (it names the
        reachable range), or overlapping coils.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipeinc

    l0 = float(positive(free_length, "free_length"))
    D = float(positive(coil_diameter, "coil_diameter"))
    e = float(positive(end_to_end, "end_to_end"))
    if first_handedness not in ("right", "left"):
        raise ValueError(f"first_handedness must be 'right' or 'left', got {first_handedness!r}")
    if n_points < 3:
        raise ValueError(f"n_points must be >= 3, got {n_points}")
    R = 0.5 * D
    if transition_length is None:
        lt = min(math.pi * D, 0.25 * l0)
    else:
        lt = float(positive(transition_length, "transition_length"))
        if lt >= l0:
            raise ValueError(
                f"transition_length must be < free_length ({l0:g} m), got {transition_length!r}"
            )
    if e >= l0:
        raise ValueError(
            f"end_to_end must be < free_length ({l0:g} m): a wire of length l0 cannot span more "
            f"(and spans exactly l0 only when straight), got {end_to_end!r}"
        )
    a_max = 1.0
    if wire_diameter is not None:
        d = float(positive(wire_diameter, "wire_diameter"))
        if D <= d:
            raise ValueError(f"coil_diameter ({D:g} m) must exceed wire_diameter ({d:g} m)")
        # Axial advance per turn of a helix, 2 pi R tan(alpha) = 2 pi R sqrt(1 - a^2) / a >= d_t.
        a_max = 1.0 / math.sqrt(1.0 + (d / (2.0 * math.pi * R)) ** 2)
    e_min = _end_to_end(a_max, l0, lt)
    if e <= e_min:
        why = "coils would overlap" if wire_diameter is not None else "the helices would be flat"
        raise ValueError(
            f"end_to_end must be > {e_min:g} m for l0 = {l0:g} m, D = {D:g} m "
            f"(shorter and {why}), got {end_to_end!r}"
        )
    a = float(brentq(lambda x: _end_to_end(x, l0, lt) - e, 0.0, a_max, xtol=1e-15, rtol=1e-15))
    omega = a / R
    sign = 1.0 if first_handedness == "right" else -1.0

    s = np.linspace(0.0, l0, n_points)
    h = 0.5 * (l0 - lt)  # length of each helix
    s1, s2 = h, h + lt
    first, trans, second = s < s1, (s >= s1) & (s <= s2), s > s2
    k = math.pi / lt
    u = np.clip(s - s1, 0.0, lt)  # position within the transition
    theta = k * u
    g = np.where(first, 1.0, np.where(second, -1.0, np.cos(theta)))
    dg = np.where(trans, -k * np.sin(theta), 0.0)
    ddg = np.where(trans, -(k**2) * np.cos(theta), 0.0)

    # psi(s) = omega * int g: first helix omega s; transition omega (h + sin(theta)/k);
    # second helix omega (h - (s - s2)).
    psi = omega * np.where(first, s, np.where(second, h - (s - s2), h + np.sin(theta) / k))
    # z(s) = int sqrt(1 - a^2 g^2); on the transition int_0^u sqrt(1 - a^2 cos^2(k v)) dv
    #      = (E(pi/2 | a^2) - E(pi/2 - k u | a^2)) / k.
    m = a * a
    sa = math.sqrt(1.0 - m)
    e_trans = float(ellipe(m)) / k  # half the transition's axial length
    z_trans = (float(ellipe(m)) - ellipeinc(0.5 * math.pi - theta, m)) / k
    z = np.where(
        first, sa * s, np.where(second, sa * h + 2.0 * e_trans + sa * (s - s2), sa * h + z_trans)
    )
    psi = sign * psi

    points = np.column_stack((R * np.cos(psi), R * np.sin(psi), z))
    # Derivatives in s (exact): psi' = w g, psi'' = w g', z' = sqrt(1 - a^2 g^2),
    # z'' = -a^2 g g' / z'.
    dpsi = sign * omega * g
    d2psi = sign * omega * dg
    d3psi = sign * omega * ddg
    zp = np.sqrt(np.maximum(1.0 - m * g * g, 0.0))
    zpp = -m * g * dg / zp
    zppp = -m * (dg * dg + g * ddg) / zp - (m * g * dg) ** 2 / zp**3
    c, sn = np.cos(psi), np.sin(psi)
    # In the cylindrical basis (e_r, e_psi, e_z), per point:
    # r'   = (0, R psi', z')
    # r''  = (-R psi'^2, R psi'', z'')
    # r''' = (-3 R psi' psi'', R (psi''' - psi'^3), z''')
    d1 = np.column_stack((np.zeros_like(s), R * dpsi, zp))
    d2 = np.column_stack((-R * dpsi**2, R * d2psi, zpp))
    d3 = np.column_stack((-3.0 * R * dpsi * d2psi, R * (d3psi - dpsi**3), zppp))
    cyl = np.stack(
        (
            np.column_stack((c, sn, np.zeros_like(s))),
            np.column_stack((-sn, c, np.zeros_like(s))),
            np.tile([0.0, 0.0, 1.0], (s.size, 1)),
        ),
        axis=2,
    )  # (n, 3, 3): columns e_r, e_psi, e_z in Cartesian coordinates

    def to_xyz(v: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.einsum("nij,nj->ni", cyl, v)

    T = to_xyz(d1)
    T /= np.linalg.norm(T, axis=1, keepdims=True)
    r2 = to_xyz(d2)
    # Remove any tangential component (zero analytically since |r'| = 1; guards rounding).
    r2 -= np.sum(r2 * T, axis=1, keepdims=True) * T
    kappa = np.linalg.norm(r2, axis=1)
    N = np.empty_like(r2)
    ok = kappa > 1e-12 * max(1.0 / R, 1.0)
    N[ok] = r2[ok] / kappa[ok, None]
    if not np.all(ok):  # zero curvature (a straight stretch): any normal perpendicular to T
        ref = np.where(np.abs(T[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        alt = ref - np.sum(ref * T, axis=1, keepdims=True) * T
        alt /= np.linalg.norm(alt, axis=1, keepdims=True)
        N[~ok] = alt[~ok]
    B = np.cross(T, N)
    tau = np.zeros_like(s)
    r3 = to_xyz(d3)
    cr = np.cross(to_xyz(d1), to_xyz(d2))
    cr2 = np.sum(cr * cr, axis=1)
    good = cr2 > 1e-24
    tau[good] = np.sum(cr[good] * r3[good], axis=1) / cr2[good]
    frames = np.stack((N, B, T), axis=2)

    turns = omega * (h + lt / math.pi) / (2.0 * math.pi)
    return Perversion(
        s=s,
        points=points,
        frames=frames,
        azimuth=psi,
        curvature=kappa,
        torsion=tau,
        free_length=l0,
        coil_diameter=D,
        end_to_end=float(z[-1] - z[0]),
        transition_length=lt,
        pitch_angle=math.acos(a),
        pitch=math.pi * D * sa / a if a > 0 else math.inf,
        turns_per_helix=turns,
        net_twist=float(psi[-1] - psi[0]),
        first_handedness=first_handedness,
    )
