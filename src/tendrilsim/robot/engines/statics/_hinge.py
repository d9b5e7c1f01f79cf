"""The statics' hinge model: the chain's loads, torque terms and what a hinge can do.

:class:`HingeModel` holds what the scenario fixes for the statics (the lumped masses, gravity
and the table's share of it, each hinge's friction, damping, stop and lever arm) and computes,
at a pose, the hinge axes and points, the gravity and payload torques, the table's friction
band, the gravity torque's Jacobian, the named torque terms, and what a hinge needs and has
(:meth:`HingeModel.demand`, :meth:`HingeModel.capacity`, read by the simulator's outcome
rules). The solvers (:mod:`._convex`, :mod:`._legacy`) build on it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.robot.engines._contact_set import (
    ContactSet,
    _cross,
    compiled,
)
from tendrilsim.robot.engines._kernels import (
    axes_into,
    gravity_jacobian,
    loads_into,
)
from tendrilsim.robot.engines._protocol import (
    ContactForce,
    SpringSet,
)
from tendrilsim.shapes import shape_table

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.robot._sim import RobotSimulator
    from tendrilsim.robot.engines.kinematic import KinematicEngine


FloatArray = NDArray[np.float64]


#: clearance counted as "not passing into a shape", m (the simulator's own)
_TOUCH_TOL = 1e-9
#: a hinge turned by less than this in a period has not moved (for the run's end), rad
MOVED_TOL = 1e-9


class HingeModel:
    """The statics' model of the chain's hinges (see the module's docstring).

    About hinge ``(j, h)`` (axis ``a``, point ``p``), with ``theta_p`` its angle at the start of
    the period: springs ``a_l (F_0(theta) - F_1(theta))``; gravity ``a . sum_k (r_k - p) x m_k g``
    over the distal point masses (each module's mass lumped at the middles of its two elements),
    with ``g`` the part of gravity in the table's plane where there is a table; the payload at
    the tip; damping ``-c (theta - theta_p) / dt``; the hinge's Coulomb torque ``tau_c``; the
    table's friction; the stop's reaction; the contacts' torques.

    Parameters
    ----------
    sim : RobotSimulator
        The run's simulator (scenario, chain, shapes).
    """

    computes_torques = True

    def __init__(self, sim: RobotSimulator) -> None:
        self.sim = sim
        n, H = sim.n, sim.H
        sc = sim.sc
        mods = sim.mods
        self.mass = np.array([m.element_masses for m in mods]).reshape(2 * n)  # basal, upper, ...
        self.payload = float(sc.robot.payload)
        g = np.asarray(sc.world.gravity, dtype=np.float64)
        self.table = sc.world.table
        if self.table is not None:
            nt = np.asarray(self.table.unit_normal, dtype=np.float64)
            press = max(0.0, -float(g @ nt))  # gravity's push onto the table, m/s^2
            self.g = g + press * nt  # what the table does not carry
            self.mu_press = float(self.table.friction) * press
        else:
            self.g = g
            self.mu_press = 0.0
        self.tau_c = np.array([[m.hinge_friction] * H for m in mods])
        self.damp = np.array([[m.hinge_damping] * H for m in mods])
        self.stop = np.array([[m.limit_angle] * H for m in mods])
        self.arm = np.array([[m.lever_arm] * H for m in mods])
        self.ideal = np.array([m.actuator.model == "ideal" for m in mods])
        self.rate = np.array([m.actuator.rate for m in mods])
        self.block_dir = np.zeros((n, H))
        self.sweeps = 0
        #: the contact forces of the last period (:meth:`.ActiveSetHinge._consistent`)
        self.contacts: list[ContactForce] = []
        #: whether the last contact solve converged
        self.contact_converged = True
        #: periods whose contact solve needed the energy minimisation, and those whose solve
        #: did not converge at all (their balance is not closed: reported in the summary)
        self.minimisations = 0
        self.failures = 0
        #: the last period's contact forces by key (the next solve starts from them), N
        self.last_forces: dict[tuple[int, int, int], float] = {}
        self._solved: tuple[Any, ...] | None = None
        #: the last period's inputs and solution, where it ended at rest where it started
        self._repeat: tuple[Any, ...] | None = None
        #: per-contact geometric stiffness, reused while the pose, the set and the moving
        #: hinges stay (:meth:`.ActiveSetHinge._contact_stiffness`)
        self._stiff: tuple[Any, ...] | None = None
        #: the keys of recent contact sets as arrays (support, segment, other)
        self._set_arrays: dict[tuple[Any, ...], tuple[NDArray[np.int64], ...]] = {}
        #: the shapes' compiled table, for the kernels (:mod:`._kernels`)
        self.shapes_table = shape_table(
            sim.shapes, [s.kind for s in sc.support], [s.role for s in sc.support]
        )
        self._hinge = np.ascontiguousarray(sim.chain.hinge_pos, dtype=np.float64)
        self._compiled = compiled()
        #: links at least this far apart along the chain may touch (the simulator's self gap)
        width = 2.0 * float(sim.chain.radii.max())
        self.self_separation = 2.0 * float(sim.chain.lengths.max()) + width

    # ------------------------------------------------------------------------------------------

    def _axes(self, frames: FloatArray, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Hinge axes (n, H, 3) and points (n, 3) at the frames (a compiled kernel, or
        :meth:`_axes_numpy` where the kernels are interpreted)."""
        sim = self.sim
        if not self._compiled:
            return self._axes_numpy(frames, theta)
        ax_k, hp_k = np.empty((sim.n, sim.H, 3)), np.empty((sim.n, 3))
        axes_into(frames, np.ascontiguousarray(theta), self._hinge, ax_k, hp_k)
        return ax_k, hp_k

    def _axes_numpy(self, frames: FloatArray, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """:meth:`_axes` in NumPy (the kernel's reference)."""
        sim = self.sim
        pre = frames[0:-1:2] @ sim.chain._basal  # each module's hinge before its rotation
        pts = pre[:, :3, 3]
        ax = np.empty((sim.n, sim.H, 3))
        ax[:, 0] = pre[:, :3, 1]
        if sim.H == 2:
            c, s = np.cos(theta[:, 0]), np.sin(theta[:, 0])
            x, z = pre[:, :3, 0], pre[:, :3, 2]
            ax[:, 1] = -(c[:, None] * x - s[:, None] * z)  # -x of pre Ry(theta_a)
        return ax, pts

    def _mass_points(self, frames: FloatArray) -> FloatArray:
        """Positions of the 2 n lumped masses (basal, upper middles), (2 n, 3)."""
        p = frames[:, :3, 3]
        return 0.5 * (p[:-1] + p[1:])

    def _loads_all(
        self, frames: FloatArray, theta: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """:meth:`loads` and the hinge points (n, 3), m."""
        if not self._compiled:
            grav, pay, band, first, ax = self._loads_numpy(frames, theta)
            return grav, pay, band, first, ax, self._axes_numpy(frames, theta)[1]
        n, H = self.sim.n, self.sim.H
        ax_k, hp_k = np.empty((n, H, 3)), np.empty((n, 3))
        grav_k, pay_k, band_k = np.empty((n, H)), np.empty((n, H)), np.empty((n, H))
        first_k = np.empty((n, 3))
        loads_into(
            frames, np.ascontiguousarray(theta), self._hinge, self.mass, self.payload,
            self.g, self.mu_press, ax_k, hp_k, grav_k, pay_k, band_k, first_k,
        )  # fmt: skip
        return grav_k, pay_k, band_k, first_k, ax_k, hp_k

    def loads(
        self, frames: FloatArray, theta: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Gravity, payload torques and the table band (n, H), N m; the distal first moments
        (n, 3, kg m) and masses (n,) about each hinge point; axes (n, H, 3).

        One compiled kernel (:func:`~tendrilsim.robot.engines._kernels.loads_into`), or
        :meth:`_loads_numpy` where the kernels are interpreted."""
        return self._loads_all(frames, theta)[:5]

    def _loads_numpy(
        self, frames: FloatArray, theta: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """:meth:`loads` in NumPy (the kernel's reference)."""
        sim = self.sim
        n = sim.n
        ax, hp = self._axes_numpy(frames, theta)
        r = self._mass_points(frames)
        m = self.mass
        # distal of hinge j: the upper element of j (index 2j+1) and everything after
        mr = m[:, None] * r
        csum_m = np.cumsum(m[::-1])[::-1]  # suffix sums from index i
        csum_mr = np.cumsum(mr[::-1], axis=0)[::-1]
        idx = 2 * np.arange(n) + 1
        M = csum_m[idx]
        S = csum_mr[idx]
        tip = frames[-1, :3, 3]
        first = S - M[:, None] * hp  # sum m_k (r_k - p_j)
        grav = np.einsum("jhk,jk->jh", ax, _cross(first, self.g))
        pay = np.einsum("jhk,jk->jh", ax, _cross(self.payload * (tip - hp), self.g))
        band = np.zeros((n, sim.H))
        if self.mu_press > 0.0:
            # mu N_k |a x (r_k - p_j)| summed over the distal masses (and the payload)
            rel = r[None, :, :] - hp[:, None, :]  # (n, 2n, 3)
            mask = np.arange(2 * n)[None, :] >= idx[:, None]
            for h in range(sim.H):
                arm = np.linalg.norm(_cross(ax[:, h][:, None, :], rel), axis=2)
                band[:, h] = self.mu_press * (np.where(mask, arm, 0.0) @ m)
                tip_arm = np.linalg.norm(_cross(ax[:, h], tip - hp), axis=1)
                band[:, h] += self.mu_press * self.payload * tip_arm
        first_all = first + self.payload * (tip - hp)
        return grav, pay, band, first_all, ax

    # ------------------------------------------------------------------------------------------

    def _assemble(
        self,
        spring: FloatArray,
        grav: FloatArray,
        pay: FloatArray,
        damping: FloatArray,
        fric_total: FloatArray,
        band: FloatArray,
        contact: FloatArray,
        stop: FloatArray,
    ) -> dict[str, FloatArray]:
        """The named torque terms: the friction band's torque split between the hinge's own
        Coulomb torque and the table's in proportion to their bands, and an ideal actuator's
        ``spring`` term what closes its balance (it delivers what its motion needs)."""
        pos = band > 0.0
        share = np.where(pos, self.tau_c / np.where(pos, band, 1.0), 1.0)
        friction = fric_total * share
        terms = {
            "spring": spring,
            "gravity": grav,
            "payload": pay,
            "table": fric_total - friction,
            "friction": friction,
            "damping": damping,
            "contact": contact,
            "stop": stop,
        }
        if np.any(self.ideal):
            rest = np.sum([v for k, v in terms.items() if k != "spring"], axis=0)
            spring = spring.copy()
            spring[self.ideal] = -rest[self.ideal]
            terms["spring"] = spring
        return terms

    @staticmethod
    def _stop_friction(
        theta: FloatArray, theta_p: FloatArray, band: FloatArray, hold: FloatArray
    ) -> FloatArray:
        """The friction of a hinge at its stop: the band against the motion where it moved in
        the period, else whatever of ``hold`` (the torque the reactions must supply) the band
        takes."""
        return np.where(
            theta != theta_p,
            -np.sign(theta - theta_p) * band,
            np.minimum(np.maximum(hold, -band), band),  # np.clip's values, at less cost
        )

    # ------------------------------------------------------------------------------------------

    def demand(self, st: Any, j: int, h: int, s: float, target: float) -> tuple[float, float, str]:
        """Torque hinge (j, h) needs at ``target`` to turn toward ``s`` against its load, and the
        most its springs give there (the spring pulling toward ``s`` fully austenite, the other
        cold); N m. Also a description of the load."""
        sim = self.sim
        eng = st.engine
        theta = eng.theta.copy()
        theta[j, h] = target
        frames = sim.chain.frames(eng.base, theta)
        grav, pay, band, _, _ = self.loads(frames, theta)
        load = float(grav[j, h] + pay[j, h])
        fr = float(self.tau_c[j, h] + band[j, h])
        demand = -load + s * fr
        springs = sim.cold_springs(st)
        xi = springs.martensite.copy()
        p = 0 if s > 0 else 1
        xi[j, h, p] = 0.0
        xi[j, h, 1 - p] = 1.0
        hot = SpringSet(
            element=springs.element, martensite=xi, memory=springs.memory,
            temperature=springs.temperature, mounted_length=springs.mounted_length,
            lever_arm=springs.lever_arm, drive=springs.drive,
        )  # fmt: skip
        available = float(hot.torque(theta)[j, h])
        count = sim.n - j - 1
        parts = []
        if abs(float(grav[j, h])) > 1e-12:
            parts.append(f"the weight of module {j}'s upper element and {count} modules beyond")
        if self.payload > 0:
            parts.append(f"a payload of {self.payload:.4g} kg")
        if fr > 0:
            what = "the table's and the hinge's" if self.mu_press > 0 else "the hinge's"
            parts.append(f"{fr:.4g} N m of {what} friction")
        return demand, available, ", ".join(parts) or "nothing"

    def capacity(self, st: Any) -> tuple[FloatArray, FloatArray]:
        """Each hinge's torque margin in the engine's pose, and its payload torque per kg.

        The margin is what the springs give, the spring against the load fully austenite and
        the other cold, minus what the load (gravity, payload, friction bands) needs, N m
        (n, H); the second array is the torque of 1 kg at the tip about each hinge, N m/kg.
        """
        sim = self.sim
        eng = st.engine
        grav, pay, band, _, ax = self.loads(eng.frames, eng.theta)
        load = grav + pay
        side = np.where(load > 0.0, -1.0, 1.0)
        springs = sim.cold_springs(st)
        xi = np.ones_like(springs.martensite)
        xi[..., 0] = np.where(side > 0, 0.0, 1.0)
        xi[..., 1] = np.where(side > 0, 1.0, 0.0)
        hot = SpringSet(
            element=springs.element, martensite=xi, memory=springs.memory,
            temperature=springs.temperature, mounted_length=springs.mounted_length,
            lever_arm=springs.lever_arm, drive=springs.drive,
        )  # fmt: skip
        available = hot.torque(eng.theta)
        margin = side * (available + load) - (self.tau_c + band)
        _, hp = self._axes(eng.frames, eng.theta)
        tip = eng.frames[-1, :3, 3]
        per_kg = np.abs(np.einsum("jhk,jk->jh", ax, _cross(tip - hp, self.g)))
        return margin, per_kg

    def start(self, eng: KinematicEngine) -> dict[str, FloatArray]:
        """The chain settles under its load with its springs cold (nothing driven yet)."""
        advance: Any = self.advance  # type: ignore[attr-defined]  # each solver's own
        out: dict[str, FloatArray] = advance(
            eng, 0.0, self.sim.sc.robot.control_period, self.sim.cold_springs()
        )
        return out

    def _forces(
        self, frames: FloatArray, cs: ContactSet, A: NDArray[np.int64], lv: FloatArray
    ) -> list[ContactForce]:
        """The contact forces of the active contacts (a self contact gives one on each link)."""
        r = self.sim.chain.segment_radius
        pos = lv > 0.0
        if not np.any(pos):
            return []
        i = A[pos]
        f = lv[pos]
        nrm = cs.normal[i]
        seg = cs.segment[i]
        oth = cs.other[i]
        own = oth >= 0
        if np.any(own):
            # the link pushed along the normal; a self contact's other link, pushed the other
            # way, in the order of the contacts (each self contact's two forces together)
            order = np.argsort(
                np.concatenate([np.arange(i.size), np.nonzero(own)[0]]), kind="stable"
            )
            segs = np.concatenate([seg, oth[own]])[order]
            pts = np.concatenate(
                [
                    cs.point[i] - r[seg][:, None] * nrm,
                    cs.other_point[i][own] + r[oth[own]][:, None] * nrm[own],
                ]
            )[order]
            nvs = np.concatenate([nrm, -nrm[own]])[order]
            force = np.concatenate([f, f[own]])[order]
            sup = np.concatenate([cs.support[i], cs.support[i][own]])[order]
        else:
            segs, nvs, force, sup = seg, nrm, f, cs.support[i]
            pts = cs.point[i] - r[seg][:, None] * nrm
        j = segs // 2
        sides = self.sim.sides_of(frames, j, -nvs)
        return ContactForce.many(j, segs % 2 == 1, sides, sup, pts, nvs, force)

    def _jacobian(
        self,
        idx: list[tuple[int, int]],
        first: FloatArray,
        ax: FloatArray,
        k_rate: FloatArray,
        dt: float,
        numpy: bool = False,
    ) -> FloatArray:
        """``d D_q / d theta_u`` among the hinges ``idx`` (m, m), N m/rad: the springs' rates and
        the damping on the diagonal, and the gravity torque's derivatives (turning the masses
        distal of hinge ``u`` about ``a_u`` and, for ``u`` before ``q``, hinge ``q``'s axis).
        A compiled kernel (:func:`~tendrilsim.robot.engines._kernels.gravity_jacobian`) unless
        the kernels are interpreted or ``numpy`` (its reference)."""
        g = self.g
        m = len(idx)
        I = np.array([j for j, _ in idx], dtype=np.int64)
        Hh = np.array([h for _, h in idx], dtype=np.int64)
        arm = self.arm[I, Hh]
        diag = -arm * arm * (k_rate[I, Hh, 0] + k_rate[I, Hh, 1]) - self.damp[I, Hh] / dt
        if self._compiled and not numpy:
            return np.asarray(gravity_jacobian(I, Hh, first, ax, g, diag))
        a = ax[I, Hh]  # (m, 3)
        W = first[I]  # distal first moments about each hinge point
        ga, gW, aW = a @ g, W @ g, np.einsum("qk,qk->q", a, W)
        aa = a @ a.T
        # (b x W) x g = W (g . b) - b (g . W): turning the masses distal of hinge u about a_u
        J_dist = (a @ W.T) * ga[None, :] - aa * gW[None, :]
        # hinge u before hinge q turns q's axis as well as its masses
        Y = _cross(a, _cross(W, g[None, :]))  # a_q x (W_q x g)
        J_prox = (Y @ a.T) + aW[:, None] * ga[None, :] - aa * gW[:, None]
        same = I[None, :] == I[:, None]
        distal = (I[None, :] > I[:, None]) | (same & (Hh[None, :] >= Hh[:, None]))
        J = np.where(distal, J_dist, J_prox)
        J[np.arange(m), np.arange(m)] += diag
        return np.asarray(J)

    def _move_many(
        self, eng: KinematicEngine, idx: list[tuple[int, int]], targets: list[float]
    ) -> None:
        """Move several hinges at once where the chain then touches nothing; else one by one."""
        sim = self.sim
        old = eng.theta.copy()
        for (j, h), x in zip(idx, targets, strict=True):
            eng.theta[j, h] = x
        j0 = min(j for j, _ in idx)
        work = sim.chain.frames_from(eng.frames.copy(), j0, eng.theta)
        free = (
            sim.chain.clearance(work, sim.shapes, sim.moved_from(j0)) >= -_TOUCH_TOL
            and sim._self_gap(work) >= -_TOUCH_TOL
        )
        if free:
            eng.frames[:] = work
            for (j, h), x in zip(idx, targets, strict=True):
                if x != old[j, h]:
                    eng.moved = True
                eng.blocked[j, h] = False
                eng.at_stop[j, h] = abs(x) >= float(self.stop[j, h]) - 1e-12
            return
        eng.theta[:] = old
        for (j, h), x in zip(idx, targets, strict=True):
            self._move(eng, j, h, x)

    def _move(self, eng: KinematicEngine, j: int, h: int, target: float) -> None:
        """Move hinge (j, h) toward ``target`` as far as the shapes allow."""
        sim = self.sim
        old = float(eng.theta[j, h])
        if target == old:
            return
        angle, blocked = sim._limit_by_contact(
            eng.frames, eng.theta, j, h, target, bool(eng.blocked[j, h])
        )
        if blocked:
            self.block_dir[j, h] = math.copysign(1.0, target - old)
        eng.blocked[j, h] = blocked
        if angle != old:
            eng.moved = True
            eng.theta[j, h] = angle
            sim.chain.frames_from(eng.frames, j, eng.theta)
        eng.at_stop[j, h] = abs(angle) >= float(self.stop[j, h]) - 1e-12
