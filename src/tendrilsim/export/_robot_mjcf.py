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
  loss from the scenario. An ideal actuator (``model = "ideal"``) is a joint equality per hinge,
  ``m{j}_h{h}_drive``, holding it at the commanded angle (its ``polycoef[0]``), with whatever
  torque that takes.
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
  table``) a plane; gravity from ``[world]``. A planar chain (``dof = "2d"``) on a table whose
  normal is its hinges' axis lies on the table as the statics has it: each upper element (with
  the next module's basal element welded to it) gets a slide joint along the normal
  (``m{j}_lie``, range the link's radius), so that the table, not the hinge pins, carries each
  body's weight and its friction loads the hinges.
- **Contact friction** is the scenario's on every pair: the shapes and the table make no contacts
  by MuJoCo's type bits (``contype = conaffinity = 0``); each link meets each shape through an
  explicit ``<pair>`` whose friction is :func:`tendrilsim.mechanics.combine_friction` of the
  module's ``friction`` and the shape's (the table's ``friction`` as it is). Two links of the
  chain meet by MuJoCo's type bits with the modules' own ``friction`` on their geoms (MuJoCo takes
  the larger, equal to the combined coefficient where the two modules' are equal; links of
  modules with different coefficients get explicit pairs).
- **Contact settings** (:data:`CONTACT`): elliptic friction cone, ``impratio`` 10, ``solref``
  and ``solimp`` below, and MuJoCo's noslip post-solver (:data:`CONTACT` ``noslip_iterations``),
  which removes the soft model's creep in every friction dimension: the contacts' (the capstan
  holds) and the hinges' friction loss (a hinge stays inside its friction band).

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
from tendrilsim.mechanics import DEFAULT_FRICTION, combine_friction

__all__ = [
    "CONTACT",
    "DEFAULT_FRICTION",
    "PIN_DAMPING",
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
#: viscous damping of a hinge whose file gives no ``hinge_damping``, N m s/rad: the paper's pin
#: joint (a pin in a printed bore) is not characterised in the paper; this is an estimate, about
#: five times the critical damping ``2 sqrt(2 a^2 k_M I)`` of one cold upper element of the
#: paper's module (0.0019 N m s/rad, ``I`` = 4.0e-5 kg m^2 about the hinge), so that a module
#: that hangs free stops swinging within seconds and a run under gravity settles
#: (``examples/robot_pole.toml``)
PIN_DAMPING = 0.01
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
    # the stops and the hinges' friction loss: impedance near 1, so that a stop holds within
    # 0.5 deg under the chain's weight and on impact
    "solimplimit": "0.99 0.9999 0.0005 0.5 2",
    "noslip_iterations": "5",
    "noslip_tolerance": "1e-10",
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
    cuts : list of (str, str)
        A chain in segments: each segment's first body and the body it is nested under.
    prefixes : list of str
        Per module, what the compiled model puts before its bodies', joints', geoms' and
        sites' names (:meth:`name`; empty but for a chain in segments).
    max_step : float, s
    payload_body : str or None
    drives : list of list of str
        ``drives[j][h]``: the joint equality that holds hinge ``h`` of an ideal module ``j`` at
        its commanded angle (its ``polycoef[0]``, rad); empty for SMA modules.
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
    drives: list[list[str]] = field(default_factory=list)
    cuts: list[tuple[str, str]] = field(default_factory=list)
    prefixes: list[str] = field(default_factory=list)

    def name(self, j: int, name: str) -> str:
        """The compiled model's name of module ``j``'s body, joint, geom or site ``name``."""
        return (self.prefixes[j] if self.prefixes else "") + name

    def compile(self, mj: Any) -> Any:
        """The ``MjModel`` (``mj`` the ``mujoco`` module): the text itself, or, for a chain in
        segments, the text with each segment nested under the body before it (``MjSpec``)."""
        if not self.cuts:
            return mj.MjModel.from_xml_string(self.xml)
        spec = mj.MjSpec.from_string(self.xml)
        spec.copy_during_attach = True
        for k, (first, under) in enumerate(self.cuts, start=1):
            parent = spec.body(_segment_prefix(k - 1) + under)
            root = spec.body(first)
            parent.add_frame().attach_body(root, _segment_prefix(k), "")
            spec.delete(root)
        return spec.compile()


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


def _friction(mu: float) -> str:
    """A geom's or a pair's friction: sliding ``mu``, MuJoCo's default torsional and rolling."""
    return fmt_vec([mu, 0.005, 0.0001])


def _pair_friction(mu: float) -> str:
    """A ``<pair>``'s five coefficients: ``mu`` in both tangential directions, then the rest."""
    return fmt_vec([mu, mu, 0.005, 0.0001, 0.0001])


def _shape_geom(world: ET.Element, i: int, spec: Any, reach: float, center: FloatArray) -> str:
    kind = spec.kind
    name = f"{spec.role}{i}"
    mu = float(_attr(spec, ("friction",), DEFAULT_FRICTION))
    attrs = {"name": name, "class": "shape", "friction": _friction(mu)}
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
    segments: bool = False,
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
    segments : bool
        Allow a chain deeper than MuJoCo's XML reader takes (more than ``MAX_DEPTH / 2``
        modules): the text then holds the chain in segments of ``MAX_DEPTH / 2`` modules, each
        under the world, and :meth:`RobotMJCF.compile` nests them (the engine's model; such a
        text is not a model by itself). False: refuse such a chain (a file to export).

    Returns
    -------
    RobotMJCF
    """
    rb = scenario.robot
    mods = rb.modules
    n = len(mods)
    H = mods[0].hinges
    if 2 * n > MAX_DEPTH and not segments:
        from tendrilsim.errors import InputError

        raise InputError(
            f"MJCF of a robot: {n} modules nest {2 * n} bodies; MuJoCo's XML reader takes at most "
            f"500 nested elements, so at most {MAX_DEPTH // 2} modules fit in one file (the "
            "mujoco engine runs longer chains)"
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
        "noslip_tolerance": CONTACT["noslip_tolerance"],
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
        default, "joint",
        {"armature": fmt(ARMATURE), "solreflimit": CONTACT["solreflimit"],
         "solimplimit": CONTACT["solimplimit"]},
    )  # fmt: skip
    chain_cls = ET.SubElement(default, "default", {"class": "link"})
    ET.SubElement(
        chain_cls, "geom",
        {"type": "capsule", "contype": str(_CHAIN_TYPE), "conaffinity": str(_CHAIN_TYPE
         | _SHAPE_TYPE), "rgba": _LINK_RGBA, "condim": "3", "group": "0"},
    )  # fmt: skip
    shape_cls = ET.SubElement(default, "default", {"class": "shape"})
    ET.SubElement(
        shape_cls, "geom",
        {"contype": "0", "conaffinity": "0", "condim": "3", "rgba": "0.45 0.35 0.25 0.6"},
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
             "friction": _friction(table.friction)},
        )  # fmt: skip
        _pose(g, T)
        geoms["table"] = ("table", -1)

    joints: list[list[str]] = []
    tendons: list[list[list[str]]] = []
    touch: list[dict[int, list[str]]] = []
    lie = table is not None and _lies_on(table, B, mods)
    link_geoms: list[tuple[str, float, int]] = []  # (name, the module's friction, module)
    chain_geoms: list[tuple[str, float, int]] = []  # (name, friction, its rigid body)
    parent = world
    offset = B.copy()
    qpos: list[float] = []
    per = MAX_DEPTH // 2
    cuts: list[tuple[str, str]] = []  # (a segment's first body, the body it belongs under)
    for j, mod in enumerate(mods):
        if j > 0 and j % per == 0:  # a new segment: under the world until compile() nests it
            cuts.append((f"m{j}_basal", f"m{j - 1}_upper"))
            parent = world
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
        if not getattr(mod, "damping_written", True):
            damping = PIN_DAMPING
        friction = float(_attr(mod, ("hinge_friction", "frictionloss"), 0.0))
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
        if lie:
            r_lie = fmt(r)
            ET.SubElement(
                upper, "joint",
                {"name": f"m{j}_lie", "type": "slide", "axis": "0 1 0",
                 "range": f"-{r_lie} {r_lie}"},
            )  # fmt: skip
            qpos.append(0.0)
        joints.append(names)
        _link_inertial(upper, mu, hu, mod.width, zu)
        for body, ln, elem in ((basal, hb, "basal"), (upper, hu, "upper")):
            gname = f"m{j}_{elem}"
            mu_link = float(getattr(mod, "friction", DEFAULT_FRICTION))
            attrs = {"name": gname, "class": "link", "size": fmt(r), "friction": _friction(mu_link)}
            if not (j == 0 and elem == "basal"):  # the first basal element is welded to the world
                link_geoms.append((gname, mu_link, j))
            # the rigid body it moves with: 0 the world, w the upper element of module w - 1
            chain_geoms.append((gname, mu_link, j if elem == "basal" else j + 1))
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
    if n > 1:  # the next module's basal element moves with m0_upper: the same filter
        ET.SubElement(contact, "exclude", {"body1": "m0_basal", "body2": "m1_basal"})
    shape_mu: list[tuple[str, float, bool]] = [
        (name, float(_attr(scenario.support[who[1]], ("friction",), DEFAULT_FRICTION)), False)
        for name, who in geoms.items()
        if who[0] == "support"
    ]
    if table is not None:
        shape_mu.append(("table", float(table.friction), True))
    for gname, mu_link, _ in link_geoms:
        for sname, mu_shape, is_table in shape_mu:
            mu = mu_shape if is_table else float(combine_friction(mu_link, mu_shape))
            ET.SubElement(
                contact, "pair",
                {"geom1": gname, "geom2": sname, "condim": "3", "friction": _pair_friction(mu),
                 "solref": CONTACT["solref"], "solimp": CONTACT["solimp"]},
            )  # fmt: skip
    if len({mu for _, mu, _ in chain_geoms}) > 1:  # modules of different friction meet
        # the pairs MuJoCo's filters let meet: rigid bodies neither the same nor parent and
        # child (module 0's basal element, welded to the world, is excluded from the next body)
        for a, (ga, mua, wa) in enumerate(chain_geoms):
            for gb, mub, wb in chain_geoms[a + 1 :]:
                if mua != mub and abs(wa - wb) > 1:
                    mu = float(combine_friction(mua, mub))
                    ET.SubElement(
                        contact, "pair",
                        {"geom1": ga, "geom2": gb, "condim": "3", "friction": _pair_friction(mu),
                         "solref": CONTACT["solref"], "solimp": CONTACT["solimp"]},
                    )  # fmt: skip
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
    drives: list[list[str]] = []
    eq = None
    for j, mod in enumerate(mods):
        if getattr(mod.actuator, "model", "sma") != "ideal":
            drives.append([])
            continue
        eq = ET.SubElement(root, "equality") if eq is None else eq
        drives.append([f"{jn}_drive" for jn in joints[j]])
        for jn, q in zip(joints[j], th[j], strict=True):
            ET.SubElement(
                eq, "joint",
                {"name": f"{jn}_drive", "joint1": jn, "polycoef": fmt_vec([q, 0, 0, 0, 0]),
                 "solref": CONTACT["solreflimit"], "solimp": CONTACT["solimplimit"]},
            )  # fmt: skip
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
        drives=drives, cuts=cuts, prefixes=[_segment_prefix(j // per) for j in range(n)],
    )  # fmt: skip


def _segment_prefix(k: int) -> str:
    """Names of segment ``k``'s elements once nested (:meth:`RobotMJCF.compile`)."""
    return "" if k == 0 else f"s{k}_"


def _lies_on(table: Any, base: FloatArray, mods: Any) -> bool:
    """Whether a planar chain lies on the table: 2d modules, the table's normal along the
    hinges' axis (the base's y) — the chain's bodies then slide on it along that normal."""
    if any(getattr(m, "dof", "2d") != "2d" for m in mods):
        return False
    n = np.asarray(table.unit_normal, dtype=float)
    return abs(float(n @ np.asarray(base, dtype=float)[:3, 1])) > 1.0 - 1e-9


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
