"""The thermomechanical SMA element: force of a NiTi helical spring or wire from its length,
its martensite fraction and its phase history.

One constitutive law in the element's own measure, strain ``e`` and stress ``s``: the tensile
strain and stress of a wire, the surface shear strain and (nominal) shear stress of a spring's
wire. With ``M(xi) = M_A + xi (M_M - M_A)`` the mixture modulus (``E`` for a wire, ``G`` for a
spring: the linear rule of Liang and Rogers 1990 and Brinson 1993),

.. math::

    s = M(\\xi)\\,(e - e_t),

``e_t`` being the transformation strain that detwinned martensite holds ("memory"). It grows
only where the stress detwins martensite, linearly between the detwinning stresses
(``s_s .. s_f``), up to ``e_L xi`` (all the martensite detwinned); it shrinks in proportion to the
martensite fraction when heating turns martensite back into austenite (``e_t xi / xi_0``: the
shape recovery):

.. math::

    e_t = \\max\\Big(e_{t,0},\\; e_L\\,\\xi\\,\\frac{s - s_s}{s_f - s_s}\\Big)
    \\quad (s_s \\le s \\le s_f; \\text{ tension; compression mirrored}),

and a load that reverses makes the memory flow back from ``e_{t,0}`` with the same slope once
``|s|`` passes ``s_s``. A step loads monotonically (:meth:`SMAElement.force` is the force after
loading from the step's memory to the given length); :meth:`SMAElement.update_memory` keeps what
the step detwinned.

Where the strains stay below detwinning, ``e_t`` stays at zero and the element is the
**two-modulus spring** (Waram 1993; An, Ryu and Cho 2012) of ``docs/conventions.md``: rate
``k(xi) = G(xi) d^4 / (8 D^3 n)``, zero force at the trained length. The paper's section-module
spring stretched by its 7 mm stroke has a shear strain of 1.6e-3 (16 MPa in martensite, below the
58 MPa of detwinning in shear), so for it the richer model *is* the two-modulus one.

Spring measure (close-coiled helical spring of wire ``d``, mean coil ``D``, ``n`` active coils,
trained length ``L0``): ``gamma = d (L - L0) / (pi n D^2)``, ``F = tau pi d^3 / (8 D)``, so that
``F = G d^4 (L - L0) / (8 n D^3)``. Material constants in shear: ``G_A``, ``G_M``,
``gamma_L = sqrt(3) eps_L``, ``tau_s,f = sigma_s,f / sqrt(3)`` (von Mises, pure torsion). The
largest shear stress at the coil's inner side is Wahl's, ``tau_max = K_W 8 F D / (pi d^3)``,
``K_W = (4C - 1)/(4C - 4) + 0.615 / C``, ``C = D / d``. The stress that moves the transformation
temperatures (Clausius-Clapeyron, ``As, Af`` up by ``sigma / C_A``, ``Ms, Mf`` by ``sigma / C_M``)
is the equivalent tensile stress ``sqrt(3) tau`` (nominal, the wire's mean over its section taken
at the surface: an upper bound of the section's mean).

Wire measure (straight wire of diameter ``d``, trained length ``L0``): ``eps = (L - L0) / L0``,
``F = sigma pi d^2 / 4``; a wire does not push (``F >= 0``: it buckles).

Every method takes arrays and broadcasts, so that a whole robot's springs are evaluated at once;
:func:`stack_springs` packs several springs into one element of arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim import _jit
from tendrilsim.errors import InputError
from tendrilsim.mechanics.materials import SMAMaterial
from tendrilsim.mechanics.sma._wire import SMAWire

__all__ = [
    "SMAElement",
    "SMASpring",
    "SMAWireActuator",
    "stack_springs",
    "wahl_factor",
]

_SQRT3 = math.sqrt(3.0)

FloatArray = NDArray[np.float64]

_KERNELS: list[Any] = []


def _kernels() -> Any:
    """The compiled law (:mod:`~tendrilsim.mechanics.sma._element_kernel`), or None where the
    process interprets its kernels (the element's NumPy path is faster there). Imported on first
    use: the process's JIT mode (:mod:`tendrilsim._jit`) is decided then, not at import."""
    if not _KERNELS:
        if _jit.interpreting():
            _KERNELS.append(None)
        else:
            from tendrilsim.mechanics.sma import _element_kernel

            _KERNELS.append(_element_kernel)
    return _KERNELS[0]


def wahl_factor(index: ArrayLike) -> FloatArray:
    """Wahl's correction ``K_W = (4C - 1)/(4C - 4) + 0.615 / C`` of a spring of index ``C = D/d``.

    Parameters
    ----------
    index : array-like
        ``C > 1``.

    Examples
    --------
    >>> round(float(wahl_factor(7.0)), 4)   # the paper's spring: D = 5.25 mm, d = 0.75 mm
    1.2129
    """
    c = np.asarray(index, dtype=np.float64)
    return np.asarray((4.0 * c - 1.0) / (4.0 * c - 4.0) + 0.615 / c)


def _phase_constants(
    material: SMAMaterial, moduli: tuple[float | None, float | None], kind: str
) -> tuple[float, float, float, float, float]:
    """``(M_A, M_M, eps_L, sigma_s, sigma_f)`` of ``material`` for the force element, or an
    InputError naming what is missing (``kind``: "shear" or "Young's", the moduli asked for)."""
    M_A, M_M = moduli
    if M_A is None or M_M is None:
        other = "Young's" if kind == "shear" else "shear"
        raise InputError(
            f"material {material.name!r}: the force element needs the {kind} (or {other}) "
            "moduli of both phases"
        )
    eps_L, s_s, s_f = _need(
        material, "max_transformation_strain", "detwinning_start_stress", "detwinning_finish_stress"
    )
    return M_A, M_M, eps_L, s_s, s_f


def _need(material: SMAMaterial, *names: str) -> list[float]:
    out = []
    missing = []
    for name in names:
        v = getattr(material, name)
        if v is None:
            missing.append(name)
        out.append(v)
    if missing:
        raise InputError(
            f"material {material.name!r}: the force element needs {', '.join(missing)} "
            "(see tendrilsim.mechanics.materials; the nitinol_table3 preset has them all)"
        )
    return out


@dataclass(frozen=True)
class SMAElement:
    """The constitutive core shared by springs and wires (arrays broadcast). SI units.

    Attributes
    ----------
    trained_length : float or ndarray, m
        Zero-force length of the austenite (and of undeformed martensite).
    strain_per_length : float or ndarray, 1/m
        ``de/dL``: the element's strain per metre of length change.
    force_per_stress : float or ndarray, m^2
        ``F / s``.
    modulus_austenite, modulus_martensite : float or ndarray, Pa
        ``E`` (wire) or ``G`` (spring).
    strain_limit : float or ndarray
        ``e_L``: the largest transformation strain (all martensite detwinned).
    detwin_start, detwin_finish : float or ndarray, Pa
        Stresses between which martensite detwins, in the element's measure.
    equivalent : float
        Equivalent tensile stress per unit of the element's stress (1 wire, sqrt(3) spring).
    tension_only : bool
        A wire does not push.
    material : SMAMaterial or None
        The alloy (None for a stack of several).
    """

    trained_length: Any
    strain_per_length: Any
    force_per_stress: Any
    modulus_austenite: Any
    modulus_martensite: Any
    strain_limit: Any
    detwin_start: Any
    detwin_finish: Any
    equivalent: float
    tension_only: bool
    material: SMAMaterial | None

    # ---------------------------------------------------------------------------------------
    def modulus(self, xi: ArrayLike) -> FloatArray:
        """``M(xi) = M_A + xi (M_M - M_A)``, Pa, for martensite fractions ``xi`` in [0, 1]."""
        x = np.clip(np.asarray(xi, dtype=np.float64), 0.0, 1.0)
        return np.asarray(
            self.modulus_austenite + x * (self.modulus_martensite - self.modulus_austenite)
        )

    def stiffness(self, xi: ArrayLike) -> FloatArray:
        """Elastic rate ``dF/dL`` at fixed memory, N/m."""
        return np.asarray(self.modulus(xi) * self.strain_per_length * self.force_per_stress)

    def strain(self, length: ArrayLike) -> FloatArray:
        """The element's strain at ``length`` (m)."""
        L = np.asarray(length, dtype=np.float64)
        return np.asarray((L - self.trained_length) * self.strain_per_length)

    def length_at_strain(self, strain: ArrayLike) -> FloatArray:
        """Inverse of :meth:`strain`, m."""
        return np.asarray(self.trained_length + np.asarray(strain) / self.strain_per_length)

    def rest_length(self, xi: ArrayLike, memory: ArrayLike) -> FloatArray:
        """Length at which the element carries no force (``e = e_t``), m."""
        del xi
        return self.length_at_strain(memory)

    # ---------------------------------------------------------------------------------------
    @cached_property
    def _table(self) -> FloatArray:
        """The law's constants as one table, shape ``(8,) + S`` (rows
        :data:`~tendrilsim.mechanics.sma._element_kernel.ROWS`; ``S`` the broadcast shape of
        the element's fields), for the compiled kernels."""
        from tendrilsim.mechanics.sma._element_kernel import ROWS

        rows = np.broadcast_arrays(*(np.asarray(getattr(self, r), dtype=np.float64) for r in ROWS))
        return np.ascontiguousarray(np.stack(rows))

    def _kernel_args(
        self, *inputs: ArrayLike
    ) -> tuple[FloatArray, tuple[FloatArray, ...], tuple[int, ...]] | None:
        """The constants table and the inputs as flat contiguous float arrays of one length, and
        the broadcast shape; None where the kernels are interpreted (the NumPy path is faster)."""
        if _kernels() is None:
            return None
        C = self._table
        arrays = [np.asarray(a, dtype=np.float64) for a in inputs]
        shape = C.shape[1:]
        if any(a.shape != shape for a in arrays):
            shape = np.broadcast_shapes(shape, *(a.shape for a in arrays))
            if C.shape[1:] != shape:
                pad = (1,) * (len(shape) - C.ndim + 1)
                C = np.broadcast_to(C.reshape(C.shape[0], *pad, *C.shape[1:]), (C.shape[0], *shape))
            arrays = [np.broadcast_to(a, shape) for a in arrays]
        size = math.prod(shape)
        flat = tuple(np.ascontiguousarray(a).reshape(size) for a in arrays)
        return np.ascontiguousarray(C).reshape(C.shape[0], size), flat, shape

    def _stress_and_memory(
        self, length: ArrayLike, xi: ArrayLike, memory: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Stress (element measure, Pa) and transformation strain after loading to ``length``.

        Monotonic loading from the state ``memory`` within one step: elastic while the stress
        stays below the current flow stress, then along the detwinning line, then elastic again
        once ``e_t = e_L xi``. A compiled kernel element by element
        (:mod:`~tendrilsim.mechanics.sma._element_kernel`), or, where the kernels are
        interpreted, :meth:`_stress_numpy` (the same numbers).
        """
        args = self._kernel_args(length, xi, memory)
        if args is None:
            return self._stress_numpy(length, xi, memory)
        C, (L, x, m0), shape = args
        s = np.empty(L.shape[0])
        m = np.empty(L.shape[0])
        _kernels().stress_kernel(C, L, x, m0, self.tension_only, s, m)
        return s.reshape(shape), m.reshape(shape)

    def _stress_numpy(
        self, length: ArrayLike, xi: ArrayLike, memory: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`_stress_and_memory` as NumPy array operations (the kernels' reference)."""
        e = self.strain(length)
        x = np.clip(np.asarray(xi, dtype=np.float64), 0.0, 1.0)
        m0 = np.asarray(memory, dtype=np.float64)
        M = self.modulus(x)
        cap = self.strain_limit * x  # the most transformation strain this martensite holds
        m0 = np.clip(m0, -cap, cap)
        s_trial = M * (e - m0)
        sgn = np.where(s_trial >= 0.0, 1.0, -1.0)
        width = self.detwin_finish - self.detwin_start
        h = np.where(x > 0.0, self.strain_limit * x / width, 0.0)  # de_t/ds on the line
        # the detwinning line in the loading direction: e_t = b + sgn h (|s| - s_s), from
        # b = 0 where the memory lies on this side (hardening: it flows once |s| passes
        # s_s + |e_t| / h), or from b = e_t where the load reverses (it flows back from s_s);
        # solve |s| = M (sgn e - sgn b - h (|s| - s_s))
        b = np.where(sgn * m0 >= 0.0, 0.0, m0)
        ae = sgn * (e - b)
        s_line = M * (ae + h * self.detwin_start) / (1.0 + M * h)
        et_line = b + sgn * h * (s_line - self.detwin_start)
        et_line = np.clip(et_line, -cap, cap)
        # take the line only where it moves the memory further in the loading direction
        grow = (sgn * et_line > sgn * m0) & (x > 0.0) & (s_line > self.detwin_start)
        if self.tension_only:
            grow &= sgn > 0.0  # a wire carries no compression: nothing detwins it back
        m = np.where(grow, et_line, m0)
        s = M * (e - m)
        if self.tension_only:
            s = np.maximum(s, 0.0)
        return np.asarray(s), np.asarray(m)

    def stress(self, length: ArrayLike, xi: ArrayLike, memory: ArrayLike) -> FloatArray:
        """Stress in the element's measure: ``sigma`` of a wire, nominal ``tau`` of a spring, Pa."""
        return self._stress_and_memory(length, xi, memory)[0]

    def force(self, length: ArrayLike, xi: ArrayLike, memory: ArrayLike = 0.0) -> FloatArray:
        """Axial force, N (> 0: the element pulls its ends together).

        Parameters
        ----------
        length : array-like, m
            The element's length now.
        xi : array-like
            Martensite fraction (1 cold ... 0 hot), from the thermal model.
        memory : array-like
            Transformation strain ``e_t`` held from the history (:meth:`update_memory`); 0 for an
            element that was never detwinned.

        Returns
        -------
        ndarray, N
            Broadcast shape of the inputs.
        """
        args = self._kernel_args(length, xi, memory)
        if args is None:
            return np.asarray(self.stress(length, xi, memory) * self.force_per_stress)
        C, (L, x, m0), shape = args
        out = np.empty(L.shape[0])
        _kernels().force_kernel(C, L, x, m0, self.tension_only, out)
        return out.reshape(shape)

    def update_memory(
        self, length: ArrayLike, xi: ArrayLike, xi_before: ArrayLike, memory: ArrayLike
    ) -> FloatArray:
        """The transformation strain after a step: recovery on heating, then detwinning.

        Parameters
        ----------
        length : array-like, m
            Length at the end of the step.
        xi, xi_before : array-like
            Martensite fraction at the end and at the start of the step.
        memory : array-like
            ``e_t`` at the start of the step.

        Returns
        -------
        ndarray
            ``e_t`` at the end of the step: scaled by ``xi / xi_before`` where martensite turned
            into austenite (shape recovery), then grown where the stress detwinned martensite.
        """
        args = self._kernel_args(length, xi, xi_before, memory)
        if args is not None:
            C, (L, x1, x0, m1), shape = args
            out = np.empty(L.shape[0])
            _kernels().memory_kernel(C, L, x1, x0, m1, self.tension_only, out)
            return out.reshape(shape)
        return self._memory_numpy(length, xi, xi_before, memory)

    def _memory_numpy(
        self, length: ArrayLike, xi: ArrayLike, xi_before: ArrayLike, memory: ArrayLike
    ) -> FloatArray:
        """:meth:`update_memory` as NumPy array operations (the kernel's reference)."""
        x = np.clip(np.asarray(xi, dtype=np.float64), 0.0, 1.0)
        x0 = np.clip(np.asarray(xi_before, dtype=np.float64), 0.0, 1.0)
        m = np.asarray(memory, dtype=np.float64)
        ratio = np.where((x < x0) & (x0 > 0.0), x / np.where(x0 > 0.0, x0, 1.0), 1.0)
        m = m * ratio
        return self._stress_numpy(length, x, m)[1]

    def memory_and_force(
        self, length: ArrayLike, xi: ArrayLike, xi_before: ArrayLike, memory: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`update_memory` and the :meth:`force` at the memory it returns, in one pass.

        Returns
        -------
        (ndarray, ndarray)
            ``e_t`` at the end of the step, and the force then (N), both of the inputs'
            broadcast shape: ``m = update_memory(length, xi, xi_before, memory)``,
            ``force(length, xi, m)``.
        """
        args = self._kernel_args(length, xi, xi_before, memory)
        if args is None:
            m = self._memory_numpy(length, xi, xi_before, memory)
            return m, self.force(length, xi, m)
        C, (L, x1, x0, m1), shape = args
        m_out = np.empty(L.shape[0])
        f_out = np.empty(L.shape[0])
        _kernels().memory_force_kernel(C, L, x1, x0, m1, self.tension_only, m_out, f_out)
        return m_out.reshape(shape), f_out.reshape(shape)

    def _pair_torque(
        self, theta: ArrayLike, mounted_length: Any, lever_arm: Any, xi: Any, memory: Any
    ) -> FloatArray | None:
        """Net torque ``a (F_0 - F_1)`` of antagonistic pairs, N m, shape of ``theta``, from one
        compiled kernel, or None where it does not apply (kernels interpreted, or shapes other
        than the element's own ``(..., 2)`` with ``theta`` and ``lever_arm`` of shape ``...``).

        Spring ``(..., 0)`` is ``L_m - a theta`` long, ``(..., 1)`` ``L_m + a theta``
        (:class:`tendrilsim.robot.engines.SpringSet`, whose ``torque`` this is: the same
        numbers as its NumPy path).
        """
        K = _kernels()
        if K is None:
            return None
        C = self._table
        shape = C.shape[1:]
        th = np.asarray(theta, dtype=np.float64)
        arrays = (mounted_length, lever_arm, xi, memory)
        if not (
            shape[-1:] == (2,)
            and th.shape == shape[:-1]
            and all(isinstance(a, np.ndarray) and a.dtype == np.float64 for a in arrays)
            and lever_arm.shape == th.shape
            and mounted_length.shape == xi.shape == memory.shape == shape
        ):
            return None
        P = th.size
        # flat views (copies only where an array is not C-contiguous)
        out = np.empty(P)
        K.pair_torque_kernel(
            C.reshape(C.shape[0], 2 * P), th.reshape(P), mounted_length.reshape(2 * P),
            lever_arm.reshape(P), xi.reshape(2 * P), memory.reshape(2 * P), self.tension_only,
            out,
        )  # fmt: skip
        return out.reshape(th.shape)

    def _pair_step(
        self, theta: ArrayLike, mounted_length: Any, lever_arm: Any, xi: Any, xi_before: Any,
        memory: Any,
    ) -> tuple[FloatArray, FloatArray, FloatArray] | None:  # fmt: skip
        """The end of a control step for antagonistic pairs at the angles ``theta`` (spring
        ``(..., 0)`` ``L_m - a theta`` long, ``(..., 1)`` ``L_m + a theta``): the memory and
        force of :meth:`memory_and_force` and ``equivalent_stress(max(F, 0))``, from one
        compiled kernel; None where it does not apply (as :meth:`_pair_torque`)."""
        K = _kernels()
        if K is None:
            return None
        C = self._table
        shape = C.shape[1:]
        th = np.asarray(theta, dtype=np.float64)
        arrays = (mounted_length, lever_arm, xi, xi_before, memory)
        if not (
            shape[-1:] == (2,)
            and th.shape == shape[:-1]
            and all(isinstance(a, np.ndarray) and a.dtype == np.float64 for a in arrays)
            and lever_arm.shape == th.shape
            and mounted_length.shape == xi.shape == xi_before.shape == memory.shape == shape
        ):
            return None
        P = th.size
        m = np.empty(2 * P)
        F = np.empty(2 * P)
        s = np.empty(2 * P)
        K.pair_step_kernel(
            C.reshape(C.shape[0], 2 * P), th.reshape(P), mounted_length.reshape(2 * P),
            lever_arm.reshape(P), xi.reshape(2 * P), xi_before.reshape(2 * P),
            memory.reshape(2 * P), self.tension_only, float(self.equivalent), m, F, s,
        )  # fmt: skip
        return m.reshape(shape), F.reshape(shape), s.reshape(shape)

    def equivalent_stress(self, force: ArrayLike) -> FloatArray:
        """Equivalent tensile stress for the Clausius-Clapeyron shift, Pa (>= 0)."""
        f = np.abs(np.asarray(force, dtype=np.float64))
        return np.asarray(self.equivalent * f / self.force_per_stress)

    def stack(self, others: list[SMAElement]) -> SMAElement:
        """This element and ``others`` as one element of arrays (same kind)."""
        return _stack([self, *others])


def _stack(items: list[SMAElement]) -> SMAElement:
    first = items[0]
    kinds = {type(e) for e in items}
    if len(kinds) != 1 or len({e.tension_only for e in items}) != 1:
        raise InputError("stack: the elements must be of one kind (all springs or all wires)")
    values: dict[str, Any] = {}
    for f in fields(first):
        if f.name in ("equivalent", "tension_only"):
            values[f.name] = getattr(first, f.name)
        elif f.name == "material":
            mats = {id(e.material) for e in items}
            values[f.name] = first.material if len(mats) == 1 else None
        else:
            values[f.name] = np.array([np.asarray(getattr(e, f.name)) for e in items])
    return replace(first, **values)


@dataclass(frozen=True)
class SMASpring(SMAElement):
    """A close-coiled helical NiTi spring. SI units.

    Build it with :meth:`from_geometry`. Beyond :class:`SMAElement`:

    Attributes
    ----------
    wire_diameter, coil_diameter : float or ndarray, m
        ``d`` and the mean coil diameter ``D``.
    active_coils : float or ndarray
        ``n``.
    """

    wire_diameter: Any = 0.0
    coil_diameter: Any = 0.0
    active_coils: Any = 0.0

    @classmethod
    def from_geometry(
        cls,
        wire_diameter: float,
        coil_diameter: float,
        active_coils: float,
        trained_length: float,
        material: SMAMaterial,
    ) -> SMASpring:
        """A spring of wire ``d``, mean coil diameter ``D``, ``n`` active coils and trained
        (hot, zero-force) length ``L0``, all SI, of ``material`` (which needs the shear moduli,
        the transformation strain and the detwinning stresses).

        Examples
        --------
        >>> from tendrilsim.mechanics.materials import nitinol_table3
        >>> s = SMASpring.from_geometry(0.75e-3, 5.25e-3, 29 / 0.75, 29e-3, nitinol_table3())
        >>> [round(float(s.stiffness(x)), 1) for x in (0.0, 1.0)]   # k_A, k_M, N/m
        [199.3, 74.2]
        """
        d, D, n, L0 = (float(v) for v in (wire_diameter, coil_diameter, active_coils,
                                          trained_length))  # fmt: skip
        for name, v in (("wire_diameter", d), ("coil_diameter", D), ("active_coils", n),
                        ("trained_length", L0)):  # fmt: skip
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"spring {name}: must be a finite value > 0, got {v!r}")
        if not D > d:
            raise InputError(
                f"spring coil_diameter ({D * 1e3:.4g} mm, mean) must exceed the wire diameter "
                f"({d * 1e3:.4g} mm)"
            )
        G_A, G_M, eps_L, s_s, s_f = _phase_constants(
            material, (material.shear_austenite, material.shear_martensite), "shear"
        )
        return cls(
            trained_length=L0,
            strain_per_length=d / (math.pi * n * D * D),
            force_per_stress=math.pi * d**3 / (8.0 * D),
            modulus_austenite=G_A,
            modulus_martensite=G_M,
            strain_limit=_SQRT3 * eps_L,
            detwin_start=s_s / _SQRT3,
            detwin_finish=s_f / _SQRT3,
            equivalent=_SQRT3,
            tension_only=False,
            material=material,
            wire_diameter=d,
            coil_diameter=D,
            active_coils=n,
        )

    @property
    def index(self) -> Any:
        """Spring index ``C = D / d``."""
        return self.coil_diameter / self.wire_diameter

    @property
    def solid_length(self) -> Any:
        """Length with the coils touching, ``n d``, m (the spring cannot be shorter)."""
        return self.active_coils * self.wire_diameter

    @property
    def wire(self) -> SMAWire:
        """The spring's wire, ``pi D n`` long (for the electro-thermal model)."""
        if self.material is None or np.ndim(self.wire_diameter) != 0:
            raise InputError("wire: only for a single spring (not a stack)")
        return SMAWire(
            float(self.wire_diameter),
            math.pi * float(self.coil_diameter) * float(self.active_coils),
            self.material,
        )

    def shear_stress(self, force: ArrayLike) -> FloatArray:
        """Largest shear stress in the wire, Wahl-corrected: ``K_W 8 F D / (pi d^3)``, Pa."""
        f = np.asarray(force, dtype=np.float64)
        return np.asarray(wahl_factor(self.index) * f / self.force_per_stress)

    def force_at_shear_stress(self, tau: ArrayLike) -> FloatArray:
        """The force whose Wahl-corrected shear stress is ``tau`` (Pa): the vendor rules'
        "heating pull" (172 MPa) and "cooling deformation" (70 MPa) forces of a spring, N."""
        t = np.asarray(tau, dtype=np.float64)
        return np.asarray(t * self.force_per_stress / wahl_factor(self.index))


@dataclass(frozen=True)
class SMAWireActuator(SMAElement):
    """A straight NiTi actuator wire (tension only). SI units; build with :meth:`from_geometry`.

    Attributes
    ----------
    diameter : float or ndarray, m
    """

    diameter: Any = 0.0

    @classmethod
    def from_geometry(
        cls, diameter: float, trained_length: float, material: SMAMaterial
    ) -> SMAWireActuator:
        """A wire of ``diameter`` and trained (hot) length ``L0``, SI, of ``material``.

        Examples
        --------
        >>> from tendrilsim.mechanics.materials import nitinol_table3
        >>> w = SMAWireActuator.from_geometry(0.5e-3, 0.1, nitinol_table3())
        >>> round(float(w.force(0.1 * 1.001, 0.0)), 2)   # 0.1 % in austenite: E_A A 1e-3, N
        14.73
        """
        d, L0 = float(diameter), float(trained_length)
        for name, v in (("diameter", d), ("trained_length", L0)):
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"wire {name}: must be a finite value > 0, got {v!r}")
        E_A, E_M, eps_L, s_s, s_f = _phase_constants(
            material, (material.young_austenite, material.young_martensite), "Young's"
        )
        return cls(
            trained_length=L0,
            strain_per_length=1.0 / L0,
            force_per_stress=math.pi * d * d / 4.0,
            modulus_austenite=E_A,
            modulus_martensite=E_M,
            strain_limit=eps_L,
            detwin_start=s_s,
            detwin_finish=s_f,
            equivalent=1.0,
            tension_only=True,
            material=material,
            diameter=d,
        )

    @property
    def wire(self) -> SMAWire:
        """The wire for the electro-thermal model (its trained length)."""
        if self.material is None or np.ndim(self.diameter) != 0:
            raise InputError("wire: only for a single wire (not a stack)")
        return SMAWire(float(self.diameter), float(self.trained_length), self.material)

    def tensile_stress(self, force: ArrayLike) -> FloatArray:
        """``F / A``, Pa."""
        return np.asarray(np.asarray(force, dtype=np.float64) / self.force_per_stress)


def stack_springs(springs: list[SMASpring]) -> SMASpring:
    """Several springs as one :class:`SMASpring` of arrays (shape ``(len(springs),)``)."""
    if not springs:
        raise InputError("stack_springs: needs at least one spring")
    out = _stack(list(springs))
    assert isinstance(out, SMASpring)
    return out
