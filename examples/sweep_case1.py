"""A design-space sweep from Python: which supports can case 1's tendril grasp?

Runs ``examples/sweep_tilt_radius.toml`` on a local Dask cluster (all cores), stores the table
as Parquet in OUTDIR, reads it back with pandas alone, and draws the outcome map.

Run: ``python examples/sweep_case1.py [OUTDIR]`` (default: a temporary folder). Needs
``pip install 'tendrilsim[sweep,viz]'``.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import pandas as pd

import tendrilsim
from tendrilsim.viz import save_sweep_maps

HERE = Path(__file__).resolve().parent


def main(outdir: Path) -> None:
    """Run the sweep, summarise it per tilt, draw its maps."""
    table = outdir / "tilt_radius"
    df = tendrilsim.sweep(HERE / "sweep_tilt_radius.toml", table)
    print(f"{len(df)} scenarios; outcomes: {df['outcome'].value_counts().to_dict()}")
    # the same table without tendrilsim: the folder is a Parquet dataset
    again = pd.read_parquet(table).sort_values("scenario").reset_index(drop=True)
    assert again["outcome"].equals(df["outcome"])
    grasped = df[df["outcome"] == "grasped"]
    by_tilt = grasped.groupby("tilt")["support.0.radius"].agg(["min", "max", "count"])
    for tilt, row in by_tilt.iterrows():
        print(
            f"tilt {math.degrees(float(tilt)):4.0f} deg: grasped for radius "
            f"{row['min'] * 1e3:.2f}-{row['max'] * 1e3:.2f} mm ({int(row['count'])} of 12)"
        )
    for p in save_sweep_maps(table, outdir / "maps", which=["outcome", "coils"], x="tilt"):
        print(f"wrote {p}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp()))
