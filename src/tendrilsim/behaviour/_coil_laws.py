"""Coiling laws: the arc each coiling section takes on a cylindrical support.

A coiling law chooses, section by section, the constant-curvature arc (curvature ``k``,
bending plane ``phi``) that makes the tendril follow a chosen curve on the *offset surface*, the
cylinder of radius ``a = R + r`` (support radius plus tendril radius) on which the tendril's centre
line lies when it touches the support. The reflex still propagates section by section in time
(paper Fig. 7); the law only says how far and in which plane each section bends.

The curve, in the developed (unrolled) cylinder
    A curve on the cylinder is described by its heading ``alpha(s)``, the angle between its
    tangent and the cylinder's axis: ``dpsi/ds = h sin(alpha) / a`` (``psi`` the angle about the
    axis, ``h = +-1`` the handedness), ``dz/ds = v cos(alpha)`` (``v = +-1`` the axial direction).
    Its normal curvature is ``kappa_n = sin^2(alpha) / a`` and its geodesic curvature
    ``kappa_g = dalpha/ds`` (the cylinder is developable), so a section of length ``l`` bends by
    ``l sqrt(kappa_n^2 + kappa_g^2)``.

``geodesic``
    The tendril only bends toward the stimulus (no geodesic curvature): ``alpha`` stays the
    arrival heading ``alpha_0`` (the tendril's tangent at the first coiling section, projected on
    the surface), a helix of curvature ``sin^2(alpha_0) / a``, torsion
    ``sin(alpha_0) cos(alpha_0) / a`` and ``s sin(alpha_0) / (2 pi a)`` turns per arc length
    ``s``. This is the limit, for n -> infinity, of bending each section in the plane of its
    tangent and the contact normal. Where that helix would be steeper than the tight coil (its
    adjacent turns closer than the tendril's diameter, so it would pass through itself), the
    heading relaxes to the tight coil's, as below: the coil stacks turn on turn.
``tight``
    The sections also turn their bending plane so that the coil closes on itself: the heading
    goes from ``alpha_0`` to ``alpha_t``, the heading at which adjacent turns touch (their centre
    lines ``2 r`` apart in 3D, or ``pitch`` apart when the scenario gives one), at the largest
    rate that keeps the bending per section uniform, ``kappa = 1/a``:
    ``dalpha/ds = sqrt(1 - sin^4(alpha)) / a``. It then holds ``alpha_t``. Every section bends by
    ``l / a``, so the ``too_thin`` rule ``R >= l / limit`` is the real threshold.

``elastic``
    The heading the tendril's own active curvature ``kappa0`` chooses (issue 20; Goriely and
    Neukirch's mechanics of twining): the minimum of the rod's elastic energy per length among
    the helices of the offset cylinder, see :func:`elastic_heading`. With the curvature sensed
    (it follows the stimulus: no twist is needed), bending energy alone,
    ``(sin^2(alpha) / a - kappa0)^2``, is least at ``sin^2(alpha_e) = a kappa0`` for
    ``a kappa0 <= 1``, and above that at the tight coil. With the curvature fixed in the material
    the helix's torsion costs twist, ``c (sin(alpha) cos(alpha) / a)^2`` with ``c = GJ / EI``:
    ``sin^2(alpha_e) = (a kappa0 - c / 2) / (1 - c)``, clipped to ``[0, 1]``. The heading turns
    from ``alpha_0`` toward ``alpha_e`` (either way) keeping the total curvature at
    ``K = min(max(kappa0, sin^2(alpha_e) / a), 1 / a)`` (:func:`elastic_turn_curvature`:
    ``|dalpha/ds| = sqrt(K^2 - (sin^2(alpha) / a)^2)``), and closes to the tight coil where
    ``alpha_e`` is steeper than it. The tendril presses on the support only if
    ``kappa0 > sin^2(alpha_0) / a``, and in the material frame only if ``kappa0 > 1 / a`` (a
    trained coil wider than the support lifts off into its own shape; :func:`elastic_grips`);
    otherwise the simulator reports ``no_grip`` and does not coil. ``elastic`` is ``geodesic``
    when ``alpha_e = alpha_0`` and ``tight`` when ``alpha_e`` is at or past the tight heading
    (sensed: ``a kappa0 >= 1``).

In the planar mode (``mode = "2d"``, support axis normal to the plane of motion) both laws wind
the tendril around the support in its plane, and each turn lies on the previous one: an
Archimedean spiral whose radius grows by ``2 r`` (or ``pitch``) per turn.

Discretisation
    Each section rotates the chain's tangent onto the curve's tangent at the section's end (the
    bending plane is the plane of the two tangents, which is the curve's osculating plane at the
    section's middle to second order), so the coil converges at second order in the section
    length, and the bending per section is uniform along the wrap. The node where coiling starts is
    slightly off the surface (the touched chord meets the support at one point); a critically
    damped correction of the section's end tangent along the surface normal brings the chain onto
    the surface within a few sections, without overshoot toward the support, and without the
    period-2 zig-zag that aiming each chord at the surface would give. A correction that would take
    a section past the limit angle is clipped; only a curve whose own bending exceeds the limit
    stops the coiling (``LIMIT_REACHED``).
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.behaviour._dispatch import segment_contact_all
from tendrilsim.behaviour.coiling import (
    LAW_ELASTIC,
    LAW_GEODESIC,
    LAW_TIGHT,
    _record,
    body_stop,
    first_touch_of_bend,
    locate_touch,
    set_bend,
)
from tendrilsim.kinematics._kernels import section_into

__all__ = [
    "ELASTIC",
    "GEODESIC",
    "LIMIT_REACHED",
    "OFF_END",
    "TIGHT",
    "TIP",
    "bend_planned",
    "elastic_grips",
    "elastic_heading",
    "elastic_turn_curvature",
    "plan_coil",
    "tight_heading",
]

_jit = njit(cache=True, error_model="numpy")

#: what :func:`plan_coil` returns: the coil reached the tip, a section would pass the limit
#: angle, the coil reached the end of a finite support
TIP, LIMIT_REACHED, OFF_END = 0, 1, 2
#: the law codes (of :data:`tendrilsim.behaviour.coiling.COILING_LAWS`)
GEODESIC, TIGHT, ELASTIC = LAW_GEODESIC, LAW_TIGHT, LAW_ELASTIC

# critically damped radial correction, double eigenvalue LAMBDA per section (see module doc)
_LAMBDA = 0.25
_GAIN_OFFSET = (1.0 - _LAMBDA) ** 2
_GAIN_SLOPE = (1.0 - _LAMBDA) ** 2 / 2.0 - _LAMBDA**2
_SUBSTEPS = 8  # RK4 steps of the heading per section


@_jit
def _turn_gap(a: float, pitch: float) -> float:  # pragma: no cover - compiled
    """Smallest distance between a point of a helix (radius a, axial pitch) and the next turn."""
    # f(u) = |H(0) - H(2 pi + u)|^2 = 2 a^2 (1 - cos u) + (pitch (2 pi + u) / (2 pi))^2,
    # minimised over u in (-pi, 0] by a few Newton steps from u = 0 (f is convex there)
    q = pitch / (2.0 * math.pi)
    u = 0.0
    for _ in range(60):
        g = 2.0 * a * a * math.sin(u) + 2.0 * q * q * (2.0 * math.pi + u)
        hss = 2.0 * a * a * math.cos(u) + 2.0 * q * q
        step = g / hss
        u -= step
        if u < -math.pi:
            u = -math.pi
        if abs(step) < 1e-15:
            break
    f = 2.0 * a * a * (1.0 - math.cos(u)) + (q * (2.0 * math.pi + u)) ** 2
    return math.sqrt(max(f, 0.0))


@_jit
def tight_heading(a: float, gap: float) -> float:  # pragma: no cover - compiled
    """Heading (rad from the axis) of the helix of radius ``a`` whose adjacent turns are ``gap``
    apart (closest distance of centre lines, in 3D); pi/2 for ``gap = 0``."""
    if gap <= 0.0:
        return 0.5 * math.pi
    # the gap grows with the pitch; bisection on the pitch in (0, gap / sin(alpha) <= big]
    lo = 0.0
    hi = 2.0 * gap
    while _turn_gap(a, hi) < gap:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _turn_gap(a, mid) < gap:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return math.atan2(2.0 * math.pi * a, hi)


def elastic_heading(
    a: float, kappa0: float, frame: str = "sensed", twist_ratio: float = 0.75
) -> float:
    """The heading of least elastic energy among the helices of the offset cylinder (rad from the
    axis; ``pi/2`` means the tight coil, closed to the pitch).

    Parameters
    ----------
    a : float
        Radius of the offset cylinder, m (support radius + tendril radius).
    kappa0 : float
        The rest curvature, 1/m.
    frame : {"sensed", "material"}
        ``"sensed"``: the curvature follows the stimulus (toward the support), so only bending
        costs energy, ``e(x) = (x / a - kappa0)^2`` with ``x = sin^2(alpha)``: least at
        ``x = a kappa0`` (``a kappa0 <= 1``). ``"material"``: the curvature is fixed in the
        material, so the helix's torsion ``sin(alpha) cos(alpha) / a`` is twist and costs
        ``c (x (1 - x)) / a^2`` more: ``e(x) = (x / a - kappa0)^2 + c x (1 - x) / a^2``, least
        at ``x = (a kappa0 - c / 2) / (1 - c)`` for ``c < 1``, clipped to ``[0, 1]`` (for
        ``c >= 1`` the quadratic is not convex and the least end of ``[0, 1]`` wins).
    twist_ratio : float
        ``c = GJ / EI`` (``"material"`` only): ``1 / (1 + nu)`` for a round isotropic rod.

    Returns
    -------
    float
        ``alpha_e = asin(sqrt(x))``, rad.

    Examples
    --------
    >>> import math
    >>> round(math.degrees(elastic_heading(1e-3, 600.0)), 3)  # sin^2 = 0.6
    50.768
    >>> round(math.degrees(elastic_heading(1e-3, 600.0, "material", 0.75)), 3)  # (0.6-0.375)/0.25
    71.565
    """
    x0 = a * kappa0
    if frame == "sensed":
        x = min(max(x0, 0.0), 1.0)
    elif frame == "material":
        c = twist_ratio

        def energy(x: float) -> float:
            return (x - x0) ** 2 + c * x * (1.0 - x)

        if c < 1.0:
            x = min(max((x0 - 0.5 * c) / (1.0 - c), 0.0), 1.0)
        else:
            x = 0.0 if energy(0.0) <= energy(1.0) else 1.0
    else:
        raise ValueError(f"unknown curvature frame {frame!r}; allowed: 'sensed', 'material'")
    return math.asin(math.sqrt(x))


def elastic_grips(a: float, kappa0: float, alpha0: float, frame: str = "sensed") -> bool:
    """Whether an ``elastic`` tendril arriving at heading ``alpha0`` presses on the support.

    A rod arriving at ``alpha0`` presses only where its rest curvature exceeds the arrival
    helix's, ``kappa0 > sin^2(alpha0) / a``; below that its own curve encloses the support
    without touching it. With the curvature fixed in the material there is a second way out: the
    trained coil itself (flat turns of radius ``1 / kappa0``, zero elastic energy) encloses the
    support whenever ``1 / kappa0 >= a``, and every helix on the support costs twist, so the rod
    lifts off into it (the Cosserat-rod reference does, docs/paper-comparison.md). A trained coil
    grips only if it is narrower than the support: ``kappa0 > 1 / a``.

    Parameters
    ----------
    a : float
        Radius of the offset cylinder, m.
    kappa0 : float
        Rest curvature, 1/m.
    alpha0 : float
        Arrival heading, rad from the support's axis.
    frame : {"sensed", "material"}
        The curvature frame.

    Returns
    -------
    bool

    Examples
    --------
    >>> import math
    >>> elastic_grips(1e-3, 600.0, math.radians(35)), elastic_grips(1e-3, 300.0, math.radians(35))
    (True, False)
    >>> elastic_grips(1e-3, 600.0, math.radians(35), "material")  # its trained coil fits around
    False
    """
    if frame == "material" and a * kappa0 <= 1.0:
        return False
    return kappa0 > math.sin(alpha0) ** 2 / a


def elastic_turn_curvature(a: float, kappa0: float, heading: float) -> float:
    """The total curvature (1/m) at which the ``elastic`` law turns its heading: the larger of
    the rest curvature and the target helix's curvature, at most the tight law's ``1/a``.

    While its heading turns, the tendril keeps its curvature at its rest curvature ``kappa0`` (it
    lets the curvature turn off the surface normal, the geodesic curvature
    ``sqrt(kappa0^2 - kappa_n^2)``, rather than bend more than it is trained to); where the
    target helix is more curved than ``kappa0`` (material frame) at that helix's curvature; and
    never faster than the tight law, so a section bends by at most ``l / a`` (the ``too_thin``
    rule). At a heading above the tight coil's (sensed ``a kappa0 >= 1``) it is ``1/a``: the
    ``tight`` law.
    """
    return min(max(kappa0, math.sin(heading) ** 2 / a), 1.0 / a)


@_jit
def _dalpha(
    alpha: float, target: float, a: float, kt: float
) -> float:  # pragma: no cover - compiled
    """Rate of change of the heading toward ``target`` at total curvature ``kt`` (1/m; the
    tight law's ``1/a``): ``sqrt(kt^2 - (sin^2(alpha) / a)^2)``."""
    s2 = math.sin(alpha) ** 2 / a
    g = math.sqrt(max(kt * kt - s2 * s2, 0.0))
    return g if target > alpha else -g


@_jit
def _advance(
    alpha: float,
    target: float,
    a: float,
    ls: float,
    h: float,
    spiral: float,
    rho: float,
    kt: float,
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """Heading, turn angle, axial advance and largest law curvature over one section of length
    ``ls``.

    The heading moves toward ``target`` (and stops there); ``rho`` is the radius of the curve
    (``a``, or the spiral's radius in the planar mode, which grows by ``spiral`` per turn).
    """
    if alpha == target and spiral == 0.0:  # a helix: closed form
        sa = math.sin(alpha)
        return alpha, h * sa * ls / rho, math.cos(alpha) * ls, sa * sa / rho
    dpsi = 0.0
    dz = 0.0
    al = alpha
    k_max = 0.0
    ds = ls / _SUBSTEPS
    for _ in range(_SUBSTEPS):
        kg = 0.0
        if al != target:
            k1 = _dalpha(al, target, a, kt)
            k2 = _dalpha(al + 0.5 * ds * k1, target, a, kt)
            k3 = _dalpha(al + 0.5 * ds * k2, target, a, kt)
            k4 = _dalpha(al + ds * k3, target, a, kt)
            new = al + ds * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
            if (target - al) * (target - new) <= 0.0 or abs(target - new) < 1e-12:
                new = target  # reached (or passed, or within rounding of) the target
            kg = abs(new - al) / ds
            mid = 0.5 * (al + new)
            al = new
        else:
            mid = al
        r = rho + spiral * abs(dpsi) / (2.0 * math.pi)
        s_mid = math.sin(mid)
        kn = s_mid * s_mid / r
        k_max = max(k_max, math.sqrt(kn * kn + kg * kg))
        dpsi += h * s_mid * ds / r
        dz += math.cos(mid) * ds
    return al, dpsi, dz, k_max


@_jit
def _end_offset(
    F: np.ndarray, T_curve: np.ndarray, n_end: np.ndarray, x: float, ls: float,
    center: np.ndarray, axis: np.ndarray, rho_end: float, planar: bool, A: np.ndarray,
) -> tuple[float, float, float]:  # pragma: no cover - compiled  # fmt: skip
    """The arc from frame ``F`` whose end tangent is ``T_curve + x n_end`` (normalised): its end
    node's distance from the axis minus ``rho_end``, its bending angle and its ``phi``."""
    T0 = T_curve[0] + x * n_end[0]
    T1 = T_curve[1] + x * n_end[1]
    T2 = T_curve[2] + x * n_end[2]
    if planar:  # stay in the plane normal to the axis
        ta = T0 * axis[0] + T1 * axis[1] + T2 * axis[2]
        T0 -= ta * axis[0]
        T1 -= ta * axis[1]
        T2 -= ta * axis[2]
    tn = math.sqrt(T0 * T0 + T1 * T1 + T2 * T2)
    T0 /= tn
    T1 /= tn
    T2 /= tn
    # the start tangent is F's z axis; the bending direction in F's x-y plane
    ct = F[0, 2] * T0 + F[1, 2] * T1 + F[2, 2] * T2
    dx = F[0, 0] * T0 + F[1, 0] * T1 + F[2, 0] * T2
    dy = F[0, 1] * T0 + F[1, 1] * T1 + F[2, 1] * T2
    sd = math.sqrt(dx * dx + dy * dy)
    theta = math.atan2(sd, ct)
    ph = 0.0 if sd < 1e-300 else math.atan2(dy, dx)
    if planar:
        ph = 0.0 if abs(ph) < 0.5 * math.pi else math.pi
    section_into(theta / ls, ls, ph, A)
    q0 = F[0, 3] - center[0] + F[0, 0] * A[0, 3] + F[0, 1] * A[1, 3] + F[0, 2] * A[2, 3]
    q1 = F[1, 3] - center[1] + F[1, 0] * A[0, 3] + F[1, 1] * A[1, 3] + F[1, 2] * A[2, 3]
    q2 = F[2, 3] - center[2] + F[2, 0] * A[0, 3] + F[2, 1] * A[1, 3] + F[2, 2] * A[2, 3]
    qa = q0 * axis[0] + q1 * axis[1] + q2 * axis[2]
    w0 = q0 - qa * axis[0]
    w1 = q1 - qa * axis[1]
    w2 = q2 - qa * axis[2]
    return math.sqrt(w0 * w0 + w1 * w1 + w2 * w2) - rho_end, theta, ph


@_jit
def plan_coil(
    law: int,
    F: np.ndarray,
    contact: np.ndarray,
    center: np.ndarray,
    axis: np.ndarray,
    a: float,
    gap: float,
    half_length: float,
    ls: float,
    m: int,
    limit: float,
    planar: bool,
    k_out: np.ndarray,
    phi_out: np.ndarray,
    law_bend: np.ndarray,
    heading: float = 0.0,
    turn_curvature: float = 0.0,
) -> tuple[int, int, float, float]:  # pragma: no cover - compiled
    """The arcs of up to ``m`` coiling sections on a cylinder, by a coiling law.

    Parameters
    ----------
    law : int
        :data:`GEODESIC`, :data:`TIGHT` or :data:`ELASTIC`.
    F : ndarray, shape (4, 4)
        World frame at the base of the first coiling section (its z axis is the tangent);
        overwritten with the frame at the end of the last section planned.
    contact : ndarray, shape (3,)
        The first contact point (on the tendril's centre line), m: the arrival heading is the
        tangent's heading there, where the straight tendril is tangent to the offset surface.
    center, axis : ndarray, shape (3,)
        A point of the support's axis and the unit axis.
    a : float
        Radius of the offset surface, m (support radius + tendril radius).
    gap : float
        Distance kept between the centre lines of adjacent turns, m (``2 r``, or the scenario's
        ``pitch``).
    half_length : float
        Half the support's length from ``center`` along the axis, m (``inf``: unbounded).
    ls : float
        Section length, m.
    m : int
        Sections left to the tip.
    limit : float
        Largest bending angle of one section, rad.
    planar : bool
        The planar mode: the tendril moves in the plane normal to ``axis``.
    k_out, phi_out, law_bend : ndarray, shape (>= m,)
        Written: each section's curvature (1/m) and bending-plane angle (rad), and the bending
        of the law's own curve over the section (rad, without the correction toward the surface).
    heading : float
        :data:`ELASTIC` only: the heading the law turns toward (:func:`elastic_heading`), rad;
        a heading steeper than the tight coil's closes to it.
    turn_curvature : float
        :data:`ELASTIC` only: the total curvature (1/m) at which the heading turns
        (:func:`elastic_turn_curvature`); the other laws turn at ``1/a``.

    Returns
    -------
    status : int
        :data:`TIP`, :data:`LIMIT_REACHED` or :data:`OFF_END`.
    planned : int
        Sections written (for ``LIMIT_REACHED`` the last one is bent to the limit).
    alpha0, alpha_end : float
        The arrival heading and the heading at the last section, rad from the axis.
    """
    A = np.empty((4, 4))
    F1 = np.empty((4, 4))
    # handedness, axial direction and heading of the arrival tangent at the contact point
    p = contact - center
    w = p - np.dot(p, axis) * axis
    rho = math.sqrt(np.dot(w, w))
    n_hat = w / rho
    e_psi = np.cross(axis, n_hat)
    t = F[:3, 2].copy()
    tz = np.dot(t, axis)
    tpsi = np.dot(t, e_psi)
    h = 1.0 if tpsi >= 0.0 else -1.0
    v = 1.0 if tz >= 0.0 else -1.0
    kt = 1.0 / a
    if planar:
        alpha = 0.5 * math.pi
        target = alpha
        # radial growth per turn: the gap, plus the sagitta by which the outer turn's chords
        # dip toward the inner turn (l^2 / (8 a))
        spiral = gap + ls * ls / (8.0 * a) if gap > 0.0 else 0.0
    else:
        alpha = math.atan2(abs(tpsi), abs(tz))
        a_t = tight_heading(a, gap)
        kt = 1.0 / a
        if law == ELASTIC and turn_curvature > 0.0:
            kt = min(turn_curvature, kt)
        if law == TIGHT:
            target = a_t
        elif law == ELASTIC:
            target = min(heading, a_t)
        else:
            target = a_t if alpha > a_t else alpha
        spiral = 0.0
    alpha0 = alpha
    # the curve starts at the contact point: its heading has moved on over the straight piece
    # from there to the first coiling section (which turns the tendril onto the curve)
    e = math.sqrt(np.dot(F[:3, 3] - contact, F[:3, 3] - contact))
    if e > 0.0 and not planar:
        alpha, _, _, _ = _advance(alpha, target, a, e, h, 0.0, a, kt)
    psi_total = 0.0  # turns so far (planar spiral radius)
    T = np.empty(3)
    n_end = np.empty(3)
    ax0, ax1, ax2 = axis[0], axis[1], axis[2]
    for j in range(m):
        p0 = F[0, 3] - center[0]
        p1 = F[1, 3] - center[1]
        p2 = F[2, 3] - center[2]
        zc = p0 * ax0 + p1 * ax1 + p2 * ax2
        w0 = p0 - zc * ax0
        w1 = p1 - zc * ax1
        w2 = p2 - zc * ax2
        rho = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        n0, n1, n2 = w0 / rho, w1 / rho, w2 / rho
        e0 = ax1 * n2 - ax2 * n1  # e_psi = axis x n_hat
        e1 = ax2 * n0 - ax0 * n2
        e2 = ax0 * n1 - ax1 * n0
        rho_c = a + spiral * abs(psi_total) / (2.0 * math.pi)  # the curve's radius here
        new_alpha, dpsi, dz, k_law = _advance(alpha, target, a, ls, h, spiral, rho_c, kt)
        # the nodes (and so the sections' arcs) lie on the offset surface; chords sag inside it
        rho_t = rho_c
        if not planar and abs(zc + v * dz) > half_length:
            return OFF_END, j, alpha0, alpha
        # the curve's tangent at the section's end, at the predicted end point
        c, s = math.cos(dpsi), math.sin(dpsi)
        n_end[0] = c * n0 + s * e0
        n_end[1] = c * n1 + s * e1
        n_end[2] = c * n2 + s * e2
        slope = spiral * abs(dpsi) / (2.0 * math.pi * ls)  # d rho / ds of the spiral
        ca = v * math.cos(new_alpha)
        sa = h * math.sin(new_alpha)
        T[0] = ca * ax0 + sa * (c * e0 - s * n0) + slope * n_end[0]
        T[1] = ca * ax1 + sa * (c * e1 - s * n1) + slope * n_end[1]
        T[2] = ca * ax2 + sa * (c * e2 - s * n2) + slope * n_end[2]
        # critically damped correction along the surface normal: the end node's offset from
        # the curve's radius is set to the designed response, found by secant steps on the end
        # tangent's normal component (the exact arc, so no steady offset remains)
        delta = rho - rho_t
        t_r = F[0, 2] * n0 + F[1, 2] * n1 + F[2, 2] * n2 - slope
        want = (1.0 - 0.5 * _GAIN_OFFSET) * delta + 0.5 * (1.0 - _GAIN_SLOPE) * ls * t_r
        rho_end = rho_t + spiral * abs(dpsi) / (2.0 * math.pi)
        x0 = -_GAIN_OFFSET * delta / ls - _GAIN_SLOPE * t_r
        f0, theta, ph = _end_offset(F, T, n_end, x0, ls, center, axis, rho_end, planar, A)
        f0 -= want
        x1 = x0
        if abs(f0) > 1e-12 * ls:
            x1 = x0 - f0 / (0.5 * ls)
            for _ in range(4):
                f1, theta, ph = _end_offset(F, T, n_end, x1, ls, center, axis, rho_end, planar, A)
                f1 -= want
                if f1 == f0 or abs(f1) <= 1e-12 * ls:
                    break
                x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
            else:
                _, theta, ph = _end_offset(F, T, n_end, x1, ls, center, axis, rho_end, planar, A)
        law_bend[j] = k_law * ls
        status = TIP
        if k_law * ls > limit:
            theta = limit
            status = LIMIT_REACHED
        elif theta > limit:
            theta = limit
        k_out[j] = theta / ls
        phi_out[j] = ph
        section_into(k_out[j], ls, ph, A)
        for r in range(3):
            f0r, f1r, f2r = F[r, 0], F[r, 1], F[r, 2]
            for q in range(4):
                F1[r, q] = f0r * A[0, q] + f1r * A[1, q] + f2r * A[2, q]
            F1[r, 3] += F[r, 3]
        for r in range(3):
            for q in range(4):
                F[r, q] = F1[r, q]
        if status == LIMIT_REACHED:
            return LIMIT_REACHED, j + 1, alpha0, alpha
        alpha = new_alpha
        psi_total += dpsi
    return TIP, m, alpha0, alpha


# --------------------------------------------------------------------------------------------------
# the reflex by a law: plan the arcs, then bend section after section in time


@_jit
def bend_planned(
    j0: int,
    j1: int,
    kp: np.ndarray,
    pp: np.ndarray,
    F: np.ndarray,
    support: np.ndarray,
    support_index: int,
    others: np.ndarray,
    other_index: np.ndarray,
    b0: int,
    n: int,
    ls: float,
    stepping: bool,
    dtheta: float,
    tol: float,
    target: float,
    rate: float,
    t0: float,
    k: np.ndarray,
    phi: np.ndarray,
    bend_start: np.ndarray,
    bend_end: np.ndarray,
    touches: np.ndarray,
    m0: int,
    body_P: np.ndarray,
    body_S: np.ndarray,
    body_cnt: np.ndarray,
    body_dev: np.ndarray,
    body: np.ndarray,
    hit_out: np.ndarray,
) -> tuple[int, int, float]:  # pragma: no cover - compiled
    """Bend the planned sections ``b0 + j0 .. b0 + j1 - 1`` one after the other, in time.

    Section ``b0 + j`` bends from straight to its planned arc (``kp[j]``, ``pp[j]``) at ``rate``
    once the one before has finished (the reflex, paper Fig. 7), carrying the straight rest.
    While it bends, its chord and the rest are checked against the ``others`` shapes (rows of the
    shape table, ``other_index`` their indices), exactly (first root) or by steps of ``dtheta``:
    a touch stops the coiling there. ``F``, the frame at the base of section ``b0 + j0``, is
    advanced section by section. Each coiled section writes a row of ``touches`` from row ``m0``
    (columns ``time, section, shape, point (3), normal (3), arclength``: the chord's point
    nearest the support once it has bent); the obstructing touch writes the last row. The
    tendril's body (``body_*``, ``body``, ``hit_out``:
    :func:`tendrilsim.behaviour.coiling.body_stop`): where the bending section or the rest it
    turns would pass through the still part (the stem and the sections coiled so far), the
    section stops short of it.

    Returns ``(status, rows written in all, time)``: status 0 (bent as planned), 1 (obstructed
    by another shape) or 2 (stopped by its own body, ``hit_out`` says where).
    """
    A = np.empty((4, 4))
    F1 = np.empty((4, 4))
    p0 = np.empty(3)
    p1 = np.empty(3)
    row = np.empty((1, support.shape[0]))
    row[0] = support
    t = t0
    m = m0
    for j in range(j0, j1):
        b = b0 + j
        theta = kp[j] * ls
        ph = pp[j]
        hit = math.nan
        which = 0
        s_a = 0.0
        s_b = 0.0
        rest = (n - b - 1) * ls
        if others.shape[0] > 0 and theta > 0.0:
            hit, which, s_a, s_b = first_touch_of_bend(
                theta, F, ph, ls, rest, others, target, tol, stepping, dtheta, True, True, p0
            )
        if not math.isnan(hit):
            theta = hit
        x = body_stop(F, b, n, ls, ph, theta, body_P, body_S, body_cnt, body_dev, body, hit_out)
        if not math.isnan(x):
            t = set_bend(F, b, x, ph, ls, rate, t, k, phi, bend_start, bend_end, A, F1)
            for r in range(3):
                for c in range(4):
                    F[r, c] = F1[r, c]
            return 2, m, t
        t = set_bend(F, b, theta, ph, ls, rate, t, k, phi, bend_start, bend_end, A, F1)
        if not math.isnan(hit):
            # the obstructing touch, on the chord or on the rest
            tt, sh, ax, ay, az, section, s = locate_touch(
                which, F, F1, s_a, s_b, b, n, ls, others, p0, p1
            )
            _record(touches, m, t, section, other_index[sh], p0, p1, tt, ax, ay, az, s)
            m += 1
            for r in range(3):
                for c in range(4):
                    F[r, c] = F1[r, c]
            return 1, m, t
        # the section now lies on the support: its contact
        for r in range(3):
            p0[r] = F[r, 3]
            p1[r] = F1[r, 3]
        _cl, tt, sh, ax, ay, az = segment_contact_all(row, p0, p1)
        _record(touches, m, t, b, support_index, p0, p1, tt, ax, ay, az, (b + tt) * ls)
        m += 1
        for r in range(3):
            for c in range(4):
                F[r, c] = F1[r, c]
    return 0, m, t
