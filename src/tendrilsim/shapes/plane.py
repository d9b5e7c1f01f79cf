"""The plane: the boundary of a solid half space (the side opposite to its normal), an obstacle.

Table columns (after ``kind``, ``obstacle``): a point (3), the unit outward normal (3). Compiled
kernels: :func:`row_min`, :func:`row_contact`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._jit import njit
from tendrilsim._validation import check_finite
from tendrilsim.geometry import Plane
from tendrilsim.geometry._kernels import segment_plane_contact, segment_plane_min
from tendrilsim.shapes._kind import ShapeKind, ShapeView, register_shape
from tendrilsim.shapes.cylinder import perpendicular_basis

__all__ = ["PlaneKind", "row_contact", "row_min"]

F64 = NDArray[np.float64]


@njit(cache=True, error_model="numpy")
def row_min(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) and parameter of segment ``a -> b`` to the half space of table row ``s``."""
    return segment_plane_min(ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5], s[6], s[7])


@njit(cache=True, error_model="numpy")
def row_contact(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter and outward normal of segment ``a -> b`` to row ``s``'s plane."""
    c, t, _, _, _, nx, ny, nz = segment_plane_contact(
        ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5], s[6], s[7]
    )
    return c, t, nx, ny, nz


class PlaneKind(ShapeKind):
    """Solid half space (:class:`tendrilsim.geometry.Plane`)."""

    name = "plane"
    code = 2
    geometry = Plane
    columns = ("px", "py", "pz", "nx", "ny", "nz")
    bounded = False

    def from_spec(self, spec: Any) -> Plane:
        return Plane(spec.point, spec.normal)

    def pack(self, shape: Any, row: F64) -> None:
        row[2:5], row[5:8] = shape.point, shape.normal

    def to_dict(self, spec: Any) -> dict[str, Any]:
        normal = np.asarray(spec.normal, dtype=float)
        return {
            **super().to_dict(spec), "point": list(spec.point),
            "normal": (normal / np.linalg.norm(normal)).tolist(),
        }  # fmt: skip

    def checked(self, d: Any) -> dict[str, Any]:
        normal = check_finite(d["normal"], "normal").reshape(3)
        norm = float(np.linalg.norm(normal))
        if norm == 0.0:
            raise ValueError("normal must not be the zero vector")
        return {"point": check_finite(d["point"], "point").reshape(3), "normal": normal / norm}

    def view(self, d: dict[str, Any]) -> ShapeView:
        n = np.asarray(d["normal"], dtype=np.float64)
        return ShapeView(
            self.name, str(d["role"]), d.get("name"), np.asarray(d["point"], dtype=np.float64),
            n / np.linalg.norm(n), 0.0, math.inf, d,
        )  # fmt: skip

    def surface(
        self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int
    ) -> tuple[F64, F64, F64]:
        """A square patch, each (2, 2), sized to the box."""
        lo_, hi_ = np.asarray(lo, float), np.asarray(hi, float)
        c = 0.5 * (lo_ + hi_)
        half = 0.5 * float(np.max(hi_ - lo_))
        o = view.center + ((c - view.center) - ((c - view.center) @ view.axis) * view.axis)
        e1, e2 = perpendicular_basis(view.axis)
        g = np.array([-half, half])
        P = o + g[:, None, None] * e1 + g[None, :, None] * e2
        return P[..., 0], P[..., 1], P[..., 2]


register_shape(PlaneKind())
