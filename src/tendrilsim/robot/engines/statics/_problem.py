"""One control period's contact problem of the statics, as arrays.

The statics steps the chain by a sequence of convex programs in the hinge turns ``d`` (m free
hinges, rad), each linearised at the current iterate ``theta_k`` (:mod:`._convex`)::

    minimise   1/2 d^T Q d - r^T d + sum_j tau_j |s_j + d_j| + sum_k b_k |u_k + J_k d|
    subject to lower <= d <= upper                                     (stops, trust region)
               gap_i + Gn_i d >= 0                                     (contacts, no friction yet)
               gap_c + Gn_c d >= mu_c |t_c + Gt_c d|                   (contacts with friction)

``r`` is the generalised force at the iterate (springs, gravity, payload, damping; N m), ``Q``
its stiffness made positive definite (N m/rad), ``s`` the hinges' turns since the period's start
(their Coulomb torque ``tau``), ``u_k`` the table-borne masses' displacement in the table's plane
since the period's start (``b_k = mu N_k``, N; ``J_k`` their rate, m/rad), ``Gn`` the gaps'
rates (:func:`~tendrilsim.robot.engines._contact_set.gap_jacobian`), ``Gt`` the contact points'
tangential rates and ``t`` their tangential displacement so far (m). The last line is Anitescu's
relaxation of the Coulomb cone (Anitescu 2006, "Optimization-based simulation of nonsmooth
rigid multibody dynamics"; the convex quasistatic scheme of Pang and Tedrake 2021): its
multipliers are a normal force ``lambda >= 0`` and a friction force ``f`` with
``|f| <= mu lambda``, opposing the slip where it slides; a sliding contact then separates by
``mu |slip|``, the relaxation's departure from Coulomb friction (measured in ``docs/robot.md``).

:class:`ContactProblem` holds these arrays; the functions here build the rows from the chain's
pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tendrilsim.robot.engines._contact_set import ContactSet, _cross, gap_jacobian

__all__ = [
    "ContactProblem",
    "contact_rows",
    "mass_rows",
    "positive_definite",
    "tangent_basis",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ContactProblem:
    """One convex program of the statics (see the module's docstring); ``m`` free hinges,
    ``c`` frictional contacts, ``p`` frictionless contacts, ``q`` table-borne masses.

    Attributes
    ----------
    force : ndarray, shape (m,), N m
        ``r``, the generalised force at the iterate.
    stiffness : ndarray, shape (m, m), N m/rad
        ``Q``, symmetric positive definite.
    lower, upper : ndarray, shape (m,), rad
        Bounds on the turns (the stops and the trust region).
    turned : ndarray, shape (m,), rad
        ``s``, each hinge's turn since the period's start.
    hinge_friction : ndarray, shape (m,), N m
        ``tau``, each hinge's Coulomb torque.
    gap : ndarray, shape (c,), m
        The frictional contacts' gaps.
    normal_rows : ndarray, shape (c, m), m/rad
    tangent_rows : ndarray, shape (c, 2, m), m/rad
    slip : ndarray, shape (c, 2), m
        ``t``, the contact points' tangential displacement since they touched.
    mu : ndarray, shape (c,)
        The contacts' Coulomb coefficients.
    free_gap : ndarray, shape (p,), m
    free_rows : ndarray, shape (p, m), m/rad
        The contacts within reach that do not touch yet (no friction until they do).
    table_bound : ndarray, shape (q,), N
        ``b = mu N``, the table's friction bound on each mass.
    table_rows : ndarray, shape (q, 3, m), m/rad
    table_slip : ndarray, shape (q, 3), m
        ``u``, each mass's displacement in the table's plane since the period's start.
    """

    force: FloatArray
    stiffness: FloatArray
    lower: FloatArray
    upper: FloatArray
    turned: FloatArray
    hinge_friction: FloatArray
    gap: FloatArray
    normal_rows: FloatArray
    tangent_rows: FloatArray
    slip: FloatArray
    mu: FloatArray
    free_gap: FloatArray
    free_rows: FloatArray
    table_bound: FloatArray
    table_rows: FloatArray
    table_slip: FloatArray

    @property
    def size(self) -> int:
        """The number of free hinges, ``m``."""
        return int(self.force.shape[0])


def tangent_basis(normal: FloatArray) -> FloatArray:
    """Two unit tangents orthogonal to each unit normal, shape (c, 2, 3).

    The first is ``normal x e`` with ``e`` the world axis least aligned with the normal
    (normalised), the second ``normal x t1``: a right-handed frame ``(t1, t2, n)``.
    """
    nv = np.asarray(normal, dtype=np.float64).reshape(-1, 3)
    e = np.zeros_like(nv)
    e[np.arange(nv.shape[0]), np.argmin(np.abs(nv), axis=1)] = 1.0
    t1 = _cross(nv, e)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    t2 = _cross(nv, t1)
    return np.stack((t1, t2), axis=1)


def contact_rows(
    cs: ContactSet, radius: FloatArray, axes: FloatArray, points: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The gap rows, the tangential rows and the contact points of a set of contacts.

    Parameters
    ----------
    cs : ContactSet
        ``c`` contacts (:func:`~tendrilsim.robot.engines._contact_set.find_contacts`).
    radius : ndarray, shape (2 n,), m
        The links' radii.
    axes : ndarray, shape (n, H, 3)
        Unit hinge axes.
    points : ndarray, shape (n, 3), m
        Hinge points.

    Returns
    -------
    normal_rows : ndarray, shape (c, n H), m/rad
        The gaps' rates (also the torque of a unit normal force about each hinge, N m/N).
    tangent_rows : ndarray, shape (c, 2, n H), m/rad
        The rates of the contact point on the link, relative to the other body's, along the
        two tangents (also the torques of unit friction forces at that point).
    tangents : ndarray, shape (c, 2, 3)
        :func:`tangent_basis` of the normals.
    point : ndarray, shape (c, 3), m
        The contact point on the link's surface.
    other_point : ndarray, shape (c, 3), m
        On the other body's surface (the shape's, or the other link's).
    """
    c = len(cs)
    nh = axes.shape[0] * axes.shape[1]
    if c == 0:
        z3 = np.zeros((0, 3))
        return np.zeros((0, nh)), np.zeros((0, 2, nh)), np.zeros((0, 2, 3)), z3, z3
    gn = gap_jacobian(cs, axes, points).reshape(c, nh)
    tb = tangent_basis(cs.normal)
    seg = cs.segment
    own = cs.other >= 0
    surf = cs.point - radius[seg][:, None] * cs.normal
    other = cs.other_point.copy()
    if np.any(own):
        other[own] = cs.other_point[own] + radius[cs.other[own]][:, None] * cs.normal[own]
    rows = np.empty((c, 2, nh))
    for k in range(2):
        ts = ContactSet(cs.support, seg, cs.other, surf, other, np.ascontiguousarray(tb[:, k]),
                        cs.gap)  # fmt: skip
        rows[:, k] = gap_jacobian(ts, axes, points).reshape(c, nh)
    return gn, rows, tb, surf, other


def mass_rows(
    masses: FloatArray, segment: NDArray[np.int64], axes: FloatArray, points: FloatArray
) -> FloatArray:
    """The rates of point masses' positions per radian of every hinge, shape (q, 3, n H), m/rad.

    Hinge ``(j, h)`` turns the points of segments ``2 j + 1`` on about its axis ``a`` through its
    point ``p``: the column is ``a x (r - p)``.

    Parameters
    ----------
    masses : ndarray, shape (q, 3), m
        The points.
    segment : ndarray of int, shape (q,)
        The segment each point is on.
    axes : ndarray, shape (n, H, 3)
    points : ndarray, shape (n, 3), m
    """
    n, H = axes.shape[0], axes.shape[1]
    rel = masses[:, None, :] - points[None, :, :]  # (q, n, 3)
    col = _cross(axes[None, :, :, :], rel[:, :, None, :])  # (q, n, H, 3)
    first = 2 * np.arange(n) + 1
    mask = segment[:, None] >= first[None, :]
    col = np.where(mask[:, :, None, None], col, 0.0)
    return np.ascontiguousarray(np.moveaxis(col.reshape(-1, n * H, 3), 2, 1))


def positive_definite(K: FloatArray, floor: float) -> FloatArray:
    """``K`` symmetrised, its eigenvalues raised to at least ``floor`` (N m/rad): the convex
    model of a stiffness that gravity makes indefinite (an inverted pendulum)."""
    S = 0.5 * (K + K.T)
    w, V = np.linalg.eigh(S)
    if w.size == 0 or float(w.min()) >= floor:
        return np.asarray(S)
    return np.asarray((V * np.maximum(w, floor)) @ V.T)
