"""Frames of a chain of rigid modules with hinges, and its contact queries.

Module ``j`` starts at frame ``F_j``; its basal element runs along ``F_j``'s z axis to the hinge
at ``hinge_j``; the hinge turns the rest of the chain by ``R_j``; the upper element runs
``length_j - hinge_j`` along the turned z axis to ``F_{j+1}``:

.. math::

    H_j = F_j \\, T_z(h_j) \\, R_j, \\qquad F_{j+1} = H_j \\, T_z(\\ell_j - h_j).

A 2D module's hinge bends toward its +x axis by ``theta``: ``R = Ry(theta)``; a 3D module has a
second, orthogonal hinge at the same place bending toward +y: ``R = Ry(theta_a) Rx(-theta_b)``.
Both rotations and the translations ``T_z`` are those of a constant-curvature section
(:func:`tendrilsim.kinematics.section_transforms`): a hinge of angle ``theta`` toward ``phi`` has
the rotation of a section of bending angle ``theta`` in the plane ``phi``; a rigid link is a
straight section.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from tendrilsim.geometry import ClosestPoints, Obstacle
from tendrilsim.kinematics import section_transforms
from tendrilsim.kinematics._kernels import hinge_chain_into

__all__ = ["ModuleChain", "Shape"]

#: anything with the geometry protocol (the shape registry's kinds)
Shape = Obstacle


class ModuleChain:
    """The geometry of a chain of ``n`` modules (lengths in m).

    Parameters
    ----------
    lengths, hinges, radii : sequence of float, length n
        Module lengths, hinge positions from each module's base, and half-widths.
    hinges_per_module : int
        1 (2d modules) or 2 (3d: two orthogonal hinges).
    """

    def __init__(
        self,
        lengths: Sequence[float],
        hinges: Sequence[float],
        radii: Sequence[float],
        hinges_per_module: int,
    ) -> None:
        self.n = len(lengths)
        self.H = int(hinges_per_module)
        self.lengths = np.asarray(lengths, dtype=float)
        self.hinge_pos = np.asarray(hinges, dtype=float)
        self.radii = np.asarray(radii, dtype=float)
        # rigid links as straight sections: basal element (to the hinge), upper element
        self._basal = section_transforms(0.0, self.hinge_pos, 0.0)
        #: radius of each segment: basal j is segment 2 j, upper j is 2 j + 1
        self.segment_radius = np.repeat(self.radii, 2)
        self._upper_len = np.ascontiguousarray(self.lengths - self.hinge_pos)

    @property
    def total_length(self) -> float:
        """Length of the straight chain, m."""
        return float(self.lengths.sum())

    def hinge_rotations(self, angles: NDArray[np.float64]) -> NDArray[np.float64]:
        """Rotation of each module's hinge(s), shape (m, 4, 4), from angles of shape (m, H)."""
        a = np.asarray(angles, dtype=float).reshape(-1, self.H)
        R = section_transforms(a[:, 0], 1.0, 0.0)
        R[:, :3, 3] = 0.0
        if self.H == 2:
            Rb = section_transforms(a[:, 1], 1.0, 0.5 * np.pi)
            Rb[:, :3, 3] = 0.0
            R = R @ Rb
        return R

    def frames(self, base: NDArray[np.float64], angles: NDArray[np.float64]) -> NDArray[np.float64]:
        """Frames ``[F_0, H_0, F_1, H_1, ..., F_n]``, shape (2 n + 1, 4, 4).

        ``H_j`` sits at module ``j``'s hinge, after its rotation.
        """
        out = np.empty((2 * self.n + 1, 4, 4))
        out[0] = np.asarray(base, dtype=float)
        return self.frames_from(out, 0, angles)

    def frames_from(
        self, frames: NDArray[np.float64], j: int, angles: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Recompute ``frames`` (in place) from module ``j``'s hinge on; frames up to ``F_j`` stay.

        The same as :meth:`frames` when only the angles of modules ``j`` and later changed.
        """
        a = np.ascontiguousarray(angles, dtype=np.float64).reshape(self.n, self.H)
        hinge_chain_into(frames, int(j), a, self.hinge_pos, self._upper_len)
        return frames

    @staticmethod
    def segments(frames: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Start and end points of the 2 n segments (basal j = 2 j, upper j = 2 j + 1), (2n, 3)."""
        pts = frames[:, :3, 3]
        return pts[:-1], pts[1:]

    def clearance(
        self,
        frames: NDArray[np.float64],
        shapes: Sequence[Shape],
        first_segment: int = 0,
    ) -> float:
        """Smallest ``clearance - radius`` of the segments from ``first_segment`` on (inf if none).

        Negative: the body passes into a shape.
        """
        p0, p1 = self.segments(frames)
        p0, p1 = p0[first_segment:], p1[first_segment:]
        if p0.shape[0] == 0 or not shapes:
            return float("inf")
        r = self.segment_radius[first_segment:]
        return float(min(np.min(s.clearance(p0, p1) - r) for s in shapes))

    def closest(
        self, frames: NDArray[np.float64], shapes: Sequence[Shape], segments: NDArray[np.int64]
    ) -> list[ClosestPoints]:
        """Closest points of the chosen segments to every shape (one entry per shape)."""
        p0, p1 = self.segments(frames)
        return [s.closest_points(p0[segments], p1[segments]) for s in shapes]
