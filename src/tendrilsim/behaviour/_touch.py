"""A contact found by the search or the coiling (SI, world frame)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Touch"]


@dataclass
class Touch:
    """A contact found by the search or the coiling.

    Attributes
    ----------
    time : float
        s.
    section : int
        The touching section.
    shape : int
        Index of the shape touched (the scenario's ``[[support]]`` list).
    point : ndarray, shape (3,)
        The contact point on the tendril, m.
    normal : ndarray, shape (3,)
        Outward normal of the surface there.
    arclength : float
        Arc length of the contact point from the stem, m.
    clearance : float
        Clearance at the touch, m (negative: the shape started inside the tendril).
    """

    time: float
    section: int
    shape: int
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    arclength: float
    clearance: float = 0.0
