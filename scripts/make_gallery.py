"""Regenerate the figures of ``docs/gallery.md`` from freshly simulated paper cases 1 and 2.

Run (CI runs it)::

    MPLBACKEND=Agg python scripts/make_gallery.py [--out docs/gallery] [--dpi 110]

Simulates ``examples/paper_case1.toml`` and ``paper_case2.toml`` and writes every figure that
applies to each run as ``docs/gallery/case1_<figure>.png`` and ``case2_<figure>.png``; runs the
example sweeps ``examples/sweep_radius_distance.toml``, ``sweep_tilt_radius.toml`` and
``sweep_climb_trellis.toml`` (coarse
grids of a few hundred scenarios, on a local Dask cluster) and writes their design maps as
``docs/gallery/<sweep>_<map>.png``; draws the climber examples' history and pose
(``docs/gallery/climb_*.png``); then checks that each image named in ``docs/gallery.md``
exists (exit 1 if one is missing).
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

import tendrilsim
from tendrilsim.viz import save_figures, save_sweep_maps

ROOT = Path(__file__).resolve().parents[1]
CASES = {"case1": "paper_case1.toml", "case2": "paper_case2.toml"}
#: case 1 again, with the tight coiling law and a 0.25 mm tendril radius: the coiling figure only
TIGHT = {"coiling.law": "tight", "tendril.radius": "0.25 mm"}
#: example sweep -> (horizontal axis, maps)
SWEEPS = {
    "sweep_radius_distance": ("support.0.radius", ("outcome", "coils", "pull_distance")),
    "sweep_tilt_radius": ("tilt", ("outcome", "coils")),
    "sweep_climb_trellis": ("bar_spacing", ("outcome", "mean_speed", "anchor_height")),
}
#: climber examples whose history and pose go into the gallery (docs/climbing.md)
CLIMBS = {"climb_trellis": "climb_trellis.toml", "climb_stall": "climb_stall.toml"}


def climbs(out: Path, dpi: float) -> None:
    """The climb history and the final pose of each of :data:`CLIMBS`."""
    from tendrilsim.climber import load_climber_scenario, simulate_climber
    from tendrilsim.viz.climber import render_climber

    for name, file in CLIMBS.items():
        result = simulate_climber(load_climber_scenario(ROOT / "examples" / file))
        with tempfile.TemporaryDirectory() as folder:
            for p in render_climber(result, Path(folder) / name, dpi=dpi):
                target = out / f"{name}_{p.stem.removeprefix('climb_')}.png"
                shutil.copyfile(p, target)
                print(
                    f"wrote {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}"
                )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "gallery"))
    ap.add_argument("--dpi", type=float, default=110.0)
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    for case, name in CASES.items():
        result = tendrilsim.simulate(tendrilsim.load_scenario(ROOT / "examples" / name))
        with tempfile.TemporaryDirectory() as folder:  # save_figures owns its folder
            for p in save_figures(result, Path(folder) / case, "png", dpi=args.dpi):
                target = out / f"{case}_{p.name}"
                shutil.copyfile(p, target)
                print(
                    f"wrote {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}"
                )
    data = tendrilsim.scenario.read_toml(ROOT / "examples" / CASES["case1"])
    for key, value in TIGHT.items():
        table, field = key.split(".")
        data[table][field] = value
    tight = tendrilsim.simulate(tendrilsim.scenario.scenario_from_dict(data, "case 1, tight"))
    target = out / "case1_tight_coiling.png"
    fig = tight.plot("coiling")
    tmp_png = out / ".case1_tight_coiling.png"
    fig.savefig(tmp_png, dpi=args.dpi, format="png")
    tmp_png.replace(target)
    print(f"wrote {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}")
    climbs(out, args.dpi)
    with tempfile.TemporaryDirectory() as folder:
        for name, (x, maps) in SWEEPS.items():
            table = Path(folder) / name
            tendrilsim.sweep(ROOT / "examples" / f"{name}.toml", table)
            for p in save_sweep_maps(table, table / "maps", "png", dpi=args.dpi, which=maps, x=x):
                target = out / f"{name}_{p.stem.removeprefix('map_')}.png"
                shutil.copyfile(p, target)
                print(
                    f"wrote {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}"
                )
    page = ROOT / "docs" / "gallery.md"
    missing = []
    if page.is_file() and out.resolve() == (ROOT / "docs" / "gallery").resolve():
        for ref in re.findall(r"\]\((gallery/[^)]+\.png)\)", page.read_text(encoding="utf-8")):
            if not (ROOT / "docs" / ref).is_file():
                missing.append(ref)
    for ref in missing:
        print(f"docs/gallery.md names {ref}, which was not made", file=sys.stderr)
    print(f"gallery done in {time.perf_counter() - t0:.1f} s")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
