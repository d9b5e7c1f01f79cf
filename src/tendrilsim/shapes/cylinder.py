"""The cylinder: the support a tendril coils on (finite or infinite, solid).

Table columns (after ``kind``, ``obstacle``): centre (3), unit axis (3), radius, half length
(``inf``: infinite). Compiled kernels: :func:`row_min`, :func:`row_contact`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._jit import njit
from tendrilsim._validation import check_finite, check_nonnegative
from tendrilsim.geometry import Cylinder
from tendrilsim.geometry._kernels import segment_cylinder_contact, segment_cylinder_min
from tendrilsim.shapes._kind import ShapeKind, ShapeView, register_shape

__all__ = ["CylinderKind", "axial_range", "perpendicular_basis", "row_contact", "row_min"]

F64 = NDArray[np.float64]


@njit(cache=True, error_model="numpy")
def row_min(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) and parameter of segment ``a -> b`` to the cylinder of table row ``s``."""
    return segment_cylinder_min(
        ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]
    )


@njit(cache=True, error_model="numpy")
def row_contact(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter and outward normal of segment ``a -> b`` to row ``s``'s cylinder."""
    c, t, _, _, _, nx, ny, nz = segment_cylinder_contact(
        ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]
    )
    return c, t, nx, ny, nz


def perpendicular_basis(axis: F64) -> tuple[F64, F64]:
    """Two unit vectors normal to ``axis`` and to each other."""
    e1 = np.cross(axis, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(axis, [0.0, 1.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    return e1, np.cross(axis, e1)


def axial_range(s: ShapeView, lo: F64, hi: F64, pad: float = 0.15) -> tuple[float, float]:
    """Axial extent of a cylinder to draw: the box's projection on its axis, within its length."""
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    a = (corners - s.center) @ s.axis
    span = float(a.max() - a.min())
    a0, a1 = float(a.min()) - pad * span, float(a.max()) + pad * span
    h = 0.5 * s.length
    return max(a0, -h), min(a1, h)


class CylinderKind(ShapeKind):
    """Solid circular cylinder (:class:`tendrilsim.geometry.Cylinder`)."""

    name = "cylinder"
    code = 0
    geometry = Cylinder
    columns = ("cx", "cy", "cz", "ux", "uy", "uz", "radius", "half_length")

    def from_spec(self, spec: Any) -> Cylinder:
        return Cylinder(spec.center, spec.axis, spec.radius, spec.length)

    def pack(self, shape: Any, row: F64) -> None:
        row[2:5], row[5:8], row[8], row[9] = (
            shape.center,
            shape.axis,
            shape.radius,
            shape.half_length,
        )

    def wrap_radius(self, shape: Any) -> float | None:
        return float(shape.radius)

    def wrap_axis(self, shape: Any) -> tuple[F64, F64] | None:
        return shape.center, shape.axis

    def to_dict(self, spec: Any) -> dict[str, Any]:
        axis = np.asarray(spec.axis, dtype=float)
        return {
            **super().to_dict(spec), "center": list(spec.center),
            "axis": (axis / np.linalg.norm(axis)).tolist(), "radius": spec.radius,
            "length": spec.length,
        }  # fmt: skip

    def checked(self, d: Any) -> dict[str, Any]:
        axis = check_finite(d.get("axis", (0.0, 0.0, 1.0)), "axis").reshape(3)
        norm = float(np.linalg.norm(axis))
        if norm == 0.0:
            raise ValueError("axis must not be the zero vector")
        length = d.get("length")
        return {
            "center": check_finite(d["center"], "center").reshape(3),
            "axis": axis / norm,
            "radius": float(check_nonnegative(d["radius"], "radius", strict=True)),
            "length": None if length is None else float(check_nonnegative(length, "length")),
        }

    def view(self, d: dict[str, Any]) -> ShapeView:
        axis = np.asarray(d.get("axis", [0.0, 0.0, 1.0]), dtype=np.float64)
        length = d.get("length")
        return ShapeView(
            self.name, str(d["role"]), d.get("name"), np.asarray(d["center"], dtype=np.float64),
            axis / np.linalg.norm(axis), float(d["radius"]),
            math.inf if length is None else float(length), d,
        )  # fmt: skip

    def surface(
        self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int, n_axial: int = 2
    ) -> tuple[F64, F64, F64]:
        a0, a1 = axial_range(view, np.asarray(lo, float), np.asarray(hi, float), pad=0.0)
        e1, e2 = perpendicular_basis(view.axis)
        th = np.linspace(0.0, 2.0 * np.pi, n)
        a = np.linspace(a0, a1, n_axial)
        P = (
            view.center
            + a[:, None, None] * view.axis
            + view.radius * (np.cos(th)[None, :, None] * e1 + np.sin(th)[None, :, None] * e2)
        )
        return P[..., 0], P[..., 1], P[..., 2]

    def caps(self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int) -> list[F64]:
        a0, a1 = axial_range(view, np.asarray(lo, float), np.asarray(hi, float), pad=0.0)
        h = 0.5 * view.length
        e1, e2 = perpendicular_basis(view.axis)
        th = np.linspace(0.0, 2.0 * np.pi, n)
        ring = view.radius * (np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2)
        return [view.center + a * view.axis + ring for a in (a0, a1) if abs(abs(a) - h) < 1e-12]


register_shape(CylinderKind())
