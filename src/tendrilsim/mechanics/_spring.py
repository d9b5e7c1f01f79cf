"""Helical springs: the free-coiling (FC) part of a tendril as a coiled spring (paper §2, §3.4).

The FC part of length ``l0`` (stem to first contact) coils into a helical spring of mean coil
diameter ``D`` and wire (tendril) diameter ``d_t``. The paper's relations, with its misprints
corrected (see ``docs/design.md``):

.. math::

    K = \\frac{G d_t^4}{8 D^3 n_c}                       \\quad (1) \\qquad
    n_c = \\frac{l_0}{\\pi D}, \\qquad
    K = \\frac{G \\pi d_t^4}{8 D^2 l_0}                   \\quad (2) \\qquad
    l_1 = c_1 n_c d_t                                   \\quad (10)

``K`` is the axial stiffness in N/m, ``l1`` the length of the closed (coiled) spring, ``c1 >= 1``
the packing coefficient (1: coils touching).

Pull force over the stroke (documented model): the coiled spring is the memorised, unloaded shape,
so at an end-to-end distance ``s`` it pulls with ``F = K (s - l1)`` for ``s >= l1`` and 0 below.
This is the linear helical-spring law; it holds while the helix pitch angle stays small. For a
wire of length ``l0`` stretched to ``s`` the pitch angle is ``asin(s / l0)`` (a uniform helix);
:class:`SpringDesign` reports it along the force curve so that a designer sees where the linear
law stops being trustworthy (a common rule of thumb is below about 15 deg).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._validation import check_finite, check_nonnegative
from tendrilsim.mechanics._common import FloatOrArray, positive, scalar_or_array

__all__ = [
    "SPRING_INDEX_RANGE",
    "SpringDesign",
    "SpringIndexWarning",
    "coiled_length",
    "coils_from_length",
    "design_spring",
    "helix_pitch_angle",
    "spring_force",
    "spring_force_limit",
    "spring_index",
    "spring_shear_stress",
    "spring_stiffness",
    "spring_stiffness_from_length",
]

#: The usual range of the spring index ``D / d_t`` (Shigley's machine design: 4 to 12). Springs
#: below it are hard to wind and highly stressed on the inside of the coil; above it they buckle
#: and tangle.
SPRING_INDEX_RANGE: tuple[float, float] = (4.0, 12.0)


class SpringIndexWarning(UserWarning):
    """The spring index ``D / d_t`` lies outside :data:`SPRING_INDEX_RANGE`."""


def spring_stiffness(
    shear_modulus: ArrayLike, wire_diameter: ArrayLike, coil_diameter: ArrayLike, coils: ArrayLike
) -> FloatOrArray:
    """Axial stiffness of a helical spring, Eq. (1): ``K = G d_t^4 / (8 D^3 n_c)``.

    Parameters
    ----------
    shear_modulus : array-like, Pa
        Shear modulus ``G`` of the wire material, > 0.
    wire_diameter : array-like, m
        Wire diameter ``d_t`` (the paper prints ``d_i``), > 0.
    coil_diameter : array-like, m
        Mean coil diameter ``D``, > 0.
    coils : array-like
        Number of active coils ``n_c``, > 0 (need not be an integer).

    Returns
    -------
    K : float or ndarray, N/m
        Broadcast shape of the inputs.
    """
    G = positive(shear_modulus, "shear_modulus")
    d = positive(wire_diameter, "wire_diameter")
    D = positive(coil_diameter, "coil_diameter")
    n = positive(coils, "coils")
    return scalar_or_array(G * d**4 / (8.0 * D**3 * n))


def spring_stiffness_from_length(
    shear_modulus: ArrayLike,
    wire_diameter: ArrayLike,
    coil_diameter: ArrayLike,
    free_length: ArrayLike,
) -> FloatOrArray:
    """Stiffness of a spring wound from a wire of given length, Eq. (2).

    ``K = G pi d_t^4 / (8 D^2 l0)``: Eq. (1) with ``n_c = l0 / (pi D)``.

    Parameters
    ----------
    shear_modulus : array-like, Pa
        Shear modulus ``G``, > 0.
    wire_diameter : array-like, m
        Wire diameter ``d_t``, > 0.
    coil_diameter : array-like, m
        Mean coil diameter ``D``, > 0.
    free_length : array-like, m
        Length ``l0`` of the wire (the FC part of the tendril), > 0.

    Returns
    -------
    K : float or ndarray, N/m
    """
    G = positive(shear_modulus, "shear_modulus")
    d = positive(wire_diameter, "wire_diameter")
    D = positive(coil_diameter, "coil_diameter")
    l0 = positive(free_length, "free_length")
    return scalar_or_array(G * math.pi * d**4 / (8.0 * D**2 * l0))


def coils_from_length(free_length: ArrayLike, coil_diameter: ArrayLike) -> FloatOrArray:
    """Number of coils a wire of length ``l0`` makes at mean diameter ``D``: ``l0 / (pi D)``.

    Parameters
    ----------
    free_length : array-like, m
        Wire length ``l0``, > 0.
    coil_diameter : array-like, m
        Mean coil diameter ``D``, > 0.

    Returns
    -------
    n_c : float or ndarray
    """
    l0 = positive(free_length, "free_length")
    D = positive(coil_diameter, "coil_diameter")
    return scalar_or_array(l0 / (math.pi * D))


def spring_index(
    coil_diameter: ArrayLike, wire_diameter: ArrayLike, *, warn: bool = True
) -> FloatOrArray:
    """Spring index ``C = D / d_t``; warns when it lies outside :data:`SPRING_INDEX_RANGE`.

    Parameters
    ----------
    coil_diameter : array-like, m
        Mean coil diameter ``D``, > 0.
    wire_diameter : array-like, m
        Wire diameter ``d_t``, > 0.
    warn : bool
        Issue a :class:`SpringIndexWarning` if any index lies outside 4-12.

    Returns
    -------
    C : float or ndarray
    """
    D = positive(coil_diameter, "coil_diameter")
    d = positive(wire_diameter, "wire_diameter")
    C = D / d
    lo, hi = SPRING_INDEX_RANGE
    if warn and np.any((lo > C) | (hi < C)):
        shown = f"{float(C):.3g}" if C.ndim == 0 else f"between {C.min():.3g} and {C.max():.3g}"
        warnings.warn(
            f"spring index D/d_t = {shown} is outside the usual range {lo:g}-{hi:g} "
            "(below: hard to wind and highly stressed; above: prone to buckling and tangling)",
            SpringIndexWarning,
            stacklevel=2,
        )
    return scalar_or_array(C)


def coiled_length(
    coils: ArrayLike, wire_diameter: ArrayLike, packing: ArrayLike = 1.0
) -> FloatOrArray:
    """Length of the closed, coiled spring, Eq. (10): ``l1 = c1 n_c d_t``.

    Parameters
    ----------
    coils : array-like
        Number of coils ``n_c`` (for a tendril, ``l0 / (pi D)``: see :func:`coils_from_length`),
        > 0.
    wire_diameter : array-like, m
        Wire diameter ``d_t``, > 0.
    packing : array-like
        Packing coefficient ``c1 >= 1`` (1: coils touching; larger: gaps between coils).

    Returns
    -------
    l1 : float or ndarray, m
    """
    n = positive(coils, "coils")
    d = positive(wire_diameter, "wire_diameter")
    c1 = check_finite(packing, "packing")
    if np.any(c1 < 1.0):
        raise ValueError(
            f"packing must be >= 1 (1 = touching coils; coils cannot overlap), got {packing!r}"
        )
    return scalar_or_array(c1 * n * d)


def spring_force(stiffness: ArrayLike, length: ArrayLike, closed_length: ArrayLike) -> FloatOrArray:
    """Pull force of a spring whose unloaded (memorised) length is its closed length.

    ``F = K max(s - l1, 0)``: the spring only pulls, and only while stretched beyond ``l1``.

    Parameters
    ----------
    stiffness : array-like, N/m
        ``K`` >= 0.
    length : array-like, m
        Current end-to-end distance ``s`` >= 0.
    closed_length : array-like, m
        Closed length ``l1`` >= 0 (Eq. 10).

    Returns
    -------
    F : float or ndarray, N
        Tension (>= 0) in the broadcast shape of the inputs.
    """
    K = check_nonnegative(stiffness, "stiffness")
    s = check_nonnegative(length, "length")
    l1 = check_nonnegative(closed_length, "closed_length")
    return scalar_or_array(K * np.maximum(s - l1, 0.0))


def spring_shear_stress(
    force: ArrayLike, coil_diameter: ArrayLike, wire_diameter: ArrayLike, *, wahl: bool = True
) -> FloatOrArray:
    """Largest shear stress in the wire, ``tau = K_W 8 F D / (pi d_t^3)``.

    Parameters
    ----------
    force : array-like, N
        Axial force ``F`` >= 0.
    coil_diameter, wire_diameter : array-like, m
        ``D`` and ``d_t``, > 0.
    wahl : bool
        Include the Wahl factor ``K_W = (4C - 1)/(4C - 4) + 0.615/C`` (curvature and direct shear,
        ``C = D / d_t``); without it, the torsion-only stress.

    Returns
    -------
    tau : float or ndarray, Pa
    """
    F = check_nonnegative(force, "force")
    D = positive(coil_diameter, "coil_diameter")
    d = positive(wire_diameter, "wire_diameter")
    tau = 8.0 * F * D / (math.pi * d**3)
    if wahl:
        C = D / d
        if np.any(C <= 1.0):
            raise ValueError(
                f"coil_diameter must exceed wire_diameter for the Wahl factor, got D/d_t = {C}"
            )
        tau = tau * ((4.0 * C - 1.0) / (4.0 * C - 4.0) + 0.615 / C)
    return scalar_or_array(tau)


def spring_force_limit(
    coil_diameter: ArrayLike,
    wire_diameter: ArrayLike,
    shear_stress: ArrayLike,
    *,
    wahl: bool = True,
) -> FloatOrArray:
    """Largest axial force of a helical spring whose wire may carry ``shear_stress``.

    The inverse of :func:`spring_shear_stress`: ``F_max = pi d_t^3 tau / (8 D K_W)``, with the
    Wahl factor ``K_W = (4C - 1)/(4C - 4) + 0.615/C``, ``C = D / d_t``. Beyond it the linear law
    ``F = K x`` no longer holds: the wire yields (or, for an SMA, stops recovering).

    Parameters
    ----------
    coil_diameter, wire_diameter : array-like, m
        ``D`` and ``d_t``, > 0 (``D > d_t`` with the Wahl factor).
    shear_stress : array-like, Pa
        The allowed shear stress ``tau`` > 0.
    wahl : bool
        Include the Wahl factor.

    Returns
    -------
    force : float or ndarray, N

    Examples
    --------
    The issue's check: d_t = 1.5 mm, D = 5 mm, tau = 1 GPa without the Wahl factor, 265 N:

    >>> round(float(spring_force_limit(5e-3, 1.5e-3, 1e9, wahl=False)), 1)
    265.1
    """
    D = positive(coil_diameter, "coil_diameter")
    d = positive(wire_diameter, "wire_diameter")
    tau = positive(shear_stress, "shear_stress")
    F = math.pi * d**3 * tau / (8.0 * D)
    if wahl:
        C = D / d
        if np.any(C <= 1.0):
            raise ValueError(
                f"coil_diameter must exceed wire_diameter for the Wahl factor, got D/d_t = {C}"
            )
        F = F / ((4.0 * C - 1.0) / (4.0 * C - 4.0) + 0.615 / C)
    return scalar_or_array(F)


def helix_pitch_angle(end_to_end: ArrayLike, free_length: ArrayLike) -> FloatOrArray:
    """Pitch angle of a uniform helix wound from a wire of length ``l0`` spanning ``s``.

    ``alpha = asin(s / l0)``: 0 for a flat coil, ``pi/2`` for the straight wire.

    Parameters
    ----------
    end_to_end : array-like, m
        End-to-end distance ``s``, ``0 <= s <= l0``.
    free_length : array-like, m
        Wire length ``l0`` > 0.

    Returns
    -------
    alpha : float or ndarray, rad
    """
    s = check_nonnegative(end_to_end, "end_to_end")
    l0 = positive(free_length, "free_length")
    if np.any(s > l0 * (1.0 + 1e-12)):
        raise ValueError(f"end_to_end must be <= free_length {free_length!r}, got {end_to_end!r}")
    return scalar_or_array(np.arcsin(np.minimum(s / l0, 1.0)))


@dataclass(frozen=True)
class SpringDesign:
    """A free-coiling spring: the paper's Eq. (1), (2) and (10) for one set of inputs.

    All quantities in SI. Build it with :func:`design_spring`.

    Attributes
    ----------
    shear_modulus : float, Pa
    wire_diameter : float, m
    coil_diameter : float, m
    free_length : float, m
        Wire length ``l0`` (= ``n_c pi D``).
    coils : float
        ``n_c``.
    packing : float
        ``c1``.
    stiffness : float, N/m
        ``K`` (Eq. 1 = Eq. 2).
    spring_index : float
        ``D / d_t``.
    coiled_length : float, m
        ``l1`` (Eq. 10).
    pull_distance : float, m
        ``l0 - l1``: how far the spring pulls the stem when the FC part starts straight.
    """

    shear_modulus: float
    wire_diameter: float
    coil_diameter: float
    free_length: float
    coils: float
    packing: float
    stiffness: float
    spring_index: float
    coiled_length: float
    pull_distance: float

    @property
    def force_at_free_length(self) -> float:
        """Pull force (N) when the pull starts: the spring, closed at ``l1``, stretched to ``l0``
        (``K (l0 - l1)``)."""
        return self.stiffness * self.pull_distance

    def force_at(self, length: ArrayLike) -> FloatOrArray:
        """Pull force ``K max(s - l1, 0)`` in N at end-to-end distance ``length`` (m)."""
        return spring_force(self.stiffness, length, self.coiled_length)

    def force_curve(self, n: int = 51) -> dict[str, NDArray[np.float64]]:
        """Force over the stroke from ``l0`` (straight) down to ``l1`` (closed).

        Parameters
        ----------
        n : int
            Number of points, >= 2.

        Returns
        -------
        curve : dict of ndarray, each shape (n,)
            ``length`` (m, decreasing from ``l0`` to ``l1``), ``pulled`` (m, ``l0 - length``),
            ``force`` (N) and ``pitch_angle`` (rad, :func:`helix_pitch_angle`).
        """
        if n < 2:
            raise ValueError(f"n must be >= 2, got {n}")
        s = np.linspace(self.free_length, self.coiled_length, n)
        return {
            "length": s,
            "pulled": self.free_length - s,
            "force": np.asarray(self.force_at(s), dtype=np.float64),
            "pitch_angle": np.asarray(helix_pitch_angle(s, self.free_length), dtype=np.float64),
        }

    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict of floats (SI), for JSON."""
        return asdict(self)


def design_spring(
    shear_modulus: float,
    wire_diameter: float,
    coil_diameter: float,
    *,
    free_length: float | None = None,
    coils: float | None = None,
    packing: float = 1.0,
    warn: bool = True,
) -> SpringDesign:
    """Design the free-coiling spring from the wire and coil; give ``free_length`` or ``coils``.

    Parameters
    ----------
    shear_modulus : float, Pa
        ``G`` > 0.
    wire_diameter : float, m
        ``d_t`` > 0.
    coil_diameter : float, m
        Mean coil diameter ``D`` > ``d_t``.
    free_length : float, m, optional
        Wire length ``l0``; ``n_c = l0 / (pi D)``.
    coils : float, optional
        Number of coils ``n_c``; ``l0 = n_c pi D``.
    packing : float
        ``c1 >= 1`` of Eq. (10).
    warn : bool
        Warn (:class:`SpringIndexWarning`) if ``D / d_t`` is outside 4-12.

    Returns
    -------
    SpringDesign

    Raises
    ------
    ValueError
        If neither or both of ``free_length`` and ``coils`` are given, if any value is not
        positive, or if the coil diameter does not exceed the wire diameter.
    """
    if (free_length is None) == (coils is None):
        raise ValueError("give exactly one of free_length (l0, m) and coils (n_c)")
    G = float(positive(shear_modulus, "shear_modulus"))
    d = float(positive(wire_diameter, "wire_diameter"))
    D = float(positive(coil_diameter, "coil_diameter"))
    if D <= d:
        raise ValueError(
            f"coil_diameter (mean, {D:g} m) must exceed wire_diameter ({d:g} m): "
            "the coil would close on itself"
        )
    if free_length is not None:
        l0 = float(positive(free_length, "free_length"))
        n = float(coils_from_length(l0, D))
    else:
        n = float(positive(coils, "coils"))
        l0 = n * math.pi * D
    C = float(spring_index(D, d, warn=warn))
    l1 = float(coiled_length(n, d, packing))
    if l1 > l0:
        raise ValueError(
            f"coiled length l1 = c1 n_c d_t = {l1:g} m exceeds the wire length l0 = {l0:g} m; "
            "the coil diameter is too small for this wire (D/d_t must exceed c1/pi)"
        )
    return SpringDesign(
        shear_modulus=G,
        wire_diameter=d,
        coil_diameter=D,
        free_length=l0,
        coils=n,
        packing=float(packing),
        stiffness=float(spring_stiffness(G, d, D, n)),
        spring_index=C,
        coiled_length=l1,
        pull_distance=l0 - l1,
    )
