"""The contacts of a module chain with its shapes and with itself, and their hinge Jacobian.

A contact is a pair of bodies within a tolerance: a link (segment ``q``, a capsule of radius
``r_q`` about the segment) and a shape, or two links of the chain far apart along it. Its gap
is the distance between the segment's axis and the shape (or the other segment's axis) less the
radii; its normal points from the shape (or the earlier link) toward link ``q``. A normal force
``lambda >= 0`` pushes link ``q`` along the normal (and, for a self contact, the earlier link
the other way).

About hinge ``(j, h)`` (unit axis ``a``, point ``p``), which turns every segment from ``2 j + 1``
on, the gap's rate per unit hinge angle and the contact force's torque per newton are the same
number (the principle of virtual work)::

    G[i, j, h] = a . ((c - p) x n)     (c: the contact point on segment q, q >= 2 j + 1)

minus the same of the earlier link's point for a self contact (a hinge that turns both links
turns them together, and their gap does not change). The statics hinge
(:class:`~.kinematic.StaticsHinge`) solves the hinges and the contact forces
together with it: ``torque_contact = G^T lambda``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tendrilsim import _jit
from tendrilsim.geometry import chain_close_pairs, chain_self_distance, segment_pairs_closest
from tendrilsim.robot.engines._kernels import (
    contacts_into,
    gap_jacobian_into,
    shape_contacts_within,
)

__all__ = ["ContactSet", "contacts_at", "find_contacts", "gap_jacobian"]

FloatArray = NDArray[np.float64]

#: ``support`` of a contact of the chain with itself
SELF = -2


def compiled() -> bool:
    """Whether the kernels of :mod:`tendrilsim.robot.engines._kernels` are compiled (they are
    then used; interpreted, the NumPy formulations here are faster)."""
    return not _jit.interpreting()


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a x b`` over the last axis, broadcast (faster than ``np.cross`` for small arrays)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


@dataclass(frozen=True)
class ContactSet:
    """Contacts of the chain, ``m`` of them.

    Attributes
    ----------
    support : ndarray of int, shape (m,)
        Index of the shape, or :data:`SELF` (-2) for the chain itself.
    segment : ndarray of int, shape (m,)
        The link the force pushes along ``normal`` (basal of module j = 2 j, upper = 2 j + 1).
    other : ndarray of int, shape (m,)
        The earlier link of a self contact (pushed the other way), -1 for a shape.
    point : ndarray, shape (m, 3), m
        The contact's point on ``segment``'s axis.
    other_point : ndarray, shape (m, 3), m
        Its point on the other body: on ``other``'s axis (self) or on the shape's surface.
    normal : ndarray, shape (m, 3)
        Unit, from the shape (or ``other``) toward ``segment``.
    gap : ndarray, shape (m,), m
        Distance between the bodies' surfaces; negative: they overlap.
    """

    support: NDArray[np.int64]
    segment: NDArray[np.int64]
    other: NDArray[np.int64]
    point: FloatArray
    other_point: FloatArray
    normal: FloatArray
    gap: FloatArray

    def __len__(self) -> int:
        return int(self.segment.shape[0])

    @property
    def keys(self) -> list[tuple[int, int, int]]:
        """``(support, segment, other)`` of each contact: what names it from step to step."""
        cached = self.__dict__.get("_keys")
        if cached is None:
            cached = list(
                zip(self.support.tolist(), self.segment.tolist(), self.other.tolist(), strict=True)
            )
            object.__setattr__(self, "_keys", cached)
        return cached


def find_contacts(
    frames: FloatArray,
    radius: FloatArray,
    shapes: Sequence[object],
    self_separation: float | None,
    within: float,
    table: FloatArray | None = None,
) -> ContactSet:
    """Every contact of the chain whose gap is at most ``within``.

    Parameters
    ----------
    frames : ndarray, shape (2 n + 1, 4, 4)
        The chain's frames (segment ``q`` from ``frames[q]`` to ``frames[q + 1]``).
    radius : ndarray, shape (2 n,), m
        Each link's radius.
    shapes : sequence of Shape
        The scenario's solids (their ``closest_points``).
    self_separation : float or None
        Links at least this far apart along the chain may touch each other, m; None: no self
        contact.
    within : float
        Largest gap returned, m.
    table : ndarray, optional
        The shapes' compiled table (:func:`tendrilsim.shapes.shape_table`, in the order of
        ``shapes``): where given and the kernels are compiled, the shapes are asked in one
        kernel call (:func:`~tendrilsim.robot.engines._kernels.shape_contacts_within`).

    Returns
    -------
    ContactSet
    """
    pts = frames[:, :3, 3]
    p0, p1 = pts[:-1], pts[1:]
    m = p0.shape[0]
    support: list[NDArray[np.int64]] = []
    seg: list[NDArray[np.int64]] = []
    other: list[NDArray[np.int64]] = []
    point: list[FloatArray] = []
    opoint: list[FloatArray] = []
    normal: list[FloatArray] = []
    gap: list[FloatArray] = []
    if table is not None and compiled() and len(shapes):
        size = m * table.shape[0]
        sup_k = np.empty(size, dtype=np.int64)
        seg_k = np.empty(size, dtype=np.int64)
        pt_k, op_k, nm_k = np.empty((size, 3)), np.empty((size, 3)), np.empty((size, 3))
        gap_k = np.empty(size)
        nodes = np.ascontiguousarray(pts)
        k = shape_contacts_within(
            nodes, radius, table, within, sup_k, seg_k, pt_k, op_k, nm_k, gap_k
        )
        if k:
            support.append(sup_k[:k])
            seg.append(seg_k[:k])
            other.append(np.full(k, -1, dtype=np.int64))
            point.append(pt_k[:k])
            opoint.append(op_k[:k])
            normal.append(nm_k[:k])
            gap.append(gap_k[:k])
        shapes = ()  # asked
    for si, shape in enumerate(shapes):
        cp = shape.closest_points(p0, p1)  # type: ignore[attr-defined]
        g = np.asarray(cp.clearance) - radius
        q = np.nonzero(g <= within)[0]
        if q.size == 0:
            continue
        support.append(np.full(q.size, si, dtype=np.int64))
        seg.append(q.astype(np.int64))
        other.append(np.full(q.size, -1, dtype=np.int64))
        point.append(np.asarray(cp.on_segment)[q])
        opoint.append(np.asarray(cp.on_surface)[q])
        normal.append(np.asarray(cp.normal)[q])
        gap.append(g[q])
    if self_separation is not None and m > 2:
        reach = 2.0 * float(radius.max()) + within
        d_min, _, _ = chain_self_distance(pts, self_separation, reach)
        pairs = np.zeros((0, 2), dtype=np.int64)
        if d_min <= reach:
            pairs, d, near_i, near_j = chain_close_pairs(pts, self_separation, radius + within)
        if pairs.shape[0]:
            i, j = pairs[:, 0], pairs[:, 1]
            diff = near_j - near_i
            nn = np.linalg.norm(diff, axis=1)
            ok = nn > 1e-15  # axes that cross have no normal: not a contact the solver can use
            nrm = diff[ok] / nn[ok, None]
            support.append(np.full(int(ok.sum()), SELF, dtype=np.int64))
            seg.append(j[ok].astype(np.int64))
            other.append(i[ok].astype(np.int64))
            point.append(near_j[ok])
            opoint.append(near_i[ok])
            normal.append(nrm)
            gap.append(d[ok] - radius[i[ok]] - radius[j[ok]])
    if not seg:
        z3 = np.zeros((0, 3))
        zi = np.zeros(0, dtype=np.int64)
        return ContactSet(zi, zi, zi, z3, z3, z3, np.zeros(0))
    return ContactSet(
        support=np.concatenate(support),
        segment=np.concatenate(seg),
        other=np.concatenate(other),
        point=np.concatenate(point),
        other_point=np.concatenate(opoint),
        normal=np.concatenate(normal),
        gap=np.concatenate(gap),
    )


def gap_jacobian(cs: ContactSet, axes: FloatArray, points: FloatArray) -> FloatArray:
    """``G[..., i, j, h]``: gap rate of contact ``i`` per radian of hinge ``(j, h)``, m/rad; also
    the torque of its unit normal force about the hinge, N m/N.

    Parameters
    ----------
    cs : ContactSet
        Arrays of shape (m[, 3]), or (k, m[, 3]) for ``k`` poses (:func:`contacts_at`).
    axes : ndarray, shape ([k,] n, H, 3)
        Unit hinge axes.
    points : ndarray, shape ([k,] n, 3), m
        Hinge points.

    Returns
    -------
    ndarray, shape ([k,] m, n, H)
    """
    if compiled():
        lead = cs.normal.shape[:-2]
        m = cs.normal.shape[-2]
        out = np.empty((*lead, m, points.shape[-2], axes.shape[-2]))
        if not lead:
            gap_jacobian_into(
                cs.point, cs.other_point, cs.normal, cs.segment, cs.other, axes, points, out
            )
            return out
        ax_k = np.broadcast_to(axes, (*lead, *axes.shape[-3:]))
        hp_k = np.broadcast_to(points, (*lead, *points.shape[-2:]))
        for i in range(lead[0]):
            gap_jacobian_into(
                cs.point[i], cs.other_point[i], cs.normal[i],
                np.ascontiguousarray(cs.segment[i]), np.ascontiguousarray(cs.other[i]),
                np.ascontiguousarray(ax_k[i]), np.ascontiguousarray(hp_k[i]), out[i],
            )  # fmt: skip
        return out
    return _gap_jacobian_numpy(cs, axes, points)


def _gap_jacobian_numpy(cs: ContactSet, axes: FloatArray, points: FloatArray) -> FloatArray:
    """:func:`gap_jacobian` in NumPy (the kernel's reference; used where kernels are
    interpreted)."""
    n = points.shape[-2]
    first = 2 * np.arange(n) + 1  # hinge j turns segments 2 j + 1 and later

    def part(c: FloatArray, seg: NDArray[np.int64]) -> FloatArray:
        # a . ((c - p) x nrm) = a . (c x nrm) - a . (p x nrm)
        nrm = cs.normal
        cxn = _cross(c, nrm)  # ([k,] m, 3)
        pxn = _cross(points[..., None, :, :], nrm[..., :, None, :])  # ([k,] m, n, 3)
        val = np.einsum("...jhk,...ik->...ijh", axes, cxn) - np.einsum(
            "...jhk,...ijk->...ijh", axes, pxn
        )
        mask = seg[..., :, None] >= first
        return np.where(mask[..., None], val, 0.0)

    G = part(cs.point, cs.segment)
    own = cs.other >= 0
    if np.any(own):
        G = G - np.where(own[..., None, None], part(cs.other_point, cs.other), 0.0)
    return G


def contacts_at(
    nodes: FloatArray,
    radius: FloatArray,
    shapes: Sequence[object],
    support: NDArray[np.int64],
    segment: NDArray[np.int64],
    other: NDArray[np.int64],
    table: FloatArray | None = None,
) -> ContactSet:
    """The given contacts (by their keys) of several poses of the chain at once.

    Parameters
    ----------
    nodes : ndarray, shape (k, 2 n + 1, 3), m
        The chain's node positions in ``k`` poses.
    radius : ndarray, shape (2 n,), m
    shapes : sequence of Shape
    support, segment, other : ndarray of int, shape (m,)
        The contacts' keys (:attr:`ContactSet.keys`).
    table : ndarray, optional
        The shapes' compiled table: where given and the kernels are compiled, each pose is one
        kernel call (:func:`~tendrilsim.robot.engines._kernels.contacts_into`).

    Returns
    -------
    ContactSet
        Its arrays of shape (k, m[, 3]): each contact in each pose.
    """
    k = nodes.shape[0]
    m = segment.shape[0]
    point = np.zeros((k, m, 3))
    opoint = np.zeros((k, m, 3))
    normal = np.zeros((k, m, 3))
    gap = np.zeros((k, m))
    if table is not None and compiled():
        sup_c = np.ascontiguousarray(support, dtype=np.int64)
        seg_c = np.ascontiguousarray(segment, dtype=np.int64)
        oth_c = np.ascontiguousarray(other, dtype=np.int64)
        for p in range(k):
            contacts_into(
                np.ascontiguousarray(nodes[p]), radius, table, sup_c, seg_c, oth_c,
                point[p], opoint[p], normal[p], gap[p],
            )  # fmt: skip
    else:
        _contacts_numpy(nodes, radius, shapes, support, segment, other, point, opoint, normal, gap)
    rep = np.broadcast_to
    return ContactSet(
        support=rep(support, (k, m)), segment=rep(segment, (k, m)), other=rep(other, (k, m)),
        point=point, other_point=opoint, normal=normal, gap=gap,
    )  # fmt: skip


def _contacts_numpy(
    nodes: FloatArray,
    radius: FloatArray,
    shapes: Sequence[object],
    support: NDArray[np.int64],
    segment: NDArray[np.int64],
    other: NDArray[np.int64],
    point: FloatArray,
    opoint: FloatArray,
    normal: FloatArray,
    gap: FloatArray,
) -> None:
    """:func:`contacts_at`'s arrays written with the shapes' own ``closest_points`` (NumPy)."""
    k = nodes.shape[0]
    for si, shape in enumerate(shapes):
        sel = np.nonzero(support == si)[0]
        if sel.size == 0:
            continue
        q = segment[sel]
        cp = shape.closest_points(  # type: ignore[attr-defined]
            nodes[:, q].reshape(-1, 3), nodes[:, q + 1].reshape(-1, 3)
        )
        point[:, sel] = np.asarray(cp.on_segment).reshape(k, sel.size, 3)
        opoint[:, sel] = np.asarray(cp.on_surface).reshape(k, sel.size, 3)
        normal[:, sel] = np.asarray(cp.normal).reshape(k, sel.size, 3)
        gap[:, sel] = np.asarray(cp.clearance).reshape(k, sel.size) - radius[q][None, :]
    sel = np.nonzero(support == SELF)[0]
    if sel.size:
        i, j = other[sel], segment[sel]
        d, near_i, near_j = segment_pairs_closest(
            nodes[:, i].reshape(-1, 3), nodes[:, i + 1].reshape(-1, 3),
            nodes[:, j].reshape(-1, 3), nodes[:, j + 1].reshape(-1, 3),
        )  # fmt: skip
        diff = (near_j - near_i).reshape(k, sel.size, 3)
        nn = np.maximum(np.linalg.norm(diff, axis=2), 1e-300)
        point[:, sel] = near_j.reshape(k, sel.size, 3)
        opoint[:, sel] = near_i.reshape(k, sel.size, 3)
        normal[:, sel] = diff / nn[..., None]
        gap[:, sel] = d.reshape(k, sel.size) - (radius[i] + radius[j])[None, :]
