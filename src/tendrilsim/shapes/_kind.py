"""What a support shape is to tendrilsim, and the registry of shapes.

A shape kind (one module each: :mod:`~tendrilsim.shapes.cylinder`,
:mod:`~tendrilsim.shapes.sphere`, :mod:`~tendrilsim.shapes.plane`) holds everything the other
floors ask about it:

- its geometry class (exact segment queries, :class:`tendrilsim.geometry.Obstacle`) and how a
  scenario entry becomes one (:meth:`ShapeKind.from_spec`);
- its row of the compiled shape table (:meth:`ShapeKind.pack`, named :attr:`ShapeKind.columns`
  after the two header columns ``kind`` and ``obstacle``) and, for the built-in kinds, the
  compiled kernels the dispatch (:mod:`tendrilsim.behaviour._dispatch`) calls;
- its plain-data form (:meth:`ShapeKind.to_dict`, the summary's ``supports`` entries, and
  :meth:`ShapeKind.view`, what views and exports read back);
- its surface mesh for views and export (:meth:`ShapeKind.surface`);
- what the support rules need (:meth:`ShapeKind.wrap_radius`).

A kind without compiled kernels (any new one) is answered by its geometry object's
``closest_points`` through a Python callback: slower, exact all the same (``docs/architecture.md``,
"how to add a shape").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._registry import Registry

__all__ = [
    "ROW_WIDTH",
    "SHAPES",
    "ShapeKind",
    "ShapeView",
    "kind_of_code",
    "live_shape",
    "python_contact",
    "python_min",
    "register_shape",
    "shape_table",
]

F64 = NDArray[np.float64]

#: floats in a row of the shape table: ``kind``, ``obstacle``, then up to 8 columns of the kind
ROW_WIDTH = 10


@dataclass(frozen=True)
class ShapeView:
    """A shape as the views and exports read it (SI; from a summary's ``supports`` entry).

    Attributes
    ----------
    kind : str
        The registered kind.
    role : str
        ``"support"`` or ``"obstacle"``.
    name : str or None
    center : ndarray, shape (3,)
        Cylinder or sphere centre (for a plane: its point).
    axis : ndarray, shape (3,)
        Unit cylinder axis (for a plane: its unit normal; unused for a sphere).
    radius : float
        m (0 for a plane).
    length : float
        Cylinder length, m (``inf`` for an infinite cylinder).
    data : dict
        The whole entry, for kinds with other fields.
    """

    kind: str
    role: str
    name: str | None
    center: F64
    axis: F64
    radius: float = 0.0
    length: float = math.inf
    data: Any = None

    @property
    def label(self) -> str:
        """A legend label, e.g. ``"support: cylinder, D = 2 mm"``."""
        what = self.name or self.kind
        if self.radius <= 0:
            return f"{self.role}: {what}"
        return f"{self.role}: {what}, D = {2e3 * self.radius:.3g} mm"


class ShapeKind:
    """Base of the shape kinds; a kind is registered as one instance in :data:`SHAPES`."""

    #: the scenario's ``kind``
    name: ClassVar[str] = ""
    #: code in column 0 of the table: 0, 1, 2 are the compiled built-ins, others are called back
    code: ClassVar[int] = -1
    #: the geometry class
    geometry: ClassVar[type]
    #: the kind's columns of the table, after ``kind`` and ``obstacle``
    columns: ClassVar[tuple[str, ...]] = ()
    #: the scenario entry's pydantic model (None: the built-in models of tendrilsim.scenario)
    spec: ClassVar[Any] = None
    #: False for unbounded solids (a half space): views draw a lighter patch of them
    bounded: ClassVar[bool] = True

    # -- model ---------------------------------------------------------------------------------
    def from_spec(self, spec: Any) -> Any:
        """The geometry object of a validated scenario entry."""
        raise NotImplementedError

    def pack(self, shape: Any, row: F64) -> None:
        """Write the kind's columns (``row[2:]``) for a geometry object. Python-evaluated kinds
        keep the default: a handle to the object (:func:`live_shape`)."""
        row[2] = _live_handle(shape)

    def wrap_radius(self, shape: Any) -> float | None:
        """The radius a tendril coiling on it wraps (m), None if it cannot coil on it; the slip
        and too-thin rules and the summary's coils read it."""
        return None

    def wrap_axis(self, shape: Any) -> tuple[F64, F64] | None:
        """``(point, unit axis)`` the coils turn about, None if there is none."""
        return None

    # -- plain data ----------------------------------------------------------------------------
    def to_dict(self, spec: Any) -> dict[str, Any]:
        """The summary's ``supports`` entry: ``kind``, ``role``, ``name`` and the geometry, SI."""
        return {"kind": self.name, "role": spec.role, "name": spec.name}

    def view(self, d: dict[str, Any]) -> ShapeView:
        """The entry read back (views, exports)."""
        c = np.asarray(d.get("center", d.get("point", [0.0, 0.0, 0.0])), dtype=np.float64)
        return ShapeView(self.name, str(d["role"]), d.get("name"), c, np.array([0.0, 0.0, 1.0]),
                         float(d.get("radius", 0.0)), math.inf, d)  # fmt: skip

    def checked(self, d: Any) -> dict[str, Any]:
        """The geometry fields of a plain entry, validated and normalised (exports read it):
        arrays for vectors, unit axes, floats. Raises ValueError or KeyError naming the field."""
        return {k: v for k, v in d.items() if k not in ("kind", "role", "name")}

    # -- views ---------------------------------------------------------------------------------
    def surface(
        self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int
    ) -> tuple[F64, F64, F64] | None:
        """A grid ``(X, Y, Z)`` of the surface within the box ``lo``-``hi`` (m), ``n`` points
        around; None if the kind draws nothing."""
        return None

    def caps(self, view: ShapeView, lo: ArrayLike, hi: ArrayLike, n: int) -> list[F64]:
        """Flat polygons to draw with the surface (a finite cylinder's end caps)."""
        return []

    # -- Python evaluation (kinds without compiled kernels) ------------------------------------
    def segment_min(self, row: F64, p0: F64, p1: F64) -> tuple[float, float]:
        """Clearance and parameter of segment ``p0 -> p1``, from the row's object."""
        cp = live_shape(row).closest_points(p0, p1)
        return float(cp.clearance[0]), float(cp.t[0])

    def segment_contact(
        self, row: F64, p0: F64, p1: F64
    ) -> tuple[float, float, float, float, float]:
        """Clearance, parameter and outward normal of segment ``p0 -> p1``."""
        cp = live_shape(row).closest_points(p0, p1)
        n = cp.normal[0]
        return float(cp.clearance[0]), float(cp.t[0]), float(n[0]), float(n[1]), float(n[2])


#: the shape kinds by the scenario's ``kind``
SHAPES: Registry[ShapeKind] = Registry("support shape")
_BY_CODE: dict[int, ShapeKind] = {}
_LIVE: list[Any] = []


def register_shape(kind: ShapeKind) -> ShapeKind:
    """Register a shape kind (give it a code for the table if it has none)."""
    SHAPES.add(kind.name, kind)
    if kind.code < 0:
        type(kind).code = 100 + len([c for c in _BY_CODE if c >= 100])
    if len(kind.columns) > ROW_WIDTH - 2:
        raise ValueError(f"shape {kind.name!r}: at most {ROW_WIDTH - 2} columns")
    _BY_CODE[kind.code] = kind
    return kind


def kind_of_code(code: int) -> ShapeKind:
    """The registered kind with table code ``code``."""
    return _BY_CODE[code]


def _live_handle(shape: Any) -> float:
    for i, s in enumerate(_LIVE):
        if s is shape:
            return float(i)
    _LIVE.append(shape)
    return float(len(_LIVE) - 1)


def live_shape(row: F64) -> Any:
    """The geometry object of a Python-evaluated kind's row."""
    return _LIVE[int(row[2])]


def shape_table(shapes: Sequence[Any], kinds: Sequence[str], roles: Sequence[str]) -> F64:
    """The compiled table (m, :data:`ROW_WIDTH`) of geometry objects of the given kinds."""
    table = np.zeros((len(shapes), ROW_WIDTH))
    for row, s, k, role in zip(table, shapes, kinds, roles, strict=True):
        kind = SHAPES[k]
        row[0] = kind.code
        row[1] = 1.0 if role == "obstacle" else 0.0
        kind.pack(s, row)
    return table


def python_min(row: F64, ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> Any:
    """Callback of the compiled dispatch: clearance of a kind without compiled kernels."""
    kind = _BY_CODE[int(row[0])]
    return kind.segment_min(row, np.array([ax, ay, az]), np.array([bx, by, bz]))


def python_contact(
    row: F64, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> Any:
    """Callback of the compiled dispatch: contact of a kind without compiled kernels."""
    kind = _BY_CODE[int(row[0])]
    return kind.segment_contact(row, np.array([ax, ay, az]), np.array([bx, by, bz]))
