"""URDF writer: one link per joint of the paper's Table 1 chain, supports as fixed links."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from tendrilsim.errors import InputError
from tendrilsim.export._chain import END, FIXED, rotation_to, rpy_from_matrix
from tendrilsim.export._io import fmt, fmt_vec, xml_text
from tendrilsim.export._state import JOINTS, Chord, ExportState, FloatArray
from tendrilsim.export._style import COLORS, display_radius, header, reach

__all__ = ["urdf_text"]


def _origin(parent: ET.Element, R: FloatArray | None = None, t: Any = None) -> None:
    attrs = {}
    if t is not None and np.any(np.asarray(t) != 0.0):
        attrs["xyz"] = fmt_vec(t)
    if R is not None:
        rpy = rpy_from_matrix(R)
        if any(v != 0.0 for v in rpy):
            attrs["rpy"] = fmt_vec(rpy)
    if attrs:
        ET.SubElement(parent, "origin", attrs)


def _capsule(
    link: ET.Element, tag: str, name: str, d: float, radius: float, material: str | None
) -> None:
    """A capsule along the chord (the link's ``-y`` axis, 0 to ``d``): a cylinder and two balls."""
    parts: list[tuple[str, Any, FloatArray | None, dict[str, str]]] = [
        ("ball0", np.zeros(3), None, {"radius": fmt(radius)}),
        ("ball1", np.array([0.0, -d, 0.0]), None, {"radius": fmt(radius)}),
    ]
    if d > 0.0:
        parts.insert(
            0,
            (
                "rod",
                np.array([0.0, -0.5 * d, 0.0]),
                FIXED[2],
                {"radius": fmt(radius), "length": fmt(d)},
            ),
        )
    for part, t, R, size in parts:
        el = ET.SubElement(link, tag, {"name": f"{name}_{part}"})
        _origin(el, R, t)
        geom = ET.SubElement(el, "geometry")
        ET.SubElement(geom, "cylinder" if part == "rod" else "sphere", size)
        if material is not None:
            ET.SubElement(el, "material", {"name": material})


def _support_link(robot: ET.Element, j: int, s: dict[str, Any], state: ExportState) -> str:
    name = f"{s['role']}{j}"
    R = np.eye(3)
    base_pos = state.base[:3, 3]
    L = reach(state)
    if s["kind"] not in ("cylinder", "sphere", "plane"):
        raise InputError(f"URDF export has no primitive for a {s['kind']!r} support")
    if s["kind"] == "cylinder":
        R = rotation_to(s["axis"])
        t = s["center"]
        length = s["length"]
        if length is None:
            length = 2.0 * (abs(float(np.dot(s["axis"], base_pos - s["center"]))) + 2.0 * L)
        shape = ("cylinder", {"radius": fmt(s["radius"]), "length": fmt(length)})
    elif s["kind"] == "sphere":
        t = s["center"]
        shape = ("sphere", {"radius": fmt(s["radius"])})
    else:
        n = s["normal"]
        R = rotation_to(n)
        foot = base_pos - np.dot(base_pos - s["point"], n) * n  # the base projected on the plane
        side = 2.0 * (float(np.linalg.norm(foot - s["point"])) + 2.0 * L)
        depth = L
        t = foot - 0.5 * depth * n
        shape = ("box", {"size": fmt_vec([side, side, depth])})
    joint = ET.SubElement(robot, "joint", {"name": f"{name}_fixed", "type": "fixed"})
    _origin(joint, R, t)
    ET.SubElement(joint, "parent", {"link": "world"})
    ET.SubElement(joint, "child", {"link": name})
    link = ET.SubElement(robot, "link", {"name": name})
    for tag in ("visual", "collision"):
        el = ET.SubElement(link, tag, {"name": f"{name}_{tag}"})
        geom = ET.SubElement(el, "geometry")
        ET.SubElement(geom, shape[0], shape[1])
        if tag == "visual":
            ET.SubElement(el, "material", {"name": s["role"]})
    return name


def urdf_text(
    state: ExportState,
    *,
    coupled: bool,
    chord: Chord,
    visual_radius: float | None,
    joints_file: str | None,
    effort: float = 1.0,
    velocity: float = 1.0,
) -> str:
    """The URDF of ``state`` (see :func:`tendrilsim.export.to_urdf`)."""
    robot = ET.Element("robot", {"name": state.name})
    for role, rgba in COLORS.items():
        mat = ET.SubElement(robot, "material", {"name": role})
        ET.SubElement(mat, "color", {"rgba": fmt_vec(rgba)})
    ET.SubElement(robot, "link", {"name": "world"})
    parent = "world"
    joint = ET.SubElement(robot, "joint", {"name": "base_fixed", "type": "fixed"})
    _origin(joint, state.base[:3, :3], state.base[:3, 3])
    ET.SubElement(joint, "parent", {"link": "world"})
    ET.SubElement(joint, "child", {"link": "base"})
    ET.SubElement(robot, "link", {"name": "base"})
    parent = "base"
    q = state.joint_values()
    limits = state.joint_limits()
    vr = display_radius(state, visual_radius)
    for i in range(state.n):
        for j, jname in enumerate(JOINTS):
            child = f"s{i}_l{j + 1}"
            full = f"s{i}_{jname}"
            prismatic = jname == "d3"
            if prismatic and chord == "fixed":
                joint = ET.SubElement(robot, "joint", {"name": full, "type": "fixed"})
                _origin(joint, FIXED[j], FIXED[j] @ np.array([0.0, 0.0, q[i, 2]]))
            else:
                lo, hi = limits[i, j]
                kind = "prismatic" if prismatic else "revolute"
                if not math.isfinite(lo):
                    kind = "continuous"
                joint = ET.SubElement(robot, "joint", {"name": full, "type": kind})
                _origin(joint, FIXED[j])
            ET.SubElement(joint, "parent", {"link": parent})
            ET.SubElement(joint, "child", {"link": child})
            if not (prismatic and chord == "fixed"):
                ET.SubElement(joint, "axis", {"xyz": "0 0 1"})
                lo, hi = limits[i, j]
                lim = {"effort": fmt(effort), "velocity": fmt(velocity)}
                if math.isfinite(lo):
                    lim = {"lower": fmt(lo), "upper": fmt(hi), **lim}
                ET.SubElement(joint, "limit", lim)
                if coupled and jname in ("theta3", "theta4"):
                    leader, mult = ("theta2", 1.0) if jname == "theta3" else ("theta1", -1.0)
                    ET.SubElement(
                        joint,
                        "mimic",
                        {"joint": f"s{i}_{leader}", "multiplier": fmt(mult), "offset": "0"},
                    )
            link = ET.SubElement(robot, "link", {"name": child})
            if jname == "theta2":  # the chord, from the universal joint at the section's start
                d = float(q[i, 2])
                _capsule(link, "visual", f"s{i}_chord", d, vr, "tendril")
                if state.radius > 0.0:
                    _capsule(link, "collision", f"s{i}_chord", d, state.radius, None)
            parent = child
        joint = ET.SubElement(robot, "joint", {"name": f"s{i}_end", "type": "fixed"})
        _origin(joint, END)
        ET.SubElement(joint, "parent", {"link": parent})
        ET.SubElement(joint, "child", {"link": f"s{i}"})
        ET.SubElement(robot, "link", {"name": f"s{i}"})
        parent = f"s{i}"
    for j, s in enumerate(state.supports):
        _support_link(robot, j, s, state)
    note = header(state, "URDF")
    where = joints_file or "tendrilsim.export.ExportState.joint_positions()"
    note += f"\nURDF has no initial joint positions: this state's joint values are in {where}."
    return xml_text(robot, note)
