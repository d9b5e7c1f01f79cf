"""The statics' convex program (:class:`~._problem.ContactProblem`) handed to Clarabel.

Clarabel (Goulart and Chen 2024, an interior-point solver for conic programs with a quadratic
objective) takes ``min 1/2 x^T P x + q^T x`` subject to ``A x + s = b``, ``s`` in a product of
cones, and returns the primal ``x``, the slacks ``s`` and the multipliers ``z`` (in the dual
cone), with ``P x + q + A^T z = 0``. Here ``x = (d, w, v)``: the hinge turns, the epigraphs
``w_j >= |s_j + d_j|`` of the hinges' friction and ``v_k >= |u_k + J_k d|`` of the table's.
The cones are, in this order: the nonnegative orthant (the bounds, the hinge-friction
epigraphs, the contacts that do not touch), one second-order cone of dimension 3 per contact
with friction (Anitescu's relaxation), one of dimension 4 per table-borne mass. The multipliers
are the reactions: the bounds' torques, the hinges' friction torques, every contact's normal
force and friction force, the table's friction force on every mass.

:func:`solve` returns them with Clarabel's status and the program's residuals: the balance of
the linearised torques, complementarity (``s . z`` over every cone) and the cone residual (a
friction force past ``mu`` times its normal force).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tendrilsim.robot.engines.statics._problem import ContactProblem

__all__ = ["ConvexSolution", "solve"]

FloatArray = NDArray[np.float64]

#: Clarabel's tolerances (relative feasibility, absolute and relative duality gap)
TOL_FEAS = 1e-11
TOL_GAP_ABS = 1e-13
TOL_GAP_REL = 1e-11
#: interior-point iterations of one program, at most
MAX_ITER = 200


@dataclass(frozen=True)
class ConvexSolution:
    """The optimum of one :class:`~._problem.ContactProblem` and its multipliers.

    Attributes
    ----------
    step : ndarray, shape (m,), rad
        The hinge turns ``d``.
    status : str
        Clarabel's status (``"Solved"`` where it converged).
    solved : bool
        The status is ``Solved`` or ``AlmostSolved`` and every residual is finite.
    bound_torque : ndarray, shape (m,), N m
        The bounds' reaction on each hinge (the stop's where the bound is the stop).
    friction : ndarray, shape (m,), N m
        Each hinge's Coulomb friction torque, ``|friction| <= tau``.
    normal_force : ndarray, shape (c,), N
        The frictional contacts' normal forces, ``>= 0``.
    friction_force : ndarray, shape (c, 2), N
        Their friction forces along the two tangents, ``|f| <= mu lambda``.
    free_force : ndarray, shape (p,), N
        The normal forces of the contacts that do not touch yet (0 at an optimum where they
        stay apart).
    table_force : ndarray, shape (q, 3), N
        The table's friction force on each mass, ``|F| <= mu N``.
    balance : float, N m
        ``max |r - Q d + (the reactions' torques)|``.
    complementarity : float
        ``max |s_i z_i|`` over the cones' components, in their units (N m and N m).
    cone : float, N
        ``max(|f| - mu lambda, |F| - mu N, 0)``.
    iterations : int
        Clarabel's iterations.
    """

    step: FloatArray
    status: str
    solved: bool
    bound_torque: FloatArray
    friction: FloatArray
    normal_force: FloatArray
    friction_force: FloatArray
    free_force: FloatArray
    table_force: FloatArray
    balance: float
    complementarity: float
    cone: float
    iterations: int


def _clarabel() -> object:
    try:
        import clarabel
    except ImportError as exc:  # pragma: no cover - the optional extra "friction"
        raise ImportError(
            "hinge 'statics-friction' needs Clarabel: pip install 'tendrilsim[friction]'"
        ) from exc
    return clarabel


def solve(pb: ContactProblem) -> ConvexSolution:
    """Solve one convex program of the statics by Clarabel.

    Parameters
    ----------
    pb : ContactProblem
        The arrays (:mod:`._problem`).

    Returns
    -------
    ConvexSolution
    """
    from scipy import sparse

    cl = _clarabel()
    m = pb.size
    c = int(pb.gap.shape[0])
    p = int(pb.free_gap.shape[0])
    fr = np.nonzero(pb.hinge_friction > 0.0)[0]
    tb = np.nonzero(pb.table_bound > 0.0)[0]
    nw, nv = fr.size, tb.size
    nx = m + nw + nv
    # objective: 1/2 d^T Q d - r^T d + tau . w + b . v
    P = np.zeros((nx, nx))
    P[:m, :m] = pb.stiffness
    q = np.zeros(nx)
    q[:m] = -pb.force
    q[m : m + nw] = pb.hinge_friction[fr]
    q[m + nw :] = pb.table_bound[tb]
    rows: list[FloatArray] = []
    rhs: list[FloatArray] = []
    eye = np.eye(m)
    # nonnegative orthant: d <= upper, -d <= -lower, +-(s + d) - w <= 0, -Gn d <= gap (apart)
    A1 = np.zeros((2 * m + 2 * nw + p, nx))
    A1[:m, :m] = eye
    A1[m : 2 * m, :m] = -eye
    wi = np.arange(nw)
    A1[2 * m + wi, fr] = 1.0
    A1[2 * m + wi, m + wi] = -1.0
    A1[2 * m + nw + wi, fr] = -1.0
    A1[2 * m + nw + wi, m + wi] = -1.0
    A1[2 * m + 2 * nw :, :m] = -pb.free_rows
    b1 = np.concatenate(
        [pb.upper, -pb.lower, -pb.turned[fr], pb.turned[fr], pb.free_gap]
    )  # fmt: skip
    rows.append(A1)
    rhs.append(b1)
    cones = [cl.NonnegativeConeT(A1.shape[0])]  # type: ignore[attr-defined]
    # frictional contacts: (gap + Gn d, mu (t + Gt d)) in the second-order cone
    if c:
        A2 = np.zeros((3 * c, nx))
        A2[0::3, :m] = -pb.normal_rows
        A2[1::3, :m] = -pb.mu[:, None] * pb.tangent_rows[:, 0]
        A2[2::3, :m] = -pb.mu[:, None] * pb.tangent_rows[:, 1]
        b2 = np.empty(3 * c)
        b2[0::3] = pb.gap
        b2[1::3] = pb.mu * pb.slip[:, 0]
        b2[2::3] = pb.mu * pb.slip[:, 1]
        rows.append(A2)
        rhs.append(b2)
        cones += [cl.SecondOrderConeT(3) for _ in range(c)]  # type: ignore[attr-defined]
    # table-borne masses: (v, u + J d) in the second-order cone
    if nv:
        A3 = np.zeros((4 * nv, nx))
        for i, k in enumerate(tb):
            A3[4 * i, m + nw + i] = -1.0
            A3[4 * i + 1 : 4 * i + 4, :m] = -pb.table_rows[k]
        b3 = np.zeros(4 * nv)
        for i, k in enumerate(tb):
            b3[4 * i + 1 : 4 * i + 4] = pb.table_slip[k]
        rows.append(A3)
        rhs.append(b3)
        cones += [cl.SecondOrderConeT(4) for _ in range(nv)]  # type: ignore[attr-defined]
    A = np.vstack(rows)
    b = np.concatenate(rhs)
    # the objective scaled to entries of about 1e3 (Clarabel's gap tolerance is absolute in
    # part: the paper's torques, about 1e-2 N m, would leave turns of 1e-9 rad)
    top = max(float(np.max(np.abs(P), initial=0.0)), float(np.max(np.abs(q), initial=0.0)))
    scale = 1e3 / top if top > 0.0 else 1.0
    P = P * scale
    q = q * scale
    settings = cl.DefaultSettings()  # type: ignore[attr-defined]
    settings.verbose = False
    settings.tol_feas = TOL_FEAS
    settings.tol_gap_abs = TOL_GAP_ABS
    settings.tol_gap_rel = TOL_GAP_REL
    settings.max_iter = MAX_ITER
    solver = cl.DefaultSolver(  # type: ignore[attr-defined]
        sparse.csc_matrix(np.triu(P)), q, sparse.csc_matrix(A), b, cones, settings
    )
    sol = solver.solve()
    status = str(sol.status).split(".")[-1]
    x = np.asarray(sol.x, dtype=np.float64)
    z = np.asarray(sol.z, dtype=np.float64) / scale
    s = np.asarray(sol.s, dtype=np.float64)
    d = x[:m]
    z_up, z_lo = z[:m], z[m : 2 * m]
    friction = np.zeros(m)
    friction[fr] = z[2 * m + nw + wi] - z[2 * m + wi]
    free_force = z[2 * m + 2 * nw : 2 * m + 2 * nw + p]
    o = A1.shape[0]
    zc = z[o : o + 3 * c].reshape(c, 3)
    lam = zc[:, 0]
    fric = pb.mu[:, None] * zc[:, 1:]
    o += 3 * c
    table_force = np.zeros((int(pb.table_bound.shape[0]), 3))
    if nv:
        table_force[tb] = z[o : o + 4 * nv].reshape(nv, 4)[:, 1:]
    bound = z_lo - z_up
    torque = pb.force - pb.stiffness @ d + bound + friction + pb.free_rows.T @ free_force
    if c:
        torque += pb.normal_rows.T @ lam + np.einsum("ckm,ck->m", pb.tangent_rows, fric)
    if nv:
        torque += np.einsum("qkm,qk->m", pb.table_rows, table_force)
    balance = float(np.max(np.abs(torque), initial=0.0))
    comp = float(np.max(np.abs(s * z), initial=0.0))  # N m (z in N or N m, s in m or rad)
    cone = 0.0
    if c:
        cone = max(cone, float(np.max(np.linalg.norm(fric, axis=1) - pb.mu * lam)))
    if nv:
        excess = np.linalg.norm(table_force[tb], axis=1) - pb.table_bound[tb]
        cone = max(cone, float(np.max(excess)))
    cone = max(cone, 0.0)
    solved = status in ("Solved", "AlmostSolved") and bool(np.all(np.isfinite(x)))
    return ConvexSolution(
        step=d, status=status, solved=solved, bound_torque=bound, friction=friction,
        normal_force=lam, friction_force=fric, free_force=free_force, table_force=table_force,
        balance=balance, complementarity=comp, cone=cone, iterations=int(sol.iterations),
    )  # fmt: skip
