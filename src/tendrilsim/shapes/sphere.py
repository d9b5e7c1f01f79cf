"""The sphere: an obstacle (it stops the motion where it is hit).

Table columns (after ``kind``, ``obstacle``): centre (3), radius. Compiled kernels:
:func:`row_min`, :func:`row_contact`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._jit import njit
from tendrilsim._validation import check_finite, check_nonnegative
from tendrilsim.geometry import Sphere
from tendrilsim.geometry._kernels import segment_sphere_contact, segment_sphere_min
from tendrilsim.shapes._kind import ShapeKind, ShapeView, register_shape

__all__ = ["SphereKind", "row_contact", "row_min"]

F64 = NDArray[np.float64]


@njit(cache=True, error_model="numpy")
def row_min(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) and parameter of segment ``a -> b`` to the sphere of table row ``s``."""
    return segment_sphere_min(ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5])


@njit(cache=True, error_model="numpy")
def row_contact(
    s: np.ndarray, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter and outward normal of segment ``a -> b`` to row ``s``'s sphere."""
    c, t, _, _, _, nx, ny, nz = segment_sphere_contact(
        ax, ay, az, bx, by, bz, s[2], s[3], s[4], s[5]
    )
    return c, t, nx, ny, nz


class SphereKind(ShapeKind):
    """Solid sphere (:class:`tendrilsim.geometry.Sphere`)."""

    name = "sphere"
    code = 1
    geometry = Sphere
    columns = ("cx", "cy", "cz", "radius")

    def from_spec(self, spec: Any) -> Sphere:
        return Sphere(spec.center, spec.radius)

    def pack(self, shape: Any, row: F64) -> None:
        row[2:5], row[5] = shape.center, shape.radius

    def to_dict(self, spec: Any) -> dict[str, Any]:
        return {**super().to_dict(spec), "center": list(spec.center), "radius": spec.radius}

    def checked(self, d: Any) -> dict[str, Any]:
        return {
            "center": check_finite(d["center"], "center").reshape(3),
            "radius": float(check_nonnegative(d["radius"], "radius", strict=True)),
        }

    def view(self, d: dict[str, Any]) -> ShapeView:
        return ShapeView(
            self.name, str(d["role"]), d.get("name"), np.asarray(d["center"], dtype=np.float64),
            np.array([0.0, 0.0, 1.0]), float(d["radius"]), data=d,
        )  # fmt: skip

    def surface(
        self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int
    ) -> tuple[F64, F64, F64]:
        u = np.linspace(0.0, 2.0 * np.pi, n)
        v = np.linspace(0.0, np.pi, n)
        c, r = view.center, view.radius
        X = c[0] + r * np.outer(np.cos(u), np.sin(v))
        Y = c[1] + r * np.outer(np.sin(u), np.sin(v))
        Z = c[2] + r * np.outer(np.ones_like(u), np.cos(v))
        return X, Y, Z


register_shape(SphereKind())
