"""Simulate the paper's case 1 and look at it: figures, an animation and the 3D viewer.

Run::

    MPLBACKEND=Agg python examples/plot_case1.py [OUTPUT_DIR]

Writes into OUTPUT_DIR (default: a new temporary folder) the figures like the paper's Fig. 8
(``tendrilsim.viz.plot(result)`` returns them as matplotlib figures, ``result.plot(name)`` one of
them), a 3 s GIF of the whole run and ``viewer.html``, one offline file to open in a browser.
Takes about 15 s.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import tendrilsim
from tendrilsim import viz
from tendrilsim.viz import animate, write_viewer

EXAMPLES = Path(__file__).resolve().parent


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    result = tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1.toml"))
    print(f"outcome: {result.outcome}, {result.summary['coils']:.2f} coils")
    figures = viz.plot(result)  # {"circumnutation": Figure, "touch": Figure, ...}
    for name, fig in figures.items():
        fig.savefig(out / f"{name}.png", dpi=120)
        print(f"wrote {out / name}.png")
    # one figure, another view angle
    result.plot("coiling", elev=35, azim=-30).savefig(out / "coiling_above.png")
    animate(result, out / "case1.gif", fps=10, duration=3.0, size=(640, 480), dpi=70)
    print(f"wrote {out / 'case1.gif'}")
    print(f"wrote {write_viewer(result, out / 'viewer.html')}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="tendrilsim-")))
