"""Compiled (numba) kernels of the statics hinge's contact solve.

The statics hinge (:class:`~tendrilsim.robot.engines.StaticsHinge`) evaluates, several times per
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
from tendrilsim.behaviour._dispatch import shape_contact
from tendrilsim.geometry._self import _seg_seg_st

__all__ = [
    "axes_into",
    "contacts_into",
    "gap_jacobian_into",
    "gravity_jacobian",
    "loads_into",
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
