"""The paper's three SMA proof-of-concept devices (section 4.2) as presets, and their evaluation.

Each preset records what the paper states and what we had to assume (see
``docs/paper-comparison.md``):

``coiling-wire`` (4.2.1)
    NiTi wire 100 mm x 0.5 mm, "transition temperature, i.e. 80 degC, from room temperature in
    about 3 s", computed current 1.3-1.4 A (Eq. 11).
``section-module`` (4.2.1)
    2D section bent by NiTi helical springs of 750 um wire, 6 mm outer diameter, 29 mm long when
    active; transition at about 55 degC; driven with "2 A for 10 s"; hinge of about 17 deg.
``free-coiling`` (4.2.2)
    NiTi element 200 mm x 1 mm with two opposite helices and a perversion; transition at
    80-90 degC; "2.5 A to reach the transition phase in few seconds"; about 100 mm of stroke.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from tendrilsim.errors import InputError
from tendrilsim.mechanics.materials import SMAMaterial, nitinol_table3
from tendrilsim.mechanics.sma._model import (
    DEFAULT_AMBIENT,
    CurrentStep,
    SMAResult,
    current_for_time,
    parse_current_profile,
    simulate_sma,
)
from tendrilsim.mechanics.sma._wire import SMAWire, adiabatic_current, adiabatic_time

__all__ = ["DEVICES", "DeviceReport", "SMADevice", "evaluate_device", "get_device"]

_C0 = 273.15


@dataclass(frozen=True)
class SMADevice:
    """One of the paper's SMA devices. SI units.

    Attributes
    ----------
    name, title : str
    section : str
        Where in the paper.
    wire_diameter, wire_length : float, m
    material : SMAMaterial
        With the device's transformation temperatures.
    target : float, K
        The paper's "transition temperature" (taken as ``Af``).
    current : float, A
        The paper's current (the middle of its range for the coiling wire).
    profile : tuple of CurrentStep
        The paper's drive.
    paper_time : float or None, s
        The time the paper wants the transformation done in.
    stroke : float or None
        The paper's full stroke (m, or rad for a hinge), scaled by the progress.
    stroke_unit : str
        ``"m"`` or ``"rad"``.
    claims : tuple of str
        What the paper says, quoted or paraphrased.
    assumptions : tuple of str
        What we had to choose.
    coil_diameter : float or None
        A spring's mean coil diameter, m (None: a straight wire).
    trained_length : float or None
        A spring's hot (zero-force) length, m: the length it is trained at, close-wound.
    """

    name: str
    title: str
    section: str
    wire_diameter: float
    wire_length: float
    material: SMAMaterial
    target: float
    current: float
    profile: tuple[CurrentStep, ...]
    paper_time: float | None
    stroke: float | None
    stroke_unit: str
    claims: tuple[str, ...]
    assumptions: tuple[str, ...]
    ambient: float = DEFAULT_AMBIENT
    coil_diameter: float | None = None
    trained_length: float | None = None

    @property
    def wire(self) -> SMAWire:
        """The device's wire."""
        return SMAWire(self.wire_diameter, self.wire_length, self.material)


def _devices() -> dict[str, SMADevice]:
    niti = nitinol_table3()
    # Spring of the section module: 750 um wire, 6 mm outer diameter -> D = 5.25 mm; 29 mm long when
    # active, taken as close-wound: n_c = 29 / 0.75 = 38.7 coils, wire length n_c pi D = 0.638 m.
    d_s, D_s, l_s = 0.75e-3, 6.0e-3 - 0.75e-3, 29.0e-3
    n_s = l_s / d_s
    return {
        "coiling-wire": SMADevice(
            name="coiling-wire",
            title="coiling/uncoiling NiTi wire, 100 mm x 0.5 mm",
            section="4.2.1, Fig. 10",
            wire_diameter=0.5e-3,
            wire_length=0.1,
            material=niti,
            target=_C0 + 80.0,
            current=1.35,
            profile=tuple(parse_current_profile("1.35 A for 3 s")),
            paper_time=3.0,
            stroke=None,
            stroke_unit="",
            claims=(
                "0.5 mm wire to the transition temperature, 80 degC, from room temperature in "
                "about 3 s",
                "Eq. (11) gives a current of about 1.3-1.4 A",
            ),
            assumptions=(
                "room temperature 25 degC",
                "Af = 80 degC (the paper's transition temperature); As 68, Ms 52, Mf 42 degC",
                "1.35 A, the middle of the paper's range",
            ),
        ),
        "section-module": SMADevice(
            name="section-module",
            title="2D section module bent by NiTi springs (750 um wire)",
            section="4.2.1, Fig. 11",
            wire_diameter=d_s,
            wire_length=n_s * math.pi * D_s,
            material=niti.with_transformation(
                austenite_start=_C0 + 45.0,
                austenite_finish=_C0 + 55.0,
                martensite_start=_C0 + 38.0,
                martensite_finish=_C0 + 30.0,
            ),
            target=_C0 + 55.0,
            current=2.0,
            profile=tuple(parse_current_profile("2 A for 10 s")),
            paper_time=10.0,
            stroke=math.radians(17.0),
            stroke_unit="rad",
            claims=(
                "NiTi helical springs: 750 um wire, 6 mm outer diameter, 29 mm long when active, "
                "mounted stretched to 36 mm",
                "transition temperature about 55 degC",
                "a timer keeps the power on, e.g. 2 A for 10 s",
                "the central hinge allows about 17 deg",
            ),
            assumptions=(
                "room temperature 25 degC",
                "Af = 55 degC, As 45, Ms 38, Mf 30 degC (a hysteresis narrow enough that the "
                "springs reset at room temperature, as the module's repeated use implies)",
                f"spring close-wound when active: {n_s:.1f} coils of mean diameter "
                f"{D_s * 1e3:.2f} mm, wire length {n_s * math.pi * D_s * 1e3:.0f} mm",
                "each spring is cooled like a straight horizontal wire (its coils shade each "
                "other, so the real loss is somewhat lower)",
            ),
            coil_diameter=D_s,
            trained_length=l_s,
        ),
        "free-coiling": SMADevice(
            name="free-coiling",
            title="free-coiling NiTi element with a perversion, 200 mm x 1 mm",
            section="4.2.2, Fig. 12",
            wire_diameter=1.0e-3,
            wire_length=0.2,
            material=niti.with_transformation(
                austenite_start=_C0 + 80.0,
                austenite_finish=_C0 + 90.0,
                martensite_start=_C0 + 64.0,
                martensite_finish=_C0 + 54.0,
            ),
            target=_C0 + 90.0,
            current=2.5,
            profile=tuple(parse_current_profile("2.5 A until finished")),
            paper_time=5.0,
            stroke=0.1,
            stroke_unit="m",
            claims=(
                "NiTi wire 200 mm long, 1 mm in diameter",
                "transition temperature about 80-90 degC",
                "2.5 A to reach the transition phase in few seconds",
                "about 100 mm between the straight and the contracted configuration",
            ),
            assumptions=(
                "room temperature 25 degC",
                "As = 80, Af = 90 degC (the paper's range); Ms 64, Mf 54 degC",
                "'few seconds' read as 5 s",
            ),
        ),
    }


class _Presets(Mapping[str, SMADevice]):
    """The presets by name, made on first use (they read the NiTi material file through pint,
    whose registry takes a quarter of a second to build: importing the robot package should not
    pay for that)."""

    def __init__(self) -> None:
        self._made: dict[str, SMADevice] | None = None

    def _all(self) -> dict[str, SMADevice]:
        if self._made is None:
            self._made = _devices()
        return self._made

    def __getitem__(self, name: str) -> SMADevice:
        return self._all()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._all())

    def __len__(self) -> int:
        return len(self._all())

    def __repr__(self) -> str:
        return f"DEVICES({sorted(self._all())})"


#: preset name -> device (a read-only mapping, made on first use)
DEVICES: Mapping[str, SMADevice] = _Presets()


def get_device(name: str) -> SMADevice:
    """The device preset ``name``; :class:`InputError` listing the presets if unknown."""
    try:
        return DEVICES[name]
    except KeyError:
        raise InputError(f"preset: unknown device {name!r}; presets: {sorted(DEVICES)}") from None


@dataclass(frozen=True)
class DeviceReport:
    """What the model says about a device (:func:`evaluate_device`). SI units.

    Attributes
    ----------
    device : SMADevice
    eq11_current : tuple of float or None, A
        Eq. (11) current to reach ``target`` in ``paper_time`` (martensite and austenite
        resistivity).
    eq11_time : float, s
        Eq. (11) time for the device current to reach ``target`` (martensite resistivity).
    eq11_time_latent : float, s
        The same, lossless, but with the latent heat of the transformation added.
    paper_drive : SMAResult
        The paper's drive (its current profile), then cooling.
    hold : SMAResult
        The device current held until the transformation finishes, then cooling.
    current_for_paper_time : float or None, A
        Constant current that finishes the transformation in ``paper_time``.
    stroke_reached : float or None
        ``stroke`` times the progress the paper's drive reaches.
    """

    device: SMADevice
    eq11_current: tuple[float, float] | None
    eq11_time: float
    eq11_time_latent: float
    paper_drive: SMAResult
    hold: SMAResult
    current_for_paper_time: float | None
    stroke_reached: float | None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (SI; non-finite values as they are: convert before dumping)."""
        dev = self.device
        return {
            "preset": dev.name,
            "title": dev.title,
            "section": dev.section,
            "wire_diameter": dev.wire_diameter,
            "length": dev.wire_length,
            "target": dev.target,
            "ambient": dev.ambient,
            "material": {k: v for k, v in dev.material.to_dict().items() if k not in ("sources",)},
            "claims": list(dev.claims),
            "assumptions": list(dev.assumptions),
            "eq11": {
                "current": None if self.eq11_current is None else self.eq11_current[0],
                "current_range": None if self.eq11_current is None else list(self.eq11_current),
                "time": self.eq11_time,
                "time_with_latent_heat": self.eq11_time_latent,
            },
            "paper_drive": {
                "profile": [[s.current, s.duration] for s in dev.profile],
                **self.paper_drive.summary(),
            },
            "hold": {"current": dev.current, **self.hold.summary()},
            "current_for_paper_time": self.current_for_paper_time,
            "paper_time": dev.paper_time,
            "stroke": dev.stroke,
            "stroke_unit": dev.stroke_unit,
            "stroke_reached": self.stroke_reached,
        }


def evaluate_device(
    device: SMADevice | str,
    *,
    h: float | None = None,
    emissivity: float = 0.0,
    ambient: float | None = None,
    current: float | None = None,
) -> DeviceReport:
    """Run Eq. (11) and the full model on a device preset.

    Parameters
    ----------
    device : SMADevice or str
        A preset or its name.
    h : float, W/(m^2 K), optional
        Constant heat-transfer coefficient; default still-air natural convection.
    emissivity : float
        Radiation (default 0).
    ambient : float, K, optional
        Default the device's (25 degC).
    current : float, A, optional
        Replace the device current (the paper's drive keeps its own profile).

    Returns
    -------
    DeviceReport
    """
    dev = get_device(device) if isinstance(device, str) else device
    Ta = dev.ambient if ambient is None else float(ambient)
    i = dev.current if current is None else float(current)
    wire = dev.wire
    mat = dev.material
    dT = dev.target - Ta
    kw: dict[str, Any] = {"ambient": Ta, "h": h, "emissivity": emissivity}
    eq11_current = None
    if dev.paper_time is not None:
        eq11_current = (
            adiabatic_current(dev.wire_diameter, dT, dev.paper_time, material=mat),
            adiabatic_current(
                dev.wire_diameter, dT, dev.paper_time, material=mat, phase="austenite"
            ),
        )
    eq11_time = adiabatic_time(dev.wire_diameter, dT, i, material=mat)
    latent = 1.0 + mat.latent_heat / (mat.specific_heat * dT)
    paper = simulate_sma(wire, list(dev.profile), **kw)
    hold = simulate_sma(wire, [(i, math.inf)], **kw)
    i_needed = None if dev.paper_time is None else current_for_time(wire, dev.paper_time, **kw)
    return DeviceReport(
        device=dev,
        eq11_current=eq11_current,
        eq11_time=eq11_time,
        eq11_time_latent=eq11_time * latent,
        paper_drive=paper,
        hold=hold,
        current_for_paper_time=i_needed,
        stroke_reached=None if dev.stroke is None else dev.stroke * paper.max_progress,
    )
