"""The defaults tables of docs/scenario.md against the scenario schema (pydantic models).

Every field of ``[tendril]``, ``[tendril.material]``, ``[free_coiling]``, ``[circumnutation]``,
``[coiling]``, ``[output]`` and the top level is in its table and nothing else is; a field the
schema requires is ``required`` in the table; a plain default (a quoted quantity, a number, a
name, ``true``/``false``) is the schema's default converted by ``tendrilsim.units``; ``none`` is a
default of None. The few defaults that depend on other fields are listed in ``DERIVED`` with what
the table must say and what a scenario without the field gets, which is checked by loading one.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel

from tendrilsim import scenario as S
from tendrilsim.scenario import scenario_from_dict
from tendrilsim.units import dimension_of, to_si

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "scenario.md").read_text()
CASE1 = tomllib.loads((ROOT / "examples" / "paper_case1.toml").read_text())

TABLES: dict[str, type[BaseModel]] = {
    "top level": S.Scenario,
    "[tendril]": S.Tendril,
    "[tendril.material]": S.TendrilMaterial,
    "[free_coiling]": S.FreeCoiling,
    "[circumnutation]": S.Circumnutation,
    "[coiling]": S.Coiling,
    "[output]": S.Output,
}
#: the Scenario's own fields that are tables, not values
_SUBTABLES = {"tendril", "free_coiling", "circumnutation", "coiling", "support", "output",
              "material"}  # fmt: skip

#: (table, field) -> (words the table's default cell holds, the value a scenario without the
#: field gets, as a function of case 1's scenario)
DERIVED: dict[tuple[str, str], tuple[str, Any]] = {
    ("[free_coiling]", "wire_diameter"): ("2 * tendril.radius", lambda sc: 2 * sc.tendril.radius),
    ("[free_coiling]", "allowed_shear_stress"): ("the NiTi material's", lambda sc: None),
    ("[free_coiling]", "recovery_stress"): ("the NiTi material's", lambda sc: None),
    ("[coiling]", "report_tolerance"): ('"5 %"` of a section', lambda sc: None),
    ("[coiling]", "pitch"): ("the tendril's diameter", lambda sc: None),
}


def _table(title: str) -> dict[str, str]:
    """``field -> default cell`` of the table under the heading ``### `title` `` (or ``### top
    level``)."""
    head = "### top level" if title == "top level" else f"### `{title}`"
    start = DOC.index(head)
    rows: dict[str, str] = {}
    for line in DOC[start:].splitlines()[1:]:
        if line.startswith("#"):
            break
        m = re.match(r"\| `([a-z_]+)` \| (.*?) \|", line)
        if m:
            rows[m.group(1)] = m.group(2).strip()
    return rows


def _plain(cell: str) -> Any:
    """The value of a plain default cell, SI; raises ValueError for anything else."""
    if cell == "none":
        return None
    if cell == "required":
        raise ValueError(cell)
    text = cell.strip("`")
    if "`" in text:
        raise ValueError(cell)
    if text in ("true", "false"):
        return text == "true"
    if text.startswith('"') and text.endswith('"'):
        inner = text[1:-1]
        dim = dimension_of(inner) if re.match(r"^-?[0-9.]", inner) else None
        return to_si(inner, dim, "doc") if dim else inner
    return float(text)


@pytest.mark.parametrize("title", sorted(TABLES))
def test_a_defaults_table_is_the_schema(title: str) -> None:
    model = TABLES[title]
    rows = _table(title)
    fields = {k: f for k, f in model.model_fields.items() if k not in _SUBTABLES}
    assert set(rows) == set(fields), f"{title}: documented {sorted(rows)}, schema {sorted(fields)}"
    for name, info in fields.items():
        cell = rows[name]
        derived = DERIVED.get((title, name))
        if derived is not None:
            words, _ = derived
            assert words in cell, f"{title} {name}: {cell!r} should say {words!r}"
            continue
        if info.is_required():
            assert cell.startswith("required"), f"{title} {name}: required, documented {cell!r}"
            continue
        default = info.get_default(call_default_factory=True)
        if isinstance(default, str):  # a name ("3d" is not three days)
            assert cell == f'`"{default}"`', (
                f"{title} {name}: documented {cell}, schema {default!r}"
            )
            continue
        got = _plain(cell)
        if isinstance(default, float) and got is not None and not isinstance(got, str):
            assert math.isclose(got, default, rel_tol=1e-9), f"{title} {name}: {cell} != {default}"
        else:
            assert got == default, f"{title} {name}: documented {cell}, schema {default!r}"


def test_the_derived_defaults_are_what_a_scenario_gets() -> None:
    sc = scenario_from_dict(CASE1)
    tables = {"[free_coiling]": sc.free_coiling, "[coiling]": sc.coiling}
    for (title, name), (_, value) in DERIVED.items():
        assert getattr(tables[title], name) == pytest.approx(value(sc)), (title, name)
    # the law: tight, or elastic where the rest curvature is known
    assert sc.coiling.law == "tight"
    d = {**CASE1, "coiling": {**CASE1["coiling"], "rest_curvature": "600 1/m"}}
    assert scenario_from_dict(d).coiling.law == "elastic"
