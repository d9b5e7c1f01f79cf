"""The per-module sums of :func:`tendrilsim.robot._contacts.module_contacts` as one compiled
kernel.

The statics hinge reports some thirty contacts every control step; summing them per module and
element with ``np.add.at`` (seven calls, a cross product, a few reshapes) cost about 0.2 ms a
step. This kernel makes the same sums in the same order (contact after contact, each into its
module's or element's row, from zero), with the same operations: ``f = f_n n + f_t``,
``M = p x f`` as ``np.cross`` computes it (``a_1 b_2 - a_2 b_1``, ...), and the mean point
``sum f_n p / sum f_n``. ``tests/test_robot.py`` checks it against the NumPy formulation
(``_contacts._sums_numpy``) bit for bit.
"""

from __future__ import annotations

import math
from typing import Any

from tendrilsim._jit import njit

__all__ = ["contact_sums"]


@njit(cache=True, error_model="numpy")
def contact_sums(
    j: Any, upper: Any, fn: Any, vec: Any, slipping: Any,
    normal: Any, fric: Any, force: Any, point: Any, slip: Any, e_force: Any, e_moment: Any,
) -> None:  # fmt: skip
    """Sum ``K`` contacts into the (zeroed) per-module and per-element arrays.

    Parameters
    ----------
    j, upper, fn, slipping : ndarray (K,)
        Module, whether on the upper element, normal force (N), sliding, of each contact.
    vec : ndarray (3, K, 3)
        Friction force (N), unit normal and point (m) of each contact, world frame.
    normal, slip : ndarray (n,)
        Out: summed normal force, any contact sliding.
    fric, force, point : ndarray (n, 3)
        Out: summed friction force, summed contact force, normal-force-weighted mean point
        (NaN where the module has no normal force).
    e_force, e_moment : ndarray (2 n, 3)
        Out: summed force and moment about the origin per element (basal ``2 j``, upper
        ``2 j + 1``).
    """
    n = normal.shape[0]
    moment = point  # the sum of f_n p, divided at the end
    for k in range(j.shape[0]):
        m = j[k]
        e = 2 * m + (1 if upper[k] else 0)
        f_n = fn[k]
        normal[m] += f_n
        f0 = f_n * vec[1, k, 0] + vec[0, k, 0]
        f1 = f_n * vec[1, k, 1] + vec[0, k, 1]
        f2 = f_n * vec[1, k, 2] + vec[0, k, 2]
        p0, p1, p2 = vec[2, k, 0], vec[2, k, 1], vec[2, k, 2]
        for c in range(3):
            fric[m, c] += vec[0, k, c]
            moment[m, c] += f_n * vec[2, k, c]
        force[m, 0] += f0
        force[m, 1] += f1
        force[m, 2] += f2
        if slipping[k]:
            slip[m] = True
        e_force[e, 0] += f0
        e_force[e, 1] += f1
        e_force[e, 2] += f2
        e_moment[e, 0] += p1 * f2 - p2 * f1
        e_moment[e, 1] += p2 * f0 - p0 * f2
        e_moment[e, 2] += p0 * f1 - p1 * f0
    for m in range(n):
        if normal[m] > 0:
            for c in range(3):
                point[m, c] = moment[m, c] / normal[m]
        else:
            for c in range(3):
                point[m, c] = math.nan
