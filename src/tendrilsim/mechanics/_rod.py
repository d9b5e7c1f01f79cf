"""A discretised elastic rod in quasi-static balance: a climbing stem under weight, pulls, contact.

The rod is a chain of points ``x_0 .. x_N`` (m), clamped at ``x_0`` along ``base_direction``,
with rest segment lengths ``l_i``. Its potential energy (J) is

.. math::

    E = \\sum_i \\frac{EA}{2 l_i} (|e_i| - l_i)^2
      + \\sum_j \\frac{EI}{\\bar l_j} (1 - t_{j-1} \\cdot t_j)
      - \\sum_i f_i \\cdot x_i
      + \\sum_k U_k(|x_{n_k} - a_k|)
      + \\sum_{i, s} \\frac{k_c}{2} \\max(0, r - c_{i s})^2

with ``e_i = x_{i+1} - x_i``, ``t_i = e_i / |e_i|``, ``t_{-1}`` the clamp's direction,
``\\bar l_j = (l_{j-1} + l_j) / 2`` (``l_{-1} = l_0``): stretching (nearly inextensible: ``EA``
is the section's), bending (``EI (1 - cos theta) / l`` is ``EI kappa^2 l / 2`` for small
angles), the weight ``f_i`` lumped at the points, springs ``U_k`` from rod points to fixed
anchors (they only pull: ``K (d - L)`` for ``d > L``, at most ``F_max``), and a penalty on each
segment's clearance ``c`` to every solid (the segment-solid queries of
:mod:`tendrilsim.geometry`) below the rod's radius ``r``.

:func:`solve_rod` finds a minimum by Newton's method on the exact gradient and the exact
banded Hessian (the contacts' without the turning of the normal, which scales with the
penetration), with a backtracking line search; the contacts are an active set (held while
they push, taken when a segment enters a solid). A balance is reported ``stable`` only where
the Hessian at it is positive definite (its Cholesky factor exists without damping). The contact
stiffness is raised until no segment goes deeper than ``tolerance`` into a solid.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["RodSolution", "RodSpring", "cantilever_tip_deflection", "solve_rod"]

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class RodSpring:
    """A spring from rod point ``index`` to the fixed ``anchor`` (m) that only pulls.

    Its force is ``min(K (d - L), F_max)`` toward the anchor for a distance ``d > L`` (N), 0
    otherwise (``stiffness`` ``K`` N/m, ``rest_length`` ``L`` m, ``force_limit`` ``F_max`` N).
    """

    index: int
    anchor: tuple[float, float, float]
    rest_length: float
    stiffness: float
    force_limit: float = math.inf

    def force(self, d: float) -> float:
        """The spring's tension at distance ``d`` (m), N."""
        return min(self.stiffness * max(d - self.rest_length, 0.0), self.force_limit)


@dataclass
class RodSolution:
    """A balance of the rod (SI).

    Attributes
    ----------
    points : ndarray, shape (N + 1, 3)
        The rod's points, m (``points[0]`` the clamp).
    converged : bool
        The gradient (the out-of-balance force) fell below the tolerance.
    stable : bool
        The Hessian at the balance is positive definite (a minimum, not a saddle).
    iterations : int
        Newton iterations.
    residual : float
        Largest out-of-balance force on a point, N.
    spring_forces : ndarray, shape (S,)
        Each spring's tension, N.
    penetration : float
        Deepest a segment goes into a solid, m (0: none).
    contact_force : ndarray, shape (N, 3)
        The solids' push on each segment, N.
    contacts : list of ndarray of bool, shape (N,) each
        The segments held against each solid.
    """

    points: F64
    converged: bool
    stable: bool
    iterations: int
    residual: float
    spring_forces: F64
    penetration: float
    contact_force: F64 = field(default_factory=lambda: np.zeros((0, 3)))
    contacts: list[NDArray[np.bool_]] = field(default_factory=list)


class _Rod:
    def __init__(
        self,
        rest: F64,
        base: F64,
        direction: F64,
        EI: float,
        EA: float,
        load: F64,
        springs: Sequence[RodSpring],
        solids: Sequence[Any],
        radius: float,
    ) -> None:
        self.l = rest
        self.N = rest.shape[0]
        self.base = base
        self.t0 = direction / np.linalg.norm(direction)
        self.EI, self.EA = EI, EA
        lbar = 0.5 * (np.concatenate([[0.0], rest[:-1]]) + rest)  # the clamp: half a segment
        self.kb = EI / lbar  # (N,) joint j between t_{j-1} and t_j
        self.ks = EA / rest
        # the load lumped at the points 1..N: half of each adjacent segment
        w = np.zeros(self.N + 1)
        w[:-1] += 0.5 * rest
        w[1:] += 0.5 * rest
        self.f = w[1:, None] * load[None, :]  # (N, 3), point 0 is clamped
        self.springs = list(springs)
        self.solids = list(solids)
        self.radius = radius
        self.kc = 0.0
        self.eps = 0.0  # a contact is taken or released beyond this penetration (m)
        self.active = [np.zeros(self.N, dtype=bool) for _ in self.solids]
        self.held: list[tuple[Any, NDArray[np.bool_]]] = []  # the solids with held contacts

    def points(self, X: F64) -> F64:
        P = np.empty((self.N + 1, 3))
        P[0] = self.base
        P[1:] = X.reshape(self.N, 3)
        return P

    def energy_grad(
        self, X: F64, want_energy: bool = True, stretch: bool = True
    ) -> tuple[float, F64]:
        P = self.points(X)
        e = np.diff(P, axis=0)  # (N, 3)
        L = np.linalg.norm(e, axis=1)
        t = e / L[:, None]
        tp = np.vstack([self.t0, t[:-1]])  # t_{j-1}
        cos = np.einsum("ij,ij->i", tp, t)
        E = 0.0
        if want_energy:
            E = float(np.sum(0.5 * self.ks * (L - self.l) ** 2) + np.sum(self.kb * (1.0 - cos)))
            E -= float(np.sum(self.f * P[1:]))
        # dE/de_i: stretch, and bending with both joints i (t_{i-1}, t_i) and i + 1 (t_i, t_{i+1})
        ge = (self.ks * (L - self.l))[:, None] * t if stretch else np.zeros_like(t)
        # joint j: d(-kb cos)/dt_j = -kb t_{j-1}, d/dt_{j-1} = -kb t_j
        dt = -self.kb[:, None] * tp  # on t_j from joint j
        dt[:-1] += -self.kb[1:, None] * t[1:]  # on t_j from joint j + 1
        ge += (dt - np.einsum("ij,ij->i", dt, t)[:, None] * t) / L[:, None]
        G = np.zeros((self.N + 1, 3))
        G[1:] += ge
        G[:-1] -= ge
        G[1:] -= self.f
        for sp in self.springs if stretch else ():
            r = P[sp.index] - np.asarray(sp.anchor)
            d = float(np.linalg.norm(r))
            s = d - sp.rest_length
            if s <= 0.0 or d == 0.0:
                continue
            se = min(s, sp.force_limit / sp.stiffness)
            if want_energy:
                E += 0.5 * sp.stiffness * se * se + sp.force_limit * (s - se) * (s > se)
            G[sp.index] += sp.force(d) * r / d
        for solid, mask in self.held:
            a, b = P[:-1][mask], P[1:][mask]
            cp = solid.closest_points(a, b)
            pen = self.radius - cp.clearance  # either sign: the contact is held while active
            if want_energy:
                E += float(0.5 * self.kc * np.sum(pen**2))
            fn = (self.kc * pen)[:, None] * cp.normal  # the solid's push on each segment
            G[:-1][mask] -= (1.0 - cp.t)[:, None] * fn
            G[1:][mask] -= cp.t[:, None] * fn
        return E, G[1:].ravel()

    def contact(self, P: F64) -> tuple[float, F64, list[NDArray[np.bool_]]]:
        """The deepest penetration (m), the push on each segment (N, shape (N, 3)) and the
        contacts a next round holds: the segments in a solid, and the held ones it still
        pushes (not pulls)."""
        deepest, push, nxt = 0.0, np.zeros((self.N, 3)), []
        a, b = P[:-1], P[1:]
        for solid, mask in zip(self.solids, self.active, strict=True):
            if mask.any():
                cp = solid.closest_points(a, b)
                pen = self.radius - cp.clearance
                push[mask] += (self.kc * pen[mask])[:, None] * cp.normal[mask]
            else:
                pen = self.radius - solid.clearance(a, b)
            deepest = max(deepest, float(np.max(pen, initial=0.0)))
            nxt.append((pen > self.eps) | (mask & (pen >= -self.eps)))
        self.held = [(sd, m) for sd, m in zip(self.solids, nxt, strict=True) if m.any()]
        return deepest, push, nxt

    def hessian_exact(self, X: F64) -> F64:
        """The Hessian in upper banded form (9, 3N), assembled from its parts: stretching,
        bending (exact), springs (exact) and the held contacts (``k_c w w^T n n^T``, the
        normal's turning left out: it scales with the penetration)."""
        P = self.points(X)
        N = self.N
        e = np.diff(P, axis=0)
        L = np.linalg.norm(e, axis=1)
        t = e / L[:, None]
        eye = np.eye(3)
        tt = t[:, :, None] * t[:, None, :]
        Pt = eye - tt  # (N, 3, 3) projections
        H = np.zeros((N + 1, 3, N + 1, 3))
        # edge-diagonal blocks: stretching, and each joint's own-edge bending terms
        Bd = self.ks[:, None, None] * (tt + (1.0 - self.l / L)[:, None, None] * Pt)
        tp = np.vstack([self.t0, t[:-1]])  # t_{j-1} at joint j
        c = np.einsum("ij,ij->i", tp, t)
        # joint j, the edge j side (tb = t_j, the other ta = t_{j-1}): kb / Lb^2 (c Pb + tb v^T
        # + v tb^T), v = Pb ta
        v = np.einsum("ijk,ik->ij", Pt, tp)
        Bd += (self.kb / L**2)[:, None, None] * (
            c[:, None, None] * Pt + t[:, :, None] * v[:, None, :] + v[:, :, None] * t[:, None, :]
        )
        # joint j + 1, the edge j side (ta = t_j, tb = t_{j+1})
        if N > 1:
            ta, tb, La = t[:-1], t[1:], L[:-1]
            cc = c[1:]
            w = np.einsum("ijk,ik->ij", Pt[:-1], tb)
            Bd[:-1] += (self.kb[1:] / La**2)[:, None, None] * (
                cc[:, None, None] * Pt[:-1]
                + ta[:, :, None] * w[:, None, :]
                + w[:, :, None] * ta[:, None, :]
            )
            # off-diagonal (edge j, edge j + 1) blocks of joint j + 1: -kb Pa Pb / (La Lb)
            Bo = -(self.kb[1:] / (La * L[1:]))[:, None, None] * np.einsum(
                "ijk,ikl->ijl", Pt[:-1], Pt[1:]
            )
        i = np.arange(N)
        H[i, :, i, :] += Bd
        H[i + 1, :, i + 1, :] += Bd
        H[i, :, i + 1, :] -= Bd
        H[i + 1, :, i, :] -= Bd
        if N > 1:
            j = np.arange(N - 1)
            BoT = np.transpose(Bo, (0, 2, 1))
            H[j, :, j + 1, :] += Bo
            H[j + 1, :, j, :] += BoT
            H[j, :, j + 2, :] -= Bo
            H[j + 2, :, j, :] -= BoT
            H[j + 1, :, j + 1, :] -= Bo + BoT
            H[j + 1, :, j + 2, :] += Bo
            H[j + 2, :, j + 1, :] += BoT
        for sp in self.springs:
            r = P[sp.index] - np.asarray(sp.anchor)
            d = float(np.linalg.norm(r))
            if d == 0.0 or d < sp.rest_length:
                continue
            nn = np.outer(r, r) / (d * d)
            F = sp.force(d)
            k_axial = sp.stiffness if sp.stiffness * (d - sp.rest_length) < sp.force_limit else 0.0
            H[sp.index, :, sp.index, :] += k_axial * nn + (F / d) * (eye - nn)
        for solid, mask in self.held:
            idx = np.nonzero(mask)[0]
            cp = solid.closest_points(P[:-1][idx], P[1:][idx])
            for m, s in enumerate(idx):
                nn = self.kc * np.outer(cp.normal[m], cp.normal[m])
                wt = (1.0 - cp.t[m], cp.t[m])
                for a in range(2):
                    for b in range(2):
                        H[s + a, :, s + b, :] += wt[a] * wt[b] * nn
        Hd = H[1:, :, 1:, :].reshape(3 * N, 3 * N)
        br, bc, src = _band_index(N)
        ab = np.zeros((9, 3 * N))
        ab[br, bc] = Hd[src, bc]
        return ab


@functools.lru_cache(maxsize=64)
def _band_index(N: int) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """The upper band (9 rows) of a (3N, 3N) matrix: band rows, columns and matrix rows."""
    n, u = 3 * N, 8
    j = np.repeat(np.arange(n), u + 1)
    i = j + np.tile(np.arange(-u, 1), n)
    ok = i >= 0
    return (u + i - j)[ok], j[ok], i[ok]


def solve_rod(
    rest_lengths: ArrayLike,
    *,
    base: ArrayLike,
    base_direction: ArrayLike,
    bending_stiffness: float,
    axial_stiffness: float,
    load_per_length: ArrayLike = (0.0, 0.0, 0.0),
    springs: Sequence[RodSpring] = (),
    solids: Sequence[Any] = (),
    radius: float = 0.0,
    tolerance: float = 1e-6,
    initial: ArrayLike | None = None,
    contacts: Sequence[ArrayLike] | None = None,
    max_iterations: int = 200,
) -> RodSolution:
    """The quasi-static balance of a clamped rod under its load, springs and contacts.

    Parameters
    ----------
    rest_lengths : array-like, shape (N,)
        Rest length of each segment, m (> 0).
    base : array-like, shape (3,)
        The clamped point, m.
    base_direction : array-like, shape (3,)
        The rod's tangent at the clamp (any length).
    bending_stiffness : float
        ``EI``, N m^2.
    axial_stiffness : float
        ``EA``, N.
    load_per_length : array-like, shape (3,)
        Distributed load (the weight ``rho A g``), N/m.
    springs : sequence of RodSpring
        Pulls from rod points to fixed anchors.
    solids : sequence of geometry obstacles
        Bodies the rod must not enter (``clearance`` and ``closest_points`` of
        :class:`tendrilsim.geometry.Obstacle`).
    radius : float
        The rod's radius, m: a segment's clearance to a solid stays above it, to ``tolerance``.
    tolerance : float
        The deepest a segment may go into a solid, m.
    initial : array-like, shape (N + 1, 3), optional
        A starting shape (the previous balance); straight along ``base_direction`` by default.
    contacts : sequence of array-like of bool, shape (N,) each, optional
        The segments held against each solid to start from (a previous balance's
        :attr:`RodSolution.contacts`); none by default.
    max_iterations : int
        Newton iterations per contact stiffness.

    Returns
    -------
    RodSolution
    """
    rest = np.asarray(rest_lengths, dtype=float)
    if rest.ndim != 1 or rest.size < 1 or not np.all(rest > 0):
        raise ValueError(f"rest_lengths must be positive lengths, got {rest!r}")
    x0 = np.asarray(base, dtype=float)
    d0 = np.asarray(base_direction, dtype=float)
    rod = _Rod(
        rest,
        x0,
        d0,
        float(bending_stiffness),
        float(axial_stiffness),
        np.asarray(load_per_length, dtype=float),
        springs,
        solids,
        float(radius),
    )
    if initial is None:
        s = np.concatenate([[0.0], np.cumsum(rest)])
        P = x0 + s[:, None] * rod.t0
    else:
        P = np.array(initial, dtype=float)
        if P.shape != (rod.N + 1, 3):
            raise ValueError(f"initial must have shape {(rod.N + 1, 3)}, got {P.shape}")
        P[0] = x0
    X = P[1:].ravel().copy()
    length = float(np.sum(rest))
    # force scale: the weight, the springs' pulls, the stiffness over the length
    scale = max(
        float(np.linalg.norm(load_per_length)) * length,
        max((min(sp.stiffness * length, sp.force_limit) for sp in springs), default=0.0),
        rod.EI / length**2,
    )
    ftol = 1e-8 * scale  # the out-of-balance force counted as balanced, N
    e_round = 1e-13 * scale * length  # the energy's round-off, J
    if contacts is not None:
        if len(contacts) != len(rod.solids):
            raise ValueError(
                f"contacts: one mask per solid ({len(rod.solids)}), got {len(contacts)}"
            )
        rod.active = [np.asarray(m, dtype=bool).reshape(rod.N).copy() for m in contacts]
        rod.held = [(sd, m) for sd, m in zip(rod.solids, rod.active, strict=True) if m.any()]
    rod.kc = 10.0 * scale / max(tolerance, 1e-12)
    rod.eps = 1e-3 * tolerance
    it_total = 0
    converged = stable = False
    residual = math.inf
    pen, push = 0.0, np.zeros((rod.N, 3))
    for _ in range(8):  # contact stiffness rounds, until no segment is deeper than tolerance
        for rnd in range(50):  # contact set: hold what pushes, take what enters, release what
            # pulls; after 4 rounds nothing is released (a set that only grows ends: a segment
            # sliding along a parallel surface would otherwise flip between held and free)
            converged, stable, it, residual, X = _newton(rod, X, ftol, max_iterations, e_round)
            it_total += it
            pen, push, nxt = rod.contact(rod.points(X))
            if rnd >= 4:
                nxt = [a | b for a, b in zip(nxt, rod.active, strict=True)]
            if all(np.array_equal(a, b) for a, b in zip(nxt, rod.active, strict=True)):
                break
            rod.active = nxt
            rod.held = [(sd, m) for sd, m in zip(rod.solids, nxt, strict=True) if m.any()]
        else:
            converged = False
        if pen <= tolerance:
            break
        rod.kc *= 10.0
    P = rod.points(X)
    forces = np.array([sp.force(float(np.linalg.norm(P[sp.index] - sp.anchor))) for sp in springs])
    return RodSolution(P, converged, stable, it_total, residual, forces, pen, push, rod.active)


def _newton(
    rod: _Rod, X: F64, ftol: float, max_it: int, e_round: float
) -> tuple[bool, bool, int, float, F64]:
    from scipy.linalg import LinAlgError, eig_banded, solveh_banded

    length = float(np.sum(rod.l))
    E, G = rod.energy_grad(X)
    stable = False
    for it in range(1, max_it + 1):
        res = float(np.max(np.abs(G)))
        H = rod.hessian_exact(X)  # at this X: the stability below is this balance's
        try:
            dx = -solveh_banded(H, G, check_finite=False)
            stable = True
        except LinAlgError:
            stable = False
            # not positive definite: shift by twice its lowest eigenvalue (a descent step)
            lam = float(eig_banded(H, eigvals_only=True, select="i", select_range=(0, 0))[0])
            mu = 2.0 * abs(lam) + 1e-12 * float(np.max(np.abs(H[-1])))
            while True:
                Hd = H.copy()
                Hd[-1] += mu
                try:
                    dx = -solveh_banded(Hd, G, check_finite=False)
                    break
                except LinAlgError:
                    mu *= 10.0
        # balanced: the out-of-balance force is below the tolerance, or the Newton step is at
        # the round-off of the positions (the stretching forces' round-off floor, EA eps)
        tiny = float(np.max(np.abs(dx))) <= 1e-13 * length
        if res < ftol or tiny:
            if stable:
                return True, True, it, res, X
            # balanced but a saddle (a column past its buckling load): leave it down its
            # softest direction, as any imperfection would
            _, v = eig_banded(H, select="i", select_range=(0, 0), check_finite=False)
            dx = v[:, 0] * 1e-2 * length / max(float(np.max(np.abs(v[:, 0]))), 1e-300)
        step = 1.0
        # at most a tenth of the length per step along any point
        big = float(np.max(np.abs(dx)))
        if big > 0.1 * float(np.sum(rod.l)):
            step = 0.1 * float(np.sum(rod.l)) / big
        slope = float(G @ dx)
        while step > 1e-12:
            Xn = X + step * dx
            En, Gn = rod.energy_grad(Xn)
            # sufficient decrease of the energy (to its round-off, near the minimum)
            if En <= E + 1e-4 * step * slope + e_round:
                break
            step *= 0.5
        X, E, G = Xn, En, Gn
    res = float(np.max(np.abs(G)))
    return res < ftol, False, max_it, res, X


def cantilever_tip_deflection(
    weight_per_length: float, length: float, bending_stiffness: float
) -> float:
    """Tip deflection of a clamped cantilever under its own uniform weight, small deflections.

    ``w L^4 / (8 E I)`` (Timoshenko & Gere, *Mechanics of Materials*, table of beam deflections),
    m.

    Examples
    --------
    >>> round(cantilever_tip_deflection(8.0, 1.0, 1.0), 12)
    1.0
    """
    return weight_per_length * length**4 / (8.0 * bending_stiffness)
