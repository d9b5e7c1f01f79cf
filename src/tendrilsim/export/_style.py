"""What the URDF and MJCF writers share: colours, sizes of drawn geometry, the file header."""

from __future__ import annotations

import math

from tendrilsim.export._state import ExportState

#: RGBA of the tendril, the supports and the obstacles
COLORS: dict[str, tuple[float, float, float, float]] = {
    "tendril": (0.25, 0.6, 0.2, 1.0),
    "support": (0.55, 0.4, 0.25, 1.0),
    "obstacle": (0.5, 0.5, 0.55, 1.0),
}


def reach(state: ExportState) -> float:
    """Length of the tendril in the state, m: no point of it is farther than this from the base."""
    return float(state.length.sum())


def display_radius(state: ExportState, visual_radius: float | None) -> float:
    """Radius of the drawn tendril, m: ``visual_radius``, else the tendril's radius, else
    ``L / 500`` for a tendril of zero thickness (``L``: its length, at least 1e-6 m)."""
    if visual_radius is not None:
        if not (math.isfinite(visual_radius) and visual_radius > 0.0):
            raise ValueError(f"visual_radius must be > 0, got {visual_radius!r}")
        return float(visual_radius)
    if state.radius > 0.0:
        return state.radius
    return float(f"{max(float(state.rest.sum()), 1e-6) / 500.0:.3g}")


def header(state: ExportState, fmt_name: str) -> str:
    """The comment at the top of an exported file."""
    from tendrilsim._version import __version__

    when = ""
    if state.time is not None and state.label in ("initial", "final"):
        when = f" (t = {state.time:.9g} s)"
    return (
        f"{fmt_name} of the tendril '{state.name}', state {state.label}{when}, written by "
        f"tendrilsim {__version__}.\n"
        f"{state.n} constant-curvature sections, each the rigid chain of the paper's Table 1\n"
        "(Vidoni et al. 2015; DH variant 'wj', docs/conventions.md): revolute theta1, theta2\n"
        "(universal joint at the section's start), prismatic d3 (the chord), revolute theta3,\n"
        "theta4 (universal joint at its end). Joints are named s{i}_theta1 ... s{i}_theta4,\n"
        "s{i}_d3; the frame s{i} is the end of section i, equal to\n"
        "tendrilsim.kinematics.chain_frames(...)[i + 1]; 'base' is the stem frame (z along the\n"
        "unbent tendril). SI units: metres, radians. See docs/export.md."
    )
