"""MJCF of a modular robot (``[robot]`` scenario): rigid links, hinges, springs, switches, shapes.

The model (``docs/robot.md``, "The MuJoCo engine"; ``docs/export.md``), SI units:

- **Links.** Module ``j`` is two bodies: ``m{j}_basal`` (from the module's base to its hinge) and
  ``m{j}_upper`` (from the hinge to its top). ``m{j+1}_basal`` is a child of ``m{j}_upper``
  without a joint (welded: the top of one module is the base of the next). Each link is a solid
  box of the module's ``width`` (x, the bending direction of the first hinge), the documented
  :data:`THICKNESS_RATIO` times the width (y) and its own length (z), the module's ``mass``
  shared as the scenario's ``element_masses`` (in proportion to length, or so that the module's
  centre is its ``mass_center``), centred on each link's middle: the inertia is the box's,
  ``m (b^2 + c^2) / 12`` about its centre.
  Collisions use a capsule of radius ``width / 2`` along each link, the body the kinematic engine
  tests contact with (:class:`tendrilsim.robot.ModuleChain`).
- **Hinges.** Joint ``m{j}_h0`` about the upper body's y axis (it bends toward +x, ``Ry``), and
  for 3d modules ``m{j}_h1`` about -x (toward +y): the product ``Ry(a) Rx(-b)`` of
  :class:`~tendrilsim.robot.ModuleChain`. The hinge stop is the joint range; damping and friction
  loss from the scenario.
- **Springs.** A fixed tendon per spring, ``m{j}_h{h}_s0`` (pulls toward +, length
  ``L_m - a theta``) and ``_s1`` (toward -, ``L_m + a theta``): the tendon's length is the
  spring's length minus its mounted length ``L_m``. Each has a tendon spring (stiffness and rest
  length of the cold spring, so the file holds the straight chain by itself) and a motor
  actuator of the same name (its control is the force along the tendon: a tension ``F`` is
  ``ctrl = -F``): a user's own controller writes the SMA element's force there, or sets the
  tendon stiffness and rest length to the spring's state, as the ``mujoco`` engine does.
- **Switches.** A touch sensor per lateral side (``m{j}_touch_px``, ``_nx``, and ``_py``,
  ``_ny`` for 3d modules) on a site covering that side of the basal element (and of the upper
  element with ``span = "body"``). The switch's reach (``threshold``) is a distance: the engine
  asks MuJoCo for the distance between the sensing link and each shape (``mj_geomDistance``).
- **World.** Supports and obstacles are static geoms of the same shapes; the table (``[world]
  table``) a plane; gravity from ``[world]``.
- **Contact settings** (:data:`CONTACT`): elliptic friction cone, ``impratio`` 10, ``solref``
  and ``solimp`` below; friction from the table, from a shape's ``friction`` or
  :data:`DEFAULT_FRICTION`.

Only the standard library's XML and NumPy are used here; MuJoCo loads the text.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.export._chain import rotation_to
from tendrilsim.export._io import fmt, fmt_vec, xml_text
from tendrilsim.export._mjcf import _pose

__all__ = [
    "CONTACT",
    "DEFAULT_FRICTION",
    "THICKNESS_RATIO",
    "RobotMJCF",
    "physics_timestep",
    "robot_mjcf",
    "stable_step",
]

FloatArray = NDArray[np.float64]

#: each link's thickness (y, across the bending plane) as a fraction of its width: the paper's
#: module (Fig. 11) is a square section, 24 mm by 24 mm
THICKNESS_RATIO = 1.0
#: Coulomb coefficient between the modules and a shape that does not give its own
DEFAULT_FRICTION = 0.5
#: the largest physics timestep, s (the control period is split into equal steps no longer):
#: half the contact time constant (``solref``), MuJoCo's stability limit for soft contacts
MAX_TIMESTEP = 2.0e-3
#: contact and constraint settings of the model (MuJoCo's names); the capstan trial of issue 19
#: found MuJoCo's default pyramidal cone creeping under a static load (36-46 % below
#: exp(mu theta)); the elliptic cone with impratio 10 holds
CONTACT: dict[str, str] = {
    "cone": "elliptic",
    "impratio": "10",
    "integrator": "implicitfast",
    "solref": "0.004 1",  # time constant 4 ms (= 2 physics steps of 2 ms), critically damped
    "solimp": "0.95 0.99 0.001 0.5 2",
    "solreflimit": "0.004 1",  # the hinge stops
    "noslip_iterations": "0",
}
#: the most bodies nested in one MJCF file (MuJoCo's XML reader: 500 nested elements)
MAX_DEPTH = 480
#: armature of every hinge, kg m^2 (keeps the mass matrix regular for light links)
ARMATURE = 1e-9
#: lower bound of a link's mass (kg) and inertia (kg m^2): a massless module still loads MuJoCo
BOUND_MASS, BOUND_INERTIA = 1e-6, 1e-12

# collision classes: the chain (contype 2) meets the shapes (contype 1) and itself
_CHAIN_TYPE, _SHAPE_TYPE = 2, 1
_LINK_RGBA = "0.55 0.62 0.72 1"


def physics_timestep(control_period: float, max_step: float = MAX_TIMESTEP) -> tuple[float, int]:
    """The physics timestep and the steps per control period: equal steps of at most
    ``max_step`` (2 ms, or :func:`stable_step` of the chain).

    Examples
    --------
    >>> physics_timestep(0.1)
    (0.002, 50)
    >>> physics_timestep(0.05e-3)
    (5e-05, 1)
    """
    k = max(1, math.ceil(control_period / max_step - 1e-9))
    return control_period / k, k


#: physics steps per radian of the fastest hinge's oscillation (``dt <= 1 / (10 omega)``)
STEPS_PER_RADIAN = 10.0


def stable_step(modules: Any) -> float:
    """The largest physics timestep for the stiffest hinge, s: ``min(2 ms, 1 / (10 omega))``.

    ``omega = sqrt(2 a^2 k_A / I)``: both springs hot (austenite rate ``k_A``, the stiffest the
    hinge gets) on the upper element alone (``I`` about the hinge, the lightest load). With
    MuJoCo's semi-implicit Euler step the energy error is of order ``omega dt``.
    """
    dt = MAX_TIMESTEP
    for mod in modules:
        el = spring_element(mod.actuator)
        if el is None:
            continue
        k = 2.0 * mod.lever_arm**2 * float(el.stiffness(0.0))
        _, _, mu, zu = _mass_split(mod)
        c, b = float(mod.length - mod.hinge), float(mod.width)
        inertia = max(mu, BOUND_MASS) * ((b * b + c * c) / 12.0 + zu * zu) + ARMATURE
        dt = min(dt, 1.0 / (STEPS_PER_RADIAN * math.sqrt(k / inertia)))
    return dt


def _attr(obj: Any, names: tuple[str, ...], default: Any) -> Any:
    for name in names:
        v = getattr(obj, name, None)
        if v is not None:
            return v
    return default


@dataclass
class RobotMJCF:
    """The MJCF text of a robot and the names a program needs to drive it.

    Attributes
    ----------
    xml : str
    joints : list of list of str
        ``joints[j][h]``: hinge ``h`` of module ``j``.
    tendons : list of list of list of str
        ``tendons[j][h][p]``: spring ``p`` (0 toward +, 1 toward -) of hinge ``h`` of module ``j``.
    touch : list of dict of int to list of str
        ``touch[j][side]``: the touch sensors of module ``j``'s side (+1, -1, +2, -2).
    geoms : dict of str to tuple
        Each chain geom's ``(module, element)``; each shape geom's ``("support", index)``,
        ``("table", -1)``.
    timestep : float, s
    steps_per_period : int
    """

    xml: str
    joints: list[list[str]]
    tendons: list[list[list[str]]]
    touch: list[dict[int, list[str]]]
    geoms: dict[str, tuple[Any, Any]] = field(default_factory=dict)
    timestep: float = MAX_TIMESTEP
    steps_per_period: int = 1
    max_step: float = MAX_TIMESTEP
    payload_body: str | None = None


def _link_inertial(body: ET.Element, mass: float, length: float, width: float, z0: float) -> None:
    """A solid box ``width x THICKNESS_RATIO width x length`` centred at ``z0`` on the link."""
    t = THICKNESS_RATIO * width
    m = max(mass, BOUND_MASS)
    ix = m * (t * t + length * length) / 12.0
    iy = m * (width * width + length * length) / 12.0
    iz = m * (width * width + t * t) / 12.0
    ET.SubElement(
        body,
        "inertial",
        {
            "pos": fmt_vec([0.0, 0.0, z0]),
            "mass": fmt(m),
            "diaginertia": fmt_vec([max(ix, BOUND_INERTIA), max(iy, BOUND_INERTIA),
                                    max(iz, BOUND_INERTIA)]),
        },
    )  # fmt: skip


def _mass_split(mod: Any) -> tuple[float, float, float, float]:
    """(basal mass, its centre on the link, upper mass, its centre on the link), kg and m."""
    L, h = float(mod.length), float(mod.hinge)
    if hasattr(mod, "element_masses"):  # the scenario's split, each lumped at its link's middle
        mb, mu = mod.element_masses
        return float(mb), 0.5 * h, float(mu), 0.5 * (L - h)
    center = _attr(mod, ("mass_center",), None)
    if center is None or not math.isfinite(float(center)):
        mb = mod.mass * h / L
        return mb, 0.5 * h, mod.mass - mb, 0.5 * (L - h)
    c = float(center)  # the module's centre of mass from its base: shift each link's centre
    mb = mod.mass * h / L
    mu = mod.mass - mb
    # keep the split by length; move both centres by the same offset so the module's centre is c
    d = c - 0.5 * L
    zb = min(max(0.5 * h + d, 0.0), h) if h > 0 else 0.0
    zu_abs = (mod.mass * c - mb * zb) / mu if mu > 0 else 0.5 * (L + h)
    return mb, zb, mu, min(max(zu_abs - h, 0.0), L - h)


def _shape_geom(world: ET.Element, i: int, spec: Any, reach: float, center: FloatArray) -> str:
    kind = spec.kind
    name = f"{spec.role}{i}"
    mu = float(_attr(spec, ("friction",), DEFAULT_FRICTION))
    attrs = {"name": name, "class": "shape", "friction": fmt_vec([mu, 0.005, 0.0001])}
    T = np.eye(4)
    if kind == "cylinder":
        c = np.asarray(spec.center, dtype=float)
        a = np.asarray(spec.axis, dtype=float)
        a = a / np.linalg.norm(a)
        length = getattr(spec, "length", None)
        half = 0.5 * length if length is not None else abs(float(a @ (center - c))) + 2.0 * reach
        # an infinite cylinder is a capsule whose caps are out of the chain's reach: MuJoCo's
        # capsule collisions are analytic (exact, and several times faster than its general
        # convex cylinder collider)
        shape = "cylinder" if length is not None else "capsule"
        attrs.update(type=shape, size=fmt_vec([spec.radius, half]))
        T[:3, :3] = rotation_to(a)
        T[:3, 3] = c
    elif kind == "sphere":
        attrs.update(type="sphere", size=fmt(spec.radius))
        T[:3, 3] = np.asarray(spec.center, dtype=float)
    elif kind == "plane":
        n = np.asarray(spec.normal, dtype=float)
        n = n / np.linalg.norm(n)
        p = np.asarray(spec.point, dtype=float)
        foot = center - float((center - p) @ n) * n
        attrs.update(type="plane", size=fmt_vec([2 * reach, 2 * reach, 0.1 * reach]))
        T[:3, :3] = rotation_to(n)
        T[:3, 3] = foot
    else:
        from tendrilsim.errors import InputError

        raise InputError(
            f"MuJoCo: a {kind!r} support has no MuJoCo shape yet (cylinders, spheres, planes)"
        )
    geom = ET.SubElement(world, "geom", attrs)
    _pose(geom, T)
    return name


def _chain_view(mods: Any, H: int, B: Any, th: Any) -> tuple[FloatArray, float, float]:
    """The free camera's target (m), extent (m: the chain's largest span in the pose, so that
    MuJoCo's 1.5 x extent distance shows all of it) and azimuth (deg: looking along the base's
    y axis, the normal of a planar chain's bending plane)."""
    from tendrilsim.kinematics._kernels import hinge_chain_into  # the robot chain's frames

    n = len(mods)
    hinge = np.array([float(m.hinge) for m in mods])
    upper = np.array([float(m.length) for m in mods]) - hinge
    F = np.empty((2 * n + 1, 4, 4))
    F[0] = np.asarray(B, dtype=float)
    angles = np.ascontiguousarray(np.asarray(th, dtype=np.float64).reshape(n, H))
    hinge_chain_into(F, 0, angles, hinge, upper)
    P = F[:, :3, 3]
    w = max(float(m.width) for m in mods)
    lo, hi = P.min(axis=0) - w, P.max(axis=0) + w
    y = np.asarray(B[:3, 1], dtype=float)
    azimuth = math.degrees(math.atan2(y[1], y[0])) if math.hypot(y[0], y[1]) > 1e-9 else 90.0
    return 0.5 * (lo + hi), float(np.max(hi - lo)), azimuth


def robot_mjcf(
    scenario: Any,
    base: FloatArray | None = None,
    theta: FloatArray | None = None,
    *,
    comment: str | None = None,
) -> RobotMJCF:
    """The MJCF of a robot scenario with its chain's base at ``base`` (4, 4).

    Parameters
    ----------
    scenario : RobotScenario
        Its ``robot.modules``, ``support`` and (when present) ``world``, ``robot.payload``.
    base : ndarray (4, 4), optional
        The chain's base frame (default: the identity, the start of the search).
    theta : ndarray (n, H), rad, optional
        Hinge angles written as the keyframe ``start`` (default zeros).
    comment : str, optional
        Put before the root element.

    Returns
    -------
    RobotMJCF
    """
    rb = scenario.robot
    mods = rb.modules
    n = len(mods)
    H = mods[0].hinges
    if 2 * n > MAX_DEPTH:
        from tendrilsim.errors import InputError

        raise InputError(
            f"MJCF of a robot: {n} modules nest {2 * n} bodies; MuJoCo's XML reader takes at most "
            f"500 nested elements, so at most {MAX_DEPTH // 2} modules fit in one file"
        )
    B = np.eye(4) if base is None else np.asarray(base, dtype=float)
    th = np.zeros((n, H)) if theta is None else np.asarray(theta, dtype=float).reshape(n, H)
    world_spec = getattr(scenario, "world", None)
    gravity = (0.0, 0.0, -9.80665) if world_spec is None else tuple(world_spec.gravity)
    table = None if world_spec is None else getattr(world_spec, "table", None)
    max_step = stable_step(mods)
    dt, k = physics_timestep(rb.control_period, max_step)
    reach = float(sum(m.length for m in mods))

    root = ET.Element("mujoco", {"model": str(getattr(scenario, "name", "robot"))})
    ET.SubElement(
        root, "compiler",
        {"angle": "radian", "autolimits": "true", "boundmass": fmt(BOUND_MASS),
         "boundinertia": fmt(BOUND_INERTIA)},
    )  # fmt: skip
    opt = {
        "timestep": fmt(dt),
        "gravity": fmt_vec(gravity),
        "cone": CONTACT["cone"],
        "impratio": CONTACT["impratio"],
        "integrator": CONTACT["integrator"],
        "noslip_iterations": CONTACT["noslip_iterations"],
        "ccd_tolerance": "1e-10",
        "ccd_iterations": "100",
    }
    ET.SubElement(root, "option", opt)
    ET.SubElement(root, "size", {"memory": f"{max(4, 2 * n)}M"})
    # the default (free) camera frames the chain in the written pose, seen square to the
    # chain's bending plane from a little above: not the supports (an infinite pole is a capsule
    # several chain lengths long, which framed on its own fills the view)
    look, extent, azimuth = _chain_view(mods, H, B, th)
    ET.SubElement(root, "statistic", {"center": fmt_vec(look), "extent": fmt(extent)})
    ET.SubElement(ET.SubElement(root, "visual"), "global",
                  {"azimuth": fmt(azimuth), "elevation": "-20"})  # fmt: skip
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "geom", {"solref": CONTACT["solref"], "solimp": CONTACT["solimp"]})
    ET.SubElement(
        default, "joint", {"armature": fmt(ARMATURE), "solreflimit": CONTACT["solreflimit"]}
    )
    chain_cls = ET.SubElement(default, "default", {"class": "link"})
    ET.SubElement(
        chain_cls, "geom",
        {"type": "capsule", "contype": str(_CHAIN_TYPE), "conaffinity": str(_CHAIN_TYPE
         | _SHAPE_TYPE), "rgba": _LINK_RGBA, "condim": "3", "group": "0"},
    )  # fmt: skip
    shape_cls = ET.SubElement(default, "default", {"class": "shape"})
    ET.SubElement(
        shape_cls, "geom",
        {"contype": str(_SHAPE_TYPE), "conaffinity": str(_CHAIN_TYPE), "condim": "3",
         "rgba": "0.45 0.35 0.25 0.6"},
    )  # fmt: skip
    sens_cls = ET.SubElement(default, "default", {"class": "switch"})
    ET.SubElement(sens_cls, "site", {"type": "box", "rgba": "0.9 0.2 0.2 0.3", "group": "3"})

    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", {"directional": "true", "pos": "0 0 3", "dir": "0 0 -1"})
    geoms: dict[str, tuple[Any, Any]] = {}
    center = B[:3, 3] + 0.5 * reach * B[:3, 2]
    for i, spec in enumerate(getattr(scenario, "support", ())):
        geoms[_shape_geom(world, i, spec, reach, center)] = ("support", i)
    if table is not None:
        nrm = np.asarray(table.unit_normal, dtype=float)
        p = np.asarray(table.point, dtype=float)
        foot = center - float((center - p) @ nrm) * nrm
        T = np.eye(4)
        T[:3, :3] = rotation_to(nrm)
        T[:3, 3] = foot
        g = ET.SubElement(
            world, "geom",
            {"name": "table", "class": "shape", "type": "plane",
             "size": fmt_vec([2 * reach, 2 * reach, 0.1 * reach]),
             "friction": fmt_vec([table.friction, 0.005, 0.0001])},
        )  # fmt: skip
        _pose(g, T)
        geoms["table"] = ("table", -1)

    joints: list[list[str]] = []
    tendons: list[list[list[str]]] = []
    touch: list[dict[int, list[str]]] = []
    parent = world
    offset = B.copy()
    qpos: list[float] = []
    for j, mod in enumerate(mods):
        r = 0.5 * mod.width
        thr = float(mod.sensors.threshold)
        span = mod.sensors.span
        mb, zb, mu, zu = _mass_split(mod)
        hb, hu = float(mod.hinge), float(mod.length - mod.hinge)
        basal = ET.SubElement(parent, "body", {"name": f"m{j}_basal"})
        _pose(basal, offset)
        _link_inertial(basal, mb, hb, mod.width, zb)
        upper = ET.SubElement(basal, "body", {"name": f"m{j}_upper", "pos": fmt_vec([0, 0, hb])})
        names = []
        damping = float(_attr(mod, ("damping", "hinge_damping"), 0.0))
        friction = float(_attr(mod, ("friction", "hinge_friction", "frictionloss"), 0.0))
        for h, axis in zip(range(H), ([0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]), strict=False):
            jn = f"m{j}_h{h}"
            attrs = {"name": jn, "type": "hinge", "axis": fmt_vec(axis),
                     "range": fmt_vec([-mod.limit_angle, mod.limit_angle])}  # fmt: skip
            if damping > 0:
                attrs["damping"] = fmt(damping)
            if friction > 0:
                attrs["frictionloss"] = fmt(friction)
            ET.SubElement(upper, "joint", attrs)
            names.append(jn)
            qpos.append(float(th[j, h]))
        joints.append(names)
        _link_inertial(upper, mu, hu, mod.width, zu)
        for body, ln, elem in ((basal, hb, "basal"), (upper, hu, "upper")):
            gname = f"m{j}_{elem}"
            attrs = {"name": gname, "class": "link", "size": fmt(r)}
            if ln > 0:
                attrs["fromto"] = fmt_vec([0.0, 0.0, 0.0, 0.0, 0.0, ln])
            else:
                attrs["type"] = "sphere"
            ET.SubElement(body, "geom", attrs)
            geoms[gname] = (j, elem)
        # switch sites: a box over each lateral side of the sensing links
        sides: dict[int, list[str]] = {}
        sensing = [(basal, hb, "basal")] + ([(upper, hu, "upper")] if span == "body" else [])
        lateral = [(1, 0, "px"), (-1, 0, "nx")] + ([(2, 1, "py"), (-2, 1, "ny")] if H == 2 else [])
        for body, ln, elem in sensing:
            if ln <= 0:
                continue
            for side, ax, tag in lateral:
                sgn = 1.0 if side > 0 else -1.0
                pos = [0.0, 0.0, 0.5 * ln]
                pos[ax] = sgn * 0.5 * (r + thr)
                size = [r, r, 0.5 * ln + r]
                size[ax] = 0.5 * (r + thr)  # from the axis to the switch's reach
                sname = f"m{j}_{elem}_{tag}"
                ET.SubElement(
                    body, "site", {"name": sname, "class": "switch", "pos": fmt_vec(pos),
                                   "size": fmt_vec(size)}
                )  # fmt: skip
                sides.setdefault(side, []).append(sname)
        touch.append(sides)
        # spring tendons (the names; the elements are written after the bodies)
        tendons.append([[f"m{j}_h{h}_s{p}" for p in range(2)] for h in range(H)])
        parent = upper
        offset = np.eye(4)
        offset[2, 3] = hu
    payload_body = None
    payload = _attr(rb, ("payload",), None)
    pmass = float(_attr(payload, ("mass",), payload)) if payload is not None else 0.0
    if pmass > 0:
        payload_body = "payload"
        pb = ET.SubElement(parent, "body", {"name": "payload", "pos": fmt_vec([0, 0, hu])})
        ET.SubElement(
            pb, "inertial",
            {"pos": "0 0 0", "mass": fmt(pmass), "diaginertia": fmt_vec([BOUND_INERTIA] * 3)},
        )  # fmt: skip
    tip = ET.SubElement(parent, "site", {"name": "tip", "pos": fmt_vec([0, 0, hu]),
                                         "size": fmt(0.1 * mods[-1].width)})  # fmt: skip
    del tip

    # the first basal element is welded to the world, where MuJoCo's parent-child filter stops
    contact = ET.SubElement(root, "contact")
    ET.SubElement(contact, "exclude", {"body1": "m0_basal", "body2": "m0_upper"})
    ten = ET.SubElement(root, "tendon")
    act = ET.SubElement(root, "actuator")
    for j, mod in enumerate(mods):
        a = mod.actuator
        lm = float(a.mounted_length)
        for hh in range(H):
            for q, sign in ((0, -1.0), (1, 1.0)):
                name = tendons[j][hh][q]
                attrs = {"name": name}
                stiff, rest = _cold_spring(a)
                if stiff > 0:
                    attrs.update(stiffness=fmt(stiff), springlength=fmt(rest - lm))
                fx = ET.SubElement(ten, "fixed", attrs)
                ET.SubElement(
                    fx, "joint", {"joint": joints[j][hh], "coef": fmt(sign * mod.lever_arm)}
                )
                ET.SubElement(act, "motor", {"name": name, "tendon": name, "gear": "1"})
    sens = ET.SubElement(root, "sensor")
    for j in range(n):
        for side in sorted(touch[j]):
            for sname in touch[j][side]:
                ET.SubElement(sens, "touch", {"name": f"{sname}_touch", "site": sname})
    key = ET.SubElement(root, "keyframe")
    ET.SubElement(key, "key", {"name": "start", "qpos": fmt_vec(qpos)})
    return RobotMJCF(
        xml=xml_text(root, comment), joints=joints, tendons=tendons, touch=touch, geoms=geoms,
        timestep=dt, steps_per_period=k, payload_body=payload_body, max_step=max_step,
    )  # fmt: skip


def spring_element(actuator: Any) -> Any:
    """The SMA force element of one of a module's springs (None for an ideal actuator).

    A close-wound helical spring of the actuator's wire: ``n = active_length / d`` active coils,
    mean coil diameter ``D = wire length / (pi n)``, trained (hot, zero-force) length the
    ``active_length`` (:meth:`tendrilsim.mechanics.sma.SMASpring.from_geometry`).
    """
    if getattr(actuator, "model", "sma") != "sma":
        return None
    from tendrilsim.mechanics.sma import SMASpring

    w = actuator.wire
    d = float(w.diameter)
    coils = float(actuator.active_length) / d
    D = float(w.length) / (math.pi * coils)
    return SMASpring.from_geometry(d, D, coils, float(actuator.active_length), w.material)


def _cold_spring(actuator: Any) -> tuple[float, float]:
    """(stiffness N/m, rest length m) of the spring cold and untrained (martensite, no memory)."""
    el = spring_element(actuator)
    if el is None:
        return 0.0, float(actuator.mounted_length)
    return float(el.stiffness(1.0)), float(el.rest_length(1.0, 0.0))
