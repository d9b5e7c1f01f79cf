"""A chain of sections coiled into a helix (constant curvature and torsion)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["HelixChain", "helix_chain"]


class HelixChain(NamedTuple):
    """The sections of a helical chain and the helix they follow (SI).

    ``curvature``, ``length``, ``phi`` (each shape (n,)) feed
    :func:`tendrilsim.kinematics.chain_frames`; ``kappa`` (1/m) and ``tau`` (1/m) are the
    helix's curvature and torsion, ``pitch_angle`` (rad) the angle of its tangent with the plane
    normal to its axis.
    """

    curvature: NDArray[np.float64]
    length: NDArray[np.float64]
    phi: NDArray[np.float64]
    kappa: float
    tau: float
    pitch_angle: float


def helix_chain(length: float, sections: int, radius: float, turns: float) -> HelixChain:
    """A tendril of ``length`` (m) in ``sections`` sections wound ``turns`` times on a helix of
    ``radius`` (m).

    The pitch angle ``alpha`` makes the length wrap ``turns`` times:
    ``cos alpha = 2 pi radius turns / length``; then ``kappa = cos^2(alpha) / radius`` and
    ``tau = sin(alpha) cos(alpha) / radius``. Each section is an arc of curvature ``kappa``; with
    the chain's no-twist section frames the torsion is a bending plane ``phi`` that advances by
    ``tau ds`` per section (exact as ``ds -> 0``). The helix axis is tilted by the pitch angle,
    since the tendril starts along z.

    Raises
    ------
    ValueError
        If the length is too short for that many turns (``2 pi radius turns > length``).

    Examples
    --------
    >>> h = helix_chain(0.05, 100, 1e-3, 4.0)
    >>> round(h.kappa, 1), round(h.tau, 1)   # the `tendrilsim demo` helix
    (252.7, 434.5)
    """
    if not (length > 0 and radius > 0 and turns > 0 and sections >= 1):
        raise ValueError(
            f"length, radius and turns must be > 0 and sections >= 1, got {length!r}, "
            f"{radius!r}, {turns!r}, {sections!r}"
        )
    cos_alpha = turns * 2 * math.pi * radius / length
    if cos_alpha > 1.0:
        raise ValueError(
            f"a {length:g} m tendril cannot wind {turns:g} times on a {radius:g} m helix "
            f"(it needs {2 * math.pi * radius * turns:g} m)"
        )
    alpha = math.acos(cos_alpha)
    kappa = cos_alpha**2 / radius
    tau = math.sin(alpha) * cos_alpha / radius
    ds = length / sections
    phi = np.arange(sections, dtype=np.float64) * (tau * ds)
    return HelixChain(np.full(sections, kappa), np.full(sections, ds), phi, kappa, tau, alpha)
