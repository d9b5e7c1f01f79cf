"""The compiled shape dispatch, written once: clearance of a segment to a table of shapes.

Shapes are packed in a float64 table (:func:`tendrilsim.shapes.shape_table`), one row each:
column 0 the kind's code, column 1 whether it is an obstacle (1) or a support (0), then the
kind's own columns (:attr:`tendrilsim.shapes.ShapeKind.columns`). :func:`shape_min` and
:func:`shape_contact` are the only places that branch on the kind: the built-in kinds' compiled
kernels (one module each in :mod:`tendrilsim.shapes`), and for any other registered kind a
callback to its Python geometry. Every other kernel (the search, the root finder, the coiling)
asks them.

The key simplification is exact, not an approximation: in circumnutation the whole tendril is
straight, and while section ``b`` bends every later section is still straight and aligned, so the
union of their chords is one segment and the smallest clearance over those chords is the clearance
of that one segment. A query costs O(1), whatever the number of sections.
"""

from __future__ import annotations

import math

import numpy as np

from tendrilsim._jit import njit, objmode
from tendrilsim.kinematics._kernels import chain_frames_into
from tendrilsim.shapes import cylinder, plane, python_contact, python_min, sphere

__all__ = [
    "CYLINDER",
    "HEADER_COLUMNS",
    "PLANE",
    "SPHERE",
    "chords_clearance_into",
    "frames_and_clearance",
    "segment_contact_all",
    "segment_min_all",
    "shape_contact",
    "shape_min",
]

#: the two columns every row starts with
HEADER_COLUMNS = ("kind", "obstacle")
CYLINDER, SPHERE, PLANE = 0, 1, 2

_jit = njit(cache=True, error_model="numpy")


@_jit
def shape_min(
    shapes: np.ndarray, j: int, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Clearance (m) of segment ``a -> b`` to shape ``j`` of the table, and its parameter t."""
    s = shapes[j]
    kind = int(s[0])
    if kind == CYLINDER:
        return cylinder.row_min(s, ax, ay, az, bx, by, bz)
    if kind == SPHERE:
        return sphere.row_min(s, ax, ay, az, bx, by, bz)
    if kind == PLANE:
        return plane.row_min(s, ax, ay, az, bx, by, bz)
    with objmode(c="float64", t="float64"):
        c, t = python_min(s, ax, ay, az, bx, by, bz)
    return c, t


@_jit
def shape_contact(
    shapes: np.ndarray, j: int, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter t and outward surface normal of segment ``a -> b`` to shape ``j``."""
    s = shapes[j]
    kind = int(s[0])
    if kind == CYLINDER:
        return cylinder.row_contact(s, ax, ay, az, bx, by, bz)
    if kind == SPHERE:
        return sphere.row_contact(s, ax, ay, az, bx, by, bz)
    if kind == PLANE:
        return plane.row_contact(s, ax, ay, az, bx, by, bz)
    with objmode(c="float64", t="float64", nx="float64", ny="float64", nz="float64"):
        c, t, nx, ny, nz = python_contact(s, ax, ay, az, bx, by, bz)
    return c, t, nx, ny, nz


@_jit
def segment_min_all(
    shapes: np.ndarray, p0: np.ndarray, p1: np.ndarray
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Smallest clearance over all shapes: ``(clearance, t, shape index)``; ``inf`` if none."""
    best = math.inf
    best_t = 0.0
    best_i = -1
    for i in range(shapes.shape[0]):
        c, t = shape_min(shapes, i, p0[0], p0[1], p0[2], p1[0], p1[1], p1[2])
        if c < best:
            best = c
            best_t = t
            best_i = i
    return best, best_t, best_i


@_jit
def segment_contact_all(
    shapes: np.ndarray, p0: np.ndarray, p1: np.ndarray
) -> tuple[float, float, int, float, float, float]:  # pragma: no cover - compiled
    """Clearance, parameter, shape index and outward surface normal of the nearest shape."""
    best = math.inf
    bt = 0.0
    bi = -1
    nx = ny = nz = 0.0
    for i in range(shapes.shape[0]):
        c, t, ax, ay, az = shape_contact(shapes, i, p0[0], p0[1], p0[2], p1[0], p1[1], p1[2])
        if c < best:
            best = c
            bt = t
            bi = i
            nx = ax
            ny = ay
            nz = az
    return best, bt, bi, nx, ny, nz


@_jit
def chords_clearance_into(
    frames: np.ndarray, shapes: np.ndarray, start: int, out: np.ndarray, shape_out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Clearance of every chord ``frames[i] -> frames[i + 1]`` (i >= start) to all shapes.

    Reads the chord ends as scalars (no per-chord arrays or views: this is the hot loop of the
    general inner step).
    """
    n = frames.shape[0] - 1
    for i in range(start, n):
        ax, ay, az = frames[i, 0, 3], frames[i, 1, 3], frames[i, 2, 3]
        bx, by, bz = frames[i + 1, 0, 3], frames[i + 1, 1, 3], frames[i + 1, 2, 3]
        best = math.inf
        bi = -1
        for j in range(shapes.shape[0]):
            c, _ = shape_min(shapes, j, ax, ay, az, bx, by, bz)
            if c < best:
                best = c
                bi = j
        out[i] = best
        shape_out[i] = bi


@_jit
def frames_and_clearance(
    k: np.ndarray,
    l: np.ndarray,
    phi: np.ndarray,
    base: np.ndarray,
    shapes: np.ndarray,
    frames: np.ndarray,
    clearance: np.ndarray,
    shape_index: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The general inner step: frames of all sections, then each chord's clearance to the shapes.

    Parameters
    ----------
    k, l, phi : ndarray, shape (n,)
    base : ndarray, shape (4, 4)
    shapes : ndarray, shape (m, columns)
    frames : ndarray, shape (n + 1, 4, 4)
        Written.
    clearance : ndarray, shape (n,)
        Written: smallest clearance of chord i over the shapes (m).
    shape_index : ndarray of int64, shape (n,)
        Written: the shape that gives it.
    """
    chain_frames_into(k, l, phi, base, frames)
    chords_clearance_into(frames, shapes, 0, clearance, shape_index)
