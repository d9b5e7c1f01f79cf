"""A Cosserat-rod reference for the ``elastic`` coiling law (issue 20), on PyElastica.

A tendril of length ``L`` and radius ``r`` arrives, straight, at a cylindrical support of radius
``R``: it is tangent to the offset cylinder (radius ``a = R + r``) at arc length ``s_c`` with the
heading ``alpha0`` from the support's axis. With ``stem = "held"`` (the default) the stem part
(``s < s_c``) is held where it touched, as tendrilsim's kinematic chain holds it, and the GC part
alone is the rod, clamped at the contact point along the arrival direction; with
``stem = "elastic"`` the whole rod is clamped at the stem (the curl then levers the compliant stem
part off the support). Then the reflex switches the rod's rest curvature ``kappa0`` on, node
after node, from the contact point toward the tip, each ramped in over ``ramp_time``: one node
every ``reflex_time / nodes`` (``reflex = "schedule"``), or, as tendrilsim's reflex bends a
section once the one before touches, a node once it touches the support (``reflex = "touch"``).
The direction of the rest curvature:

``"sensed"``
    during the reflex, at every step, toward the support's axis (the component of the direction
    to the axis normal to the rod's tangent), in the element's material frame: the curvature
    follows the stimulus, with a lag ``sense_time``, where the node senses the support (its
    elements within ``sense_gap`` r of its surface); a node that has lifted off holds its last
    direction in the material. (Following the axis from afar is a follower load: it pumps energy
    into the free part, which flutters and diverges -- a tendril senses by touch.) Once the
    reflex is over (``hold``), the direction is held in the material: the coiled part lignifies
    (a plant) or its set is fixed (an SMA element), so the final problem is conservative and
    comes to rest; ``hold = "never"`` keeps following (a follower load to the end).
``"material"``
    toward the axis at the moment the node switches on, then fixed in the material frame (an SMA
    wire trained into a coil).

Gravity is off. PyElastica's rod-cylinder contact is a penalty spring with damping, acting on each
element's segment (:func:`element_gaps`); its stiffness is sized for the free tip's boundary
layer (:func:`_contact_stiffness`, penetration ``penetration_target r``). Its friction is the
smaller of a viscous slip force and ``mu`` times the normal force (regularised Coulomb, zero at
zero slip velocity, so it slows slip but cannot hold a static shape away from the frictionless
equilibrium). The rod's own turns touch through PyElastica's self-contact. A uniform linear damper
(``AnalyticalLinearDamper``, ``2 damping_ratio`` times the free GC part's lowest bending frequency:
overdamped, so the reflex's path is quasi-static) and PyElastica's ``LaplaceDissipationFilter``
(order 5: it damps the short waves, which the uniform damper leaves nearly undamped on a fine rod)
take the rod to a static shape; both act on the velocities only, so neither changes a static
shape. The time step (:func:`stable_dt`) is 0.4 of Position Verlet's limit ``2 / omega`` on the
rod's fastest mode (:func:`mode_frequencies`: the stretch wave ``2 sqrt(E / rho) / dx`` or the
contact spring); the friction's viscous slip coefficient is set from the step so that it is
stable too. The run goes on until the shape has not changed over the last ``check_window``
seconds (largest node displacement below ``settle_tol`` of the rod's radius) and the kinetic
energy is below 1e-9 of the rest curvature's bending energy (:func:`energy_scale`), or until
``max_time``: :attr:`RodResult.settled` says which.

Material (documented, not the paper's): ``E = 10 MPa`` (a soft tendril or elastomer), Poisson
ratio ``nu = 1/3`` (so ``GJ / EI = 1 / (1 + nu) = 0.75``, the law's default twist ratio), density
1000 kg/m^3. A static shape with gravity off does not depend on ``E`` or the density, only on
``GJ/EI`` and the contact's penalty (its penetration is reported).

Measured on the settled rod (:func:`measure`): turns about the support's axis from the contact
point's material point ``s_c`` to the tip, the heading (pitch angle from the axis) over the wrap,
the wrapped length (elements within ``contact_tol`` of the offset surface), the self-distance
(closest centre lines more than half a turn apart), the penetration, and grip or lift-off.

Run ``python validation/rod_reference.py`` for one case; ``validation/coil_table.py`` prints the
comparison table of ``docs/paper-comparison.md``.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from tendrilsim.geometry import chain_self_distance

__all__ = [
    "RodCase",
    "RodResult",
    "element_gaps",
    "element_length",
    "gc_elements",
    "heading_elastica",
    "measure",
    "mode_frequencies",
    "node_arclength",
    "run_rod",
    "stable_dt",
]

E_DEFAULT = 10e6  # Pa
NU_DEFAULT = 1.0 / 3.0
RHO_DEFAULT = 1000.0  # kg/m^3


@dataclass(frozen=True)
class RodCase:
    """One rod run (SI units).

    ``n_elements`` elements over the whole length ``L`` (the resolution ``dx = L / n``; with
    ``stem = "held"`` the GC part alone is the rod, in ``round((L - s_c) / dx)`` elements of
    :func:`element_length`); ``dt`` the time step (s).
    """

    L: float = 50e-3
    R: float = 1e-3
    r: float = 0.25e-3
    s_c: float = 24.59e-3
    alpha0: float = math.radians(35.0)
    kappa0: float = 480.0
    frame: str = "sensed"
    mu: float = 0.0
    n_elements: int = 100
    dt: float = 0.0  # s; 0 = stable_dt(case): a fixed fraction of the fastest mode's period
    E: float = E_DEFAULT
    nu: float = NU_DEFAULT
    rho: float = RHO_DEFAULT
    reflex_time: float = 0.2  # s: the reflex sweeps from the contact to the tip
    ramp_time: float = 0.02  # s: each node's rest curvature ramps in over this
    sense_time: float = 0.01  # s: the sensed direction follows the stimulus with this lag
    sense_gap: float = 4.0  # of r: a node whose elements come this near the support's surface
    # senses it (at 1 r, nodes that bounced off the stiff contact held their curvature in the
    # material and the rod rolled off the support)
    reflex: str = "schedule"  # "schedule": one node every reflex_time / nodes; "touch": a node
    # switches on once it touches (tendrilsim's reflex; it stalls where the rod floats off)
    damping: float = 0.0  # 1/s (times the element mass): 0 = 2 damping_ratio omega_1
    damping_ratio: float = 5.0  # of the free GC part's lowest bending mode omega_1: overdamped,
    # so the reflex's path is quasi-static (at 1, critical, the gripping rows' transient snapped:
    # row 2 was flung off the support at 100 elements and landed on other shapes at 25 and 50)
    filter_order: int = 5  # PyElastica's LaplaceDissipationFilter on the velocities (0: none)
    courant: float = 0.4  # the automatic dt: this fraction of Position Verlet's limit 2/omega
    check_window: float = 0.1  # s
    settle_tol: float = 0.01  # of r: largest node displacement over check_window
    max_time: float = 3.0  # s
    contact_tol: float = 0.05  # of r: a node within this of the offset surface is in contact
    self_contact: bool = True
    penetration_target: float = 0.03  # of r: the penalty is sized for the tip's boundary layer
    # to sink this deep (_contact_stiffness)
    hold: str = "reflex"  # when the sensed direction is held in the material (lignified):
    # "reflex": every node, hold_lag after the reflex's last ramp ended; "node": each node,
    # hold_lag after its own ramp ended; "never": it follows the stimulus to the end (a follower
    # load: the pressing rows crawl and do not come to rest)
    hold_lag: float = 0.05  # s
    stem: str = "held"  # "held": the stem part (arc length < s_c) is held at the touch, as
    # tendrilsim's kinematic chain holds it, and only the GC part is a rod, clamped at the
    # contact point; "elastic": the whole rod, clamped at the stem (the curl levers the
    # compliant stem part off the support: the rod flails and, at 50 elements, is flung off)


@dataclass
class RodResult:
    """What :func:`run_rod` measured on the settled rod."""

    case: RodCase
    turns: float
    heading: float  # rad, median over the wrapped nodes of the last half of the GC part
    wrapped_length: float  # m
    contact_fraction: float  # of the GC part's nodes
    self_distance: float  # m (inf: no pair within reach)
    grip: bool
    settled: bool
    sim_time: float  # s
    wall_time: float  # s
    kinetic_energy: float  # J
    elastic_energy: float  # J
    shape_change: float  # m, largest node displacement over the last check window
    penetration: float  # m, deepest node inside the offset surface
    twist_angle: float  # rad: largest angle of the curvature vector off the helix's binormal
    reflex_reached: float  # m: arc length of the last node the reflex switched on
    reflex_done: bool  # the reflex reached the last node
    positions: np.ndarray = field(repr=False)
    velocities: np.ndarray = field(repr=False)  # (3, nodes), m/s, at the end

    def row(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("positions")
        d.pop("velocities")
        d["case"] = asdict(self.case)
        return d


def _lazy_elastica() -> Any:
    try:
        import elastica as ea
    except ImportError as exc:  # pragma: no cover - the extra is missing
        raise ImportError(
            "the rod reference needs PyElastica: pip install 'tendrilsim[validation]'"
        ) from exc
    return ea


def gc_elements(case: RodCase) -> int:
    """The number of elements of the modelled rod: ``n_elements`` (``stem = "elastic"``) or the
    GC part's share of them, ``round((L - s_c) n / L)`` (``stem = "held"``)."""
    if case.stem == "elastic":
        return case.n_elements
    return max(2, round((case.L - case.s_c) * case.n_elements / case.L))


def element_length(case: RodCase) -> float:
    """The modelled rod's element length (m): ``L / n``, or ``(L - s_c) / gc_elements``."""
    if case.stem == "elastic":
        return case.L / case.n_elements
    return (case.L - case.s_c) / gc_elements(case)


def node_arclength(case: RodCase) -> np.ndarray:
    """The arc length of the modelled rod's nodes along the tendril (from the stem), m."""
    m = gc_elements(case)
    if case.stem == "elastic":
        return np.arange(m + 1) * case.L / m
    return case.s_c + np.arange(m + 1) * element_length(case)


def _inertia_scale(case: RodCase) -> float:
    """The factor on the rotary inertia (dynamic relaxation): ``max(1, 4 (dx / r)^2)``, so that the
    shear-rotation mode, ``omega = 2 sqrt(alpha_c G / rho) / r`` (independent of ``dx``, 5.6e5 rad/s
    here), is no faster than the stretch wave ``2 c / dx``. A static shape does not depend on it."""
    return max(1.0, 4.0 * (element_length(case) / case.r) ** 2)


def _contact_stiffness(case: RodCase) -> tuple[float, float]:
    """The rod-cylinder (and self-contact) penalty ``k`` (N/m per element) and its damping ``nu``
    (N s/m).

    PyElastica's penalty acts per element, ``k gamma`` for a penetration ``gamma``; ``k = k' dx``
    with ``k'`` a penalty per unit length (N/m^2), the same physical contact at every resolution.
    ``k'`` is the larger of:

    - the wrap's distributed load, ``EI max(kappa0, 1/a) / a``, at 1 % of ``r``;
    - the free tip's boundary layer where the rest curvature is tighter than the support
      (``kappa0 > 1/a``): the tip must carry zero moment, so the rod's moment
      ``M = EI (kappa0 - 1/a)`` on the support is taken off it over a short length by a force
      pair that sinks the tip into the penalty. A semi-infinite beam on a Winkler foundation
      ``k'`` with an end moment ``M`` sinks ``2 M beta^2 / k'`` at the end,
      ``beta = (k' / (4 EI))^(1/4)`` (Hetenyi, *Beams on elastic foundation*, 1946), i.e.
      ``delta = (kappa0 - 1/a) sqrt(EI / k')``; ``k'`` is set for ``delta`` =
      ``penetration_target r``. (The earlier sizing, the first item alone, gave 0.65 mm on
      rows 2 and 4 by this formula, where the rod sank 0.45-0.67 mm.) Where the rest curvature
      is no tighter than the support (``kappa0 <= 1/a``) the tip lifts off and only the
      heading's transition from the arrival presses, with a moment of at most
      ``EI (kappa0 - sin^2(alpha0) / a)``, which the same formula is given instead (on the
      docs' row 10 the first item alone let the transition sink 0.14 mm, 57 % of ``r``).

    ``nu`` is half the critical damping of one element on ``k``.
    """
    a = case.R + case.r
    dx = element_length(case)
    m_elem = case.rho * math.pi * case.r**2 * dx
    EI = case.E * math.pi * case.r**4 / 4.0
    f_wrap = EI * max(case.kappa0, 1.0 / a) / a
    k_line = f_wrap / (0.01 * case.r)
    # the moment the support takes off the rod: at the free tip where the rest curvature is
    # tighter than the support; where it is not, only the heading's transition from the arrival
    # (normal curvature sin^2(alpha0) / a) presses, with at most EI (kappa0 - sin^2(alpha0) / a)
    if case.kappa0 > 1.0 / a:
        excess = case.kappa0 - 1.0 / a
    else:
        excess = case.kappa0 - math.sin(case.alpha0) ** 2 / a
    if excess > 0.0:
        k_line = max(k_line, EI * (excess / (case.penetration_target * case.r)) ** 2)
    k_contact = max(k_line * dx, 1e-9)
    return k_contact, math.sqrt(k_contact * m_elem)


def mode_frequencies(case: RodCase) -> dict[str, float]:
    """The fastest angular frequency (rad/s) of each mode of the discrete rod, by hand.

    With ``dx = L / n``, ``c = sqrt(E / rho)``, ``c_s = sqrt(alpha_c G / rho)`` (PyElastica's
    ``alpha_c = 27/28``), ``s`` the rotary-inertia factor (:func:`_inertia_scale`):

    - stretch: the chain of nodes (mass ``rho A dx``) on springs ``EA / dx``: ``2 c / dx``;
    - shear: ``2 c_s / dx``;
    - shear-rotation: an element turning against its own shear, ``2 c_s / (r sqrt(s))``;
    - bending rotation: neighbouring elements turning in opposition against the bending
      stiffness, ``2 c / (dx sqrt(s))``;
    - transverse bending (the shortest flexural wave): ``(2 / dx)^2 sqrt(EI / (rho A))``;
    - contact: a node on the penalty spring, ``sqrt(k / m)`` (:func:`_contact_stiffness`).

    The stretch wave is the fastest for every resolution used here, so the stable step scales
    with ``dx``; the flexural one would scale with ``dx^2`` but is slower down to
    ``dx = r`` (their ratio is ``r / dx``); below that ``stable_dt`` takes the flexural one.
    """
    dx = element_length(case)
    c = math.sqrt(case.E / case.rho)
    G = case.E / (2.0 * (1.0 + case.nu))
    cs = math.sqrt(27.0 / 28.0 * G / case.rho)
    s = _inertia_scale(case)
    k, _ = _contact_stiffness(case)
    m = case.rho * math.pi * case.r**2 * dx
    return {
        "stretch": 2.0 * c / dx,
        "shear": 2.0 * cs / dx,
        "shear_rotation": 2.0 * cs / (case.r * math.sqrt(s)),
        "bending_rotation": 2.0 * c / (dx * math.sqrt(s)),
        "flexural": (2.0 / dx) ** 2 * math.sqrt(case.E * case.r**2 / (4.0 * case.rho)),
        "contact": math.sqrt(2.0 * k / m),
    }


def stable_dt(case: RodCase) -> float:
    """The time step (s): ``courant`` times Position Verlet's stability limit ``2 / omega_max``
    over :func:`mode_frequencies` (at ``E = 10 MPa``: ``dt = 0.4 dx / c``, 8 us at n = 25,
    2 us at n = 100)."""
    return case.courant * 2.0 / max(mode_frequencies(case).values())


def _build(case: RodCase) -> tuple[Any, Any, Any, Any]:
    ea = _lazy_elastica()

    class _Sim(
        ea.BaseSystemCollection,
        ea.Constraints,
        ea.Forcing,
        ea.Damping,
        ea.Contact,
        ea.CallBacks,
    ):
        pass

    sim = _Sim()
    a = case.R + case.r
    ta = math.sin(case.alpha0)
    t0 = np.array([0.0, ta, math.cos(case.alpha0)])
    contact = np.array([a, 0.0, 0.0])
    held = case.stem != "elastic"
    start = contact if held else contact - case.s_c * t0
    rod = ea.CosseratRod.straight_rod(
        gc_elements(case),
        start,
        t0,
        np.array([1.0, 0.0, 0.0]),
        case.L - case.s_c if held else case.L,
        case.r,
        case.rho,
        youngs_modulus=case.E,
        shear_modulus=case.E / (2.0 * (1.0 + case.nu)),
    )
    # dynamic relaxation: the rotary inertia scaled up so that the shear-rotation mode is no
    # faster than the stretch wave (a static shape does not depend on the inertia)
    scale = _inertia_scale(case)
    rod.mass_second_moment_of_inertia *= scale
    rod.inv_mass_second_moment_of_inertia /= scale
    sim.append(rod)
    H = 4.0 * case.L
    cyl = ea.Cylinder(
        np.array([0.0, 0.0, -0.5 * H]), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]),
        H, case.R, 1000.0,
    )  # fmt: skip
    sim.append(cyl)
    sim.constrain(rod).using(ea.OneEndFixedBC, constrained_position_idx=(0,),
                             constrained_director_idx=(0,))  # fmt: skip
    sim.constrain(cyl).using(ea.FixedConstraint, constrained_position_idx=(0,),
                             constrained_director_idx=(0,))  # fmt: skip
    dx = element_length(case)
    m_elem = case.rho * math.pi * case.r**2 * dx
    dt = case.dt if case.dt > 0 else stable_dt(case)
    k_contact, nu_contact = _contact_stiffness(case)
    # the regularised friction's viscous slip coefficient: as stiff as the explicit step allows
    # (a viscous force c v on a node of mass m is stable for c dt / m < 2; 0.5 here). It was
    # 100 nu, 10-40 times over that limit: the slip force chattered, and mu > 0 never settled
    slip = 0.0 if case.mu == 0.0 else 0.5 * m_elem / dt
    sim.detect_contact_between(rod, cyl).using(
        ea.RodCylinderContact, k=k_contact, nu=nu_contact,
        velocity_damping_coefficient=slip, friction_coefficient=case.mu,
    )  # fmt: skip
    if case.self_contact:
        sim.detect_contact_between(rod, rod).using(ea.RodSelfContact, k=k_contact, nu=nu_contact)
    # damping: critical for the lowest bending mode of the free GC part (clamped-free)
    gc = case.L - case.s_c
    omega1 = 3.516 * math.sqrt(case.E * case.r**2 / (4.0 * case.rho)) / gc**2
    gamma = case.damping if case.damping > 0 else 2.0 * case.damping_ratio * omega1
    sim.dampen(rod).using(ea.AnalyticalLinearDamper, uniform_damping_constant=gamma, time_step=dt)
    # the uniform damper gives a mode of frequency omega the damping ratio gamma / (2 omega):
    # the short modes of a fine rod are barely damped, and the sensed rest curvature (a
    # follower load) can pump them. The Laplace filter damps them by wavenumber; like the
    # damper it acts on the velocities only, so a static shape is unchanged.
    # PyElastica's filter acts once per step, so its damping per second goes as 1 / dt: it is
    # applied every round(stable_dt / dt) steps, at the rate of the automatic step whatever dt
    if case.filter_order > 0:
        every = max(1, round(stable_dt(case) / dt))
        sim.dampen(rod).using(_timed_filter(ea), filter_order=case.filter_order, every=every)
    reflex = _Reflex(case)
    sim.add_forcing_to(rod).using(_reflex_forcing(ea), reflex=reflex)
    sim.finalize()
    return sim, rod, reflex, ea


class _Reflex:
    """The reflex: which nodes' rest curvature is on, and in which direction.

    As in tendrilsim's simulator (paper Fig. 7) a touch triggers the next bend: the voronoi node
    ``k`` (between elements ``k`` and ``k + 1``, at node ``k + 1``) switches its rest curvature on
    once it touches the support (within ``sense_gap`` r of its surface) and the node before has
    been on for ``reflex_time / (GC nodes)``; it ramps in over ``ramp_time``. A front that no
    longer touches stops the reflex there (:attr:`front` stays).
    """

    def __init__(self, case: RodCase) -> None:
        self.case = case
        n = gc_elements(case)
        dx = element_length(case)
        # voronoi node j lies between elements j and j+1, at node j + 1
        s = node_arclength(case)[1:-1]
        self.s = s
        self.gc = s >= case.s_c - 0.5 * dx
        self.j0 = int(np.argmax(self.gc))
        count = n - 1 - self.j0
        self.step = case.reflex_time / max(count, 1)
        self.t_on = np.full(n - 1, np.inf)
        self.t_hold = np.full(n - 1, np.inf)  # sensed: held in the material from then on
        self.front = self.j0 - 1  # the last node switched on
        self.fixed = np.full((3, n - 1), np.nan)  # the direction held in the material
        self.sensed = np.full((3, n - 1), np.nan)  # sensed frame: the lagged direction, in space
        self.last = 0.0
        self.t_front = 0.0  # when the front last moved

    @property
    def done(self) -> bool:
        """The reflex reached the tip."""
        return self.front >= len(self.t_on) - 1

    def apply(self, rod: Any, time: float) -> None:
        case = self.case
        if case.reflex == "schedule" and not self.done:
            if self.front < self.j0:
                self.t_on[self.j0 :] = time + self.step * np.arange(len(self.t_on) - self.j0)
            self.front = self.j0 + int(np.count_nonzero(self.t_on[self.j0 :] <= time)) - 1
            self.t_front = float(self.t_on[self.front])
        elif not self.done:
            k = self.front + 1
            ready = self.front < self.j0 or time >= self.t_on[self.front] + self.step
            if ready:
                # the node touches through its two elements (element_gaps)
                gap = element_gaps(rod.position_collection[:, k : k + 3], case.R + case.r)
                if float(gap.min()) <= case.sense_gap * case.r:
                    self.t_on[k] = time
                    self.front = k
                    self.t_front = time
        if self.front < self.j0:
            return
        # lignified: the sensed direction is held in the material from t_hold on
        if case.hold == "node":
            self.t_hold = self.t_on + case.ramp_time + case.hold_lag
        elif case.hold == "reflex":
            self.t_hold[:] = self.t_on[-1] + case.ramp_time + case.hold_lag
        lag = min(1.0, (time - self.last) / case.sense_time) if case.sense_time > 0 else 1.0
        self.last = time
        _reflex_kernel()(
            rod.position_collection, rod.tangents, rod.director_collection, rod.rest_kappa,
            self.t_on, self.t_hold, self.fixed, self.sensed, float(time), case.ramp_time,
            case.kappa0,
            case.frame == "material", lag, case.R + case.r, case.sense_gap * case.r,
        )  # fmt: skip


_KERNEL: Any = None


def _reflex_kernel() -> Any:
    """The reflex's rest curvature, compiled (numba comes with PyElastica)."""
    global _KERNEL
    if _KERNEL is not None:
        return _KERNEL
    import numba

    @numba.njit(cache=True)  # type: ignore[misc]
    def kernel(
        x,
        tan,
        Q,
        rest,
        t_on,
        t_hold,
        fixed,
        sensed,
        time,
        ramp,
        kappa0,
        material,
        lag,
        a,
        sense_gap,
    ):  # type: ignore[no-untyped-def]
        m = rest.shape[1]
        for j in range(m):
            f = (time - t_on[j]) / ramp
            if f <= 0.0:
                rest[0, j] = 0.0
                rest[1, j] = 0.0
                rest[2, j] = 0.0
                continue
            f = min(f, 1.0)
            n0 = -x[0, j + 1]
            n1 = -x[1, j + 1]
            nn = math.sqrt(n0 * n0 + n1 * n1)
            # the node senses through its two elements, which touch at their middles (the
            # nodes stand out by the chord's sagitta): the nearer middle's distance to the axis
            gap = nn
            for e in (j, j + 1):
                g0 = 0.5 * (x[0, e] + x[0, e + 1])
                g1 = 0.5 * (x[1, e] + x[1, e + 1])
                gap = min(gap, math.sqrt(g0 * g0 + g1 * g1))
            # material: the direction is fixed at the switch-on; sensed: it follows the
            # stimulus while the node senses the support (within sense_gap of its surface) and
            # holds in the material where it does not (a free part feels no stimulus), and
            # everywhere once lignified (t_hold)
            hold = material or gap - a > sense_gap or time >= t_hold[j]
            if hold and not np.isnan(fixed[0, j]):
                for i in range(3):
                    rest[i, j] = kappa0 * f * fixed[i, j]
                continue
            if nn < 1e-12:
                continue
            n0, n1 = n0 / nn, n1 / nn
            if not material:
                if np.isnan(sensed[0, j]):
                    sensed[0, j], sensed[1, j] = n0, n1
                else:
                    sensed[0, j] += lag * (n0 - sensed[0, j])
                    sensed[1, j] += lag * (n1 - sensed[1, j])
                n0, n1 = sensed[0, j], sensed[1, j]
            # its components on the directors d1, d2 of the two elements about the node (the
            # bending plane, normal to the rod): the rest curvature bends the rod toward it,
            # kappa = kappa0 (d3 x n) = kappa0 (-n.d2, n.d1, 0) in the material frame, no twist
            c1 = 0.5 * ((Q[0, 0, j] + Q[0, 0, j + 1]) * n0 + (Q[0, 1, j] + Q[0, 1, j + 1]) * n1)
            c2 = 0.5 * ((Q[1, 0, j] + Q[1, 0, j + 1]) * n0 + (Q[1, 1, j] + Q[1, 1, j + 1]) * n1)
            cn = math.sqrt(c1 * c1 + c2 * c2)
            if cn < 1e-9:  # the rod points at the axis: keep the last rest curvature
                continue
            k1 = -c2 / cn
            k2 = c1 / cn
            fixed[0, j] = k1
            fixed[1, j] = k2
            fixed[2, j] = 0.0
            rest[0, j] = kappa0 * f * k1
            rest[1, j] = kappa0 * f * k2
            rest[2, j] = 0.0
        return None

    _KERNEL = kernel
    return kernel


def _timed_filter(ea: Any) -> Any:
    class TimedLaplaceFilter(ea.LaplaceDissipationFilter):  # type: ignore[misc]
        """PyElastica's Laplace filter, applied every ``every`` steps only."""

        def __init__(self, filter_order: int, every: int = 1, **kwargs: Any) -> None:
            super().__init__(filter_order=filter_order, **kwargs)
            self.every = every
            self.count = 0

        def dampen_rates(self, system: Any, time: Any) -> None:
            self.count += 1
            if self.count % self.every == 0:
                super().dampen_rates(system, time)

    return TimedLaplaceFilter


def _reflex_forcing(ea: Any) -> Any:
    class ReflexForcing(ea.NoForces):  # type: ignore[misc]
        def __init__(self, reflex: _Reflex) -> None:
            super().__init__()
            self.reflex = reflex

        def apply_forces(self, system: Any, time: Any = 0.0) -> None:
            self.reflex.apply(system, float(time))

    return ReflexForcing


def _energies(rod: Any, case: RodCase) -> tuple[float, float]:
    m = rod.mass
    v = rod.velocity_collection
    ke = 0.5 * float((m * (v * v).sum(0)).sum())
    dk = rod.kappa - rod.rest_kappa
    B = rod.bend_matrix  # (3, 3, n-1)
    el = 0.5 * float(np.einsum("ik,ijk,jk,k->", dk, B, dk, rod.rest_voronoi_lengths))
    return ke, el


def energy_scale(case: RodCase) -> float:
    """The bending energy of the rest curvature over the GC part, ``EI kappa0^2 (L - s_c) / 2``
    (J): what "small" kinetic energy is measured against (the settled elastic energy may be 0)."""
    EI = case.E * math.pi * case.r**4 / 4.0
    return 0.5 * EI * case.kappa0**2 * (case.L - case.s_c)


def run_rod(
    case: RodCase, verbose: bool = False, progress: Callable[[str, float], None] | None = None
) -> RodResult:
    """Run one case to a static shape (or ``max_time``) and measure it; ``progress(phase,
    fraction)`` after every check window (the fraction of ``max_time`` simulated)."""
    wall0 = _time.perf_counter()
    sim, rod, reflex, ea = _build(case)
    stepper = ea.PositionVerlet()
    dt = case.dt if case.dt > 0 else stable_dt(case)
    t = 0.0
    window = max(1, round(case.check_window / dt))
    last = rod.position_collection.copy()
    settled = False
    change = math.inf
    ke = el = math.nan
    while t < case.max_time:
        for _ in range(window):
            t = float(stepper.step(sim, np.float64(t), np.float64(dt)))
        if progress is not None:
            progress("rod", min(1.0, t / case.max_time))
        pos = rod.position_collection
        if not np.all(np.isfinite(pos)):
            raise FloatingPointError(f"the rod diverged at t = {t:.4g} s ({case})")
        change = float(np.max(np.linalg.norm(pos - last, axis=0)))
        last = pos.copy()
        ke, el = _energies(rod, case)
        if verbose:
            ke_rel = ke / energy_scale(case)
            m = measure(pos, case)
            print(
                f"  t = {t:.3f} s  change {change * 1e6:.3f} um  KE {ke_rel:.2e}  turns "
                f"{m['turns']:.4f}  contact {m['contact_fraction'] * 100:.0f} %  penetration "
                f"{m['penetration'] * 1e6:.1f} um  front {reflex.front}",
                flush=True,
            )
        quiet = reflex.done or t - reflex.t_front > 2.0 * reflex.step + case.ramp_time
        t_min = reflex.t_front + case.ramp_time + case.check_window
        if case.frame == "sensed" and np.isfinite(reflex.t_hold).all():
            # the lignified problem is conservative: it must rest over a window after the hold
            t_min = max(t_min, float(reflex.t_hold.max()) + case.check_window)
        if (
            quiet
            and t > t_min
            and change < case.settle_tol * case.r
            and (ke < 1e-9 * energy_scale(case))
        ):
            settled = True
            break
    res = measure(rod.position_collection.copy(), case)
    res["grip"] = res["grip"] and reflex.done
    tw = _twist_angle(rod, case, reflex)
    return RodResult(
        case=case, turns=res["turns"], heading=res["heading"],
        wrapped_length=res["wrapped_length"], contact_fraction=res["contact_fraction"],
        self_distance=res["self_distance"], grip=res["grip"], settled=settled, sim_time=t,
        wall_time=_time.perf_counter() - wall0, kinetic_energy=ke, elastic_energy=el,
        shape_change=change, penetration=res["penetration"], twist_angle=tw,
        reflex_reached=float(reflex.s[reflex.front]) if reflex.front >= 0 else 0.0,
        reflex_done=reflex.done,
        positions=rod.position_collection.copy(), velocities=rod.velocity_collection.copy(),
    )  # fmt: skip


def _twist_angle(rod: Any, case: RodCase, reflex: _Reflex) -> float:
    """Largest angle between the rod's curvature vector (in space) and the binormal of a curve
    bending toward the axis, over the wrapped nodes (rad): 0 when the curvature lies on the
    helix's normal."""
    Q = rod.director_collection[:, :, 1:]
    k_space = np.einsum("jik,jk->ik", Q, rod.kappa)  # Q^T kappa: material -> space
    x = rod.position_collection[:, 1:-1]
    t = rod.tangents[:, :-1] + rod.tangents[:, 1:]
    t /= np.linalg.norm(t, axis=0)
    n = np.vstack([-x[0], -x[1], np.zeros_like(x[0])])
    n -= (n * t).sum(0) * t
    n /= np.linalg.norm(n, axis=0)
    b = np.cross(t, n, axis=0)
    kb = k_space - (k_space * t).sum(0) * t  # the bending part
    gap = element_gaps(rod.position_collection, case.R + case.r) < case.contact_tol * case.r
    on = reflex.gc & gap[:-1] & gap[1:]
    if not on.any():
        return math.nan
    cosang = (kb * b).sum(0)[on] / np.maximum(np.linalg.norm(kb, axis=0)[on], 1e-300)
    return float(np.max(np.arccos(np.clip(cosang, -1.0, 1.0))))


def element_gaps(pos: np.ndarray, a: float) -> np.ndarray:
    """The least distance of each element (the segment between two nodes) from the support's
    axis (z through the origin), less the offset radius ``a``: shape (n,), m; negative inside.

    PyElastica's rod-cylinder contact acts on the element's segment, not its nodes: on a wrap the
    segments touch at their middles and the nodes stand out by the chord's sagitta
    ``dx^2 / (8 a)`` (0.15 mm, 0.6 r, at 2 mm elements on a = 3.25 mm), so contact is measured
    on the segments.
    """
    h0 = pos[:2, :-1]
    he = pos[:2, 1:] - h0
    u = np.clip(-(h0 * he).sum(0) / np.maximum((he * he).sum(0), 1e-300), 0.0, 1.0)
    return np.hypot(*(h0 + u * he)) - a


def measure(pos: np.ndarray, case: RodCase) -> dict[str, Any]:
    """The summary's quantities on a rod's node positions ``pos`` (3, n + 1), m.

    Turns: the azimuth about the support's axis (z through the origin) from arc length ``s_c``
    to the tip, over 2 pi. Wrapped: the elements of the GC part within ``contact_tol r`` of the
    offset surface (:func:`element_gaps`); the wrapped length is their length. Grip: at least
    half of the GC part's elements in contact (else lift-off; :func:`run_rod` also asks that the
    reflex reached the tip). Heading: the median angle of the tangent from the axis over the
    wrapped elements of the GC part's last half (the settled coil, past the transition from the
    arrival heading). Penetration: the deepest element inside the offset surface.
    """
    n = pos.shape[1] - 1
    a = case.R + case.r
    s = node_arclength(case)
    if len(s) != n + 1:  # positions of the whole tendril (n + 1 nodes over L)
        s = np.linspace(0.0, case.L, n + 1)
    dx = float(s[1] - s[0])
    psi = np.unwrap(np.arctan2(pos[1], pos[0]))
    psi_c = np.interp(case.s_c, s, psi)
    turns = abs(psi[-1] - psi_c) / (2.0 * math.pi)
    s_mid = 0.5 * (s[1:] + s[:-1])
    gc = s_mid >= case.s_c
    gap = element_gaps(pos, a)
    touching = gc & (gap < case.contact_tol * case.r)
    frac = float(touching[gc].mean())
    tan = np.diff(pos, axis=1)
    tan /= np.linalg.norm(tan, axis=0)
    mid = 0.5 * (pos[:, 1:] + pos[:, :-1])
    e_psi = np.vstack([-mid[1], mid[0], np.zeros(n)]) / np.hypot(mid[0], mid[1])
    heading = np.arctan2(np.abs((tan * e_psi).sum(0)), np.abs(tan[2]))
    late = (s_mid > 0.5 * (case.s_c + case.L)) & touching
    head = float(np.median(heading[late])) if late.any() else math.nan
    # self-distance: chords more than half a turn (pi a of arc) apart, in the GC part
    P = pos.T[(s >= case.s_c).nonzero()[0][0] :]
    if len(P) > 2:
        reach = float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())
        self_d = chain_self_distance(P, math.pi * a, reach)[0]
    else:
        self_d = math.inf
    return {
        "turns": turns,
        "heading": head,
        "wrapped_length": float(touching.sum()) * dx,
        "contact_fraction": frac,
        "self_distance": self_d,
        "grip": frac >= 0.5,
        "penetration": float(max(0.0, -np.min(gap[gc]))),
    }


def heading_elastica(
    a: float, kappa0: float, alpha0: float, length: float, samples: int = 20001
) -> tuple[float, np.ndarray, np.ndarray]:
    """The sensed frame's energy minimum on the support with the heading free to vary along the
    rod: turns, the heading ``alpha(u)`` (rad) and ``u`` (m, from the contact).

    A rod held on the offset cylinder (radius ``a``) at heading ``alpha(u)`` from its axis has the
    normal curvature ``sin^2(alpha) / a`` and the geodesic curvature ``alpha'``; with the rest
    curvature ``kappa0`` on the normal (the sensed frame) and the twist free, its bending energy
    is ``EI/2 int (sin^2(alpha)/a - kappa0)^2 + alpha'^2 du``. Its Euler-Lagrange equation
    ``alpha'' = (sin^2(alpha)/a - kappa0) sin(2 alpha) / a`` with ``alpha(0) = alpha0`` (the
    arrival heading at the clamp) and ``alpha'(length) = 0`` (the free tip) is solved by shooting
    on ``alpha'(0)``. The ``elastic`` law is its uniform minimum ``alpha_e`` with a kinematic
    transition; this is the transition from the energy. No self-contact (the turns do not touch).
    """
    from scipy.integrate import solve_ivp

    def rhs(u: float, y: np.ndarray) -> list[float]:
        return [y[1], (math.sin(y[0]) ** 2 / a - kappa0) * math.sin(2.0 * y[0]) / a]

    def over(u: float, y: np.ndarray) -> float:  # past the ring: alpha'(0) too large
        return float(y[0] - 0.5 * math.pi)

    def back(u: float, y: np.ndarray) -> float:  # alpha' = 0 before the tip: too small
        return float(y[1]) if u > 0.0 else 1.0

    over.terminal = True  # type: ignore[attr-defined]
    back.terminal = True  # type: ignore[attr-defined]
    back.direction = -1  # type: ignore[attr-defined]
    lo, hi = -10.0 / a, 10.0 / a
    sol = None
    for _ in range(200):
        p = 0.5 * (lo + hi)
        sol = solve_ivp(rhs, (0.0, length), [alpha0, p], events=[over, back], rtol=1e-11,
                        atol=1e-13, dense_output=True)  # fmt: skip
        if sol.t_events[0].size:
            hi = p
        elif sol.t_events[1].size or sol.y[1, -1] < 0.0:
            lo = p
        else:
            hi = p if sol.y[1, -1] > 0.0 else lo
        if hi - lo < 1e-13 * max(abs(hi), 1.0 / a):
            break
    assert sol is not None
    u = np.linspace(0.0, length, samples)
    # a rod many transition lengths long reaches the ring (90 deg) to within the shooting's
    # precision before its tip: the rest of it is the ring
    end = float(sol.t[-1])
    alpha = np.where(u <= end, sol.sol(np.minimum(u, end))[0], 0.5 * math.pi)
    return float(np.trapezoid(np.sin(alpha), u) / (2.0 * math.pi * a)), alpha, u


def main() -> None:  # pragma: no cover - a script
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--kappa0", type=float, default=600.0, help="1/m")
    p.add_argument("--R", type=float, default=1e-3, help="m")
    p.add_argument("--alpha0", type=float, default=35.0, help="deg")
    p.add_argument("--frame", default="sensed")
    p.add_argument("--mu", type=float, default=0.0)
    p.add_argument("--n", type=int, default=100)
    p.add_argument("--dt", type=float, default=0.0, help="s (0: stable_dt)")
    p.add_argument("--max-time", type=float, default=3.0)
    p.add_argument("--filter-order", type=int, default=5, help="0: no Laplace filter")
    p.add_argument("--reflex-time", type=float, default=0.2, help="s")
    p.add_argument("-v", action="store_true")
    o = p.parse_args()
    case = RodCase(R=o.R, alpha0=math.radians(o.alpha0), kappa0=o.kappa0, frame=o.frame,
                   mu=o.mu, n_elements=o.n, dt=o.dt, max_time=o.max_time,
                   filter_order=o.filter_order, reflex_time=o.reflex_time)  # fmt: skip
    from tendrilsim._cli._progress import ProgressBar

    with ProgressBar("rod", not o.v, delay=0.5) as bar:  # on a terminal only
        res = run_rod(case, verbose=o.v, progress=bar.fraction)
    for k, v in res.row().items():
        if k != "case":
            print(f"{k:18s} {v}")


if __name__ == "__main__":  # pragma: no cover
    main()
