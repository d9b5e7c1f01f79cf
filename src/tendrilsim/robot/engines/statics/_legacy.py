"""The ``statics`` hinge model (the default): active-set Newton, frictionless contacts.

``[robot] hinge = "statics"``, and the speed baseline of ``statics-friction``
(:mod:`._convex`) in ``benchmarks/bench_robot.py``: the hinges are swept base to tip, blocked
hinges and contact normal forces solved by an active-set Newton method, an energy minimisation
(SLSQP)
where no balance is near, and a linear program (HiGHS) with the statuses the minimum shows held.
It has no friction at the contacts; the table's friction is a band per hinge. ``docs/robot.md``
describes it ("The `statics` hinge").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.robot.engines._contact_set import (
    ContactSet,
    _cross,
    contacts_at,
    find_contacts,
    gap_jacobian,
)
from tendrilsim.robot.engines._kernels import (
    NEWTON_AT_STOP,
    NEWTON_BALANCED,
    NEWTON_BUDGET,
    newton_on_set,
    set_state_into,
)
from tendrilsim.robot.engines._protocol import (
    SpringSet,
)
from tendrilsim.robot.engines.kinematic import HINGES
from tendrilsim.robot.engines.statics._hinge import MOVED_TOL, HingeModel

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.robot.engines.kinematic import KinematicEngine


FloatArray = NDArray[np.float64]


__all__ = ["ActiveSetHinge"]

#: torque below which a hinge counts as balanced, N m (the paper's springs give about 1e-2 N m)
BALANCE_TOL = 1e-10
#: Gauss-Seidel sweeps over the hinges per control period, at most
MAX_SWEEPS = 60
#: contacts at most this far apart enter the contact solve, m
CONTACT_WITHIN = 1e-7
#: an active contact's gap counts as closed below this, m
CONTACT_GAP_TOL = 1e-12
#: an inactive contact that overlaps by more than this is added, m
CONTACT_PEN_TOL = 1e-8
#: a contact force below minus this pulls and is released, N
CONTACT_FORCE_TOL = 1e-9
#: Newton steps and active-set changes of the contact solve, at most
CONTACT_ITERATIONS = 150
#: the contacts' geometric stiffness is reused while no hinge has turned more than this, rad
STIFFNESS_REUSE = 1e-3
#: the contact solve gives up where it balances on the same set and statuses this often, their
#: conditions failing each time (a cycle)
CONTACT_REVISITS = 3
#: step halvings of the contact solve's line search
CONTACT_HALVINGS = 12
#: largest turn of a hinge in one Newton step of the contact solve, rad
CONTACT_MAX_STEP = 0.3
#: linear programs of the balance with the statuses held (:meth:`ActiveSetHinge._polish`)
POLISH_ITERATIONS = 30
#: how far inside a stick band or a stop's bound its forces are put, at least, N m
POLISH_MARGIN = 1e-12
#: a hinge the energy minimum turned by at most this has not moved (it sticks), rad: the
#: statuses :meth:`ActiveSetHinge._polish` tries in turn
POLISH_STILL = (1e-11, 1e-9, 1e-7)
#: status changes of :meth:`ActiveSetHinge._polish`, at most
POLISH_CHANGES = 20
#: below this residual (N m) :meth:`ActiveSetHinge._polish` closes the balance by Newton steps
#: on its equations alone, at most this many in a row
POLISH_NEAR = 1e-7
POLISH_FIXES = 4


def _kkt_solve(M: FloatArray, rhs: FloatArray) -> FloatArray:
    """The Newton step of the contact solve: ``M x = rhs`` by LU where ``M`` is regular (its
    solution checked against the system), else the least-squares solution of least norm (the
    contacts' rows depend on each other, or a hinge carries nothing)."""
    try:
        x = np.linalg.solve(M, rhs)
    except np.linalg.LinAlgError:
        pass
    else:
        scale = float(np.max(np.abs(rhs))) if rhs.size else 0.0
        if np.all(np.isfinite(x)) and float(np.max(np.abs(M @ x - rhs), initial=0.0)) <= (
            1e-9 * scale
        ):
            return np.asarray(x)
    return np.asarray(np.linalg.lstsq(M, rhs, rcond=None)[0])


def _independent(rows: FloatArray, row: FloatArray) -> bool:
    """Whether ``row`` is outside the span of ``rows`` (k, m), to 1e-3 of its norm: a contact
    whose gap the others already fix (two links meeting a shape at the node they share) adds no
    equation."""
    norm = float(np.sqrt(row @ row))
    if norm <= 1e-14:
        return False
    if rows.shape[0] == 0:
        return True
    q, _ = np.linalg.qr(rows.T)
    res = row - q @ (q.T @ row)
    return float(np.sqrt(res @ res)) > 1e-3 * norm


def _rodrigues_terms(a: FloatArray, v: FloatArray, g: FloatArray) -> tuple[float, float]:
    """``A, B`` of the torque ``a . (v(d) x g) = A cos d + B sin d`` about the unit axis ``a`` of
    the first moment ``v`` turned by ``d`` about ``a`` (Rodrigues' rotation)."""
    A = float(a @ _cross(v, g))
    B = float(a @ _cross(_cross(a, v), g))
    return A, B


class ActiveSetHinge(HingeModel):
    """Every hinge in quasi-static torque balance, solved every control period.

    About hinge ``(j, h)`` (axis ``a``, point ``p``), with ``theta_p`` its angle at the start of
    the period:

    - springs: ``a_l (F_0(theta) - F_1(theta))`` (the force element at the spring's length,
      martensite fraction and memory);
    - gravity: ``a . sum_k (r_k - p) x m_k g`` over the distal point masses (each module's mass
      lumped at the middles of its two elements, :attr:`ModuleSpec.element_masses`), with ``g``
      the part of gravity in the table's plane where there is a table;
    - payload: the same for the payload's mass at the tip;
    - damping: ``-c (theta - theta_p) / dt``;
    - friction (the hinge's Coulomb torque ``tau_c``) and table (``mu sum_k N_k |a x (r_k - p)|``
      over the distal masses, ``N_k`` their weight on the table): a stick band of half-width
      ``tau_c + tau_table``; a hinge that moves gets the band's bound against its motion;
    - stop: the reaction that holds the hinge at its stop, pushing back only;
    - contact: ``G^T lambda``, the torques of one set of contact normal forces ``lambda >= 0``
      on every hinge before each contact (:meth:`_consistent`).

    The hinges are swept base to tip (Gauss-Seidel) until every one is balanced within
    :data:`BALANCE_TOL`, each stopped where a shape blocks it; each hinge's own equation is solved
    with the gravity torque in closed form (the distal first moment turned about its axis) and
    the spring rates as slope. Where the chain touches, the hinges and the contact forces are then
    solved together (:meth:`_kkt`, an active-set Newton method; :meth:`_minimise` where no balance
    is near), and a period that starts on contacts starts from the last one's (:meth:`_warm`). An
    ideal actuator (``model = "ideal"``) moves as in the kinematic model and delivers whatever
    torque that needs (its ``spring`` term).
    """

    def _terms(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        moving: NDArray[np.bool_],
    ) -> tuple[dict[str, FloatArray], NDArray[np.bool_], FloatArray]:
        """Every torque term at the engine's angles, the reactions assigned; (terms, ok, D)."""
        theta = eng.theta
        frames = eng.frames
        self._loads = self.loads(frames, theta)  # the Newton step right after reuses them
        grav, pay, band_t, _, _ = self._loads
        spring = springs.torque(theta)
        d_theta = theta - theta_p
        damping = -self.damp * d_theta / dt
        D = spring + grav + pay + damping
        band = self.tau_c + band_t
        moved = d_theta != 0.0
        at_stop = np.abs(theta) >= self.stop - 1e-12
        ideal = np.broadcast_to(self.ideal[:, None], D.shape)  # handled below
        blocked = eng.blocked & ~ideal
        stopm = at_stop & ~blocked & ~ideal
        free = ~blocked & ~stopm & ~ideal
        clipD = np.clip(D, -band, band)
        tol = BALANCE_TOL
        stuck_ok = (np.abs(D) <= band + tol) & ~moved
        slide = -np.copysign(band, d_theta)  # friction against the motion
        fric_total = np.zeros_like(D)
        stop = np.zeros_like(D)
        contact = np.zeros_like(D)
        ok = np.ones_like(D, dtype=bool)
        # held by a shape: the contact pushes back; pulled away, it sticks or it moves
        into = blocked & (D * self.block_dir >= 0.0)
        contact[into] = -D[into]
        held = blocked & ~into & stuck_ok
        fric_total[held] = -clipD[held]
        ok &= ~(blocked & ~into & ~stuck_ok)
        # at its stop: the stop pushes back; pulled off it, it sticks or it moves
        f_stop = np.where(moved, slide, -clipD)
        press = stopm & ((D + f_stop) * np.copysign(1.0, theta) >= 0.0)
        fric_total[press] = f_stop[press]
        stop[press] = -(D + f_stop)[press]
        off = stopm & ~press
        fric_total[off & stuck_ok] = -clipD[off & stuck_ok]
        ok &= ~(off & ~stuck_ok)
        # free: sliding with the band's bound against it, or stuck inside the band (the rest,
        # below the tolerance, stays as residual)
        fm = free & moved
        fric_total[fm] = slide[fm]
        ok &= ~(fm & (np.abs(D + slide) > tol))
        fs = free & ~moved
        fric_total[fs & stuck_ok] = -clipD[fs & stuck_ok]
        ok &= ~(fs & ~stuck_ok)
        terms = self._assemble(spring, grav, pay, damping, fric_total, band, contact, stop)
        return terms, ok, D

    def _solve_one(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        j: int,
        h: int,
        theta_p: float,
        dt: float,
        k_rate: FloatArray,
    ) -> float:
        """The angle of hinge (j, h) in balance with the others fixed (stick, slide or stop)."""
        th0 = float(eng.theta[j, h])
        _, _, band_t, first, ax = self.loads(eng.frames, eng.theta)
        a = ax[j, h]
        A, B = _rodrigues_terms(a, first[j], self.g)
        band = float(self.tau_c[j, h] + band_t[j, h])
        c = float(self.damp[j, h]) / dt
        arm = float(self.arm[j, h])
        lin = -arm * arm * float(k_rate[j, h, 0] + k_rate[j, h, 1])  # d tau_spring / d theta
        theta = eng.theta.copy()
        sp_now = float(springs.torque(theta)[j, h])

        def spring_t(x: float) -> float:
            theta[j, h] = x
            return float(springs.torque(theta)[j, h])

        def g_of(x: float, sp: float) -> float:
            d = x - th0
            return sp + A * math.cos(d) + B * math.sin(d) - c * (x - theta_p)

        g_p = g_of(theta_p, spring_t(theta_p) if theta_p != th0 else sp_now)
        if abs(g_p) <= band:
            return theta_p  # it sticks where it was
        s = math.copysign(1.0, g_p)
        stop = float(self.stop[j, h])
        end = s * stop

        def f(x: float) -> float:
            return g_of(x, spring_t(x)) - s * band

        # bracket from theta_p toward the stop; Newton steps with the spring rate as slope
        lo, f_lo = theta_p, g_p - s * band
        hi = end
        f_hi = f(hi)
        if f_hi * s >= 0.0:
            return end  # the load carries it to the stop
        x, fx = lo, f_lo
        for _ in range(80):
            d = x - th0
            slope = lin - A * math.sin(d) + B * math.cos(d) - c
            x_new = x - fx / slope if slope != 0.0 else math.nan
            if not (min(lo, hi) < x_new < max(lo, hi)):
                x_new = 0.5 * (lo + hi)
            fx_new = f(x_new)
            if fx_new * s > 0.0:
                lo, f_lo = x_new, fx_new
            else:
                hi, f_hi = x_new, fx_new
            x, fx = x_new, fx_new
            if abs(fx) <= 0.1 * BALANCE_TOL or abs(hi - lo) < 1e-15:
                break
        return x

    def advance(
        self, eng: KinematicEngine, t: float, dt: float, springs: SpringSet
    ) -> dict[str, FloatArray]:
        sim = self.sim
        theta_p = eng.theta.copy()
        k_rate = (
            springs.element.stiffness(springs.martensite)
            if springs.element is not None
            else np.zeros((sim.n, sim.H, 2))
        )
        # ideal actuators: the kinematic motion
        for j in np.nonzero(self.ideal)[0]:
            for h in range(sim.H):
                drive = springs.drive[j, h, 0] > 0, springs.drive[j, h, 1] > 0
                th = float(eng.theta[j, h])
                if drive[0] and not drive[1]:
                    th += self.rate[j] * dt
                elif drive[1] and not drive[0]:
                    th -= self.rate[j] * dt
                th = min(max(th, -self.stop[j, h]), self.stop[j, h])
                self._move(eng, int(j), h, th)
        key = (springs.martensite.tobytes(), springs.memory.tobytes(), theta_p.tobytes())
        if self.last_forces and self._repeat is not None and self._repeat[0] == key:
            # nothing changed since a period that ended at rest where it started: the same
            # balance (the same torques, contacts and forces, bit for bit)
            self.contacts = list(self._repeat[2])
            return {k: v.copy() for k, v in self._repeat[1].items()}
        self._repeat = None
        if self.last_forces:
            # the chain lay on contacts at the end of the last period: solve the balance with
            # them from there (the sweeps do not see the contacts' forces on the hinges before
            # the ones they block, so they would move those hinges off the balance first)
            warm = self._warm(eng, springs, theta_p, dt, k_rate)
            if warm is not None:
                if np.array_equal(eng.theta, theta_p):  # at rest: a repeat is the same
                    self._repeat = (key, {k: v.copy() for k, v in warm.items()}, self.contacts)
                return warm
        terms: dict[str, FloatArray] = {}
        moving = np.zeros((sim.n, sim.H), dtype=bool)
        for sweep in range(MAX_SWEEPS):
            terms, ok, D = self._terms(eng, springs, theta_p, dt, moving)
            self.sweeps = sweep
            bad = list(zip(*np.nonzero(~ok), strict=True))
            if not bad:
                break
            if sweep < MAX_SWEEPS // 2:
                # Newton on the unbalanced hinges and those already sliding (coupled by weight)
                sliding = (eng.theta != theta_p) & ~eng.blocked & ~eng.at_stop & ok
                sliding &= ~self.ideal[:, None]
                group = sorted({(int(j), int(h)) for j, h in bad} | {
                    (int(j), int(h)) for j, h in zip(*np.nonzero(sliding), strict=True)
                })  # fmt: skip
                if self._newton(eng, springs, group, theta_p, D, dt, k_rate):
                    continue
            for j, h in bad:
                target = self._solve_one(
                    eng, springs, int(j), int(h), float(theta_p[j, h]), dt, k_rate
                )
                eng.blocked[j, h] = False
                self._move(eng, int(j), int(h), target)
        self.contacts = []
        if np.any(eng.blocked):
            terms = self._consistent(eng, springs, theta_p, dt, k_rate, terms)
        return terms

    # ------------------------------------------------------------------------------------------

    def _consistent(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
        terms: dict[str, FloatArray],
    ) -> dict[str, FloatArray]:
        """Hinge angles and contact forces in balance together.

        The sweeps leave every hinge that a shape (or the chain) blocks at the contact, with the
        reaction that closes its own balance. A contact's force also turns every hinge before the
        one it blocks, so those reactions are not one system of forces. From the sweeps' pose
        this solves the hinges that move (sliding, or held by a contact) and the normal forces
        ``lambda >= 0`` of the contacts that touch, together (:meth:`_kkt`)::

            D(theta) + f + G(theta)^T lambda = 0     on the moving hinges
            gap_i(theta) = 0                         on the active contacts

        (``D`` the spring, gravity, payload and damping torques, ``f`` the friction against the
        motion, ``G`` :func:`~tendrilsim.robot.engines._contact_set.gap_jacobian`), with the
        complementarity conditions. Where that finds no balance near the sweeps' pose (a chain
        that slides off a shape it cannot stand on), the step's incremental energy is minimised
        instead (:meth:`_minimise`: the springs', gravity's, the damping's and the friction's,
        with every contact and stop as a constraint), and the balance is then solved from the
        minimum; where that fails too, with the statuses the minimum shows held
        (:meth:`_polish`). ``torque_contact`` is ``G^T lambda``, the contacts' torques on every
        hinge, and ``self.contacts`` the forces.
        """
        sim = self.sim
        n, H = sim.n, sim.H
        ideal = np.broadcast_to(self.ideal[:, None], (n, H)).copy()
        theta = eng.theta
        theta_start = theta.copy()
        at_stop = (np.abs(theta) >= self.stop - 1e-12) & ~ideal
        free = (eng.blocked | (theta != theta_p)) & ~at_stop & ~ideal
        sgn = np.where(theta != theta_p, np.sign(theta - theta_p), 0.0)
        active: list[tuple[int, int, int]] = []
        lam: dict[tuple[int, int, int], float] = {}
        converged = self._kkt(
            eng, springs, theta_p, dt, k_rate, free, at_stop, ideal, sgn, active, lam,
            CONTACT_ITERATIONS,
        )  # fmt: skip
        if not converged:
            theta[:] = theta_start
            sim.chain.frames_from(eng.frames, 0, theta)
            forces = self._minimise(eng, springs, theta_p, dt, ideal)
            self.minimisations += 1
            free, at_stop, sgn = self._statuses_shown(eng, theta_p, ideal, POLISH_STILL[0])
            active.clear()
            lam.clear()
            # from the minimum's contacts and forces (its multipliers), where it has them
            active.extend(forces)
            lam.update(forces)
            minimum = theta.copy()
            converged = self._kkt(
                eng, springs, theta_p, dt, k_rate, free, at_stop, ideal, sgn, active, lam,
                CONTACT_ITERATIONS, warm=bool(forces),
            )  # fmt: skip
            if not converged:
                # the statuses the minimum shows, held (:meth:`_polish`); where that finds no
                # balance either, the failed solve's pose and statuses stay
                failed = (theta.copy(), free.copy(), at_stop.copy(), sgn.copy())
                failed_set = (list(active), dict(lam))
                for still_tol in POLISH_STILL:
                    theta[:] = minimum
                    sim.chain.frames_from(eng.frames, 0, theta)
                    got = self._polish(eng, springs, theta_p, dt, k_rate, ideal, forces, still_tol)
                    if got is not None:
                        free, at_stop, sgn, active[:], lam_p = got
                        lam.clear()
                        lam.update(lam_p)
                        converged = True
                        break
                else:
                    theta[:], free[:], at_stop[:], sgn[:] = failed
                    active[:] = failed_set[0]
                    lam.clear()
                    lam.update(failed_set[1])
                    sim.chain.frames_from(eng.frames, 0, theta)
        self.contact_converged = converged
        if not converged:
            self.failures += 1
        return self._finish(
            eng, springs, theta_p, dt, free, at_stop, ideal, sgn, active, lam, theta_start,
            eng.blocked,
        )  # fmt: skip

    def _finish(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        free: NDArray[np.bool_],
        at_stop: NDArray[np.bool_],
        ideal: NDArray[np.bool_],
        sgn: FloatArray,
        active: list[tuple[int, int, int]],
        lam: dict[tuple[int, int, int], float],
        theta_start: FloatArray,
        blocked: NDArray[np.bool_] | None,
    ) -> dict[str, FloatArray]:
        """Every torque term at the solved pose, the reactions assigned from the hinges'
        statuses, the engine's flags for the next period, and the contact forces."""
        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        theta = eng.theta
        radius = sim.chain.segment_radius
        # the terms at the final pose, every reaction assigned
        if self._solved is not None:
            cs, ax, G, where, spring, grav, pay, band_t = self._solved
        else:
            cs = find_contacts(
                eng.frames, radius, sim.shapes, self.self_separation, 1e-3, self.shapes_table
            )
            ax, _ = self._axes(eng.frames, theta)
            G = gap_jacobian(cs, ax, _).reshape(len(cs), nh)
            where = {k: i for i, k in enumerate(cs.keys)}
            grav, pay, band_t, _, _ = self.loads(eng.frames, theta)
            spring = springs.torque(theta)
        self._solved = None
        active = [k for k in active if k in where]
        A = np.array([where[k] for k in active], dtype=np.int64)
        lv = np.array([max(lam[k], 0.0) for k in active])
        Ct = (G[A].T @ lv).reshape(n, H) if A.size else np.zeros((n, H))
        damping = -self.damp * (theta - theta_p) / dt
        D = spring + grav + pay + damping
        band = self.tau_c + band_t
        fric_total = np.where(free, -sgn * band, 0.0)
        hold = -(D + Ct)
        stuck = ~free & ~at_stop & ~ideal
        fric_total[stuck] = np.minimum(np.maximum(hold, -band), band)[stuck]
        f_stop = self._stop_friction(theta, theta_p, band, hold)
        fric_total[at_stop] = f_stop[at_stop]
        stop = np.where(at_stop, hold - fric_total, 0.0)
        out = self._assemble(spring, grav, pay, damping, fric_total, band, Ct, stop)
        # flags for the next period, and the forces
        eng.at_stop = np.abs(theta) >= self.stop - 1e-12
        if float(np.max(np.abs(theta - theta_start))) > MOVED_TOL:
            eng.moved = True  # (the solve's own corrections below this are not a motion)
        held = np.zeros(nh, dtype=bool)
        pos = lv > 0.0
        if np.any(pos):
            held = np.any(np.abs(G[A][pos]) > 1e-14, axis=0)
        # held: a contact's force loads it, or (ideal, sticking) it does not move and carries
        # what a shape puts on it itself (the sweeps found it blocked)
        held_f = held.reshape(n, H)
        if blocked is None:  # from the last period's pose: what the forces load, and what
            eng.blocked = (held_f | (eng.blocked & ~free)) & ~eng.at_stop  # still holds
        else:
            eng.blocked = blocked & (held_f | ~free) & ~eng.at_stop
        self.contacts = self._forces(eng.frames, cs, A, lv)
        self.last_forces = {k: float(f) for k, f in zip(active, lv, strict=True) if f > 0.0}
        return out

    def _warm(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
    ) -> dict[str, FloatArray] | None:
        """The balance from the last period's pose, contacts and forces (:meth:`_kkt`); None
        (the pose restored) where it finds none."""
        sim = self.sim
        n, H = sim.n, sim.H
        ideal = np.broadcast_to(self.ideal[:, None], (n, H)).copy()
        theta = eng.theta
        theta_start = theta.copy()
        frames_start = eng.frames.copy()
        at_stop = (np.abs(theta) >= self.stop - 1e-12) & ~ideal
        band = self.tau_c + self.loads(eng.frames, theta)[2]
        # a hinge without friction cannot stick; one with friction starts stuck (the solve
        # releases it where its band cannot hold it)
        free = ~at_stop & ~ideal & (band <= 0.0)
        sgn = np.zeros((n, H))
        active = list(self.last_forces)
        lam = dict(self.last_forces)
        ok = self._kkt(
            eng, springs, theta_p, dt, k_rate, free, at_stop, ideal, sgn, active, lam,
            CONTACT_ITERATIONS, warm=True,
        )  # fmt: skip
        if not ok:
            theta[:] = theta_start
            eng.frames[:] = frames_start
            # at rest where it lies: every hinge sticks (or stays at its stop) and the
            # contacts carry what the bands cannot (:meth:`_polish` with nothing moving)
            got = self._polish(eng, springs, theta_p, dt, k_rate, ideal, self.last_forces, 0.0)
            if got is None:
                theta[:] = theta_start
                eng.frames[:] = frames_start
                return None
            free, at_stop, sgn, active[:], lam_p = got
            lam.clear()
            lam.update(lam_p)
        self.contact_converged = True
        return self._finish(
            eng, springs, theta_p, dt, free, at_stop, ideal, sgn, active, lam, theta_start, None
        )

    def _kkt(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
        free: NDArray[np.bool_],
        at_stop: NDArray[np.bool_],
        ideal: NDArray[np.bool_],
        sgn: FloatArray,
        active: list[tuple[int, int, int]],
        lam: dict[tuple[int, int, int], float],
        budget: int,
        warm: bool = False,
    ) -> bool:
        """The active-set Newton method of :meth:`_consistent` from the engine's pose; the
        statuses (``free``, ``at_stop``, ``sgn``), ``active`` and ``lam`` are changed in place.
        True if the balance and every complementarity condition hold."""
        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        radius = sim.chain.segment_radius
        theta = eng.theta
        self._solved = None
        first_round = not warm  # warm: the set given (the last period's) is the start
        stuck_gap = False
        visits: dict[tuple[Any, ...], int] = {}  # sets and statuses whose conditions failed

        pieces: list[FloatArray] = []  # the last evaluation's spring, gravity, payload, band

        sets: dict[tuple[Any, ...], tuple[Any, ...]] = {}  # per set: its keys' arrays, indices

        def sets_of() -> tuple[Any, ...]:
            """The set's keys as arrays (support, segment, other) and their indices."""
            key = tuple(active)
            got = sets.get(key)
            if got is None:
                arrays = tuple(np.array(v, dtype=np.int64) for v in zip(*active, strict=True))
                got = sets[key] = (*arrays, {k: i for i, k in enumerate(active)})
            return got

        def evaluate(full: bool = True, at: tuple[Any, ...] | None = None) -> tuple[Any, ...]:
            """Everything at the current angles: every contact within reach (``full``), or only
            those of the set (the Newton steps; the balance is checked against all). ``at``: an
            evaluation at this same pose, whose loads and spring torques are taken (only the
            contacts are found again)."""
            if at is not None:
                ax, hp, first, D, band = at[1], at[7], at[4], at[5], at[6]
            if full or not active:
                if at is None:
                    grav, pay, band_t, first, ax, hp = self._loads_all(eng.frames, theta)
                cs = find_contacts(
                    eng.frames, radius, sim.shapes, self.self_separation, 1e-3, self.shapes_table
                )
                G = gap_jacobian(cs, ax, hp).reshape(len(cs), nh)
                where = {k: i for i, k in enumerate(cs.keys)}
            else:
                sup, seg, oth, where = sets_of()
                m = sup.size
                if self._compiled:
                    ax, hp = np.empty((n, H, 3)), np.empty((n, 3))
                    grav, pay, band_t = np.empty((n, H)), np.empty((n, H)), np.empty((n, H))
                    first = np.empty((n, 3))
                    pt, op, nm = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
                    gp = np.empty(m)
                    G3 = np.empty((m, n, H))
                    set_state_into(
                        eng.frames, theta, self._hinge, self.mass, self.payload, self.g,
                        self.mu_press, radius, self.shapes_table, sup, seg, oth, ax, hp, grav,
                        pay, band_t, first, pt, op, nm, gp, G3,
                    )  # fmt: skip
                    cs = ContactSet(sup, seg, oth, pt, op, nm, gp)
                    G = G3.reshape(m, nh)
                else:
                    grav, pay, band_t, first, ax, hp = self._loads_all(eng.frames, theta)
                    c1 = contacts_at(eng.frames[None, :, :3, 3], radius, sim.shapes, sup, seg, oth)
                    cs = ContactSet(
                        sup, seg, oth, c1.point[0], c1.other_point[0], c1.normal[0], c1.gap[0]
                    )
                    G = gap_jacobian(cs, ax, hp).reshape(m, nh)
            if at is None:
                spring = springs.torque(theta)
                D = spring + grav + pay - self.damp * (theta - theta_p) / dt
                band = self.tau_c + band_t
                pieces[:] = [spring, grav, pay, band_t]
            return cs, ax, G, where, first, D, band, hp

        def residuals(
            G: FloatArray, where: dict[Any, int], D: FloatArray, band: FloatArray, cs: ContactSet
        ) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.int64], NDArray[np.int64]]:
            na = len(active)
            A = np.fromiter((where[k] for k in active), np.int64, na)
            lv = np.fromiter((lam[k] for k in active), np.float64, na)
            f = np.where(free, -sgn * band, 0.0)
            Ct = (G[A].T @ lv).reshape(n, H) if na else np.zeros((n, H))
            Fi = np.nonzero(free.ravel())[0]
            return (D + f + Ct).ravel()[Fi], cs.gap[A], Ct, A, Fi

        def from_kernel(w: tuple[FloatArray, ...]) -> tuple[Any, ...]:
            """:func:`evaluate` on the set from the compiled iterations' own evaluation."""
            ax, hp, grav, pay, band_t, first, pt, op, nm, gp, G3, spring_flat = w
            sup, seg, oth, where = sets_of()
            spring = spring_flat.reshape(n, H)
            D = spring + grav + pay - self.damp * (theta - theta_p) / dt
            pieces[:] = [spring, grav, pay, band_t]
            cs = ContactSet(sup, seg, oth, pt, op, nm, gp)
            return cs, ax, G3.reshape(len(cs), nh), where, first, D, self.tau_c + band_t, hp

        cached: tuple[Any, ...] | None = None  # the accepted trial's evaluation
        is_full = True
        law = self._spring_law(springs)
        it = 0
        while it < budget:
            it += 1
            if cached is None:
                is_full = first_round or not active
                if law is not None and not is_full and not stuck_gap:
                    # the Newton steps on this set and these statuses in one compiled call;
                    # whatever it stops at (balanced, no step, a stop, a loose row), the
                    # iteration below sees at the pose it leaves
                    code, used, w = self._newton_on_set(
                        eng, law, theta_p, dt, k_rate, free, at_stop, sgn, active, lam,
                        budget - it,
                    )  # fmt: skip
                    it += used
                    if code == NEWTON_AT_STOP:
                        at = free & (np.abs(theta) >= self.stop)
                        free[at] = False
                        at_stop[at] = True
                    if code == NEWTON_BUDGET:
                        return False
                    cached = from_kernel(w)  # its evaluation at the pose it leaves
                    if code == NEWTON_BALANCED:
                        # every condition holds: the set's contacts and the loads, for _finish
                        self._solved = (cached[0], cached[1], cached[2], cached[3], *pieces)
                        return True
            if cached is not None:
                cs, ax, G, where, first, D, band, hp = cached
            else:
                cs, ax, G, where, first, D, band, hp = evaluate(is_full)
            cached = None
            Fi = np.nonzero(free.ravel())[0]
            if first_round:
                first_round = False
                rows: list[FloatArray] = []
                for i in np.argsort(cs.gap):
                    k = cs.keys[int(i)]
                    if cs.gap[i] <= CONTACT_WITHIN and _independent(
                        np.array(rows).reshape(len(rows), Fi.size), G[int(i), Fi]
                    ):
                        active.append(k)
                        lam[k] = self.last_forces.get(k, 0.0)  # warm: the last period's force
                        rows.append(G[int(i), Fi])
            # a contact that no moving hinge can open or close carries nothing of theirs: the
            # stops and the sticking hinges before it hold it (it leaves the set)
            there = [k for k in active if k in where]
            if there:
                rows_k = G[[where[k] for k in there]][:, Fi]
                moves = np.any(np.abs(rows_k) > 1e-14, axis=1)
                keep = [k for k, ok in zip(there, moves, strict=True) if ok]
            else:
                keep = []
            if len(keep) != len(active):
                active[:] = keep
                for k in list(lam):
                    if k not in keep:
                        del lam[k]
            RF, gA, Ct, A, Fi = residuals(G, where, D, band, cs)
            closed = 10.0 * CONTACT_PEN_TOL if stuck_gap else CONTACT_GAP_TOL
            stuck_gap = False
            if (RF.size == 0 or np.max(np.abs(RF)) <= 0.1 * BALANCE_TOL) and (
                gA.size == 0 or np.max(np.abs(gA)) <= closed
            ):
                if not is_full:
                    # balanced on the set's contacts: the conditions are checked on all of them
                    cs, ax, G, where, first, D, band, hp = evaluate(
                        True, (cs, ax, G, where, first, D, band, hp)
                    )
                    is_full = True
                    RF, gA, Ct, A, Fi = residuals(G, where, D, band, cs)
                state = (tuple(active), free.tobytes(), at_stop.tobytes(), sgn.tobytes())
                change = self._complementarity(
                    cs, G, A, active, lam, theta, theta_p, free, at_stop, ideal, sgn, D, Ct, band
                )
                if change is None:
                    # the pose's contacts and loads (its last evaluation), for _finish
                    self._solved = (cs, ax, G, where, *pieces)
                    return True
                # balanced again on a set and statuses whose conditions failed before: the
                # solve cycles (a chain held by its hinges' friction on contacts that no
                # sliding hinge moves), and no balance is near
                visits[state] = visits.get(state, 0) + 1
                if visits[state] >= CONTACT_REVISITS:
                    return False
                if change:
                    sim.chain.frames_from(eng.frames, 0, theta)
                continue
            idx = [(int(k) // H, int(k) % H) for k in Fi]
            K = self._jacobian(idx, first, ax, k_rate, dt)
            if A.size:
                lv = np.array([lam[k] for k in active])
                K = K + self._contact_stiffness(idx, eng.frames, theta, cs, A, lv)
            GA = G[A][:, Fi]
            nf = Fi.size
            M = np.zeros((nf + A.size, nf + A.size))
            M[:nf, :nf] = K
            M[:nf, nf:] = GA.T
            M[nf:, :nf] = GA
            sol = _kkt_solve(M, -np.concatenate([RF, gA]))
            step = np.clip(sol[:nf], -CONTACT_MAX_STEP, CONTACT_MAX_STEP)
            dlam = sol[nf:]
            # the merit: both residuals as angles (the torque over the stiffest hinge's rate,
            # the gap over its largest rate)
            kd = max(float(np.max(np.abs(np.diag(K)))) if nf else 0.0, 1e-300)
            gn = np.maximum(np.linalg.norm(GA, axis=1), 1e-300) if A.size else np.ones(0)

            def merit(RF: FloatArray, gA: FloatArray, gn: FloatArray = gn, kd: float = kd) -> float:
                return float(np.sum((RF / kd) ** 2) + np.sum((gA / gn) ** 2))

            m0 = merit(RF, gA)
            th0 = theta.copy()
            lam0 = dict(lam)
            flat = theta.reshape(-1)
            stop_flat = self.stop.reshape(-1)
            base_gap = {k: float(cs.gap[i]) for k, i in where.items()}
            accepted = False
            blocker: tuple[int, int, int] | None = None
            alpha = 1.0
            for _ls in range(CONTACT_HALVINGS):
                flat[:] = th0.reshape(-1)
                flat[Fi] = np.clip(flat[Fi] + alpha * step, -stop_flat[Fi], stop_flat[Fi])
                for q, k in enumerate(active):
                    lam[k] = lam0[k] + alpha * float(dlam[q])
                sim.chain.frames_from(eng.frames, 0, theta)
                cs2, _a, G2, where2, _f, D2, band2, _h = evaluate(False)
                # a contact outside the set that the step pushes into: the step stops short
                act = set(active)
                pushed = [
                    (float(cs2.gap[i]), k) for i, k in enumerate(cs2.keys)
                    if k not in act and cs2.gap[i] < -CONTACT_PEN_TOL
                    and cs2.gap[i] < base_gap.get(k, np.inf) - CONTACT_PEN_TOL
                    and np.any(np.abs(G2[i, Fi]) > 1e-14)
                ]  # fmt: skip
                into = bool(pushed)
                if into and blocker is None:
                    blocker = min(pushed)[1]  # the deepest, at the longest step it blocks
                if not into and all(k in where2 for k in active):
                    RF2, gA2, *_ = residuals(G2, where2, D2, band2, cs2)
                    # a hinge the step takes to its stop, pushed into it: the stop carries it
                    th = flat[Fi]
                    carried = (np.abs(th) >= stop_flat[Fi]) & (RF2 * np.sign(th) > 0.0)
                    RF2 = np.where(carried, 0.0, RF2)
                    if merit(RF2, gA2) <= (1.0 - 1e-4 * alpha) * m0:
                        accepted = True
                        cached = (cs2, _a, G2, where2, _f, D2, band2, _h)
                        is_full = not active
                        break
                alpha *= 0.5
            if not accepted:
                flat[:] = th0.reshape(-1)
                lam.clear()
                lam.update(lam0)
                sim.chain.frames_from(eng.frames, 0, theta)
                lv0 = np.array([lam0[k] for k in active])
                if blocker is not None:
                    # no step helps: a contact outside the set blocks it (the chain lies within
                    # reach of it, not on it): it joins the set
                    active.append(blocker)
                    lam[blocker] = 0.0
                    continue
                if lv0.size and float(np.min(lv0)) < -CONTACT_FORCE_TOL:
                    # no step helps: the contact that pulls leaves the set
                    k = active[int(np.argmin(lv0))]
                    active.remove(k)
                    del lam[k]
                    continue
                if gA.size and float(np.max(gA)) > CONTACT_PEN_TOL:
                    # no step helps: the open contact that the others keep open leaves the set
                    k = active[int(np.argmax(gA))]
                    active.remove(k)
                    del lam[k]
                    continue
                if gA.size and float(np.max(np.abs(gA))) <= 10.0 * CONTACT_PEN_TOL:
                    # the contacts' rows depend on each other: closed within the tolerance
                    stuck_gap = True
                    continue
                return False  # no balance near here
            # a hinge that the step took to its stop stays there
            at = (np.abs(flat[Fi]) >= stop_flat[Fi]) & (np.abs(th0.reshape(-1)[Fi]) < stop_flat[Fi])
            for k in Fi[at]:
                free.reshape(-1)[k] = False
                at_stop.reshape(-1)[k] = True
        return False

    def _statuses_shown(
        self,
        eng: KinematicEngine,
        theta_p: FloatArray,
        ideal: NDArray[np.bool_],
        still_tol: float,
    ) -> tuple[NDArray[np.bool_], NDArray[np.bool_], FloatArray]:
        """The hinges' statuses that the engine's pose shows (an energy minimum's), the pose
        snapped to them: a hinge within 1e-9 rad of its stop is at it, one that turned by at most
        ``still_tol`` (rad) sticks where the period started, the rest slide against their motion.
        Returns ``free, at_stop, sgn``, each (n, H) (``sgn`` 0 where not free)."""
        theta = eng.theta
        at_stop = (np.abs(theta) >= self.stop - 1e-9) & ~ideal
        theta[at_stop] = np.copysign(self.stop, theta)[at_stop]
        still = (np.abs(theta - theta_p) <= still_tol) & ~at_stop & ~ideal
        theta[still] = theta_p[still]
        self.sim.chain.frames_from(eng.frames, 0, theta)
        free = ~at_stop & ~ideal & ~still
        return free, at_stop, np.where(free, np.sign(theta - theta_p), 0.0)

    def _polish(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
        ideal: NDArray[np.bool_],
        forces: dict[tuple[int, int, int], float],
        still_tol: float,
    ) -> tuple[Any, ...] | None:
        """The balance with the statuses held that the engine's pose shows (the energy
        minimum's, or the last period's at rest with ``still_tol = 0``), where :meth:`_kkt`
        finds none from there: the hinges that turned by more than ``still_tol`` slide against
        their motion, the others stick where they were or stay at their stops, and the contacts
        that touch (within :data:`CONTACT_WITHIN`; ``forces``, the minimum's multipliers, as
        their start) carry the chain.

        A chain that lies on many contacts with few hinges sliding is statically indeterminate:
        the contact forces that balance the sliding hinges are not unique, and those that leave
        every sticking hinge within its band and every stop pushing back form a polytope, which
        :meth:`_kkt` (the sliding hinges' equations alone, a contact that no sliding hinge moves
        left out) does not search. Each step here is a linear program in the sliding hinges'
        turns, the forces ``lambda >= 0`` and a margin: the sliding hinges' balance and the
        gaps of the contacts that carry (those independent of each other) linearised as
        equations; the sticking hinges' bands, the stops' push and the other gaps as bounds,
        each with a costly slack; the margin inside the bounds maximised. A bound that needs its
        slack changes its status (the hinge slides, the contact joins and stays closed); near
        the balance, Newton steps on the equations close it; there the complementarity
        conditions are checked (:meth:`_complementarity`) and a condition that fails changes
        its status too (at most :data:`POLISH_CHANGES` changes).

        Returns the statuses, the active set and the forces (``free, at_stop, sgn, active,
        lam``), the engine at the pose, where the sliding hinges balance within
        ``0.1 BALANCE_TOL``, every contact that carries is closed within
        :data:`CONTACT_PEN_TOL` and every complementarity condition holds; else None (the pose
        is the caller's to restore)."""
        from scipy.optimize import linprog

        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        radius = sim.chain.segment_radius
        theta = eng.theta
        flat = theta.reshape(-1)
        stop_flat = self.stop.reshape(-1)
        tp_flat = theta_p.reshape(-1)
        free, at_stop, sgn = self._statuses_shown(eng, theta_p, ideal, still_tol)
        rows_all = np.nonzero(~ideal.ravel())[0]
        idx_all = [(int(k) // H, int(k) % H) for k in rows_all]
        pos = {int(k): q for q, k in enumerate(rows_all)}
        keys: list[tuple[int, int, int]] | None = None
        lam0 = np.zeros(0)
        changes = 0
        fixes = 0  # Newton steps on the equations alone since the last linear program
        TS, GS = 1e-3, 1e-6  # the linear programs' units of torque (N m) and of gap (m)
        shut: set[tuple[int, int, int]] = set()  # contacts held closed without a force yet
        for _ in range(POLISH_ITERATIONS):
            Fi = np.nonzero(free.ravel())[0]
            Si = np.nonzero((~free & ~at_stop & ~ideal).ravel())[0]
            Ti = np.nonzero(at_stop.ravel())[0]
            cols = [pos[int(k)] for k in Fi]
            nf = Fi.size
            grav, pay, band_t, first, ax, hp = self._loads_all(eng.frames, theta)
            cs = find_contacts(
                eng.frames, radius, sim.shapes, self.self_separation, 1e-3, self.shapes_table
            )
            G = gap_jacobian(cs, ax, hp).reshape(len(cs), nh)
            where = {k: i for i, k in enumerate(cs.keys)}
            if keys is None:
                # the contacts that touch at the minimum, those with its forces first (a
                # multiplier on an open gap carries nothing)
                near = [cs.keys[int(i)] for i in np.argsort(cs.gap) if cs.gap[i] <= CONTACT_WITHIN]
                keys = [k for k in forces if k in near] + [k for k in near if k not in forces]
                lam0 = np.array([forces.get(k, 0.0) for k in keys])
            if not all(k in where for k in keys):  # out of reach: open, it carries nothing
                there = [q for q, k in enumerate(keys) if k in where]
                keys = [keys[q] for q in there]
                lam0 = lam0[there]
            D = springs.torque(theta) + grav + pay - self.damp * (theta - theta_p) / dt
            band = self.tau_c + band_t
            A = np.array([where[k] for k in keys], dtype=np.int64)
            na = A.size
            f = np.where(free, -sgn * band, 0.0).ravel()
            Ct = G[A].T @ lam0 if na else np.zeros(nh)
            RF = (D.ravel() + f + Ct)[Fi]
            gA = cs.gap[A]
            carry = lam0 > 0.0
            if (RF.size == 0 or float(np.max(np.abs(RF))) <= 0.1 * BALANCE_TOL) and (
                not np.any(carry) or float(np.max(np.abs(gA[carry]))) <= CONTACT_PEN_TOL
            ):
                act = [k for k, c in zip(keys, carry, strict=True) if c]
                lam = {k: float(v) for k, v in zip(keys, lam0, strict=True) if v > 0.0}
                change = self._complementarity(
                    cs, G, A[carry], act, lam, theta, theta_p, free, at_stop, ideal, sgn, D,
                    Ct.reshape(n, H), band,
                )  # fmt: skip
                if change is None:
                    self._solved = None
                    return free, at_stop, sgn, act, lam
                # a condition fails: the status it names changes (a contact joins or leaves,
                # a hinge sticks, slides or stops), and the solve goes on from there
                changes += 1
                if changes > POLISH_CHANGES:
                    return None
                if change:
                    sim.chain.frames_from(eng.frames, 0, theta)
                keys = act + [
                    k for k in keys if k not in act and cs.gap[where[k]] <= CONTACT_WITHIN
                ]
                lam0 = np.array([lam.get(k, 0.0) for k in keys])
                continue
            # the linear program: x = (the sliding hinges' turns, the forces, the margin)
            J = self._jacobian(idx_all, first, ax, k_rate, dt)
            if na and nf:
                J = J + self._contact_stiffness(idx_all, eng.frames, theta, cs, A, lam0)
            Jc = J[:, cols]  # d D_q / d theta_F on every hinge q that is not ideal

            def rows_of(ix: NDArray[np.int64], Jc: FloatArray = Jc, nf: int = nf) -> FloatArray:
                return np.asarray(Jc[[pos[int(k)] for k in ix]]).reshape(ix.size, nf)

            rows: list[FloatArray] = []
            closed = []  # the contacts held closed: those that carry, independent of each other
            for q in np.argsort(-lam0, kind="stable"):
                i = int(A[q])
                if (lam0[q] > 0.0 or keys[q] in shut) and _independent(
                    np.array(rows).reshape(len(rows), nf), G[i, Fi]
                ):
                    rows.append(G[i, Fi])
                    closed.append(int(q))
            if fixes < POLISH_FIXES and float(np.max(np.abs(RF), initial=0.0)) <= POLISH_NEAR:
                # near: Newton steps on the equations alone (the forces that carry and the
                # sliding hinges' turns, least squares), the bounds kept by the margin
                fixes += 1
                use = np.nonzero(carry)[0]
                M = np.zeros((nf + len(closed), nf + use.size))
                M[:nf, :nf] = Jc[[pos[int(k)] for k in Fi]]
                M[:nf, nf:] = G[A[use]][:, Fi].T
                M[nf:, :nf] = G[A[closed]][:, Fi]
                rhs = -np.concatenate([RF, cs.gap[A[closed]]])
                sol = np.linalg.lstsq(M, rhs, rcond=None)[0]
                flat[Fi] += sol[:nf]
                lam0[use] += sol[nf:]
                sim.chain.frames_from(eng.frames, 0, theta)
                continue
            GAt = G[A].T  # (nh, na)
            nx = nf + na + 1
            eq_a = np.zeros((nf, nx))
            eq_a[:, :nf] = rows_of(Fi) / TS
            eq_a[:, nf : nf + na] = GAt[Fi] / TS
            eq_b = -(D.ravel()[Fi] + f[Fi]) / TS
            ub_a: list[FloatArray] = []
            ub_b: list[FloatArray] = []
            kind: list[tuple[int, int, float]] = []  # per bound row: (what, which, side)
            if nf:
                # the contacts that carry the chain stay closed (the rest follow to first
                # order), none opens or closes beyond them
                if closed:
                    ge = np.zeros((len(closed), nx))
                    ge[:, :nf] = G[A[closed]][:, Fi] / GS
                    eq_a = np.vstack([eq_a, ge])
                    eq_b = np.concatenate([eq_b, -cs.gap[A[closed]] / GS])
                ins = np.nonzero(np.any(np.abs(G[:, Fi]) > 1e-14, axis=1))[0]
                gi = np.zeros((ins.size, nx))
                gi[:, :nf] = -G[ins][:, Fi] / GS
                ub_a.append(gi)
                ub_b.append((cs.gap[ins] + 0.5 * CONTACT_PEN_TOL) / GS)
                kind += [(0, int(i), 0.0) for i in ins]
            elif np.any(carry) and float(np.max(np.abs(gA[carry]))) > CONTACT_PEN_TOL:
                return None
            # the sticking hinges within their bands, by the margin
            JS, DS, bS = rows_of(Si), D.ravel()[Si], band.ravel()[Si]
            for s in (1.0, -1.0):
                r = np.zeros((Si.size, nx))
                r[:, :nf] = s * JS / TS
                r[:, nf : nf + na] = s * GAt[Si] / TS
                r[:, -1] = 1.0
                ub_a.append(r)
                ub_b.append((bS - s * DS - POLISH_MARGIN) / TS)
                kind += [(1, int(k), s) for k in Si]
            # the stops push back (a hinge that reached its stop in the period: with the band
            # against its motion; one that stayed there: the band takes what it can)
            st = np.sign(flat[Ti])
            went = flat[Ti] != tp_flat[Ti]
            lim = np.where(went, -st * np.sign(flat[Ti] - tp_flat[Ti]), 1.0)
            r = np.zeros((Ti.size, nx))
            r[:, :nf] = -st[:, None] * rows_of(Ti) / TS
            r[:, nf : nf + na] = -st[:, None] * GAt[Ti] / TS
            r[:, -1] = 1.0
            ub_a.append(r)
            ub_b.append((lim * band.ravel()[Ti] + st * D.ravel()[Ti] - POLISH_MARGIN) / TS)
            kind += [(2, int(k), -float(v)) for k, v in zip(Ti, st, strict=True)]
            lo = np.maximum(-stop_flat[Fi] - flat[Fi], -CONTACT_MAX_STEP)
            hi = np.minimum(stop_flat[Fi] - flat[Fi], CONTACT_MAX_STEP)
            bounds: list[tuple[float, float | None]] = [
                (float(min(a, 0.0)), float(max(b, 0.0))) for a, b in zip(lo, hi, strict=True)
            ]
            # every bound elastic (a slack each, its use costly): where one cannot hold, the
            # status it bounds changes below
            nu = len(kind)
            bounds += [(0.0, None)] * na + [(0.0, 1.0)] + [(0.0, None)] * nu
            U = np.hstack([np.vstack(ub_a), -np.eye(nu)])
            what = np.array([w for w, _, _ in kind])
            weight = np.full(nu, 1e3)
            c = np.concatenate([np.zeros(nx - 1), [-1.0], weight])
            eq_full = np.hstack([eq_a, np.zeros((eq_a.shape[0], nu))])
            res = linprog(
                c, A_ub=U, b_ub=np.concatenate(ub_b),
                A_eq=eq_full if eq_b.size else None, b_eq=eq_b if eq_b.size else None,
                bounds=bounds, method="highs",
                options={"primal_feasibility_tolerance": 1e-9,
                         "dual_feasibility_tolerance": 1e-9},
            )  # fmt: skip
            if res.status != 0 or res.x is None:
                return None
            x = np.asarray(res.x)
            fixes = 0
            v = x[nx:]
            over = np.where(what == 0, v * GS > 0.1 * CONTACT_PEN_TOL, v * TS > BALANCE_TOL)
            if np.any(over):
                changes += 1
                if changes > POLISH_CHANGES:
                    return None
                q = int(np.argmax(np.where(over, v * weight, -np.inf)))
                w, k, side = kind[q]
                if w == 0:  # a contact the motion needs closes: it joins, and stays closed
                    key = cs.keys[k]
                    if key in shut:
                        return None
                    shut.add(key)
                    if key not in keys:
                        keys.append(key)
                        lam0 = np.append(lam0, 0.0)
                else:  # a hinge its band (or its stop) cannot hold: it slides
                    free.reshape(-1)[k] = True
                    at_stop.reshape(-1)[k] = False
                    sgn.reshape(-1)[k] = side
                continue
            flat[Fi] = np.clip(flat[Fi] + x[:nf], -stop_flat[Fi], stop_flat[Fi])
            lam0 = np.maximum(x[nf : nf + na], 0.0)
            sim.chain.frames_from(eng.frames, 0, theta)
        return None

    def _spring_law(self, springs: SpringSet) -> tuple[Any, ...] | None:
        """The springs' force law as the compiled Newton iterations take it (constants table,
        mounted lengths, martensite fractions, memories per spring; lever arms per hinge;
        tension only), or None where they do not apply (kernels interpreted, ideal actuators)."""
        el = springs.element
        if not self._compiled or el is None or np.any(self.ideal):
            return None
        P = self.sim.n * self.sim.H
        C = el._table
        if C.shape[1:] != springs.martensite.shape or springs.lever_arm.size != P:
            return None

        def flat(a: Any, size: int) -> FloatArray:
            return np.ascontiguousarray(a, dtype=np.float64).reshape(size)

        return (
            np.ascontiguousarray(C).reshape(C.shape[0], 2 * P),
            flat(springs.mounted_length, 2 * P), flat(springs.lever_arm, P),
            flat(springs.martensite, 2 * P), flat(springs.memory, 2 * P), bool(el.tension_only),
        )  # fmt: skip

    def _newton_on_set(
        self,
        eng: KinematicEngine,
        law: tuple[Any, ...],
        theta_p: FloatArray,
        dt: float,
        k_rate: FloatArray,
        free: NDArray[np.bool_],
        at_stop: NDArray[np.bool_],
        sgn: FloatArray,
        active: list[tuple[int, int, int]],
        lam: dict[tuple[int, int, int], float],
        budget: int,
    ) -> tuple[int, int, tuple[FloatArray, ...]]:
        """:func:`~tendrilsim.robot.engines._kernels.newton_on_set` from the engine's pose on the
        set ``active`` (its forces ``lam`` updated in place) with the hinges ``free``; the
        contacts' geometric stiffness shared with :meth:`_contact_stiffness`'s cache. Returns
        the kernel's code, the Newton steps it made and its evaluation at the pose it leaves."""
        sim = self.sim
        H = sim.H
        Fi = np.nonzero(free.ravel())[0]
        keys = tuple(active)
        arrays = self._set_arrays.get(keys)
        if arrays is None:
            if len(self._set_arrays) > 64:
                self._set_arrays.clear()
            arrays = tuple(np.array(v, dtype=np.int64) for v in zip(*active, strict=True))
            self._set_arrays[keys] = arrays
        sup, seg, oth = arrays
        lv = np.fromiter((lam[k] for k in active), np.float64, len(active))
        I, Hh = Fi // H, Fi % H
        arm = self.arm[I, Hh]
        diag = -arm * arm * (k_rate[I, Hh, 0] + k_rate[I, Hh, 1]) - self.damp[I, Hh] / dt
        key = (Fi.tobytes(), keys)
        valid = np.zeros(1, dtype=np.int64)
        if self._stiff is not None and self._stiff[0] == key:
            th_c = self._stiff[1].copy()
            Ki = np.ascontiguousarray(self._stiff[2])
            valid[0] = 1
        else:
            th_c = np.zeros_like(eng.theta)
            Ki = np.empty((len(active), Fi.size, Fi.size))
        used = np.zeros(1, dtype=np.int64)
        C, mounted, arm_p, xi, m0, tension_only = law
        code, w = newton_on_set(
            eng.frames, eng.theta, theta_p, self._hinge, sim.chain._upper_len, self.mass,
            self.payload, self.g, self.mu_press, sim.chain.segment_radius, self.shapes_table,
            sup, seg, oth, lv, Fi, sgn, self.tau_c, self.damp, dt, self.stop, diag, C, mounted,
            arm_p, xi, m0, tension_only, Ki, th_c, valid, CONTACT_GAP_TOL, BALANCE_TOL,
            CONTACT_MAX_STEP, CONTACT_HALVINGS, STIFFNESS_REUSE, budget, used, True, free,
            at_stop, float(self.self_separation), CONTACT_PEN_TOL, CONTACT_FORCE_TOL,
        )  # fmt: skip
        for k, f in zip(active, lv.tolist(), strict=True):
            lam[k] = f
        if valid[0]:
            self._stiff = (key, th_c, Ki)
        return int(code), int(used[0]), w

    def _minimise(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        theta_p: FloatArray,
        dt: float,
        ideal: NDArray[np.bool_],
    ) -> dict[tuple[int, int, int], float]:
        """Move the hinges to the minimum of the period's incremental energy (SLSQP).

        ``Pi(theta) = U_springs + U_gravity + c |theta - theta_p|^2 / (2 dt) + sum band |theta -
        theta_p|`` (the springs' energy at their thermal state, integrated along each hinge from
        ``theta_p`` by Gauss-Legendre; the friction as a convex dissipation, through a slack
        ``s >= |theta - theta_p|``), with every contact's gap (each link against each shape,
        the pairs of links within reach) ``>= 0`` and the stops as bounds. Its gradient is minus
        the torques the engine already computes, the constraints' the gap Jacobian.
        """
        from scipy.optimize import minimize

        sim = self.sim
        n, H = sim.n, sim.H
        nh = n * H
        theta = eng.theta
        V = np.nonzero(~ideal.ravel())[0]
        nv = V.size
        if nv == 0:
            return {}
        radius = sim.chain.segment_radius
        _, _, band_t, _, _ = self.loads(eng.frames, theta)
        band = (self.tau_c + band_t).ravel()[V]
        tp = theta_p.ravel()[V]
        gl_x, gl_w = np.polynomial.legendre.leggauss(8)
        g = self.g
        reach = 4.0 * float(radius.max()) + 0.05  # the pairs of links within 5 cm and 2 widths
        cs0 = find_contacts(
            eng.frames, radius, sim.shapes, self.self_separation, reach, self.shapes_table
        )
        keys = cs0.keys
        work = theta.copy()

        def pose(x: FloatArray) -> FloatArray:
            work.reshape(-1)[V] = x[:nv]
            return sim.chain.frames(eng.base, work)

        def energy(x: FloatArray) -> float:
            fr = pose(x)
            th = work
            r = self._mass_points(fr)
            U = -float(self.mass @ (r @ g)) - self.payload * float(fr[-1, :3, 3] @ g)
            d = th - theta_p
            # springs: - int tau_spring d theta along each hinge from theta_p (8-point Gauss)
            acc = np.zeros_like(th)
            for xi, wi in zip(gl_x, gl_w, strict=True):
                acc += wi * springs.torque(theta_p + 0.5 * (xi + 1.0) * d)
            U -= float(np.sum(0.5 * d * acc))
            U += float(np.sum(0.5 * self.damp * d * d / dt))
            U += float(band @ x[nv:])
            return U

        def grad(x: FloatArray) -> FloatArray:
            fr = pose(x)
            grav, pay, _, _, _ = self.loads(fr, work)
            tau = springs.torque(work) + grav + pay - self.damp * (work - theta_p) / dt
            return np.concatenate([-tau.ravel()[V], band])

        k_sup = cs0.support.copy()
        k_seg = cs0.segment.copy()
        k_oth = cs0.other.copy()

        def gaps(x: FloatArray) -> tuple[FloatArray, FloatArray]:
            fr = pose(x)
            cs = contacts_at(
                fr[None, :, :3, 3], radius, sim.shapes, k_sup, k_seg, k_oth, self.shapes_table
            )
            ax, hp = self._axes(fr, work)
            G = gap_jacobian(cs, ax[None], hp[None])[0].reshape(len(keys), nh)
            jac = np.zeros((len(keys), 2 * nv))
            jac[:, :nv] = G[:, V]
            return cs.gap[0], jac

        cache: dict[str, Any] = {}

        def cons_f(x: FloatArray) -> FloatArray:
            key = x.tobytes()
            if cache.get("key") != key:
                cache["key"], (cache["val"], cache["jac"]) = key, gaps(x)
            return np.asarray(cache["val"])

        def cons_j(x: FloatArray) -> FloatArray:
            cons_f(x)
            return np.asarray(cache["jac"])

        eye = np.eye(nv)
        fric_A = np.block([[-eye, eye], [eye, eye]])  # s - (th - tp) >= 0, s + (th - tp) >= 0
        constraints = [
            {"type": "ineq", "fun": lambda x: fric_A @ x - np.concatenate([-tp, tp]),
             "jac": lambda x: fric_A},
        ]  # fmt: skip
        if keys:
            constraints.append({"type": "ineq", "fun": cons_f, "jac": cons_j})
        stop = self.stop.ravel()[V]
        x0 = np.concatenate([theta.ravel()[V], np.abs(theta.ravel()[V] - tp)])
        bounds = [(-float(b), float(b)) for b in stop] + [(0.0, None)] * nv
        res = minimize(
            energy, x0, jac=grad, method="SLSQP", bounds=bounds, constraints=constraints,
            options={"maxiter": 400, "ftol": 1e-14},
        )  # fmt: skip
        theta.reshape(-1)[V] = np.clip(res.x[:nv], -stop, stop)
        sim.chain.frames_from(eng.frames, 0, theta)
        # the contacts' multipliers are their normal forces at the minimum (N): the balance's
        # start (its set and forces)
        mult = np.asarray(getattr(res, "multipliers", np.zeros(0)), dtype=float).ravel()
        forces: dict[tuple[int, int, int], float] = {}
        if keys and mult.size == 2 * nv + len(keys):
            for k, f in zip(keys, mult[2 * nv :].tolist(), strict=True):
                if f > CONTACT_FORCE_TOL:
                    forces[k] = float(f)
        return forces

    def _contact_stiffness(
        self,
        idx: list[tuple[int, int]],
        frames: FloatArray,
        theta: FloatArray,
        cs: ContactSet,
        A: NDArray[np.int64],
        lv: FloatArray,
    ) -> FloatArray:
        """``d (G^T lambda)_q / d theta_u`` among the hinges ``idx`` at fixed forces, (m, m),
        N m/rad: the geometric stiffness of the contact torques. Where a link rolls on a curved
        shape its contact point and normal turn with it, so each hinge is turned by a small
        angle (Rodrigues, about its axis through its point: the links, the hinge axes and points
        it carries), the contacts' closest points are found again in every turned pose at once
        (:func:`~tendrilsim.robot.engines._contact_set.contacts_at`), and the torques differenced.
        """
        sim = self.sim
        flat_idx = np.array([j * sim.H + h for j, h in idx], dtype=np.int64)
        key = (flat_idx.tobytes(), tuple(cs.keys[int(i)] for i in A))
        if self._stiff is not None and self._stiff[0] == key:
            th_c, K_i = self._stiff[1], self._stiff[2]
            if float(np.max(np.abs(theta - th_c))) <= STIFFNESS_REUSE:
                return np.asarray(np.einsum("c,cqu->qu", lv, K_i))
        eps = 1e-7
        ax, hp = self._axes(frames, theta)
        n, H = sim.n, sim.H
        pts = frames[:, :3, 3]
        I = np.array([j for j, _ in idx], dtype=np.int64)
        Hh = np.array([h for _, h in idx], dtype=np.int64)
        m = len(idx)
        sub0 = ContactSet(
            cs.support[A], cs.segment[A], cs.other[A], cs.point[A], cs.other_point[A],
            cs.normal[A], cs.gap[A],
        )  # fmt: skip
        G0 = gap_jacobian(sub0, ax, hp)  # (c, n, H)
        c_e, s_e = math.cos(eps), math.sin(eps)
        a_u = ax[I, Hh]  # (m, 3)
        p_u = hp[I]

        def turn(v: FloatArray) -> FloatArray:
            """``v`` (m, k, 3) about each ``a_u`` by ``eps`` (Rodrigues)."""
            a = a_u[:, None, :]
            return (
                v * c_e + _cross(np.broadcast_to(a, v.shape), v) * s_e
                + a * np.sum(v * a, axis=2, keepdims=True) * (1.0 - c_e)
            )  # fmt: skip

        # every node after hinge u's point turns about it
        node_on = np.arange(pts.shape[0])[None, :] >= 2 * I[:, None] + 2  # (m, 2n+1)
        rel = pts[None, :, :] - p_u[:, None, :]
        nodes = np.where(node_on[..., None], p_u[:, None, :] + turn(rel), pts[None, :, :])
        cs2 = contacts_at(
            nodes, sim.chain.segment_radius, sim.shapes, sub0.support, sub0.segment, sub0.other,
            self.shapes_table,
        )  # fmt: skip
        # the hinge axes and points it carries
        jj = np.repeat(np.arange(n), H)
        hh = np.tile(np.arange(H), n)
        moved = (jj[None, :] > I[:, None]) | (
            (jj[None, :] == I[:, None]) & (hh[None, :] > Hh[:, None])
        )
        ax_all = np.broadcast_to(ax.reshape(1, n * H, 3), (m, n * H, 3))
        ax2 = np.where(moved[..., None], turn(ax_all), ax_all).reshape(m, n, H, 3)
        later = np.arange(n)[None, :] > I[:, None]
        hp_rel = hp[None, :, :] - p_u[:, None, :]
        hp2 = np.where(later[..., None], p_u[:, None, :] + turn(hp_rel), hp[None, :, :])
        dG = (gap_jacobian(cs2, ax2, hp2) - G0[None])[:, :, I, Hh] / eps  # (u, c, q)
        K_i = np.transpose(dG, (1, 2, 0))  # (c, q, u): per unit force of each contact
        self._stiff = (key, theta.copy(), K_i)
        return np.asarray(np.einsum("c,cqu->qu", lv, K_i))

    def _complementarity(
        self,
        cs: ContactSet,
        G: FloatArray,
        A: NDArray[np.int64],
        active: list[tuple[int, int, int]],
        lam: dict[tuple[int, int, int], float],
        theta: FloatArray,
        theta_p: FloatArray,
        free: NDArray[np.bool_],
        at_stop: NDArray[np.bool_],
        ideal: NDArray[np.bool_],
        sgn: FloatArray,
        D: FloatArray,
        Ct: FloatArray,
        band: FloatArray,
    ) -> bool | None:
        """The first violated condition of a balanced pose, changed in place (the active set,
        the hinges' status); True if the pose changed too, False if not, None if none is."""
        H = self.sim.H
        Fi = np.nonzero(free.ravel())[0]
        # a contact that overlaps: add the deepest
        out_of_set = np.ones(len(cs), dtype=bool)
        out_of_set[A] = False
        inactive = np.nonzero(out_of_set)[0]
        inactive = inactive[cs.gap[inactive] < -CONTACT_PEN_TOL]
        if inactive.size:
            moves = np.any(np.abs(G[np.ix_(inactive, Fi)]) > 1e-14, axis=1) if Fi.size else False
            deep = inactive[moves]
            for i in deep[np.argsort(cs.gap[deep])]:
                if _independent(G[A][:, Fi], G[int(i), Fi]):
                    k = cs.keys[int(i)]
                    active.append(k)
                    lam[k] = 0.0
                    return False
        # a contact that pulls: release the most negative
        if active:
            lv = np.array([lam[k] for k in active])
            q = int(np.argmin(lv))
            if lv[q] < -CONTACT_FORCE_TOL:
                del lam[active[q]]
                active.pop(q)
                return False
        # a moving hinge past its stop: it stays at the stop
        # (these three are decided for every hinge at once: each hinge's own motion decides it)
        over = free & (np.abs(theta) > self.stop + 1e-12)
        if np.any(over):
            theta[over] = np.copysign(self.stop, theta)[over]
            free[over] = False
            at_stop[over] = True
            return True
        # a sliding hinge that turned back past where it started: it sticks there
        back = free & (sgn != 0.0) & ((theta - theta_p) * sgn < 0.0)
        if np.any(back):
            theta[back] = theta_p[back]
            free[back] = False
            return True
        # a held hinge that now slides: its friction acts against the motion
        start = free & (sgn == 0.0) & (theta != theta_p) & (band > 0.0)
        if np.any(start):
            sgn[start] = np.sign(theta - theta_p)[start]
            return False
        # a hinge that sticks or sits at its stop: can its friction (and the stop) hold it?
        hold = -(D + Ct)
        stuck = ~free & ~at_stop & ~ideal
        slip = stuck & (np.abs(hold) > band + BALANCE_TOL)
        f_stop = self._stop_friction(theta, theta_p, band, hold)
        pull = at_stop & ((hold - f_stop) * np.sign(theta) > BALANCE_TOL)
        loose = slip | pull
        if np.any(loose):
            worst = int(np.argmax(np.where(loose, np.abs(hold) - band, -np.inf).ravel()))
            j, h = worst // H, worst % H
            free[j, h] = True
            at_stop[j, h] = False
            sgn[j, h] = math.copysign(1.0, -float(hold[j, h]))
            return False
        return None

    def _newton(
        self,
        eng: KinematicEngine,
        springs: SpringSet,
        bad: list[tuple[int, int]],
        theta_p: FloatArray,
        D: FloatArray,
        dt: float,
        k_rate: FloatArray,
    ) -> bool:
        """One Newton step on the unbalanced hinges together (the distal weight couples them).

        Each hinge's equation is ``D_i(theta) - s_i B_i = 0`` (``s_i`` the direction it moves
        in); the Jacobian is analytic: the springs' rates and the damping on the diagonal, and
        the gravity torque's derivatives, ``d tau_i / d theta_k`` from turning the masses distal
        of hinge ``k`` (and, for ``k < i``, hinge ``i``'s axis) about ``a_k``. False where a
        hinge is blocked or at its stop (the single-hinge solve handles those).
        """
        if any(eng.blocked[j, h] or eng.at_stop[j, h] or self.ideal[j] for j, h in bad):
            return False
        _, _, band_t, first, ax = self._loads  # from _terms, at these angles
        band = self.tau_c + band_t
        idx = [(int(j), int(h)) for j, h in bad]
        m = len(idx)
        r = np.empty(m)
        sgn = np.empty(m)
        for q, (j, h) in enumerate(idx):
            d = float(eng.theta[j, h] - theta_p[j, h])
            sgn[q] = math.copysign(1.0, d) if d != 0.0 else math.copysign(1.0, float(D[j, h]))
            r[q] = float(D[j, h]) - sgn[q] * float(band[j, h])
        J = self._jacobian(idx, first, ax, k_rate, dt)
        try:
            step = -np.linalg.solve(J, r)
        except np.linalg.LinAlgError:
            return False
        if not np.all(np.isfinite(step)):
            return False
        targets = []
        for q, (j, h) in enumerate(idx):
            x = float(eng.theta[j, h]) + float(step[q])
            tp = float(theta_p[j, h])
            if (x - tp) * sgn[q] < 0.0:
                x = tp  # it would turn back past where it started: it sticks there
            stop = float(self.stop[j, h])
            targets.append(min(max(x, -stop), stop))
        self._move_many(eng, idx, targets)
        return True


HINGES.add("statics", ActiveSetHinge)
