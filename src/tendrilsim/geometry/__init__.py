"""Supports and obstacles, and exact signed distances of points and segments to them.

The shapes (:class:`Cylinder`, :class:`Sphere`, :class:`Plane`) are solids; their queries use the
signed distance function (SDF), positive outside and negative inside, in metres. The clearance of
a segment is the minimum of the SDF over it, computed exactly (no sampling). The compiled scalar
and batch kernels below are what the classes call, and what fused ``@njit`` simulation kernels
should call directly; they take unit axis/normal vectors and ``half_length = inf`` for an
infinite cylinder. See :mod:`tendrilsim.geometry._kernels` for the method.
"""

from tendrilsim.geometry._kernels import (
    cylinder_clearance_batch,
    cylinder_contact_batch,
    cylinder_sdf_batch,
    plane_clearance_batch,
    plane_contact_batch,
    plane_sdf_batch,
    point_cylinder_nearest,
    point_cylinder_sdf,
    point_plane_nearest,
    point_plane_sdf,
    point_sphere_nearest,
    point_sphere_sdf,
    segment_cylinder_clearance,
    segment_cylinder_contact,
    segment_cylinder_min,
    segment_plane_clearance,
    segment_plane_contact,
    segment_plane_min,
    segment_sphere_clearance,
    segment_sphere_contact,
    segment_sphere_min,
    sphere_clearance_batch,
    sphere_contact_batch,
    sphere_sdf_batch,
)
from tendrilsim.geometry._self import (
    chain_close_pairs,
    chain_self_distance,
    segment_pairs_closest,
    segment_segment_distance,
)
from tendrilsim.geometry._shapes import ClosestPoints, Cylinder, Obstacle, Plane, Sphere

__all__ = [
    "ClosestPoints",
    "Cylinder",
    "Obstacle",
    "Plane",
    "Sphere",
    "chain_close_pairs",
    "chain_self_distance",
    "cylinder_clearance_batch",
    "cylinder_contact_batch",
    "cylinder_sdf_batch",
    "plane_clearance_batch",
    "plane_contact_batch",
    "plane_sdf_batch",
    "point_cylinder_nearest",
    "point_cylinder_sdf",
    "point_plane_nearest",
    "point_plane_sdf",
    "point_sphere_nearest",
    "point_sphere_sdf",
    "segment_cylinder_clearance",
    "segment_cylinder_contact",
    "segment_cylinder_min",
    "segment_pairs_closest",
    "segment_plane_clearance",
    "segment_plane_contact",
    "segment_plane_min",
    "segment_segment_distance",
    "segment_sphere_clearance",
    "segment_sphere_contact",
    "segment_sphere_min",
    "sphere_clearance_batch",
    "sphere_contact_batch",
    "sphere_sdf_batch",
]
