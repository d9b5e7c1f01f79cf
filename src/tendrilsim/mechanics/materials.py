"""Shape-memory-alloy materials: the paper's Table 3 NiTi and trained Flexinol wire as presets;
user materials from files.

A material file is TOML with quantities that carry units (converted by
:func:`tendrilsim.units.to_si`, the one place units are parsed)::

    name = "my NiTi"
    [properties]
    density = "6.45 g/cm^3"
    resistivity_austenite = "82 microohm * cm"
    resistivity_martensite = "76 microohm * cm"
    specific_heat = "322 J/(kg*K)"
    latent_heat = "24.2 J/g"
    austenite_start = "68 degC"
    austenite_finish = "80 degC"
    martensite_start = "52 degC"
    martensite_finish = "42 degC"
    shear_modulus_austenite = "28.2 GPa"   # optional
    shear_modulus_martensite = "10.5 GPa"  # optional
    [sources]                              # optional, free text per property
    density = "datasheet X"

The shipped presets are ``src/tendrilsim/data/materials/nitinol_table3.toml`` (the default: the
paper's Table 3 with Brinson's 1993 annealed-NiTi detwinning constants) and ``flexinol.toml``
(Dynalloy's trained Flexinol LT actuator wire: detwinning derived from the vendor's 70 MPa / 4 %
rule, docs/design.md); their comments name the source of every value.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from tendrilsim import _toml
from tendrilsim.errors import InputError
from tendrilsim.units import to_si

__all__ = [
    "MATERIALS",
    "SMAMaterial",
    "flexinol",
    "get_material",
    "load_material",
    "nitinol_table3",
]

#: property name -> (dimension for :func:`to_si`, required)
_PROPERTIES: dict[str, tuple[str, bool]] = {
    "density": ("density", True),
    "resistivity_austenite": ("resistivity", True),
    "resistivity_martensite": ("resistivity", True),
    "specific_heat": ("specific_heat", True),
    "latent_heat": ("specific_energy", True),
    "austenite_start": ("temperature", True),
    "austenite_finish": ("temperature", True),
    "martensite_start": ("temperature", True),
    "martensite_finish": ("temperature", True),
    "shear_modulus_austenite": ("pressure", False),
    "shear_modulus_martensite": ("pressure", False),
    "allowed_shear_stress": ("pressure", False),
    "recovery_stress": ("pressure", False),
    # the force element (tendrilsim.mechanics.sma.SMASpring, SMAWireActuator)
    "young_modulus_austenite": ("pressure", False),
    "young_modulus_martensite": ("pressure", False),
    "poisson_ratio": ("dimensionless", False),
    "max_transformation_strain": ("dimensionless", False),
    "detwinning_start_stress": ("pressure", False),
    "detwinning_finish_stress": ("pressure", False),
    "stress_rate_austenite": ("stress_per_temperature", False),
    "stress_rate_martensite": ("stress_per_temperature", False),
    "deformation_stress": ("pressure", False),
    "max_temperature": ("temperature", False),
    "long_life_strain": ("dimensionless", False),
}

#: preset name -> data file under ``tendrilsim/data/materials``
MATERIALS: dict[str, str] = {
    "nitinol_table3": "nitinol_table3.toml",
    "flexinol": "flexinol.toml",
}


@dataclass(frozen=True)
class SMAMaterial:
    """A shape-memory alloy for the electro-thermal model. All values SI.

    Attributes
    ----------
    name : str
    density : float, kg/m^3
    resistivity_austenite, resistivity_martensite : float, ohm m
    specific_heat : float, J/(kg K)
        ``c`` of Eq. (11) (Table 3's "epsilon").
    latent_heat : float, J/kg
        Heat absorbed by the martensite -> austenite transformation (released on the way back).
    austenite_start, austenite_finish, martensite_start, martensite_finish : float, K
        ``As < Af``, ``Mf < Ms``, ``Mf < As`` and ``Ms < Af`` (stress-free).
    shear_modulus_austenite, shear_modulus_martensite : float or None, Pa
    allowed_shear_stress : float or None, Pa
        Largest shear stress a spring of the alloy may carry in service (bounds a spring's force,
        :func:`tendrilsim.mechanics.spring_force_limit`).
    recovery_stress : float or None, Pa
        Largest tensile stress the alloy recovers against when heated (blocked recovery).
    young_modulus_austenite, young_modulus_martensite : float or None, Pa
        Tensile moduli of the phases; without them ``2 (1 + nu) G`` of the shear moduli.
    poisson_ratio : float
        ``nu`` (default 0.33), relating the tensile and shear moduli.
    max_transformation_strain : float or None
        ``eps_L``: the largest tensile strain that detwinned martensite holds and recovers on
        heating (Brinson 1993: 0.067).
    detwinning_start_stress, detwinning_finish_stress : float or None, Pa
        Tensile stresses between which cold martensite detwins (``sigma_s^cr``, ``sigma_f^cr``).
    stress_rate_austenite, stress_rate_martensite : float or None, Pa/K
        Clausius-Clapeyron slopes ``C_A``, ``C_M``: under a tensile stress ``sigma`` the
        transformation temperatures move up by ``sigma / C`` (``As, Af`` by ``C_A``; ``Ms, Mf`` by
        ``C_M``).
    deformation_stress : float or None, Pa
        The vendor's "cooling deformation" stress: the bias a cold wire needs to be stretched back
        (Dynalloy: 70 MPa); ``allowed_shear_stress`` is its heating-pull rule (172 MPa).
    max_temperature : float or None, K
        The documented safe temperature of the alloy: a run that heats it above ends as
        ``overheated``.
    long_life_strain : float or None
        The largest transformation (recoverable) strain for a long cycle life (a few % for NiTi,
        against the ``max_transformation_strain`` it recovers once): the service limit that
        :func:`tendrilsim.mechanics.sma.actuator_design` checks a stroke against.
    sources : dict of str
        Where each value comes from.
    """

    name: str
    density: float
    resistivity_austenite: float
    resistivity_martensite: float
    specific_heat: float
    latent_heat: float
    austenite_start: float
    austenite_finish: float
    martensite_start: float
    martensite_finish: float
    shear_modulus_austenite: float | None = None
    shear_modulus_martensite: float | None = None
    allowed_shear_stress: float | None = None
    recovery_stress: float | None = None
    young_modulus_austenite: float | None = None
    young_modulus_martensite: float | None = None
    poisson_ratio: float = 0.33
    max_transformation_strain: float | None = None
    detwinning_start_stress: float | None = None
    detwinning_finish_stress: float | None = None
    stress_rate_austenite: float | None = None
    stress_rate_martensite: float | None = None
    deformation_stress: float | None = None
    max_temperature: float | None = None
    long_life_strain: float | None = None
    sources: dict[str, str] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        problems = []
        for key in ("density", "resistivity_austenite", "resistivity_martensite", "specific_heat"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v > 0):
                problems.append(f"{key}: must be a finite value > 0, got {v!r}")
        if not (math.isfinite(self.latent_heat) and self.latent_heat >= 0):
            problems.append(f"latent_heat: must be a finite value >= 0, got {self.latent_heat!r}")
        for key in (
            "shear_modulus_austenite",
            "shear_modulus_martensite",
            "allowed_shear_stress",
            "recovery_stress",
            "young_modulus_austenite",
            "young_modulus_martensite",
            "max_transformation_strain",
            "detwinning_start_stress",
            "detwinning_finish_stress",
            "stress_rate_austenite",
            "stress_rate_martensite",
            "deformation_stress",
            "max_temperature",
            "long_life_strain",
        ):
            v = getattr(self, key)
            if v is not None and not (math.isfinite(v) and v > 0):
                problems.append(f"{key}: must be > 0 if given, got {v!r}")
        el, eL = self.long_life_strain, self.max_transformation_strain
        if el is not None and eL is not None and el > eL:
            problems.append(
                f"long_life_strain ({el:.4g}) must not exceed max_transformation_strain ({eL:.4g})"
            )
        if not (math.isfinite(self.poisson_ratio) and -1.0 < self.poisson_ratio < 0.5):
            problems.append(f"poisson_ratio: must be in (-1, 0.5), got {self.poisson_ratio!r}")
        ds, df = self.detwinning_start_stress, self.detwinning_finish_stress
        if ds is not None and df is not None and not ds < df:
            problems.append(
                f"detwinning_start_stress ({ds / 1e6:.4g} MPa) must be below "
                f"detwinning_finish_stress ({df / 1e6:.4g} MPa)"
            )
        As, Af = self.austenite_start, self.austenite_finish
        Ms, Mf = self.martensite_start, self.martensite_finish
        for key, v in (("austenite_start", As), ("austenite_finish", Af)):
            if not (math.isfinite(v) and v > 0):
                problems.append(f"{key}: must be a finite temperature above 0 K, got {v!r}")
        for key, v in (("martensite_start", Ms), ("martensite_finish", Mf)):
            if not (math.isfinite(v) and v > 0):
                problems.append(f"{key}: must be a finite temperature above 0 K, got {v!r}")
        if not problems:

            def c(t: float) -> str:
                return f"{t - 273.15:.4g} degC"

            if not As < Af:
                problems.append(
                    f"austenite_start ({c(As)}) must be below austenite_finish ({c(Af)})"
                )
            if not Mf < Ms:
                problems.append(
                    f"martensite_finish ({c(Mf)}) must be below martensite_start ({c(Ms)})"
                )
            if not Mf < As:
                problems.append(
                    f"martensite_finish ({c(Mf)}) must be below austenite_start ({c(As)})"
                )
            if not Ms < Af:
                problems.append(
                    f"martensite_start ({c(Ms)}) must be below austenite_finish ({c(Af)})"
                )
        if problems:
            raise InputError([f"material {self.name!r}: {p}" for p in problems])

    def resistivity(self, martensite_fraction: float) -> float:
        """Resistivity (ohm m) of a mixture: linear in the martensite fraction ``xi`` in [0, 1]."""
        xi = min(max(martensite_fraction, 0.0), 1.0)
        return xi * self.resistivity_martensite + (1.0 - xi) * self.resistivity_austenite

    @property
    def young_austenite(self) -> float | None:
        """Tensile modulus of austenite, Pa (given, or ``2 (1 + nu) G_A``; None if neither)."""
        if self.young_modulus_austenite is not None:
            return self.young_modulus_austenite
        g = self.shear_modulus_austenite
        return None if g is None else 2.0 * (1.0 + self.poisson_ratio) * g

    @property
    def young_martensite(self) -> float | None:
        """Tensile modulus of martensite, Pa (given, or ``2 (1 + nu) G_M``; None if neither)."""
        if self.young_modulus_martensite is not None:
            return self.young_modulus_martensite
        g = self.shear_modulus_martensite
        return None if g is None else 2.0 * (1.0 + self.poisson_ratio) * g

    @property
    def shear_austenite(self) -> float | None:
        """Shear modulus of austenite, Pa (given, or ``E_A / (2 (1 + nu))``)."""
        if self.shear_modulus_austenite is not None:
            return self.shear_modulus_austenite
        e = self.young_modulus_austenite
        return None if e is None else e / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def shear_martensite(self) -> float | None:
        """Shear modulus of martensite, Pa (given, or ``E_M / (2 (1 + nu))``)."""
        if self.shear_modulus_martensite is not None:
            return self.shear_modulus_martensite
        e = self.young_modulus_martensite
        return None if e is None else e / (2.0 * (1.0 + self.poisson_ratio))

    def temperature_shift(self, stress: float) -> tuple[float, float]:
        """How far a tensile ``stress`` (Pa, >= 0) moves the transformation temperatures, K.

        Returns ``(dT_austenite, dT_martensite) = (sigma / C_A, sigma / C_M)``
        (Clausius-Clapeyron); ``(0, 0)`` for a material without the slopes (stress-free model).
        """
        s = max(float(stress), 0.0)
        ca, cm = self.stress_rate_austenite, self.stress_rate_martensite
        return (0.0 if ca is None else s / ca, 0.0 if cm is None else s / cm)

    def at_stress(self, stress: float) -> SMAMaterial:
        """A copy whose transformation temperatures are those under a constant tensile ``stress``.

        ``As, Af`` move up by ``sigma / C_A`` and ``Ms, Mf`` by ``sigma / C_M``
        (:meth:`temperature_shift`): an actuator under a dead load transforms, heating and cooling,
        as the stress-free model of this copy.
        """
        da, dm = self.temperature_shift(stress)
        if da == 0.0 and dm == 0.0:
            return self
        # not dataclasses.replace: the stress-free orderings (Mf < As, Ms < Af) need not hold
        # under stress (with C_M < C_A the lines cross, above ~500 MPa for the preset), and an
        # Af above max_temperature makes the run overheated, not the material invalid
        out = copy.copy(self)
        for name, dT in (
            ("austenite_start", da),
            ("austenite_finish", da),
            ("martensite_start", dm),
            ("martensite_finish", dm),
        ):
            object.__setattr__(out, name, getattr(self, name) + dT)
        return out

    def with_transformation(
        self,
        *,
        austenite_start: float | None = None,
        austenite_finish: float | None = None,
        martensite_start: float | None = None,
        martensite_finish: float | None = None,
    ) -> SMAMaterial:
        """A copy with some transformation temperatures (K) replaced; the rest kept."""
        changes: dict[str, Any] = {
            k: v
            for k, v in {
                "austenite_start": austenite_start,
                "austenite_finish": austenite_finish,
                "martensite_start": martensite_start,
                "martensite_finish": martensite_finish,
            }.items()
            if v is not None
        }
        return dataclasses.replace(self, **changes)

    def shifted(self, austenite_finish: float) -> SMAMaterial:
        """A copy whose four transformation temperatures move together so that ``Af`` is given.

        Keeps the transformation widths and the hysteresis; a quick way to model "the same alloy
        with a transition temperature of X" when only one temperature is known.
        """
        dT = austenite_finish - self.austenite_finish
        return dataclasses.replace(
            self,
            austenite_start=self.austenite_start + dT,
            austenite_finish=austenite_finish,
            martensite_start=self.martensite_start + dT,
            martensite_finish=self.martensite_finish + dT,
        )

    def to_dict(self) -> dict[str, Any]:
        """The SI values as a dict (for JSON); ``sources`` included."""
        return dataclasses.asdict(self)


def _from_mapping(data: dict[str, Any], origin: str) -> SMAMaterial:
    if not isinstance(data, dict):
        raise InputError(f"{origin}: expected a table with [properties], got {type(data).__name__}")
    props = data.get("properties")
    if not isinstance(props, dict):
        raise InputError(f"{origin}: missing the [properties] table")
    problems: list[str] = []
    values: dict[str, Any] = {}
    for key, (dimension, required) in _PROPERTIES.items():
        if key not in props:
            if required:
                problems.append(f"{origin}: properties.{key} is missing (a {dimension})")
            continue
        try:
            values[key] = to_si(props[key], dimension, f"{origin}: properties.{key}")
        except InputError as exc:
            problems.extend(exc.problems)
    unknown = sorted(set(props) - set(_PROPERTIES))
    if unknown:
        problems.append(f"{origin}: unknown properties {unknown}; allowed: {sorted(_PROPERTIES)}")
    sources = data.get("sources", {})
    if not isinstance(sources, dict):
        problems.append(f"{origin}: [sources] must be a table of strings")
        sources = {}
    Tmax, Af = values.get("max_temperature"), values.get("austenite_finish")
    if Tmax is not None and Af is not None and not Tmax > Af:
        # a file's safe temperature below its own Af is a typo (a stress may later raise Af
        # above it: that run is then overheated, not refused)
        problems.append(
            f"{origin}: properties.max_temperature ({Tmax - 273.15:.4g} degC) must be above "
            f"austenite_finish ({Af - 273.15:.4g} degC)"
        )
    if problems:
        raise InputError(problems)
    name = str(data.get("name", origin))
    return SMAMaterial(name=name, sources={str(k): str(v) for k, v in sources.items()}, **values)


def load_material(path: str | Path) -> SMAMaterial:
    """Read a user material from a TOML file (format in the module docstring).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    SMAMaterial

    Raises
    ------
    InputError
        If the file cannot be read or parsed, a property is missing, unknown, or has the wrong
        unit, or the values are inconsistent (e.g. ``As >= Af``).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"material file {str(p)!r}: cannot read it ({exc.strerror})") from exc
    try:
        data = _toml.loads(text)
    except _toml.TOMLDecodeError as exc:
        raise InputError(f"material file {str(p)!r}: not valid TOML ({exc})") from exc
    return _from_mapping(data, f"material file {str(p)!r}")


def nitinol_table3() -> SMAMaterial:
    """The paper's Table 3 NiTi, completed with the typical values named in its data file."""
    return get_material("nitinol_table3")


def flexinol() -> SMAMaterial:
    """Dynalloy's trained Flexinol LT (70 degC) actuator wire: vendor data, detwinning derived
    from the vendor's 70 MPa / about 4 % rule (sources in its data file and docs/design.md).

    Examples
    --------
    >>> m = flexinol()
    >>> m.detwinning_start_stress / 1e6, m.detwinning_finish_stress / 1e6   # MPa
    (28.7, 70.0)
    >>> m.max_transformation_strain, round(m.austenite_start - 273.15, 2)   # 4 %, the 70 degC LT
    (0.04, 70.0)
    """
    return get_material("flexinol")


@cache
def _preset(key: str) -> SMAMaterial:
    text = (
        resources.files("tendrilsim")
        .joinpath("data", "materials", MATERIALS[key])
        .read_text(encoding="utf-8")
    )
    return _from_mapping(_toml.loads(text), f"material preset {key!r}")


def get_material(name_or_path: str | Path) -> SMAMaterial:
    """A preset by name (see :data:`MATERIALS`) or a user material file by path.

    Raises
    ------
    InputError
        For an unknown preset name that is not an existing file.
    """
    key = str(name_or_path)
    if key in MATERIALS:
        return _preset(key)
    p = Path(key)
    if p.suffix.lower() == ".toml" or p.exists():
        return load_material(p)
    raise InputError(
        f"material: unknown preset {key!r}; presets: {sorted(MATERIALS)} "
        "(or a path to a .toml file)"
    )
