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
    that name), the others those of :data:`CONTACT_ARRAYS`. The sums are one compiled kernel
    (:mod:`tendrilsim.robot._contacts_kernel`), or, where the process interprets its kernels,
    NumPy's ``add.at`` (:func:`_sums_numpy`): the same numbers.
    """
    normal = np.zeros(n)
    fric = np.zeros((n, 3))
    force = np.zeros((n, 3))
    point = np.zeros((n, 3))
    slip = np.zeros(n, dtype=bool)
    e_force = np.zeros((2 * n, 3))
    e_moment = np.zeros((2 * n, 3))
    out = (normal, fric, force, point, slip, e_force, e_moment)
    if not contacts:
        point[:] = np.nan
    else:
        K = len(contacts)
        j = np.array([c.module for c in contacts], dtype=np.int64)
        upper = np.array([c.element == "upper" for c in contacts], dtype=bool)
        fn = np.array([c.normal_force for c in contacts], dtype=np.float64)
        slipping = np.array([c.slipping for c in contacts], dtype=bool)
        vec = np.concatenate(
            [c.friction for c in contacts] + [c.normal for c in contacts]
            + [c.point for c in contacts], dtype=np.float64,
        ).reshape(3, K, 3)  # fmt: skip
        kernel = _kernel()
        if kernel is None:
            _sums_numpy(j, upper, fn, vec, slipping, *out)
        else:
            kernel(j, upper, fn, vec, slipping, *out)
    return {
        "contact_force": normal,
        "contact_friction": np.linalg.norm(fric, axis=1),
        "contact_vector": force,
        "contact_point": point,
        "contact_slipping": slip,
        "contact_element_force": e_force,
        "contact_element_moment": e_moment,
    }


_KERNEL: list[Any] = []


def _kernel() -> Any:
    """:func:`tendrilsim.robot._contacts_kernel.contact_sums`, or None where the kernels are
    interpreted (imported on first use: the JIT mode is decided then)."""
    if not _KERNEL:
        from tendrilsim import _jit

        if _jit.interpreting():
            _KERNEL.append(None)
        else:
            from tendrilsim.robot._contacts_kernel import contact_sums

            _KERNEL.append(contact_sums)
    return _KERNEL[0]


def _sums_numpy(
    j: NDArray[np.int64], upper: NDArray[np.bool_], fn: NDArray[np.float64],
    vec: NDArray[np.float64], slipping: NDArray[np.bool_], normal: NDArray[np.float64],
    fric: NDArray[np.float64], force: NDArray[np.float64], point: NDArray[np.float64],
    slip: NDArray[np.bool_], e_force: NDArray[np.float64], e_moment: NDArray[np.float64],
) -> None:  # fmt: skip
    """:func:`~tendrilsim.robot._contacts_kernel.contact_sums` with ``np.add.at`` (the
    kernel's reference): the same arguments, the outputs zeroed on entry."""
    f_t, nv, pt = vec
    e = 2 * j + upper.astype(np.int64)
    fv = fn[:, None] * nv + f_t
    moment = np.zeros_like(point)
    np.add.at(normal, j, fn)
    np.add.at(fric, j, f_t)
    np.add.at(force, j, fv)
    np.add.at(moment, j, fn[:, None] * pt)
    np.logical_or.at(slip, j, slipping)
    np.add.at(e_force, e, fv)
    np.add.at(e_moment, e, np.cross(pt, fv))
    point[:] = np.nan
    on = normal > 0
    point[on] = moment[on] / normal[on, None]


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
