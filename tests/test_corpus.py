"""A corpus of malformed inputs: scenario files, CLI flags and damaged result folders.

Each case must exit 2 with a message that has the case's key words, no traceback, and write
nothing. The scenario files are case 1 (``examples/paper_case1_ideal.toml``) with one change
each; the damaged result folders are a good result with one file broken.
"""

from __future__ import annotations

import json
import re
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tendrilsim.cli import main

ROOT = Path(__file__).resolve().parents[1]
CASE1_TEXT = (ROOT / "examples" / "paper_case1_ideal.toml").read_text(encoding="utf-8")
CORPUS = Path(__file__).resolve().parent / "corpus"


def sub(old: str, new: str) -> bytes:
    assert old in CASE1_TEXT, old
    return CASE1_TEXT.replace(old, new, 1).encode("utf-8")


def add(text: str) -> bytes:
    return (CASE1_TEXT + "\n" + text).encode("utf-8")


SUPPORT2 = (
    '\n[[support]]\nkind = "cylinder"\ncenter = ["11 mm", "10 mm", "0 mm"]\nradius = "1 mm"\n'
)
MANY = "".join(
    f'\n[[support]]\nkind = "sphere"\ncenter = ["{i} mm", "-50 mm", "0 mm"]\nradius = "0.1 mm"\n'
    for i in range(1001)
)

#: id -> (file contents, key words of the message)
SCENARIOS: dict[str, tuple[bytes, list[str]]] = {
    "bare-length": (
        sub('length = "50 mm"', "length = 50"),
        ["tendril.length", "50 has no unit", '"50 mm"'],
    ),
    "bare-length-string": (
        sub('length = "50 mm"', 'length = "50"'),
        ['"50" has no unit', '"50 mm"'],
    ),
    "bare-angle": (
        sub('limit_angle = "60 deg"', "limit_angle = 60"),
        ["limit_angle", "radians", '"60 deg"', "(0, 360] deg"],
    ),
    "huge-length": (
        sub('length = "50 mm"', 'length = "1e308 mm"'),
        ["tendril.length", '"1e308 mm"', "outside the allowed range"],
    ),
    "huge-length-m": (
        sub('length = "50 mm"', 'length = "1e12 m"'),
        ["tendril.length", "outside the allowed range"],
    ),
    "bare-center": (
        sub('center = ["10 mm", "10 mm", "0 mm"]', "center = [10, 10, 0]"),
        ["support[0].center", "no unit"],
    ),
    "huge-center": (
        sub('center = ["10 mm", "10 mm", "0 mm"]', 'center = ["1e300 mm", "10 mm", "0 mm"]'),
        ["support[0].center", "outside the allowed range"],
    ),
    "lmin-longer": (
        sub('min_free_length = "30 %"', 'min_free_length = "80 mm"'),
        ["min_free_length (80 mm)", "shorter than tendril.length (50 mm)"],
    ),
    "lmin-percent": (
        sub('min_free_length = "30 %"', 'min_free_length = "250 %"'),
        ["min_free_length (125 mm)", "shorter"],
    ),
    "through-stem": (
        sub('center = ["10 mm", "10 mm", "0 mm"]', 'center = ["0 mm", "0.5 mm", "0 mm"]'),
        ["support[0]", "goes through the stem", "0.5 mm inside"],
    ),
    "thick-tendril": (
        sub('radius = "0 mm" ', 'radius = "20 mm" '),
        ["support[0]", "through the stem", "depth 6.858 mm"],
    ),
    "start-inside": (
        sub('start_azimuth = "0 deg"', 'start_azimuth = "45 deg"'),
        ["support[0]", "t = 0 goes 1 mm deep"],
    ),
    "huge-period": (
        sub('period = "60 s"', 'period = "1e300 s"'),
        ["circumnutation.period", "[0.001, 1e+07] s"],
    ),
    "tiny-rate": (sub('rate = "20 deg/s"', 'rate = "1e-300 deg/s"'), ["coiling.rate", "deg/s"]),
    "huge-support": (
        sub('\nradius = "1 mm"', '\nradius = "1e300 mm"'),
        ["support[0].radius", "outside"],
    ),
    "overlapping-supports": (add(SUPPORT2), ["support[0]", "support[1]", "overlap by 1 mm"]),
    "single-bracket-support": (sub("[[support]]", "[support]"), ["support", "[[support]]"]),
    "unknown-kind": (
        sub('kind = "cylinder"', 'kind = "cube"'),
        ["support[0].kind", '"cylinder", "sphere" or "plane"', '"cube"'],
    ),
    "missing-kind": (sub('kind = "cylinder"\n', ""), ["support[0].kind", "missing"]),
    "cyrillic-bare-key": (
        sub('\nradius = "1 mm"', '\nr\u0430dius = "1 mm"'),
        ["U+0430", "CYRILLIC SMALL LETTER A"],
    ),
    "cyrillic-quoted-key": (
        sub('\nradius = "1 mm"', '\n"r\u0430dius" = "1 mm"'),
        ["U+0430", "unknown field", "did you mean 'radius'"],
    ),
    "typo-key": (
        sub("sections = 100", "sectoins = 100"),
        ["sectoins", "unknown field", "did you mean 'sections'"],
    ),
    "duplicate-key": (
        sub('length = "50 mm"\n', 'length = "50 mm"\nlength = "60 mm"\n'),
        ["duplicate key 'length'", "line 8"],
    ),
    "duplicate-table": (add('[tendril]\nlength = "5 mm"\n'), ["[tendril]", "declared twice"]),
    "binary": (bytes(range(256)) * 4, ["binary file"]),
    "utf16": (CASE1_TEXT.encode("utf-16"), ["UTF-16", "UTF-8"]),
    "latin1": (
        CASE1_TEXT.replace("# The paper", "# Caf\u00e9 paper").encode("latin-1"),
        ["line 1", "not UTF-8"],
    ),
    "bad-toml": (sub('length = "50 mm"', 'length = "50 mm'), ["not valid TOML", "line 7"]),
    "empty-file": (b"", ["tendril: required field is missing", "free_coiling"]),
    "table-as-number": (
        b'tendril = 5\n[free_coiling]\nwire_diameter = "1 mm"\n',
        ["tendril: must be a table"],
    ),
    "zero-sections": (sub("sections = 100", "sections = 0"), ["tendril.sections", ">= 1"]),
    "fractional-sections": (
        sub("sections = 100", "sections = 1.5"),
        ["tendril.sections", "whole number"],
    ),
    "too-many-sections": (
        sub("sections = 100", "sections = 10000000"),
        ["tendril.sections", "<= 1000000"],
    ),
    "bad-mode": (
        sub('mode = "3d"', 'mode = "4d"'),
        ["circumnutation.mode", "unknown circumnutation mode", '(got "4d")'],
    ),
    "bad-method": (
        sub('method = "exact"', 'method = "magic"'),
        ["coiling.method", "must be one of"],
    ),
    "wide-cone": (
        sub('cone_angle = "35 deg"', 'cone_angle = "200 deg"'),
        ["cone_angle", "(0, 180) deg"],
    ),
    "big-step": (
        sub('angle_step = "0.1 deg"', 'angle_step = "20 deg"'),
        ["angle_step", "(0, 10] deg"],
    ),
    "loose-tolerance": (
        add("").replace(b"[coiling]\n", b'[coiling]\ncontact_tolerance = "1 m"\n'),
        ["contact_tolerance", "[0, 1] mm"],
    ),
    "unreadable-quantity": (
        sub('\nradius = "1 mm"', '\nradius = "abc"'),
        ["support[0].radius", "cannot read 'abc'"],
    ),
    "wrong-dimension": (
        sub('length = "50 mm"', 'length = "50 kg"'),
        ["tendril.length", "is not a length"],
    ),
    "boolean-length": (sub('length = "50 mm"', "length = true"), ["tendril.length", "true"]),
    "zero-axis": (sub("axis = [0, 0, 1]", "axis = [0, 0, 0]"), ["support[0].axis", "zero vector"]),
    "max-length-short": (
        sub('radius = "0 mm" ', 'max_length = "10 mm"\nradius = "0 mm" '),
        ["max_length (10 mm)", "length (50 mm)"],
    ),
    "many-periods": (sub("max_periods = 3", "max_periods = 1e9"), ["max_periods", "<= 10000"]),
    "memory-budget": (
        sub("max_periods = 3", "max_periods = 10000")
        + b"\n[output]\nsamples_per_period = 100000\n",
        ["memory", "GB budget", "samples_per_period"],
    ),
    "work-budget": (
        sub("max_periods = 3", "max_periods = 10000")
        .replace(b'method = "exact"', b'method = "stepping"')
        .replace(b'angle_step = "0.1 deg"', b'angle_step = "0.0001 deg"'),
        ["stepping search", "angle_step"],
    ),
    "too-large-file": (CASE1_TEXT.encode() + b"#" * 1_100_000, ["too large for a scenario"]),
    "too-many-supports": (add(MANY), ["support", "at most 1000 entries"]),
    "negative-wire": (
        sub('wire_diameter = "1.5 mm"', 'wire_diameter = "-1.5 mm"'),
        ["free_coiling.wire_diameter", '"-1.5 mm"', "(0, 1000] mm"],
    ),
    "fast-growth": (
        sub('radius = "0 mm" ', 'growth_rate = "5 m/s"\nradius = "0 mm" '),
        ["growth_rate", "mm/s"],
    ),
    "bare-modulus": (
        sub("packing = 1.0", 'packing = 1.0\nshear_modulus = "30"'),
        ["shear_modulus", "no unit", '"30 MPa"'],
    ),
    "number-name": (sub('name = "paper case 1"', "name = 5"), ["name", "text in quotes"]),
    "unknown-table": (add("[foo]\nbar = 1\n"), ["foo", "unknown field"]),
    "negative-packing": (
        sub("packing = 1.0", "packing = -1"),
        ["packing", "outside the allowed range"],
    ),
    "friction-huge": (
        sub('radius = "0 mm" ', 'friction = 1e9\nradius = "0 mm" '),
        ["friction", "[0, 100]"],
    ),
}


# -------------------------------------------------------------------------------------------------
# the robot's, the climber's and the sweeps' fields: each file is an example with one change
POLE_TEXT = (ROOT / "examples" / "robot_pole.toml").read_text(encoding="utf-8")
TRELLIS_TEXT = (ROOT / "examples" / "climb_trellis.toml").read_text(encoding="utf-8")
CLIMB_POLE_TEXT = (ROOT / "examples" / "climb_pole.toml").read_text(encoding="utf-8")


def edit(text: str, *changes: tuple[str, str]) -> bytes:
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text.encode("utf-8")


def robot_field(line: str) -> tuple[str, str]:
    """A ``[robot]`` field added before ``control_period``."""
    return ('control_period = "100 ms"', f'{line}\ncontrol_period = "100 ms"')


IDEAL = ('preset = "section-module"', 'preset = "section-module"\nmodel = "ideal"')
MASSLESS = ('mass = "0.08 kg"', 'mass = "0 kg"')
MODULE_LIST = (
    POLE_TEXT.split("[robot.module]")[0].replace("modules = 22\n", "")
    + ('[[robot.module]]\nlength = "78 mm"\n' * 10_000)
    + "[circumnutation]"
    + POLE_TEXT.split("[circumnutation]")[1]
)

#: id -> (file contents, key words of the message); the files are robot and climber scenarios
FIELD_SCENARIOS: dict[str, tuple[bytes, list[str]]] = {
    # unbounded work
    "robot-module-mass-1e30": (
        edit(POLE_TEXT, ('mass = "0.08 kg"', 'mass = "1e30 kg"')),
        ["robot.module.mass", "'1e30 kg'", "<= 100 kg"],
    ),
    "robot-mujoco-massless": (
        edit(POLE_TEXT, MASSLESS, robot_field('engine = "mujoco"')),
        ["robot.module.mass", "mujoco engine", "mass > 0 kg", "'0 kg'"],
    ),
    "robot-module-list-10000": (
        MODULE_LIST.encode("utf-8"),
        ["robot.module", "10000 [[robot.module]] tables", "1 to 1000 modules"],
    ),
    "climber-10000-tendrils": (
        edit(TRELLIS_TEXT, ("max_nodes = 12", "max_nodes = 10000")),
        ["10000 tendril results", "2 GB budget", "climber.max_nodes"],
    ),
    # impossible scenes
    "robot-table-through-chain": (
        edit(
            POLE_TEXT,
            (
                "[circumnutation]",
                '[world]\ntable = {normal = [0, 0, 1], point = ["0 mm", "0 mm", '
                '"100 mm"], friction = 0.2}\n\n[circumnutation]',
            ),
        ),
        # the chain stands on its base along +z: 100 mm of it below the plane, + its 12 mm radius
        ["world.table", "passes into the table by 112 mm"],
    ),
    "robot-table-along-chain": (
        edit(
            POLE_TEXT,
            (
                "[circumnutation]",
                '[world]\ntable = {normal = [0, 1, 0], point = ["0 mm", "0 mm", '
                '"0 mm"], friction = 0.2}\n\n[circumnutation]',
            ),
        ),
        # the plane holds the chain's axis: each 24 mm wide module is half (12 mm) in it
        ["world.table", "passes into the table by 12 mm"],
    ),
    "climber-bar-through-stem": (
        edit(TRELLIS_TEXT, ('distance = "15 mm"', 'distance = "2 mm"')),
        # 4 mm stem + 1.5 mm bars: the axes must be more than 5.5 mm apart
        ["climber.trellis[0].distance", "'2 mm'", "> 5.5 mm"],
    ),
    "climber-stem-thicker-than-gap": (
        edit(TRELLIS_TEXT, ('radius = "4 mm"', 'radius = "40 mm"')),
        ["climber.trellis[0].distance", "the stem is thicker than the gap", "> 41.5 mm"],
    ),
    "climber-pole-through-base": (
        edit(
            CLIMB_POLE_TEXT,
            ('center = ["10 mm", "10 mm", "0 mm"]', 'center = ["1 mm", "1 mm", "0 mm"]'),
        ),
        # the pole's axis is hypot(1, 1) = 1.41421 mm from the stem's; 4 mm + 1 mm radii
        ["support[0]", "through the stem's base", "1.41421 mm", "5 mm"],
    ),
    "robot-ideal-rate-1e30": (
        edit(
            POLE_TEXT,
            IDEAL,
            (
                'current = "2 A"\n\n[robot.module.sensors]',
                'current = "2 A"\nrate = "1e30 deg/s"\n\n[robot.module.sensors]',
            ),
        ),
        ["robot.module.actuator.rate", "'1e30 deg/s'", "<= 3600 deg/s"],
    ),
    "robot-kinematic-hinge-payload": (
        edit(POLE_TEXT, robot_field('payload = "10000 kg"\nhinge = "kinematic"')),
        ["robot.payload", "'10000 kg'", "kinematic hinge", "ignore"],
    ),
    "robot-tendril-controller": (
        edit(POLE_TEXT, ('name = "timer"\non_time = "10 s"\ncurrent = "2 A"', 'name = "reflex"')),
        ["robot.controller.name", "'reflex' drives a tendril's sections", "'timer'"],
    ),
    # unclear messages: values as written, the table's own fields
    "robot-negative-current": (
        edit(
            POLE_TEXT, ('on_time = "10 s"\ncurrent = "2 A"', 'on_time = "10 s"\ncurrent = "-2 A"')
        ),
        ["robot.controller.current", "must be > 0 A", "'-2 A'"],
    ),
    "robot-zero-on-time": (
        edit(POLE_TEXT, ('on_time = "10 s"', 'on_time = "0 s"')),
        ["robot.controller.on_time", "must be > 0 s", "'0 s'"],
    ),
    "robot-world-typo": (
        edit(POLE_TEXT, ("[circumnutation]", '[world]\ngravty = "9.81 m/s^2"\n\n[circumnutation]')),
        ["world.gravty", "did you mean 'gravity'", "allowed here: gravity, table"],
    ),
    "robot-world-table-typo": (
        edit(
            POLE_TEXT,
            (
                "[circumnutation]",
                "[world]\ntable = {normal = [0, 1, 0], friction = 0.2, "
                'hieght = "1 mm"}\n\n[circumnutation]',
            ),
        ),
        ["world.table.hieght", "allowed here: point, normal, friction"],
    ),
    "climber-modulus-as-written": (
        edit(TRELLIS_TEXT, ('young_modulus = "3 GPa"', 'young_modulus = "75e9 MPa"')),
        ['"75e9 MPa"', "(0, 1e+07] MPa"],
    ),
    "robot-table-friction-as-written": (
        edit(
            POLE_TEXT,
            (
                "[circumnutation]",
                '[world]\ntable = {normal = [0, 1, 0], point = ["0 mm", "-12 mm", "0 mm"], '
                "friction = 1e9}\n\n[circumnutation]",
            ),
        ),
        ["world.table.friction", "1e9 is outside the allowed range [0, 10]"],
    ),
    "climber-max-nodes-as-written": (
        edit(TRELLIS_TEXT, ("max_nodes = 12", "max_nodes = 1e9")),
        ["climber.max_nodes", "<= 10000", "(got 1e9)"],
    ),
    "climber-bare-modulus": (
        edit(TRELLIS_TEXT, ('young_modulus = "3 GPa"', "young_modulus = 75e9")),
        ["climber.stem.young_modulus", "7.5e10 has no unit", '"7.5e10 MPa"'],
    ),
    "climber-free-length-either": (
        edit(TRELLIS_TEXT, ('max_free_length = "150 mm"', 'max_free_length = "abc"')),
        ["climber.stem.max_free_length: cannot read 'abc' as a length", 'or "auto"'],
    ),
    "climber-density-range-unit": (
        edit(TRELLIS_TEXT, ('density = "1000 kg/m^3"', 'density = "1e9 kg/m^3"')),
        ["climber.stem.density", '"1e9 kg/m^3"', "[0, 1e+05] kg/m^3"],
    ),
    "robot-period-zero": (
        edit(POLE_TEXT, ('control_period = "100 ms"', 'control_period = "0 s"')),
        ["robot.control_period", "'0 s'", "> 0 ms"],
    ),
}


@pytest.mark.parametrize("case", sorted(FIELD_SCENARIOS))
def test_bad_field(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data, words = FIELD_SCENARIOS[case]
    f = tmp_path / f"{case}.toml"
    f.write_bytes(data)
    err = _check(capsys, ["validate", str(f)], words)
    # the schema library's own names of its members, and floats in Python's long form
    assert "function-before" not in err and "literal[" not in err, err
    assert re.search(r"\d{7,}\.0\b", err) is None, err
    out = tmp_path / "out"
    _check(capsys, ["run", str(f), "-o", str(out)], words)  # run refuses what validate refuses
    assert sorted(p.name for p in tmp_path.iterdir()) == [f.name]  # nothing written


@pytest.mark.parametrize(
    ("flags", "words"),
    [
        (["--engine", "mujoco"], ["robot.module.mass", "(with --engine mujoco)", "'0 kg'"]),
        (["--hinge", "kinematic"], ["robot.payload", "(with --hinge kinematic)", "'2 kg'"]),
    ],
)
def test_an_engine_flag_is_checked_as_the_field(
    flags: list[str], words: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "pole.toml"
    f.write_bytes(edit(POLE_TEXT, MASSLESS, robot_field('payload = "2 kg"')))
    out = tmp_path / "out"
    _check(capsys, ["run", str(f), "-o", str(out), *flags], words)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f.name]


#: id -> (sweep file over examples/robot_pole.toml, key words)
SWEEPS: dict[str, tuple[str, list[str]]] = {
    "sweep-gravity-bare-numbers": (
        '[[axis]]\nfield = "world.gravity"\nvalues = [9.81, 0]\n',
        ["axis 1 (world.gravity)", "9.81 has no unit", '"9.81 m/s^2"'],
    ),
    "sweep-lever-arm-bare-range": (
        '[design]\nmethod = "lhs"\ncount = 10\nseed = 1\n'
        '[[axis]]\nfield = "robot.module.lever_arm"\nrange = [0.01, "30 mm"]\n',
        ["axis 1 (robot.module.lever_arm)", "0.01 has no unit", "'0.01 m'"],
    ),
    "sweep-robot-samples-explode": (
        '[design]\nmethod = "random"\ncount = 10000000\nseed = 1\n'
        '[[axis]]\nfield = "robot.module.lever_arm"\nrange = ["10 mm", "30 mm"]\n',
        # 22 modules x 1 hinge x (600 s / 100 ms + 1) x 3 (estimate_robot_work) = 3.96e5 each
        ["10,000,000 robot scenarios", "3.96e+05 hinge updates each", "sweep budget of 1e+10"],
    ),
}


@pytest.mark.parametrize("case", sorted(SWEEPS))
def test_bad_sweep(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    body, words = SWEEPS[case]
    (tmp_path / "robot_pole.toml").write_text(POLE_TEXT, encoding="utf-8")
    f = tmp_path / f"{case}.toml"
    f.write_text('scenario = "robot_pole.toml"\n' + body, encoding="utf-8")
    _check(capsys, ["validate", str(f)], words)
    _check(capsys, ["sweep", str(f), "-o", str(tmp_path / "out"), "--yes"], words)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([f.name, "robot_pole.toml"])


@pytest.fixture(scope="module")
def good_result(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("good") / "r"
    assert (
        main(["run", str(ROOT / "examples" / "paper_case1_ideal.toml"), "-o", str(d), "--quiet"])
        == 0
    )
    return d


def _check(capsys: pytest.CaptureFixture[str], argv: list[str], words: list[str]) -> str:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = int(exc.code or 0)
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, f"{w!r} not in: {err}"
    assert "pydantic" not in err and "Input should be" not in err and "dictionary" not in err
    return err


@pytest.mark.parametrize("case", sorted(SCENARIOS))
def test_bad_scenario(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data, words = SCENARIOS[case]
    f = tmp_path / f"{case}.toml"
    f.write_bytes(data)
    _check(capsys, ["validate", str(f)], words)
    out = tmp_path / "out"
    _check(capsys, ["run", str(f), "-o", str(out)], words)
    assert not out.exists()  # nothing written
    assert sorted(p.name for p in tmp_path.iterdir()) == [f.name]


def test_every_file_is_reported(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good, typo, binary = tmp_path / "good.toml", tmp_path / "typo.toml", tmp_path / "bin.toml"
    good.write_text(CASE1_TEXT)
    typo.write_bytes(SCENARIOS["typo-key"][0])
    binary.write_bytes(SCENARIOS["binary"][0])
    err = _check(capsys, ["validate", str(good), str(typo), str(binary)], ["sectoins", "binary"])
    assert "2 of 3 file(s) invalid" in err


def test_a_bom_is_accepted(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bom.toml"
    f.write_bytes(b"\xef\xbb\xbf" + CASE1_TEXT.encode())
    assert main(["validate", str(f)]) == 0


# -------------------------------------------------------------------------------------------------
# flags: (argv with {SC} the case-1 file, {OUT} an output path, {RES} a good result; key words)
FLAGS: dict[str, tuple[list[str], list[str]]] = {
    "run-bad-method": (["run", "{SC}", "--method", "bogus", "-o", "{OUT}"], ["invalid choice"]),
    "run-unwritable": (["run", "{SC}", "-o", "/proc/x/y"], ["-o: ", "/proc", "cannot write"]),
    "run-output-is-file": (["run", "{SC}", "-o", "{SC}"], ["exists and is not a folder"]),
    "run-render-unwritable": (["run", "{SC}", "-o", "/proc/x", "--render"], ["cannot write"]),
    "render-dpi": (["render", "{RES}", "--dpi", "5", "-o", "{OUT}"], ["--dpi", "10..1200"]),
    "render-fps": (["render", "{RES}", "--animate", "{OUT}.mp4", "--fps", "0"], ["--fps"]),
    "render-suffix": (["render", "{RES}", "--animate", "{OUT}.avi"], [".mp4 or .gif"]),
    "render-size": (["render", "{RES}", "--size", "10x10", "-o", "{OUT}"], ["--size", "16..8192"]),
    "render-duration-unit": (
        ["render", "{RES}", "--animate", "{OUT}.mp4", "--duration", "10 kg"],
        ["--duration", "not a time"],
    ),
    "render-unwritable": (["render", "{RES}", "-o", "/proc/x/figs"], ["-o: ", "cannot write"]),
    "render-animate-unwritable": (
        ["render", "{RES}", "--animate", "/proc/x/a.mp4"],
        ["--animate: ", "cannot write"],
    ),
    "view-frames": (
        ["view", "{RES}", "--frames", "1", "-o", "{OUT}.html"],
        ["--frames", "2..5000"],
    ),
    "view-suffix": (["view", "{RES}", "-o", "{OUT}.txt"], [".html"]),
    "view-unwritable": (["view", "{RES}", "-o", "/proc/x/v.html"], ["cannot write"]),
    "export-no-format": (["export", "{RES}", "-o", "{OUT}"], ["--format"]),
    "export-unwritable": (
        ["export", "{RES}", "--format", "urdf", "-o", "/proc/x/t.urdf"],
        ["cannot write"],
    ),
    "export-bad-at": (
        ["export", "{RES}", "--format", "urdf", "--at", "1e9s", "-o", "{OUT}.urdf"],
        ["--at"],
    ),
    "design-below-zero": (
        [
            "design",
            "sma",
            "--wire-diameter",
            "0.5mm",
            "--start=-300degC",
            "--target",
            "80degC",
            "--time",
            "3s",
        ],
        ["--start", "absolute zero", "degC"],
    ),
    "design-spring-too-long": (
        [
            "design",
            "spring",
            "--shear-modulus",
            "30GPa",
            "--wire-diameter",
            "1.5mm",
            "--coil-diameter",
            "5mm",
            "--free-length",
            "24.6mm",
            "--length",
            "100mm",
        ],
        ["--length", "longer than the spring's wire"],
    ),
    "design-time": (
        ["design", "sma", "--wire-diameter", "0.5mm", "--time", "1e9s"],
        ["--time", "(0, 3600] s"],
    ),
    "design-current": (
        ["design", "sma", "--wire-diameter", "0.5mm", "--current", "1e6A"],
        ["--current", "(0, 100] A"],
    ),
    "design-points": (
        [
            "design",
            "perversion",
            "--free-length",
            "200mm",
            "--coil-diameter",
            "10mm",
            "--end-to-end",
            "100mm",
            "--points",
            "100000000",
        ],
        ["--points", "3..1,000,000"],
    ),
    "design-negative-wire": (
        [
            "design",
            "spring",
            "--shear-modulus",
            "30GPa",
            "--wire-diameter=-1.5mm",
            "--coil-diameter",
            "5mm",
            "--free-length",
            "24.6mm",
        ],
        ["--wire-diameter", "-1.5 mm", "(0, 100] mm"],
    ),
    "design-plot-unwritable": (
        ["design", "capstan", "--friction", "0.3", "--coils", "2", "--plot", "/proc/x/c.png"],
        ["--plot: ", "cannot write"],
    ),
}


@pytest.mark.parametrize("case", sorted(FLAGS))
def test_bad_flags(
    case: str, tmp_path: Path, good_result: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    res = tmp_path / "res"
    shutil.copytree(good_result, res)
    sc = tmp_path / "sc.toml"
    sc.write_text(CASE1_TEXT)
    out = tmp_path / "out"
    argv = [
        a.replace("{SC}", str(sc)).replace("{OUT}", str(out)).replace("{RES}", str(res))
        for a in FLAGS[case][0]
    ]
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    _check(capsys, argv, FLAGS[case][1])
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


# -------------------------------------------------------------------------------------------------
# damaged result folders


def _truncate(d: Path) -> None:
    data = (d / "result.npz").read_bytes()
    (d / "result.npz").write_bytes(data[: len(data) // 2])


def _random_npz(d: Path) -> None:
    (d / "result.npz").write_bytes(np.random.default_rng(1).bytes(5000))


def _drop_array(d: Path) -> None:
    with np.load(d / "result.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files if k != "curvature"}
    np.savez(d / "result.npz", **arrays)


def _pickled(d: Path) -> None:
    with np.load(d / "result.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["time"] = np.array([{"evil": 1}, None], dtype=object)
    np.savez(d / "result.npz", **arrays)


def _wrong_shape(d: Path) -> None:
    with np.load(d / "result.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["base_transform"] = arrays["base_transform"][:, :3]
    np.savez(d / "result.npz", **arrays)


def _corrupt_member(d: Path) -> None:
    data = bytearray((d / "result.npz").read_bytes())
    for i in range(200, len(data) - 200, 97):
        data[i] ^= 0xFF
    (d / "result.npz").write_bytes(bytes(data))


def _summary(text: str) -> Callable[[Path], None]:
    def f(d: Path) -> None:
        (d / "summary.json").write_text(text)

    return f


def _edit_summary(**changes: object) -> Callable[[Path], None]:
    def f(d: Path) -> None:
        js = json.loads((d / "summary.json").read_text())
        for k, v in changes.items():
            if v is None:
                js.pop(k, None)
            else:
                js[k] = v
        (d / "summary.json").write_text(json.dumps(js))

    return f


def _newer(d: Path) -> None:
    with np.load(d / "result.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["format_version"] = np.int64(99)
    np.savez(d / "result.npz", **arrays)


def _empty(d: Path) -> None:
    for p in d.iterdir():
        p.unlink()


def _not_zip_but_zip(d: Path) -> None:
    with zipfile.ZipFile(d / "result.npz", "w") as z:
        z.writestr("hello.txt", "not an array")


DAMAGE: dict[str, tuple[Callable[[Path], None], list[str]]] = {
    "truncated-npz": (_truncate, ["result.npz", "damaged"]),
    "random-npz": (_random_npz, ["result.npz", "damaged"]),
    "missing-array": (_drop_array, ["result.npz", "missing arrays: curvature"]),
    "pickled-array": (_pickled, ["result.npz", "Python objects"]),
    "wrong-shape": (_wrong_shape, ["result.npz", "base_transform", "shape"]),
    "corrupt-member": (_corrupt_member, ["result.npz", "damaged"]),
    "foreign-zip": (_not_zip_but_zip, ["result.npz", "missing arrays"]),
    "empty-summary": (_summary("{}"), ["summary.json", "outcome"]),
    "not-json": (_summary("{ nope"), ["summary.json", "not JSON"]),
    "list-summary": (_summary("[1, 2]"), ["summary.json", "JSON object"]),
    "unknown-outcome": (_edit_summary(outcome="exploded"), ["summary.json", "unknown outcome"]),
    "no-final": (_edit_summary(final=None), ["summary.json", "'final'"]),
    "newer-format": (_newer, ["format version 99", "upgrade"]),
    "empty-folder": (_empty, ["not a tendrilsim result folder", "result.npz"]),
}

COMMANDS: dict[str, list[str]] = {
    "render": ["render", "{RES}", "-o", "{OUT}"],
    "view": ["view", "{RES}", "-o", "{OUT}.html"],
    "export": ["export", "{RES}", "--format", "urdf", "-o", "{OUT}.urdf"],
    "capstan": ["design", "capstan", "--friction", "0.3", "--result", "{RES}"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("damage", sorted(DAMAGE))
def test_damaged_result(
    damage: str,
    command: str,
    tmp_path: Path,
    good_result: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    res = tmp_path / "res"
    shutil.copytree(good_result, res)
    DAMAGE[damage][0](res)
    out = tmp_path / "out"
    argv = [a.replace("{RES}", str(res)).replace("{OUT}", str(out)) for a in COMMANDS[command]]
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    _check(capsys, argv, DAMAGE[damage][1])
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


def test_corpus_size() -> None:
    n = len(SCENARIOS) + len(FIELD_SCENARIOS) + len(SWEEPS) + len(FLAGS)
    n += len(DAMAGE) * len(COMMANDS)
    assert n >= 60, n
