"""Compiled (numba) kernels of the statics hinge's contact solve.

The statics hinge (:class:`~.kinematic.StaticsHinge`) evaluates, several times per
control period, the chain's hinge axes, its gravity, payload and table-friction torques, the
contacts of a set with the shapes and with itself, and their hinge Jacobian. Each is a few dozen
small NumPy operations on arrays of 22 modules: the overhead of the calls, not the arithmetic, is
their cost. These kernels do the same arithmetic in one compiled call each. They take plain
float64 and int64 arrays and write into ``out`` arrays.

The NumPy formulations stay (:meth:`StaticsHinge.loads`,
:func:`~tendrilsim.robot.engines._contact_set.gap_jacobian` and
:func:`~tendrilsim.robot.engines._contact_set.contacts_at` without a shape table): they run
where the kernels are interpreted (``TENDRILSIM_JIT=off``: plain Python loops are slower than
NumPy there), and they are the references the kernels are tested against
(``tests/test_robot_kernels.py``).

Shapes come as the compiled shape table (:func:`tendrilsim.shapes.shape_table`) and are asked
through the one compiled dispatch (:func:`tendrilsim.behaviour._dispatch.shape_contact`).
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit
from tendrilsim.behaviour._dispatch import shape_contact, shape_min
from tendrilsim.geometry._self import _seg_seg_st
from tendrilsim.kinematics._kernels import hinge_chain_into
from tendrilsim.mechanics.sma._element_kernel import pair_torque_kernel

__all__ = [
    "axes_into",
    "conditions_hold",
    "contacts_into",
    "gap_jacobian_into",
    "gravity_jacobian",
    "loads_into",
    "newton_on_set",
    "set_state_into",
    "shape_contacts_within",
]

_jit = njit(cache=True, error_model="numpy")


@_jit
def axes_into(
    frames: np.ndarray, theta: np.ndarray, hinge: np.ndarray, ax: np.ndarray, hp: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Hinge axes ``ax`` (n, H, 3) and points ``hp`` (n, 3, m) of the chain's frames.

    Hinge ``(j, 0)`` turns about the y axis of module j's frame at the hinge (before its
    rotation: ``frames[2 j] Tz(hinge[j])``); a second hinge about ``-x`` of that frame turned by
    the first, ``-(cos theta_a x - sin theta_a z)``.
    """
    n = theta.shape[0]
    H = theta.shape[1]
    for j in range(n):
        q = 2 * j
        h = hinge[j]
        for r in range(3):
            hp[j, r] = frames[q, r, 2] * h + frames[q, r, 3]
            ax[j, 0, r] = frames[q, r, 1]
        if H == 2:
            c = math.cos(theta[j, 0])
            s = math.sin(theta[j, 0])
            for r in range(3):
                ax[j, 1, r] = -(c * frames[q, r, 0] - s * frames[q, r, 2])


@_jit
def loads_into(
    frames: np.ndarray,
    theta: np.ndarray,
    hinge: np.ndarray,
    mass: np.ndarray,
    payload: float,
    g: np.ndarray,
    mu_press: float,
    ax: np.ndarray,
    hp: np.ndarray,
    grav: np.ndarray,
    pay: np.ndarray,
    band: np.ndarray,
    first: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Gravity and payload torques, the table's friction band, and the distal first moments.

    Parameters
    ----------
    frames : ndarray, shape (2 n + 1, 4, 4)
    theta : ndarray, shape (n, H), rad
    hinge : ndarray, shape (n,), m
        Each module's hinge position from its base.
    mass : ndarray, shape (2 n,), kg
        The lumped masses at the middles of the basal and upper elements.
    payload : float, kg
        At the tip.
    g : ndarray, shape (3,), m/s^2
        Gravity less what the table carries.
    mu_press : float, m/s^2
        The table's friction coefficient times gravity's push onto it (0: no table).
    ax, hp : ndarray, shapes (n, H, 3) and (n, 3)
        Written: :func:`axes_into`.
    grav, pay, band : ndarray, shape (n, H), N m
        Written: ``a . (W x g)`` of the distal masses' first moment ``W`` about the hinge point,
        the payload's the same, and ``mu_press`` times the distal masses' (and the payload's)
        lever arms about the axis ``|a x (r_k - p)|``.
    first : ndarray, shape (n, 3), kg m
        Written: the distal first moment about each hinge point, payload included.
    """
    n = theta.shape[0]
    H = theta.shape[1]
    axes_into(frames, theta, hinge, ax, hp)
    nq = 2 * n
    tx = frames[nq, 0, 3]
    ty = frames[nq, 1, 3]
    tz = frames[nq, 2, 3]
    gx, gy, gz = g[0], g[1], g[2]
    # suffix sums of m and m r from the top down: hinge j carries masses 2 j + 1 and later
    M = 0.0
    Sx = Sy = Sz = 0.0
    for q in range(nq - 1, -1, -1):
        m = mass[q]
        rx = 0.5 * (frames[q, 0, 3] + frames[q + 1, 0, 3])
        ry = 0.5 * (frames[q, 1, 3] + frames[q + 1, 1, 3])
        rz = 0.5 * (frames[q, 2, 3] + frames[q + 1, 2, 3])
        M += m
        Sx += m * rx
        Sy += m * ry
        Sz += m * rz
        if q % 2 == 1:
            j = q // 2
            px, py, pz = hp[j, 0], hp[j, 1], hp[j, 2]
            wx = Sx - M * px
            wy = Sy - M * py
            wz = Sz - M * pz
            # W x g, (payload (tip - p)) x g
            cx = wy * gz - wz * gy
            cy = wz * gx - wx * gz
            cz = wx * gy - wy * gx
            ux = payload * (tx - px)
            uy = payload * (ty - py)
            uz = payload * (tz - pz)
            dx = uy * gz - uz * gy
            dy = uz * gx - ux * gz
            dz = ux * gy - uy * gx
            for h in range(H):
                a0, a1, a2 = ax[j, h, 0], ax[j, h, 1], ax[j, h, 2]
                grav[j, h] = a0 * cx + a1 * cy + a2 * cz
                pay[j, h] = a0 * dx + a1 * dy + a2 * dz
                band[j, h] = 0.0
            first[j, 0] = wx + ux
            first[j, 1] = wy + uy
            first[j, 2] = wz + uz
    if mu_press > 0.0:
        for j in range(n):
            px, py, pz = hp[j, 0], hp[j, 1], hp[j, 2]
            for h in range(H):
                a0, a1, a2 = ax[j, h, 0], ax[j, h, 1], ax[j, h, 2]
                acc = 0.0
                for q in range(2 * j + 1, nq):
                    vx = 0.5 * (frames[q, 0, 3] + frames[q + 1, 0, 3]) - px
                    vy = 0.5 * (frames[q, 1, 3] + frames[q + 1, 1, 3]) - py
                    vz = 0.5 * (frames[q, 2, 3] + frames[q + 1, 2, 3]) - pz
                    ex = a1 * vz - a2 * vy
                    ey = a2 * vx - a0 * vz
                    ez = a0 * vy - a1 * vx
                    acc += mass[q] * math.sqrt(ex * ex + ey * ey + ez * ez)
                vx, vy, vz = tx - px, ty - py, tz - pz
                ex = a1 * vz - a2 * vy
                ey = a2 * vx - a0 * vz
                ez = a0 * vy - a1 * vx
                band[j, h] = mu_press * acc + mu_press * payload * math.sqrt(
                    ex * ex + ey * ey + ez * ez
                )


@_jit
def contacts_into(
    nodes: np.ndarray,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    point: np.ndarray,
    other_point: np.ndarray,
    normal: np.ndarray,
    gap: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The given contacts (by their keys) of one pose of the chain.

    Parameters
    ----------
    nodes : ndarray, shape (2 n + 1, 3), m
        Segment ``q`` runs from ``nodes[q]`` to ``nodes[q + 1]``.
    radius : ndarray, shape (2 n,), m
    table : ndarray, shape (s, columns)
        The shape table.
    support, segment, other : ndarray of int64, shape (m,)
        The contacts' keys: shape index (or -2, the chain itself), the link pushed along the
        normal, the earlier link of a self contact.
    point, other_point, normal : ndarray, shape (m, 3)
        Written: the point on ``segment``'s axis, the point on the shape's surface (or on
        ``other``'s axis), the unit normal from the shape (or ``other``) toward ``segment``.
    gap : ndarray, shape (m,), m
        Written: the distance between the surfaces (negative: overlap).
    """
    for i in range(segment.shape[0]):
        q = segment[i]
        ax, ay, az = nodes[q, 0], nodes[q, 1], nodes[q, 2]
        bx, by, bz = nodes[q + 1, 0], nodes[q + 1, 1], nodes[q + 1, 2]
        si = support[i]
        if si >= 0:
            c, t, nx, ny, nz = shape_contact(table, si, ax, ay, az, bx, by, bz)
            px = ax + t * (bx - ax)
            py = ay + t * (by - ay)
            pz = az + t * (bz - az)
            point[i, 0], point[i, 1], point[i, 2] = px, py, pz
            other_point[i, 0] = px - c * nx
            other_point[i, 1] = py - c * ny
            other_point[i, 2] = pz - c * nz
            normal[i, 0], normal[i, 1], normal[i, 2] = nx, ny, nz
            gap[i] = c - radius[q]
        else:
            o = other[i]
            s, t = _seg_seg_st(nodes[o], nodes[o + 1], nodes[q], nodes[q + 1])
            ix = nodes[o, 0] + s * (nodes[o + 1, 0] - nodes[o, 0])
            iy = nodes[o, 1] + s * (nodes[o + 1, 1] - nodes[o, 1])
            iz = nodes[o, 2] + s * (nodes[o + 1, 2] - nodes[o, 2])
            jx = ax + t * (bx - ax)
            jy = ay + t * (by - ay)
            jz = az + t * (bz - az)
            dx, dy, dz = jx - ix, jy - iy, jz - iz
            d = math.sqrt(dx * dx + dy * dy + dz * dz)
            nn = max(d, 1e-300)
            point[i, 0], point[i, 1], point[i, 2] = jx, jy, jz
            other_point[i, 0], other_point[i, 1], other_point[i, 2] = ix, iy, iz
            normal[i, 0], normal[i, 1], normal[i, 2] = dx / nn, dy / nn, dz / nn
            gap[i] = d - (radius[o] + radius[q])


@_jit
def shape_contacts_within(
    nodes: np.ndarray,
    radius: np.ndarray,
    table: np.ndarray,
    within: float,
    support: np.ndarray,
    segment: np.ndarray,
    point: np.ndarray,
    other_point: np.ndarray,
    normal: np.ndarray,
    gap: np.ndarray,
) -> int:  # pragma: no cover - compiled
    """Every contact of the chain's links with the shapes whose gap is at most ``within`` (m).

    Shape by shape, link by link (the order of
    :func:`~tendrilsim.robot.engines._contact_set.find_contacts`); writes the first ``k`` rows of
    the output arrays (each sized for every link and shape, ``2 n s``) as :func:`contacts_into`
    and returns ``k``.
    """
    k = 0
    nq = nodes.shape[0] - 1
    for si in range(table.shape[0]):
        for q in range(nq):
            ax, ay, az = nodes[q, 0], nodes[q, 1], nodes[q, 2]
            bx, by, bz = nodes[q + 1, 0], nodes[q + 1, 1], nodes[q + 1, 2]
            c, t, nx, ny, nz = shape_contact(table, si, ax, ay, az, bx, by, bz)
            g = c - radius[q]
            if g <= within:
                px = ax + t * (bx - ax)
                py = ay + t * (by - ay)
                pz = az + t * (bz - az)
                support[k] = si
                segment[k] = q
                point[k, 0], point[k, 1], point[k, 2] = px, py, pz
                other_point[k, 0] = px - c * nx
                other_point[k, 1] = py - c * ny
                other_point[k, 2] = pz - c * nz
                normal[k, 0], normal[k, 1], normal[k, 2] = nx, ny, nz
                gap[k] = g
                k += 1
    return k


@_jit
def gap_jacobian_into(
    point: np.ndarray,
    other_point: np.ndarray,
    normal: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    ax: np.ndarray,
    hp: np.ndarray,
    G: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """``G[i, j, h] = a . ((c - p) x n)`` for every hinge before the contact's link, less the
    same of the other link's point for a self contact (m/rad, also N m/N).

    Parameters
    ----------
    point, other_point, normal : ndarray, shape (m, 3)
    segment, other : ndarray of int64, shape (m,)
    ax : ndarray, shape (n, H, 3)
    hp : ndarray, shape (n, 3), m
    G : ndarray, shape (m, n, H)
        Written.
    """
    n = ax.shape[0]
    H = ax.shape[1]
    for i in range(segment.shape[0]):
        nx, ny, nz = normal[i, 0], normal[i, 1], normal[i, 2]
        q = segment[i]
        o = other[i]
        for j in range(n):
            first = 2 * j + 1  # hinge j turns links 2 j + 1 and later
            px, py, pz = hp[j, 0], hp[j, 1], hp[j, 2]
            vx = vy = vz = 0.0
            if q >= first:
                cx = point[i, 0] - px
                cy = point[i, 1] - py
                cz = point[i, 2] - pz
                vx = cy * nz - cz * ny
                vy = cz * nx - cx * nz
                vz = cx * ny - cy * nx
            if o >= first:
                cx = other_point[i, 0] - px
                cy = other_point[i, 1] - py
                cz = other_point[i, 2] - pz
                vx -= cy * nz - cz * ny
                vy -= cz * nx - cx * nz
                vz -= cx * ny - cy * nx
            for h in range(H):
                G[i, j, h] = ax[j, h, 0] * vx + ax[j, h, 1] * vy + ax[j, h, 2] * vz


@_jit
def gravity_jacobian(
    I: np.ndarray,
    Hh: np.ndarray,
    first: np.ndarray,
    ax: np.ndarray,
    g: np.ndarray,
    diag: np.ndarray,
) -> np.ndarray:  # pragma: no cover - compiled
    """``d D_q / d theta_u`` among the hinges ``(I[q], Hh[q])`` (m, m), N m/rad.

    The gravity (and payload) torque's derivatives, as :meth:`StaticsHinge._jacobian` writes
    them: where hinge u is distal of q (or q itself), turning the first moment ``W_u`` about
    ``a_u`` gives ``(a_q . W_u)(a_u . g) - (a_q . a_u)(W_u . g)``; where u comes before q it
    turns q's axis as well, ``(a_q x (W_q x g)) . a_u + (a_q . W_q)(a_u . g) - (a_q . a_u)(W_q .
    g)``. ``first`` (n, 3) holds the distal first moments ``W`` (kg m), ``ax`` (n, H, 3) the
    axes, ``g`` (3,) gravity (m/s^2); ``diag`` (m,) is added on the diagonal (the springs' rates
    and the damping, N m/rad).
    """
    m = I.shape[0]
    J = np.empty((m, m))
    gx, gy, gz = g[0], g[1], g[2]
    for q in range(m):
        jq = I[q]
        hq = Hh[q]
        a0, a1, a2 = ax[jq, hq, 0], ax[jq, hq, 1], ax[jq, hq, 2]
        w0, w1, w2 = first[jq, 0], first[jq, 1], first[jq, 2]
        gW_q = w0 * gx + w1 * gy + w2 * gz
        aW_q = a0 * w0 + a1 * w1 + a2 * w2
        # Y_q = a_q x (W_q x g)
        cx = w1 * gz - w2 * gy
        cy = w2 * gx - w0 * gz
        cz = w0 * gy - w1 * gx
        y0 = a1 * cz - a2 * cy
        y1 = a2 * cx - a0 * cz
        y2 = a0 * cy - a1 * cx
        for u in range(m):
            ju = I[u]
            hu = Hh[u]
            b0, b1, b2 = ax[ju, hu, 0], ax[ju, hu, 1], ax[ju, hu, 2]
            aa = a0 * b0 + a1 * b1 + a2 * b2
            ga_u = b0 * gx + b1 * gy + b2 * gz
            if ju > jq or (ju == jq and hu >= hq):
                v0, v1, v2 = first[ju, 0], first[ju, 1], first[ju, 2]
                aWu = a0 * v0 + a1 * v1 + a2 * v2
                gW_u = v0 * gx + v1 * gy + v2 * gz
                J[q, u] = aWu * ga_u - aa * gW_u
            else:
                J[q, u] = (y0 * b0 + y1 * b1 + y2 * b2) + aW_q * ga_u - aa * gW_q
        J[q, q] += diag[q]
    return J


@_jit
def set_state_into(
    frames: np.ndarray,
    theta: np.ndarray,
    hinge: np.ndarray,
    mass: np.ndarray,
    payload: float,
    g: np.ndarray,
    mu_press: float,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    ax: np.ndarray,
    hp: np.ndarray,
    grav: np.ndarray,
    pay: np.ndarray,
    band: np.ndarray,
    first: np.ndarray,
    point: np.ndarray,
    other_point: np.ndarray,
    normal: np.ndarray,
    gap: np.ndarray,
    G: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """One evaluation of the contact solve on a set of contacts: :func:`loads_into`, then
    :func:`contacts_into` of the set at the frames' nodes and :func:`gap_jacobian_into` (the
    arguments and outputs of those three, in their order)."""
    loads_into(frames, theta, hinge, mass, payload, g, mu_press, ax, hp, grav, pay, band, first)
    nodes = np.empty((frames.shape[0], 3))
    for q in range(frames.shape[0]):
        nodes[q, 0] = frames[q, 0, 3]
        nodes[q, 1] = frames[q, 1, 3]
        nodes[q, 2] = frames[q, 2, 3]
    contacts_into(nodes, radius, table, support, segment, other, point, other_point, normal, gap)
    gap_jacobian_into(point, other_point, normal, segment, other, ax, hp, G)


@_jit
def _evaluate_set(
    frames: np.ndarray,
    theta: np.ndarray,
    theta_p: np.ndarray,
    hinge: np.ndarray,
    mass: np.ndarray,
    payload: float,
    g: np.ndarray,
    mu_press: float,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    lam: np.ndarray,
    Fi: np.ndarray,
    sgn: np.ndarray,
    tau_c: np.ndarray,
    damp: np.ndarray,
    dt: float,
    C: np.ndarray,
    mounted: np.ndarray,
    arm: np.ndarray,
    xi: np.ndarray,
    m0: np.ndarray,
    tension_only: bool,
    w: tuple,
    RF: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The set's state at ``theta`` (``frames`` already there) into the work arrays ``w`` =
    (ax, hp, grav, pay, band_t, first, point, other_point, normal, gap, G, spring), and the
    torque residuals of the free hinges ``RF``: ``D + f + G^T lambda`` with ``D`` the springs',
    gravity's, the payload's and the damping's torques and ``f = -sgn band`` the friction."""
    ax, hp, grav, pay, band_t, first, point, other_point, normal, gap, G, spring = w
    set_state_into(
        frames, theta, hinge, mass, payload, g, mu_press, radius, table, support, segment, other,
        ax, hp, grav, pay, band_t, first, point, other_point, normal, gap, G,
    )  # fmt: skip
    n = theta.shape[0]
    H = theta.shape[1]
    pair_torque_kernel(C, theta.reshape(n * H), mounted, arm, xi, m0, tension_only, spring)
    m = segment.shape[0]
    for q in range(Fi.shape[0]):
        k = Fi[q]
        j = k // H
        h = k % H
        d = spring[k] + grav[j, h] + pay[j, h] - damp[j, h] * (theta[j, h] - theta_p[j, h]) / dt
        f = -sgn[j, h] * (tau_c[j, h] + band_t[j, h])
        ct = 0.0
        for c in range(m):
            ct += G[c, j, h] * lam[c]
        RF[q] = d + f + ct


@_jit
def _merit(RF: np.ndarray, gap: np.ndarray, gn: np.ndarray, kd: float) -> float:  # pragma: no cover
    """Both residuals as angles: the torques over the stiffest hinge's rate, the gaps over
    their largest rates."""
    s = 0.0
    for q in range(RF.shape[0]):
        s += (RF[q] / kd) ** 2
    t = 0.0
    for c in range(gap.shape[0]):
        t += (gap[c] / gn[c]) ** 2
    return s + t


@_jit
def _contact_stiffness(
    frames: np.ndarray,
    w: tuple,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    Fi: np.ndarray,
    H: int,
    Ki: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """``Ki[c, q, u]``: the rate of contact c's torque per newton on free hinge q per radian of
    free hinge u, by turning each hinge u by 1e-7 rad (Rodrigues, about its axis through its
    point: the nodes after it, the hinge axes and points it carries), finding the contacts'
    closest points again and differencing the gap Jacobian (as ``StaticsHinge._contact_stiffness``
    does with arrays)."""
    ax, hp, _, _, _, _, _, _, _, _, G, _ = w
    eps = 1e-7
    ce = math.cos(eps)
    se = math.sin(eps)
    nq = frames.shape[0]
    n = ax.shape[0]
    m = segment.shape[0]
    nodes = np.empty((nq, 3))
    ax2 = np.empty_like(ax)
    hp2 = np.empty_like(hp)
    pt = np.empty((m, 3))
    op = np.empty((m, 3))
    nm = np.empty((m, 3))
    gp = np.empty(m)
    G2 = np.empty_like(G)
    for u in range(Fi.shape[0]):
        ju = Fi[u] // H
        hu = Fi[u] % H
        a0, a1, a2 = ax[ju, hu, 0], ax[ju, hu, 1], ax[ju, hu, 2]
        p0, p1, p2 = hp[ju, 0], hp[ju, 1], hp[ju, 2]
        for i in range(nq):
            x, y, z = frames[i, 0, 3], frames[i, 1, 3], frames[i, 2, 3]
            if i >= 2 * ju + 2:
                vx, vy, vz = x - p0, y - p1, z - p2
                dot = a0 * vx + a1 * vy + a2 * vz
                x = p0 + vx * ce + (a1 * vz - a2 * vy) * se + a0 * dot * (1.0 - ce)
                y = p1 + vy * ce + (a2 * vx - a0 * vz) * se + a1 * dot * (1.0 - ce)
                z = p2 + vz * ce + (a0 * vy - a1 * vx) * se + a2 * dot * (1.0 - ce)
            nodes[i, 0], nodes[i, 1], nodes[i, 2] = x, y, z
        for j in range(n):
            for h in range(ax.shape[1]):
                vx, vy, vz = ax[j, h, 0], ax[j, h, 1], ax[j, h, 2]
                if j > ju or (j == ju and h > hu):
                    dot = a0 * vx + a1 * vy + a2 * vz
                    ax2[j, h, 0] = vx * ce + (a1 * vz - a2 * vy) * se + a0 * dot * (1.0 - ce)
                    ax2[j, h, 1] = vy * ce + (a2 * vx - a0 * vz) * se + a1 * dot * (1.0 - ce)
                    ax2[j, h, 2] = vz * ce + (a0 * vy - a1 * vx) * se + a2 * dot * (1.0 - ce)
                else:
                    ax2[j, h, 0], ax2[j, h, 1], ax2[j, h, 2] = vx, vy, vz
            x, y, z = hp[j, 0], hp[j, 1], hp[j, 2]
            if j > ju:
                vx, vy, vz = x - p0, y - p1, z - p2
                dot = a0 * vx + a1 * vy + a2 * vz
                x = p0 + vx * ce + (a1 * vz - a2 * vy) * se + a0 * dot * (1.0 - ce)
                y = p1 + vy * ce + (a2 * vx - a0 * vz) * se + a1 * dot * (1.0 - ce)
                z = p2 + vz * ce + (a0 * vy - a1 * vx) * se + a2 * dot * (1.0 - ce)
            hp2[j, 0], hp2[j, 1], hp2[j, 2] = x, y, z
        contacts_into(nodes, radius, table, support, segment, other, pt, op, nm, gp)
        gap_jacobian_into(pt, op, nm, segment, other, ax2, hp2, G2)
        for c in range(m):
            for q in range(Fi.shape[0]):
                jq = Fi[q] // H
                hq = Fi[q] % H
                Ki[c, q, u] = (G2[c, jq, hq] - G[c, jq, hq]) / eps


@_jit
def _solve_kkt(M: np.ndarray, rhs: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """``M x = rhs`` by LU where ``M`` is regular (the solution checked against the system), else
    the least-squares solution of least norm: ``kinematic._kkt_solve``."""
    ok = True
    x = np.empty_like(rhs)
    try:
        x = np.linalg.solve(M, rhs)
    except Exception:  # numba raises a generic error for a singular matrix
        ok = False
    if ok:
        scale = 0.0
        for i in range(rhs.shape[0]):
            scale = max(scale, abs(rhs[i]))
        r = M @ x - rhs
        worst = 0.0
        for i in range(r.shape[0]):
            if not math.isfinite(x[i]):
                ok = False
            worst = max(worst, abs(r[i]))
        if ok and worst <= 1e-9 * scale:
            return x
    # numpy's rcond=None: singular values below eps max(M, N) of the largest count as zero
    return np.linalg.lstsq(M, rhs, rcond=2.220446049250313e-16 * M.shape[0])[0]


@_jit
def _in_set(
    support: np.ndarray, segment: np.ndarray, other: np.ndarray, s: int, q: int, o: int
) -> bool:  # pragma: no cover
    for c in range(segment.shape[0]):
        if support[c] == s and segment[c] == q and other[c] == o:
            return True
    return False


@_jit
def conditions_hold(
    frames: np.ndarray,
    theta: np.ndarray,
    theta_p: np.ndarray,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    lam: np.ndarray,
    free: np.ndarray,
    at_stop: np.ndarray,
    sgn: np.ndarray,
    stop: np.ndarray,
    band: np.ndarray,
    D: np.ndarray,
    Ct: np.ndarray,
    self_separation: float,
    pen_tol: float,
    force_tol: float,
    balance_tol: float,
) -> bool:  # pragma: no cover - compiled
    """Whether every complementarity condition of a pose balanced on a set holds, as
    ``StaticsHinge._complementarity`` checks them, or where it is in doubt False (the Python
    check then decides): no link overlaps a shape or a link far from it along the chain by more
    than ``pen_tol`` (m) outside the set; no force of the set pulls (``lam >= -force_tol``, N); no
    free hinge is past its stop, has turned back past ``theta_p`` against ``sgn``, or slides
    from rest where it has friction; every sticking hinge's friction band (``band``, N m) holds
    ``-(D + Ct)``, and every hinge at its stop is pushed into it. ``free``, ``at_stop`` (n, H)
    bool; ``D`` the springs', gravity's, the payload's and the damping's torques, ``Ct`` the
    contacts', (n, H), N m.
    """
    n = theta.shape[0]
    H = theta.shape[1]
    nq = frames.shape[0] - 1
    # 1. overlaps outside the set: the shapes, then the chain with itself
    for si in range(table.shape[0]):
        for q in range(nq):
            c, _ = shape_min(
                table, si, frames[q, 0, 3], frames[q, 1, 3], frames[q, 2, 3],
                frames[q + 1, 0, 3], frames[q + 1, 1, 3], frames[q + 1, 2, 3],
            )  # fmt: skip
            if c - radius[q] < -pen_tol and not _in_set(support, segment, other, si, q, -1):
                return False
    arc = np.empty(nq + 1)
    arc[0] = 0.0
    for q in range(nq):
        dx = frames[q + 1, 0, 3] - frames[q, 0, 3]
        dy = frames[q + 1, 1, 3] - frames[q, 1, 3]
        dz = frames[q + 1, 2, 3] - frames[q, 2, 3]
        arc[q + 1] = arc[q] + math.sqrt(dx * dx + dy * dy + dz * dz)
    for i in range(nq):
        for j in range(i + 1, nq):
            if arc[j] - arc[i + 1] < self_separation:
                continue
            # the spheres about the chords' middles first
            mx = 0.5 * (
                frames[i, 0, 3] + frames[i + 1, 0, 3] - frames[j, 0, 3] - frames[j + 1, 0, 3]
            )
            my = 0.5 * (
                frames[i, 1, 3] + frames[i + 1, 1, 3] - frames[j, 1, 3] - frames[j + 1, 1, 3]
            )
            mz = 0.5 * (
                frames[i, 2, 3] + frames[i + 1, 2, 3] - frames[j, 2, 3] - frames[j + 1, 2, 3]
            )
            half = 0.5 * (arc[i + 1] - arc[i] + arc[j + 1] - arc[j])
            if math.sqrt(mx * mx + my * my + mz * mz) - half > radius[i] + radius[j]:
                continue
            P = frames[:, :3, 3]
            s_, t_ = _seg_seg_st(P[i], P[i + 1], P[j], P[j + 1])
            wx = P[i, 0] + s_ * (P[i + 1, 0] - P[i, 0]) - P[j, 0] - t_ * (P[j + 1, 0] - P[j, 0])
            wy = P[i, 1] + s_ * (P[i + 1, 1] - P[i, 1]) - P[j, 1] - t_ * (P[j + 1, 1] - P[j, 1])
            wz = P[i, 2] + s_ * (P[i + 1, 2] - P[i, 2]) - P[j, 2] - t_ * (P[j + 1, 2] - P[j, 2])
            d = math.sqrt(wx * wx + wy * wy + wz * wz)
            if d - radius[i] - radius[j] < -pen_tol and not _in_set(
                support, segment, other, -2, j, i
            ):
                return False
    # 2. a force that pulls
    for c in range(lam.shape[0]):
        if lam[c] < -force_tol:
            return False
    for j in range(n):
        for h in range(H):
            th = theta[j, h]
            d_th = th - theta_p[j, h]
            if free[j, h]:
                # 3. past its stop; 4. turned back; 5. slides from rest against friction
                if abs(th) > stop[j, h] + 1e-12:
                    return False
                if sgn[j, h] != 0.0 and d_th * sgn[j, h] < 0.0:
                    return False
                if sgn[j, h] == 0.0 and th != theta_p[j, h] and band[j, h] > 0.0:
                    return False
                continue
            # 6. held by friction, or at its stop
            hold = -(D[j, h] + Ct[j, h])
            b = band[j, h]
            if at_stop[j, h]:
                if d_th != 0.0:
                    f_stop = -(1.0 if d_th > 0 else -1.0) * b
                else:
                    f_stop = min(max(hold, -b), b)
                sign_th = 1.0 if th > 0 else (-1.0 if th < 0 else 0.0)
                if (hold - f_stop) * sign_th > balance_tol:
                    return False
            elif abs(hold) > b + balance_tol:
                return False
    return True


#: what :func:`newton_on_set` returns
NEWTON_CONVERGED, NEWTON_NO_STEP, NEWTON_AT_STOP, NEWTON_LOOSE_ROW, NEWTON_BUDGET = 0, 1, 2, 3, 4
#: ... and where the pose balances and every complementarity condition holds
NEWTON_BALANCED = 5


@_jit
def newton_on_set(
    frames: np.ndarray,
    theta: np.ndarray,
    theta_p: np.ndarray,
    hinge: np.ndarray,
    upper: np.ndarray,
    mass: np.ndarray,
    payload: float,
    g: np.ndarray,
    mu_press: float,
    radius: np.ndarray,
    table: np.ndarray,
    support: np.ndarray,
    segment: np.ndarray,
    other: np.ndarray,
    lam: np.ndarray,
    Fi: np.ndarray,
    sgn: np.ndarray,
    tau_c: np.ndarray,
    damp: np.ndarray,
    dt: float,
    stop: np.ndarray,
    diag: np.ndarray,
    C: np.ndarray,
    mounted: np.ndarray,
    arm: np.ndarray,
    xi: np.ndarray,
    m0: np.ndarray,
    tension_only: bool,
    Ki: np.ndarray,
    th_c: np.ndarray,
    stiff_valid: np.ndarray,
    closed: float,
    balance_tol: float,
    max_step: float,
    halvings: int,
    reuse: float,
    budget: int,
    used: np.ndarray,
    check: bool,
    free_mask: np.ndarray,
    at_stop: np.ndarray,
    self_separation: float,
    pen_tol: float,
    force_tol: float,
) -> tuple:  # pragma: no cover - compiled
    """The Newton iterations of the contact solve (``StaticsHinge._kkt``) on a fixed set of
    contacts and fixed hinge statuses, with its line search, in one call.

    From the pose ``theta`` (``frames`` at it) and the forces ``lam`` of the set's contacts
    (keys ``support, segment, other``), each iteration evaluates the free hinges' torque
    residuals and the set's gaps; it returns :data:`NEWTON_CONVERGED` where both are within the
    tolerances (``0.1 balance_tol``, N m; ``closed``, m). Else it solves the KKT system of the
    Newton step (the gravity Jacobian plus ``diag``, the springs' rates and the damping, plus the
    contacts' geometric stiffness ``lam . Ki``, recomputed into ``Ki`` where ``stiff_valid[0]``
    is 0 or the pose moved more than ``reuse`` rad from ``th_c``), clips it to ``max_step`` rad,
    and halves it up to ``halvings`` times until the merit falls. It stops, leaving the state to
    the Python solve, where no step helps (:data:`NEWTON_NO_STEP`: the pose and the forces as the
    iteration found them), where a step takes a free hinge to its stop (:data:`NEWTON_AT_STOP`:
    the step taken), where a contact's row has no free hinge in it (:data:`NEWTON_LOOSE_ROW`),
    or after ``budget`` iterations (:data:`NEWTON_BUDGET`); ``used[0]`` is the iterations it
    made. Where it converges and ``check``, it checks every complementarity condition
    (:func:`conditions_hold`, with the hinges' statuses ``free_mask`` and ``at_stop``, the
    chain's ``self_separation`` and the tolerances ``pen_tol``, m, and ``force_tol``, N) and
    returns :data:`NEWTON_BALANCED` where they hold. Returns the code and the evaluation at the
    pose it leaves (the work arrays of :func:`_evaluate_set`). The springs' torques come from
    the element's law (:func:`tendrilsim.mechanics.sma._element_kernel.pair_torque_kernel`;
    ``C``, ``mounted``, ``xi``, ``m0`` per spring, ``arm`` per hinge).
    """
    n = theta.shape[0]
    H = theta.shape[1]
    m = segment.shape[0]
    nf = Fi.shape[0]
    I = np.empty(nf, dtype=np.int64)
    Hh = np.empty(nf, dtype=np.int64)
    for q in range(nf):
        I[q] = Fi[q] // H
        Hh[q] = Fi[q] % H

    def work() -> tuple:
        return (
            np.empty((n, H, 3)), np.empty((n, 3)), np.empty((n, H)), np.empty((n, H)),
            np.empty((n, H)), np.empty((n, 3)), np.empty((m, 3)), np.empty((m, 3)),
            np.empty((m, 3)), np.empty(m), np.empty((m, n, H)), np.empty(n * H),
        )  # fmt: skip

    w = work()
    w2 = work()
    RF = np.empty(nf)
    RF2 = np.empty(nf)
    _evaluate_set(
        frames, theta, theta_p, hinge, mass, payload, g, mu_press, radius, table, support,
        segment, other, lam, Fi, sgn, tau_c, damp, dt, C, mounted, arm, xi, m0, tension_only,
        w, RF,
    )  # fmt: skip
    th0 = np.empty_like(theta)
    lam0 = np.empty_like(lam)
    size = nf + m
    for it in range(budget):
        used[0] = it
        G = w[10]
        gap = w[9]
        # a contact that no free hinge can open or close: the Python solve takes it out
        for c in range(m):
            moves = False
            for q in range(nf):
                if abs(G[c, I[q], Hh[q]]) > 1e-14:
                    moves = True
                    break
            if not moves:
                return NEWTON_LOOSE_ROW, w
        worst_t = 0.0
        for q in range(nf):
            worst_t = max(worst_t, abs(RF[q]))
        worst_g = 0.0
        for c in range(m):
            worst_g = max(worst_g, abs(gap[c]))
        if worst_t <= 0.1 * balance_tol and worst_g <= closed:
            if check:
                grav, pay, band_t, G, spring = w[2], w[3], w[4], w[10], w[11]
                D = np.empty((n, H))
                band = np.empty((n, H))
                Ct = np.zeros((n, H))
                for j in range(n):
                    for h in range(H):
                        k = j * H + h
                        D[j, h] = (
                            spring[k] + grav[j, h] + pay[j, h]
                            - damp[j, h] * (theta[j, h] - theta_p[j, h]) / dt
                        )  # fmt: skip
                        band[j, h] = tau_c[j, h] + band_t[j, h]
                        for c in range(m):
                            Ct[j, h] += G[c, j, h] * lam[c]
                if conditions_hold(
                    frames, theta, theta_p, radius, table, support, segment, other, lam,
                    free_mask, at_stop, sgn, stop, band, D, Ct, self_separation, pen_tol,
                    force_tol, balance_tol,
                ):  # fmt: skip
                    return NEWTON_BALANCED, w
            return NEWTON_CONVERGED, w
        # the Newton step
        first = w[5]
        ax = w[0]
        K = gravity_jacobian(I, Hh, first, ax, g, diag)
        if m:
            stale = stiff_valid[0] == 0
            if not stale:
                for j in range(n):
                    for h in range(H):
                        if abs(theta[j, h] - th_c[j, h]) > reuse:
                            stale = True
            if stale:
                _contact_stiffness(frames, w, radius, table, support, segment, other, Fi, H, Ki)
                th_c[:, :] = theta
                stiff_valid[0] = 1
            for q in range(nf):
                for u in range(nf):
                    s = 0.0
                    for c in range(m):
                        s += lam[c] * Ki[c, q, u]
                    K[q, u] += s
        M = np.zeros((size, size))
        rhs = np.empty(size)
        for q in range(nf):
            for u in range(nf):
                M[q, u] = K[q, u]
            rhs[q] = -RF[q]
        gn = np.empty(m)
        for c in range(m):
            nrm = 0.0
            for q in range(nf):
                v = G[c, I[q], Hh[q]]
                M[q, nf + c] = v
                M[nf + c, q] = v
                nrm += v * v
            gn[c] = max(math.sqrt(nrm), 1e-300)
            rhs[nf + c] = -gap[c]
        sol = _solve_kkt(M, rhs)
        kd = 0.0
        for q in range(nf):
            kd = max(kd, abs(K[q, q]))
        kd = max(kd, 1e-300)
        mer0 = _merit(RF, gap, gn, kd)
        th0[:, :] = theta
        lam0[:] = lam
        accepted = False
        alpha = 1.0
        for _ls in range(halvings):
            theta[:, :] = th0
            for q in range(nf):
                s = min(max(sol[q], -max_step), max_step)
                lim = stop[I[q], Hh[q]]
                theta[I[q], Hh[q]] = min(max(th0[I[q], Hh[q]] + alpha * s, -lim), lim)
            for c in range(m):
                lam[c] = lam0[c] + alpha * sol[nf + c]
            hinge_chain_into(frames, 0, theta, hinge, upper)
            _evaluate_set(
                frames, theta, theta_p, hinge, mass, payload, g, mu_press, radius, table,
                support, segment, other, lam, Fi, sgn, tau_c, damp, dt, C, mounted, arm, xi, m0,
                tension_only, w2, RF2,
            )  # fmt: skip
            # a hinge the step takes to its stop, pushed into it: the stop carries it
            for q in range(nf):
                t = theta[I[q], Hh[q]]
                if abs(t) >= stop[I[q], Hh[q]] and RF2[q] * (1.0 if t > 0 else -1.0) > 0.0:
                    RF2[q] = 0.0
            if _merit(RF2, w2[9], gn, kd) <= (1.0 - 1e-4 * alpha) * mer0:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            theta[:, :] = th0
            lam[:] = lam0
            hinge_chain_into(frames, 0, theta, hinge, upper)
            return NEWTON_NO_STEP, w
        w, w2 = w2, w
        RF, RF2 = RF2, RF
        for q in range(nf):
            lim = stop[I[q], Hh[q]]
            if abs(theta[I[q], Hh[q]]) >= lim and abs(th0[I[q], Hh[q]]) < lim:
                used[0] = it + 1
                return NEWTON_AT_STOP, w
    used[0] = budget
    return NEWTON_BUDGET, w
