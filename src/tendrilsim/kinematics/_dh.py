"""Denavit-Hartenberg equivalent of a constant-curvature section (paper Table 1, Eq. 5-8).

Each section is the rigid chain universal joint - prismatic joint - universal joint of the paper's
Fig. 6, written as seven DH rows in the standard convention
``A_j = Rz(theta_j) Tz(d_j) Tx(a_j) Rx(alpha_j)``; rows are ``(a, alpha, d, theta)``:

====  ===  ============  ====  =================
row   a    alpha         d     theta
====  ===  ============  ====  =================
0     0    +-pi/2 (*)    0     0            (fixed)
1     0    pi/2          0     theta1
2     0    pi/2          0     theta2 + pi/2
3     0    -pi/2         d3    0
4     0    -pi/2         0     theta3 + pi/2
5     0    0             0     theta4
6     0    -pi/2         0     0            (fixed)
====  ===  ============  ====  =================

(*) ``variant="paper"``: ``+pi/2`` as printed; the product then equals the paper's corrected
Eq. (9), a section bending toward ``phi + pi``, with (``h = k l / 2``)
``theta1 = atan2(cos h, -sin h cos phi)``, ``theta2 = asin(sin h sin phi)``, ``d3 = l sinc(h)``,
``theta3 = theta2 + pi``, ``theta4 = theta1 + pi``.
``variant="wj"``: ``-pi/2``; the product equals :func:`section_transform` (bending toward
``phi``) with ``theta1 = atan2(-cos h, sin h cos phi)``, ``theta3 = theta2``,
``theta4 = -theta1``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._validation import check_finite, check_nonnegative

__all__ = ["DH_VARIANTS", "dh_from_arc", "dh_from_arcs", "dh_table", "dh_transform"]

DH_VARIANTS = ("paper", "wj")
Variant = Literal["paper", "wj"]


def _check_variant(variant: str) -> None:
    if variant not in DH_VARIANTS:
        raise ValueError(f"variant must be one of {DH_VARIANTS}, got {variant!r}")


def dh_from_arc(
    curvature: float, length: float, phi: float, variant: Variant = "paper"
) -> NDArray[np.float64]:
    """Joint values of the section's rigid-chain equivalent (paper Eq. 8, corrected).

    Parameters
    ----------
    curvature : float
        1/m.
    length : float
        m, ``>= 0``.
    phi : float
        rad.
    variant : {"paper", "wj"}
        ``"paper"``: Table 1 as printed (product == :func:`paper_section_transform`);
        ``"wj"``: first fixed row's alpha flipped (product == :func:`section_transform`).

    Returns
    -------
    q : ndarray, shape (5,)
        ``theta1, theta2, d3, theta3, theta4`` (rad, rad, m, rad, rad).
    """
    _check_variant(variant)
    k = float(check_finite(curvature, "curvature"))
    l = float(check_nonnegative(length, "length"))
    p = float(check_finite(phi, "phi"))
    h = 0.5 * k * l
    sh, ch = np.sin(h), np.cos(h)
    d3 = l * (sh / h if h != 0.0 else 1.0)
    theta2 = float(np.arcsin(np.clip(sh * np.sin(p), -1.0, 1.0)))
    if variant == "paper":
        theta1 = float(np.arctan2(ch, -sh * np.cos(p)))
        return np.array([theta1, theta2, d3, theta2 + np.pi, theta1 + np.pi])
    theta1 = float(np.arctan2(-ch, sh * np.cos(p)))
    return np.array([theta1, theta2, d3, theta2, -theta1])


def dh_from_arcs(
    curvature: ArrayLike, length: ArrayLike, phi: ArrayLike, variant: Variant = "paper"
) -> NDArray[np.float64]:
    """:func:`dh_from_arc` of many sections at once.

    Parameters
    ----------
    curvature, length, phi : array-like, shape (n,) or scalar
        1/m, m (``>= 0``), rad; broadcast to one shape.
    variant : {"paper", "wj"}

    Returns
    -------
    q : ndarray, shape (n, 5)
        Per section ``theta1, theta2, d3, theta3, theta4`` (rad, rad, m, rad, rad).
    """
    from tendrilsim.kinematics._constant_curvature import _broadcast

    _check_variant(variant)
    k, l, p = _broadcast(curvature, length, phi)
    if k.ndim > 1:
        raise ValueError(f"curvature, length and phi must be 1-d, got shape {k.shape}")
    k, l, p = (np.atleast_1d(a).astype(np.float64) for a in (k, l, p))
    h = 0.5 * k * l
    sh, ch = np.sin(h), np.cos(h)
    safe = np.where(h == 0.0, 1.0, h)
    d3 = l * np.where(h == 0.0, 1.0, sh / safe)
    theta2 = np.arcsin(np.clip(sh * np.sin(p), -1.0, 1.0))
    if variant == "paper":
        theta1 = np.arctan2(ch, -sh * np.cos(p))
        return np.stack([theta1, theta2, d3, theta2 + np.pi, theta1 + np.pi], axis=1)
    theta1 = np.arctan2(-ch, sh * np.cos(p))
    return np.stack([theta1, theta2, d3, theta2, -theta1], axis=1)


def dh_rows_from_joints(q: ArrayLike, variant: Variant = "paper") -> NDArray[np.float64]:
    """DH table (7, 4) of one section from joints ``q = (theta1, theta2, d3, theta3, theta4)``."""
    _check_variant(variant)
    t1, t2, d3, t3, t4 = check_finite(q, "q").reshape(5)
    a0 = np.pi / 2 if variant == "paper" else -np.pi / 2
    hp = np.pi / 2
    return np.array(
        [
            [0.0, a0, 0.0, 0.0],
            [0.0, hp, 0.0, t1],
            [0.0, hp, 0.0, t2 + hp],
            [0.0, -hp, d3, 0.0],
            [0.0, -hp, 0.0, t3 + hp],
            [0.0, 0.0, 0.0, t4],
            [0.0, -hp, 0.0, 0.0],
        ]
    )


def dh_table(
    curvature: float, length: float, phi: float, variant: Variant = "paper"
) -> NDArray[np.float64]:
    """The seven DH rows of paper Table 1 for one section.

    Parameters
    ----------
    curvature, length, phi : float
        The arc (1/m, m, rad).
    variant : {"paper", "wj"}
        See :func:`dh_from_arc`.

    Returns
    -------
    table : ndarray, shape (7, 4)
        Rows ``(a, alpha, d, theta)`` in m and rad, standard DH convention.
    """
    return dh_rows_from_joints(dh_from_arc(curvature, length, phi, variant), variant)


def dh_transform(table: ArrayLike) -> NDArray[np.float64]:
    """Product of DH rows in the standard convention ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``.

    Parameters
    ----------
    table : array-like, shape (m, 4)
        Rows ``(a, alpha, d, theta)``.

    Returns
    -------
    T : ndarray, shape (4, 4)
    """
    rows = check_finite(table, "table")
    if rows.ndim != 2 or rows.shape[1] != 4:
        raise ValueError(
            f"table must have shape (m, 4) with rows (a, alpha, d, theta), got {rows.shape}"
        )
    T = np.eye(4)
    for a, alpha, d, theta in rows:
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(alpha), np.sin(alpha)
        A = np.array(
            [
                [ct, -st * ca, st * sa, a * ct],
                [st, ct * ca, -ct * sa, a * st],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        T = T @ A
    return T
