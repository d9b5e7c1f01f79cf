"""Sweep files: parsing, checks, designs (no Dask needed)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim.cli import main
from tendrilsim.errors import InputError
from tendrilsim.sweep import Design, load_sweep
from tendrilsim.sweep._expr import Expression
from tendrilsim.sweep._spec import set_path

ROOT = Path(__file__).resolve().parents[1]
CASE1 = (ROOT / "examples" / "paper_case1_ideal.toml").as_posix()


def write(tmp_path: Path, body: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(f'scenario = "{CASE1}"\n' + body, encoding="utf-8")
    return p


def test_grid_order_and_si_columns(tmp_path: Path) -> None:
    p = write(
        tmp_path,
        """
[[axis]]
field = "support.0.radius"
values = ["1 mm", "2 mm"]
[[axis]]
field = "support.0.center.0"
linspace = ["6 mm", "14 mm", 3]
""",
    )
    sw = load_sweep(p)
    assert len(sw) == 6 and sw.shape == (2, 3)
    d = Design(sw)
    cols = [d.row(i).columns for i in range(6)]
    # C order, last axis fastest; SI metres (1 mm = 1e-3 m)
    assert [c["support.0.radius"] for c in cols] == [1e-3] * 3 + [2e-3] * 3
    assert np.allclose([c["support.0.center.0"] for c in cols[:3]], [6e-3, 10e-3, 14e-3])
    # values are applied as written (units kept), linspace values with their SI unit
    assert d.row(4).overrides[0] == (("support", 0, "radius"), "2 mm")
    assert d.row(4).overrides[1][1] == f"{0.01!r} m"


def test_zip_pairs_axes_and_needs_equal_lengths(tmp_path: Path) -> None:
    body = """
[[axis]]
field = "support.0.radius"
values = ["1 mm", "2 mm"]
[[axis]]
field = "tendril.length"
values = ["40 mm", "50 mm"{extra}]
[design]
zip = true
"""
    sw = load_sweep(write(tmp_path, body.format(extra="")))
    assert len(sw) == 2
    assert Design(sw).row(1).columns == {"support.0.radius": 2e-3, "tendril.length": 0.05}
    with pytest.raises(InputError, match="same number of values"):
        load_sweep(write(tmp_path, body.format(extra=', "60 mm"')))


def test_lhs_one_sample_per_stratum_and_seeded(tmp_path: Path) -> None:
    body = """
[[axis]]
field = "support.0.radius"
range = ["1 mm", "3 mm"]
[[axis]]
field = "circumnutation.cone_angle"
range = ["20 deg", "40 deg"]
[[axis]]
field = "tendril.sections"
values = [50, 100]
[design]
method = "{method}"
count = 40
seed = 7
"""
    sw = load_sweep(write(tmp_path, body.format(method="lhs")))
    d = Design(sw)
    r = np.array([d.row(i).columns["support.0.radius"] for i in range(40)])
    a = np.array([d.row(i).columns["circumnutation.cone_angle"] for i in range(40)])
    # Latin hypercube: each of the 40 equal strata of each range holds exactly one sample
    assert sorted(np.floor((r - 1e-3) / 2e-3 * 40).astype(int)) == list(range(40))
    lo, hi = math.radians(20), math.radians(40)
    assert sorted(np.floor((a - lo) / (hi - lo) * 40).astype(int)) == list(range(40))
    assert {d.row(i).columns["tendril.sections"] for i in range(40)} == {50, 100}
    # same seed, same design; random design also seeded
    assert Design(load_sweep(write(tmp_path, body.format(method="lhs")))).row(5) == d.row(5)
    rnd = Design(load_sweep(write(tmp_path, body.format(method="random"))))
    again = Design(load_sweep(write(tmp_path, body.format(method="random"))))
    assert rnd.row(3) == again.row(3)
    assert rnd.row(3).overrides[0][1].endswith(" m")  # sampled lengths are written with a unit


def test_derived_tilt_axis(tmp_path: Path) -> None:
    sw = load_sweep(ROOT / "examples" / "sweep_tilt_radius.toml")
    d = Design(sw)
    row = next(d.row(i) for i in range(len(sw)) if d.row(i).columns["tilt"] > 0.5)
    tilt = row.columns["tilt"]
    set_ = dict(row.overrides)
    axis = [set_[("support", 0, "axis", k)] for k in range(3)]
    # a unit axis tilted by `tilt` from z: cos(tilt) = its z component (hand calculation)
    assert math.isclose(axis[2], math.cos(tilt), rel_tol=1e-12)
    assert math.isclose(math.hypot(*axis), 1.0, rel_tol=1e-12)


def test_expressions_are_restricted() -> None:
    e = Expression.parse("d * cos(pi / 4)", {"d"}, "x")
    assert math.isclose(e({"d": 2.0}), math.sqrt(2.0))
    for bad in ("__import__('os')", "d.real", "[1][0]", "open", "lambda: 1", "'a'"):
        with pytest.raises(InputError):
            Expression.parse(bad, {"d"}, "x")
    with pytest.raises(InputError, match="unknown name 'q'"):
        Expression.parse("q + 1", {"d"}, "x")
    with pytest.raises(ValueError, match="math domain"):
        Expression.parse("sqrt(d)", {"d"}, "x")({"d": -1.0})


def test_expressions_take_quantities_with_units() -> None:
    dims = {"radius": "length", "tilt": "angle", "d": "length"}
    e = Expression.parse("radius + 70 mm", dims, "x", target="length")
    assert e({"radius": 0.2}) == pytest.approx(0.27, rel=1e-15)  # 200 mm + 70 mm, by hand
    g = Expression.parse("9.80665 m/s^2 * sin(tilt)", dims, "x", target="acceleration")
    assert g({"tilt": math.radians(30.0)}) == pytest.approx(9.80665 / 2, rel=1e-15)
    assert Expression.parse("radius * sin(45 deg)", dims, "x", target="length")(
        {"radius": 1.0}
    ) == pytest.approx(math.sqrt(0.5), rel=1e-15)
    assert Expression.parse("5 N m / radius", dims, "x", target="force")(
        {"radius": 0.01}
    ) == pytest.approx(500.0, rel=1e-15)
    assert Expression.parse("d / sqrt(2)", dims, "x", target="length")({"d": 2.0}) == (
        pytest.approx(math.sqrt(2.0), rel=1e-15)
    )


@pytest.mark.parametrize(
    ("text", "target", "message"),
    [
        ("radius + 0.07", "length",
         r"'radius \+ 0\.07': the units do not add up \(it mixes a length and a plain number\);"
         r" .*write it as 'radius \+ 0\.07 m'"),
        ("max(radius, 0.01) - 0.002", "length", r"write it as 'max\(radius, 0\.01 m\) - 0\.002 m'"),
        ("radius * radius", "length", r"gives a quantity in 'm \*\* 2', the field takes a length"),
        ("0.005", "length", r"gives a plain number, .*write '0\.005 m'"),
        ("sin(radius)", None, r"sin\(\) takes a plain number or an angle, got a quantity in 'm'"),
        ("radius + 3 s", "length", r"it mixes a length and a time"),
    ],
)  # fmt: skip
def test_bare_numbers_and_wrong_units_are_refused_with_the_fix(
    text: str, target: str | None, message: str
) -> None:
    with pytest.raises(InputError, match=message):
        Expression.parse(text, {"radius": "length"}, "derived x", target=target)


def test_sweep_file_with_a_bare_si_number_is_refused(tmp_path: Path) -> None:
    (tmp_path / "case1.toml").write_text((ROOT / "examples" / "paper_case1.toml").read_text())
    f = tmp_path / "s.toml"
    f.write_text(
        'scenario = "case1.toml"\n[[axis]]\nname = "d"\nvalues = ["10 mm", "20 mm"]\n'
        '[derived]\n"support.0.center.0" = "d + 0.001"\n'
    )
    with pytest.raises(InputError, match=r"derived 'support\.0\.center\.0': 'd \+ 0\.001'.*"
                       r"write it as 'd \+ 0\.001 m'"):  # fmt: skip
        load_sweep(f)
    f.write_text(f.read_text().replace("d + 0.001", "d + 1 mm"))
    row = dict(Design(load_sweep(f)).row(1).overrides)
    assert row[("support", 0, "center", 0)] == f"{0.021!r} m"  # 20 mm + 1 mm, in SI


def test_set_path_copies_only_the_path() -> None:
    base = {"a": {"b": [1, 2, 3]}, "c": {"d": 4}}
    new = set_path(base, ("a", "b", 1), 9)
    assert new["a"]["b"] == [1, 9, 3] and base["a"]["b"] == [1, 2, 3]
    assert new["c"] is base["c"]


BAD = {
    "unknown field path": (
        '[[axis]]\nfield = "support.0.raduis"\nvalues = ["1 mm"]\n',
        "axis 1 (support.0.raduis): field 'support.0.raduis': unknown field path",
    ),
    "wrong units": (
        '[[axis]]\nfield = "support.0.radius"\nvalues = ["1 mm", "2 s"]\n',
        "axis 1 (support.0.radius): the values mix dimensions",
    ),
    "wrong units for the field": (
        '[[axis]]\nfield = "support.0.radius"\nvalues = ["2 s"]\n',
        "axis 1 (support.0.radius): value '2 s' is not accepted by the scenario",
    ),
    "empty axis": (
        '[[axis]]\nfield = "support.0.radius"\nvalues = []\n',
        "axis 1 (support.0.radius): values is empty",
    ),
    "10^9 without --yes": (
        "".join(
            f'[[axis]]\nfield = "{f}"\nlinspace = ["1 mm", "2 mm", 1000]\n'
            for f in ("support.0.radius", "support.0.center.0", "support.0.center.1")
        ),
        "1,000,000,000 scenarios",
    ),
    "list index out of range": (
        '[[axis]]\nfield = "support.3.radius"\nvalues = ["1 mm"]\n',
        "support is a list of 1 item(s)",
    ),
    "unknown derived name": (
        '[[axis]]\nname = "tilt"\nvalues = ["1 deg"]\n[derived]\n"support.0.axis.0" = "tlt"\n',
        "unknown name 'tlt'",
    ),
}


@pytest.mark.parametrize("case", list(BAD), ids=list(BAD))
def test_bad_sweep_files_exit_2_with_one_message(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    body, message = BAD[case]
    p = write(tmp_path, body)
    rc = main(["sweep", str(p), "-o", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("error:") == 1 and "Traceback" not in err
    assert message in err, err
    assert not (tmp_path / "out").exists()  # nothing written


def test_yes_lets_a_big_sweep_through_the_check(tmp_path: Path) -> None:
    from tendrilsim.sweep import check_size

    body, _ = BAD["10^9 without --yes"]
    sw = load_sweep(write(tmp_path, body))
    check_size(sw, yes=True)
    with pytest.raises(InputError, match="--yes"):
        check_size(sw, yes=False)
    # the design of a huge grid is made by index, not held in memory
    last = Design(sw).row(len(sw) - 1).columns
    assert last == {
        "support.0.radius": 2e-3,
        "support.0.center.0": 2e-3,
        "support.0.center.1": 2e-3,
    }


def test_validate_recognises_a_sweep(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["validate", str(ROOT / "examples" / "sweep_radius_distance.toml")])
    out = capsys.readouterr().out
    assert rc == 0
    assert "valid sweep: 168 scenarios (grid 12 x 14)" in out
    assert "axis support.0.radius" in out


def test_library_imports_without_the_sweep_extra(tmp_path: Path) -> None:
    example = str(ROOT / "examples" / "sweep_radius_distance.toml")
    code = (
        "import sys\n"
        "for m in ('dask', 'distributed', 'pandas', 'pyarrow'): sys.modules[m] = None\n"
        "import tendrilsim, tendrilsim.sweep\n"
        f"sw = tendrilsim.sweep.load_sweep({example!r})\n"
        "print(len(sw))\n"
        "from tendrilsim.cli import main\n"
        f"sys.exit(main(['sweep', {example!r}, "
        f"'-o', {str(tmp_path / 'o')!r}]))\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.stdout.strip() == "168"
    assert p.returncode == 2, p.stderr
    assert "pip install 'tendrilsim[sweep]'" in p.stderr and "Traceback" not in p.stderr


def test_every_outcome_has_a_map_colour() -> None:
    from tendrilsim._cli.sweep import MAPS
    from tendrilsim.result import OUTCOMES
    from tendrilsim.viz._sweep_maps import MAP_QUANTITIES, OUTCOME_COLOURS

    assert set(OUTCOMES) <= set(OUTCOME_COLOURS)
    assert len(set(OUTCOME_COLOURS.values())) == len(OUTCOME_COLOURS)
    assert set(MAPS) == set(MAP_QUANTITIES)  # the CLI's list is the view's


def test_progress_bar_shows_done_total_rate_eta_on_a_terminal(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from tendrilsim._cli._progress import ProgressBar

    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    bar = ProgressBar("sweep", True, unit="scenarios")
    bar(100, 1000)  # 100 stored before (a resumed sweep): not counted in the rate
    bar(400, 1000)
    err = capsys.readouterr().err
    assert "400/1000 scenarios" in err and "/s" in err and "eta" in err
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    quiet = ProgressBar("sweep", True, unit="scenarios")
    quiet(400, 1000)
    assert capsys.readouterr().err == ""  # quiet when stderr is not a terminal


def test_one_sweep_at_a_time_writes_a_folder(tmp_path: Path) -> None:
    from tendrilsim.sweep._store import SweepStore

    sw = load_sweep(ROOT / "examples" / "sweep_radius_distance.toml")
    first = SweepStore.open(tmp_path / "out", sw)
    try:
        with pytest.raises(InputError, match="another sweep is writing"):
            SweepStore.open(tmp_path / "out", sw)
    finally:
        first.close()
    again = SweepStore.open(tmp_path / "out", sw)  # free once the first one is done
    assert again.missing_ranges(len(sw)) == [(0, 168)]
    again.close()


def _validated(f: Any) -> tuple[Any, list[str] | None]:
    try:
        return f(), None
    except InputError as exc:
        return None, exc.problems


EDITS: list[list[tuple[tuple[str | int, ...], Any]]] = [
    [],
    [(("support", 0, "radius"), "0.5 mm")],
    [(("support", 0, "radius"), "0.5 mm"), (("support", 0, "center", 0), f"{0.007!r} m")],
    [(("support", 1, "radius"), "2 mm")],  # the second support alone
    [(("tendril", "length"), "70 mm")],  # coiling.report_tolerance "5 %" is of its sections
    [(("tendril", "sections"), 40)],
    [(("coiling", "report_tolerance"), "10 %")],
    [(("coiling", "method"), "stepping"), (("circumnutation", "cone_angle"), "20 deg")],
    [(("free_coiling", "wire_diameter"), "1 mm")],
    # invalid for the field, for the model, for the consistency rules
    [(("support", 0, "radius"), "-1 mm")],
    [(("tendril", "length"), "70 mm"), (("tendril", "max_length"), "60 mm")],
    [(("tendril", "min_free_length"), "60 mm")],
    [(("support", 0, "center", 0), "0 mm"), (("support", 0, "center", 1), "0 mm")],
    [(("support", 1, "center", 0), "10 mm")],  # overlaps support 0
    [(("circumnutation", "mode"), "spiral")],
    [(("support", 0, "kind"), "sphere")],
    [(("output", "coil_samples"), 1)],
]


@pytest.mark.parametrize("edit", EDITS, ids=lambda e: "+".join(".".join(map(str, p)) for p, _ in e))
def test_scenario_from_edit_is_scenario_from_dict(edit: list[Any]) -> None:
    """The sweep's workers validate only the tables a row changes: same scenario, same errors."""
    import copy
    import tomllib

    from tendrilsim.scenario import scenario_from_dict, scenario_from_edit

    base_data = tomllib.loads(Path(CASE1).read_text())
    base_data["coiling"]["report_tolerance"] = "5 %"
    second = {**copy.deepcopy(base_data["support"][0]), "center": ["-10 mm", "10 mm", "0 mm"]}
    base_data["support"].append(second)
    base_data["output"] = {}  # as load_sweep prepares a table an axis sets
    base = scenario_from_dict(base_data)
    data = base_data
    for path, value in edit:
        data = set_path(data, path, value)
    full, full_err = _validated(lambda: scenario_from_dict(data, "scenario 7"))
    fast, fast_err = _validated(lambda: scenario_from_edit(data, "scenario 7", base_data, base))
    assert fast_err == full_err
    if full is not None:
        assert fast == full and fast.model_dump() == full.model_dump()
        assert fast.model_fields_set == full.model_fields_set
        assert fast.coiling.model_fields_set == full.coiling.model_fields_set
    elif edit:
        assert full_err, "an invalid edit must give messages"
    # the tables the edit left alone are the base scenario's own objects (not validated again)
    if fast is not None and not edit:
        assert fast.tendril is base.tendril and fast.support[0] is base.support[0]
    if fast is not None and edit and edit[0][0][0] == "free_coiling":
        # [free_coiling] is read with [tendril] and [coiling] (the wire, D_max = "auto"): those
        # are validated again; the supports are not
        assert fast.support[1] is base.support[1]


def test_read_together_names_every_scenario_level_validator() -> None:
    """A new validator of Scenario itself that reads several tables must be named in
    READ_TOGETHER, or scenario_from_edit would keep a table validated against old values."""
    from tendrilsim.scenario import READ_TOGETHER, Scenario

    decorators = Scenario.__pydantic_decorators__
    assert set(decorators.model_validators) == {"_percent_of_section", "_one_tendril"}
    assert not decorators.field_validators
    assert frozenset({"tendril", "coiling"}) in READ_TOGETHER
    assert frozenset({"tendril", "free_coiling", "coiling"}) in READ_TOGETHER


def test_batches_cover_every_scenario_once_and_shrink_at_the_end() -> None:
    from tendrilsim.sweep._engine import MIN_BATCH, _batches

    todo = [(0, 30), (50, 10_000)]
    for threads in (None, 1, 2, 8):
        ranges = _batches(todo, 313, threads)
        covered = [i for a, b in ranges for i in range(a, b)]
        assert covered == [*range(30), *range(50, 10_000)]
        sizes = [b - a for a, b in ranges]
        assert max(sizes) == 313
        if threads is None:  # --batch: every task that size (but at the ends of the ranges)
            assert set(sizes) <= {313, 30, (10_000 - 50) % 313}
        else:
            assert sizes[-1] <= MIN_BATCH and sorted(sizes[-8:], reverse=True) == sizes[-8:]
            assert len(ranges) < len(_batches(todo, 313)) + 16 * threads
