"""The typed summary: the keys of summary.json, and each unit stated once."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import BaseModel, ValidationError

import tendrilsim
from tendrilsim.summary import FreeCoilingInfo, SupportInfo, quantity, units_table

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: the keys of summary.json as tendrilsim 0.1 wrote them (format 1): readers rely on them
KEYS_0_1 = [
    "format_version", "scenario", "outcome", "outcome_meaning", "method", "sections", "length",
    "duration", "support", "supports", "first_contact", "capstan", "contact_sections",
    "touch_order", "report_tolerance", "coils", "wrapped_length", "wrapped_circumferences",
    # the coiling law's entries (docs/scenario.md, "Coiling laws")
    "coiling_law", "min_turns", "bending", "coil_gap", "self_distance",
    "min_coilable_radius", "tendril", "free_coiling", "final", "events", "phases", "units",
]  # fmt: skip
UNITS_0_1 = {
    "length": "m", "arclength": "m", "point": "m", "time": "s", "duration": "s",
    "wrapped_length": "m", "curvature": "1/m", "phi": "rad", "base_transform": "m (translation)",
    "l0": "m", "l1": "m", "pull_distance": "m", "stiffness": "N/m", "pull_force": "N",
    "radius": "m", "diameter": "m", "min_clearance": "m", "section_length": "m",
    "limit_angle": "rad", "coils": "turns about the support axis (wrap angle / 2 pi)",
    "wrapped_circumferences": "wrapped length / support circumference", "wrap_angle": "rad",
    "holding_ratio": "1 (tension at the first contact / tension at the tip)",
    "coil_diameter": "m", "wire_diameter": "m",
}  # fmt: skip


def test_summary_json_keeps_its_keys_and_units() -> None:
    r = tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))
    assert list(r.summary) == KEYS_0_1
    for k, u in UNITS_0_1.items():
        assert r.summary["units"][k] == u
    # the support and the free coiling leave out what does not apply (no shear modulus here)
    assert set(r.summary["support"]) == {"index", "kind", "name", "radius", "diameter"}
    assert "stiffness" not in r.summary["free_coiling"]
    r2 = tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case2.toml"))
    assert list(r2.summary) == KEYS_0_1


def test_optional_entries_are_left_out_not_null() -> None:
    assert SupportInfo(index=0, kind="sphere", name=None).model_dump() == {
        "index": 0, "kind": "sphere", "name": None,
    }  # fmt: skip
    fc = FreeCoilingInfo(
        l0=1.0, n_c=1.0, l1=0.1, pull_distance=0.9, coil_diameter=0.1, wire_diameter=0.01,
        packing=1.0, done=False, stiffness=2.0, pull_force=1.8,
    )  # fmt: skip
    assert fc.model_dump()["stiffness"] == 2.0


def test_a_field_name_has_one_unit() -> None:
    class A(BaseModel):
        x: float = quantity("m")

    class B(BaseModel):
        a: A
        x: float = quantity("s")

    with pytest.raises(ValueError, match="x: units 'm' and 's'"):
        units_table(B)


def test_unknown_summary_entries_are_rejected() -> None:
    with pytest.raises(ValidationError, match="extra"):
        SupportInfo(index=0, kind="cylinder", name=None, colour="red")  # type: ignore[call-arg]
