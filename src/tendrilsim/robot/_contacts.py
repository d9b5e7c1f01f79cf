"""Contact forces per module from an engine's contacts (:class:`~tendrilsim.robot.engines.
ContactForce`): the histories a robot result records and the summary's numbers about them.

Per module and sample: the sum of the normal forces on its two links (N), the magnitude of the
summed friction force (N), the total contact force vector (N), the normal-force-weighted mean
contact point (m; NaN where nothing touches) and whether any of its contacts slides. Per element
(basal, upper) and sample: the total contact force and its moment about the world origin, from
which the contacts' torque about any hinge follows exactly (``a . sum_e (M_e - p x F_e)`` over
the elements the hinge turns).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["CONTACT_ARRAYS", "contact_summary", "module_contacts"]

#: the result's contact arrays, with their units
CONTACT_ARRAYS = {
    "contact_friction": "N (magnitude of the summed friction force on the module)",
    "contact_vector": "N (total contact force on the module, world frame)",
    "contact_point": "m (normal-force-weighted mean contact point; NaN: no contact)",
    "contact_slipping": "bool (a contact of the module slides)",
    "contact_element_force": "N (total contact force on each element, basal 2 j, upper 2 j + 1, "
    "world frame)",
    "contact_element_moment": "N m (moment of those forces about the world origin, world frame)",
}


def module_contacts(contacts: Sequence[Any], n: int) -> dict[str, NDArray[Any]]:
    """One sample of the contact arrays from a list of contacts: shapes (n,), (n, 3) and, per
    element, (2 n, 3).

    ``contact_force`` is the sum of the normal forces on each module (the result's array of
    that name), the others those of :data:`CONTACT_ARRAYS`."""
    normal = np.zeros(n)
    force = np.zeros((n, 3))
    fric = np.zeros((n, 3))
    moment = np.zeros((n, 3))
    slip = np.zeros(n, dtype=bool)
    e_force = np.zeros((2 * n, 3))
    e_moment = np.zeros((2 * n, 3))
    if contacts:
        j = np.array([int(c.module) for c in contacts], dtype=np.int64)
        e = 2 * j + np.array([c.element == "upper" for c in contacts], dtype=np.int64)
        fn = np.array([float(c.normal_force) for c in contacts])
        f_t = np.array([np.asarray(c.friction, dtype=float) for c in contacts]).reshape(-1, 3)
        nv = np.array([np.asarray(c.normal, dtype=float) for c in contacts]).reshape(-1, 3)
        pt = np.array([np.asarray(c.point, dtype=float) for c in contacts]).reshape(-1, 3)
        fv = fn[:, None] * nv + f_t
        np.add.at(normal, j, fn)
        np.add.at(fric, j, f_t)
        np.add.at(force, j, fv)
        np.add.at(moment, j, fn[:, None] * pt)
        np.logical_or.at(slip, j, np.array([bool(c.slipping) for c in contacts]))
        np.add.at(e_force, e, fv)
        np.add.at(e_moment, e, np.cross(pt, fv))
    point = np.full((n, 3), np.nan)
    on = normal > 0
    point[on] = moment[on] / normal[on, None]
    return {
        "contact_force": normal,
        "contact_friction": np.linalg.norm(fric, axis=1),
        "contact_vector": force,
        "contact_point": point,
        "contact_slipping": slip,
        "contact_element_force": e_force,
        "contact_element_moment": e_moment,
    }


def contact_summary(
    time: NDArray[np.float64], normal: NDArray[np.float64], slipping: NDArray[np.bool_]
) -> dict[str, Any]:
    """The summary's ``contacts``: peak normal force (N, which module, when), whether any contact
    slipped, which modules did and when the first slip was (s)."""
    if normal.size == 0 or not np.any(normal > 0):
        return {"peak_normal_force": 0.0, "peak_module": None, "peak_time": None,
                "slipped": False, "slipping_modules": [], "first_slip_time": None}  # fmt: skip
    k, j = np.unravel_index(int(np.argmax(normal)), normal.shape)
    slips = np.nonzero(np.any(slipping, axis=0))[0]
    first = np.nonzero(np.any(slipping, axis=1))[0]
    return {
        "peak_normal_force": float(normal[k, j]),
        "peak_module": int(j),
        "peak_time": float(time[k]),
        "slipped": bool(slips.size),
        "slipping_modules": [int(v) for v in slips],
        "first_slip_time": float(time[first[0]]) if first.size else None,
    }
