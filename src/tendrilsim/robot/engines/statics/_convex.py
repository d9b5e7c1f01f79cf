"""The ``statics-friction`` hinge model: quasi-static steps with Coulomb friction at every contact.

Every control period solves the convex program of :mod:`._problem` (the convex quasistatic
scheme of Pang and Tedrake 2021, with Anitescu's relaxation of the Coulomb cone) by Clarabel
(:mod:`._solver`), linearised at the period's start; while its optimum moves the chain, it is
linearised again there and solved again (sequential convex programming in a trust region: the
springs' and gravity's torques and the contacts' geometry are nonlinear). A step is taken where
the incremental potential (springs, gravity, damping, the hinges' and the table's friction
work) with the overlap weighted above the largest normal force falls by at least a tenth of
what the program predicts, or where it halves the overlap; otherwise the trust region shrinks.
The steps end when no hinge turns by more than :data:`STEP_TOL`: the last optimum then balances
the nonlinear torques, each contact that touches with its normal force and a friction force in
its cone. A balance is taken only where it is stable (:meth:`FrictionStaticsHinge._unstable`:
the potential's stiffness on the directions nothing holds); from an unstable one the chain is
turned along its softest direction and the steps go on, so that it falls to the next stable
state. Every period records Clarabel's status and the residuals (balance, complementarity,
cone); a period that does not converge within :data:`MAX_STEPS` programs is counted
(``contact_solve_failures``) and named in the summary's notes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.mechanics import combine_friction
from tendrilsim.robot.engines._contact_set import ContactSet, find_contacts
from tendrilsim.robot.engines._protocol import ContactForce, SpringSet
from tendrilsim.robot.engines.kinematic import HINGES
from tendrilsim.robot.engines.statics._hinge import MOVED_TOL, HingeModel
from tendrilsim.robot.engines.statics._problem import (
    ContactProblem,
    contact_rows,
    mass_rows,
    positive_definite,
)
from tendrilsim.robot.engines.statics._solver import ConvexSolution, solve

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.robot._sim import RobotSimulator
    from tendrilsim.robot.engines.kinematic import KinematicEngine

__all__ = ["FrictionStaticsHinge"]

FloatArray = NDArray[np.float64]

#: a contact this close gets its friction cone (farther ones only keep apart), m
TOUCH = 1e-6
#: contacts this close enter the program as non-penetration constraints, m
REACH = 5e-3
#: an overlap beyond this, of a contact the program did not hold, rejects a step, m
PEN_TOL = 1e-9
#: the largest turn of a hinge in one step of a period, rad (a trust region)
TRUST = 0.05
#: a period's steps have converged when no hinge turns by more than this, rad
STEP_TOL = 1e-11
#: convex programs per period, at most (then the period is counted as unconverged)
MAX_STEPS = 200
#: the smallest eigenvalue kept of the program's stiffness, relative to its largest
STIFF_FLOOR = 1e-3
#: a balance is unstable where the stiffness on its free directions has an eigenvalue below
#: minus this, N m/rad
UNSTABLE = 1e-9
#: the turn along the softest direction that starts the fall from an unstable balance, rad
PUSH = 1e-6
#: pushes off unstable balances per period, at most
MAX_PUSHES = 20
#: a hinge this close to its stop is put at it, rad
SNAP = 1e-10
#: forces below this carry nothing, N
FORCE_TOL = 1e-12


class FrictionStaticsHinge(HingeModel):
    """Every hinge in quasi-static balance with friction at every contact (module docstring).

    Parameters
    ----------
    sim : RobotSimulator
        The run's simulator.
    """

    def __init__(self, sim: RobotSimulator) -> None:
        super().__init__(sim)
        mods = sim.mods
        #: each link's and each shape's Coulomb coefficient (``[robot.module] friction``,
        #: ``[[support]] friction``)
        self.mu_link = np.repeat([float(m.friction) for m in mods], 2)
        self.mu_shape = np.array([float(s.friction) for s in sim.sc.support] or [0.0])
        #: convex programs solved, over the run
        self.programs = 0
        #: balances found unstable (each left along its softest direction)
        self.unstable = 0
        #: the worst residuals of a converged period over the run (N m, N m, N) and the largest
        #: separation of a sliding contact that carries (the relaxation's, m)
        self.worst = {"balance": 0.0, "complementarity": 0.0, "cone": 0.0, "separation": 0.0}
        #: the last period's status and residuals
        self.last: dict[str, Any] = {}

    # ------------------------------------------------------------------------------------------
    def summary_info(self) -> dict[str, Any]:
        """The run's solver figures for the summary's ``engine_info``."""
        return {
            "solver": "clarabel",
            "convex_programs": int(self.programs),
            "unstable_balances": int(self.unstable),
            "worst_balance_residual": self.worst["balance"],
            "worst_complementarity": self.worst["complementarity"],
            "worst_cone_residual": self.worst["cone"],
            "largest_sliding_separation": self.worst["separation"],
        }

    def advance(
        self, eng: KinematicEngine, t: float, dt: float, springs: SpringSet
    ) -> dict[str, FloatArray]:
        sim = self.sim
        n, H = sim.n, sim.H
        theta_p = eng.theta.copy()
        k_rate = (
            springs.element.stiffness(springs.martensite)
            if springs.element is not None
            else np.zeros((n, H, 2))
        )
        for j in np.nonzero(self.ideal)[0]:  # ideal actuators: the kinematic motion
            for h in range(H):
                drive = springs.drive[j, h, 0] > 0, springs.drive[j, h, 1] > 0
                th = float(eng.theta[j, h])
                if drive[0] and not drive[1]:
                    th += self.rate[j] * dt
                elif drive[1] and not drive[0]:
                    th -= self.rate[j] * dt
                th = min(max(th, -self.stop[j, h]), self.stop[j, h])
                self._move(eng, int(j), h, th)
        theta_start = eng.theta.copy()
        free = ~np.broadcast_to(self.ideal[:, None], (n, H)).reshape(-1)
        masses_p = self._table_points(eng.frames)
        # contacts that touch, and the pose from which their slip counts
        joined: dict[tuple[int, int, int], FloatArray] = {}
        cs0 = self._contacts(eng.frames, REACH)
        for i, key in enumerate(cs0.keys):
            if cs0.gap[i] <= TOUCH:
                joined[key] = theta_p
        trust = TRUST
        pushes = 0
        converged = False
        built: tuple[Any, ...] | None = None
        sol: ConvexSolution | None = None
        lim = self.stop
        weight = 0.0
        for _ in range(MAX_STEPS):
            built = self._build(eng, springs, theta_p, dt, k_rate, free, joined, masses_p, trust)
            pb = built[0]
            sol = solve(pb)
            self.programs += 1
            if not sol.solved:
                break
            new = eng.theta.copy().reshape(-1)
            new[free] += sol.step
            new = np.clip(new.reshape(n, H), -lim, lim)
            near = np.abs(np.abs(new) - lim) <= SNAP
            new[near] = np.copysign(lim, new)[near]
            step = float(np.max(np.abs(new - eng.theta), initial=0.0))
            if step <= STEP_TOL:
                if trust <= 10.0 * STEP_TOL:
                    break  # the trust region closed without a balance: not converged
                v = self._unstable(built, sol, eng.theta, free)
                if v is None or pushes >= MAX_PUSHES:
                    converged = v is None
                    break
                pushes += 1
                self.unstable += 1
                new = eng.theta.copy().reshape(-1)
                new[free] += PUSH * v
                new = np.clip(new.reshape(n, H), -lim, lim)
            else:
                # the trust region's test: the incremental potential must fall by at least a
                # tenth of what the convex model predicts
                # (an l1 merit: the potential and the contacts' violation of their cones, weighted
                # above the largest normal force, so that a step that restores them counts)
                lam_top = float(np.max(sol.normal_force, initial=0.0))
                weight = max(weight, 2.0 * lam_top + 1e-9)
                frames = sim.chain.frames(eng.base, new)
                before = self._violation(built)
                after = self._violation((None, None, self._contacts(frames, REACH)))
                pred_phi = self._model_drop(pb, sol.step)
                drop_phi = self._drop(eng, frames, new, springs, theta_p, dt, masses_p)
                pred = pred_phi + weight * before
                actual = drop_phi + weight * (before - after)
                # a filter beside the merit (Fletcher and Leyffer 2002): a step that halves the
                # violation without losing more of the potential than the model said is taken
                # too (the l1 merit alone rejects good steps near a balance: the Maratos effect)
                restores = after <= 0.5 * before and drop_phi >= min(pred_phi, 0.0) - 1e-15
                if pred > 0.0 and actual < 0.1 * pred and not restores:
                    trust = 0.25 * step
                    continue
                if pred > 0.0 and actual > 0.75 * pred and step >= 0.99 * trust:
                    trust = min(2.0 * trust, TRUST)
            frames = sim.chain.frames(eng.base, new)
            if self._passes_into(frames, built[1]):
                trust = 0.25 * max(step, PUSH)
                continue
            eng.theta[:] = new
            eng.frames[:] = frames
            cs = self._contacts(frames, REACH)
            for i, key in enumerate(cs.keys):
                if cs.gap[i] <= TOUCH and key not in joined:
                    joined[key] = eng.theta.copy()
        self.contact_converged = converged
        if not converged:
            self.failures += 1
            # the record is the pose the steps left: its terms from a program built there
            built = self._build(eng, springs, theta_p, dt, k_rate, free, joined, masses_p, 0.0)
            sol = solve(built[0])
            self.programs += 1
        assert built is not None and sol is not None
        return self._finish(eng, springs, theta_p, dt, built, sol, theta_start, converged)

    # ------------------------------------------------------------------------------------------
    @staticmethod
    def _model_drop(pb: ContactProblem, d: FloatArray) -> float:
        """How much the convex model's incremental potential falls over the turns ``d``, J."""
        quad = 0.5 * float(d @ pb.stiffness @ d) - float(pb.force @ d)
        fr = float(pb.hinge_friction @ (np.abs(pb.turned + d) - np.abs(pb.turned)))
        tb = 0.0
        if pb.table_bound.size:
            moved = pb.table_slip + np.einsum("qkm,m->qk", pb.table_rows, d)
            tb = float(pb.table_bound @ (np.linalg.norm(moved, axis=1)
                                         - np.linalg.norm(pb.table_slip, axis=1)))  # fmt: skip
        return -(quad + fr + tb)

    def _potential(
        self, frames: FloatArray, theta: FloatArray, theta_p: FloatArray, dt: float,
        masses_p: FloatArray,
    ) -> float:  # fmt: skip
        """The incremental potential but for the springs' energy, J: gravity's (in the table's
        plane), the damping's, the hinges' and the table's friction work since the period's
        start."""
        pts = self._table_points(frames)
        m = np.concatenate([self.mass, [self.payload]])
        v = -float(m @ (pts @ self.g))
        dth = theta - theta_p
        v += float(np.sum(0.5 * self.damp / dt * dth * dth) + np.sum(self.tau_c * np.abs(dth)))
        if self.table is not None and self.mu_press > 0.0:
            nt = np.asarray(self.table.unit_normal, dtype=np.float64)
            u = pts - masses_p
            u -= np.outer(u @ nt, nt)
            v += float(self.mu_press * (m @ np.linalg.norm(u, axis=1)))
        return v

    def _drop(
        self, eng: KinematicEngine, frames: FloatArray, new: FloatArray, springs: SpringSet,
        theta_p: FloatArray, dt: float, masses_p: FloatArray,
    ) -> float:  # fmt: skip
        """How much the incremental potential falls from the engine's pose to ``new``, J: the
        springs' energy by the trapezoid rule along each hinge's turn (each spring pair's torque
        depends on its own hinge's angle), the rest exactly (:meth:`_potential`)."""
        old = self._potential(eng.frames, eng.theta, theta_p, dt, masses_p)
        now = self._potential(frames, new, theta_p, dt, masses_p)
        ts = springs.torque(eng.theta) + springs.torque(new)
        return old - now + float(np.sum(0.5 * ts * (new - eng.theta)))

    @staticmethod
    def _violation(built: tuple[Any, ...]) -> float:
        """How far the chain passes into the shapes (and itself) at a pose, summed over the
        contacts within reach, m."""
        return float(np.sum(np.maximum(-built[2].gap, 0.0)))

    def _contacts(self, frames: FloatArray, within: float) -> ContactSet:
        sim = self.sim
        return find_contacts(
            frames, sim.chain.segment_radius, sim.shapes, self.self_separation, within,
            self.shapes_table,
        )  # fmt: skip

    def _table_points(self, frames: FloatArray) -> FloatArray:
        """The masses the table carries: the elements' middles and the tip (payload), (2n+1, 3)."""
        return np.vstack([self._mass_points(frames), frames[-1, :3, 3][None, :]])

    def _mu(self, cs: ContactSet) -> FloatArray:
        """Each contact's coefficient, by :func:`tendrilsim.mechanics.combine_friction`."""
        mu_a = self.mu_link[cs.segment]
        own = cs.other >= 0
        mu_b = np.where(own, self.mu_link[np.maximum(cs.other, 0)],
                        self.mu_shape[np.maximum(cs.support, 0)])  # fmt: skip
        return np.asarray(combine_friction(mu_a, mu_b), dtype=np.float64).reshape(-1)

    def _build(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
        free: NDArray[np.bool_],
        joined: dict[tuple[int, int, int], FloatArray],
        masses_p: FloatArray,
        trust: float,
    ) -> tuple[Any, ...]:
        """The convex program at the engine's pose, and what :meth:`_finish` reads of it."""
        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        theta = eng.theta
        frames = eng.frames
        grav, pay, _, first, ax = self.loads(frames, theta)
        _, hp = self._axes(frames, theta)
        spring = springs.torque(theta)
        damping = -self.damp * (theta - theta_p) / dt
        D = spring + grav + pay + damping
        idx = [(j, h) for j in range(n) for h in range(H)]
        J = self._jacobian(idx, first, ax, k_rate, dt)
        K = -J[np.ix_(free, free)]
        w = np.linalg.eigvalsh(0.5 * (K + K.T)) if K.size else np.zeros(0)
        top = float(np.max(np.abs(w), initial=0.0))
        Q = positive_definite(K, max(STIFF_FLOOR * top, 1e-12))
        th = theta.reshape(-1)[free]
        lim = self.stop.reshape(-1)[free]
        lower = np.maximum(-lim - th, -trust)
        upper = np.minimum(lim - th, trust)
        cs = self._contacts(frames, REACH)
        gn, gt, tb, surf, other = contact_rows(cs, sim.chain.segment_radius, ax, hp)
        keys = cs.keys
        # the contacts that touch get their cone, their slip counted from this iterate: at the
        # period's balance (no turn left) the cone reads gap >= 0 and the friction force
        # |f| <= mu lambda, Coulomb's; the relaxation's separation mu |slip| is that of the
        # iterates on the way there
        on = cs.gap <= TOUCH
        slip = np.zeros((len(cs), 2))
        mu = self._mu(cs)
        # the table's masses
        pts = self._table_points(frames)
        seg = np.concatenate([np.arange(2 * n), [2 * n - 1]]).astype(np.int64)
        bound = self.mu_press * np.concatenate([self.mass, [self.payload]])
        if self.table is not None and self.mu_press > 0.0:
            nt = np.asarray(self.table.unit_normal, dtype=np.float64)
            proj = np.eye(3) - np.outer(nt, nt)
            rows_t = np.einsum("ab,qbm->qam", proj, mass_rows(pts, seg, ax, hp))
            slip_t = (pts - masses_p) @ proj.T
        else:
            bound = np.zeros(0)
            rows_t = np.zeros((0, 3, nh))
            slip_t = np.zeros((0, 3))
        pb = ContactProblem(
            force=D.reshape(-1)[free], stiffness=Q, lower=lower, upper=upper,
            turned=(theta - theta_p).reshape(-1)[free],
            hinge_friction=self.tau_c.reshape(-1)[free],
            gap=cs.gap[on], normal_rows=gn[on][:, free], tangent_rows=gt[on][:, :, free],
            slip=slip[on], mu=mu[on], free_gap=cs.gap[~on], free_rows=gn[~on][:, free],
            table_bound=bound, table_rows=rows_t[:, :, free], table_slip=slip_t,
        )  # fmt: skip
        keyset = set(keys)
        return (pb, keyset, cs, on, gn, gt, tb, surf, other, rows_t, spring, grav, pay,
                damping, K)  # fmt: skip

    def _passes_into(self, frames: FloatArray, held: set[tuple[int, int, int]]) -> bool:
        """Whether the chain at ``frames`` overlaps a shape (or itself) where the program did not
        hold it apart."""
        cs = self._contacts(frames, 0.0)
        return any(g < -PEN_TOL and k not in held for k, g in zip(cs.keys, cs.gap, strict=True))

    def _unstable(
        self,
        built: tuple[Any, ...],
        sol: ConvexSolution,
        theta: FloatArray,
        free: NDArray[np.bool_],
    ) -> FloatArray | None:
        """The softest direction of an unstable balance (unit, over the free hinges), or None.

        The directions nothing holds are those that keep every carrying contact closed (and,
        where it sticks, its point still), every sticking hinge and table-borne mass still and
        every hinge at its stop there; on them the potential's stiffness (the springs' rates and
        gravity's, without the damping) must be positive definite. The contacts' own curvature
        is left out."""
        from scipy.linalg import null_space

        pb: ContactProblem = built[0]
        m = pb.size
        dt_damp = self.damp.reshape(-1)[free] / max(self.sim.sc.robot.control_period, 1e-300)
        K = built[14] - np.diag(dt_damp)
        rows: list[FloatArray] = []
        eye = np.eye(m)
        tol = 1e-9
        th = self.stop.reshape(-1)[free]
        at = np.abs(theta.reshape(-1)[free]) >= th - 1e-12
        for i in np.nonzero(at & (np.abs(sol.bound_torque) > FORCE_TOL))[0]:
            rows.append(eye[i])
        stuck = (pb.hinge_friction > 0) & (np.abs(pb.turned) <= tol)
        stuck &= np.abs(sol.friction) < pb.hinge_friction * (1 - 1e-6)
        for i in np.nonzero(stuck)[0]:
            rows.append(eye[i])
        for i in np.nonzero(sol.normal_force > FORCE_TOL)[0]:
            rows.append(pb.normal_rows[i])
            if np.linalg.norm(sol.friction_force[i]) < pb.mu[i] * sol.normal_force[i] * (1 - 1e-6):
                rows.extend(pb.tangent_rows[i])
        for k in np.nonzero(pb.table_bound > 0)[0]:
            if np.linalg.norm(sol.table_force[k]) < pb.table_bound[k] * (1 - 1e-6):
                rows.extend(pb.table_rows[k])
        Z = null_space(np.array(rows)) if rows else eye
        if Z.shape[1] == 0:
            return None
        Hs = Z.T @ (0.5 * (K + K.T)) @ Z
        w, V = np.linalg.eigh(Hs)
        if float(w[0]) >= -UNSTABLE:
            return None
        v = Z @ V[:, 0]
        s = float(pb.force @ v)
        if abs(s) <= 1e-15:
            s = float(v[int(np.argmax(np.abs(v)))])
        v = v * np.copysign(1.0, s)
        return np.asarray(v / float(np.max(np.abs(v))))

    # ------------------------------------------------------------------------------------------
    def _finish(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        built: tuple[Any, ...],
        sol: ConvexSolution,
        theta_start: FloatArray,
        converged: bool,
    ) -> dict[str, FloatArray]:
        """The torque terms at the pose where the last program was built, from its multipliers:
        the contacts' normal and friction forces, the table's friction forces; each hinge's
        friction and stop reaction close its balance within its band (the stop's only there)."""
        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        (pb, _, cs, on, gn, gt, tb, surf, other, rows_t, spring, grav, pay, damping, _) = built
        free = ~np.broadcast_to(self.ideal[:, None], (n, H)).reshape(-1)
        lam = np.where(sol.normal_force > FORCE_TOL, sol.normal_force, 0.0)
        fric = np.where((lam > 0.0)[:, None], sol.friction_force, 0.0)
        gn_on, gt_on = gn[on], gt[on]
        flat_c = np.zeros(nh)
        if lam.size:
            flat_c = gn_on.T @ lam + np.einsum("ckm,ck->m", gt_on, fric)
        flat_t = np.zeros(nh)
        if rows_t.shape[0]:
            flat_t = np.einsum("qkm,qk->m", rows_t, sol.table_force)
        contact = flat_c.reshape(n, H)
        table = flat_t.reshape(n, H)
        D = spring + grav + pay + damping
        hold = -(D + contact + table)
        theta = eng.theta
        at_stop = np.abs(theta) >= self.stop - 1e-12
        flat_f = np.zeros(nh)
        flat_f[free] = sol.friction
        fr = flat_f.reshape(n, H)
        friction = np.where(at_stop, np.clip(fr, -self.tau_c, self.tau_c),
                            np.clip(hold, -self.tau_c, self.tau_c))  # fmt: skip
        stop = np.where(at_stop, hold - friction, 0.0)
        # the stop pushes back only
        stop = np.where(stop * np.sign(theta) > 0.0, 0.0, stop)
        band = self.tau_c + self.loads(eng.frames, theta)[2]
        terms = self._assemble(spring, grav, pay, damping, friction + table, band, contact, stop)
        terms["friction"] = friction
        terms["table"] = table
        if np.any(self.ideal):
            rest = np.sum([v for k, v in terms.items() if k != "spring"], axis=0)
            sp = terms["spring"].copy()
            sp[self.ideal] = -rest[self.ideal]
            terms["spring"] = sp
        res = np.sum([v for k, v in terms.items()], axis=0)
        balance = float(np.max(np.abs(res), initial=0.0))
        # the relaxation's separation: a carrying contact that slides stands off by mu |slip|
        sep = 0.0
        if lam.size:
            carry = lam > 0.0
            if np.any(carry):
                sep = float(np.max(np.maximum(pb.gap[carry], 0.0), initial=0.0))
        self.last = {
            "status": sol.status, "converged": converged, "balance": balance,
            "complementarity": sol.complementarity, "cone": sol.cone, "separation": sep,
        }  # fmt: skip
        if converged:
            for k in ("balance", "complementarity", "cone", "separation"):
                self.worst[k] = max(self.worst[k], float(self.last[k]))
        # flags for the next period, and the forces
        eng.at_stop = at_stop
        if float(np.max(np.abs(theta - theta_start))) > MOVED_TOL:
            eng.moved = True
        loaded = np.zeros(nh, dtype=bool)
        if lam.size and np.any(lam > 0):
            loaded = np.any(np.abs(gn_on[lam > 0]) > 1e-14, axis=0)
        eng.blocked = loaded.reshape(n, H) & ~at_stop
        self.contacts = self._forces_with_friction(eng.frames, cs, on, tb, surf, other, lam, fric)
        self.last_forces = {}
        return terms

    def _forces_with_friction(
        self,
        frames: FloatArray,
        cs: ContactSet,
        on: NDArray[np.bool_],
        tb: FloatArray,
        surf: FloatArray,
        other: FloatArray,
        lam: FloatArray,
        fric: FloatArray,
    ) -> list[ContactForce]:
        """The contacts that carry, each with its normal and friction force (a self contact
        gives one on each link, the other's opposite)."""
        idx = np.nonzero(on)[0]
        carry = lam > 0.0
        out: list[ContactForce] = []
        if not np.any(carry):
            return out
        sim = self.sim
        for q, i in zip(np.nonzero(carry)[0], idx[carry], strict=True):
            seg = int(cs.segment[i])
            nv = cs.normal[i]
            f = fric[q, 0] * tb[i, 0] + fric[q, 1] * tb[i, 1]
            mu = float(self._mu(cs)[i])
            slipping = bool(np.linalg.norm(fric[q]) >= mu * lam[q] * (1.0 - 1e-6)) and mu > 0
            bodies = [(seg, surf[i], nv, f)]
            if cs.other[i] >= 0:
                bodies.append((int(cs.other[i]), other[i], -nv, -f))
            for s, pt, nrm, ft in bodies:
                j = s // 2
                side = int(sim.sides_of(frames, np.array([j]), -nrm[None, :])[0])
                out.append(
                    ContactForce(
                        module=j, element="upper" if s % 2 else "basal", side=side,
                        support=int(cs.support[i]), point=np.array(pt), normal=np.array(nrm),
                        normal_force=float(lam[q]), friction=np.array(ft), slipping=slipping,
                    )
                )  # fmt: skip
        return out


HINGES.add("statics-friction", FrictionStaticsHinge)
