"""Supports and obstacles: solid cylinders, spheres and half spaces, with exact segment queries.

Each shape is an immutable object holding float64 arrays (SI units, metres) and answering three
queries, all computed by the compiled kernels of :mod:`tendrilsim.geometry._kernels`:

- ``signed_distance(points)``: the signed distance function (SDF) of the solid, positive outside,
  negative inside;
- ``clearance(p0, p1)``: for each segment ``p0[i] -> p1[i]``, the minimum of the SDF over the
  segment: the distance from the segment to the solid, or minus the depth of its deepest point;
- ``closest_points(p0, p1)``: that minimum with where it is reached (:class:`ClosestPoints`).

All three are exact (closed form, plus a bracketed root search to rounding accuracy for segments
whose nearest point of a finite cylinder is on a rim; see :mod:`tendrilsim.geometry._kernels`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._validation import FLOAT64, check_finite, check_nonnegative, check_points
from tendrilsim.geometry import _kernels as _k

__all__ = ["ClosestPoints", "Cylinder", "Obstacle", "Plane", "Sphere"]

FloatArray = NDArray[np.float64]
_empty = np.empty


class ClosestPoints(NamedTuple):
    """Where a batch of segments comes closest to (or goes deepest into) a solid.

    Attributes
    ----------
    on_segment : ndarray, shape (n, 3)
        Point of each segment where its SDF is minimal (m): the point nearest to the solid, or the
        deepest point if the segment penetrates.
    on_surface : ndarray, shape (n, 3)
        Surface point of the solid nearest to ``on_segment`` (m).
    normal : ndarray, shape (n, 3)
        Outward unit surface normal at ``on_surface`` (on an edge, the direction from the edge to
        ``on_segment``). ``on_segment = on_surface + clearance * normal``.
    clearance : ndarray, shape (n,)
        Minimum of the SDF over each segment (m), as returned by ``clearance``.
    t : ndarray, shape (n,)
        Parameter of ``on_segment`` along the segment, ``on_segment = p0 + t (p1 - p0)``,
        ``0 <= t <= 1``.
    """

    on_segment: FloatArray
    on_surface: FloatArray
    normal: FloatArray
    clearance: FloatArray
    t: FloatArray


@runtime_checkable
class Obstacle(Protocol):
    """What the simulator asks of a support or obstacle (all lengths in metres)."""

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance, shape (n,), of points of shape (n, 3)."""
        ...

    def clearance(self, p0: ArrayLike, p1: ArrayLike) -> FloatArray:
        """Minimum signed distance, shape (n,), over segments ``p0[i] -> p1[i]``."""
        ...

    def closest_points(self, p0: ArrayLike, p1: ArrayLike) -> ClosestPoints:
        """Minimum signed distance over segments, with the points where it is reached."""
        ...


# --------------------------------------------------------------------------------------------------
# validation helpers


def _vector3(value: ArrayLike, name: str) -> FloatArray:
    if isinstance(value, (list, tuple)) and len(value) == 3:
        x, y, z = value
        if (
            type(x) is float
            and type(y) is float
            and type(z) is float
            and math.isfinite(x)
            and math.isfinite(y)
            and math.isfinite(z)
        ):
            return np.array((x, y, z), dtype=np.float64)  # (the checks below, for less)
    a = check_finite(value, name)
    if a.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got shape {a.shape}")
    return a


def _unit3(value: ArrayLike, name: str) -> FloatArray:
    a = _vector3(value, name)
    n = math.sqrt(a.dot(a))  # what np.linalg.norm computes for a vector, to the bit
    if n == 0.0 or not math.isfinite(n):
        raise ValueError(f"{name} must be a non-zero vector, got {a}")
    return a / n


def _positive_scalar(value: ArrayLike, name: str) -> float:
    if type(value) is float and 0.0 < value < math.inf:
        return value  # (the checks below, for less)
    a = check_nonnegative(value, name, strict=True)
    if a.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got shape {a.shape}")
    return float(a)


def _segments(p0: ArrayLike, p1: ArrayLike) -> tuple[FloatArray, FloatArray]:
    a = check_points(p0, "p0")
    b = check_points(p1, "p1")
    if a.shape != b.shape:
        raise ValueError(
            f"p0 and p1 must have the same shape, got p0 shape {a.shape} and p1 shape {b.shape}"
        )
    return np.ascontiguousarray(a), np.ascontiguousarray(b)


def _segment_args(
    p0: ArrayLike, p1: ArrayLike, out: FloatArray | None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The arguments of a clearance kernel: the end points and the output (n,).

    Float64 2-d arrays, of any strides (``F[:-1, :3, 3]``), are passed as they are: the kernel
    checks their shapes and finiteness in its loop and returns False if one is wrong, and only
    then does the caller run :func:`_segments` to raise the error. Anything else goes through
    :func:`_segments` here.
    """
    a: Any = p0
    b: Any = p1
    if not (
        type(a) is type(b) is np.ndarray and a.dtype is b.dtype is FLOAT64 and a.ndim == b.ndim == 2
    ):
        a, b = _segments(p0, p1)
    if out is None:
        out = _empty(a.shape[0])
    elif out.dtype != np.float64 or out.shape != (a.shape[0],):
        raise ValueError(
            f"out must be a float64 array of shape {(a.shape[0],)}, got {out.dtype} {out.shape}"
        )
    return a, b, out


def _frozen(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=np.float64)  # own copy
    a.setflags(write=False)
    return a


def _closest(
    p0: FloatArray,
    p1: FloatArray,
    run: Callable[[FloatArray, FloatArray, FloatArray, FloatArray], None],
) -> ClosestPoints:
    """Allocate the outputs, let ``run`` fill them, and add the points of the segments."""
    n = p0.shape[0]
    clearance = np.empty(n)
    t = np.empty(n)
    surface = np.empty((n, 3))
    normal = np.empty((n, 3))
    run(clearance, t, surface, normal)
    on_segment = p0 + t[:, np.newaxis] * (p1 - p0)
    return ClosestPoints(on_segment, surface, normal, clearance, t)


# --------------------------------------------------------------------------------------------------
# shapes


class Cylinder:
    """Solid circular cylinder, infinite or finite with flat caps.

    Parameters
    ----------
    center : array-like, shape (3,)
        A point of the axis (m). For a finite cylinder, its centre: the cylinder extends
        ``length / 2`` each way along the axis.
    axis : array-like, shape (3,)
        Axis direction, any non-zero length (normalised here).
    radius : float
        Radius (m), ``> 0``.
    length : float or None, optional
        Length (m), ``> 0``; ``None`` (default) for an infinite cylinder.

    Raises
    ------
    ValueError
        If an argument is not finite, has the wrong shape, ``axis`` is zero, or ``radius`` or
        ``length`` is not positive.

    Notes
    -----
    With ``a = u . (p - center)`` and ``rho`` the distance of ``p`` from the axis, ``dr = rho - R``
    and ``da = |a| - length / 2``, the signed distance is ``hypot(dr, da)`` if both are positive
    (the region nearest to a rim) and ``max(dr, da)`` otherwise.

    Examples
    --------
    >>> import numpy as np
    >>> c = Cylinder([0, 0, 0], [0, 0, 1], radius=1e-3)
    >>> c.clearance([2e-3, -1e-3, 0], [2e-3, 1e-3, 0])
    array([0.001])
    """

    __slots__ = ("_axis", "_center", "_half_length", "_length", "_radius")

    def __init__(
        self, center: ArrayLike, axis: ArrayLike, radius: float, length: float | None = None
    ) -> None:
        self._center = _frozen(_vector3(center, "center"))
        self._axis = _frozen(_unit3(axis, "axis"))
        self._radius = _positive_scalar(radius, "radius")
        if length is None:
            self._length: float | None = None
            self._half_length = math.inf
        else:
            self._length = _positive_scalar(length, "length")
            self._half_length = 0.5 * self._length

    @property
    def center(self) -> FloatArray:
        """Centre (a point of the axis), shape (3,), m (read-only)."""
        return self._center

    @property
    def axis(self) -> FloatArray:
        """Unit axis, shape (3,) (read-only)."""
        return self._axis

    @property
    def radius(self) -> float:
        """Radius, m."""
        return self._radius

    @property
    def length(self) -> float | None:
        """Length, m; ``None`` if infinite."""
        return self._length

    @property
    def half_length(self) -> float:
        """Half length, m; ``inf`` if infinite (the value the kernels take)."""
        return self._half_length

    @property
    def is_finite(self) -> bool:
        """Whether the cylinder has caps."""
        return self._length is not None

    def __repr__(self) -> str:
        return (
            f"Cylinder(center={self._center.tolist()}, axis={self._axis.tolist()}, "
            f"radius={self._radius!r}, length={self._length!r})"
        )

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance from points to the solid cylinder.

        Parameters
        ----------
        points : array-like, shape (n, 3) or (3,)
            Points (m); a single point is treated as shape (1, 3).

        Returns
        -------
        sdf : ndarray, shape (n,)
            Signed distance (m): positive outside, negative inside.
        """
        p = np.ascontiguousarray(check_points(points, "points"))
        out = np.empty(p.shape[0])
        _k.cylinder_sdf_batch(p, self._center, self._axis, self._radius, self._half_length, out)
        return out

    def clearance(
        self, p0: ArrayLike, p1: ArrayLike, *, out: FloatArray | None = None
    ) -> FloatArray:
        """Minimum of the signed distance over each segment ``p0[i] -> p1[i]``.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape; a single segment is treated as (1, 3).
            Float64 arrays of any strides are used without a copy (``F[:-1, :3, 3]``).
        out : ndarray, shape (n,), optional
            Float64 array to write into.

        Returns
        -------
        clearance : ndarray, shape (n,)
            Distance from each segment to the solid (m) if positive; minus the depth of the
            deepest point of the segment if negative; zero if it touches.
        """
        a, b, out = _segment_args(p0, p1, out)
        c, u, r, h = self._center, self._axis, self._radius, self._half_length
        if not _k.cylinder_clearance_batch(a, b, c, u, r, h, out):
            _segments(p0, p1)  # raises the error of the first check that fails
        return out

    def closest_points(self, p0: ArrayLike, p1: ArrayLike) -> ClosestPoints:
        """Clearance of each segment with its nearest (or deepest) point and the surface point.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape.

        Returns
        -------
        ClosestPoints
            ``on_segment`` (n, 3), ``on_surface`` (n, 3), ``normal`` (n, 3), ``clearance`` (n,)
            and ``t`` (n,).
        """
        a, b = _segments(p0, p1)
        c, u, r, h = self._center, self._axis, self._radius, self._half_length
        return _closest(
            a, b, lambda cl, t, s, n: _k.cylinder_contact_batch(a, b, c, u, r, h, cl, t, s, n)
        )


class Sphere:
    """Solid sphere.

    Parameters
    ----------
    center : array-like, shape (3,)
        Centre (m).
    radius : float
        Radius (m), ``> 0``.

    Raises
    ------
    ValueError
        If an argument is not finite, has the wrong shape, or ``radius`` is not positive.

    Examples
    --------
    >>> s = Sphere([0, 0, 0], 1e-3)
    >>> s.clearance([-1e-3, 2e-3, 0], [1e-3, 2e-3, 0])
    array([0.001])
    """

    __slots__ = ("_center", "_radius")

    def __init__(self, center: ArrayLike, radius: float) -> None:
        self._center = _frozen(_vector3(center, "center"))
        self._radius = _positive_scalar(radius, "radius")

    @property
    def center(self) -> FloatArray:
        """Centre, shape (3,), m (read-only)."""
        return self._center

    @property
    def radius(self) -> float:
        """Radius, m."""
        return self._radius

    def __repr__(self) -> str:
        return f"Sphere(center={self._center.tolist()}, radius={self._radius!r})"

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance ``|p - center| - radius`` (m), shape (n,), of points (n, 3) or (3,)."""
        p = np.ascontiguousarray(check_points(points, "points"))
        out = np.empty(p.shape[0])
        _k.sphere_sdf_batch(p, self._center, self._radius, out)
        return out

    def clearance(
        self, p0: ArrayLike, p1: ArrayLike, *, out: FloatArray | None = None
    ) -> FloatArray:
        """Minimum of the signed distance over each segment ``p0[i] -> p1[i]``.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape (float64 arrays of any strides are used
            without a copy).
        out : ndarray, shape (n,), optional
            Float64 array to write into.

        Returns
        -------
        clearance : ndarray, shape (n,)
            Distance from each segment to the sphere (m) if positive; minus the depth of the
            deepest point of the segment if negative.
        """
        a, b, out = _segment_args(p0, p1, out)
        if not _k.sphere_clearance_batch(a, b, self._center, self._radius, out):
            _segments(p0, p1)  # raises the error of the first check that fails
        return out

    def closest_points(self, p0: ArrayLike, p1: ArrayLike) -> ClosestPoints:
        """Clearance of each segment with its nearest (or deepest) point and the surface point.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape.

        Returns
        -------
        ClosestPoints
            ``on_segment`` (n, 3), ``on_surface`` (n, 3), ``normal`` (n, 3), ``clearance`` (n,)
            and ``t`` (n,). If the segment passes through the centre, the normal is ``+z``.
        """
        a, b = _segments(p0, p1)
        c, r = self._center, self._radius
        return _closest(a, b, lambda cl, t, s, n: _k.sphere_contact_batch(a, b, c, r, cl, t, s, n))


class Plane:
    """Solid half space bounded by a plane.

    The solid lies on the side opposite to ``normal``: the signed distance is
    ``normal . (p - point)`` with ``normal`` normalised.

    Parameters
    ----------
    point : array-like, shape (3,)
        A point of the plane (m).
    normal : array-like, shape (3,)
        Outward normal, any non-zero length (normalised here).

    Raises
    ------
    ValueError
        If an argument is not finite, has the wrong shape, or ``normal`` is zero.

    Examples
    --------
    >>> ground = Plane([0, 0, 0], [0, 0, 1])
    >>> ground.clearance([0, 0, 2e-3], [0, 1e-3, -1e-3])
    array([-0.001])
    """

    __slots__ = ("_normal", "_point")

    def __init__(self, point: ArrayLike, normal: ArrayLike) -> None:
        self._point = _frozen(_vector3(point, "point"))
        self._normal = _frozen(_unit3(normal, "normal"))

    @property
    def point(self) -> FloatArray:
        """A point of the plane, shape (3,), m (read-only)."""
        return self._point

    @property
    def normal(self) -> FloatArray:
        """Unit outward normal, shape (3,) (read-only)."""
        return self._normal

    def __repr__(self) -> str:
        return f"Plane(point={self._point.tolist()}, normal={self._normal.tolist()})"

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance ``normal . (p - point)`` (m), shape (n,), of points (n, 3) or (3,)."""
        p = np.ascontiguousarray(check_points(points, "points"))
        out = np.empty(p.shape[0])
        _k.plane_sdf_batch(p, self._point, self._normal, out)
        return out

    def clearance(
        self, p0: ArrayLike, p1: ArrayLike, *, out: FloatArray | None = None
    ) -> FloatArray:
        """Minimum of the signed distance over each segment: the smaller end-point value.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape (float64 arrays of any strides are used
            without a copy).
        out : ndarray, shape (n,), optional
            Float64 array to write into.

        Returns
        -------
        clearance : ndarray, shape (n,)
            Height of the lower end point above the plane (m); negative below it.
        """
        a, b, out = _segment_args(p0, p1, out)
        if not _k.plane_clearance_batch(a, b, self._point, self._normal, out):
            _segments(p0, p1)  # raises the error of the first check that fails
        return out

    def closest_points(self, p0: ArrayLike, p1: ArrayLike) -> ClosestPoints:
        """Clearance of each segment with its lowest point and that point's foot on the plane.

        Parameters
        ----------
        p0, p1 : array-like, shape (n, 3) or (3,)
            End points of the segments (m), same shape.

        Returns
        -------
        ClosestPoints
            ``on_segment`` (n, 3), ``on_surface`` (n, 3), ``normal`` (n, 3), ``clearance`` (n,)
            and ``t`` (n,); a segment parallel to the plane gives its midpoint, ``t = 0.5``.
        """
        a, b = _segments(p0, p1)
        q, m = self._point, self._normal
        return _closest(a, b, lambda cl, t, s, n: _k.plane_contact_batch(a, b, q, m, cl, t, s, n))
