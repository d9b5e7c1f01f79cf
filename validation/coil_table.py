"""The comparison of docs/paper-comparison.md: the ``elastic``, ``geodesic`` and ``tight`` laws
against the Cosserat-rod reference (``validation/rod_reference.py``), row by row, and the rod's
own resolution study.

    python validation/coil_table.py                 # the table, n = 50 (about 15 min on 1 core)
    python validation/coil_table.py --convergence   # the rod's elements and time step study
    python validation/coil_table.py --rows 1,2 -j 1 # some rows only

Every row is case 1's geometry (``examples/paper_case1.toml``) with a 0.25 mm tendril radius (the
paper's 0.5 mm SMA coiling wire, section 4.2.1), changed as the row says. tendrilsim gives the
first contact (arc length ``s_c``) and the arrival heading ``alpha0``; the rod is built on them,
so both models start from the same touch. Prints a Markdown table and the run time; ``-o FILE``
also writes the rows as JSON.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "validation"))

from rod_reference import RodCase, run_rod, stable_dt  # noqa: E402

R_TENDRIL = 0.25e-3  # m


@dataclass(frozen=True)
class Row:
    label: str
    frame: str = "sensed"
    R: float = 1e-3  # support radius, m
    cone: float = 35.0  # deg
    a_kappa: float = 0.6  # a kappa0
    mu: float = 0.0


ROWS: list[Row] = [
    Row("sensed, R 3 mm, cone 35, a k0 0.6", R=3e-3),
    Row("sensed, R 3 mm, cone 35, a k0 1.5", R=3e-3, a_kappa=1.5),
    Row("sensed, R 3 mm, cone 20, a k0 0.6", R=3e-3, cone=20.0),
    Row("sensed, R 3 mm, cone 20, a k0 1.5", R=3e-3, cone=20.0, a_kappa=1.5),
    Row("material, R 3 mm, cone 35, a k0 0.6", R=3e-3, frame="material"),
    Row("material, R 3 mm, cone 35, a k0 1.5", R=3e-3, frame="material", a_kappa=1.5),
    Row("sensed, mu 0.3, R 3 mm, a k0 0.6", R=3e-3, mu=0.3),
    Row("sensed, mu 0.3, R 3 mm, a k0 1.5", R=3e-3, mu=0.3, a_kappa=1.5),
    Row("sensed, R 3 mm, a k0 0.25 (below grip)", R=3e-3, a_kappa=0.25),
    Row("sensed, R 1 mm, cone 35, a k0 0.6"),
    Row("sensed, R 1 mm, cone 35, a k0 1.5", a_kappa=1.5),
]


def scenario(row: Row, law: str) -> dict[str, Any]:
    d = tomllib.loads((ROOT / "examples" / "paper_case1.toml").read_text())
    d = copy.deepcopy(d)
    d["tendril"]["radius"] = f"{R_TENDRIL!r} m"
    d["tendril"]["sections"] = 400
    d["free_coiling"]["enabled"] = False
    d["circumnutation"]["cone_angle"] = f"{row.cone} deg"
    a = row.R + R_TENDRIL
    # the support's axis where the straight tendril passes it at about half its length
    dist = 25e-3 * math.sin(math.radians(row.cone)) + 0.5 * a
    d["support"][0].update(
        radius=f"{row.R!r} m",
        center=[f"{dist / math.sqrt(2)!r} m", f"{dist / math.sqrt(2)!r} m", "0 mm"],
    )
    d["coiling"]["law"] = law
    d["coiling"]["min_turns"] = 0.0
    if law == "elastic":
        d["coiling"]["rest_curvature"] = f"{row.a_kappa / a!r} 1/m"
        d["coiling"]["curvature_frame"] = row.frame
    return d


def law_numbers(
    row: Row, laws: tuple[str, ...] = ("geodesic", "tight", "elastic")
) -> dict[str, Any]:
    """The laws' outcome and coils on the row, and tendrilsim's first contact (arc length
    ``s_c``) and arrival heading ``alpha0`` (from the ``geodesic`` run, which must be in
    ``laws``)."""
    import tendrilsim
    from tendrilsim.scenario import scenario_from_dict

    out: dict[str, Any] = {}
    for law in laws:
        res = tendrilsim.simulate(scenario_from_dict(scenario(row, law)))
        s = res.summary
        out[law] = {"outcome": s["outcome"], "coils": s["coils"]}
        if law == "geodesic":
            fc = s["first_contact"]
            sup = s["supports"][s["support"]["index"]]
            c, ax = np.array(sup["center"]), np.array(sup["axis"])
            p = np.array(fc["point"]) - c
            w = p - (p @ ax) * ax
            e_psi = np.cross(ax, w / np.linalg.norm(w))
            t = res.base_after_search[:3, 2]
            out["alpha0"] = math.atan2(abs(t @ e_psi), abs(t @ ax))
            out["s_c"] = fc["arclength"]
    return out


def rod_case(row: Row, laws: dict[str, Any], n: int, dt: float, hold: str = "reflex") -> RodCase:
    a = row.R + R_TENDRIL
    return RodCase(
        R=row.R, r=R_TENDRIL, s_c=laws["s_c"], alpha0=laws["alpha0"], kappa0=row.a_kappa / a,
        frame=row.frame, mu=row.mu, n_elements=n, dt=dt, reflex_time=0.5, ramp_time=0.05,
        max_time=2.0, hold=hold,
    )  # fmt: skip


def one(args: tuple[Row, int, float, str]) -> dict[str, Any]:
    row, n, dt, hold = args
    laws = law_numbers(row)
    case = rod_case(row, laws, n, 0.0, hold)
    # dt > 0: the step (s); dt <= 0: -dt times stable_dt (0: stable_dt itself)
    dt = dt if dt > 0 else (-dt if dt < 0 else 1.0) * stable_dt(case)
    case = rod_case(row, laws, n, dt, hold)
    res = run_rod(case)
    return {"row": row.__dict__, "n": n, "dt": dt, "laws": laws, "rod": res.row()}


def _fmt(x: Any, digits: int = 3) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return "-" if math.isnan(x) else f"{x:.{digits}f}"
    return str(x)


def print_table(results: list[dict[str, Any]]) -> None:
    print(
        "| # | row | alpha0 | rod turns | rod grip | rod settled | elastic | geodesic | tight "
        "| elastic - rod | rod heading | alpha_e | rod run |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    from tendrilsim.behaviour._coil_laws import elastic_heading

    for r in results:
        row, laws, rod = r["row"], r["laws"], r["rod"]
        i = next((k for k, x in enumerate(ROWS, 1) if x.label == row["label"]), "-")
        a = row["R"] + R_TENDRIL
        el = laws["elastic"]
        el_text = f"{el['coils']:.3f}" if el["coils"] is not None else el["outcome"]
        if el["outcome"] not in ("grasped", "short_wrap"):
            el_text = el["outcome"]
        gap = "-"
        if el["coils"] is not None and rod["grip"] and el["outcome"] == "grasped":
            gap = f"{(el['coils'] / rod['turns'] - 1) * 100:+.1f} %"
        ae = math.degrees(elastic_heading(a, row["a_kappa"] / a, row["frame"], 0.75))
        reach = rod["reflex_reached"] * 1e3
        grip = "grip" if rod["grip"] else "lift-off"
        if not rod["reflex_done"]:
            grip = f"reflex stalled at {reach:.0f} mm"
        print(
            f"| {i} | {row['label']} | {math.degrees(laws['alpha0']):.1f} deg "
            f"| {rod['turns']:.3f} | {grip} "
            f"({rod['contact_fraction'] * 100:.0f} % in contact, penetration "
            f"{rod['penetration'] / R_TENDRIL * 100:.1f} % r) "
            f"| {'yes' if rod['settled'] else 'NO'} "
            f"| {el_text} | {_fmt(laws['geodesic']['coils'])} | {_fmt(laws['tight']['coils'])} "
            f"| {gap} | {_fmt(math.degrees(rod['heading']), 1)} deg | {ae:.1f} deg "
            f"| {rod['wall_time']:.0f} s (n {r['n']}) |"
        )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rows", default="", help="1-based row numbers, comma separated")
    p.add_argument("--convergence", action="store_true", help="the rod's resolution study")
    p.add_argument("-n", type=int, default=50, help="rod elements over the tendril")
    p.add_argument("--dt", type=float, default=0.0, help="time step, s (0: stable_dt)")
    p.add_argument("-j", type=int, default=2, help="processes")
    p.add_argument(
        "--study", default="100:1,50:0.5,50:1,25:1",
        help="--convergence runs: elements:dt factor on stable_dt, comma separated",
    )  # fmt: skip
    p.add_argument(
        "--hold", default="reflex", choices=("reflex", "node", "never"),
        help="sensed frame: when the rest curvature's direction is held in the material",
    )  # fmt: skip
    p.add_argument("-o", type=Path, default=None, help="write the rows as JSON")
    p.add_argument("--show", type=Path, nargs="+", default=None, help="print saved JSON rows")
    o = p.parse_args()
    if o.show:
        print_table([r for f in o.show for r in json.loads(f.read_text())])
        return
    t0 = time.perf_counter()
    rows = ROWS
    if o.rows:
        rows = [ROWS[int(k) - 1] for k in o.rows.split(",")]
    if o.convergence:
        # elements at a factor on the automatic step (stable_dt, on the row's own geometry)
        study = [tuple(map(float, x.split(":"))) for x in o.study.split(",")]
        jobs = [(rows[0], int(n), -f, o.hold) for n, f in study]
    else:
        jobs = [(row, o.n, o.dt, o.hold) for row in rows]
    results = []
    with ProcessPoolExecutor(o.j) as pool:
        for r in pool.map(one, jobs):
            results.append(r)
            if o.o is not None:  # as they come: a long run can be read while it goes on
                o.o.write_text(json.dumps(results, indent=1, default=float))
    if o.convergence:
        for r in results:
            rod = r["rod"]
            print(
                f"{r['row']['label']:40s} n {r['n']:4d} dt {r['dt'] * 1e6:.2f} us  turns "
                f"{rod['turns']:.4f}  heading {math.degrees(rod['heading']):.2f} deg  "
                f"wrapped {rod['wrapped_length'] * 1e3:.2f} mm  contact "
                f"{rod['contact_fraction'] * 100:.0f} %  penetration "
                f"{rod['penetration'] / R_TENDRIL * 100:.1f} % r  self-distance "
                f"{rod['self_distance'] * 1e3:.3f} mm  settled {rod['settled']} at "
                f"{rod['sim_time']:.2f} s  {rod['wall_time']:.0f} s"
            )
    else:
        print_table(results)
    print(f"\nrun time {time.perf_counter() - t0:.0f} s ({len(jobs)} rod runs, {o.j} processes)")


if __name__ == "__main__":
    main()
