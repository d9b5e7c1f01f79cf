"""Free coiling (paper 3.3, Eq. 10; Fig. 7's last state): the FC part becomes a spring and pulls.

Once the tendril has grasped, the part from the stem to the first contact (length ``l0``) coils
into a perverted helical spring of mean diameter ``D``: ``n_c = l0 / (pi D)`` coils, closed length
``l1 = c1 n_c d_t`` (Eq. 10), so the stem is pulled toward the (fixed) grasp point by
``l0 - l1``. This module holds the numbers (:func:`free_coiling_numbers`), the pull the simulator
records (:func:`plan_pull`), and the spring's shape at any moment of the pull
(:func:`spring_centreline`, which the views draw).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from tendrilsim import mechanics as mech

__all__ = [
    "Pull",
    "away_from_supports",
    "free_coiling_numbers",
    "plan_pull",
    "pull_force",
    "spring_centreline",
]

F64 = NDArray[np.float64]


def free_coiling_numbers(l0: float, fc: Any) -> dict[str, Any]:
    """Eq. (10) and (2) for an FC part of length ``l0`` (m) and the scenario's ``[free_coiling]``.

    Returns the summary's ``free_coiling`` entry: ``l0``, ``n_c``, ``l1``, ``pull_distance``,
    the spring's ``coil_diameter``, ``wire_diameter``, ``packing``, ``done`` (False until the
    pull is carried out) and, with ``shear_modulus``, its ``stiffness`` (N/m, Eq. 2) and the
    ``pull_force`` (N) when the pull starts. A contact at the stem (``l0 = 0``) leaves no FC part.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> fc = SimpleNamespace(coil_diameter=5e-3, wire_diameter=1.5e-3, packing=1.0,
    ...                      shear_modulus=None)
    >>> d = free_coiling_numbers(24.594e-3, fc)
    >>> round(d["n_c"], 3), round(d["l1"] * 1e3, 3)   # README: n_c = 1.566, l1 = 2.349 mm
    (1.566, 2.349)
    """
    n_c = l1 = 0.0
    if l0 > 0:
        n_c = float(mech.coils_from_length(l0, fc.coil_diameter))
        l1 = float(mech.coiled_length(n_c, fc.wire_diameter, fc.packing))  # Eq. (10)
    info: dict[str, Any] = {
        "l0": l0,
        "n_c": n_c,
        "l1": l1,
        "pull_distance": max(l0 - l1, 0.0),
        "coil_diameter": fc.coil_diameter,
        "wire_diameter": fc.wire_diameter,
        "packing": fc.packing,
        "done": False,
    }
    if fc.shear_modulus is not None and l0 > 0:
        stiffness = float(
            mech.spring_stiffness_from_length(
                fc.shear_modulus, fc.wire_diameter, fc.coil_diameter, l0
            )
        )  # Eq. (2)
        info["stiffness"] = stiffness
        info.update(pull_force(stiffness, l0, l1, fc))
    return info


def pull_force(stiffness: float, l0: float, l1: float, fc: Any) -> dict[str, Any]:
    """The FC spring's pull: linear ``K (L - l1)`` up to the wire's force limit.

    The spring, closed at ``l1``, is stretched to ``l0`` when the pull starts; its force is
    bounded by the allowed shear stress of the wire (Wahl-corrected) and by the SMA's recovery
    stress (as a shear stress, ``sigma / sqrt(3)``), whichever is lower (``docs/scenario.md``,
    "The pull force"). ``fc`` is the scenario's ``[free_coiling]``; stresses it leaves out come
    from the NiTi material (:func:`tendrilsim.mechanics.materials.nitinol_table3`).

    Returns the summary's pull-force entries: ``pull_force`` (N, at the start of the pull),
    ``pull_force_linear``, ``pull_force_limit``, ``pull_force_limited_by``,
    ``pull_force_elastic_below`` (m, the FC length below which the spring is linear),
    ``pull_work`` (J), ``allowed_shear_stress`` and ``recovery_stress`` (Pa).
    """
    mat = mech.materials.nitinol_table3()
    tau_allowed = getattr(fc, "allowed_shear_stress", None) or mat.allowed_shear_stress
    sigma_rec = getattr(fc, "recovery_stress", None) or mat.recovery_stress
    assert tau_allowed is not None and sigma_rec is not None
    tau_rec = sigma_rec / math.sqrt(3.0)
    tau = min(tau_allowed, tau_rec)
    limit = float(mech.spring_force_limit(fc.coil_diameter, fc.wire_diameter, tau))
    linear = float(mech.spring_force(stiffness, l0, l1))
    by = "linear"
    if linear > limit:
        by = "allowed_shear_stress" if tau_allowed <= tau_rec else "recovery_stress"
    x = max(l0 - l1, 0.0)  # stretch at the start
    xe = min(x, limit / stiffness) if stiffness > 0 else x  # stretch below which it is linear
    return {
        "pull_force": min(linear, limit),
        "pull_force_linear": linear,
        "pull_force_limit": limit,
        "pull_force_limited_by": by,
        "pull_force_elastic_below": min(l1 + xe, l0),
        "pull_work": float(limit * (x - xe) + 0.5 * stiffness * xe * xe),
        "allowed_shear_stress": tau_allowed,
        "recovery_stress": sigma_rec,
    }


@dataclass(frozen=True)
class Pull:
    """The free-coiling pull of a run: sections ``0 .. sections - 1`` shorten together by
    ``distance`` (m) between ``start`` and ``end`` (s) while the stem moves along ``direction``."""

    sections: int = 0
    start: float = math.nan
    end: float = math.nan
    distance: float = 0.0
    direction: F64 = field(default_factory=lambda: np.zeros(3))


def plan_pull(
    first_section: int, l0: float, l1: float, t_grasp: float, duration: float, stem_axis: F64
) -> Pull:
    """The pull after a grasp at ``t_grasp``: the FC sections (up to the first contact's) shorten
    by ``l0 - l1`` over ``duration``, the stem moving along its axis ``stem_axis`` (unit)."""
    return Pull(first_section + 1, t_grasp, t_grasp + duration, l0 - l1, stem_axis.copy())


# -------------------------------------------------------------------------------------------------
# the spring's shape


class _Solid(Protocol):
    """What :func:`away_from_supports` reads of a shape (SI; ``axis``: unit axis or normal)."""

    @property
    def kind(self) -> str: ...
    @property
    def center(self) -> F64: ...
    @property
    def axis(self) -> F64: ...
    @property
    def radius(self) -> float: ...


def away_from_supports(p: F64, u: F64, supports: Sequence[_Solid]) -> F64:
    """A unit vector normal to ``u`` pointing away from the support nearest to ``p``."""
    best, direction = math.inf, None
    for s in supports:
        if s.kind == "cylinder":
            w = p - s.center
            radial = w - (w @ s.axis) * s.axis
            dist = float(np.linalg.norm(radial)) - s.radius
        elif s.kind == "sphere":
            radial = p - s.center
            dist = float(np.linalg.norm(radial)) - s.radius
        else:
            radial = s.axis.copy()
            dist = abs(float((p - s.center) @ s.axis))
        if dist < best and np.linalg.norm(radial) > 0:
            best, direction = dist, radial
    ref = direction if direction is not None else np.array([0.0, 0.0, 1.0])
    v = ref - (ref @ u) * u
    if np.linalg.norm(v) < 1e-9:
        v = np.cross(u, [1.0, 0.0, 0.0])
        if np.linalg.norm(v) < 1e-9:
            v = np.cross(u, [0.0, 1.0, 0.0])
    out: F64 = v / np.linalg.norm(v)
    return out


def spring_centreline(
    p0: F64,
    p1: F64,
    wire: float,
    coil_diameter: float,
    wire_diameter: float | None,
    supports: Sequence[_Solid] = (),
    n_points: int = 301,
) -> F64 | None:
    """Centreline (n_points, 3) of the FC part as a perverted spring from ``p0`` to ``p1``.

    The wire keeps its length ``wire`` (m); two helices of opposite handedness joined by a
    perversion, zero net twist (:func:`tendrilsim.mechanics.perversion_centreline`), mean coil
    diameter ``coil_diameter``. The perversion's length is one coil (capped at ``wire / 4``);
    near the end of the pull the closed spring is too short for it, so it is shortened (by
    factors of 0.6, up to 12 times) until the ends fit, and if even that fails the coils are
    allowed to overlap (``wire_diameter`` ignored: the closed spring at the end of the pull).
    The helix axis is offset by ``D / 2`` from the ``p0``-``p1`` line, away from the nearest
    support.

    Returns None if the ends are as far apart as the wire is long (a straight wire), or if no
    spring fits at all (with a :class:`UserWarning`).
    """
    chord = p1 - p0
    e = float(np.linalg.norm(chord))
    if e >= wire * (1.0 - 1e-4) or e <= 0.0:
        return None
    D = float(coil_diameter)
    lt0 = min(math.pi * D, 0.25 * wire)
    choice: tuple[float | None, float] | None = None
    for wd in (wire_diameter, None):
        for j in range(12):
            lt = lt0 * 0.6**j
            if e > mech.perversion_min_end_to_end(wire, D, wire_diameter=wd, transition_length=lt):
                choice = (wd, lt)
                break
        if choice is not None:
            break
    if choice is None:
        warnings.warn(
            f"the free-coiling spring (wire {wire:g} m, D = {D:g} m) cannot span {e:g} m; "
            "it is drawn straight",
            UserWarning,
            stacklevel=2,
        )
        return None
    pv = mech.perversion_centreline(
        wire, D, e, wire_diameter=choice[0], transition_length=choice[1], n_points=n_points
    )
    local = pv.points - np.array([0.5 * D, 0.0, 0.0])  # ends at 0 and (0, 0, e)
    u = chord / e
    away = away_from_supports(p1, u, supports)
    x = -away  # the helix axis is at local (-D / 2, 0): offset along `away`
    y = np.cross(u, x)
    R = np.column_stack((x, y, u))
    pts: F64 = p0 + local @ R.T
    return pts
