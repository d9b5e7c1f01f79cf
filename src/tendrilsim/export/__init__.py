"""Export a tendril state to URDF and MJCF: the paper's rigid-chain equivalent (Table 1).

Each constant-curvature section becomes the chain universal joint - prismatic joint - universal
joint: revolute ``theta1``, ``theta2`` at its start, prismatic ``d3`` along the chord, revolute
``theta3``, ``theta4`` at its end (DH variant ``"wj"``: the product equals
:func:`tendrilsim.kinematics.section_transform`). The frame named ``s{i}`` (an MJCF site and body, a
URDF link) is the end of section ``i``: its pose equals ``chain_frames(...)[i + 1]``. The tendril's
thickness becomes capsules along the chords; supports and obstacles static geometry. SI units.

Only the standard library's :mod:`xml.etree` and NumPy are used; MuJoCo and a URDF parser are needed
only to load the files (see ``docs/export.md``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim.export._climber_mjcf import ClimberMJCF, climber_mjcf
from tendrilsim.export._io import json_text, write_atomic
from tendrilsim.export._mjcf import MAX_SECTIONS, mjcf_documents
from tendrilsim.export._robot_mjcf import RobotMJCF, robot_mjcf
from tendrilsim.export._robot_urdf import RobotURDF, robot_urdf
from tendrilsim.export._state import (
    JOINTS,
    At,
    Chord,
    ExportState,
    Source,
    export_state,
    joint_names,
    joint_values,
)
from tendrilsim.export._urdf import urdf_text

__all__ = [
    "JOINTS",
    "MAX_SECTIONS",
    "ClimberMJCF",
    "ExportState",
    "RobotMJCF",
    "RobotURDF",
    "climber_mjcf",
    "export_state",
    "joint_names",
    "joint_values",
    "joints_path",
    "robot_mjcf",
    "robot_urdf",
    "to_mjcf",
    "to_urdf",
    "write_climber_mjcf",
    "write_robot_mjcf",
    "write_robot_urdf",
]


def _check_chord(chord: str) -> None:
    if chord not in ("prismatic", "fixed"):
        raise ValueError(f"chord must be 'prismatic' or 'fixed', got {chord!r}")


def joints_path(path: str | os.PathLike[str], suffix: str = ".json") -> Path:
    """The joint-values file written next to a URDF: ``tendril.urdf`` -> ``tendril.joints.json``.

    ``suffix=".yaml"`` gives the ROS 2 ``joint_state_publisher`` parameter file.
    """
    p = Path(path)
    return p.with_name(f"{p.stem}.joints{suffix}")


def _joints_json(state: ExportState, model: str, chord: Chord, coupled: bool) -> str:
    from tendrilsim._version import __version__

    positions = state.joint_positions(chord)
    mimic = {n for n in positions if coupled and n.endswith(("_theta3", "_theta4"))}
    data = {
        "generator": f"tendrilsim {__version__}",
        "model": model,
        "name": state.name,
        "state": state.label,
        "time": state.time,
        "sections": state.n,
        "units": {"revolute": "rad", "prismatic": "m", "time": "s", "base_transform": "m"},
        "joints": positions,
        "independent_joints": [n for n in positions if n not in mimic],
        "base_transform": state.base.tolist(),
    }
    return json_text(data)


def _joints_yaml(state: ExportState, model: str, chord: Chord) -> str:
    lines = [
        f"# Joint values of the tendrilsim state {state.label} of {model}, in rad and m:",
        "# parameters for ROS 2's joint_state_publisher (its start positions), e.g.",
        "#   ros2 run joint_state_publisher joint_state_publisher --ros-args --params-file "
        f"{Path(model).stem}.joints.yaml",
        "joint_state_publisher:",
        "  ros__parameters:",
        "    zeros:",
    ]
    lines += [f"      {n}: {v:.17e}" for n, v in state.joint_positions(chord).items()]
    return "\n".join(lines) + "\n"


def to_urdf(
    source: Source,
    path: str | os.PathLike[str] | None = None,
    *,
    at: At = "final",
    radius: float | None = None,
    visual_radius: float | None = None,
    coupled: bool = True,
    chord: Chord = "prismatic",
) -> str:
    """Write the tendril in a state as URDF; return the URDF text.

    The tree is ``world`` -> (fixed, the base pose) ``base`` -> per section ``s{i}_l1 .. s{i}_l5``
    (after joints ``s{i}_theta1``, ``s{i}_theta2``, ``s{i}_d3``, ``s{i}_theta3``,
    ``s{i}_theta4``, each about or along its local z axis, the fixed rotations of Table 1 in the
    joints' ``<origin>``) -> (fixed) ``s{i}``, the section's end frame. Supports hang from
    ``world`` as fixed links ``support{j}`` / ``obstacle{j}`` (``j``: index in the scenario's
    ``support`` list). URDF has no initial joint positions: with ``path``, the state's joint
    values are written next to it as ``<stem>.joints.json`` (all joints) and
    ``<stem>.joints.yaml`` (ROS 2 ``joint_state_publisher`` parameters, ``zeros``).

    Parameters
    ----------
    source : Scenario, Result, ExportState, str or path
        What to export; see :func:`export_state`.
    path : str or path, optional
        File to write (atomically, with the two joint files); nothing is written if omitted.
    at : {"initial", "final"} or float or str
        The state: see :func:`export_state`.
    radius : float, optional
        Tendril radius for the collision capsules, m (default: the scenario's; 0 for a result).
        A capsule is a cylinder and two spheres (URDF has no capsule). 0: no collision geometry.
    visual_radius : float, optional
        Radius of the drawn tendril, m (default: ``radius``, or ``L / 500`` if that is 0).
    coupled : bool
        Write ``theta3`` as a ``<mimic>`` of ``theta2`` and ``theta4`` of ``-theta1``, as in a
        constant-curvature section (the chord ``d3`` stays a free joint).
    chord : {"prismatic", "fixed"}
        ``"fixed"``: the chords are fixed joints at the state's length.

    Returns
    -------
    str
        The URDF document.
    """
    _check_chord(chord)
    state = export_state(source, at, radius=radius)
    target = None if path is None else Path(path)
    joints_file = None if target is None else joints_path(target).name
    text = urdf_text(
        state, coupled=coupled, chord=chord, visual_radius=visual_radius, joints_file=joints_file
    )
    if target is not None:
        write_atomic(joints_path(target), _joints_json(state, target.name, chord, coupled))
        write_atomic(joints_path(target, ".yaml"), _joints_yaml(state, target.name, chord))
        write_atomic(target, text)
    return text


def to_mjcf(
    source: Source,
    path: str | os.PathLike[str] | None = None,
    *,
    at: At = "final",
    radius: float | None = None,
    visual_radius: float | None = None,
    coupled: bool = True,
    chord: Chord = "prismatic",
) -> str:
    """Write the tendril in a state as MJCF (MuJoCo); return the main file's text.

    ``worldbody`` holds the supports and obstacles as static geoms (``support{j}``,
    ``obstacle{j}``; an infinite cylinder becomes a finite one that reaches past the tendril in
    any pose about its base: half-length ``|axial offset of the base| + 2 L``), and the body
    ``base`` (site ``base``, the stem frame). Section ``i`` is two nested bodies, posed as in the
    exported state: ``s{i}_chord`` (origin at the section's start, z along the chord; hinges
    ``s{i}_theta1``, ``s{i}_theta2``; the capsule ``s{i}_chord`` from the start along the chord,
    of the state's chord length) and ``s{i}`` (the section's end frame, site ``s{i}``; slide
    ``s{i}_d3`` along the chord, hinges ``s{i}_theta3``, ``s{i}_theta4``), joint axes in the
    body frames. Each joint's ``ref`` is its value in the state, so ``qpos0`` (and the keyframe
    named after the state) is the state; ``mj_kinematics`` at other joint values gives the
    frames of that state. The capsules (radius: the tendril's) collide with the supports
    (margin 0) and not with the tendril; with radius 0 they are drawn only
    (``contype = conaffinity = 0``, group 1). ``compiler angle="radian"``; gravity off (the
    joints have no stiffness); body masses and inertias bounded below (1e-6 kg, 1e-12 kg m^2) and
    joint armature 1e-12 so that MuJoCo's mass matrix of a millimetre-scale chain is regular.

    MuJoCo's XML reader takes 500 nested elements per file: a tendril of more than 199 sections
    is written as the main file and parts ``<stem>.part{k}.xml`` (400 bodies each) that it
    includes, so ``path`` is needed. At most :data:`MAX_SECTIONS` (511) sections: MuJoCo's tree
    is at most 1023 bodies deep.

    Parameters
    ----------
    source, path, at, radius, visual_radius, chord
        As for :func:`to_urdf`.
    coupled : bool
        Add joint equality constraints ``theta3 = theta2`` and ``theta4 = -theta1`` (they do not
        change :func:`mujoco.mj_kinematics`, only a simulation).

    Returns
    -------
    str
        The main MJCF document.
    """
    _check_chord(chord)
    state = export_state(source, at, radius=radius)
    target = None if path is None else Path(path)
    docs = mjcf_documents(
        state,
        coupled=coupled,
        chord=chord,
        visual_radius=visual_radius,
        stem=target.stem if target is not None else "model",
    )
    if target is None:
        if len(docs) > 1:
            raise ValueError(
                f"{state.n} sections need {len(docs)} MJCF files (the main one includes the "
                "others): pass path"
            )
        return docs[0][1]
    for fname, text in docs[1:]:
        write_atomic(target.with_name(fname), text)
    write_atomic(target, docs[0][1])
    return docs[0][1]


def write_robot_mjcf(
    scenario: Any,
    path: str | os.PathLike[str],
    base: Any = None,
    theta: Any = None,
    *,
    label: str = "initial",
) -> RobotMJCF:
    """Write the MJCF of a robot scenario (:func:`robot_mjcf`) to ``path``, atomically.

    The chain's base is at ``base`` (4, 4; default the identity) and its hinges at ``theta``
    (n, H; the keyframe ``start``). The header says what the file holds and how to drive its
    springs (``docs/export.md``). Returns the model's names (joints, tendons, touch sensors).
    """
    from tendrilsim._version import __version__

    note = (
        f"tendrilsim {__version__}: MJCF of the robot '{scenario.name}', state {label}. SI units.\n"
        "Module j: bodies m{j}_basal, m{j}_upper; hinge joints m{j}_h0 (and m{j}_h1 for 3d);\n"
        "spring tendons m{j}_h{h}_s0 (pulls toward +) and _s1 (toward -), each with a motor of\n"
        "the same name (ctrl = -tension, N) and a tendon spring set to the cold spring;\n"
        "touch sensors m{j}_basal_px_touch, _nx_touch (and _py, _ny for 3d) on the switches.\n"
        "Contact: elliptic cone, impratio 10 (see docs/robot.md, The MuJoCo engine)."
    )
    spec = robot_mjcf(scenario, base, theta, comment=note)
    write_atomic(Path(path), spec.xml)
    return spec


def write_robot_urdf(
    scenario: Any,
    path: str | os.PathLike[str],
    base: Any = None,
    theta: Any = None,
    *,
    label: str = "initial",
) -> RobotURDF:
    """Write the URDF of a robot scenario (:func:`robot_urdf`) and its state's hinge angles.

    URDF holds no state: the hinge angles ``theta`` (n, H; rad) go beside the file as
    ``<stem>.joints.json`` (:func:`joints_path`), with the base pose. The links, hinges and frames
    are the MJCF's (:func:`write_robot_mjcf`); the springs, switches and contact settings are
    only there (``docs/export.md``). Returns the text and the names.
    """
    from tendrilsim._version import __version__

    note = (
        f"tendrilsim {__version__}: URDF of the robot '{scenario.name}', state {label}. SI units.\n"
        "Module j: links m{j}_basal, m{j}_upper (and m{j}_hinge between the two hinges of a 3d\n"
        "module); revolute joints m{j}_h0 about y (and m{j}_h1 about -x), limits = the stop;\n"
        "fixed joints base_fixed (the base pose), m{j}_weld, tip_fixed. The frames are those of\n"
        "the MJCF export's bodies of the same names. The springs, switches and contact settings\n"
        "have no URDF form (export MJCF for them); the state's hinge angles are in the\n"
        f"{joints_path(Path(path)).name} beside this file. See docs/export.md."
    )
    spec = robot_urdf(scenario, base, theta, comment=note)
    target = Path(path)
    data = {
        "generator": f"tendrilsim {__version__}",
        "model": target.name,
        "name": str(scenario.name),
        "state": label,
        "units": {"revolute": "rad", "base_transform": "m"},
        "joints": spec.positions,
        "base_transform": (np.eye(4) if base is None else np.asarray(base, float)).tolist(),
    }
    write_atomic(joints_path(target), json_text(data))
    write_atomic(target, spec.xml)
    return spec


def write_climber_mjcf(
    result: Any, path: str | os.PathLike[str], at: str | float = "final"
) -> ClimberMJCF:
    """Write the MJCF of a climb at one sample (:func:`climber_mjcf`): the stem, the tendrils
    born by then and the supports, a static scene MuJoCo loads. Returns the text and the names."""
    from tendrilsim._version import __version__
    from tendrilsim.export._climber_mjcf import climber_sample

    k = climber_sample(result, at)
    note = (
        f"tendrilsim {__version__}: MJCF of the climb '{result.summary.get('scenario', '')}' at "
        f"t = {float(result.time[k]):.6g} s (sample {k}). SI units.\n"
        "Static geoms: the stem's capsules stem{i} (base to top), sites node{k} and top;\n"
        "tendril c (cycle c of the result) as capsules t{c}_{i} along its centre line, site\n"
        "t{c}_tip; the supports support{j} / obstacle{j}. See docs/export.md."
    )
    spec = climber_mjcf(result, at, comment=note)
    write_atomic(Path(path), spec.xml)
    return spec
