"""How two bodies' Coulomb coefficients make the coefficient of their contact.

Each body (a support, an obstacle, each module of the robot's chain) carries its own friction
coefficient; a contact between two of them uses one coefficient, combined by Drake's rule
(``drake::multibody::CalcContactFrictionFromSurfaceProperties``). The table's ``friction`` is
already its contact's coefficient with the chain and is not combined:

.. math::

    \\mu = \\frac{2 \\mu_a \\mu_b}{\\mu_a + \\mu_b}

(0 where both are 0).

The rule is symmetric, gives ``mu`` back for two equal coefficients, and is 0 where either body
is frictionless (a frictionless body slides on anything). It lies between the smaller coefficient
and twice it, so the slipperier body dominates, as it does in practice. The statics and the
MuJoCo engine (its explicit ``<pair>`` friction) use this one rule.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from tendrilsim._validation import check_nonnegative
from tendrilsim.limits import DEFAULT_FRICTION
from tendrilsim.mechanics._common import FloatOrArray, scalar_or_array

__all__ = ["DEFAULT_FRICTION", "combine_friction"]


def combine_friction(mu_a: ArrayLike, mu_b: ArrayLike) -> FloatOrArray:
    """Coulomb coefficient of a contact between bodies of coefficients ``mu_a`` and ``mu_b``.

    Drake's rule ``2 mu_a mu_b / (mu_a + mu_b)``, 0 where both are 0.

    Parameters
    ----------
    mu_a, mu_b : array-like
        Coefficients ``>= 0`` of the two bodies (dimensionless), broadcast together.

    Returns
    -------
    mu : float or ndarray
        The contact's coefficient, dimensionless, the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        If a coefficient is negative or not finite.

    Examples
    --------
    >>> combine_friction(0.5, 0.5)
    0.5
    >>> round(combine_friction(0.2, 0.6), 12)
    0.3
    """
    a = check_nonnegative(mu_a, "mu_a")
    b = check_nonnegative(mu_b, "mu_b")
    s = a + b
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = np.where(s > 0.0, 2.0 * a * b / np.where(s > 0.0, s, 1.0), 0.0)
    return scalar_or_array(np.asarray(mu, dtype=np.float64))
