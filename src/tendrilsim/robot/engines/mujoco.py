"""The ``mujoco`` robot engine: rigid multibody dynamics with contact and friction (optional extra).

The chain is the MJCF model of :func:`tendrilsim.export._robot_mjcf.robot_mjcf` (two rigid links
per module, hinges with their stop, damping and friction loss, the shapes, the table, gravity,
the switches' touch sensors, a fixed tendon per spring). Every control period
:meth:`MujocoEngine.advance` integrates MuJoCo at its own timestep (:func:`physics_timestep`:
equal steps of at most 2 ms) under the springs of the :class:`~tendrilsim.robot.engines.SpringSet`:

- **Each spring acts along its line of action every physics step** with the SMA element's force
  at the spring's current length. Where the element is elastic over the whole hinge range at its
  thermal state (its force is ``k(xi) (L - L_rest)`` from ``-stop`` to ``+stop``: the paper's
  spring always is), the spring is MuJoCo's own tendon spring with that stiffness and rest length,
  evaluated by MuJoCo at the tendon's length each step (``spring_mode = "tendon"``). Elsewhere
  (detwinning, or a wire that goes slack in the range) the engine steps MuJoCo one step at a time
  and sets each tendon's motor to the element's force at its current length
  (``spring_mode = "element"``): exact, and slower.
- **Outputs.** Hinge angles; every contact with a shape, the table or the chain itself, with its
  normal and friction force (``mj_contactForce``) and whether it slides (friction at its Coulomb
  bound and a tangential speed above :data:`SLIP_SPEED`); the lateral switches from the touch
  sensors and the contacts within the switch's reach (``threshold``); every torque term about
  every hinge (:data:`~tendrilsim.robot.engines.TORQUE_TERMS`) from MuJoCo's generalized forces:
  their sum is ``M theta'' + c(theta, theta')``, zero once the chain has settled.

MuJoCo is imported when the engine is built; without it the run stops with an error naming the
``physics`` extra.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.errors import InputError
from tendrilsim.export._robot_mjcf import RobotMJCF, physics_timestep, robot_mjcf
from tendrilsim.robot.engines._protocol import (
    ENGINES,
    TORQUE_TERMS,
    ContactForce,
    EngineState,
    SpringSet,
)

__all__ = ["SETTLE_SPEED", "SLIP_SPEED", "MujocoEngine", "import_mujoco"]

FloatArray = NDArray[np.float64]

#: a contact whose friction is at its Coulomb bound slips above this tangential speed, m/s
SLIP_SPEED = 1.0e-4
#: the SMA element counts as elastic over the hinge range when it agrees with its linear law
#: ``k (L - L_rest)`` to this relative tolerance at the stop angles and at the angle now
_LINEAR_RTOL = 1e-9
#: a hinge counts as moved when it turns more than this in a control period, rad: MuJoCo's soft
#: contacts creep under a static load (about 2e-5 rad/s on the pole example), which is rest
_MOVE_TOL = 1e-4
#: a stop may be overrun by this much in a period (rad, 0.25 deg) before the period is integrated
#: again with shorter physics steps, at most STOP_REFINE times (4 times shorter each)
STOP_TOL = math.radians(0.25)
STOP_REFINE = 2
#: the chain has settled when its kinetic energy is below ``M v^2 / 2`` for this speed ``v``
#: (m/s), ``M`` the mass of the chain and the payload: on average slower than 1 mm/s
SETTLE_SPEED = 1.0e-3


def import_mujoco() -> Any:
    """The ``mujoco`` module, or an :class:`InputError` naming the extra to install."""
    try:
        import mujoco
    except ImportError:
        raise InputError(
            "robot.engine = 'mujoco' needs MuJoCo, an optional extra: pip install "
            "'tendrilsim[physics]' (or choose engine = 'statics' or 'kinematic')"
        ) from None
    return mujoco


class MujocoEngine:
    """Advances the robot's chain in MuJoCo one control period at a time.

    Parameters
    ----------
    simulator : RobotSimulator
        Its scenario (``sc``), module count ``n`` and hinges per module ``H``.
    """

    name = "mujoco"

    def __init__(self, simulator: Any) -> None:
        self.mj = import_mujoco()
        self.sim = simulator
        self.sc = simulator.sc
        self.n, self.H = int(simulator.n), int(simulator.H)
        mods = self.sc.robot.modules
        self._ideal = np.array([m.actuator.model == "ideal" for m in mods], dtype=bool)
        self._rate = np.array(
            [float(m.actuator.rate) if m.actuator.model == "ideal" else 0.0 for m in mods]
        )
        self.model: Any = None
        self.data: Any = None
        self.spec: RobotMJCF | None = None
        self.base = np.eye(4)
        self.steps_total = 0
        self.refined_periods = 0
        #: the largest overrun of a stop in any period, as integrated, rad
        self.worst_overrun = 0.0
        self.mode_steps = {"tendon": 0, "element": 0}

    # ---------------------------------------------------------------------------------------------
    def build(self, base: FloatArray, theta: FloatArray) -> None:
        """Compile the model with the chain's base at ``base`` and the hinges at ``theta``."""
        mj = self.mj
        self.base = np.asarray(base, dtype=float).copy()
        self.spec = robot_mjcf(self.sc, self.base, theta, segments=True)
        self.model = self.spec.compile(mj)
        self.data = mj.MjData(self.model)
        m = self.model
        sp = self.spec
        self._jid = np.array(
            [m.joint(sp.name(j, nm)).id for j, hs in enumerate(sp.joints) for nm in hs],
            dtype=np.int64,
        )
        self._qadr = np.asarray(m.jnt_qposadr[self._jid], dtype=np.int64)
        self._dadr = np.asarray(m.jnt_dofadr[self._jid], dtype=np.int64)
        self._ten = np.array(
            [
                [[m.tendon(sp.name(j, t)).id for t in ps] for ps in hs]
                for j, hs in enumerate(sp.tendons)
            ],
            dtype=np.int64,
        )
        self._act = np.array(
            [
                [[m.actuator(sp.name(j, t)).id for t in ps] for ps in hs]
                for j, hs in enumerate(sp.tendons)
            ],
            dtype=np.int64,
        )
        self._geom_owner: dict[int, tuple[Any, Any]] = {
            m.geom(nm if isinstance(who[0], str) else sp.name(int(who[0]), nm)).id: who
            for nm, who in sp.geoms.items()
        }
        self._touch: list[dict[int, list[int]]] = [
            {
                side: [int(m.sensor_adr[m.sensor(sp.name(j, f"{s}_touch")).id]) for s in sites]
                for side, sites in sides.items()
            }
            for j, sides in enumerate(sp.touch)
        ]
        self._payload = (
            -1 if sp.payload_body is None else m.body(sp.name(self.n - 1, sp.payload_body)).id
        )
        # ideal actuators: the joint equality of each hinge and its commanded angle (rad)
        self._drive = np.array(
            [
                [m.equality(sp.name(j, nm)).id for nm in hs] if hs else [-1] * self.H
                for j, hs in enumerate(sp.drives)
            ],
            dtype=np.int64,
        ).reshape(self.n, self.H)
        self._goal = np.asarray(theta, dtype=float).reshape(self.n, self.H).copy()
        self._ideal_ten = np.broadcast_to(self._ideal[:, None, None], (self.n, self.H, 2)).ravel()
        # the chain's mass (and the payload's): the kinetic-energy bound of a settled chain
        self._mass = float(np.sum(m.body_mass))
        self._basal = np.array(
            [m.body(sp.name(j, f"m{j}_basal")).id for j in range(self.n)], dtype=np.int64
        )
        # what the switches sense: the supports and obstacles (not the table, not the chain)
        self._shape_geoms = [gid for gid, who in self._geom_owner.items() if who[0] == "support"]
        self._sensing = [
            [m.geom(sp.name(j, f"m{j}_basal")).id]
            + ([m.geom(sp.name(j, f"m{j}_upper")).id] if md.sensors.span == "body" else [])
            for j, md in enumerate(self.sc.robot.modules)
        ]
        self._thr = np.array([float(md.sensors.threshold) for md in self.sc.robot.modules])
        self._span_body = [md.sensors.span == "body" for md in self.sc.robot.modules]
        self._stop = np.array([float(md.limit_angle) for md in self.sc.robot.modules])
        self.data.qpos[self._qadr] = np.asarray(theta, dtype=float).ravel()
        self._forward()

    def _forward(self) -> None:
        """Every quantity at the state reached, with the energy (off while stepping: it costs)."""
        mj, m = self.mj, self.model
        energy = int(mj.mjtEnableBit.mjENBL_ENERGY)
        sensor = int(mj.mjtDisableBit.mjDSBL_SENSOR)
        m.opt.enableflags |= energy
        m.opt.disableflags &= ~sensor
        mj.mj_forward(m, self.data)
        m.opt.enableflags &= ~energy
        m.opt.disableflags |= sensor  # the touch sensors are read once per control period

    @property
    def settled_energy(self) -> float:
        """Kinetic energy below which the chain has settled, J: ``M SETTLE_SPEED^2 / 2``."""
        return 0.5 * self._mass * SETTLE_SPEED**2

    @property
    def timestep(self) -> float:
        """The physics timestep, s."""
        return float(self.model.opt.timestep) if self.model is not None else math.nan

    def theta(self) -> FloatArray:
        """Hinge angles now, shape (n, H), rad."""
        return np.asarray(self.data.qpos[self._qadr], dtype=float).reshape(self.n, self.H)

    # ---------------------------------------------------------------------------------------------
    def start(self, t: float, base: FloatArray, theta: FloatArray) -> EngineState:
        """Build the model at the first contact's pose; the state there (nothing driven)."""
        self.build(base, theta)
        return self._state(np.asarray(theta, dtype=float).reshape(self.n, self.H), 0)

    def advance(self, t: float, dt: float, springs: SpringSet) -> EngineState:
        """Integrate MuJoCo from ``t`` to ``t + dt`` under ``springs``; the state then."""
        if self.model is None:
            raise RuntimeError("MujocoEngine.advance before start")
        mj, m, d = self.mj, self.model, self.data
        assert self.spec is not None
        h, k = physics_timestep(dt, self.spec.max_step)
        m.opt.timestep = h
        before = self.theta()
        ten, act = self._ten.ravel(), self._act.ravel()
        # ideal actuators: the commanded angle turns at the rate while one side is driven
        turn = np.zeros((self.n, self.H))
        if np.any(self._ideal):
            on = springs.drive > 0
            turn = np.where(on[..., 0] & ~on[..., 1], 1.0, np.where(on[..., 1] & ~on[..., 0],
                                                                    -1.0, 0.0))  # fmt: skip
            turn = turn * (self._rate * self._ideal)[:, None]
        stop = self._stop[:, None]
        turning = bool(np.any(turn != 0.0))
        linear = None if springs.element is None else self._linear(springs)
        if springs.element is None:  # ideal actuators only: no springs
            m.tendon_stiffness[ten] = 0.0
            d.ctrl[act] = 0.0
        elif linear is not None:
            K, rest = linear
            K = np.where(self._ideal_ten, 0.0, K.ravel())
            m.tendon_stiffness[ten] = K
            L0 = springs.mounted_length.ravel()
            m.tendon_lengthspring[ten, 0] = rest.ravel() - L0
            m.tendon_lengthspring[ten, 1] = rest.ravel() - L0
            d.ctrl[act] = 0.0
        else:
            m.tendon_stiffness[ten] = 0.0
        element = springs.element is not None and linear is None
        eqs = self._drive[self._ideal].ravel()
        stops = np.broadcast_to(self._stop[:, None], (self.n, self.H)).ravel()

        def integrate(hh: float, kk: int) -> float:
            """``kk`` steps of ``hh``; the largest overshoot of a stop on the way, rad."""
            peak = -math.inf
            for _ in range(kk):
                if element:
                    F = np.where(self._ideal_ten, 0.0, springs.forces(self.theta()).ravel())
                    d.ctrl[act] = -F  # a tension shortens the tendon
                if turning:
                    self._goal = np.clip(self._goal + turn * hh, -stop, stop)
                    m.eq_data[eqs, 0] = self._goal[self._ideal].ravel()
                mj.mj_step(m, d)
                peak = max(peak, float(np.max(np.abs(d.qpos[self._qadr]) - stops)))
            return peak

        # a period in which a hinge runs more than STOP_TOL past its stop (an impact: the stop
        # engages only once the hinge is past it) is integrated again from its start with
        # physics steps 4 and 16 times shorter and the stops' time constant two of them
        bits = int(mj.mjtState.mjSTATE_INTEGRATION)
        saved = np.empty(mj.mj_stateSize(m, bits))
        mj.mj_getState(m, d, saved, bits)
        goal0, solref0 = self._goal.copy(), m.jnt_solref[self._jid].copy()
        for level in range(STOP_REFINE + 1):
            hh, kk = h / 4**level, k * 4**level
            m.opt.timestep = hh
            if level:
                m.jnt_solref[self._jid, 0] = np.minimum(solref0[:, 0], 2.0 * hh)
            overrun = integrate(hh, kk)
            if overrun <= STOP_TOL or level == STOP_REFINE:
                break
            mj.mj_setState(m, d, saved, bits)
            self._goal = goal0.copy()
        m.jnt_solref[self._jid] = solref0
        m.opt.timestep = h
        k = kk
        self.refined_periods += int(level > 0)
        self.worst_overrun = max(self.worst_overrun, overrun)
        self.mode_steps["element" if element else "tendon"] += k
        self.steps_total += k
        self._forward()
        st = self._state(before, k)
        return st

    def _linear(self, springs: SpringSet) -> tuple[FloatArray, FloatArray] | None:
        """(stiffness, rest length) of every spring if the element is elastic over the range."""
        el = springs.element
        assert el is not None
        xi, mem = springs.martensite, springs.memory
        K = np.broadcast_to(el.stiffness(xi), xi.shape)
        rest = np.broadcast_to(el.rest_length(xi, mem), xi.shape)
        stop = np.broadcast_to(self._stop[:, None], (self.n, self.H))
        for th in (-stop, stop, self.theta()):
            L = springs.lengths(th)
            F = el.force(L, xi, mem)
            lin = K * (L - rest)
            if not np.allclose(F, lin, rtol=_LINEAR_RTOL, atol=1e-12 * float(np.max(K) + 1.0)):
                return None
        return np.asarray(K, dtype=float), np.asarray(rest, dtype=float)

    # ---------------------------------------------------------------------------------------------
    def _jt(self, rows: NDArray[np.bool_]) -> FloatArray:
        """``J^T f`` over the chosen constraint rows, at the hinges: shape (n, H), N m."""
        m, d = self.model, self.data
        nefc = int(d.nefc)
        out = np.zeros(m.nv)
        if nefc and np.any(rows):
            f = np.where(rows, d.efc_force[:nefc], 0.0)
            self.mj.mj_mulJacTVec(m, d, out, f)
        return np.asarray(out[self._dadr]).reshape(self.n, self.H)

    def _gravity(self) -> tuple[FloatArray, FloatArray]:
        """Torques of gravity on the chain and on the payload about each hinge, (n, H) each."""
        m, d = self.model, self.data
        g = np.asarray(m.opt.gravity, dtype=float)
        body = m.jnt_bodyid[self._jid]
        anchor = d.xanchor[self._jid]
        axis = d.xaxis[self._jid]
        M = m.body_subtreemass[body][:, None]
        com = d.subtree_com[body]
        tau = np.einsum("ij,ij->i", axis, np.cross(com - anchor, M * g))
        pay = np.zeros_like(tau)
        if self._payload >= 0:
            mp = float(m.body_mass[self._payload])
            rp = d.xipos[self._payload]
            w = np.broadcast_to(mp * g, anchor.shape)
            pay = np.einsum("ij,ij->i", axis, np.cross(rp - anchor, w))
        return (tau - pay).reshape(self.n, self.H), pay.reshape(self.n, self.H)

    def _state(self, before: FloatArray, steps: int) -> EngineState:
        mj, m, d = self.mj, self.model, self.data
        theta = self.theta()
        n, H = self.n, self.H
        nefc = int(d.nefc)
        etype = np.asarray(d.efc_type[:nefc])
        eid = np.asarray(d.efc_id[:nefc])
        contact_types = (
            int(mj.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS),
            int(mj.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL),
            int(mj.mjtConstraint.mjCNSTR_CONTACT_ELLIPTIC),
        )
        is_contact = np.isin(etype, contact_types)
        # which contact rows touch the table
        table_con = np.zeros(int(d.ncon), dtype=bool)
        contacts: list[ContactForce] = []
        pressed = np.zeros(n, dtype=bool)
        side_of = np.zeros(n, dtype=np.int64)
        f6 = np.zeros(6)
        ncon = int(d.ncon)
        geom = np.asarray(d.contact.geom[:ncon]).reshape(-1, 2)
        frames = np.asarray(d.contact.frame[:ncon]).reshape(-1, 3, 3)
        points = np.asarray(d.contact.pos[:ncon]).reshape(-1, 3)
        adr = np.asarray(d.contact.efc_address[:ncon])
        excl = np.asarray(d.contact.exclude[:ncon])
        dims = np.asarray(d.contact.dim[:ncon])
        mus = np.asarray(d.contact.friction[:ncon]).reshape(-1, 5)[:, 0]
        efc_vel = np.asarray(d.efc_vel[:nefc])
        self._Rb = np.asarray(d.xmat[self._basal]).reshape(n, 3, 3)
        for i in range(ncon):
            g1, g2 = int(geom[i, 0]), int(geom[i, 1])
            o1, o2 = self._geom_owner.get(g1), self._geom_owner.get(g2)
            if o1 is None or o2 is None:
                continue
            if o1[0] == "table" or o2[0] == "table":
                table_con[i] = True
            frame = frames[i]
            active = int(excl[i]) == 0 and int(adr[i]) >= 0
            if not active:
                continue
            mj.mj_contactForce(m, d, i, f6)
            f_on_2 = frame.T @ f6[:3]  # world force on geom2 (the normal points 1 -> 2)
            # MuJoCo's relative tangential velocity at the contact (its friction rows' J v)
            a0 = int(adr[i])
            v_t = math.hypot(*efc_vel[a0 + 1 : a0 + int(dims[i])]) if dims[i] > 1 else 0.0
            mu = float(mus[i])  # the pair's (the scenario's combined) coefficient
            for own, other, sgn in ((o1, o2, -1.0), (o2, o1, 1.0)):
                if isinstance(own[0], str):
                    continue  # a shape or the table
                j, elem = int(own[0]), str(own[1])
                nrm = sgn * frame[0]  # unit normal from the other body toward this module
                side = self._side(j, -nrm)
                f = sgn * f_on_2
                fn = float(f @ nrm)
                ft = f - fn * nrm
                at_bound = fn > 0 and math.sqrt(float(ft @ ft)) >= (1.0 - 1e-3) * mu * fn
                slipping = bool(at_bound and v_t > SLIP_SPEED)
                if other[0] == "support":
                    sup = int(other[1])
                elif other[0] == "table":
                    sup = -1
                else:
                    sup = -2
                contacts.append(
                    ContactForce(
                        module=j, element=elem, side=side, support=sup,
                        point=points[i].copy(), normal=nrm.copy(),
                        normal_force=max(fn, 0.0), friction=ft, slipping=slipping,
                    )
                )  # fmt: skip
        # the switches: a shape within the switch's reach (threshold) of a sensing link, on a
        # lateral side (mj_geomDistance: MuJoCo's own distance, also for the first basal element,
        # which is welded to the world and so has no contacts), or a touch sensor pressed
        ft6 = np.zeros(6)
        self._reach: list[tuple[int, FloatArray, FloatArray] | None] = [None] * n
        for j, gids in enumerate(self._sensing):
            best = math.inf
            for gid in gids:
                for sid in self._shape_geoms:
                    dist = float(mj.mj_geomDistance(m, d, gid, sid, self._thr[j] + 1e-6, ft6))
                    if dist > self._thr[j] + 1e-12 or dist >= best:
                        continue
                    toward = ft6[3:] - ft6[:3]  # from the link's nearest point to the shape's
                    if float(toward @ toward) < 1e-24:  # touching or inside: from the link's axis
                        toward = ft6[:3] - d.geom_xpos[gid]
                    side = self._side(j, toward)
                    if side != 0:
                        best = dist
                        pressed[j] = True
                        side_of[j] = side
                        self._reach[j] = (sid, ft6[:3].copy(), toward.copy())
        # a switch pressed by reach (no force yet) is reported as a contact carrying nothing, so
        # that the loop knows the shape, point and normal it met
        lateral = {c.module for c in contacts if c.side != 0 and c.support >= 0}
        for jj in np.nonzero(pressed)[0]:
            reach = self._reach[int(jj)]
            if int(jj) not in lateral and reach is not None:
                sid, point, toward = reach
                u = toward / max(float(np.linalg.norm(toward)), 1e-300)
                who = self._geom_owner[sid]
                contacts.append(
                    ContactForce(
                        module=int(jj), element="basal", side=int(side_of[jj]),
                        support=int(who[1]) if who[0] == "support" else -1, point=point,
                        normal=-u, normal_force=0.0,
                    )
                )  # fmt: skip
        # a switch is pressed by a support (not by the table or the chain, which its touch
        # sensor also feels): the reach above, or a support's force on a lateral side of a
        # sensing link
        for c in contacts:
            if (c.support >= 0 and c.side != 0 and c.normal_force > 0 and not pressed[c.module]
                    and (c.element == "basal" or self._span_body[c.module])):  # fmt: skip
                pressed[c.module] = True
                side_of[c.module] = c.side
        touch = np.asarray(d.sensordata)
        readings: list[dict[int, float]] = []
        for j in range(n):
            rd = {sd: float(sum(touch[q] for q in adrs)) for sd, adrs in self._touch[j].items()}
            readings.append(rd)
        # torques about every hinge
        con_rows = is_contact & np.isin(eid, np.nonzero(~table_con)[0]) if nefc else is_contact
        tab_rows = is_contact & np.isin(eid, np.nonzero(table_con)[0]) if nefc else is_contact
        grav, pay = self._gravity()
        drive = (
            self._jt(etype == int(mj.mjtConstraint.mjCNSTR_EQUALITY))
            if np.any(self._ideal) else np.zeros((n, H))
        )  # fmt: skip
        torques = {
            "spring": (d.qfrc_spring[self._dadr] + d.qfrc_actuator[self._dadr]).reshape(n, H)
            + drive,
            "gravity": grav,
            "payload": pay,
            "table": self._jt(tab_rows),
            "friction": self._jt(etype == int(mj.mjtConstraint.mjCNSTR_FRICTION_DOF)),
            "damping": np.asarray(d.qfrc_damper[self._dadr]).reshape(n, H),
            "contact": self._jt(con_rows),
            "stop": self._jt(etype == int(mj.mjtConstraint.mjCNSTR_LIMIT_JOINT)),
        }
        assert set(torques) == set(TORQUE_TERMS)
        lim_rows = (etype == int(mj.mjtConstraint.mjCNSTR_LIMIT_JOINT)) & (
            np.abs(d.efc_force[:nefc]) > 0
        )
        at_stop = np.zeros(n * H, dtype=bool)
        lim_joint = eid[lim_rows]
        for q, jid in enumerate(self._jid):
            at_stop[q] = bool(np.any(lim_joint == jid))
        at_stop = at_stop.reshape(n, H) | (np.abs(theta) >= self._stop[:, None] - 1e-9)
        spring = torques["spring"]
        held = torques["contact"] + torques["table"]
        blocked = (
            (held * spring < 0) & (np.abs(held) >= 0.1 * np.abs(spring)) & (np.abs(spring) > 0)
        )
        per_module = np.zeros(n)
        for c in contacts:
            per_module[c.module] += c.normal_force
        info: dict[str, Any] = {
            "contact_force": per_module,
            "physics_steps": steps,
            "timestep": self.timestep,
            "kinetic_energy": float(d.energy[1]),
            "potential_energy": float(d.energy[0]),
            "touch": readings,
            "spring_mode": dict(self.mode_steps),
            "qvel": np.asarray(d.qvel[self._dadr]).reshape(n, H).copy(),
        }
        return EngineState(
            theta=theta.copy(), base=self.base.copy(), contacts=contacts, pressed=pressed,
            side=side_of, torques=torques, blocked=blocked, at_stop=at_stop,
            moved=bool(np.max(np.abs(theta - before), initial=0.0) > _MOVE_TOL
                       or info["kinetic_energy"] > self.settled_energy),
            info=info,
        )  # fmt: skip

    def summary_info(self) -> dict[str, Any]:
        """What the run's summary records about the engine (``summary["engine"]``)."""
        assert self.spec is not None
        h, k = physics_timestep(self.sc.robot.control_period, self.spec.max_step)
        return {
            "physics_timestep": h,
            "steps_per_control_period": k,
            "physics_steps": self.steps_total,
            "spring_mode_steps": dict(self.mode_steps),
            "refined_periods": self.refined_periods,
            "stop_overrun": max(self.worst_overrun, 0.0),
            "contact": {"cone": "elliptic", "impratio": 10.0},
        }

    def _side(self, j: int, d_world: FloatArray) -> int:
        """The lateral side of module ``j`` facing the direction ``d_world`` (0: front, back)."""
        R = self._Rb[j]
        dx = float(d_world[0] * R[0, 0] + d_world[1] * R[1, 0] + d_world[2] * R[2, 0])
        dy = float(d_world[0] * R[0, 1] + d_world[1] * R[1, 1] + d_world[2] * R[2, 1])
        if abs(dx) >= abs(dy):
            return 1 if dx > 0 else -1
        return 0 if self.H == 1 else (2 if dy > 0 else -2)


ENGINES.add("mujoco", MujocoEngine)
