"""URDF of a modular robot (``[robot]`` scenario): the links, hinges and frames of its MJCF.

The tree, SI units (``docs/export.md``, *A robot to URDF*):

- ``world`` -> fixed joint ``base_fixed`` (the chain's base pose) -> ``m0_basal``;
- module ``j``: link ``m{j}_basal`` (from the module's base to its hinge) -> revolute joint
  ``m{j}_h0`` about y at the hinge (it bends toward +x) -> link ``m{j}_upper`` (from the hinge to
  the module's top); a 3d module has a second revolute joint ``m{j}_h1`` about -x (toward +y)
  between them, through a massless link ``m{j}_hinge``: the product ``Ry(a) Rx(-b)`` of the
  MJCF's two hinges in one body and of :class:`tendrilsim.robot.ModuleChain`;
- fixed joint ``m{j}_weld`` -> ``m{j+1}_basal`` at the top of ``m{j}_upper`` (the MJCF nests the
  next module's basal body there without a joint);
- fixed link ``tip`` at the top of the last module (the MJCF's site ``tip``), and ``payload``
  with its mass when the scenario has one; supports, obstacles and the table are fixed links
  hanging from ``world``.

Every link's frame is the MJCF body of the same name (``tests/test_export_robot_urdf.py``
compares them in MuJoCo). Links carry the MJCF's inertia (a solid box of the module's width,
:data:`~tendrilsim.export._robot_mjcf.THICKNESS_RATIO` times the width and the link's length,
with the scenario's mass split) and, for collision and display, the MJCF's capsule of radius
``width / 2`` as a cylinder and two spheres (URDF has no capsule). A hinge's limits are its stop;
its damping and friction loss are the scenario's. The springs, switches and contact settings
have no URDF form (the MJCF has them); the hinges are moved by springs, not motors, so each
``<limit>`` has ``effort`` and ``velocity`` 0.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.errors import InputError
from tendrilsim.export._chain import rotation_to, rpy_from_matrix
from tendrilsim.export._io import fmt, fmt_vec, xml_text
from tendrilsim.export._robot_mjcf import (
    BOUND_INERTIA,
    BOUND_MASS,
    THICKNESS_RATIO,
    _mass_split,
)

__all__ = ["RobotURDF", "robot_urdf"]

FloatArray = NDArray[np.float64]

#: the thickness of the slab that stands for a plane (the table, a plane support), as a fraction
#: of the chain's length; the slab's top face is the plane
_SLAB = 0.01


@dataclass
class RobotURDF:
    """The URDF text of a robot and its joints' names and values.

    Attributes
    ----------
    xml : str
    joints : list of list of str
        ``joints[j][h]``: hinge ``h`` of module ``j`` (``m{j}_h{h}``, as in the MJCF).
    positions : dict of str to float
        Each hinge's angle in the exported state, rad.
    """

    xml: str
    joints: list[list[str]]
    positions: dict[str, float]


def _origin(el: ET.Element, T: FloatArray) -> None:
    attrs = {}
    if np.any(T[:3, 3] != 0.0):
        attrs["xyz"] = fmt_vec(T[:3, 3])
    rpy = rpy_from_matrix(T[:3, :3])
    if any(v != 0.0 for v in rpy):
        attrs["rpy"] = fmt_vec(rpy)
    if attrs:
        ET.SubElement(el, "origin", attrs)


def _translation(z: float) -> FloatArray:
    T = np.eye(4)
    T[2, 3] = z
    return T


def _inertial(link: ET.Element, mass: float, length: float, width: float, z0: float) -> None:
    """The MJCF's inertia: a solid box ``width x THICKNESS_RATIO width x length`` at ``z0``."""
    t = THICKNESS_RATIO * width
    m = max(mass, BOUND_MASS)
    ix = max(m * (t * t + length * length) / 12.0, BOUND_INERTIA)
    iy = max(m * (width * width + length * length) / 12.0, BOUND_INERTIA)
    iz = max(m * (width * width + t * t) / 12.0, BOUND_INERTIA)
    el = ET.SubElement(link, "inertial")
    _origin(el, _translation(z0))
    ET.SubElement(el, "mass", {"value": fmt(m)})
    ET.SubElement(
        el, "inertia",
        {"ixx": fmt(ix), "ixy": "0", "ixz": "0", "iyy": fmt(iy), "iyz": "0", "izz": fmt(iz)},
    )  # fmt: skip


def _capsule(link: ET.Element, name: str, length: float, radius: float) -> None:
    """The MJCF's capsule along the link's z axis (0 to ``length``): a cylinder and two balls,
    as collision and visual geometry."""
    for tag in ("visual", "collision"):
        parts: list[tuple[str, FloatArray, str, dict[str, str]]] = [
            ("ball0", _translation(0.0), "sphere", {"radius": fmt(radius)}),
        ]
        if length > 0.0:
            parts += [
                ("rod", _translation(0.5 * length), "cylinder",
                 {"radius": fmt(radius), "length": fmt(length)}),
                ("ball1", _translation(length), "sphere", {"radius": fmt(radius)}),
            ]  # fmt: skip
        for part, T, kind, size in parts:
            el = ET.SubElement(link, tag, {"name": f"{name}_{part}"})
            _origin(el, T)
            ET.SubElement(ET.SubElement(el, "geometry"), kind, size)
            if tag == "visual":
                ET.SubElement(el, "material", {"name": "module"})


def _fixed(robot: ET.Element, name: str, parent: str, child: str, T: FloatArray) -> None:
    j = ET.SubElement(robot, "joint", {"name": name, "type": "fixed"})
    _origin(j, T)
    ET.SubElement(j, "parent", {"link": parent})
    ET.SubElement(j, "child", {"link": child})


def _shape_link(robot: ET.Element, name: str, spec: Any, reach: float, center: FloatArray) -> None:
    """A support, an obstacle or the table: a fixed link from ``world`` with its shape."""
    kind = spec.kind if hasattr(spec, "kind") else "plane"
    T = np.eye(4)
    if kind == "cylinder":
        c = np.asarray(spec.center, dtype=float)
        a = np.asarray(spec.axis, dtype=float)
        a = a / np.linalg.norm(a)
        length = getattr(spec, "length", None)
        if length is None:  # infinite: long enough to be out of the chain's reach at both ends
            length = 2.0 * (abs(float(a @ (center - c))) + 2.0 * reach)
        geom = ("cylinder", {"radius": fmt(spec.radius), "length": fmt(length)})
        T[:3, :3] = rotation_to(a)
        T[:3, 3] = c
    elif kind == "sphere":
        geom = ("sphere", {"radius": fmt(spec.radius)})
        T[:3, 3] = np.asarray(spec.center, dtype=float)
    elif kind == "plane":
        n = np.asarray(getattr(spec, "unit_normal", None) or spec.normal, dtype=float)
        n = n / np.linalg.norm(n)
        p = np.asarray(spec.point, dtype=float)
        foot = center - float((center - p) @ n) * n
        slab = _SLAB * reach
        geom = ("box", {"size": fmt_vec([4 * reach, 4 * reach, slab])})
        T[:3, :3] = rotation_to(n)
        T[:3, 3] = foot - 0.5 * slab * n  # the slab's top face is the plane
    else:
        raise InputError(
            f"URDF of a robot: a {kind!r} support has no URDF shape yet (cylinders, spheres, "
            "planes)"
        )
    link = ET.SubElement(robot, "link", {"name": name})
    for tag in ("visual", "collision"):
        el = ET.SubElement(link, tag, {"name": f"{name}_{tag}"})
        ET.SubElement(ET.SubElement(el, "geometry"), geom[0], geom[1])
        if tag == "visual":
            ET.SubElement(el, "material", {"name": "shape"})
    _fixed(robot, f"{name}_fixed", "world", name, T)


def robot_urdf(
    scenario: Any,
    base: FloatArray | None = None,
    theta: FloatArray | None = None,
    *,
    comment: str | None = None,
) -> RobotURDF:
    """The URDF of a robot scenario with its chain's base at ``base`` (4, 4).

    Parameters
    ----------
    scenario : RobotScenario
        Its ``robot.modules``, ``support`` and (when present) ``world``, ``robot.payload``:
        read by attribute, as :func:`~tendrilsim.export.robot_mjcf` reads them.
    base : ndarray (4, 4), optional
        The chain's base frame (default: the identity), the origin of the joint ``base_fixed``.
    theta : ndarray (n, H), rad, optional
        The hinge angles of the exported state (default zeros): URDF holds no state, so they are
        returned as ``positions`` (and written beside the file by
        :func:`~tendrilsim.export.write_robot_urdf`).
    comment : str, optional
        Put before the root element.

    Returns
    -------
    RobotURDF
    """
    rb = scenario.robot
    mods = rb.modules
    n = len(mods)
    H = int(mods[0].hinges)
    B = np.eye(4) if base is None else np.asarray(base, dtype=float)
    th = np.zeros((n, H)) if theta is None else np.asarray(theta, dtype=float).reshape(n, H)
    if B.shape != (4, 4) or not np.all(np.isfinite(B)) or not np.all(np.isfinite(th)):
        raise InputError("URDF of a robot: base must be a finite (4, 4) pose and theta finite")
    reach = float(sum(m.length for m in mods))
    center = B[:3, 3] + 0.5 * reach * B[:3, 2]
    robot = ET.Element("robot", {"name": str(getattr(scenario, "name", "robot"))})
    for mat, rgba in (("module", "0.55 0.62 0.72 1"), ("shape", "0.45 0.35 0.25 0.6")):
        ET.SubElement(ET.SubElement(robot, "material", {"name": mat}), "color", {"rgba": rgba})
    ET.SubElement(robot, "link", {"name": "world"})
    for i, spec in enumerate(getattr(scenario, "support", ())):
        _shape_link(robot, f"{spec.role}{i}", spec, reach, center)
    world_spec = getattr(scenario, "world", None)
    table = None if world_spec is None else getattr(world_spec, "table", None)
    if table is not None:
        _shape_link(robot, "table", table, reach, center)
    joints: list[list[str]] = []
    positions: dict[str, float] = {}
    parent, T_parent = "world", B
    for j, mod in enumerate(mods):
        r = 0.5 * float(mod.width)
        mb, zb, mu, zu = _mass_split(mod)
        hb, hu = float(mod.hinge), float(mod.length - mod.hinge)
        basal, upper = f"m{j}_basal", f"m{j}_upper"
        link = ET.SubElement(robot, "link", {"name": basal})
        _inertial(link, mb, hb, float(mod.width), zb)
        _capsule(link, basal, hb, r)
        _fixed(robot, "base_fixed" if j == 0 else f"m{j - 1}_weld", parent, basal, T_parent)
        damping = float(getattr(mod, "hinge_damping", 0.0) or 0.0)
        friction = float(getattr(mod, "hinge_friction", 0.0) or 0.0)
        names = []
        chain = [basal] + ([f"m{j}_hinge"] if H == 2 else []) + [upper]
        for h, axis in zip(range(H), ([0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]), strict=False):
            jn = f"m{j}_h{h}"
            joint = ET.SubElement(robot, "joint", {"name": jn, "type": "revolute"})
            _origin(joint, _translation(hb) if h == 0 else np.eye(4))
            ET.SubElement(joint, "parent", {"link": chain[h]})
            ET.SubElement(joint, "child", {"link": chain[h + 1]})
            ET.SubElement(joint, "axis", {"xyz": fmt_vec(axis)})
            lim = float(mod.limit_angle)
            ET.SubElement(
                joint, "limit",
                {"lower": fmt(-lim), "upper": fmt(lim), "effort": "0", "velocity": "0"},
            )  # fmt: skip
            if damping > 0 or friction > 0:
                ET.SubElement(
                    joint, "dynamics", {"damping": fmt(damping), "friction": fmt(friction)}
                )
            names.append(jn)
            positions[jn] = float(th[j, h])
        if H == 2:  # the massless link between the two hinges (URDF: one joint per link)
            ET.SubElement(robot, "link", {"name": f"m{j}_hinge"})
        link = ET.SubElement(robot, "link", {"name": upper})
        _inertial(link, mu, hu, float(mod.width), zu)
        _capsule(link, upper, hu, r)
        joints.append(names)
        parent, T_parent = upper, _translation(hu)
    ET.SubElement(robot, "link", {"name": "tip"})
    _fixed(robot, "tip_fixed", parent, "tip", T_parent)
    payload = getattr(rb, "payload", None)
    pmass = float(getattr(payload, "mass", payload) or 0.0) if payload is not None else 0.0
    if pmass > 0 and math.isfinite(pmass):
        link = ET.SubElement(robot, "link", {"name": "payload"})
        el = ET.SubElement(link, "inertial")
        ET.SubElement(el, "mass", {"value": fmt(pmass)})
        b = fmt(BOUND_INERTIA)
        ET.SubElement(
            el, "inertia", {"ixx": b, "ixy": "0", "ixz": "0", "iyy": b, "iyz": "0", "izz": b}
        )
        _fixed(robot, "payload_fixed", parent, "payload", T_parent)
    return RobotURDF(xml_text(robot, comment), joints, positions)
