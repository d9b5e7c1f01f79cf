"""Compiled (numba) kernels of the geometry: signed distances of points and segments to solids.

These are the hot paths of contact detection. Every kernel takes plain float64 scalars or arrays,
allocates nothing, returns floats or tuples of floats (or writes into ``out`` arrays), and is
callable from other ``@njit`` functions, so that a fused kinematics + contact kernel can call the
scalar ones directly.

Conventions
-----------
- All lengths in metres. A segment is ``p(t) = p0 + t (p1 - p0)``, ``t`` in ``[0, 1]``.
- Axis and normal vectors passed to a kernel must already be unit vectors (the classes of
  :mod:`tendrilsim.geometry` normalise them).
- ``half_length = inf`` makes a cylinder infinite.
- The *clearance* of a segment is ``min_t f(p(t))`` with ``f`` the signed distance function (SDF)
  of the solid: positive outside, ``-depth`` inside.

Method
------
The SDF of a convex solid is a convex function of space, hence of ``t`` along a segment, so the
clearance is a one-dimensional convex minimisation, solved in closed form wherever one exists:

- **Sphere** (centre ``c``, radius ``R``): ``|p(t*) - c| - R`` with ``t*`` the clamped parameter of
  the point of the segment nearest to ``c``.
- **Plane**: the SDF is affine in ``t``; the minimum is at an end point.
- **Infinite cylinder**: ``rho(t) - R`` with ``rho(t) = |w0 + t e|`` the distance to the axis
  (``w0``, ``e`` the components of ``p0 - c`` and ``p1 - p0`` normal to the axis); minimised at the
  clamped ``t = -w0.e / e.e`` (any ``t`` when ``e = 0``: a segment parallel to the axis or of zero
  length; the kernels then return the midpoint, ``t = 0.5``).
- **Finite capped cylinder** (half length ``h``): with ``dr = rho - R`` and ``da = |a| - h``
  (``a`` the axial coordinate), ``f = hypot(dr, da)`` in the rim region (``dr > 0`` and
  ``da > 0``) and ``f = max(dr, da)`` elsewhere, so ``f >= F = max(dr, da) >= dr, da``
  everywhere, with ``f = F`` outside the rim region. Two quick exits first: if ``f = dr`` at the
  minimiser of ``dr`` (closest approach to the axis), that is the minimum of ``f``; likewise if
  ``f = da`` at the minimiser of ``da`` (crossing of the mid plane ``a = 0``). Otherwise ``F``, the
  maximum of two convex functions of ``t``, has its minimum over ``[0, 1]`` at one of these two
  points, at an end point, or where ``dr = da`` (roots of the two quadratics
  ``rho^2 = (+-a - h + R)^2``). All candidates are evaluated and the best, ``t_F``, is kept. If
  ``p(t_F)`` is not in the rim region then ``f(p(t_F)) = F(t_F) <= F(t) <= f(p(t))`` for every
  ``t``: ``t_F`` is the exact minimiser. This covers every segment that penetrates the solid and
  every one whose nearest point of the solid is on the side or on a cap.
- **Rim case** (``p(t_F)`` in the rim region): then ``f >= F(t_F) > 0`` on the whole segment, which
  lies outside the solid, where the SDF of a convex body is continuously differentiable. The
  minimiser of the convex C1 function ``g(t) = f(p(t))`` is the root of its non-decreasing
  derivative ``g'``, found by Newton's method on ``g'`` (analytic ``g'`` and ``g''``) from
  ``t_F``, safeguarded by the bracket that the signs of ``g'`` maintain (bisection when a step
  leaves it). It stops when the Newton decrement ``g'^2 / g''``, twice the error of the value, is
  below ``2^-52 (|p1 - p0| + |g|)``, or when the bracket is four ulps wide: the clearance is exact
  to rounding (about ``1e-19`` m for millimetre geometry). This is the only iterative branch; it
  typically takes 3 to 6 iterations.

Ties (a minimum attained on an interval of ``t``) return one point of the interval.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit

__all__ = [
    "cylinder_clearance_batch",
    "cylinder_contact_batch",
    "cylinder_sdf_batch",
    "plane_clearance_batch",
    "plane_contact_batch",
    "plane_sdf_batch",
    "point_cylinder_nearest",
    "point_cylinder_sdf",
    "point_plane_nearest",
    "point_plane_sdf",
    "point_sphere_nearest",
    "point_sphere_sdf",
    "segment_cylinder_clearance",
    "segment_cylinder_contact",
    "segment_cylinder_min",
    "segment_plane_clearance",
    "segment_plane_contact",
    "segment_plane_min",
    "segment_sphere_clearance",
    "segment_sphere_contact",
    "segment_sphere_min",
    "sphere_clearance_batch",
    "sphere_contact_batch",
    "sphere_sdf_batch",
]

_ULP1 = 2.220446049250313e-16  # 2**-52, the spacing of floats just above 1
_MAX_ROOT_ITER = 200

# error_model="numpy": no Python ZeroDivisionError checks in the compiled code (every division is
# guarded explicitly), which keeps the kernels branch-light.
_jit = njit(cache=True, fastmath=False, error_model="numpy")


# --------------------------------------------------------------------------------------------------
# small helpers


@_jit
def _clamp01(t: float) -> float:  # pragma: no cover - compiled
    if t < 0.0:
        return 0.0
    if t > 1.0:
        return 1.0
    return t


@_jit
def _perpendicular(
    ux: float, uy: float, uz: float
) -> tuple[float, float, float]:  # pragma: no cover
    """A unit vector perpendicular to the non-zero vector ``u`` (deterministic choice)."""
    ax = abs(ux)
    ay = abs(uy)
    az = abs(uz)
    if ax <= ay and ax <= az:  # u x e_x
        vx, vy, vz = 0.0, uz, -uy
    elif ay <= az:  # u x e_y
        vx, vy, vz = -uz, 0.0, ux
    else:  # u x e_z
        vx, vy, vz = uy, -ux, 0.0
    n = math.sqrt(vx * vx + vy * vy + vz * vz)
    return vx / n, vy / n, vz / n


@_jit
def _quadratic_roots(A: float, B: float, C: float) -> tuple[float, float]:  # pragma: no cover
    """Real roots of ``A t^2 + B t + C = 0`` (NaN where absent), cancellation-free formula."""
    if A == 0.0:
        if B == 0.0:
            return math.nan, math.nan
        return -C / B, math.nan
    disc = B * B - 4.0 * A * C
    if disc < 0.0:
        return math.nan, math.nan
    sq = math.sqrt(disc)
    q = -0.5 * (B + sq) if B >= 0.0 else -0.5 * (B - sq)
    if q == 0.0:  # B == 0 and C == 0: double root at 0
        return 0.0, math.nan
    return q / A, C / q


# --------------------------------------------------------------------------------------------------
# points


@_jit
def point_cylinder_sdf(
    px: float,
    py: float,
    pz: float,
    cx: float,
    cy: float,
    cz: float,
    ux: float,
    uy: float,
    uz: float,
    radius: float,
    half_length: float,
) -> float:  # pragma: no cover - compiled
    """Signed distance (m) from the point ``p`` to a solid capped cylinder.

    The cylinder has centre ``c``, unit axis ``u``, radius ``radius`` and half length
    ``half_length`` (``inf`` for an infinite cylinder).
    """
    qx = px - cx
    qy = py - cy
    qz = pz - cz
    a = ux * qx + uy * qy + uz * qz
    wx = qx - a * ux
    wy = qy - a * uy
    wz = qz - a * uz
    dr = math.sqrt(wx * wx + wy * wy + wz * wz) - radius
    da = abs(a) - half_length
    if dr > 0.0 and da > 0.0:
        return math.hypot(dr, da)
    return max(dr, da)


@_jit
def point_cylinder_nearest(
    px: float,
    py: float,
    pz: float,
    cx: float,
    cy: float,
    cz: float,
    ux: float,
    uy: float,
    uz: float,
    radius: float,
    half_length: float,
) -> tuple[float, float, float, float, float, float, float]:  # pragma: no cover - compiled
    """Signed distance, nearest surface point and outward unit normal for a capped cylinder.

    Returns
    -------
    (sdf, sx, sy, sz, nx, ny, nz) : tuple of float
        ``sdf`` in m; ``s`` the surface point nearest to ``p`` (m); ``n`` the outward unit normal
        at ``s``, such that ``p = s + sdf n``. On the rim, ``n`` is the direction from the rim to
        ``p``. Where the nearest point is not unique (``p`` on the axis, or equidistant from the
        side and a cap) one is chosen: the side wins ties, then the ``+u`` cap.
    """
    qx = px - cx
    qy = py - cy
    qz = pz - cz
    a = ux * qx + uy * qy + uz * qz
    wx = qx - a * ux
    wy = qy - a * uy
    wz = qz - a * uz
    e = ux * wx + uy * wy + uz * wz  # re-orthogonalise: keeps w / |w| normal to the axis even
    wx -= e * ux  # when p is within rounding of it (the surface point is built from it)
    wy -= e * uy
    wz -= e * uz
    rho = math.sqrt(wx * wx + wy * wy + wz * wz)
    dr = rho - radius
    da = abs(a) - half_length
    s = 1.0 if a >= 0.0 else -1.0
    if rho > 0.0:
        hx = wx / rho
        hy = wy / rho
        hz = wz / rho
    else:
        hx, hy, hz = _perpendicular(ux, uy, uz)
    if dr > 0.0 and da > 0.0:  # rim
        d = math.hypot(dr, da)
        ah = s * half_length
        sx = cx + ah * ux + radius * hx
        sy = cy + ah * uy + radius * hy
        sz = cz + ah * uz + radius * hz
        nr = dr / d
        na = s * da / d
        return d, sx, sy, sz, nr * hx + na * ux, nr * hy + na * uy, nr * hz + na * uz
    if dr >= da:  # side (outside next to it, or inside and nearer to it than to a cap)
        sx = cx + a * ux + radius * hx
        sy = cy + a * uy + radius * hy
        sz = cz + a * uz + radius * hz
        return dr, sx, sy, sz, hx, hy, hz
    ah = s * half_length  # cap
    return da, cx + ah * ux + wx, cy + ah * uy + wy, cz + ah * uz + wz, s * ux, s * uy, s * uz


@_jit
def point_sphere_sdf(
    px: float, py: float, pz: float, cx: float, cy: float, cz: float, radius: float
) -> float:  # pragma: no cover - compiled
    """Signed distance (m) from the point ``p`` to the solid sphere of centre ``c``."""
    qx = px - cx
    qy = py - cy
    qz = pz - cz
    return math.sqrt(qx * qx + qy * qy + qz * qz) - radius


@_jit
def point_sphere_nearest(
    px: float, py: float, pz: float, cx: float, cy: float, cz: float, radius: float
) -> tuple[float, float, float, float, float, float, float]:  # pragma: no cover - compiled
    """Signed distance, nearest surface point and outward unit normal for a sphere.

    Returns ``(sdf, sx, sy, sz, nx, ny, nz)``; at the centre the normal is ``+z``.
    """
    qx = px - cx
    qy = py - cy
    qz = pz - cz
    rho = math.sqrt(qx * qx + qy * qy + qz * qz)
    if rho > 0.0:
        nx = qx / rho
        ny = qy / rho
        nz = qz / rho
    else:
        nx, ny, nz = 0.0, 0.0, 1.0
    return (
        rho - radius,
        cx + radius * nx,
        cy + radius * ny,
        cz + radius * nz,
        nx,
        ny,
        nz,
    )


@_jit
def point_plane_sdf(
    px: float,
    py: float,
    pz: float,
    qx: float,
    qy: float,
    qz: float,
    nx: float,
    ny: float,
    nz: float,
) -> float:  # pragma: no cover - compiled
    """Signed distance ``n . (p - q)`` (m) to the half space behind the plane through ``q``."""
    return nx * (px - qx) + ny * (py - qy) + nz * (pz - qz)


@_jit
def point_plane_nearest(
    px: float,
    py: float,
    pz: float,
    qx: float,
    qy: float,
    qz: float,
    nx: float,
    ny: float,
    nz: float,
) -> tuple[float, float, float, float, float, float, float]:  # pragma: no cover - compiled
    """Signed distance, nearest surface point and normal for a plane: ``(sdf, s..., n...)``."""
    d = nx * (px - qx) + ny * (py - qy) + nz * (pz - qz)
    return d, px - d * nx, py - d * ny, pz - d * nz, nx, ny, nz


# --------------------------------------------------------------------------------------------------
# segments: cylinder


@_jit
def _cyl_drda(
    t: float,
    a0: float,
    ad: float,
    w0x: float,
    w0y: float,
    w0z: float,
    ex: float,
    ey: float,
    ez: float,
    radius: float,
    half_length: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """``(dr, da)`` at ``p(t)`` in the cylinder's local coordinates."""
    wx = w0x + t * ex
    wy = w0y + t * ey
    wz = w0z + t * ez
    return math.sqrt(wx * wx + wy * wy + wz * wz) - radius, abs(a0 + t * ad) - half_length


@_jit
def _cyl_dg(
    t: float,
    a0: float,
    ad: float,
    w0x: float,
    w0y: float,
    w0z: float,
    ex: float,
    ey: float,
    ez: float,
    ee: float,
    radius: float,
    half_length: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """First and second derivatives of ``g(t) = f(p(t))`` for ``p(t)`` outside the cylinder.

    In the side region ``g = rho - R``, in the cap region ``g = |a| - h`` and in the rim region
    ``g = hypot(rho - R, |a| - h)``, with ``rho' = w.e / rho`` and
    ``rho'' = (e.e - rho'^2) / rho``; differentiating ``g^2 = dr^2 + da^2`` twice gives
    ``g'' = (rho'^2 + dr rho'' + a'^2 - g'^2) / g``.
    """
    a = a0 + t * ad
    wx = w0x + t * ex
    wy = w0y + t * ey
    wz = w0z + t * ez
    rho = math.sqrt(wx * wx + wy * wy + wz * wz)
    dr = rho - radius
    da = abs(a) - half_length
    dadt = ad if a >= 0.0 else -ad
    if rho > 0.0:
        r1 = (wx * ex + wy * ey + wz * ez) / rho
        r2 = (ee - r1 * r1) / rho
    else:  # only possible beyond a cap, where rho does not enter f
        r1 = 0.0
        r2 = 0.0
    if dr > 0.0 and da > 0.0:
        g = math.hypot(dr, da)
        g1 = (dr * r1 + da * dadt) / g
        return g1, (r1 * r1 + dr * r2 + ad * ad - g1 * g1) / g
    if dr >= da:
        return r1, r2
    return dadt, 0.0


@_jit
def _cyl_rim_newton(
    t: float,
    a0: float,
    ad: float,
    w0x: float,
    w0y: float,
    w0z: float,
    ex: float,
    ey: float,
    ez: float,
    ee: float,
    radius: float,
    half_length: float,
    tol: float,
) -> float:  # pragma: no cover - compiled
    """Minimiser in ``[0, 1]`` of the convex C1 function ``g`` (segment outside), from ``t``.

    Newton's method on ``g'`` (non-decreasing), safeguarded by the bracket ``[lo, hi]`` that the
    signs of ``g'`` maintain: a step that leaves the bracket (or any step where ``g'' = 0``, next
    to a cap) is replaced by the bracket's unevaluated end point (0 or 1) or by bisection. Stops
    when ``g' = 0``, when the bracket is four ulps wide, or when the Newton decrement
    ``g'^2 / g''`` (twice the error of the value ``g``) is below ``tol``; in that last case one
    more Newton step (which changes the value by at most the decrement) refines the location.
    """
    lo = 0.0
    hi = 1.0
    lo_done = False
    hi_done = False
    for _ in range(_MAX_ROOT_ITER):
        g1, g2 = _cyl_dg(t, a0, ad, w0x, w0y, w0z, ex, ey, ez, ee, radius, half_length)
        if g1 < 0.0:
            lo = t
            lo_done = True
        elif g1 > 0.0:
            hi = t
            hi_done = True
        else:
            return t
        if hi - lo <= 4.0 * _ULP1:
            return t
        if g2 > 0.0:
            tn = t - g1 / g2
            if g1 * g1 <= tol * g2:  # converged in value; one last step for the location
                return tn if lo <= tn <= hi else t
        else:  # g is affine here (next to a cap): the minimum is further on, towards -g1
            tn = -math.inf if g1 > 0.0 else math.inf
        if not (lo < tn < hi):
            if tn <= lo and not lo_done:
                tn = lo
            elif tn >= hi and not hi_done:
                tn = hi
            else:
                tn = 0.5 * (lo + hi)
        t = tn
    return t


@_jit
def segment_cylinder_min(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    ux: float,
    uy: float,
    uz: float,
    radius: float,
    half_length: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance of the segment ``p0 -> p1`` to a solid capped cylinder, and where it is reached.

    Parameters
    ----------
    p0x, p0y, p0z, p1x, p1y, p1z : float
        End points of the segment (m).
    cx, cy, cz : float
        Centre of the cylinder (m): a point of the axis, midway between the caps.
    ux, uy, uz : float
        Unit axis direction.
    radius : float
        Radius (m), ``> 0``.
    half_length : float
        Half length (m), ``> 0``; ``inf`` for an infinite cylinder.

    Returns
    -------
    clearance : float
        ``min over t in [0, 1]`` of the SDF at ``p(t)`` (m): the distance from the segment to the
        solid if positive, minus the depth of the deepest point of the segment if negative.
    t : float
        A parameter in ``[0, 1]`` where the minimum is reached.
    """
    dx = p1x - p0x
    dy = p1y - p0y
    dz = p1z - p0z
    qx = p0x - cx
    qy = p0y - cy
    qz = p0z - cz
    a0 = ux * qx + uy * qy + uz * qz
    ad = ux * dx + uy * dy + uz * dz
    w0x = qx - a0 * ux
    w0y = qy - a0 * uy
    w0z = qz - a0 * uz
    ex = dx - ad * ux
    ey = dy - ad * uy
    ez = dz - ad * uz
    ee = ex * ex + ey * ey + ez * ez
    we = w0x * ex + w0y * ey + w0z * ez
    t_rho = _clamp01(-we / ee) if ee > 0.0 else 0.5
    dr, da = _cyl_drda(t_rho, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)

    # f >= dr everywhere; if f = dr at the minimiser of dr, that is the minimum (this is always
    # the case for an infinite cylinder, where da = -inf).
    if da <= dr and not da > 0.0:
        return dr, t_rho
    best_t = t_rho
    best_f = max(dr, da)
    # f >= da everywhere; same argument at the minimiser of da (if ad = 0, da is constant and
    # the minimum of F = max(dr, da) is at t_rho, already the candidate)
    if ad != 0.0:
        t = _clamp01(-a0 / ad)
        dr, da = _cyl_drda(t, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)
        if dr <= da and not dr > 0.0:
            return da, t
        f = max(dr, da)
        if f < best_f:
            best_t, best_f = t, f
    # exact minimum of F = max(dr, da): end points and crossings dr = da
    for t in (0.0, 1.0):
        dr, da = _cyl_drda(t, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)
        f = max(dr, da)
        if f < best_f:
            best_t, best_f = t, f
    w0w0 = w0x * w0x + w0y * w0y + w0z * w0z
    for s in (1.0, -1.0):  # dr = da  <=>  rho^2 = (s a - h + R)^2 with s a >= 0
        k = s * a0 + (radius - half_length)
        m = s * ad
        r1, r2 = _quadratic_roots(ee - m * m, 2.0 * (we - k * m), w0w0 - k * k)
        for t in (r1, r2):
            if 0.0 <= t <= 1.0:
                dr, da = _cyl_drda(t, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)
                f = max(dr, da)
                if f < best_f:
                    best_t, best_f = t, f
    dr, da = _cyl_drda(best_t, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)
    if not (dr > 0.0 and da > 0.0):
        return best_f, best_t

    # rim case: the segment is outside, g is convex and C1; Newton on g' from t_F
    tol = _ULP1 * (math.sqrt(ee + ad * ad) + best_f)
    t = _cyl_rim_newton(best_t, a0, ad, w0x, w0y, w0z, ex, ey, ez, ee, radius, half_length, tol)
    dr, da = _cyl_drda(t, a0, ad, w0x, w0y, w0z, ex, ey, ez, radius, half_length)
    if dr > 0.0 and da > 0.0:
        return math.hypot(dr, da), t
    return max(dr, da), t


@_jit
def segment_cylinder_clearance(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    ux: float,
    uy: float,
    uz: float,
    radius: float,
    half_length: float,
) -> float:  # pragma: no cover - compiled
    """Clearance (m) of one segment to a solid capped cylinder; see :func:`segment_cylinder_min`."""
    return segment_cylinder_min(
        p0x, p0y, p0z, p1x, p1y, p1z, cx, cy, cz, ux, uy, uz, radius, half_length
    )[0]


@_jit
def segment_cylinder_contact(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    ux: float,
    uy: float,
    uz: float,
    radius: float,
    half_length: float,
) -> tuple[float, float, float, float, float, float, float, float]:  # pragma: no cover
    """Clearance and contact data of one segment against a solid capped cylinder.

    Arguments as :func:`segment_cylinder_min`.

    Returns
    -------
    (clearance, t, sx, sy, sz, nx, ny, nz) : tuple of float
        ``clearance`` (m) and ``t`` as in :func:`segment_cylinder_min`; ``s`` (m) the surface point
        nearest to ``p(t)`` (the nearest point of the segment, or its deepest one if it
        penetrates); ``n`` the outward unit normal at ``s``.
    """
    c, t = segment_cylinder_min(
        p0x, p0y, p0z, p1x, p1y, p1z, cx, cy, cz, ux, uy, uz, radius, half_length
    )
    px = p0x + t * (p1x - p0x)
    py = p0y + t * (p1y - p0y)
    pz = p0z + t * (p1z - p0z)
    _, sx, sy, sz, nx, ny, nz = point_cylinder_nearest(
        px, py, pz, cx, cy, cz, ux, uy, uz, radius, half_length
    )
    return c, t, sx, sy, sz, nx, ny, nz


# --------------------------------------------------------------------------------------------------
# segments: sphere and plane


@_jit
def segment_sphere_min(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    radius: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) of the segment ``p0 -> p1`` to the solid sphere ``(c, radius)``, and ``t``.

    ``t`` is the clamped parameter of the point of the segment nearest to the centre (0 for a
    zero-length segment).
    """
    dx = p1x - p0x
    dy = p1y - p0y
    dz = p1z - p0z
    qx = p0x - cx
    qy = p0y - cy
    qz = p0z - cz
    dd = dx * dx + dy * dy + dz * dz
    t = _clamp01(-(qx * dx + qy * dy + qz * dz) / dd) if dd > 0.0 else 0.0
    x = qx + t * dx
    y = qy + t * dy
    z = qz + t * dz
    return math.sqrt(x * x + y * y + z * z) - radius, t


@_jit
def segment_sphere_clearance(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    radius: float,
) -> float:  # pragma: no cover - compiled
    """Clearance (m) of one segment to a solid sphere; see :func:`segment_sphere_min`."""
    return segment_sphere_min(p0x, p0y, p0z, p1x, p1y, p1z, cx, cy, cz, radius)[0]


@_jit
def segment_sphere_contact(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    cx: float,
    cy: float,
    cz: float,
    radius: float,
) -> tuple[float, float, float, float, float, float, float, float]:  # pragma: no cover
    """``(clearance, t, sx, sy, sz, nx, ny, nz)`` of one segment against a solid sphere."""
    c, t = segment_sphere_min(p0x, p0y, p0z, p1x, p1y, p1z, cx, cy, cz, radius)
    px = p0x + t * (p1x - p0x)
    py = p0y + t * (p1y - p0y)
    pz = p0z + t * (p1z - p0z)
    _, sx, sy, sz, nx, ny, nz = point_sphere_nearest(px, py, pz, cx, cy, cz, radius)
    return c, t, sx, sy, sz, nx, ny, nz


@_jit
def segment_plane_min(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    qx: float,
    qy: float,
    qz: float,
    nx: float,
    ny: float,
    nz: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) of the segment to the half space ``n . (p - q) <= 0``, and ``t``.

    The SDF is affine along the segment: the minimum is at an end point (``t = 0.5`` when the
    segment is parallel to the plane).
    """
    s0 = nx * (p0x - qx) + ny * (p0y - qy) + nz * (p0z - qz)
    s1 = nx * (p1x - qx) + ny * (p1y - qy) + nz * (p1z - qz)
    if s0 < s1:
        return s0, 0.0
    if s1 < s0:
        return s1, 1.0
    return s0, 0.5


@_jit
def segment_plane_clearance(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    qx: float,
    qy: float,
    qz: float,
    nx: float,
    ny: float,
    nz: float,
) -> float:  # pragma: no cover - compiled
    """Clearance (m) of one segment to a half space; see :func:`segment_plane_min`."""
    s0 = nx * (p0x - qx) + ny * (p0y - qy) + nz * (p0z - qz)
    s1 = nx * (p1x - qx) + ny * (p1y - qy) + nz * (p1z - qz)
    return min(s0, s1)


@_jit
def segment_plane_contact(
    p0x: float,
    p0y: float,
    p0z: float,
    p1x: float,
    p1y: float,
    p1z: float,
    qx: float,
    qy: float,
    qz: float,
    nx: float,
    ny: float,
    nz: float,
) -> tuple[float, float, float, float, float, float, float, float]:  # pragma: no cover
    """``(clearance, t, sx, sy, sz, nx, ny, nz)`` of one segment against a half space."""
    c, t = segment_plane_min(p0x, p0y, p0z, p1x, p1y, p1z, qx, qy, qz, nx, ny, nz)
    px = p0x + t * (p1x - p0x)
    py = p0y + t * (p1y - p0y)
    pz = p0z + t * (p1z - p0z)
    d = nx * (px - qx) + ny * (py - qy) + nz * (pz - qz)
    return c, t, px - d * nx, py - d * ny, pz - d * nz, nx, ny, nz


# --------------------------------------------------------------------------------------------------
# batches


@_jit
def _segment_shapes_ok(p0: np.ndarray, p1: np.ndarray, out: np.ndarray) -> bool:  # pragma: no cover
    """Whether ``p0`` and ``p1`` have shape (n, 3) and ``out`` shape (n,)."""
    n = p0.shape[0]
    return p0.shape[1] == 3 and p1.shape[0] == n and p1.shape[1] == 3 and out.shape[0] == n


@njit(cache=True, error_model="numpy", inline="always")
def _zero_if_finite(
    ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> float:  # pragma: no cover - compiled
    """0 if all six numbers are finite, else NaN (``x - x`` is NaN for NaN and inf): summed over
    the segments of a batch, one test at the end checks them all, with no branch in the loop."""
    return ((ax - ax) + (ay - ay) + (az - az)) + ((bx - bx) + (by - by) + (bz - bz))


@_jit
def cylinder_sdf_batch(
    points: np.ndarray,
    center: np.ndarray,
    axis: np.ndarray,
    radius: float,
    half_length: float,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """``out[i]`` = SDF (m) of ``points[i]`` (shape (n, 3)) to the cylinder; ``out`` shape (n,)."""
    cx, cy, cz = center[0], center[1], center[2]
    ux, uy, uz = axis[0], axis[1], axis[2]
    for i in range(points.shape[0]):
        out[i] = point_cylinder_sdf(
            points[i, 0], points[i, 1], points[i, 2], cx, cy, cz, ux, uy, uz, radius, half_length
        )


@_jit
def cylinder_clearance_batch(
    p0: np.ndarray,
    p1: np.ndarray,
    center: np.ndarray,
    axis: np.ndarray,
    radius: float,
    half_length: float,
    out: np.ndarray,
) -> bool:  # pragma: no cover - compiled
    """Clearances of the segments ``p0[i] -> p1[i]`` to a solid capped cylinder.

    Parameters
    ----------
    p0, p1 : ndarray, shape (n, 3)
        Segment end points (m).
    center : ndarray, shape (3,)
        Centre of the cylinder (m).
    axis : ndarray, shape (3,)
        Unit axis.
    radius : float
        Radius (m).
    half_length : float
        Half length (m), ``inf`` for an infinite cylinder.
    out : ndarray, shape (n,)
        Receives the clearances (m).

    Returns
    -------
    valid : bool
        Whether ``p0`` and ``p1`` are (n, 3) with every coordinate finite and ``out`` is (n,)
        (nothing is written if a shape is wrong; ``out`` is meaningless if a point is not
        finite). The arrays may have any strides: the public ``clearance`` passes views of the
        frames and only when this is False checks what is wrong.
    """
    if not _segment_shapes_ok(p0, p1, out):
        return False
    cx, cy, cz = center[0], center[1], center[2]
    ux, uy, uz = axis[0], axis[1], axis[2]
    nan_test = 0.0
    for i in range(p0.shape[0]):
        ax, ay, az = p0[i, 0], p0[i, 1], p0[i, 2]
        bx, by, bz = p1[i, 0], p1[i, 1], p1[i, 2]
        nan_test += _zero_if_finite(ax, ay, az, bx, by, bz)
        out[i] = segment_cylinder_min(
            ax, ay, az, bx, by, bz, cx, cy, cz, ux, uy, uz, radius, half_length
        )[0]
    return nan_test == 0.0


@_jit
def cylinder_contact_batch(
    p0: np.ndarray,
    p1: np.ndarray,
    center: np.ndarray,
    axis: np.ndarray,
    radius: float,
    half_length: float,
    out_clearance: np.ndarray,
    out_t: np.ndarray,
    out_surface: np.ndarray,
    out_normal: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Contact data of the segments ``p0[i] -> p1[i]`` against a solid capped cylinder.

    Arguments as :func:`cylinder_clearance_batch`; writes ``out_clearance`` (n,) in m, ``out_t``
    (n,), ``out_surface`` (n, 3) in m and ``out_normal`` (n, 3), as
    :func:`segment_cylinder_contact`.
    """
    cx, cy, cz = center[0], center[1], center[2]
    ux, uy, uz = axis[0], axis[1], axis[2]
    for i in range(p0.shape[0]):
        c, t, sx, sy, sz, nx, ny, nz = segment_cylinder_contact(
            p0[i, 0],
            p0[i, 1],
            p0[i, 2],
            p1[i, 0],
            p1[i, 1],
            p1[i, 2],
            cx,
            cy,
            cz,
            ux,
            uy,
            uz,
            radius,
            half_length,
        )
        out_clearance[i] = c
        out_t[i] = t
        out_surface[i, 0] = sx
        out_surface[i, 1] = sy
        out_surface[i, 2] = sz
        out_normal[i, 0] = nx
        out_normal[i, 1] = ny
        out_normal[i, 2] = nz


@_jit
def sphere_sdf_batch(
    points: np.ndarray, center: np.ndarray, radius: float, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out[i]`` = SDF (m) of ``points[i]`` (shape (n, 3)) to the solid sphere."""
    cx, cy, cz = center[0], center[1], center[2]
    for i in range(points.shape[0]):
        out[i] = point_sphere_sdf(points[i, 0], points[i, 1], points[i, 2], cx, cy, cz, radius)


@_jit
def sphere_clearance_batch(
    p0: np.ndarray, p1: np.ndarray, center: np.ndarray, radius: float, out: np.ndarray
) -> bool:  # pragma: no cover - compiled
    """Clearances (m) of the segments ``p0[i] -> p1[i]`` (shapes (n, 3)) to a solid sphere.

    Returns whether the inputs are valid (as :func:`cylinder_clearance_batch`).
    """
    if not _segment_shapes_ok(p0, p1, out):
        return False
    cx, cy, cz = center[0], center[1], center[2]
    nan_test = 0.0
    for i in range(p0.shape[0]):
        ax, ay, az = p0[i, 0], p0[i, 1], p0[i, 2]
        bx, by, bz = p1[i, 0], p1[i, 1], p1[i, 2]
        nan_test += _zero_if_finite(ax, ay, az, bx, by, bz)
        out[i] = segment_sphere_min(ax, ay, az, bx, by, bz, cx, cy, cz, radius)[0]
    return nan_test == 0.0


@_jit
def sphere_contact_batch(
    p0: np.ndarray,
    p1: np.ndarray,
    center: np.ndarray,
    radius: float,
    out_clearance: np.ndarray,
    out_t: np.ndarray,
    out_surface: np.ndarray,
    out_normal: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Contact data of segments against a solid sphere (as :func:`cylinder_contact_batch`)."""
    cx, cy, cz = center[0], center[1], center[2]
    for i in range(p0.shape[0]):
        c, t, sx, sy, sz, nx, ny, nz = segment_sphere_contact(
            p0[i, 0], p0[i, 1], p0[i, 2], p1[i, 0], p1[i, 1], p1[i, 2], cx, cy, cz, radius
        )
        out_clearance[i] = c
        out_t[i] = t
        out_surface[i, 0] = sx
        out_surface[i, 1] = sy
        out_surface[i, 2] = sz
        out_normal[i, 0] = nx
        out_normal[i, 1] = ny
        out_normal[i, 2] = nz


@_jit
def plane_sdf_batch(
    points: np.ndarray, point: np.ndarray, normal: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out[i] = normal . (points[i] - point)`` (m); ``normal`` a unit vector."""
    qx, qy, qz = point[0], point[1], point[2]
    nx, ny, nz = normal[0], normal[1], normal[2]
    for i in range(points.shape[0]):
        out[i] = point_plane_sdf(points[i, 0], points[i, 1], points[i, 2], qx, qy, qz, nx, ny, nz)


@_jit
def plane_clearance_batch(
    p0: np.ndarray, p1: np.ndarray, point: np.ndarray, normal: np.ndarray, out: np.ndarray
) -> bool:  # pragma: no cover - compiled
    """Clearances (m) of the segments ``p0[i] -> p1[i]`` (shapes (n, 3)) to a half space.

    Returns whether the inputs are valid (as :func:`cylinder_clearance_batch`).
    """
    if not _segment_shapes_ok(p0, p1, out):
        return False
    qx, qy, qz = point[0], point[1], point[2]
    nx, ny, nz = normal[0], normal[1], normal[2]
    nan_test = 0.0
    for i in range(p0.shape[0]):
        ax, ay, az = p0[i, 0], p0[i, 1], p0[i, 2]
        bx, by, bz = p1[i, 0], p1[i, 1], p1[i, 2]
        nan_test += _zero_if_finite(ax, ay, az, bx, by, bz)
        out[i] = segment_plane_clearance(ax, ay, az, bx, by, bz, qx, qy, qz, nx, ny, nz)
    return nan_test == 0.0


@_jit
def plane_contact_batch(
    p0: np.ndarray,
    p1: np.ndarray,
    point: np.ndarray,
    normal: np.ndarray,
    out_clearance: np.ndarray,
    out_t: np.ndarray,
    out_surface: np.ndarray,
    out_normal: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Contact data of segments against a half space (as :func:`cylinder_contact_batch`)."""
    qx, qy, qz = point[0], point[1], point[2]
    nx, ny, nz = normal[0], normal[1], normal[2]
    for i in range(p0.shape[0]):
        c, t, sx, sy, sz, mx, my, mz = segment_plane_contact(
            p0[i, 0], p0[i, 1], p0[i, 2], p1[i, 0], p1[i, 1], p1[i, 2], qx, qy, qz, nx, ny, nz
        )
        out_clearance[i] = c
        out_t[i] = t
        out_surface[i, 0] = sx
        out_surface[i, 1] = sy
        out_surface[i, 2] = sz
        out_normal[i, 0] = mx
        out_normal[i, 1] = my
        out_normal[i, 2] = mz
