"""The defaults tables of the docs against the schemas: docs/scenario.md (tendril files),
docs/climbing.md (climber files) and docs/robot.md (robot files).

Tendril and climber files are pydantic models:
Every field of ``[tendril]``, ``[tendril.material]``, ``[free_coiling]``, ``[circumnutation]``,
``[coiling]``, ``[output]`` and the top level is in its table and nothing else is; a field the
schema requires is ``required`` in the table; a plain default (a quoted quantity, a number, a
name, ``true``/``false``) is the schema's default converted by ``tendrilsim.units``; ``none`` is a
default of None. The few defaults that depend on other fields are listed in ``DERIVED`` with what
the table must say and what a scenario without the field gets, which is checked by loading one.
Robot files are read by hand-written code: every plain default of docs/robot.md's tables is what
a robot file that leaves the field out gets, and the rows that are not plain are listed.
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
from tendrilsim.climber import _scenario as C
from tendrilsim.scenario import scenario_from_dict
from tendrilsim.units import dimension_of, to_si

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "scenario.md").read_text()
CLIMBING = (ROOT / "docs" / "climbing.md").read_text()
ROBOT = (ROOT / "docs" / "robot.md").read_text()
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


def _table(title: str, doc: str = DOC, head: str | None = None) -> dict[str, str]:
    """``field -> default cell`` of the table under the heading ``### `title` `` (or ``### top
    level``, or the line ``head``); a row of two fields (```a` or `b```) gives both."""
    if head is None:
        head = "### top level" if title == "top level" else f"### `{title}`"
    start = doc.index(head)
    rows: dict[str, str] = {}
    seen_table = False
    for line in doc[start:].splitlines()[1:]:
        if line.startswith("#") or (seen_table and not line.startswith("|")):
            break
        seen_table = seen_table or line.startswith("|")
        m = re.match(r"\| `([a-z_]+)`(?: or `([a-z_]+)`)? \| (.*?) \|", line)
        if m:
            rows[m.group(1)] = m.group(3).strip()
            if m.group(2):
                rows[m.group(2)] = m.group(3).strip()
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
    if text.startswith("[") and text.endswith("]"):
        return [_plain(f"`{v.strip()}`") for v in text[1:-1].split(",")]
    if text.startswith('"') and text.endswith('"'):
        inner = text[1:-1]
        dim = dimension_of(inner) if re.match(r"^-?[0-9.]", inner) else None
        return to_si(inner, dim, "doc") if dim else inner
    return float(text)


CLIMBER_TABLES: dict[str, type[BaseModel]] = {
    "[climber]": C.ClimberSpec,
    "[climber.stem]": C.StemSpec,
    "[[climber.trellis]]": C.TrellisSpec,
}
#: the climber's subtables and lists, documented as tables of their own
_CLIMBER_SUBTABLES = {"stem", "node", "trellis"}
DERIVED.update(
    {
        ("[climber]", "first_node"): ("`node_spacing`", None),
        ("[[climber.trellis]]", "first_bar"): ("`spacing`", None),
        ("[[climber.trellis]]", "bars"): ("one required", None),
        ("[[climber.trellis]]", "height"): ("one required", None),
    }
)


def _check_table(title: str, model: type[BaseModel], rows: dict[str, str], skip: set[str]) -> None:
    fields = {k: f for k, f in model.model_fields.items() if k not in skip}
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
        if isinstance(default, list | tuple):
            assert got == pytest.approx(list(default)), f"{title} {name}: {cell} != {default}"
        elif isinstance(default, float) and got is not None and not isinstance(got, str):
            assert math.isclose(got, default, rel_tol=1e-9), f"{title} {name}: {cell} != {default}"
        else:
            assert got == default, f"{title} {name}: documented {cell}, schema {default!r}"


@pytest.mark.parametrize("title", sorted(CLIMBER_TABLES))
def test_a_climber_defaults_table_is_the_schema(title: str) -> None:
    rows = _table(title, CLIMBING)
    _check_table(title, CLIMBER_TABLES[title], rows, _CLIMBER_SUBTABLES)


#: robot rows whose default is not a plain value (what the cell says instead)
ROBOT_NOT_PLAIN = {
    ("[robot]", "modules"): "required without a list",
    ("[robot]", "module"): "the paper's module",
    ("[robot.module]", "mass_center"): "the middle",
    ("[robot.module]", "lever_arm"): "width / 2",
}


def _robot_rows() -> dict[str, dict[str, str]]:
    return {
        "[robot]": _table("[robot]", ROBOT),
        "[robot.module]": _table("", ROBOT, "### `[robot.module]`"),
        "[robot.module.sensors]": _table("", ROBOT, "`[robot.module.sensors]`"),
    }


def test_the_robot_defaults_tables_are_what_a_robot_file_gets() -> None:
    from tendrilsim.robot import robot_scenario_from_dict

    sc = robot_scenario_from_dict(
        {
            "robot": {"modules": 2},
            "circumnutation": {"mode": "2d", "cone_angle": "20 deg", "period": "60 s"},
            "support": [{"kind": "cylinder", "center": ["300 mm", "0 mm", "100 mm"],
                         "axis": [0, 1, 0], "radius": "100 mm"}],
        },
        units_required=True,
    )  # fmt: skip
    module = sc.robot.modules[0]
    objects = {
        "[robot]": sc.robot,
        "[robot.module]": module,
        "[robot.module.sensors]": module.sensors,
    }
    checked = 0
    for title, rows in _robot_rows().items():
        for name, cell in rows.items():
            said = ROBOT_NOT_PLAIN.get((title, name))
            if said is not None:
                assert said in cell, f"{title} {name}: {cell!r} should say {said!r}"
                continue
            value = getattr(objects[title], name)
            if isinstance(value, str):
                assert cell == f'`"{value}"`', (
                    f"{title} {name}: documented {cell}, file gets {value!r}"
                )
            elif value is None:
                assert cell == "none", f"{title} {name}: {cell} vs {value!r}"
            else:
                got = _plain(cell)
                assert got == pytest.approx(value, rel=1e-9), f"{title} {name}: {cell} != {value}"
            checked += 1
    assert checked >= 20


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
        if title not in tables:
            continue  # a climber table's: the climber's own tests
        assert getattr(tables[title], name) == pytest.approx(value(sc)), (title, name)
    # the law: tight, or elastic where the rest curvature is known
    assert sc.coiling.law == "tight"
    d = {**CASE1, "coiling": {**CASE1["coiling"], "rest_curvature": "600 1/m"}}
    assert scenario_from_dict(d).coiling.law == "elastic"
