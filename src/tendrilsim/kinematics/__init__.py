"""Kinematics of a tendril: constant-curvature sections, their DH equivalent, chains, Jacobians.

All lengths in metres, angles in radians, curvature in 1/m; transforms are (4, 4) float64 arrays
and batches put the section index first. See ``docs/conventions.md``.
"""

from tendrilsim.kinematics._chain import chain_frames
from tendrilsim.kinematics._constant_curvature import (
    arc_from_transform,
    paper_section_transform,
    section_transform,
    section_transforms,
)
from tendrilsim.kinematics._dh import (
    DH_VARIANTS,
    dh_from_arc,
    dh_from_arcs,
    dh_rows_from_joints,
    dh_table,
    dh_transform,
)
from tendrilsim.kinematics._helix import HelixChain, helix_chain
from tendrilsim.kinematics._jacobian import tip_jacobian
from tendrilsim.kinematics._planar import planar_chain

__all__ = [
    "DH_VARIANTS",
    "HelixChain",
    "arc_from_transform",
    "chain_frames",
    "dh_from_arc",
    "dh_from_arcs",
    "dh_rows_from_joints",
    "dh_table",
    "dh_transform",
    "helix_chain",
    "paper_section_transform",
    "planar_chain",
    "section_transform",
    "section_transforms",
    "tip_jacobian",
]
