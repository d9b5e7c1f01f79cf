"""A contact found by the search or the coiling (SI, world frame)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Touch", "Touches"]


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


class Touches:
    """Touches kept as arrays (one row each), a sequence of :class:`Touch` on demand.

    A run of n sections records up to n touches: arrays keep that O(n) in memory and time, with
    no Python object per touch (``touches[i]`` builds one).

    Parameters
    ----------
    time, section, shape, arclength, clearance : array-like, shape (m,)
    point, normal : array-like, shape (m, 3)
    """

    def __init__(
        self,
        time: NDArray[np.float64],
        section: NDArray[np.int64],
        shape: NDArray[np.int64],
        point: NDArray[np.float64],
        normal: NDArray[np.float64],
        arclength: NDArray[np.float64],
        clearance: NDArray[np.float64],
    ) -> None:
        self.time, self.section, self.shape = time, section, shape
        self.point, self.normal = point, normal
        self.arclength, self.clearance = arclength, clearance

    @classmethod
    def of(cls, first: Touch, rows: NDArray[np.float64] | None = None) -> Touches:
        """``first`` followed by the rows of a touch table (columns ``time, section, shape,
        point (3), normal (3), arclength``; clearance 0)."""
        rows = np.zeros((0, 10)) if rows is None else rows
        return cls(
            np.concatenate([[first.time], rows[:, 0]]),
            np.concatenate([[first.section], rows[:, 1]]).astype(np.int64),
            np.concatenate([[first.shape], rows[:, 2]]).astype(np.int64),
            np.concatenate([np.asarray(first.point, float)[None], rows[:, 3:6]]),
            np.concatenate([np.asarray(first.normal, float)[None], rows[:, 6:9]]),
            np.concatenate([[first.arclength], rows[:, 9]]),
            np.concatenate([[first.clearance], np.zeros(rows.shape[0])]),
        )

    @classmethod
    def empty(cls) -> Touches:
        """No touch."""
        z, i = np.zeros(0), np.zeros(0, np.int64)
        return cls(z, i, i.copy(), np.zeros((0, 3)), np.zeros((0, 3)), z.copy(), z.copy())

    def __len__(self) -> int:
        return int(self.time.shape[0])

    def __getitem__(self, i: int) -> Touch:
        return Touch(
            float(self.time[i]), int(self.section[i]), int(self.shape[i]), self.point[i],
            self.normal[i], float(self.arclength[i]), float(self.clearance[i]),
        )  # fmt: skip

    def __iter__(self):  # type: ignore[no-untyped-def]
        return (self[i] for i in range(len(self)))

    def on(self, shape: int) -> NDArray[np.int64]:
        """Indices of the touches on ``shape``."""
        return np.nonzero(self.shape == shape)[0]
