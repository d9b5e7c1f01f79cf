"""The state an export describes: a chain of sections, its base, thickness, limits and supports.

:func:`export_state` resolves what the user names (a scenario, a result, a path to either, and a
time) into an :class:`ExportState`; :func:`joint_values` maps the arcs to the joints of the rigid
chain of the paper's Table 1 (the ``"wj"`` DH variant, whose product equals
:func:`tendrilsim.kinematics.section_transform`).
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim._validation import check_finite, check_nonnegative, check_transform
from tendrilsim.errors import InputError
from tendrilsim.kinematics import dh_from_arcs
from tendrilsim.result import Result
from tendrilsim.scenario import Scenario
from tendrilsim.shapes import SHAPES

__all__ = ["JOINTS", "ExportState", "export_state", "joint_names", "joint_values"]

FloatArray = NDArray[np.float64]
Chord = Literal["prismatic", "fixed"]

#: the five joints of one section, in chain order (paper Table 1, rows 1-5)
JOINTS = ("theta1", "theta2", "d3", "theta3", "theta4")

#: a bending angle may exceed the limit angle by this much (rounding of the simulator's output)
_LIMIT_SLACK = 1e-9


def joint_values(curvature: ArrayLike, length: ArrayLike, phi: ArrayLike) -> FloatArray:
    """Joint values of each section's rigid-chain equivalent (paper Table 1, ``"wj"`` variant).

    :func:`tendrilsim.kinematics.dh_from_arcs` with ``variant="wj"``: with
    ``h = k l / 2``, ``theta1 = atan2(-cos h, sin h cos phi)``, ``theta2 = asin(sin h sin phi)``,
    ``d3 = l sinc(h)`` (the chord), ``theta3 = theta2``, ``theta4 = -theta1``. The product of the
    seven DH rows with these values equals :func:`tendrilsim.kinematics.section_transform`.

    Parameters
    ----------
    curvature : array-like, shape (n,) or scalar
        1/m.
    length : array-like, shape (n,) or scalar
        Arc length of each section, m, ``>= 0``.
    phi : array-like, shape (n,) or scalar
        Bending-plane angles, rad.

    Returns
    -------
    q : ndarray, shape (n, 5)
        Per section ``theta1, theta2, d3, theta3, theta4`` (rad, rad, m, rad, rad).
    """
    return dh_from_arcs(curvature, length, phi, "wj")


def joint_names(n: int, chord: Chord = "prismatic") -> list[str]:
    """Names of the joints of an ``n``-section export, in model order.

    Section ``i`` has ``s{i}_theta1``, ``s{i}_theta2``, ``s{i}_d3`` (absent if ``chord`` is
    ``"fixed"``), ``s{i}_theta3``, ``s{i}_theta4``.
    """
    names = [j for j in JOINTS if chord == "prismatic" or j != "d3"]
    return [f"s{i}_{j}" for i in range(n) for j in names]


def _support_dict(d: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Validate one support given as a mapping (the result summary's ``supports`` entries)."""
    kind = d.get("kind")
    role = d.get("role", "support" if kind == "cylinder" else "obstacle")
    if role not in ("support", "obstacle"):
        raise InputError(f"{where}: role must be 'support' or 'obstacle', got {role!r}")
    out: dict[str, Any] = {"kind": kind, "role": role, "name": d.get("name")}
    try:
        if kind not in SHAPES:
            allowed = ", ".join(repr(k) for k in SHAPES.names())
            raise ValueError(f"kind must be one of {allowed}, got {kind!r}")
        out.update(SHAPES[str(kind)].checked(d))
    except (KeyError, ValueError) as exc:
        msg = f"missing {exc}" if isinstance(exc, KeyError) else str(exc)
        raise InputError(f"{where}: {msg}") from None
    return out


@dataclass(frozen=True, eq=False)
class ExportState:
    """One state of a tendril, with what an export needs around it (SI units).

    Parameters
    ----------
    curvature : array-like, shape (n,)
        1/m.
    phi : array-like, shape (n,)
        Bending-plane angles, rad (each in the frame at the section's start).
    length : array-like, shape (n,)
        Arc length of each section in this state, m.
    base : array-like, shape (4, 4), optional
        Stem (base) pose in the world; identity by default.
    rest_length : array-like, shape (n,), optional
        Section lengths before free coiling, m (the prismatic joints' upper limits); ``length``
        by default.
    limit_angle : float or None
        Largest bending angle of one section, rad: the revolute joints' limits. ``None``: no
        limits (continuous joints).
    radius : float
        Tendril radius, m: the capsules' radius. 0: no collision geometry (see
        :func:`tendrilsim.export.to_mjcf`).
    supports : sequence of mapping
        Supports and obstacles, as in a result summary's ``supports``: ``kind`` ("cylinder",
        "sphere", "plane"), ``role`` ("support", "obstacle"), ``name``, and ``center``, ``axis``,
        ``radius``, ``length`` (None: infinite) / ``center``, ``radius`` / ``point``, ``normal``.
    name : str
        Model name.
    label : str
        Which state this is ("initial", "final", "t = 12.5 s", ...).
    time : float or None
        Time of the state in its run, s.
    """

    curvature: FloatArray
    phi: FloatArray
    length: FloatArray
    base: FloatArray = field(default_factory=lambda: np.eye(4))
    rest_length: FloatArray | None = None
    limit_angle: float | None = None
    radius: float = 0.0
    supports: tuple[dict[str, Any], ...] = ()
    name: str = "tendril"
    label: str = "state"
    time: float | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        k = np.atleast_1d(check_finite(self.curvature, "curvature")).astype(np.float64)
        p = np.atleast_1d(check_finite(self.phi, "phi")).astype(np.float64)
        l = np.atleast_1d(check_nonnegative(self.length, "length")).astype(np.float64)
        if k.ndim != 1 or k.shape != p.shape or k.shape != l.shape:
            raise ValueError(
                "curvature, phi and length must be 1-d arrays of one length, got shapes "
                f"{k.shape}, {p.shape} and {l.shape}"
            )
        rest = l.copy() if self.rest_length is None else self.rest_length
        rest = np.atleast_1d(check_nonnegative(rest, "rest_length")).astype(np.float64)
        if rest.shape != l.shape:
            raise ValueError(f"rest_length must have shape {l.shape}, got {rest.shape}")
        rest = np.maximum(rest, l)
        set_(self, "curvature", k)
        set_(self, "phi", p)
        set_(self, "length", l)
        set_(self, "rest_length", rest)
        set_(self, "base", check_transform(self.base, "base").astype(np.float64))
        set_(self, "radius", float(check_nonnegative(self.radius, "radius")))
        if self.limit_angle is not None:
            lim = float(check_nonnegative(self.limit_angle, "limit_angle", strict=True))
            set_(self, "limit_angle", lim)
            bend = np.abs(k * l)
            over = np.nonzero(bend > lim * (1.0 + _LIMIT_SLACK) + 1e-15)[0]
            if over.size:
                i = int(over[0])
                raise InputError(
                    f"section {i} bends by {math.degrees(bend[i]):.6g} deg, beyond the limit angle "
                    f"{math.degrees(lim):.6g} deg of the joint limits ({over.size} sections do); "
                    "use limit_angle=None for unlimited joints"
                )
        set_(
            self,
            "supports",
            tuple(_support_dict(s, f"supports[{j}]") for j, s in enumerate(self.supports)),
        )

    # ---------------------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of sections."""
        return int(self.curvature.shape[0])

    @property
    def rest(self) -> FloatArray:
        """Section lengths before free coiling, shape (n,), m."""
        assert self.rest_length is not None  # set by __post_init__
        return self.rest_length

    def frames(self) -> FloatArray:
        """World frames ``(n + 1, 4, 4)``: ``chain_frames(curvature, length, phi, base)``."""
        from tendrilsim.kinematics import chain_frames

        return chain_frames(self.curvature, self.length, self.phi, self.base)

    def joint_values(self) -> FloatArray:
        """Joint values, shape (n, 5): see :func:`joint_values`."""
        return joint_values(self.curvature, self.length, self.phi)

    def joint_positions(self, chord: Chord = "prismatic") -> dict[str, float]:
        """Joint name -> value (rad or m), in model order (see :func:`joint_names`)."""
        q = self.joint_values()
        cols = [c for c, j in enumerate(JOINTS) if chord == "prismatic" or j != "d3"]
        values = q[:, cols].ravel()
        return dict(zip(joint_names(self.n, chord), (float(v) for v in values), strict=True))

    def joint_limits(self) -> FloatArray:
        """Lower and upper limit of each joint, shape (n, 5, 2) (rad, m); inf where unlimited.

        With ``hmax = limit_angle / 2``, a section bent by at most the limit angle has
        ``theta1`` in ``[-pi/2 - hmax, -pi/2 + hmax]``, ``theta2`` and ``theta3`` in
        ``[-hmax, hmax]``, ``theta4`` in ``[pi/2 - hmax, pi/2 + hmax]`` (the box around the
        cone of reachable chords; for a limit above pi, ``theta1`` and ``theta4`` are only
        bounded by ``[-pi, pi]``) and the chord ``d3`` in ``[0, rest_length]``.
        """
        n = self.n
        lim = np.empty((n, 5, 2))
        lim[:, 2, 0] = 0.0
        lim[:, 2, 1] = self.rest
        if self.limit_angle is None:
            lim[:, [0, 1, 3, 4], 0] = -np.inf
            lim[:, [0, 1, 3, 4], 1] = np.inf
            return lim
        hmax = 0.5 * self.limit_angle
        h2 = min(hmax, 0.5 * math.pi)
        lim[:, 1] = lim[:, 3] = (-h2, h2)
        if hmax <= 0.5 * math.pi:
            lim[:, 0] = (-0.5 * math.pi - hmax, -0.5 * math.pi + hmax)
            lim[:, 4] = (0.5 * math.pi - hmax, 0.5 * math.pi + hmax)
        else:
            lim[:, 0] = lim[:, 4] = (-math.pi, math.pi)
        return lim


# --------------------------------------------------------------------------------------------------
# resolving sources

Source = Union[str, "os.PathLike[str]", "Scenario", "Result", ExportState]
At = str | float


def _parse_at(at: At, duration: float, flag: str) -> tuple[float, str]:
    """``at`` -> (time in s, label)."""
    from tendrilsim.units import to_si

    if isinstance(at, str):
        s = at.strip()
        if s.lower() in ("initial", "final"):
            return (0.0 if s.lower() == "initial" else duration), s.lower()
        try:
            t = float(s)
        except ValueError:
            t = to_si(s, "time", flag)
    elif isinstance(at, (int, float)) and not isinstance(at, bool):
        t = float(at)
    else:
        raise InputError(f"{flag}: expected 'initial', 'final' or a time, got {at!r}")
    if not math.isfinite(t) or t < 0.0 or t > duration * (1.0 + 1e-12) + 1e-12:
        raise InputError(
            f"{flag}: {at!r} is outside the run (0 s to {duration:.6g} s); use 'initial', "
            "'final' or a time in that range"
        )
    return min(t, duration), f"t = {t:.6g} s"


def _from_result(
    result: Result, at: At, radius: float | None, flag: str, source: str = "result"
) -> ExportState:
    summary = result.summary
    duration = float(summary["duration"])
    t, label = _parse_at(at, duration, flag)
    if label == "final":
        base, k, phi, length = result.final_state()
    else:
        base, k, phi, length = result.state_at(t)
    rest = np.asarray(result.section_length, dtype=np.float64)
    tendril = summary.get("tendril") or {}
    mcr = summary.get("min_coilable_radius")
    if "limit_angle" in tendril:
        limit: float | None = float(tendril["limit_angle"])
    else:  # results written before the summary recorded the tendril
        limit = float(rest[0] / mcr) if mcr and rest.size and rest[0] > 0 else None
    if radius is None:
        radius = float(tendril.get("radius", 0.0))
    if "supports" in summary:
        supports = tuple(summary["supports"])
    else:
        warnings.warn(
            f"{source}: the result does not record its supports (written by an older tendrilsim); "
            "the export has none",
            UserWarning,
            stacklevel=3,
        )
        supports = ()
    return ExportState(
        curvature=k, phi=phi, length=length, base=base, rest_length=rest, limit_angle=limit,
        radius=0.0 if radius is None else radius, supports=supports,
        name=str(summary.get("scenario", "tendril")), label=label, time=t,
    )  # fmt: skip


def _spec_dict(spec: Any) -> dict[str, Any]:
    d: dict[str, Any] = spec.model_dump()
    return d


def _from_scenario(scenario: Scenario, at: At, radius: float | None, flag: str) -> ExportState:
    from tendrilsim.behaviour.simulator import simulate

    state = _from_result(simulate(scenario), at, None, flag)
    td = scenario.tendril
    return ExportState(
        curvature=state.curvature, phi=state.phi, length=state.length, base=state.base,
        rest_length=state.rest, limit_angle=td.limit_angle,
        radius=td.radius if radius is None else radius,
        supports=tuple(_spec_dict(s) for s in scenario.support),
        name=scenario.name, label=state.label, time=state.time,
    )  # fmt: skip


def _load_path(path: Path, what: str) -> Scenario | Result:
    from tendrilsim.result import load_result
    from tendrilsim.scenario import load_scenario

    if path.is_dir():
        return load_result(path)
    if path.is_file() and path.name in ("summary.json", "result.npz"):
        return load_result(path.parent)
    if not path.exists():
        raise InputError(
            f"{what}: {str(path)!r}: no such file or folder (expected a scenario file or a "
            "result folder)"
        )
    try:
        return load_scenario(path)
    except InputError as exc:
        unreadable = ("not valid TOML", "binary file", "UTF-16", "is not UTF-8")
        if path.suffix.lower() != ".toml" and any(u in p for p in exc.problems for u in unreadable):
            raise InputError(
                f"{what}: {str(path)!r} is neither a scenario file (TOML) nor a result folder "
                "(with result.npz and summary.json)"
            ) from None
        raise


def export_state(
    source: Source, at: At = "final", *, radius: float | None = None, flag: str = "at"
) -> ExportState:
    """Resolve a scenario, result or path, and a time, into the state to export.

    Parameters
    ----------
    source : Scenario, Result, ExportState, str or path
        A validated scenario (it is simulated), a result, a state (returned as is, with
        ``radius`` applied), or the path of a scenario file (TOML) or a result folder.
    at : {"initial", "final"} or float or str
        The state: the start or the end of the run, or a time in s (a float, or a string with
        units such as ``"10 s"``; a plain number string is in s). Must lie in the run.
    radius : float, optional
        Tendril radius, m. Default: the scenario's ``tendril.radius``; for a result, the radius
        its summary records (``summary["tendril"]["radius"]``; 0 for older results).
    flag : str
        Name of the option in error messages (``"--at"`` for the command line).

    Returns
    -------
    ExportState

    Raises
    ------
    InputError
        If the source is neither a scenario nor a result, or ``at`` is not in the run.
    """
    from tendrilsim.result import Result
    from tendrilsim.scenario import Scenario

    if isinstance(source, ExportState):
        if radius is None:
            return source
        return dataclasses.replace(source, radius=radius)
    if isinstance(source, (str, os.PathLike)):
        what = "source"
        loaded = _load_path(Path(source), what)
        if isinstance(loaded, Result):
            return _from_result(loaded, at, radius, flag, str(source))
        return _from_scenario(loaded, at, radius, flag)
    if isinstance(source, Result):
        return _from_result(source, at, radius, flag)
    if isinstance(source, Scenario):
        return _from_scenario(source, at, radius, flag)
    raise TypeError(
        "source must be a Scenario, a Result, an ExportState or a path, got "
        f"{type(source).__name__}"
    )
