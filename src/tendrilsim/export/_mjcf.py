"""MJCF writer: two bodies per section (the chord and the end frame), posed as in the state."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from tendrilsim.errors import InputError
from tendrilsim.export._chain import quat_from_matrix, rotation_to, section_bodies
from tendrilsim.export._io import fmt, fmt_vec
from tendrilsim.export._state import JOINTS, Chord, ExportState, FloatArray
from tendrilsim.export._style import COLORS, display_radius, header, reach
from tendrilsim.shapes import SHAPES

__all__ = ["MAX_SECTIONS", "PART_DEPTH", "mjcf_documents"]

#: MuJoCo's kinematic tree is at most 1023 bodies deep: the base and two bodies per section
MAX_SECTIONS = 511
#: MuJoCo's XML parser (tinyxml2) reads at most 500 nested elements per file: longer chains go on in
#: included files of this many bodies each
PART_DEPTH = 400
#: lower bounds of each body's mass (kg) and inertia (kg m^2): the bodies of a millimetre-scale
#: tendril would be below MuJoCo's numerical range (its mass matrix would be singular)
BOUND_MASS, BOUND_INERTIA = 1e-6, 1e-12
#: joint armature (kg m^2 for hinges): keeps the mass matrix regular where a chord is short, which
#: makes the hinges at its two ends nearly coaxial
ARMATURE = 1e-12
#: indentation stops growing past this depth (deep chains would be mostly spaces otherwise)
_MAX_INDENT = 24
#: a chord shorter than this is drawn as a ball (MuJoCo rejects a capsule of zero length)
_MIN_CHORD = 1e-12

# collision classes: the tendril (contype 2) collides with supports and obstacles (conaffinity 2)
# and they with it, but neither with itself
_TENDRIL_TYPE, _SHAPE_TYPE = 2, 1


def _pose(el: ET.Element, T: FloatArray) -> None:
    if np.any(T[:3, 3] != 0.0):
        el.set("pos", fmt_vec(T[:3, 3]))
    q = quat_from_matrix(T[:3, :3])
    if not (q[0] == 1.0 and not np.any(q[1:])):
        el.set("quat", fmt_vec(q))


def _indent(el: ET.Element, level: int = 0) -> None:
    """Like ``ET.indent`` with two spaces, but no deeper than ``_MAX_INDENT`` levels."""
    pad = "\n" + "  " * min(level + 1, _MAX_INDENT)
    children = list(el)
    if children:
        if not (el.text or "").strip():
            el.text = pad
        for child in children:
            _indent(child, level + 1)
            if not (child.tail or "").strip():
                child.tail = pad
        children[-1].tail = "\n" + "  " * min(level, _MAX_INDENT)


def _text(root: ET.Element, comment: str | None) -> str:
    _indent(root)
    head = '<?xml version="1.0" encoding="utf-8"?>\n'
    if comment:
        head += "<!--\n" + comment.replace("--", "- -").rstrip() + "\n-->\n"
    return head + ET.tostring(root, encoding="unicode") + "\n"


def _defaults(root: ET.Element, radius: float, vr: float) -> None:
    default = ET.SubElement(root, "default")
    classes: list[tuple[str, dict[str, str]]] = [
        (
            "tendril",
            {
                "type": "capsule", "size": fmt(radius if radius > 0 else vr),
                "contype": str(_TENDRIL_TYPE), "conaffinity": str(_SHAPE_TYPE),
                "margin": "0", "gap": "0", "rgba": fmt_vec(COLORS["tendril"]),
            },
        ),
        (
            "tendril_visual",
            {
                "type": "capsule", "size": fmt(vr), "contype": "0", "conaffinity": "0",
                "group": "1", "rgba": fmt_vec(COLORS["tendril"]),
            },
        ),
    ]  # fmt: skip
    for role in ("support", "obstacle"):
        classes.append(
            (
                role,
                {
                    "contype": str(_SHAPE_TYPE), "conaffinity": str(_TENDRIL_TYPE),
                    "margin": "0", "gap": "0", "rgba": fmt_vec(COLORS[role]),
                },
            )
        )  # fmt: skip
    for name, geom in classes:
        cls = ET.SubElement(default, "default", {"class": name})
        ET.SubElement(cls, "geom", geom)
    ET.SubElement(default, "joint", {"armature": fmt(ARMATURE)})
    site = ET.SubElement(default, "default", {"class": "frame"})
    ET.SubElement(site, "site", {"size": fmt(vr), "rgba": "0.9 0.9 0.2 0.5", "group": "2"})


def _support_mesh(
    root: ET.Element, world: ET.Element, name: str, s: dict[str, Any], state: ExportState
) -> None:
    """A shape kind without an MJCF primitive, as a mesh of its surface near the tendril (its
    kind's :meth:`~tendrilsim.shapes.ShapeKind.surface`; MuJoCo collides with its convex hull)."""
    kind = SHAPES[str(s["kind"])]
    L = reach(state)
    base_pos = state.base[:3, 3]
    grid = kind.surface(kind.view(s), base_pos - 2.0 * L, base_pos + 2.0 * L, 24)
    if grid is None:
        raise InputError(
            f"MJCF export: a {s['kind']!r} support has no primitive and its kind draws no surface"
        )
    vertices = np.stack([np.ravel(g) for g in grid], axis=1)
    asset = root.find("asset")
    if asset is None:
        asset = ET.SubElement(root, "asset")
    ET.SubElement(asset, "mesh", {"name": f"{name}_mesh", "vertex": fmt_vec(vertices.ravel())})
    ET.SubElement(
        world, "geom", {"name": name, "class": s["role"], "type": "mesh", "mesh": f"{name}_mesh"}
    )


def _support_geom(
    root: ET.Element, world: ET.Element, j: int, s: dict[str, Any], state: ExportState
) -> None:
    name = f"{s['role']}{j}"
    base_pos = state.base[:3, 3]
    L = reach(state)
    attrs = {"name": name, "class": s["role"]}
    T = np.eye(4)
    if s["kind"] not in ("cylinder", "sphere", "plane"):
        _support_mesh(root, world, name, s, state)
        return
    if s["kind"] == "cylinder":
        half = s["length"] / 2.0 if s["length"] is not None else None
        if half is None:  # infinite: long enough for any pose of the tendril about its base
            half = abs(float(np.dot(s["axis"], base_pos - s["center"]))) + 2.0 * L
        attrs.update(type="cylinder", size=fmt_vec([s["radius"], half]))
        T[:3, :3] = rotation_to(s["axis"])
        T[:3, 3] = s["center"]
    elif s["kind"] == "sphere":
        attrs.update(type="sphere", size=fmt(s["radius"]))
        T[:3, 3] = s["center"]
    else:
        n = s["normal"]
        foot = base_pos - np.dot(base_pos - s["point"], n) * n
        half = float(np.linalg.norm(foot - s["point"])) + 2.0 * L  # drawn size; infinite anyway
        attrs.update(type="plane", size=fmt_vec([half, half, 0.1 * half]))
        T[:3, :3] = rotation_to(n)
        T[:3, 3] = foot
    geom = ET.SubElement(world, "geom", attrs)
    _pose(geom, T)


def mjcf_documents(
    state: ExportState, *, coupled: bool, chord: Chord, visual_radius: float | None, stem: str
) -> list[tuple[str, str]]:
    """The MJCF of ``state`` as ``(file name, text)`` pairs: the main file first, then parts.

    ``stem`` names the parts (``{stem}.part{k}.xml``), included by their relative file name.
    """
    n = state.n
    if n > MAX_SECTIONS:
        raise InputError(
            f"MJCF export: {n} sections; MuJoCo's kinematic tree is at most 1023 bodies deep and a "
            f"section takes two, so at most {MAX_SECTIONS} sections fit (URDF has no such limit)"
        )
    vr = display_radius(state, visual_radius)
    root = ET.Element("mujoco", {"model": f"{state.name} ({state.label})"})
    ET.SubElement(
        root,
        "compiler",
        {
            "angle": "radian",
            "autolimits": "true",
            "boundmass": fmt(BOUND_MASS),
            "boundinertia": fmt(BOUND_INERTIA),
        },
    )
    # gravity off: without joint stiffness the chain would fall; this way a simulation (the viewer)
    # holds the exported state. Tight convex-collision tolerances: capsule-cylinder distances to
    # ~1e-13 m instead of ~1e-9 m with MuJoCo's default tolerance 1e-6
    ET.SubElement(
        root, "option", {"gravity": "0 0 0", "ccd_tolerance": "1e-12", "ccd_iterations": "200"}
    )
    pts = state.frames()[:, :3, 3]
    center = pts.mean(axis=0)
    extent = max(float(np.max(np.linalg.norm(pts - center, axis=1))) * 2.0, 10.0 * vr)
    # the viewer's camera looks at the tendril (not at the middle of a long support)
    ET.SubElement(root, "statistic", {"center": fmt_vec(center), "extent": f"{extent:.6g}"})
    _defaults(root, state.radius, vr)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", {"directional": "true", "pos": "0 0 1", "dir": "0 0 -1"})
    for j, s in enumerate(state.supports):
        _support_geom(root, world, j, s, state)
    base = ET.SubElement(world, "body", {"name": "base"})
    _pose(base, state.base)
    ET.SubElement(base, "site", {"name": "base", "class": "frame"})

    q = state.joint_values()
    limits = state.joint_limits()
    bodies: list[ET.Element] = []  # in chain order: s0_chord, s0, s1_chord, s1, ...
    qpos: list[float] = []
    geom_class = "tendril" if state.radius > 0 else "tendril_visual"
    for i in range(n):
        layout = section_bodies(q[i])
        for name, (X, axes, anchors), joints in zip(
            (f"s{i}_chord", f"s{i}"), layout, ((0, 1), (2, 3, 4)), strict=True
        ):
            body = ET.Element("body", {"name": name})
            _pose(body, X)
            for j, a, p in zip(joints, axes, anchors, strict=True):
                jname = JOINTS[j]
                if jname == "d3" and chord == "fixed":
                    continue
                attrs = {"name": f"s{i}_{jname}", "type": "slide" if jname == "d3" else "hinge"}
                if jname != "d3" and np.any(p != 0.0):
                    attrs["pos"] = fmt_vec(p)
                attrs.update(axis=fmt_vec(a), ref=fmt(q[i, j]))
                lo, hi = limits[i, j]
                if math.isfinite(lo):
                    attrs["range"] = fmt_vec([lo, hi])
                ET.SubElement(body, "joint", attrs)
                qpos.append(float(q[i, j]))
            if name.endswith("_chord"):  # the capsule from the section's start along the chord
                g: dict[str, str] = {"name": name, "class": geom_class}
                if q[i, 2] >= _MIN_CHORD:
                    g["fromto"] = fmt_vec([0.0, 0.0, 0.0, 0.0, 0.0, q[i, 2]])
                else:
                    g["type"] = "sphere"
                ET.SubElement(body, "geom", g)
            else:
                ET.SubElement(body, "site", {"name": name, "class": "frame"})
            bodies.append(body)

    parts: list[tuple[str, ET.Element]] = []
    if bodies:
        base.append(bodies[0])
    for b in range(len(bodies) - 1):
        if (b + 2) % PART_DEPTH == 0:  # the main file holds the base and PART_DEPTH - 1 bodies
            k = (b + 2) // PART_DEPTH
            fname = f"{stem}.part{k}.xml"
            ET.SubElement(bodies[b], "include", {"file": fname})
            part = ET.Element("mujoco")
            part.append(bodies[b + 1])
            parts.append((fname, part))
        else:
            bodies[b].append(bodies[b + 1])

    if coupled and n:
        eq = ET.SubElement(root, "equality")
        for i in range(n):
            for follower, leader, coef in (("theta3", "theta2", 1.0), ("theta4", "theta1", -1.0)):
                ET.SubElement(
                    eq,
                    "joint",
                    {
                        "name": f"s{i}_{follower}_is_{'minus_' if coef < 0 else ''}{leader}",
                        "joint1": f"s{i}_{follower}",
                        "joint2": f"s{i}_{leader}",
                        "polycoef": f"0 {fmt(coef)} 0 0 0",
                    },
                )
    if qpos:
        key = ET.SubElement(root, "keyframe")
        ET.SubElement(key, "key", {"name": state.label, "qpos": fmt_vec(qpos)})
    note = header(state, "MJCF")
    note += (
        "\nSection i is two bodies posed as in this state: s{i}_chord (origin at the section's"
        "\nstart, z along the chord, joints theta1 and theta2, the capsule s{i}_chord) and s{i}"
        "\n(its end frame, joints d3, theta3, theta4, site s{i}). Each joint's ref (qpos0) and"
        f"\nthe keyframe '{state.label}' are this state's joint values."
    )
    out = [("", _text(root, note))]
    for k, (fname, part) in enumerate(parts, start=1):
        note = f"Part {k} of the MJCF of '{state.name}' (included by the previous file)."
        out.append((fname, _text(part, note)))
    return out
