"""Colours and sizes shared by the figures, the animation and the viewer."""

from __future__ import annotations

__all__ = [
    "CONE",
    "CONTACT",
    "FIRST_TOUCH",
    "FORCE",
    "HEAT",
    "MM",
    "OBSTACLE",
    "PHASE_COLORS",
    "SPRING",
    "SPRING_2",
    "STEM",
    "SUPPORT",
    "TENDRIL",
    "TENDRIL_LIGHT",
    "TIP",
]

#: metres -> millimetres, for every axis and label
MM = 1e3

TENDRIL = "#1a7f37"  # the tendril (green)
TENDRIL_LIGHT = "#8fc79a"  # earlier poses, the GC part before contact
SPRING = "#2f6b3a"  # the free-coiled FC part (shaded tube): first helix
SPRING_2 = "#7fb069"  # its second, opposite-handed helix
CONTACT = "#e66100"  # contact sections
FIRST_TOUCH = "#c0143c"  # the first touch
SUPPORT = "#a07850"  # supports: wood
OBSTACLE = "#8a8a8a"  # obstacles: grey
CONE = "#4a90d9"  # circumnutation cone
STEM = "#5e3c99"  # stem and its path
TIP = "#2b83ba"  # tip trajectory
#: one colour per phase: search, coiling, free coiling, stopped
PHASE_COLORS = ("#2b83ba", "#1a9641", "#d98c1f", "#7f7f7f")
FORCE = "#009e73"  # contact force arrows (bluish green)
#: a spring's temperature, cold to hot: blue, violet, crimson (plotly colour-scale stops). Far
#: from the supports' wood, the obstacles' grey and the contacts' orange (CIE76 colour difference
#: above 40 along the whole scale; tests/test_viewer_core.py checks it).
HEAT: list[tuple[float, str]] = [(0.0, "#3f7fcf"), (0.5, "#9a4fc0"), (1.0, "#e0105a")]
