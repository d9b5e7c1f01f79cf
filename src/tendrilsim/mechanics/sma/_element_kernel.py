"""The SMA force element's law (:meth:`SMAElement._stress_and_memory`) as compiled kernels.

A robot's statics hinge evaluates the springs' force law many times per control step (every
spring torque of its contact solve); as NumPy array operations on the ``(n, H, 2)`` springs
that is some fifteen small array operations of a few microseconds each. These kernels run the
same law element by element: the same IEEE-754 operations in the same order as
:meth:`SMAElement._stress_numpy` (the NumPy formulation, kept as the reference and as the path
of a process that interprets its kernels), so that the results are the same to the last bit.
``np.clip`` and ``np.maximum`` are transcribed as NumPy computes them
(``min(max(x, lo), hi)`` with ``max(a, b) = a if a > b or a is NaN else b``), signed zeros
included. ``tests/test_sma_element.py`` checks the kernels against the NumPy formulation on
seeded random inputs.

The element's constants come as one table ``C`` of shape ``(8, N)`` (rows :data:`ROWS`), the
inputs as flat arrays of length ``N``.
"""

from __future__ import annotations

from typing import Any

from tendrilsim._jit import njit

__all__ = [
    "ROWS",
    "force_kernel",
    "hinge_torque",
    "memory_force_kernel",
    "memory_kernel",
    "pair_step_kernel",
    "pair_torque_kernel",
    "stress_kernel",
]

#: rows of the constants table, in this order
ROWS = (
    "trained_length",
    "strain_per_length",
    "modulus_austenite",
    "modulus_martensite",
    "strain_limit",
    "detwin_start",
    "detwin_finish",
    "force_per_stress",
)
_L0, _SPL, _MA, _MM, _EL, _SS, _SF, _FPS = range(8)


@njit(cache=True, error_model="numpy")
def _max(a: float, b: float) -> float:
    """``np.maximum(a, b)`` of two floats (NaN in ``a`` propagates; ``b`` on a tie)."""
    if a != a or a > b:
        return a
    return b


@njit(cache=True, error_model="numpy")
def _min(a: float, b: float) -> float:
    """``np.minimum(a, b)`` of two floats (NaN in ``a`` propagates; ``b`` on a tie)."""
    if a != a or a < b:
        return a
    return b


@njit(cache=True, error_model="numpy")
def _law(C: Any, k: int, L: float, x: float, m0: float, tension_only: bool) -> tuple[float, float]:
    """(stress, memory) of element ``k`` loaded to length ``L`` at martensite fraction ``x``
    (already clipped to [0, 1]) from the memory ``m0``: ``_stress_numpy`` of one element."""
    e = (L - C[_L0, k]) * C[_SPL, k]
    MA = C[_MA, k]
    M = MA + x * (C[_MM, k] - MA)
    e_L = C[_EL, k]
    s_s = C[_SS, k]
    cap = e_L * x
    m0 = _min(_max(m0, -cap), cap)
    s_trial = M * (e - m0)
    sgn = 1.0 if s_trial >= 0.0 else -1.0
    width = C[_SF, k] - s_s
    h = e_L * x / width if x > 0.0 else 0.0
    b = 0.0 if sgn * m0 >= 0.0 else m0
    ae = sgn * (e - b)
    s_line = M * (ae + h * s_s) / (1.0 + M * h)
    et_line = b + sgn * h * (s_line - s_s)
    et_line = _min(_max(et_line, -cap), cap)
    grow = (sgn * et_line > sgn * m0) and (x > 0.0) and (s_line > s_s)
    if tension_only:
        grow = grow and sgn > 0.0
    m = et_line if grow else m0
    s = M * (e - m)
    if tension_only:
        s = _max(s, 0.0)
    return s, m


@njit(cache=True, error_model="numpy")
def stress_kernel(
    C: Any, L: Any, xi: Any, m0: Any, tension_only: bool, s_out: Any, m_out: Any
) -> None:
    """Stress (``s_out``, Pa, element measure) and memory (``m_out``) after loading every
    element ``k`` to ``L[k]`` from ``m0[k]`` at the martensite fraction ``xi[k]``."""
    for k in range(L.shape[0]):
        s, m = _law(C, k, L[k], _min(_max(xi[k], 0.0), 1.0), m0[k], tension_only)
        s_out[k] = s
        m_out[k] = m


@njit(cache=True, error_model="numpy")
def force_kernel(C: Any, L: Any, xi: Any, m0: Any, tension_only: bool, out: Any) -> None:
    """Axial force (``out``, N): the stress of :func:`stress_kernel` times ``force_per_stress``."""
    for k in range(L.shape[0]):
        s, _ = _law(C, k, L[k], _min(_max(xi[k], 0.0), 1.0), m0[k], tension_only)
        out[k] = s * C[_FPS, k]


@njit(cache=True, error_model="numpy")
def memory_kernel(
    C: Any, L: Any, xi: Any, xi_before: Any, m: Any, tension_only: bool, out: Any
) -> None:
    """:meth:`SMAElement.update_memory` of every element: the memory scaled by
    ``xi / xi_before`` where martensite turned into austenite, then the law's memory."""
    for k in range(L.shape[0]):
        x = _min(_max(xi[k], 0.0), 1.0)
        x0 = _min(_max(xi_before[k], 0.0), 1.0)
        ratio = x / x0 if (x < x0 and x0 > 0.0) else 1.0
        _, mk = _law(C, k, L[k], _min(_max(x, 0.0), 1.0), m[k] * ratio, tension_only)
        out[k] = mk


@njit(cache=True, error_model="numpy")
def hinge_torque(
    C: Any, k: int, theta: float, mounted: Any, arm: float, xi: Any, m0: Any, tension_only: bool
) -> float:
    """Net torque ``a (F_0 - F_1)`` (N m) of hinge ``k``'s antagonistic pair at angle ``theta``
    with lever arm ``arm``: springs ``2 k`` (pulling toward +, length ``L_m - a theta``) and
    ``2 k + 1`` (toward -, ``L_m + a theta``), of the constants ``C[:, 2 k + p]``, mounted
    lengths ``mounted``, fractions ``xi`` and memories ``m0`` at ``2 k + p`` (flat arrays).

    The operations of ``SpringSet.torque`` (``mounted - (sign a) theta``, the force law, then
    ``a (F_0 - F_1)``) in their order. Callable from other compiled kernels (with the
    element's :attr:`~SMAElement._table` reshaped to ``(8, 2 P)`` for ``P`` hinges).
    """
    i = 2 * k
    j = i + 1
    s0, _ = _law(C, i, mounted[i] - (1.0 * arm) * theta, _min(_max(xi[i], 0.0), 1.0), m0[i],
                 tension_only)  # fmt: skip
    s1, _ = _law(C, j, mounted[j] - (-1.0 * arm) * theta, _min(_max(xi[j], 0.0), 1.0), m0[j],
                 tension_only)  # fmt: skip
    return arm * (s0 * C[_FPS, i] - s1 * C[_FPS, j])


@njit(cache=True, error_model="numpy")
def pair_torque_kernel(
    C: Any, theta: Any, mounted: Any, arm: Any, xi: Any, m0: Any, tension_only: bool, out: Any
) -> None:
    """:func:`hinge_torque` of every hinge ``k`` (``out``, N m, at the angles ``theta[k]``
    with the lever arms ``arm[k]``)."""
    for k in range(theta.shape[0]):
        out[k] = hinge_torque(C, k, theta[k], mounted, arm[k], xi, m0, tension_only)


@njit(cache=True, error_model="numpy")
def memory_force_kernel(
    C: Any, L: Any, xi: Any, xi_before: Any, m: Any, tension_only: bool, m_out: Any, f_out: Any
) -> None:
    """:func:`memory_kernel` (into ``m_out``) and then :func:`force_kernel` at the new memory
    (into ``f_out``, N), in one pass: a step's memory and the force it leaves."""
    for k in range(L.shape[0]):
        x = _min(_max(xi[k], 0.0), 1.0)
        x0 = _min(_max(xi_before[k], 0.0), 1.0)
        ratio = x / x0 if (x < x0 and x0 > 0.0) else 1.0
        _, mk = _law(C, k, L[k], _min(_max(x, 0.0), 1.0), m[k] * ratio, tension_only)
        m_out[k] = mk
        s, _ = _law(C, k, L[k], x, mk, tension_only)
        f_out[k] = s * C[_FPS, k]


@njit(cache=True, error_model="numpy")
def pair_step_kernel(
    C: Any, theta: Any, mounted: Any, arm: Any, xi: Any, xi_before: Any, m: Any,
    tension_only: bool, equivalent: float, m_out: Any, f_out: Any, stress_out: Any,
) -> None:  # fmt: skip
    """The end of a robot's control step for every spring of antagonistic pairs: at the lengths
    ``L_m -+ a theta`` (hinge ``k``'s springs ``2 k``, ``2 k + 1``, as :func:`hinge_torque`),
    the memory (``m_out``) and force (``f_out``, N) of :func:`memory_force_kernel`, and the
    equivalent tensile stress of the tension (``stress_out``, Pa): ``equivalent
    |max(F, 0)| / force_per_stress``, as ``SMAElement.equivalent_stress(np.maximum(F, 0))``."""
    for k in range(theta.shape[0]):
        a = arm[k]
        t = theta[k]
        for p in range(2):
            i = 2 * k + p
            sgn = 1.0 if p == 0 else -1.0
            L = mounted[i] - (sgn * a) * t
            x = _min(_max(xi[i], 0.0), 1.0)
            x0 = _min(_max(xi_before[i], 0.0), 1.0)
            ratio = x / x0 if (x < x0 and x0 > 0.0) else 1.0
            _, mk = _law(C, i, L, _min(_max(x, 0.0), 1.0), m[i] * ratio, tension_only)
            m_out[i] = mk
            s, _ = _law(C, i, L, x, mk, tension_only)
            F = s * C[_FPS, i]
            f_out[i] = F
            stress_out[i] = equivalent * abs(_max(F, 0.0)) / C[_FPS, i]
