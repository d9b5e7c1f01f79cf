"""A chain's state: the value type results, views and exports pass between floors."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tendrilsim.kinematics import chain_frames

__all__ = ["ChainState"]

F64 = NDArray[np.float64]


class ChainState(NamedTuple):
    """The chain at one moment (SI): what :meth:`tendrilsim.result.Result.state_at` returns.

    A named tuple, so ``base, k, phi, length = state`` still works.

    Attributes
    ----------
    base : ndarray, shape (4, 4)
        Stem pose in the world (m for the translation).
    curvature : ndarray, shape (n,)
        1/m.
    phi : ndarray, shape (n,)
        Bending-plane angle of each section, rad.
    length : ndarray, shape (n,)
        Arc length of each section, m.

    Examples
    --------
    >>> s = ChainState(np.eye(4), np.zeros(2), np.zeros(2), np.full(2, 0.01))
    >>> s.tip.tolist(), s.n
    ([0.0, 0.0, 0.02], 2)
    """

    base: F64
    curvature: F64
    phi: F64
    length: F64

    @property
    def n(self) -> int:
        """Number of sections."""
        return int(self.curvature.shape[0])

    def frames(self) -> F64:
        """World frames ``(n + 1, 4, 4)`` of every section end (``chain_frames``)."""
        return chain_frames(self.curvature, self.length, self.phi, self.base)

    @property
    def tip(self) -> F64:
        """Tip position, shape (3,), m."""
        return self.frames()[-1, :3, 3].copy()

    @property
    def bending_angle(self) -> F64:
        """Bending angle ``k l`` of each section, rad."""
        return self.curvature * self.length
