"""Support shapes: one module per kind, one registry (:data:`~tendrilsim.shapes.SHAPES`).

The built-in kinds are :mod:`~tendrilsim.shapes.cylinder` (the support a tendril coils on),
:mod:`~tendrilsim.shapes.sphere` and :mod:`~tendrilsim.shapes.plane` (obstacles). A new kind is
one module that subclasses :class:`ShapeKind` and calls :func:`register_shape`; the scenario, the
simulator, the views and the exports ask the registry (``docs/architecture.md``).
"""

from tendrilsim.shapes import cylinder, plane, sphere
from tendrilsim.shapes._kind import (
    ROW_WIDTH,
    SHAPES,
    ShapeKind,
    ShapeView,
    kind_of_code,
    live_shape,
    python_contact,
    python_min,
    register_shape,
    shape_table,
)

__all__ = [
    "ROW_WIDTH",
    "SHAPES",
    "ShapeKind",
    "ShapeView",
    "cylinder",
    "kind_of_code",
    "live_shape",
    "plane",
    "python_contact",
    "python_min",
    "register_shape",
    "shape_table",
    "sphere",
]
