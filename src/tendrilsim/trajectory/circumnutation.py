"""Circumnutation laws: where the straight tendril's base points at time ``t`` (paper 3.4).

A *law* is a small frozen object with named fields (SI units), one class per search mode,
registered by the name a scenario uses in ``[circumnutation] mode``
(:data:`SEARCH_MODES`). The law only says how the stem frame turns in time; finding the first
contact along it is the search behaviour (:mod:`tendrilsim.behaviour.search`).

Compiled code sees a law as a packed row (:meth:`SearchLaw.pack`, :data:`LAW_WIDTH` floats:
the law's code, then its fields in declaration order). :func:`base_rotation_into` is the one
compiled dispatch over the codes: the built-in laws (:class:`Cone3D`, :class:`Sweep2D`) are
compiled in; any other registered law is called back in Python (its :meth:`SearchLaw.rotation`),
which is slower but needs no compiled code (``docs/architecture.md``, "how to add a search
mode").

Examples
--------
>>> law = Cone3D(cone_angle=0.6, period=60.0)
>>> SEARCH_MODES["3d"] is Cone3D
True
>>> R = law.rotation(15.0)          # a quarter period: the axis leans toward +y
>>> [round(float(v), 6) for v in R[:3, 2]]
[0.0, 0.564642, 0.825336]
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from tendrilsim._jit import njit, objmode
from tendrilsim._registry import Registry
from tendrilsim.kinematics._kernels import section_into

__all__ = [
    "LAW_WIDTH",
    "SEARCH_MODES",
    "Cone3D",
    "Growth",
    "SearchLaw",
    "Sweep2D",
    "base_rotation_into",
    "length_at",
    "register_mode",
]

#: floats in a packed law row: the code, then up to LAW_WIDTH - 1 fields
LAW_WIDTH = 8

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class SearchLaw:
    """Base class of the circumnutation laws: named float fields, SI units.

    A subclass declares its fields as dataclass fields (floats), a ``name`` (the scenario's
    ``mode``), and implements :meth:`rotation`, :meth:`speed_bound` and
    :meth:`from_scenario`. Register it with :func:`register_mode`.
    """

    #: the scenario's ``[circumnutation] mode``
    name: ClassVar[str] = ""
    #: code in the packed row (set by :func:`register_mode`; 0 and 1 are compiled in)
    code: ClassVar[int] = -1
    #: whether the tendril stays in its base x-z plane (then coiling bends in that plane only)
    planar: ClassVar[bool] = False

    period: float = 60.0

    # -- what a law must say -----------------------------------------------------------------
    def rotation(self, t: float) -> F64:
        """Stem frame (4, 4) at time ``t`` (s): a rotation, origin 0."""
        raise NotImplementedError

    def speed_bound(self, periods: float) -> float:
        """Largest angular speed (rad/s) of the stem's z axis over the first ``periods`` periods.

        The exact search's guarantee rests on it: a point at arc length ``s`` moves at most
        ``speed_bound * s`` per second.
        """
        raise NotImplementedError

    @classmethod
    def from_scenario(cls, cn: Any) -> SearchLaw:
        """The law of a validated ``[circumnutation]`` table (SI)."""
        raise NotImplementedError

    # -- what every law has ------------------------------------------------------------------
    def step_time(self, angle_step: float) -> float:
        """Time step (s) of the stepping search for a base rotation of ``angle_step`` (rad)."""
        return angle_step / (2.0 * math.pi / self.period)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The law's fields, in packed order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    def pack(self) -> F64:
        """The packed row for compiled code: ``[code, field_1, field_2, ...]``, shape (8,)."""
        names = self.field_names()
        if len(names) >= LAW_WIDTH:
            raise ValueError(f"a search law has at most {LAW_WIDTH - 1} fields, got {names}")
        row = np.zeros(LAW_WIDTH)
        row[0] = self.code
        for i, name in enumerate(names):
            row[1 + i] = float(getattr(self, name))
        return row

    @classmethod
    def unpack(cls, row: F64) -> SearchLaw:
        """The law of a packed row (its class from the code)."""
        law_cls = law_of_code(int(row[0]))
        kw = {name: float(row[1 + i]) for i, name in enumerate(law_cls.field_names())}
        return law_cls(**kw)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (saved in results): ``{"mode": name, field: value, ...}``, SI."""
        return {"mode": self.name, **{n: float(getattr(self, n)) for n in self.field_names()}}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> SearchLaw:
        """The law of :meth:`to_dict`'s data."""
        cls = SEARCH_MODES[str(d["mode"])]
        return cls(**{n: float(d[n]) for n in cls.field_names()})

    def swept_directions(self, t_end: float, n: int) -> F64:
        """Unit directions (n, 3), stem frame, that outline the surface the tendril swept.

        The default samples the law over ``[0, t_end]``; the built-in laws give their cone or fan.
        """
        ts = np.linspace(0.0, t_end, max(n, 2))
        return np.array([self.rotation(float(t))[:3, 2] for t in ts])


#: the circumnutation laws by the scenario's ``mode``
SEARCH_MODES: Registry[type[SearchLaw]] = Registry("circumnutation mode")
_BY_CODE: dict[int, type[SearchLaw]] = {}


def register_mode(cls: type[SearchLaw], code: int | None = None) -> type[SearchLaw]:
    """Register a law class under its ``name``; give it a code for packed rows.

    Codes 0 and 1 are the compiled built-ins; others get 100, 101, ... and are evaluated in
    Python by :func:`base_rotation_into`.
    """
    if not cls.name:
        raise ValueError(f"{cls.__name__} has no name")
    SEARCH_MODES.add(cls.name, cls)
    if cls.code < 0:
        cls.code = code if code is not None else 100 + len(_BY_CODE)
    _BY_CODE[cls.code] = cls
    return cls


def law_of_code(code: int) -> type[SearchLaw]:
    """The registered law class with packed ``code``."""
    try:
        return _BY_CODE[code]
    except KeyError:
        raise ValueError(f"no circumnutation law has code {code}") from None


@dataclass(frozen=True)
class _ConeLaw(SearchLaw):
    """The two built-in laws' fields: both read ``[circumnutation]`` the same way, and both are
    compiled into :func:`base_rotation_into`."""

    cone_angle: float = 0.6
    cone_growth: float = 0.0
    start_azimuth: float = 0.0
    direction: float = 1.0

    def rotation(self, t: float) -> F64:
        out = np.empty((4, 4))
        base_rotation_into(float(t), self.pack(), out)
        return out

    @classmethod
    def from_scenario(cls, cn: Any) -> _ConeLaw:
        return cls(
            period=cn.period, cone_angle=cn.cone_angle, cone_growth=cn.cone_growth,
            start_azimuth=cn.start_azimuth, direction=1.0 if cn.direction == "ccw" else -1.0,
        )  # fmt: skip


@dataclass(frozen=True)
class Cone3D(_ConeLaw):
    """3D circumnutation: the tendril's axis sweeps a cone about the stem's z axis.

    Azimuth ``psi = start_azimuth + direction 2 pi t / T``, tilt ``alpha = cone_angle +
    cone_growth t / T``, rotation ``Rz(psi) Ry(alpha) Rz(-psi)`` (the axis sweeps the cone
    without twisting).

    Parameters
    ----------
    period : float
        ``T``, one revolution, s.
    cone_angle : float
        Half-angle at ``t = 0``, rad.
    cone_growth : float
        Added to the half-angle every period (a spiral search), rad.
    start_azimuth : float
        rad.
    direction : float
        +1 counter-clockwise about z, -1 clockwise.
    """

    name: ClassVar[str] = "3d"
    code: ClassVar[int] = 0

    def speed_bound(self, periods: float) -> float:
        return 2.0 * math.pi / self.period + self.cone_growth / self.period

    def swept_directions(self, t_end: float, n: int) -> F64:
        amp = self.cone_angle + self.cone_growth * t_end / self.period
        th = np.linspace(0.0, 2.0 * np.pi, n)
        return np.stack(
            [np.sin(amp) * np.cos(th), np.sin(amp) * np.sin(th), np.full_like(th, np.cos(amp))],
            axis=1,
        )


@dataclass(frozen=True)
class Sweep2D(_ConeLaw):
    """2D circumnutation: the tendril swings in the stem's x-z plane.

    Tilt about y ``alpha = (cone_angle + cone_growth t / T) sin(start_azimuth + direction
    2 pi t / T)``.

    Parameters
    ----------
    period : float
        ``T``, one back-and-forth, s.
    cone_angle : float
        Swing amplitude at ``t = 0``, rad.
    cone_growth : float
        Added to the amplitude every period, rad.
    start_azimuth : float
        Start phase, rad.
    direction : float
        +1 or -1: the sense of the first swing.
    """

    name: ClassVar[str] = "2d"
    code: ClassVar[int] = 1
    planar: ClassVar[bool] = True

    def speed_bound(self, periods: float) -> float:
        amp_max = self.cone_angle + self.cone_growth * periods
        w = 2.0 * math.pi / self.period
        return amp_max * w + self.cone_growth / self.period

    def swept_directions(self, t_end: float, n: int) -> F64:
        amp = self.cone_angle + self.cone_growth * t_end / self.period
        al = np.linspace(-amp, amp, n)
        return np.stack([np.sin(al), np.zeros_like(al), np.cos(al)], axis=1)


register_mode(Cone3D)
register_mode(Sweep2D)


def _python_rotation(t: float, law: F64, out: F64) -> None:
    """Callback of the compiled dispatch for laws that are not compiled in."""
    out[:, :] = SearchLaw.unpack(law).rotation(t)
    out[:3, 3] = 0.0


@njit(cache=True, error_model="numpy")
def base_rotation_into(t: float, law: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover
    """Write the stem rotation (4, 4; origin 0) of the packed ``law`` at time ``t``.

    Codes 0 (:class:`Cone3D`) and 1 (:class:`Sweep2D`) are compiled; any other code calls
    the registered law's :meth:`SearchLaw.rotation` in Python.
    """
    code = int(law[0])
    if code == 0 or code == 1:
        period = law[1]
        w = 2.0 * math.pi / period
        amp = law[2] + law[3] * t / period
        if code == 0:
            psi = law[4] + law[5] * w * t
            alpha = amp
        else:
            psi = 0.0
            alpha = amp * math.sin(law[4] + law[5] * w * t)
        # a section of bending angle alpha toward psi has exactly this rotation; reuse its kernel
        section_into(alpha, 1.0, psi, out)
        out[0, 3] = 0.0
        out[1, 3] = 0.0
        out[2, 3] = 0.0
        return
    with objmode():
        _python_rotation(t, law, out)


# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Growth:
    """Growth of the tendril while it searches: ``L(t) = min(initial + rate t, maximum)``.

    Parameters
    ----------
    rate : float
        m/s (0: no growth, the length stays ``initial``).
    initial : float
        Length at ``t = 0``, m.
    maximum : float
        Growth stops at this length, m.
    """

    rate: float = 0.0
    initial: float = 0.0
    maximum: float = 0.0

    def pack(self) -> F64:
        """``[rate, initial, maximum]``, shape (3,), for compiled code."""
        return np.array([self.rate, self.initial, self.maximum], dtype=np.float64)

    def to_dict(self) -> dict[str, float]:
        """Plain data (saved in results), SI."""
        return {"rate": self.rate, "initial": self.initial, "maximum": self.maximum}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> Growth:
        """The growth of :meth:`to_dict`'s data."""
        return Growth(float(d["rate"]), float(d["initial"]), float(d["maximum"]))

    def length(self, t: float, otherwise: float) -> float:
        """Length at ``t`` (m); ``otherwise`` when it does not grow."""
        return float(length_at(float(t), self.pack(), float(otherwise)))


@njit(cache=True, error_model="numpy")
def length_at(t: float, growth: np.ndarray, length: float) -> float:  # pragma: no cover
    """Tendril length at time ``t`` of the search: ``min(L0 + g t, L_max)`` when it grows.

    ``growth`` is :meth:`Growth.pack`'s row; without growth (``g = 0``) it is ``length``.
    """
    if growth[0] > 0.0:
        return min(growth[1] + growth[0] * t, growth[2])
    return length
