"""``tendrilsim demo``: a short kinematics demonstration, printing a coiled tendril's frames."""

from __future__ import annotations

import argparse

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "print the frames of a tendril coiled into a helix (kinematics demo)"


def register(sub: Any) -> None:
    """Add the ``demo`` subcommand."""
    p = sub.add_parser(
        "demo",
        help=HELP,
        description="Coil a 50 mm, 100-section tendril into a helix of 1 mm radius and 4 turns "
        "(constant curvature and torsion; the helix axis is tilted by its pitch angle since the "
        "tendril starts along z) and print every tenth section frame.",
    )
    p.add_argument("--every", type=int, default=10, help="print every N-th frame (default 10)")


def run(args: argparse.Namespace) -> int:
    """Run the demo; return the exit code."""
    from tendrilsim.errors import InputError
    from tendrilsim.kinematics import chain_frames, helix_chain

    if args.every < 1:
        raise InputError(f"--every: must be >= 1, got {args.every}")
    n, L, a, turns = 100, 0.05, 1.0e-3, 4.0
    h = helix_chain(L, n, a, turns)
    kappa, tau = h.kappa, h.tau
    frames = chain_frames(h.curvature, h.length, h.phi)
    print(
        f"tendril: L = {L * 1e3:.1f} mm in {n} sections; helix radius {a * 1e3:.2f} mm, "
        f"{turns:g} turns, curvature {kappa:.1f} 1/m, torsion {tau:.1f} 1/m"
    )
    print(f"{'frame':>5} {'x [mm]':>9} {'y [mm]':>9} {'z [mm]':>9}   tangent (z axis)")
    for i in range(0, n + 1, args.every):
        p = frames[i, :3, 3] * 1e3
        t = frames[i, :3, 2]
        print(
            f"{i:5d} {p[0]:9.3f} {p[1]:9.3f} {p[2]:9.3f}   ({t[0]:+.3f}, {t[1]:+.3f}, {t[2]:+.3f})"
        )
    return 0
