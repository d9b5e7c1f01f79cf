"""Benchmark of the modular robot's co-simulation (docs/robot.md).

Measures, on this machine and in the same run:

- one control period of one spring with :class:`tendrilsim.mechanics.sma.SMAStepper` (50 ms
  at 2 A; the wire heats on through the batches toward its 2 A equilibrium), against the
  baseline: the same 10 s drive solved at once by ``simulate_sma`` (solve_ivp), divided by its
  200 periods;
- a whole robot run of ``examples/robot_pole.toml`` (22 paper modules, timer), per run and per
  control period, with the ``statics`` hinge (the default) and the ``kinematic`` one, run in
  turns; the time per module per control step of each and their ratio (issue 18: statics at
  most 1.5x kinematic), for the file (1 g) and in microgravity;
- the statics with friction (hinge ``statics-friction``: one convex program per step, Clarabel)
  against the frictionless statics (``statics``, the default, the baseline) on the same file,
  in turns, over the first control periods after the first contact
  (:func:`friction_vs_frictionless`; target at most 1.5x per control step), with the friction
  statics' periods that did not converge;
- the same file with the ``mujoco`` engine against the ``kinematic`` engine, in turns
  (:func:`mujoco_vs_kinematic`, issue 19: at most 2x): the physics timestep, MuJoCo's steps per
  control period, each run's control steps and outcome, the time per run and per control step.

Run: ``python benchmarks/bench_robot.py [--quick] [--friction-only]``. Prints medians (p10, p90)
and the ratio;
always exits 0 (a report, not a test).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

from _common import Bench, fmt_time, run_round_robin, stats, table

from tendrilsim.mechanics.sma import SMAStepper, get_device, simulate_sma
from tendrilsim.robot import load_robot_scenario, simulate_robot
from tendrilsim.robot.engines import KinematicEngine

#: time spent in the engine (the hinge model's mechanics), summed per run
_ENGINE_TIME = [0.0]
_advance = KinematicEngine.advance


def _timed_advance(self: KinematicEngine, t: float, dt: float, springs: object) -> object:
    t0 = time.perf_counter()
    out = _advance(self, t, dt, springs)  # type: ignore[arg-type]
    _ENGINE_TIME[0] += time.perf_counter() - t0
    return out


KinematicEngine.advance = _timed_advance  # type: ignore[method-assign,assignment]

POLE = Path(__file__).resolve().parents[1] / "examples" / "robot_pole.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer rounds and runs")
    ap.add_argument(
        "--friction-only", action="store_true", help="only the friction statics' comparison"
    )
    args = ap.parse_args()
    if args.friction_only:
        friction_vs_frictionless(load_robot_scenario(POLE), 1 if args.quick else 3)
        return
    wire = get_device("section-module").wire
    stepper = SMAStepper(wire)
    for _ in range(40):  # into the transformation range, where the model does the most work
        stepper.step(2.0, 0.05)
    ns = {"s": stepper, "simulate_sma": simulate_sma, "wire": wire}
    step = Bench("SMAStepper.step, 50 ms at 2 A", "s.step(2.0, 0.05); s.time = 2.0", ns)
    whole = Bench(
        "simulate_sma, 2 A for 10 s (200 periods)",
        "simulate_sma(wire, [(2.0, 10.0)], cool=False, points_per_step=2)",
        ns,
    )
    rounds = 20 if args.quick else 100
    run_round_robin([step, whole], rounds, batch_ns=2e6)
    st, wh = stats(step.samples), stats(whole.samples)
    per_period = wh["median_ns"] / 200.0
    rows = [
        [step.name, fmt_time(st["median_ns"]), fmt_time(st["p10_ns"]), fmt_time(st["p90_ns"])],
        [whole.name, fmt_time(wh["median_ns"]), fmt_time(wh["p10_ns"]), fmt_time(wh["p90_ns"])],
    ]
    print(table(["benchmark", "median", "p10", "p90"], rows, [False, True, True, True]))
    print(
        f"stepper per period / solve_ivp per period: {st['median_ns'] / per_period:.2f} "
        f"({fmt_time(st['median_ns'])} vs {fmt_time(per_period)})"
    )
    base = load_robot_scenario(POLE)
    runs = 2 if args.quick else 5
    for label, world in (("1 g (the file)", base.world), ("microgravity", None)):
        if world is None:
            world = base.world.model_copy(update={"gravity": (0.0, 0.0, 0.0)})
        per: dict[str, list[float]] = {"kinematic": [], "statics": []}
        mech: dict[str, list[float]] = {"kinematic": [], "statics": []}
        info: dict[str, tuple[int, str]] = {}
        scs = {
            h: base.model_copy(
                update={"robot": base.robot.model_copy(update={"hinge": h}), "world": world}
            )
            for h in per
        }
        for sc in scs.values():
            simulate_robot(sc)  # warm up (numba caches, imports)
        for _ in range(runs):
            for h, sc in scs.items():  # in turns: both see the same machine load
                _ENGINE_TIME[0] = 0.0
                t0 = time.perf_counter()
                r = simulate_robot(sc)
                el = time.perf_counter() - t0
                steps = int((r.time > r.summary["search_end"]).sum())
                per[h].append(el / max(steps, 1) / r.n_modules)
                mech[h].append(_ENGINE_TIME[0] / max(steps, 1) / r.n_modules)
                info[h] = (steps, r.outcome)
        med = {h: statistics.median(v) for h, v in per.items()}
        for h in per:
            steps, outcome = info[h]
            print(
                f"robot_pole.toml, {label}, hinge {h}: {steps} control steps ({outcome}), "
                f"median {1e6 * med[h]:.1f} us per module per control step "
                f"({1e3 * med[h] * r.n_modules:.2f} ms per step; {len(per[h])} runs)"
            )
        print(
            f"  statics / kinematic per module per control step: "
            f"{med['statics'] / med['kinematic']:.2f} (target <= 1.5)"
        )
        mm = {h: statistics.median(v) for h, v in mech.items()}
        print(
            f"  of which the engine (hinge model, contact, sensing): kinematic "
            f"{1e6 * mm['kinematic']:.1f} us, statics {1e6 * mm['statics']:.1f} us per module "
            "per step, ratio "
            f"{mm['statics'] / mm['kinematic']:.2f}; the rest (the springs' thermal stepping, "
            "the loop) differs with the state the physics leads to (how many springs heat at once)"
        )
    friction_vs_frictionless(base, 1 if args.quick else 3)
    mujoco_vs_kinematic(base, 1 if args.quick else 3)


def friction_vs_frictionless(base: object, runs: int, duration: float = 1.0) -> None:
    """``statics-friction`` against ``statics`` on the pole, in turns, over ``duration`` s
    after the first contact: the time per control step (the start's settling included) and
    the friction statics' unconverged periods and convex programs."""
    sc0: Any = base
    scs = {
        h: sc0.model_copy(
            update={"robot": sc0.robot.model_copy(update={"hinge": h, "duration": duration})}
        )
        for h in ("statics", "statics-friction")
    }
    per: dict[str, list[float]] = {h: [] for h in scs}
    info: dict[str, tuple[int, str, dict[str, object]]] = {}
    for sc in scs.values():
        simulate_robot(sc)  # warm up
    for _ in range(runs):
        for h, sc in scs.items():
            t0 = time.perf_counter()
            r = simulate_robot(sc)
            el = time.perf_counter() - t0
            steps = int((r.time > r.summary["search_end"]).sum())
            per[h].append(el / max(steps + 1, 1))  # the steps and the start's settling
            info[h] = (steps, r.outcome, r.summary["engine_info"])
    med = {h: statistics.median(v) for h, v in per.items()}
    for h in scs:
        steps, outcome, ei = info[h]
        extra = ""
        if h == "statics-friction":
            extra = (
                f"; {ei.get('contact_solve_failures')} of {steps + 1} periods unconverged, "
                f"{ei.get('convex_programs')} convex programs"
            )
        print(
            f"robot_pole.toml, first {duration:g} s after contact, hinge {h}: {steps} control "
            f"steps ({outcome}), median {1e3 * med[h]:.2f} ms per control step "
            f"({len(per[h])} runs{extra})"
        )
    print(
        f"  statics-friction / statics per control step: "
        f"{med['statics-friction'] / med['statics']:.2f} (target <= 1.5)"
    )


def mujoco_vs_kinematic(base: object, runs: int) -> None:
    """``examples/robot_pole.toml`` (its hinges damped by MuJoCo's default pin damping) and
    ``examples/mujoco_robot_pole.toml`` with the ``mujoco`` engine against the ``kinematic`` one
    (its default hinge), run in turns; skipped without MuJoCo."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        print("mujoco engine: MuJoCo not installed (pip install 'tendrilsim[physics]'): skipped")
        return
    examples = Path(__file__).resolve().parents[1] / "examples"
    for sc in (base, load_robot_scenario(examples / "mujoco_robot_pole.toml")):
        _mujoco_rows(sc, runs)


def _mujoco_rows(base: object, runs: int) -> None:
    """One file's MuJoCo rows: the physics step, each engine's steps, outcome and times."""
    from tendrilsim.export._robot_mjcf import physics_timestep, stable_step
    from tendrilsim.robot import RobotScenario

    assert isinstance(base, RobotScenario)
    scs = {
        e: base.model_copy(update={"robot": base.robot.model_copy(update={"engine": e})})
        for e in ("kinematic", "mujoco")
    }
    h, k = physics_timestep(base.robot.control_period, stable_step(base.robot.modules))
    print(
        f"mujoco engine: physics timestep {h * 1e3:.4g} ms, {k} MuJoCo steps per "
        f"{base.robot.control_period * 1e3:.4g} ms control period"
    )
    whole: dict[str, list[float]] = {e: [] for e in scs}
    per_step: dict[str, list[float]] = {e: [] for e in scs}
    info: dict[str, tuple[int, str]] = {}
    for _ in range(runs):
        for e, sc in scs.items():  # in turns: both see the same machine load
            t0 = time.perf_counter()
            r = simulate_robot(sc)
            el = time.perf_counter() - t0
            steps = int((r.time > r.summary["search_end"]).sum())
            whole[e].append(el)
            per_step[e].append(el / max(steps, 1))
            info[e] = (steps, r.outcome)
    med = {e: statistics.median(v) for e, v in whole.items()}
    med_step = {e: statistics.median(v) for e, v in per_step.items()}
    for e in scs:
        steps, outcome = info[e]
        print(
            f"{base.name}, engine {e}: {steps} control steps ({outcome}), median "
            f"{med[e]:.2f} s per run, {1e3 * med_step[e]:.2f} ms per control step "
            f"({len(whole[e])} runs)"
        )
    print(
        f"  mujoco / kinematic: {med['mujoco'] / med['kinematic']:.2f} per run (target <= 2), "
        f"{med_step['mujoco'] / med_step['kinematic']:.2f} per control step"
    )


if __name__ == "__main__":
    main()
