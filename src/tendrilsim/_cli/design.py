"""``tendrilsim design spring|perversion|capstan|sma``: design calculators (paper sections 2, 4).

Flags take quantities with units (``--wire-diameter 0.5mm --start 25degC --time 3s``), converted by
:func:`tendrilsim.units.to_si`. Lengths, temperatures and moduli must carry a unit; a bare number
for a current, a time, a force or ``--h`` is read in A, s, N or W/(m^2 K). Output is a table, or
with ``--json`` one JSON object with SI values (keys in ``docs/design.md``; inf and NaN become
null).
"""

from __future__ import annotations

import argparse

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any

_NEED_UNIT = {"length", "temperature", "pressure"}
_EXAMPLES = {"length": "0.5 mm", "temperature": "25 degC", "pressure": "28 GPa"}

_LENGTH = (0.0, 10.0, True)  # (low, high, low excluded): (0, 10 m]
_TEMPERATURE = (0.0, 1500.0, True)  # above absolute zero, below NiTi's melting point (1583 K)
#: documented ranges of the flags (SI); anything outside is a typo (see docs/design.md)
_RANGES: dict[str, tuple[float, float, bool]] = {
    "--wire-diameter": (0.0, 0.1, True),
    "--coil-diameter": (0.0, 1.0, True),
    "--free-length": _LENGTH,
    "--length": _LENGTH,
    "--end-to-end": (0.0, 10.0, False),
    "--transition": _LENGTH,
    "--shear-modulus": (1e3, 1e12, False),
    "--start": _TEMPERATURE,
    "--target": _TEMPERATURE,
    "--ambient": _TEMPERATURE,
    "--as": _TEMPERATURE,
    "--af": _TEMPERATURE,
    "--ms": _TEMPERATURE,
    "--mf": _TEMPERATURE,
    "--time": (0.0, 3600.0, True),  # an SMA actuation: up to an hour
    # the paper's wires take a few A; 100 A is tendrilsim.mechanics.sma.MAX_CURRENT (a test checks)
    "--current": (0.0, 100.0, True),
    "--trained-length": _LENGTH,
    "--antagonist-length": _LENGTH,
    "--dead-load": (0.0, 1e6, False),
    "--bias-rate": (0.0, 1e9, False),
    "--bias-preload": (0.0, 1e6, False),
    "--h": (0.0, 1e5, True),
    "--tip-tension": (0.0, 1e6, False),
    "--load": (0.0, 1e6, False),
}
#: how a dimension is shown in messages: unit, scale, offset
_SHOW = {
    "length": ("mm", 1e3, 0.0),
    "temperature": ("degC", 1.0, -273.15),
    "pressure": ("GPa", 1e-9, 0.0),
    "time": ("s", 1.0, 0.0),
    "current": ("A", 1.0, 0.0),
    "force": ("N", 1.0, 0.0),
    "stiffness": ("N/m", 1.0, 0.0),
    "heat_transfer_coefficient": ("W/(m^2 K)", 1.0, 0.0),
}


def _check_range(value: float, raw: str, dimension: str, flag: str) -> float:
    from tendrilsim.errors import InputError

    rng = _RANGES.get(flag)
    if rng is None:
        return value
    low, high, low_open = rng
    if (value > low if low_open else value >= low) and value <= high:
        return value
    unit, scale, offset = _SHOW.get(dimension, ("", 1.0, 0.0))
    shown = f"{value * scale + offset:.4g} {unit}".strip()
    lo, hi = f"{low * scale + offset:.6g}", f"{high * scale + offset:.6g}"
    extra = " (absolute zero)" if dimension == "temperature" else ""
    raise InputError(
        f"{flag}: {raw!r} ({shown}) is outside the allowed range "
        f"{'(' if low_open else '['}{lo}{extra}, {hi}] {unit}"
    )


def _count(value: int | None, flag: str, low: int, high: int) -> int | None:
    from tendrilsim.errors import InputError

    if value is not None and not low <= value <= high:
        raise InputError(f"{flag}: {value} is outside the allowed range {low}..{high:,}")
    return value


def _number(value: float | None, flag: str, low: float, high: float) -> float | None:
    import math

    from tendrilsim.errors import InputError

    if value is not None and not (math.isfinite(value) and low <= value <= high):
        raise InputError(f"{flag}: {value:g} is outside the allowed range [{low:g}, {high:g}]")
    return value


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.add_argument("--plot", metavar="FILE", help="write a figure (.png, .pdf, .svg)")


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "spring, perversion, capstan and SMA actuator calculators (paper sections 2 and 4)"


def register(sub: Any) -> None:
    """Add the ``design`` subcommand and its four calculators."""
    p = sub.add_parser(
        "design",
        help=HELP,
        description="Design calculators: the free-coiling spring (Eq. 1, 2, 10), the perversion "
        "centreline, the capstan grip of the coils, and NiTi SMA actuators (Eq. 11 and a lumped "
        "electro-thermal model with hysteresis). Quantities take units, e.g. '0.5mm', '25degC'.",
    )
    calc = p.add_subparsers(dest="calculator", metavar="CALCULATOR")
    calc.required = True

    s = calc.add_parser(
        "spring",
        help="stiffness, coils and coiled length of the FC spring (Eq. 1, 2, 10)",
        description="Helical spring of the free-coiling part: K = G d^4 / (8 D^3 n_c) "
        "= G pi d^4 / (8 D^2 l0), n_c = l0 / (pi D), l1 = c1 n_c d_t; pull force "
        "F = K (s - l1) over the stroke.",
    )
    s.add_argument("--shear-modulus", required=True, metavar="G", help="e.g. '28GPa'")
    s.add_argument("--wire-diameter", required=True, metavar="D_T", help="e.g. '0.5mm'")
    s.add_argument("--coil-diameter", required=True, metavar="D", help="mean diameter, '5mm'")
    g = s.add_mutually_exclusive_group(required=True)
    g.add_argument("--free-length", metavar="L0", help="wire length l0, e.g. '23mm'")
    g.add_argument("--coils", type=float, metavar="N", help="number of coils n_c")
    s.add_argument(
        "--packing",
        type=float,
        default=1.0,
        metavar="C1",
        help="packing coefficient c1 >= 1 of Eq. 10 (default 1)",
    )
    s.add_argument("--length", metavar="S", help="also give the pull force at end-to-end S")
    _common(s)

    v = calc.add_parser(
        "perversion",
        help="centreline of two opposite helices joined by a perversion (zero net twist)",
        description="Two helices of opposite handedness and radius D/2, joined by a smooth "
        "perversion, with total arc length l0 and the given end-to-end distance.",
    )
    v.add_argument("--free-length", required=True, metavar="L0", help="wire length, '200mm'")
    v.add_argument("--coil-diameter", required=True, metavar="D", help="mean diameter, '10mm'")
    v.add_argument("--end-to-end", required=True, metavar="E", help="distance, '100mm'")
    v.add_argument("--wire-diameter", metavar="D_T", help="check that coils do not overlap")
    v.add_argument("--transition", metavar="LT", help="perversion length (default pi D)")
    v.add_argument("--points", type=int, default=401, help="number of points (default 401)")
    v.add_argument(
        "--handedness",
        choices=("right", "left"),
        default="right",
        help="handedness of the first helix (default right)",
    )
    v.add_argument("--save", metavar="FILE.csv", help="write s, x, y, z and the frames as CSV")
    _common(v)

    c = calc.add_parser(
        "capstan",
        help="holding ratio exp(mu theta) and holding force of the coils",
        description="Capstan grip: the coils hold T_load = T_tip exp(mu theta).",
    )
    c.add_argument("--friction", type=float, required=True, metavar="MU", help="coefficient mu")
    g = c.add_mutually_exclusive_group(required=True)
    g.add_argument("--wrap-angle", metavar="THETA", help="e.g. '720deg' or '4turn'")
    g.add_argument("--coils", type=float, metavar="N", help="number of coils (2 pi each)")
    g.add_argument("--result", metavar="DIR", help="a simulation result folder: its coils")
    c.add_argument("--tip-tension", metavar="T", help="tension at the tip end, e.g. '0.1N'")
    c.add_argument("--load", metavar="F", help="load to hold: gives the friction needed")
    _common(c)

    m = calc.add_parser(
        "sma",
        help="current, time and energy of a NiTi actuator (Eq. 11 or the electro-thermal model)",
        description="With --adiabatic: the paper's Eq. (11), c m dT = R i^2 dt (the wire length "
        "cancels): give --time for the current, or --current for the time. Otherwise the lumped "
        "model (Joule heating, still-air convection, latent heat, Liang-Rogers hysteresis): "
        "--current gives the time to finish the transformation, --time the current needed, "
        "--profile runs a current profile such as '2 A for 10 s'; then the wire cools back. "
        "--preset runs one of the paper's devices.",
    )
    m.add_argument("--preset", metavar="NAME", help="coiling-wire, section-module or free-coiling")
    m.add_argument("--adiabatic", action="store_true", help="Eq. (11) only")
    m.add_argument("--wire-diameter", metavar="D_T", help="e.g. '0.5mm'")
    m.add_argument("--length", metavar="L", help="wire length (energy, resistance; default 100mm)")
    m.add_argument("--start", metavar="T0", help="initial temperature (default: ambient)")
    m.add_argument(
        "--target",
        metavar="T1",
        help="temperature to reach; in the model, the austenite finish Af (the other "
        "transformation temperatures move with it)",
    )
    m.add_argument("--ambient", metavar="TA", help="air temperature (default 25degC)")
    m.add_argument("--time", metavar="DT", help="time to reach the target / finish")
    m.add_argument("--current", metavar="I", help="constant current, e.g. '2A'")
    m.add_argument("--profile", metavar="TEXT", help="current profile, e.g. '2 A for 10 s'")
    m.add_argument(
        "--h",
        metavar="H",
        help="heat-transfer coefficient, e.g. '30 W/m^2/K' (default: still-air "
        "natural convection, Churchill-Chu)",
    )
    m.add_argument("--emissivity", type=float, default=0.0, help="radiation (default 0)")
    m.add_argument(
        "--material",
        metavar="NAME|FILE",
        help="material preset or TOML file (default nitinol_table3)",
    )
    m.add_argument(
        "--phase",
        choices=("martensite", "austenite"),
        default="martensite",
        help="resistivity used by Eq. (11) (default martensite)",
    )
    f = m.add_argument_group(
        "forces (a wire, or a spring with --coil-diameter) against a load line",
        "Without a load the wire or spring works against a dead load at the vendor's cooling "
        "deformation force (70 MPa); the thermal run is then repeated under the load.",
    )
    f.add_argument(
        "--coil-diameter", metavar="D", help="mean coil diameter: the actuator is a spring"
    )
    f.add_argument("--coils", type=float, metavar="N", help="active coils of the spring")
    f.add_argument(
        "--trained-length",
        metavar="L0",
        help="hot (zero-force) length of the spring (default close-coiled, N d)",
    )
    f.add_argument("--dead-load", metavar="F", help="a weight on the actuator, e.g. '10 N'")
    f.add_argument("--bias-rate", metavar="K", help="a bias spring's rate, e.g. '200 N/m'")
    f.add_argument(
        "--bias-preload",
        metavar="F",
        help="the bias spring's force at the trained length (default the cooling deformation "
        "force)",
    )
    f.add_argument(
        "--antagonist-length",
        metavar="LM",
        help="an identical cold spring opposite, both this long at mid-stroke (springs only)",
    )
    for flag, dest, what in (
        ("--as", "a_s", "austenite start"),
        ("--af", "a_f", "austenite finish"),
        ("--ms", "m_s", "martensite start"),
        ("--mf", "m_f", "martensite finish"),
    ):
        m.add_argument(flag, dest=dest, metavar="T", help=f"{what} temperature (model only)")
    _common(m)


# ----------------------------------------------------------------------------------------------
# helpers


def _q(value: str | None, dimension: str, flag: str) -> float | None:
    """A flag's value in SI, or None if the flag was not given."""
    from tendrilsim.errors import InputError
    from tendrilsim.units import to_si

    if value is None:
        return None
    text = value.strip()
    try:
        number = float(text)
    except ValueError:
        return _check_range(to_si(text, dimension, flag), value, dimension, flag)
    if dimension in _NEED_UNIT:
        raise InputError(
            f"{flag}: {value!r} needs a unit (e.g. '{_EXAMPLES[dimension]}'); a bare number "
            "would be read in SI and is almost always a mistake here"
        )
    return _check_range(to_si(number, dimension, flag), value, dimension, flag)


def _req(value: str | None, dimension: str, flag: str) -> float:
    """Like :func:`_q` for a flag that argparse already made required."""
    out = _q(value, dimension, flag)
    if out is None:  # pragma: no cover - argparse enforces it
        from tendrilsim.errors import InputError

        raise InputError(f"{flag}: required")
    return out


def _print_json(data: dict[str, Any]) -> None:
    from tendrilsim._json import dumps

    print(dumps(data))


#: the design tables' display units and the SI unit each shows
_SI_OF = {"mm": "m", "um": "m", "degC": "K", "deg": "rad", "GPa": "Pa", "mohm": "ohm", "%": ""}


def _fmt(value: float | None, unit: str, digits: int = 4) -> str:
    """``value`` (SI) shown in ``unit`` (:func:`tendrilsim.units.format_si`)."""
    from tendrilsim.units import format_si

    si = _SI_OF.get(unit, unit)
    return format_si(value, si, scale=unit if unit in _SI_OF else None, digits=digits)


def _table(title: str, rows: list[tuple[str, str]]) -> None:
    print(title)
    if not rows:
        return
    pad = " " * (len(title) - len(title.lstrip()) + 2)
    w = max(len(r[0]) for r in rows)
    for k, v in rows:
        print(f"{pad}{k:<{w}}  {v}")


def _library_errors(fn: Any) -> Any:
    """Turn the maths layer's ValueError into InputError, so the CLI exits 2 without traceback."""
    from tendrilsim.errors import InputError

    try:
        return fn()
    except InputError:
        raise
    except ValueError as exc:
        raise InputError(str(exc)) from exc


# ----------------------------------------------------------------------------------------------
# calculators


def _spring(args: argparse.Namespace) -> int:
    import warnings

    from tendrilsim.mechanics import design_spring

    G = _req(args.shear_modulus, "pressure", "--shear-modulus")
    d = _req(args.wire_diameter, "length", "--wire-diameter")
    D = _req(args.coil_diameter, "length", "--coil-diameter")
    l0 = _q(args.free_length, "length", "--free-length")
    s = _q(args.length, "length", "--length")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        design = _library_errors(
            lambda: design_spring(G, d, D, free_length=l0, coils=args.coils, packing=args.packing)
        )
    notes = [str(w.message) for w in caught]
    if s is not None and s > design.free_length:
        from tendrilsim.errors import InputError

        raise InputError(
            f"--length: {args.length!r} is longer than the spring's wire (free length l0 = "
            f"{design.free_length * 1e3:.4g} mm): a spring cannot be pulled beyond its wire"
        )
    _number(args.coils, "--coils", 1e-3, 1e5)
    curve = design.force_curve(21)
    force_at = None if s is None else _library_errors(lambda: float(design.force_at(s)))
    out = design.to_dict()
    out.update(
        {
            "force_at_free_length": design.force_at_free_length,
            "force_at_length": force_at,
            "length": s,
            "force_curve": curve,
            "warnings": notes,
        }
    )
    if args.plot:
        from tendrilsim.mechanics.plots import plot_spring_force

        plot_spring_force(design, args.plot)
    if args.json:
        _print_json(out)
        return 0
    rows = [
        ("stiffness K", _fmt(design.stiffness, "N/m")),
        ("coils n_c", _fmt(design.coils, "")),
        ("free length l0", _fmt(design.free_length, "mm")),
        ("coiled length l1 (Eq. 10)", _fmt(design.coiled_length, "mm")),
        ("pull distance l0 - l1", _fmt(design.pull_distance, "mm")),
        ("spring index D/d_t", _fmt(design.spring_index, "")),
        ("force at s = l0, K (l0 - l1)", _fmt(out["force_at_free_length"], "N")),
    ]
    if s is not None:
        rows.append((f"force at s = {s * 1e3:.4g} mm", _fmt(force_at, "N")))
    _table("free-coiling spring (paper Eq. 1, 2, 10; F = K (s - l1))", rows)
    print("  over the stroke (the linear law needs a small pitch angle, below ~15 deg):")
    print("  pulled [mm]   force [N]   pitch angle [deg]")
    import numpy as np

    for k in range(0, 21, 4):
        print(
            f"  {curve['pulled'][k] * 1e3:11.4g}   {curve['force'][k]:9.4g}   "
            f"{np.degrees(curve['pitch_angle'][k]):9.3g}"
        )
    for n in notes:
        print(f"warning: {n}")
    return 0


def _perversion(args: argparse.Namespace) -> int:
    import numpy as np

    from tendrilsim.errors import InputError
    from tendrilsim.mechanics import perversion_centreline

    l0 = _req(args.free_length, "length", "--free-length")
    D = _req(args.coil_diameter, "length", "--coil-diameter")
    e = _req(args.end_to_end, "length", "--end-to-end")
    _count(args.points, "--points", 3, 1_000_000)
    if e > l0:
        raise InputError(
            f"--end-to-end: {args.end_to_end!r} is longer than the wire (--free-length "
            f"{args.free_length!r}): the ends of a wire cannot be farther apart than its length"
        )
    d = _q(args.wire_diameter, "length", "--wire-diameter")
    lt = _q(args.transition, "length", "--transition")
    perv = _library_errors(
        lambda: perversion_centreline(
            l0,
            D,
            e,
            wire_diameter=d,
            transition_length=lt,
            n_points=args.points,
            first_handedness=args.handedness,
        )
    )
    arc = perv.polyline_length()
    out = {
        "free_length": perv.free_length,
        "coil_diameter": perv.coil_diameter,
        "end_to_end": perv.end_to_end,
        "transition_length": perv.transition_length,
        "pitch_angle": perv.pitch_angle,
        "pitch": perv.pitch,
        "turns_per_helix": perv.turns_per_helix,
        "net_twist": perv.net_twist,
        "arc_length": perv.free_length,
        "polyline_length": arc,
        "first_handedness": perv.first_handedness,
        "points": perv.s.size,
    }
    if args.save:
        data = np.column_stack(
            (perv.s, perv.points, perv.frames[:, :, 2], perv.frames[:, :, 0], perv.frames[:, :, 1])
        )
        from tendrilsim import _io

        try:
            _io.write_with(
                args.save,
                lambda tmp: np.savetxt(
                    tmp,
                    data,
                    delimiter=",",
                    comments="",
                    header="s,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz",
                ),
                flag="--save: ",
            )
        except OSError as exc:
            raise InputError(f"--save: cannot write {args.save!r} ({exc.strerror})") from exc
        out["saved"] = args.save
    if args.plot:
        from tendrilsim.mechanics.plots import plot_perversion

        plot_perversion(perv, args.plot)
    if args.json:
        _print_json(out)
        return 0
    _table(
        "perversion: two opposite helices of radius D/2 joined smoothly",
        [
            ("wire length l0", _fmt(perv.free_length, "mm")),
            ("end-to-end distance", _fmt(perv.end_to_end, "mm")),
            ("coil diameter D", _fmt(perv.coil_diameter, "mm")),
            ("perversion length", _fmt(perv.transition_length, "mm")),
            ("pitch angle", _fmt(perv.pitch_angle, "deg")),
            ("pitch (axial advance per turn)", _fmt(perv.pitch, "mm")),
            (
                f"turns {perv.first_handedness}-handed = turns of the other",
                _fmt(perv.turns_per_helix, ""),
            ),
            ("net twist", _fmt(perv.net_twist, "rad", 3)),
            (f"polyline length ({perv.s.size} points)", _fmt(arc, "mm", 8)),
        ],
    )
    return 0


def _capstan(args: argparse.Namespace) -> int:
    import math

    from tendrilsim.mechanics import (
        capstan_holding_force,
        capstan_ratio,
        capstan_required_friction,
        capstan_tension_profile,
    )

    mu = args.friction
    _number(mu, "--friction", 0.0, 10.0)
    _number(args.coils, "--coils", 0.0, 1e5)
    if args.result is not None:
        from tendrilsim.errors import InputError
        from tendrilsim.result import load_result

        coils = load_result(args.result).summary.get("coils")
        if coils is None:
            raise InputError(f"--result: {args.result!r} reports no coils (no grasp?)")
        theta = 2.0 * math.pi * float(coils)
    elif args.coils is not None:
        theta = 2.0 * math.pi * args.coils
    else:
        theta = _req(args.wrap_angle, "angle", "--wrap-angle")
    tip = _q(args.tip_tension, "force", "--tip-tension")
    load = _q(args.load, "force", "--load")
    ratio = float(_library_errors(lambda: capstan_ratio(mu, theta)))
    holding = (
        None
        if tip is None
        else float(_library_errors(lambda: capstan_holding_force(tip, mu, theta)))
    )
    needed = None
    if load is not None:
        if tip is None:
            from tendrilsim.errors import InputError

            raise InputError("--load needs --tip-tension (the friction needed depends on both)")
        needed = float(_library_errors(lambda: capstan_required_friction(load, tip, theta)))
    out = {
        "friction_coefficient": mu,
        "wrap_angle": theta,
        "coils": theta / (2 * math.pi),
        "ratio": ratio,
        "tip_tension": tip,
        "holding_force": holding,
        "load": load,
        "required_friction": needed,
    }
    if args.plot:
        from tendrilsim.mechanics.plots import plot_capstan

        phi, T = capstan_tension_profile(1.0 if tip is None else tip, mu, theta)
        plot_capstan(phi, T, args.plot)
    if args.json:
        _print_json(out)
        return 0
    rows = [
        ("friction coefficient mu", _fmt(mu, "")),
        ("wrap angle", f"{_fmt(theta, 'deg')} ({theta / (2 * math.pi):.4g} coils)"),
        ("holding ratio exp(mu theta)", _fmt(ratio, "")),
    ]
    if tip is not None:
        rows += [("tip tension", _fmt(tip, "N")), ("holding force", _fmt(holding, "N"))]
    if load is not None:
        rows += [("load", _fmt(load, "N")), ("friction needed", _fmt(needed, ""))]
    _table("capstan grip of the coils: T_load = T_tip exp(mu theta)", rows)
    return 0


def _material(args: argparse.Namespace) -> Any:
    from tendrilsim.mechanics.materials import get_material

    return get_material(args.material or "nitinol_table3")


def _sma_preset(args: argparse.Namespace) -> int:
    from tendrilsim.errors import InputError
    from tendrilsim.mechanics.sma import evaluate_device, get_device

    dev = get_device(args.preset)
    spring = dev.coil_diameter is not None
    loads = ("--dead-load", "--bias-rate", "--bias-preload", "--antagonist-length")
    extra = [
        f
        for f, v in (
            ("--adiabatic", args.adiabatic),
            ("--wire-diameter", args.wire_diameter),
            ("--length", args.length),
            ("--start", args.start),
            ("--target", args.target),
            ("--time", args.time),
            ("--profile", args.profile),
            ("--material", args.material),
            ("--as", args.a_s),
            ("--af", args.a_f),
            ("--ms", args.m_s),
            ("--mf", args.m_f),
            *_force_flags(args),
        )
        if v and not (spring and f in loads)
    ]
    if extra:
        raise InputError(
            f"--preset: cannot be combined with {', '.join(extra)}; with a preset only --current, "
            "--ambient, --h, --emissivity, --plot and --json apply"
            + (f" (and a load for the spring: {', '.join(loads)})" if spring else "")
        )
    rep = evaluate_device(
        dev,
        h=_q(args.h, "heat_transfer_coefficient", "--h"),
        emissivity=args.emissivity,
        ambient=_q(args.ambient, "temperature", "--ambient"),
        current=_q(args.current, "current", "--current"),
    )
    if args.plot:
        from tendrilsim.mechanics.plots import plot_sma

        plot_sma(
            rep.hold,
            args.plot,
            title=f"{dev.title}: {rep.hold.steps[0].current:g} A until finished, then cooling",
        )
    forces = _preset_forces(args, dev, rep)
    if args.json:
        _print_json(rep.to_dict() | ({} if forces is None else {"forces": forces}))
        return 0
    print(f"{dev.title} (paper section {dev.section})")
    print("  the paper says:")
    for c in dev.claims:
        print(f"    - {c}")
    print("  assumed:")
    for a in dev.assumptions:
        print(f"    - {a}")
    dT = dev.target - dev.ambient
    rows = []
    if rep.eq11_current is not None:
        lo, hi = sorted(rep.eq11_current)
        rows.append(
            (
                f"Eq. 11 current for +{dT:.4g} K in {dev.paper_time:g} s",
                f"{lo:.3g}-{hi:.3g} A (austenite-martensite resistivity)",
            )
        )
    rows += [
        (f"Eq. 11 time at {dev.current:g} A", _fmt(rep.eq11_time, "s", 3)),
        ("  the same with the latent heat", _fmt(rep.eq11_time_latent, "s", 3)),
    ]
    _table("  adiabatic (Eq. 11, no losses):", rows)
    _sma_rows(f"  model, the paper's drive ({_profile_text(dev.profile)}):", rep.paper_drive)
    if dev.stroke is not None:
        kind = "deg" if dev.stroke_unit == "rad" else "mm"
        print(
            f"    stroke reached: {_fmt(rep.stroke_reached, kind, 3)} "
            f"of {_fmt(dev.stroke, kind, 3)}"
        )
    _sma_rows(f"  model, {dev.current:g} A held until finished:", rep.hold)
    if rep.current_for_paper_time is not None:
        print(f"  current to finish in {dev.paper_time:g} s: {rep.current_for_paper_time:.3g} A")
    if forces is not None:
        _sma_force_rows(forces)
    return 0


def _preset_forces(args: argparse.Namespace, dev: Any, rep: Any) -> dict[str, Any] | None:
    """A spring preset's forces, as ``design sma`` gives them for the same spring by its
    geometry (``--wire-diameter``, ``--coil-diameter``, ``--trained-length``; the default load,
    the current held until finished): None for a wire preset."""
    if dev.coil_diameter is None or dev.trained_length is None:
        return None
    from tendrilsim.mechanics.sma import SMASpring

    d, L0 = dev.wire_diameter, dev.trained_length
    element = _library_errors(
        lambda: SMASpring.from_geometry(d, dev.coil_diameter, L0 / d, L0, dev.material)
    )
    load = _sma_load(args, element)
    ambient = _q(args.ambient, "temperature", "--ambient")
    kw = {
        "ambient": dev.ambient if ambient is None else ambient,
        "h": _q(args.h, "heat_transfer_coefficient", "--h"),
        "emissivity": args.emissivity,
    }
    forces = _sma_forces(args, element, load, rep.hold, kw)
    forces.pop("_design")
    forces.pop("_run")
    return forces


def _profile_text(steps: Any) -> str:
    import math

    return ", ".join(
        f"{s.current:g} A "
        + ("until finished" if math.isinf(s.duration) else f"for {s.duration:g} s")
        for s in steps
    )


def _sma_rows(title: str, res: Any) -> None:
    s = res.summary()
    _table(
        title,
        [
            ("time to reach As", _fmt(s["time_to_start"], "s", 3)),
            ("time to finish (Af)", _fmt(s["time_to_finish"], "s", 3)),
            ("energy to finish", _fmt(s["energy_to_finish"], "J", 3)),
            ("energy delivered", _fmt(s["energy"], "J", 3)),
            ("progress reached", _fmt(s["max_progress"], "%", 3)),
            ("peak temperature", _fmt(s["peak_temperature"], "degC", 4)),
            ("peak voltage", _fmt(s["peak_voltage"], "V", 3)),
            ("cooling time (to Mf)", _fmt(s["cooling_time"], "s", 3)),
        ],
    )
    for n in s["notes"]:
        print(f"    note: {n}")


def _sma(args: argparse.Namespace) -> int:
    import math

    from tendrilsim.errors import InputError

    if args.preset:
        return _sma_preset(args)
    d = _q(args.wire_diameter, "length", "--wire-diameter")
    if d is None:
        raise InputError("--wire-diameter: required (or use --preset NAME)")
    length = _q(args.length, "length", "--length")
    start = _q(args.start, "temperature", "--start")
    target = _q(args.target, "temperature", "--target")
    ambient = _q(args.ambient, "temperature", "--ambient")
    time = _q(args.time, "time", "--time")
    current = _q(args.current, "current", "--current")
    _number(args.emissivity, "--emissivity", 0.0, 1.0)
    mat = _material(args)
    given = [
        f
        for f, v in (("--time", time), ("--current", current), ("--profile", args.profile))
        if v is not None
    ]

    if args.adiabatic:
        forced = [f for f, v in _force_flags(args) if v is not None]
        if forced:
            raise InputError(
                f"--adiabatic: {', '.join(forced)} need the model (its forces and the run under "
                "the load); drop --adiabatic"
            )
        return _sma_adiabatic(args, d, length, start, target, ambient, time, current, mat, given)

    from tendrilsim.mechanics.sma import (
        DEFAULT_AMBIENT,
        SMAWire,
        current_for_time,
        simulate_sma,
    )

    if len(given) != 1:
        raise InputError(
            "give exactly one of --current (time to finish), --time (current needed) and "
            f"--profile (a current profile); got {', '.join(given) or 'none'}"
        )
    if target is not None:
        mat = mat.shifted(target)
    temps = {
        "austenite_start": _q(args.a_s, "temperature", "--as"),
        "austenite_finish": _q(args.a_f, "temperature", "--af"),
        "martensite_start": _q(args.m_s, "temperature", "--ms"),
        "martensite_finish": _q(args.m_f, "temperature", "--mf"),
    }
    if any(v is not None for v in temps.values()):
        mat = mat.with_transformation(**temps)
    Ta = DEFAULT_AMBIENT if ambient is None else ambient
    h = _q(args.h, "heat_transfer_coefficient", "--h")
    if args.profile is not None:
        _check_profile_current(args.profile)
    element = _sma_element(args, d, length, mat)
    load = _sma_load(args, element)
    kind = "spring" if hasattr(element, "coil_diameter") else "wire"
    wire = element.wire if kind == "spring" else SMAWire(d, 0.1 if length is None else length, mat)
    kw: dict[str, Any] = {"ambient": Ta, "start": start, "h": h, "emissivity": args.emissivity}
    solved_current = None
    if time is not None:
        solved_current = current_for_time(wire, time, **kw)
        res = simulate_sma(wire, [(solved_current, math.inf)], **kw)
    elif current is not None:
        res = simulate_sma(wire, [(current, math.inf)], **kw)
    else:
        res = simulate_sma(wire, args.profile, **kw)
    summary = res.summary()
    out: dict[str, Any] = {
        "mode": "model",
        "wire_diameter": d,
        "length": wire.length,
        "ambient": Ta,
        "start": res.start,
        "h": h,
        "emissivity": args.emissivity,
        "material": {k: v for k, v in mat.to_dict().items() if k != "sources"},
        "profile": [[s.current, s.duration] for s in res.steps],
        "current": solved_current if solved_current is not None else res.steps[0].current,
        "time": time if time is not None else summary["time_to_finish"],
        **summary,
        "energy_balance": res.energy_balance(),
    }
    forces = _sma_forces(args, element, load, res, kw)
    out["forces"] = forces
    if args.plot:
        from tendrilsim.mechanics.plots import plot_sma

        plot_sma(res, args.plot, design=forces["_design"], loaded=forces["_run"])
    forces.pop("_design")
    forces.pop("_run")
    if args.json:
        _print_json(out)
        return 0
    print(
        f"NiTi {kind} {d * 1e3:.4g} mm x {wire.length * 1e3:.4g} mm, {mat.name}; As/Af "
        f"{mat.austenite_start - 273.15:.4g}/{mat.austenite_finish - 273.15:.4g} degC, Ms/Mf "
        f"{mat.martensite_start - 273.15:.4g}/{mat.martensite_finish - 273.15:.4g} degC; "
        + ("still-air natural convection" if h is None else f"h = {h:g} W/(m^2 K)")
    )
    if solved_current is not None:
        print(f"  current to finish the transformation in {time:g} s: {solved_current:.4g} A")
    _sma_rows(f"  {_profile_text(res.steps)}, then cooling:", res)
    _sma_force_rows(forces)
    return 0


def _force_flags(args: argparse.Namespace) -> tuple[tuple[str, Any], ...]:
    return (
        ("--coil-diameter", args.coil_diameter),
        ("--coils", args.coils),
        ("--trained-length", args.trained_length),
        ("--dead-load", args.dead_load),
        ("--bias-rate", args.bias_rate),
        ("--bias-preload", args.bias_preload),
        ("--antagonist-length", args.antagonist_length),
    )


def _check_profile_current(text: str) -> None:
    from tendrilsim.errors import InputError
    from tendrilsim.mechanics.sma import MAX_CURRENT, parse_current_profile

    for k, step in enumerate(parse_current_profile(text, "--profile")):
        if step.current > MAX_CURRENT:
            raise InputError(
                f"--profile: step {k + 1} asks for {step.current:g} A, above the "
                f"{MAX_CURRENT:g} A tendrilsim accepts (the paper's wires take a few A)"
            )


def _sma_element(args: argparse.Namespace, d: float, length: float | None, mat: Any) -> Any:
    """The force element: a wire (trained length --length) or a spring (--coil-diameter)."""
    from tendrilsim.errors import InputError
    from tendrilsim.mechanics.sma import SMASpring, SMAWireActuator

    D = _q(args.coil_diameter, "length", "--coil-diameter")
    n = _number(args.coils, "--coils", 1e-3, 1e5)
    L0 = _q(args.trained_length, "length", "--trained-length")
    if D is None:
        extra = [f for f, v in (("--coils", n), ("--trained-length", L0)) if v is not None]
        if args.antagonist_length is not None:
            extra.append("--antagonist-length")
        if extra:
            raise InputError(
                f"{', '.join(extra)}: spring flags; give --coil-diameter (the mean coil "
                "diameter) for a spring, or drop them for a straight wire"
            )
        return _library_errors(
            lambda: SMAWireActuator.from_geometry(d, 0.1 if length is None else length, mat)
        )
    if length is not None:
        raise InputError(
            "--length: a spring's wire is pi D n long; give --coils or --trained-length instead"
        )
    if n is None and L0 is None:
        raise InputError("--coil-diameter: a spring needs --coils or --trained-length (or both)")
    if n is None:
        assert L0 is not None
        n = L0 / d  # close-coiled
    if L0 is None:
        L0 = n * d
    if L0 < n * d * (1 - 1e-3):  # 0.1 %: the coil count as rounded by the user
        raise InputError(
            f"--trained-length: {args.trained_length!r} is shorter than the spring's solid "
            f"length n d = {n * d * 1e3:.4g} mm"
        )
    return _library_errors(lambda: SMASpring.from_geometry(d, D, n, L0, mat))


def _rule_force(element: Any, stress: float) -> float:
    """The force at a vendor-rule stress: Wahl-corrected shear for a spring, tensile for a wire."""
    if hasattr(element, "force_at_shear_stress"):
        return float(element.force_at_shear_stress(stress))
    return float(stress * element.force_per_stress)


def _sma_load(args: argparse.Namespace, element: Any) -> Any:
    from tendrilsim.errors import InputError
    from tendrilsim.mechanics.sma import LinearLoad

    dead = _q(args.dead_load, "force", "--dead-load")
    rate = _q(args.bias_rate, "stiffness", "--bias-rate")
    pre = _q(args.bias_preload, "force", "--bias-preload")
    Lm = _q(args.antagonist_length, "length", "--antagonist-length")
    loads = (("--dead-load", dead), ("--bias-rate", rate), ("--antagonist-length", Lm))
    given = [f for f, v in loads if v is not None]
    if len(given) > 1:
        raise InputError(f"give at most one load: {', '.join(given)}")
    if pre is not None and rate is None:
        raise InputError("--bias-preload: needs --bias-rate (the bias spring's rate)")
    if dead is not None:
        return LinearLoad.dead(dead)
    mat = element.material
    deform = mat.deformation_stress if mat.deformation_stress is not None else 70e6
    if rate is not None:
        return LinearLoad.bias(rate, _rule_force(element, deform) if pre is None else pre, element)
    if Lm is not None:
        return _library_errors(lambda: LinearLoad.antagonist(element, Lm))
    return LinearLoad.dead(_rule_force(element, deform))


def _sma_forces(
    args: argparse.Namespace, element: Any, load: Any, res: Any, kw: dict[str, Any]
) -> dict[str, Any]:
    """Vendor-rule forces, the operating points against the load and the run under it."""
    import math

    from tendrilsim.mechanics.sma import actuator_design, simulate_actuator

    mat = element.material
    spring = hasattr(element, "coil_diameter")
    pull_stress = mat.allowed_shear_stress if mat.allowed_shear_stress is not None else 172e6
    deform = mat.deformation_stress if mat.deformation_stress is not None else 70e6
    design = _library_errors(lambda: actuator_design(element, load))
    # the run under the load: 1/200 of the stress-free heating and 1/1000 of its cool-down per
    # step (docs/design.md gives the convergence), at most 1.5 and 3 times as long
    span, t_off = float(res.t[-1]), float(res.switch_off_time)
    dt = min(max(t_off / 200.0, 1e-4), 0.05)
    dt_cool = min(max((span - t_off) / 1000.0, 1e-4), 0.05)
    run = simulate_actuator(
        element, load, list(res.steps), dt=dt, cooling_dt=dt_cool, ambient=kw["ambient"],
        h=kw["h"], emissivity=kw["emissivity"], max_cooling=max(span - t_off, 1.0) * 1.5,
        max_heating=max(t_off, 1.0) * 3.0,
    )  # fmt: skip
    Mf = mat.at_stress(float(run.stress[-1])).martensite_finish
    out: dict[str, Any] = {
        "element": "spring" if spring else "wire",
        "trained_length": float(element.trained_length),
        "rate_austenite": float(element.stiffness(0.0)),
        "rate_martensite": float(element.stiffness(1.0)),
        "pull_stress_rule": pull_stress,
        "deformation_stress_rule": deform,
        "heating_pull_force": _rule_force(element, pull_stress),
        "cooling_deformation_force": _rule_force(element, deform),
        **design.to_dict(),
        "allowed_stress": pull_stress,
        "long_life_strain": mat.long_life_strain,
        "loaded_time_to_finish": run.time_to_finish,
        "loaded_cooling_time": run.cooling_time,
        "loaded_vendor_cooling_time": run.vendor_cooling_time,
        "loaded_stroke": run.stroke,
        "loaded_martensite_finish": Mf,
        "loaded_force_residual": run.force_residual(element, load),
        "loaded_overheated": run.overheated,
        "loaded_dt": dt,
        "loaded_cooling_dt": dt_cool,
        "notes": [],
    }
    if spring:
        out.update(
            {
                "coil_diameter": float(element.coil_diameter),
                "active_coils": float(element.active_coils),
                "spring_index": float(element.index),
                "wahl_factor": float(_wahl(element.index)),
            }
        )
    notes = out["notes"]
    if design.hot_stress > pull_stress * (1 + 1e-9):
        notes.append(
            f"hot stress {design.hot_stress / 1e6:.4g} MPa is above the {pull_stress / 1e6:.4g} "
            "MPa long-life rule"
        )
    if mat.long_life_strain is not None and design.transformation_strain > mat.long_life_strain:
        notes.append(
            f"transformation strain {design.transformation_strain:.2%} is above the long-life "
            f"{mat.long_life_strain:.2%}: a short cycle life"
        )
    if design.transformation_strain == 0.0:
        notes.append(
            "the cold load does not detwin the martensite (stress below the detwinning start): "
            "the stroke is only the elastic difference of the two phases"
        )
        s_s, s_d = mat.detwinning_start_stress, mat.deformation_stress
        if s_s is not None and s_d is not None and s_s > s_d:
            notes.append(
                f"this material detwins from {s_s / 1e6:.4g} MPa, above its {s_d / 1e6:.4g} MPa "
                "cooling deformation rule; trained actuator wire detwins lower: --material "
                "flexinol (docs/design.md, Materials)"
            )
    if float(run.martensite_fraction.min()) >= 1.0:
        As = mat.at_stress(float(run.stress.max())).austenite_start
        notes.append(
            f"under the load the wire does not transform: it peaks at "
            f"{run.peak_temperature - 273.15:.4g} degC, below As = {As - 273.15:.4g} degC "
            "(raised by the stress); no stroke, nothing to cool back"
        )
    elif not math.isfinite(run.time_to_finish) and math.isfinite(res.time_to_finish):
        notes.append(
            "under the load the transformation does not finish (Af raised by the stress): "
            f"{1 - float(run.martensite_fraction.min()):.0%} of it"
        )
    out["_design"] = design
    out["_run"] = run
    return out


def _wahl(index: float) -> float:
    from tendrilsim.mechanics.sma import wahl_factor

    return float(wahl_factor(index))


def _sma_force_rows(f: dict[str, Any]) -> None:
    def mpa(v: float) -> str:
        return f"{v / 1e6:.4g} MPa"

    def mm(v: float) -> str:
        return _fmt(v, "mm")

    def newton(v: float) -> str:
        return _fmt(v, "N")

    spring = f["element"] == "spring"
    measure = "Wahl-corrected shear" if spring else "tensile"
    rows = []
    if spring:
        rows += [
            (
                "coil diameter D, active coils n",
                f"{mm(f['coil_diameter'])}, {f['active_coils']:.4g}",
            ),
            ("spring index C, Wahl factor K_W", f"{f['spring_index']:.4g}, {f['wahl_factor']:.4g}"),
        ]
    rates = f"{f['rate_austenite']:.4g} / {f['rate_martensite']:.4g} N/m"
    pull = f"heating pull force ({mpa(f['pull_stress_rule'])} {measure})"
    deform = f"cooling deformation force ({mpa(f['deformation_stress_rule'])})"
    rows += [
        ("trained (hot, zero-force) length", mm(f["trained_length"])),
        ("rate hot / cold (two-modulus)", rates),
        (pull, newton(f["heating_pull_force"])),
        (deform, newton(f["cooling_deformation_force"])),
    ]
    _table("  forces (vendor rules: Dynalloy Flexinol 172 / 70 MPa):", rows)
    if f["load_kind"] == "dead load":
        load = f"a dead load of {newton(f['load_force'])}"
    else:
        article = "an" if f["load_kind"] == "antagonist" else "a"
        line = f"{f['load_rate']:.4g} N/m, {newton(f['load_force'])} at {mm(f['load_at_length'])}"
        load = f"{article} {f['load_kind']} ({line})"
    L0 = f["trained_length"]
    life = f["long_life_strain"]
    strain = f"{f['transformation_strain']:.3%}"
    if life is not None:
        strain += f" (long-life {life:.3%})"
    stress = f"{mpa(f['hot_stress'])} / {mpa(f['cold_stress'])} (rule {mpa(f['allowed_stress'])})"
    mf = _fmt(f["loaded_martensite_finish"], "degC")
    rows = [
        ("length hot / cold", f"{mm(f['hot_length'])} / {mm(f['cold_length'])}"),
        ("stroke", f"{mm(f['stroke'])} ({f['stroke'] / L0:.3%} of the trained length)"),
        ("force hot / cold", f"{newton(f['hot_force'])} / {newton(f['cold_force'])}"),
        (f"{measure} stress hot / cold", stress),
        ("transformation strain (cold)", strain),
        ("work per cycle", f"{f['work_per_cycle'] * 1e3:.4g} mJ"),
        ("time to finish under the load", _fmt(f["loaded_time_to_finish"], "s", 3)),
        (f"cooling time under the load (to Mf = {mf})", _fmt(f["loaded_cooling_time"], "s", 3)),
        (
            "  leaving out the last 0.5 % of the stroke",
            _fmt(f["loaded_vendor_cooling_time"], "s", 3),
        ),
    ]
    _table(f"  against {load}:", rows)
    for n in f["notes"]:
        print(f"    note: {n}")


def _sma_adiabatic(
    args: argparse.Namespace,
    d: float,
    length: float | None,
    start: float | None,
    target: float | None,
    ambient: float | None,
    time: float | None,
    current: float | None,
    mat: Any,
    given: list[str],
) -> int:
    from tendrilsim.errors import InputError
    from tendrilsim.mechanics.sma import (
        DEFAULT_AMBIENT,
        SMAWire,
        adiabatic_current,
        adiabatic_drive,
        adiabatic_time,
    )

    if args.profile is not None or len(given) != 1:
        raise InputError(
            "--adiabatic: give exactly one of --time (for the current) and --current (for the "
            f"time); got {', '.join(given) or 'none'}"
        )
    if target is None:
        raise InputError("--target: required with --adiabatic (e.g. '80degC')")
    T0 = start if start is not None else (ambient if ambient is not None else DEFAULT_AMBIENT)
    dT = target - T0
    if dT <= 0:
        raise InputError(
            f"--target ({target - 273.15:.4g} degC) must be above --start ({T0 - 273.15:.4g} degC)"
        )
    out: dict[str, Any] = {
        "mode": "adiabatic",
        "wire_diameter": d,
        "start": T0,
        "target": target,
        "temperature_rise": dT,
        "phase": args.phase,
        "material": mat.name,
    }
    if time is not None:
        i = adiabatic_current(d, dT, time, material=mat, phase=args.phase)
        rng = [
            adiabatic_current(d, dT, time, material=mat, phase=p)
            for p in ("austenite", "martensite")
        ]
        t = time
        out.update({"current": i, "time": t, "current_range": rng})
    else:
        assert current is not None
        t = adiabatic_time(d, dT, current, material=mat, phase=args.phase)
        rng = [
            adiabatic_time(d, dT, current, material=mat, phase=p)
            for p in ("martensite", "austenite")
        ]
        i = current
        out.update({"current": i, "time": t, "time_range": rng})
    if length is not None:
        out.update(adiabatic_drive(SMAWire(d, length, mat), i, dT, phase=args.phase))
    if args.plot:
        raise InputError("--plot: the adiabatic Eq. (11) has no time history; drop --adiabatic")
    if args.json:
        _print_json(out)
        return 0
    rows = [
        ("wire diameter", _fmt(d, "mm")),
        ("temperature rise", f"{_fmt(T0, 'degC')} -> {_fmt(target, 'degC')} (+{dT:.4g} K)"),
    ]
    if time is not None:
        lo, hi = sorted(out["current_range"])
        rows += [
            ("time", _fmt(time, "s")),
            (f"current ({args.phase} resistivity)", _fmt(i, "A")),
            ("current range over both resistivities", f"{lo:.3g}-{hi:.3g} A"),
        ]
    else:
        lo, hi = sorted(out["time_range"])
        rows += [
            ("current", _fmt(i, "A")),
            (f"time ({args.phase} resistivity)", _fmt(t, "s")),
            ("time range over both resistivities", f"{lo:.3g}-{hi:.3g} s"),
        ]
    if length is not None:
        rows += [
            ("length", _fmt(length, "mm")),
            ("resistance", _fmt(out["resistance"], "ohm")),
            ("voltage", _fmt(out["voltage"], "V")),
            ("energy m c dT", _fmt(out["energy"], "J")),
        ]
    _table("Eq. (11), c m dT = R i^2 dt (adiabatic, no latent heat; the length cancels)", rows)
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the chosen calculator; return the exit code."""
    from tendrilsim import _io
    from tendrilsim.errors import InputError

    handlers = {"spring": _spring, "perversion": _perversion, "capstan": _capstan, "sma": _sma}
    for flag in ("plot", "save"):  # output files are checked before any work
        if getattr(args, flag, None):
            _io.check_output_file(getattr(args, flag), flag=f"--{flag}: ")
    try:
        return int(handlers[args.calculator](args))
    except InputError:
        raise
    except ValueError as exc:  # the maths layer's argument errors are the user's input errors
        raise InputError(str(exc)) from exc
