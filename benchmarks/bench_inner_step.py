"""Benchmark of the simulator's inner step: frames of all sections, then each chord's clearance.

This is a report, not a test: it prints the numbers and PASS/FAIL against the targets of the
tracker, and always exits 0.

Targets, for a 100-section tendril, per call from Python:

1. median <= 5 us;
2. >= 10x faster than MuJoCo's ``mj_kinematics`` + ``mj_collision`` on an equivalent chain of
   100 capsule bodies touching the same cylinder, measured in the same run;
3. time per section roughly constant and memory O(n) for n = 10 ... 100,000.

The kernel timed is :func:`tendrilsim.behaviour._dispatch.frames_and_clearance`, called from a
Python loop with preallocated outputs (the time includes numba's dispatch).

The configuration is like the paper's case 1: sections of 0.5 mm (100 sections = 50 mm), a
support cylinder of radius 1 mm and length 200 mm at (10 mm, 10 mm) with axis z. The first 46 %
of the sections (23 mm, where case 1 touches) are straight; the rest are coiled on a helix of
pitch 2 mm around the support, whose chords come within ``CAPSULE_RADIUS - PENETRATION`` of the
surface, so that the 0.1 mm capsules of the MuJoCo chain touch it (the straight sections do not).

Run:  .venv/bin/python benchmarks/bench_inner_step.py [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
import tracemalloc
import warnings
from typing import Any

import numpy as np
from _common import Bench, fmt_bytes, fmt_time, machine_info, run_round_robin, stats, table
from numpy.typing import NDArray

# --------------------------------------------------------------------------------------------------
# the configuration (SI units: metres, radians)

SECTION_LENGTH = 0.5e-3  # 100 sections = 50 mm, as in case 1
N_MAIN = 100
SUPPORT_CENTER = (10e-3, 10e-3, 0.0)  # case 1
SUPPORT_RADIUS = 1e-3  # case 1
SUPPORT_HALF_LENGTH = 100e-3  # case 1: length 200 mm
STRAIGHT_FRACTION = 0.46  # case 1 touches at about 23 mm of 50 mm
HELIX_PITCH = 2e-3
CAPSULE_RADIUS = 0.1e-3  # MuJoCo capsules (the tendril's thickness for contact)
PENETRATION = 5e-6  # coiled capsules sink 5 um into the support, so MuJoCo reports contacts
SCALING_N = (10, 100, 1_000, 10_000, 100_000)
TARGET_US = 5.0
COMPUTE = "  * same, compute only"
FRAMES = "  * of which frames (chain_frames_into)"
CLEARANCE = "  * of which clearances (chords_clearance_into)"
NOOP = "  numba dispatch of 8 arrays (no-op)"
TARGET_RATIO = 10.0
PUBLIC = "public step, as in the README"
PUBLIC_STMT = (
    "F = chain_frames(kappa, lengths, phi, base=B); "
    "c = support.clearance(F[:-1, :3, 3], F[1:, :3, 3])"
)
PUBLIC_OUT = "public step with out= buffers"
PUBLIC_OUT_STMT = (
    "F = chain_frames(kappa, lengths, phi, base=B, out=F_out); "
    "c = support.clearance(F[:-1, :3, 3], F[1:, :3, 3], out=c_out)"
)


def _rz(a: float) -> NDArray[np.float64]:
    c, s = math.cos(a), math.sin(a)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    return out


def _ry(a: float) -> NDArray[np.float64]:
    c, s = math.cos(a), math.sin(a)
    out = np.eye(3)
    out[0, 0], out[0, 2], out[2, 0], out[2, 2] = c, s, -s, c
    return out


def _screw(X: NDArray[np.float64]) -> tuple[float, NDArray[np.float64], float, NDArray[np.float64]]:
    """Screw decomposition of a rigid motion: angle, unit axis, advance per step, axis point.

    The axis point is the one nearest the origin of the frame of ``X``.
    """
    R, p = X[:3, :3], X[:3, 3]
    angle = math.acos(float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    w /= 2.0 * math.sin(angle)
    advance = float(p @ w)
    point = np.linalg.lstsq(np.eye(3) - R, p - advance * w, rcond=None)[0]
    return angle, w, advance, point


def helix_sections(ls: float) -> tuple[float, float]:
    """Curvature and bending-plane increment of equal sections that coil on the support.

    Equal sections of curvature ``k`` whose bending plane turns by ``dphi`` from one to the next
    form a discrete helix: with ``G_i = F_i Rz(phi_i)``, ``G_{i+1} = G_i S(k, ls, 0) Rz(dphi)``,
    a constant screw motion. ``(k, dphi)`` are solved so that the helix has pitch
    ``HELIX_PITCH`` and its chords come within ``CAPSULE_RADIUS - PENETRATION`` of the surface.
    """
    from scipy.optimize import fsolve

    from tendrilsim.kinematics import section_transform

    rho = SUPPORT_RADIUS + CAPSULE_RADIUS - PENETRATION  # chord's distance to the axis

    def residual(x: NDArray[np.float64]) -> list[float]:
        angle, _, advance, point = _screw(section_transform(x[0], ls, 0.0) @ _rz(x[1]))
        chord_rho = float(np.linalg.norm(point)) * math.cos(angle / 2.0)
        return [(chord_rho - rho) / rho, (2.0 * math.pi * abs(advance) / angle - HELIX_PITCH) / rho]

    c = HELIX_PITCH / (2.0 * math.pi)  # continuous helix: curvature a/(a^2+c^2), torsion c/(..)
    x0 = np.array([rho / (rho**2 + c**2), ls * c / (rho**2 + c**2)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        x = fsolve(residual, x0, xtol=1e-13)
    assert max(abs(r) for r in residual(x)) < 1e-9, "helix solve failed"
    return float(x[0]), float(x[1])


def coiled_tendril(n: int, ls: float = SECTION_LENGTH) -> dict[str, Any]:
    """Inputs of the kernel for an ``n``-section tendril partly coiled on the support.

    Sections ``0 .. m-1`` (``m = round(0.46 n)``) are straight, the others coil. The base pose is
    the rigid motion that puts the helix's axis on the support's axis, the base at ``z = 0`` and
    on the side of the origin (as in case 1). For ``n > 100`` the support is made long enough to
    hold the whole tendril, so that every ``n`` has the same mixture of chords.
    """
    from tendrilsim.kinematics import section_transform

    k_c, dphi = helix_sections(ls)
    m = round(STRAIGHT_FRACTION * n)
    k = np.zeros(n)
    k[m:] = k_c
    phi = np.zeros(n)
    phi[m:] = dphi * np.arange(n - m)
    length = np.full(n, ls)
    # helix axis in the frame of the base (G_m = F_m: the straight part ends at z = m ls)
    angle, w, advance, point = _screw(section_transform(k_c, ls, 0.0) @ _rz(dphi))
    if advance < 0.0:
        w = -w  # map the direction in which the coil advances to +z
    p_axis = np.array([0.0, 0.0, m * ls]) + point
    # minimal rotation taking w to e_z
    ez = np.array([0.0, 0.0, 1.0])
    v = np.cross(w, ez)
    s, c = float(np.linalg.norm(v)), float(w @ ez)
    V = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    R1 = np.eye(3) + V + V @ V * ((1.0 - c) / s**2) if s > 1e-15 else np.eye(3)
    q = R1 @ p_axis
    gamma = math.pi / 4.0 - math.atan2(q[1], q[0])  # base toward the origin, like case 1
    RT = _rz(gamma)[:3, :3] @ R1
    q = RT @ p_axis
    base = np.eye(4)
    base[:3, :3] = RT
    base[:3, 3] = [SUPPORT_CENTER[0] - q[0], SUPPORT_CENTER[1] - q[1], 0.0]
    half_length = max(SUPPORT_HALF_LENGTH, n * ls + 1e-3)
    shapes = np.array(
        [[0.0, 0.0, *SUPPORT_CENTER, 0.0, 0.0, 1.0, SUPPORT_RADIUS, half_length]], dtype=float
    )
    return {
        "k": k,
        "l": length,
        "phi": phi,
        "base": base,
        "shapes": shapes,
        "frames": np.empty((n + 1, 4, 4)),
        "clearance": np.empty(n),
        "shape_index": np.empty(n, dtype=np.int64),
        "straight": m,
        "angle_per_section": angle,
    }


ARGS = ("k", "l", "phi", "base", "shapes", "frames", "clearance", "shape_index")


def buffer_bytes(cfg: dict[str, Any]) -> tuple[int, int]:
    """Bytes of the kernel's inputs and of its outputs."""
    inputs = sum(cfg[a].nbytes for a in ARGS[:5])
    outputs = sum(cfg[a].nbytes for a in ARGS[5:])
    return inputs, outputs


# --------------------------------------------------------------------------------------------------
# the MuJoCo chain


def _chord_rotations(cfg: dict[str, Any]) -> list[NDArray[np.float64]]:
    """World rotation of each chord's frame (z along the chord), ``R(F_i) Rz(phi) Ry(h) Rz(-phi)``.

    ``h = k l / 2``: the chord of a section points at half its bending angle.
    """
    out = []
    for i in range(cfg["k"].size):
        h = 0.5 * cfg["k"][i] * cfg["l"][i]
        ph = cfg["phi"][i]
        Rz = _rz(ph)[:3, :3]
        out.append(cfg["frames"][i, :3, :3] @ Rz @ _ry(h) @ Rz.T)
    return out


def mujoco_chain(cfg: dict[str, Any], pairs: bool) -> tuple[Any, Any, float]:
    """MuJoCo model and data of the equivalent chain, posed like the tendril.

    Body ``i`` has its origin at the start of chord ``i`` and its z axis along the chord, a ball
    joint there and a capsule ``fromto`` its origin to the chord's end; body ``i + 1`` sits at
    ``(0, 0, |chord i|)`` in body ``i``, so the joint quaternions (qpos) are the relative rotations
    of consecutive chord frames. The support is a static cylinder of the world.

    ``pairs=False``: capsules collide only with the support through contype/conaffinity (the
    broad phase runs); ``pairs=True``: all geoms have contype = conaffinity = 0 and the 100
    capsule-support pairs are listed explicitly (no broad phase). Returns ``(model, data, max
    position error of the chain's vertices vs the tendril's frames)``.
    """
    import mujoco

    frames = cfg["frames"]
    n = cfg["k"].size
    chord = np.linalg.norm(np.diff(frames[:, :3, 3], axis=0), axis=1)
    g = lambda x: f"{x:.17g}"  # noqa: E731
    mask = ' contype="0" conaffinity="0"' if pairs else ""
    cap_mask = mask or ' contype="1" conaffinity="0"'
    sup_mask = mask or ' contype="0" conaffinity="1"'
    s = cfg["shapes"][0]
    xml = [
        '<mujoco model="tendril_chain">',
        '  <compiler boundmass="1e-6" boundinertia="1e-12"/>',  # tiny capsules: bound mass
        '  <size memory="16M"/>',
        "  <worldbody>",
        f'    <geom name="support" type="cylinder" size="{g(s[8])} {g(s[9])}"'
        f' pos="{g(s[2])} {g(s[3])} {g(s[4])}"{sup_mask}/>',
    ]
    for i in range(n):
        pos = frames[0, :3, 3] if i == 0 else (0.0, 0.0, chord[i - 1])
        xml.append(f'{"  " * (i + 2)}<body name="b{i}" pos="{" ".join(g(x) for x in pos)}">')
        xml.append(f'{"  " * (i + 3)}<joint name="j{i}" type="ball"/>')
        xml.append(
            f'{"  " * (i + 3)}<geom name="c{i}" type="capsule" size="{g(CAPSULE_RADIUS)}"'
            f' fromto="0 0 0 0 0 {g(chord[i])}"{cap_mask}/>'
        )
    for i in reversed(range(n)):
        xml.append(f"{'  ' * (i + 2)}</body>")
    xml.append("  </worldbody>")
    if pairs:
        xml.append("  <contact>")
        xml.extend(f'    <pair geom1="support" geom2="c{i}"/>' for i in range(n))
        xml.append("  </contact>")
    xml.append("</mujoco>")
    model = mujoco.MjModel.from_xml_string("\n".join(xml))
    data = mujoco.MjData(model)
    rots = _chord_rotations(cfg)
    quat = np.empty(4)
    for i in range(n):
        rel = rots[0] if i == 0 else rots[i - 1].T @ rots[i]
        mujoco.mju_mat2Quat(quat, rel.reshape(9))
        data.qpos[4 * i : 4 * i + 4] = quat
    mujoco.mj_kinematics(model, data)
    err = float(np.abs(data.xpos[1 : n + 1] - frames[:n, :3, 3]).max())
    tip = data.xpos[n] + data.xmat[n].reshape(3, 3)[:, 2] * chord[-1]
    err = max(err, float(np.abs(tip - frames[n, :3, 3]).max()))
    return model, data, err


# --------------------------------------------------------------------------------------------------
# allocation probe (run in a subprocess with NUMBA_NRT_STATS=1)


def alloc_probe(ns: list[int]) -> dict[str, Any]:
    """Numba-runtime allocations per Python call of the kernel, for each n."""
    from numba.core.runtime import rtsys

    from tendrilsim.behaviour._dispatch import frames_and_clearance

    out = {}
    for n in ns:
        cfg = coiled_tendril(n)
        args = [cfg[a] for a in ARGS]
        frames_and_clearance(*args)
        before = rtsys.get_allocation_stats()
        calls = 5
        for _ in range(calls):
            frames_and_clearance(*args)
        after = rtsys.get_allocation_stats()
        out[str(n)] = {
            "allocs_per_call": (after.alloc - before.alloc) / calls,
            "leaked": (after.alloc - after.free) - (before.alloc - before.free),
        }
    return out


def run_alloc_probe(ns: list[int]) -> dict[str, Any] | None:
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    cmd = [sys.executable, os.path.abspath(__file__), "--alloc-probe", ",".join(map(str, ns))]
    try:
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120, check=True)
        return json.loads(res.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, ValueError, IndexError):
        return None


# --------------------------------------------------------------------------------------------------
# the benchmark


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (a few seconds)")
    ap.add_argument("--json", metavar="FILE", help="write the numbers to FILE as JSON")
    ap.add_argument("--alloc-probe", metavar="NS", help=argparse.SUPPRESS)
    opts = ap.parse_args(argv)
    if opts.alloc_probe:
        print(json.dumps(alloc_probe([int(x) for x in opts.alloc_probe.split(",")])))
        return 0

    t_start = time.perf_counter()
    import numba

    from tendrilsim.behaviour._dispatch import chords_clearance_into, frames_and_clearance
    from tendrilsim.geometry import Cylinder
    from tendrilsim.kinematics import chain_frames
    from tendrilsim.kinematics._kernels import chain_frames_into

    rounds = 60 if opts.quick else 400
    batch_ns = 0.5e6 if opts.quick else 1e6
    report: dict[str, Any] = {"machine": machine_info(), "quick": opts.quick}

    # ---- the 100-section case -----------------------------------------------------------------
    cfg = coiled_tendril(N_MAIN)
    args = [cfg[a] for a in ARGS]
    t0 = time.perf_counter()
    frames_and_clearance(*args)  # compile, or load from numba's cache
    t_first = time.perf_counter() - t0
    clearance = cfg["clearance"]
    touching = int(np.sum(clearance <= CAPSULE_RADIUS))
    straight = cfg["straight"]

    @numba.njit
    def repeat(count, k, l, phi, base, shapes, frames, clearance, shape_index):
        for _ in range(count):
            frames_and_clearance(k, l, phi, base, shapes, frames, clearance, shape_index)

    @numba.njit
    def repeat_frames(count, k, l, phi, base, frames):
        for _ in range(count):
            chain_frames_into(k, l, phi, base, frames)

    @numba.njit
    def repeat_clearance(count, frames, shapes, clearance, shape_index):
        for _ in range(count):
            chords_clearance_into(frames, shapes, 0, clearance, shape_index)

    @numba.njit
    def noop(k, l, phi, base, shapes, frames, clearance, shape_index):
        pass

    reps_inside = 1000
    repeat(1, *args)
    repeat_frames(1, *args[:4], args[5])
    repeat_clearance(1, args[5], args[4], args[6], args[7])
    noop(*args)

    ns: dict[str, Any] = {
        "f": frames_and_clearance,
        "repeat": repeat,
        "repeat_frames": repeat_frames,
        "repeat_clearance": repeat_clearance,
        "noop": noop,
        "R": reps_inside,
        **{a: cfg[a] for a in ARGS},
    }
    call = "(k, l, phi, base, shapes, frames, clearance, shape_index)"
    benches = [
        Bench("tendrilsim frames_and_clearance", f"f{call}", ns),
        Bench(COMPUTE, f"repeat(R, {call[1:]}", ns),
        Bench(FRAMES, "repeat_frames(R, k, l, phi, base, frames)", ns),
        Bench(CLEARANCE, "repeat_clearance(R, frames, shapes, clearance, shape_index)", ns),
        Bench(NOOP, f"noop{call}", ns),
    ]

    # the same step written with the public API, exactly as the README shows it
    s0 = cfg["shapes"][0]
    support = Cylinder(s0[2:5], s0[5:8], s0[8], length=2.0 * s0[9])
    pns: dict[str, Any] = {
        "chain_frames": chain_frames,
        "support": support,
        "kappa": cfg["k"],
        "lengths": cfg["l"],
        "phi": cfg["phi"],
        "B": cfg["base"],
        "F_out": np.empty((N_MAIN + 1, 4, 4)),
        "c_out": np.empty(N_MAIN),
    }
    exec(PUBLIC_STMT, pns)
    assert np.array_equal(pns["F"], cfg["frames"]), "public frames differ from the kernel's"
    assert np.array_equal(pns["c"], cfg["clearance"]), "public clearances differ"
    benches += [
        Bench(PUBLIC, PUBLIC_STMT, pns),
        Bench(PUBLIC_OUT, PUBLIC_OUT_STMT, pns),
    ]

    mj: dict[str, Any] = {}
    try:
        import mujoco

        have_mujoco = True
    except ImportError:
        have_mujoco = False
    if have_mujoco:
        for key, pairs in (("contype", False), ("pairs", True)):
            model, data, err = mujoco_chain(cfg, pairs)
            mujoco.mj_collision(model, data)
            mj[key] = {"model": model, "data": data, "pose_error_m": err, "ncon": int(data.ncon)}
        mns = {
            "kin": mujoco.mj_kinematics,
            "col": mujoco.mj_collision,
            "mf": mj["contype"]["model"],
            "df": mj["contype"]["data"],
            "mp": mj["pairs"]["model"],
            "dp": mj["pairs"]["data"],
        }
        benches += [
            Bench("mujoco kinematics+collision (contype)", "kin(mf, df); col(mf, df)", mns),
            Bench("mujoco kinematics+collision (pairs)", "kin(mp, dp); col(mp, dp)", mns),
            Bench("  mujoco mj_kinematics alone", "kin(mf, df)", mns),
        ]
    benches.append(Bench("  empty Python loop (reference)", "pass", {}))

    run_round_robin(benches, rounds, batch_ns)
    per_call = {b.name.strip(): stats(b.samples) for b in benches}
    for name in (COMPUTE, FRAMES, CLEARANCE):
        for key in ("median_ns", "p10_ns", "p90_ns"):
            per_call[name.strip()][key] /= reps_inside
    compute = per_call[COMPUTE.strip()]
    ts = per_call["tendrilsim frames_and_clearance"]

    for key in mj:
        mj[key]["ncon_after_timing"] = int(mj[key]["data"].ncon)
    rows = []
    for b in benches:
        s = per_call[b.name.strip()]
        ratio = "" if b.name.startswith("  ") else f"{s['median_ns'] / ts['median_ns']:.2f}"
        rows.append(
            [
                b.name,
                fmt_time(s["median_ns"]),
                fmt_time(s["p10_ns"]),
                fmt_time(s["p90_ns"]),
                ratio,
                s["batches"],
            ]
        )
    print(
        f"Inner step, n = {N_MAIN} sections of {SECTION_LENGTH * 1e3:g} mm "
        f"({straight} straight, {N_MAIN - straight} coiled on the support; "
        f"{touching} chords within {CAPSULE_RADIUS * 1e3:g} mm of it, "
        f"min clearance {clearance.min() * 1e3:.4f} mm)"
    )
    print(f"first call (compile or cache load): {t_first:.2f} s; time per call from Python:")
    print(
        table(
            ["benchmark", "median", "p10", "p90", "x tendrilsim", "batches"],
            rows,
            [False, True, True, True, True, True],
        )
    )
    if have_mujoco:
        for key in ("contype", "pairs"):
            print(
                f"mujoco ({key}): ncon = {mj[key]['ncon']}"
                f" (after timing {mj[key]['ncon_after_timing']}), chain vs tendril vertices"
                f" max error {mj[key]['pose_error_m']:.1e} m"
            )
    dispatch = ts["median_ns"] - compute["median_ns"]
    print(
        f"split of the Python call: compute {fmt_time(compute['median_ns'])} (frames"
        f" {fmt_time(per_call[FRAMES.strip()]['median_ns'])}, clearances"
        f" {fmt_time(per_call[CLEARANCE.strip()]['median_ns'])}), dispatch and loop"
        f" {fmt_time(dispatch)} ({100 * dispatch / ts['median_ns']:.0f} %)"
    )
    print(
        f"(rows marked * are {reps_inside} kernel calls inside one njit loop, divided by"
        f" {reps_inside}: no dispatch)"
    )

    # ---- scaling ------------------------------------------------------------------------------
    probe = run_alloc_probe(list(SCALING_N))
    dispatch_ns = per_call[NOOP.strip()]["median_ns"]
    scale_rows = []
    scaling = []
    for n in SCALING_N:
        c = coiled_tendril(n)
        a = [c[x] for x in ARGS]
        frames_and_clearance(*a)
        sns = {"f": frames_and_clearance, **{x: c[x] for x in ARGS}}
        bench = Bench(f"n={n}", f"f{call}", sns)
        expected_ns = max(ts["median_ns"] * n / N_MAIN, 1.0)
        budget_ns = (
            (0.3e9 if opts.quick else 1.5e9) if n >= 10_000 else (0.2e9 if opts.quick else 1e9)
        )
        bn = max(batch_ns, 2.0 * expected_ns)
        batches = int(min(rounds, max(10, budget_ns / bn)))
        run_round_robin([bench], batches, bn, warmup_rounds=1)
        s = stats(bench.samples)
        tracemalloc.start()
        frames_and_clearance(*a)
        _, traced_peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        inp, outp = buffer_bytes(c)
        allocs = probe[str(n)]["allocs_per_call"] if probe else None
        touch = int(np.sum(c["clearance"] <= CAPSULE_RADIUS))
        entry = {
            "n": n,
            **s,
            "ns_per_section": s["median_ns"] / n,
            "ns_per_section_without_dispatch": (s["median_ns"] - dispatch_ns) / n,
            "input_bytes": inp,
            "output_bytes": outp,
            "traced_peak_bytes_in_call": traced_peak,
            "nrt_allocs_per_call": allocs,
            "touching_chords": touch,
        }
        scaling.append(entry)
        scale_rows.append(
            [
                f"{n:,}",
                f"{n * SECTION_LENGTH:g} m" if n >= 2000 else f"{n * SECTION_LENGTH * 1e3:g} mm",
                touch,
                fmt_time(s["median_ns"]),
                f"{fmt_time(s['p10_ns'])} - {fmt_time(s['p90_ns'])}",
                f"{s['median_ns'] / n:.1f}",
                f"{(s['median_ns'] - dispatch_ns) / n:.1f}",
                fmt_bytes(inp + outp),
                f"{(inp + outp) / n:.0f}",
                f"{traced_peak}",
                "n/a" if allocs is None else f"{allocs:g}",
                s["batches"],
            ]
        )
    print()
    print(
        f"Scaling: same section length {SECTION_LENGTH * 1e3:g} mm (same coil, 46 % straight),"
        " support lengthened to hold the tendril"
    )
    print(
        table(
            [
                "n",
                "length",
                "touching",
                "per call",
                "p10 - p90",
                "ns/section",
                "- dispatch",
                "buffers",
                "B/section",
                "traced B",
                "NRT allocs",
                "batches",
            ],
            scale_rows,
            [True] * 12,
        )
    )
    print(
        "buffers: inputs k, l, phi, base, shapes (24 B/section) + outputs frames (n+1)x4x4"
        " (128 B/section), clearance, shape_index (16 B/section)\n"
        "traced B: peak bytes seen by tracemalloc during one call (numba's dispatcher: a no-op"
        " njit function with the same arguments shows the same; no array)\n"
        "- dispatch: (per call - the no-op's dispatch time above) / n\n"
        "NRT allocs: numba-runtime allocations per call (8 argument wrappers + the kernel's 3"
        " small work arrays), independent of n"
    )

    # ---- verdict ------------------------------------------------------------------------------
    print()
    pub = per_call[PUBLIC]
    verdicts = []
    for label, m in (("kernel frames_and_clearance", ts), ("public step (README)", pub)):
        verdicts.append(
            (
                f"{label}: median <= {TARGET_US:g} us for n = {N_MAIN}",
                f"{m['median_ns'] / 1e3:.2f} us (p10 {m['p10_ns'] / 1e3:.2f},"
                f" p90 {m['p90_ns'] / 1e3:.2f})",
                m["median_ns"] / 1e3 <= TARGET_US,
            )
        )
    if have_mujoco:
        best = min(
            ("contype", per_call["mujoco kinematics+collision (contype)"]["median_ns"]),
            ("pairs", per_call["mujoco kinematics+collision (pairs)"]["median_ns"]),
            key=lambda x: x[1],
        )
        fair = all(mj[key]["ncon"] > 0 for key in mj)
        for label, m in (("kernel", ts), ("public step", pub)):
            ratio = best[1] / m["median_ns"]
            verdicts.append(
                (
                    f"{label}: >= {TARGET_RATIO:g}x faster than mujoco ({best[0]})",
                    f"{ratio:.2f}x ({fmt_time(best[1])} / {fmt_time(m['median_ns'])})"
                    + ("" if fair else " [mujoco reported no contact: unfair]"),
                    ratio >= TARGET_RATIO and fair,
                )
            )
        report["mujoco_ratio"] = best[1] / ts["median_ns"]
        report["mujoco_ratio_public_step"] = best[1] / pub["median_ns"]
    else:
        verdicts.append((f">= {TARGET_RATIO:g}x faster than mujoco", "mujoco not installed", False))
    per_sec = [e["ns_per_section"] for e in scaling if e["n"] >= 100]
    spread = max(per_sec) / min(per_sec)
    bps = [(e["input_bytes"] + e["output_bytes"]) / e["n"] for e in scaling]
    linear = max(bps) / min(bps) < 1.5 and all(
        e["traced_peak_bytes_in_call"] < 4096 for e in scaling
    )
    verdicts.append(
        (
            "time per section roughly constant (n >= 100, max/min <= 2)",
            f"max/min = {spread:.2f}",
            spread <= 2.0,
        )
    )
    verdicts.append(
        ("memory O(n), no n x n arrays", f"{min(bps):.0f} - {max(bps):.0f} B/section", linear)
    )
    print(
        table(
            ["target", "measured", "verdict"],
            [[t, m, "PASS" if ok else "FAIL"] for t, m, ok in verdicts],
            [False, False, False],
        )
    )
    print(f"total benchmark time {time.perf_counter() - t_start:.1f} s")

    if opts.json:
        report.update(
            {
                "config": {
                    "section_length_m": SECTION_LENGTH,
                    "n": N_MAIN,
                    "straight_sections": straight,
                    "support": cfg["shapes"][0].tolist(),
                    "helix_pitch_m": HELIX_PITCH,
                    "capsule_radius_m": CAPSULE_RADIUS,
                    "penetration_m": PENETRATION,
                    "touching_chords": touching,
                },
                "per_call": per_call,
                "mujoco": {
                    k: {x: v[x] for x in ("ncon", "ncon_after_timing", "pose_error_m")}
                    for k, v in mj.items()
                },
                "scaling": scaling,
                "verdicts": [{"target": t, "measured": m, "pass": ok} for t, m, ok in verdicts],
            }
        )
        os.makedirs(os.path.dirname(os.path.abspath(opts.json)), exist_ok=True)
        with open(opts.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
        print(f"wrote {opts.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
