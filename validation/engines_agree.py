"""The engines compared: the statics with Coulomb friction against MuJoCo, scene by scene, each
against a reference derived by hand (docs/robot.md, "Engines compared").

    python validation/engines_agree.py              # every scene, a Markdown table (about 2 min)
    python validation/engines_agree.py free table2  # some scenes only
    python validation/engines_agree.py --json FILE  # also the rows as JSON

Each scene is a small robot scenario built here (the paper's module, 78 mm, pin at 30 mm, 0.08 kg,
the section-module springs), run twice: ``engine = "kinematic"`` with ``hinge =
"statics-friction"``, and ``engine = "mujoco"``. Both are read at the same recorded sample (the
last one before the last heating ends: the springs have been fully transformed for many seconds,
and MuJoCo's damped hinges have settled), and compared:

- the outcome (the summary's ``outcome``);
- the hinge angles, within ``ANGLE_TOL`` = 0.3 deg;
- each module's contact normal force (``contact_force``), within ``FORCE_TOL`` = 10 %;
- the hold force (``summary["grasp"]["hold_force"]``), within ``HOLD_TOL`` = 15 %, where the
  summary has one (neither engine reports it yet: the column says so).

The references are independent of both engines: the spring as its two-modulus rates from the
wire's geometry, ``k = G d^4 / (8 D^3 n)`` (``G`` 28.2 / 10.5 GPa austenite / martensite, d
0.75 mm, D 5.25 mm, n = 29 / 0.75), each pulling ``k (L - 29 mm)`` along its line 12 mm from the
pin, mounted at 36 mm; the module's mass lumped at the middles of its basal (30/78) and upper
(48/78) elements; the torques about each hinge summed mass by mass from the base pose (the
circumnutation's, an input of the scenario, read from the record), solved by ``brentq`` or
``fsolve``. Each scene's docstring gives its derivation.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq, fsolve

ANGLE_TOL = 0.3  # deg
FORCE_TOL = 0.10  # relative
HOLD_TOL = 0.15  # relative
ENGINES = ("statics", "mujoco")

G = 9.80665
# the paper's module and its springs, by hand (docs/robot.md, "Forces")
G_A, G_M, WIRE, COIL, COILS = 28.2e9, 10.5e9, 0.75e-3, 5.25e-3, 29 / 0.75
K_A = G_A * WIRE**4 / (8 * COIL**3 * COILS)  # 199.3 N/m
K_M = G_M * WIRE**4 / (8 * COIL**3 * COILS)  # 74.2 N/m
ARM, STROKE = 12e-3, 7e-3  # lever arm; mounted 36 mm minus trained 29 mm
K_COLD = 2 * ARM**2 * K_M  # the cold pair's hinge stiffness, 0.0214 N m/rad
MASS, LENGTH, HINGE = 0.08, 78e-3, 30e-3
M_BASE, M_UP = MASS * HINGE / LENGTH, MASS * (LENGTH - HINGE) / LENGTH


def spring_torque(theta: float | np.ndarray, hot: int) -> Any:
    """The pair's torque about its hinge, N m, positive toward +; ``hot`` is +1 (the spring
    pulling toward + is austenite), -1 (the other one) or 0 (both cold)."""
    k_p = K_A if hot > 0 else K_M
    k_n = K_A if hot < 0 else K_M
    return ARM * (k_p * (STROKE - ARM * theta) - k_n * (STROKE + ARM * theta))


def _ry(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def chain_points(
    base: np.ndarray, theta: np.ndarray, dof3: bool = False
) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    """Hinge points, hinge axes (per hinge, world) and element end points of a chain of paper
    modules on the base pose ``base`` (4, 4); ``theta`` (n, H) rad."""
    R = base[:3, :3].copy()
    x = base[:3, 3].copy()
    pins, axes, ends = [], [], [x.copy()]
    for row in theta:
        x = x + R @ np.array([0.0, 0.0, HINGE])
        ends.append(x.copy())
        if dof3:
            pins += [x.copy(), x.copy()]
            axes.append(R[:, 1].copy())
            R = R @ _ry(float(row[0]))
            axes.append(-R[:, 0].copy())
            R = R @ _rx(-float(row[1]))
        else:
            pins.append(x.copy())
            axes.append(R[:, 1].copy())
            R = R @ _ry(float(row[0]))
        x = x + R @ np.array([0.0, 0.0, LENGTH - HINGE])
        ends.append(x.copy())
    return pins, axes, ends


def load_torques(
    base: np.ndarray, theta: np.ndarray, g: np.ndarray, payload: float = 0.0, dof3: bool = False
) -> np.ndarray:
    """Gravity's and the payload's torque about every hinge (flat, N m): ``a . (r - p) x m g``
    summed over the distal point masses (each element's at its middle, the payload at the tip)."""
    pins, axes, ends = chain_points(base, theta, dof3)
    masses = []
    for j in range(theta.shape[0]):
        masses.append((2 * j, M_BASE, 0.5 * (ends[2 * j] + ends[2 * j + 1])))
        masses.append((2 * j + 1, M_UP, 0.5 * (ends[2 * j + 1] + ends[2 * j + 2])))
    masses.append((2 * theta.shape[0] - 1, payload, ends[-1]))
    H = theta.shape[1]
    out = np.zeros(theta.size)
    for i, (p, a) in enumerate(zip(pins, axes, strict=True)):
        element = 2 * (i // H) + 1  # the hinge turns its module's upper element and beyond
        for e, m, r in masses:
            if e >= element:
                out[i] += float(a @ np.cross(r - p, m * g))
    return out


def chain_balance(
    base: np.ndarray,
    hot: np.ndarray,
    g: np.ndarray,
    guess: np.ndarray,
    payload: float = 0.0,
    dof3: bool = False,
    extra: Callable[[np.ndarray], np.ndarray] | None = None,
) -> np.ndarray:
    """The hinge angles (n, H) where the springs (``hot`` (n, H) as :func:`spring_torque`)
    balance gravity, the payload and ``extra(theta)`` (flat torques), by ``fsolve``."""
    shape = hot.shape

    def residual(x: np.ndarray) -> np.ndarray:
        th = x.reshape(shape)
        r = np.array([spring_torque(t, int(h)) for t, h in zip(x, hot.ravel(), strict=True)])
        r = r + load_torques(base, th, g, payload, dof3)
        if extra is not None:
            r = r + extra(th)
        return r

    x, _, _, msg = fsolve(residual, guess.ravel(), xtol=1e-13, full_output=True)
    if np.max(np.abs(residual(x))) > 1e-10:  # fsolve's flag aside: the residual decides
        raise RuntimeError(f"hand balance did not converge: {msg}")
    return x.reshape(shape)


# -------------------------------------------------------------------------------------------------
# scenes


def _base_scene(modules: int = 1, **robot: Any) -> dict[str, Any]:
    """Paper modules; a thin post touches module 0's basal element on its -x side, and its
    timer heats the spring of that side for 40 s (the hinge turns toward -x)."""
    return {
        "name": "engines agree",
        "robot": {"modules": modules, "controller": {"name": "timer", "on_time": "40 s"},
                  "tail": "1 s", "control_period": "200 ms", **robot},
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": {"mode": "2d", "cone_angle": "5 deg", "period": "60 s",
                           "start_azimuth": "180 deg"},
        "support": [{"kind": "cylinder", "center": ["-17.5 mm", "0 mm", "15 mm"],
                     "axis": [0, 1, 0], "radius": "5 mm"}],
    }  # fmt: skip


@dataclass
class Reading:
    """What one engine gives on a scene, at the compared sample."""

    outcome: str
    angles: np.ndarray  # (n, H) deg
    normal: np.ndarray  # (n,) N
    hold_force: float | None
    seconds: float
    sample_time: float
    notes: str = ""


Reference = Callable[[Any, Any, int], dict[str, Any]]


@dataclass
class Scene:
    """A scene: its scenario, its hand reference and the sample the comparison reads."""

    name: str
    title: str
    build: Callable[[], dict[str, Any]]
    reference: Reference  # (scenario, statics result, sample) -> {"angles", "normal", "outcome"}
    sample: str = "heat_end"  # "heat_end", "first_contact" or "end"
    why_differ: str = ""  # where the engines must differ, why


def sample_index(r: Any, how: str) -> int:
    """The compared sample: the last before the last heating ends (``heat_end``), the first
    contact's (``first_contact``: the cold chain settled) or the last (``end``)."""
    if how == "first_contact":
        return int(np.searchsorted(r.time, r.summary["search_end"]))
    if how == "end":
        return r.time.size - 1
    ends = [iv["end"] for m in r.summary["per_module"] for iv in m["heating"]]
    if not ends:
        return r.time.size - 1
    return max(0, int(np.searchsorted(r.time, max(ends))) - 1)


def _hot(r: Any, k: int) -> np.ndarray:
    """Which spring of each hinge is austenite at sample k (+1, -1, 0), from the record's
    martensite fractions (spring 0 pulls toward +); a spring half transformed is refused."""
    xi = r.martensite[k]
    out = np.zeros(xi.shape[:2])
    for idx in np.ndindex(*xi.shape[:2]):
        for v in xi[idx]:
            if 1e-6 < v < 1 - 1e-6:
                raise RuntimeError(f"a spring of hinge {idx} is part transformed (xi = {v})")
        out[idx] = 1 if xi[idx][0] < 0.5 else (-1 if xi[idx][1] < 0.5 else 0)
    return out


def _g(sc: Any) -> np.ndarray:
    return np.asarray(sc.world.gravity, dtype=float)


def ref_balance(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """The chain's hand balance (springs, gravity, payload) at sample k, its springs' states."""
    hot = _hot(r, k)
    dof3 = sc.robot.modules[0].dof == "3d"
    th = chain_balance(r.base_transform[k], hot, _g(sc), r.angle[k], sc.robot.payload, dof3)
    return {"angles": np.degrees(th), "normal": np.zeros(th.shape[0])}


def _side(r: Any) -> int:
    """The side module 0 is heated on (its pressed switch: -1 turns the hinge toward -x)."""
    return int(r.summary["per_module"][0]["heating"][0]["side"])


def ref_free(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """0 g, one module: ``theta = (s/a)(k_A - k_M)/(k_A + k_M)`` = 15.286 deg."""
    th = _side(r) * STROKE / ARM * (K_A - K_M) / (K_A + K_M)
    return {"angles": np.array([[math.degrees(th)]]), "normal": np.zeros(1)}


def ref_table_one(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """One module flat on a table: the table's band ``mu g M_up 24 mm`` stops the hinge where
    the net spring torque falls to it, ``a (k_A (s - a t) - k_M (s + a t)) = band``."""
    band = sc.world.table.friction * G * M_UP * 0.024
    th = _side(r) * (ARM * STROKE * (K_A - K_M) - band) / (ARM**2 * (K_A + K_M))
    return {"angles": np.array([[math.degrees(th)]]), "normal": np.zeros(1)}


def ref_table_two(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """Two modules flat on a table, module 0 hot. While hinge 0 slides, module 1's upper element
    (M_up, 24 mm beyond hinge 1, at ``rho`` from hinge 0) moves at right angles to its radius
    from hinge 0 and the table's friction ``mu M_up g`` opposes it; hinge 1's cold pair holds
    that force's moment about hinge 1 (module 1's basal element, on hinge 1's axis line, adds
    none): ``K_cold t = mu M_up g 0.024 (0.078 cos t + 0.024) / rho(t)``, ``rho = sqrt(0.078^2
    + 0.024^2 + 2 0.078 0.024 cos t)``: 1.553 deg at mu 0.05 (the issue's "about +1.5").
    Hinge 0 stops where the springs' torque falls to the table's band on every distal mass,
    ``mu g (M_up 0.024 + M_base 0.063 + M_up rho)``."""
    mu = sc.world.table.friction

    def balance(t: float) -> float:
        rho = math.sqrt(0.078**2 + 0.024**2 + 2 * 0.078 * 0.024 * math.cos(t))
        return K_COLD * t - mu * M_UP * G * 0.024 * (0.078 * math.cos(t) + 0.024) / rho

    t1 = brentq(balance, 0.0, 0.3)
    rho = math.sqrt(0.078**2 + 0.024**2 + 2 * 0.078 * 0.024 * math.cos(t1))
    band = mu * G * (M_UP * 0.024 + M_BASE * 0.063 + M_UP * rho)
    t0 = brentq(lambda t: spring_torque(t, 1) - band, 0.0, 0.5)
    # hinge 0 turns toward its heated side; module 1's upper element lags behind: hinge 1 turns
    # the other way
    side = _side(r)
    return {"angles": np.degrees([[side * t0], [-side * t1]]), "normal": np.zeros(2)}


def ref_hinge_friction(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """0 g, one module, Coulomb hinge friction ``tau_c``: it stops where the springs' torque
    falls to the band, ``(a s (k_A - k_M) - tau_c) / (a^2 (k_A + k_M))``."""
    tau_c = sc.robot.modules[0].hinge_friction
    th = _side(r) * (ARM * STROKE * (K_A - K_M) - tau_c) / (ARM**2 * (K_A + K_M))
    return {"angles": np.array([[math.degrees(th)]]), "normal": np.zeros(1)}


def ref_contact(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """A frictionless contact of an upper element (a capsule of 12 mm radius) with the last
    support (a cylinder along the base's y axis): every hinge in balance, ``spring + gravity +
    N a . ((x - p) x n) = 0`` (``x`` the touch point on the pole, ``n`` the pole's normal there),
    and the gap closed, ``|c - foot| = R + 12 mm`` (``foot`` the element axis' point nearest the
    pole's axis ``c``), by ``fsolve`` in the angles and ``N``. The element is the one the
    statics finds touching."""
    base = r.base_transform[k]
    hot = _hot(r, k)
    g = _g(sc)
    sup = sc.support[-1]
    c = np.asarray(sup.center, dtype=float)
    R = float(sup.radius)
    y = base[:3, 1]
    element = 2 * int(np.argmax(r.contact_force[k])) + 1
    n_h = hot.size

    def residual(x: np.ndarray) -> np.ndarray:
        th, N = x[:n_h].reshape(hot.shape), x[n_h]
        pins, axes, ends = chain_points(base, th)
        a, b = ends[element], ends[element + 1]
        u = (b - a) / np.linalg.norm(b - a)
        d = c - (a + float((c - a) @ u) * u)
        d = d - float(d @ y) * y
        dist = float(np.linalg.norm(d))
        n = -d / dist  # the pole pushes the element away from its axis
        point = c + R * n
        res = np.array(
            [spring_torque(t, int(h)) for t, h in zip(th.ravel(), hot.ravel(), strict=True)]
        )
        res = res + load_torques(base, th, g)
        for i, (p, ax) in enumerate(zip(pins, axes, strict=True)):
            if 2 * i + 1 <= element:
                res[i] += N * float(ax @ np.cross(point - p, n))
        return np.append(res, (dist - R - 12e-3) * 10.0)

    guess = np.append(r.angle[k].ravel(), float(np.sum(r.contact_force[k])))
    x, _, _, msg = fsolve(residual, guess, xtol=1e-13, full_output=True)
    if np.max(np.abs(residual(x))) > 1e-10:  # fsolve's flag aside: the residual decides
        raise RuntimeError(f"the hand contact balance did not converge: {msg}")
    normal = np.zeros(hot.shape[0])
    normal[element // 2] = x[n_h]
    return {"angles": np.degrees(x[:n_h].reshape(hot.shape)), "normal": normal}


# -------------------------------------------------------------------------------------------------
# the scenes


def _probe_base(data: dict[str, Any]) -> np.ndarray:
    """The base pose (4, 4) at the first contact (the circumnutation's: it leans 5 deg toward
    -x), from a microgravity run of the scene that stops there."""
    from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

    probe = copy.deepcopy(data)
    probe["world"] = {"gravity": "0 m/s^2"}
    probe["robot"]["controller"] = {"name": "timer", "on_time": "0.2 s"}
    r = simulate_robot(robot_scenario_from_dict(probe, units_required=True))
    return np.asarray(r.base_transform[int(np.searchsorted(r.time, r.summary["search_end"]))])


def _gravity_along(data: dict[str, Any], along: tuple[float, float, float]) -> dict[str, Any]:
    """Gravity of 1 g along a direction given in the base frame at the first contact."""
    R = _probe_base(data)[:3, :3]
    g = G * (R @ (np.asarray(along, dtype=float) / np.linalg.norm(along)))
    data["world"] = {"gravity": [f"{float(v)!r} m/s^2" for v in g]}
    return data


def _on_table(mu: float, modules: int) -> dict[str, Any]:
    data = _base_scene(modules)
    data["world"] = {
        "gravity": ["0 m/s^2", "-9.80665 m/s^2", "0 m/s^2"],
        "table": {"normal": [0, 1, 0], "point": ["0 mm", "-12 mm", "0 mm"], "friction": mu},
    }
    data["robot"]["module"] = {"friction": mu}  # the same mu wherever the chain meets a shape
    return data


def _post_at(data: dict[str, Any], angle_deg: float, along: float = 0.036) -> dict[str, Any]:
    """A second post (5 mm) that module 0's upper element, turning toward -x (its heated side),
    meets at ``angle_deg``, ``along`` from the hinge (placed from the base pose at the first
    contact)."""
    base = _probe_base(data)
    t = -math.radians(angle_deg)
    local = np.array([0.0, 0.0, HINGE]) + along * np.array([math.sin(t), 0, math.cos(t)])
    local = local + (12e-3 + 5e-3) * np.array([-math.cos(t), 0, math.sin(t)])
    c = base[:3, :3] @ local + base[:3, 3]
    data["support"].append({"kind": "cylinder", "center": [f"{float(v)!r} m" for v in c],
                            "axis": [0, 1, 0], "radius": "5 mm", "friction": 0.0})  # fmt: skip
    data["robot"]["module"] = {"friction": 0.0, "hinge_damping": "0.02 N*m*s/rad"}
    return data


def _pressing(mu: float, on_time: str = "30 s") -> dict[str, Any]:
    """Two modules in microgravity; module 1 touches a 20 mm pole along its side, heats and
    presses its upper element on the pole; module 0's pair stays cold (the scene of
    tests/test_robot_statics.py)."""
    return {
        "robot": {"modules": 2, "control_period": "200 ms", "duration": "40 s",
                  "controller": {"name": "timer", "on_time": on_time, "current": "2 A"},
                  "module": {"hinge_damping": "0.02 N*m*s/rad", "sensors": {"span": "body"},
                             "friction": mu}},
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": {"mode": "2d", "cone_angle": "20 deg", "period": "60 s"},
        "support": [{"kind": "cylinder", "center": ["60 mm", "0 mm", "105 mm"],
                     "axis": [0, 1, 0], "radius": "20 mm", "friction": mu}],
    }  # fmt: skip


def _hanging(modules: int, payload: str = "0 kg") -> dict[str, Any]:
    data = _base_scene(modules, payload=payload)
    return _gravity_along(data, (0.0, 0.0, 1.0))  # along the base's axis: the chain hangs


def _three_d() -> dict[str, Any]:
    data = _base_scene(2)
    data["robot"]["module"] = {"dof": "3d"}
    return _gravity_along(data, (0.0, 0.15, 1.0))  # hanging, pulled toward +y too


def _pole(gravity: str | None, duration: str) -> dict[str, Any]:
    import tomllib

    root = Path(__file__).resolve().parents[1]
    data = tomllib.loads((root / "examples" / "robot_pole.toml").read_text())
    data.pop("output", None)
    data["robot"]["duration"] = duration
    if gravity is not None:
        data["world"] = {"gravity": gravity}
    return data


def ref_none(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """No hand reference: compared engine against engine (a frictional contact sliding along a
    pole, or a long chain's grasp, has no closed form)."""
    return {}


def ref_buckling(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """One cold module upright with m at its tip buckles where ``g (M_up 24 mm + m 48 mm) >
    K_cold`` (``K_cold = 2 a^2 k_M``), i.e. above m = 20.8 g: with 50 g no upright balance is
    stable, it falls toward its lean (the base leans toward -x) onto its -17 deg stop, and no
    spring can bring it back (the hot pair's 0.0105 N m against the load's 0.019 N m there)."""
    crit = (K_COLD / G - M_UP * 0.024) / 0.048
    if not sc.robot.payload > crit:
        raise RuntimeError(f"the payload {sc.robot.payload} kg is below the buckling load {crit}")
    return {"angles": np.array([[-17.0]]), "normal": np.zeros(1), "outcome": "underpowered"}


def ref_pole_1g(sc: Any, r: Any, k: int) -> dict[str, Any]:
    """Under 1 g the 22 modules (1.76 kg, 1.7 m) lean on the pole; the weight beyond module
    0's hinge, about 6 N m about it at the first contact, is hundreds of times what a cold pair
    gives over its 17 deg (``K_cold`` x 0.3 rad = 0.0063 N m): no hinge holds the chain up, it
    drapes over the pole by its weight. No hand pose: a quasi-static engine and a dynamic one
    must differ here (the fall is an impact)."""
    return {}


SCENES: dict[str, Scene] = {
    s.name: s
    for s in (
        Scene("free", "free hinge, 0 g", lambda: _base_scene(1), ref_free),
        Scene("hanging", "one module hanging, 1 g, hot", lambda: _hanging(1), ref_balance),
        Scene(
            "payload",
            "hanging with 20 g at the tip, 1 g",
            lambda: _hanging(1, "0.02 kg"),
            ref_balance,
        ),
        Scene(
            "upright",
            "upright module, 1 g, cold (inverted pendulum, stable)",
            lambda: (
                _base_scene(1, controller={"name": "timer", "on_time": "0.2 s"}) | {"world": {}}
            ),
            ref_balance,
            sample="end",
        ),
        Scene(
            "buckling",
            "upright module, 50 g at the tip (above its buckling load)",
            lambda: _base_scene(1, payload="0.05 kg") | {"world": {}},
            ref_buckling,
        ),
        Scene(
            "chain", "three modules hanging, 1 g, module 0 hot", lambda: _hanging(3), ref_balance
        ),
        Scene("table1", "one module on a table, mu 0.2", lambda: _on_table(0.2, 1), ref_table_one),
        Scene(
            "table2",
            "two modules on a table, mu 0.05, module 0 hot",
            lambda: _on_table(0.05, 2),
            ref_table_two,
        ),
        Scene(
            "hinge_friction",
            "hinge friction 5 mN m, 0 g",
            lambda: _base_scene(1, module={"hinge_friction": "0.005 N*m"}),
            ref_hinge_friction,
        ),
        Scene(
            "contact1",
            "a post stops one hinge, 0 g, mu 0",
            lambda: _post_at(_base_scene(1), 8.0),
            ref_contact,
        ),
        Scene(
            "contact2",
            "a pole pressed turns two hinges, 0 g, mu 0",
            lambda: _pressing(0.0),
            ref_contact,
        ),
        Scene(
            "contact2_mu",
            "the same, mu 0.5 (the upper element slides on the pole), 15 s heat",
            lambda: _pressing(0.5, "15 s"),
            ref_none,
        ),
        Scene("three_d", "two 3D modules hanging, pulled sideways, 1 g", _three_d, ref_balance),
        Scene(
            "pole_0g",
            "robot_pole.toml, 0 g",
            lambda: _pole("0 m/s^2", "300 s"),
            ref_none,
            sample="end",
            why_differ="a swing: module 4's turn sets the 17 cold distal hinges swinging, and "
            "MuJoCo's pin damping has not stilled them after 300 s (no verdict), where the "
            "statics ends at rest",
        ),
        Scene(
            "pole_1g",
            "robot_pole.toml, 1 g (30 s)",
            lambda: _pole(None, "30 s"),
            ref_pole_1g,
            sample="end",
            why_differ="the chain cannot stand under 1 g: MuJoCo lets it fall onto the pole "
            "(an impact), the statics ends the run where no balance holds",
        ),
    )
}


def run(scene: Scene, engine: str) -> tuple[Any, Any, Reading]:
    """Run ``scene`` under ``engine`` (``statics``: the kinematic engine with the
    ``statics-friction`` hinge; ``mujoco``); return the scenario, the result and its reading."""
    from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

    data = copy.deepcopy(scene.build())
    if engine == "mujoco":
        data["robot"]["engine"] = "mujoco"
    else:
        data["robot"]["engine"] = "kinematic"
        data["robot"]["hinge"] = "statics-friction"
    sc = robot_scenario_from_dict(data, units_required=True)
    t0 = time.perf_counter()
    r = simulate_robot(sc)
    seconds = time.perf_counter() - t0
    k = sample_index(r, scene.sample)
    normal = r.contact_force[k] if r.contact_force is not None else np.zeros(r.angle.shape[1])
    hold = (
        r.summary.get("grasp", {}).get("hold_force")
        if isinstance(r.summary.get("grasp"), dict)
        else None
    )
    notes = []
    info = r.summary.get("engine_info", {})
    if info.get("contact_solve_failures"):
        notes.append(f"{info['contact_solve_failures']} unconverged periods")
    reading = Reading(
        outcome=str(r.summary["outcome"]), angles=np.degrees(r.angle[k]),
        normal=np.nan_to_num(np.asarray(normal, dtype=float)), hold_force=hold,
        seconds=seconds, sample_time=float(r.time[k]), notes="; ".join(notes),
    )  # fmt: skip
    return sc, r, reading


# -------------------------------------------------------------------------------------------------
# a second reference: a hand-written MuJoCo chain (not tendrilsim's export)


def independent_table_chain(
    mu: float = 0.05, ramp: float = 10.0, total: float = 30.0, dt: float = 5e-4
) -> tuple[float, float]:
    """Two paper modules flat on a table in a MuJoCo model written here (not
    :mod:`tendrilsim.export`): each hinge a joint spring (the pair's linear torque, ``a^2 (k_p +
    k_n)`` about ``s (k_p - k_n) / (a (k_p + k_n))``), hinge 0's hot rest angle ramped in over
    ``ramp`` s (quasi-static), hinge 1 cold; each lumped mass a sphere of the link's radius on
    its own slide joint normal to the table, so that the table carries each mass's weight where
    the hand calculation puts it. Returns ``(|theta_0|, theta_1 / sign)`` at the end, deg, with
    hinge 1's sign relative to hinge 0's (negative: it lags, as in :func:`ref_table_two`)."""
    import mujoco

    a, s = ARM, STROKE
    k0 = a * a * (K_A + K_M)
    ref0 = s * (K_A - K_M) / (a * (K_A + K_M))

    def point(z: float, m: float) -> str:
        slide = '<joint type="slide" axis="0 1 0" range="-0.012 0.012" limited="true"/>'
        return f'<body pos="0 0 {z}">{slide}<geom type="sphere" size="0.012" mass="{m}"/></body>'

    xml = f"""<mujoco>
  <option timestep="{dt}" gravity="0 -9.80665 0" cone="elliptic" impratio="10"
          integrator="implicitfast" noslip_iterations="20"/>
  <default><geom condim="3" friction="{mu} 0 0" solref="0.004 1" contype="1" conaffinity="0"/>
  </default>
  <worldbody>
    <geom type="plane" pos="0 -0.012 0" zaxis="0 1 0" size="1 1 0.1" contype="0"
          conaffinity="1"/>
    <body pos="0 0 {HINGE}">
      <joint name="h0" type="hinge" axis="0 1 0" stiffness="{k0}" damping="0.01"/>
      <geom type="sphere" size="0.001" mass="1e-6" contype="0"/>
      {point(0.024, M_UP)} {point(0.063, M_BASE)}
      <body pos="0 0 {LENGTH}">
        <joint name="h1" type="hinge" axis="0 1 0" stiffness="{K_COLD}" damping="0.01"/>
        <geom type="sphere" size="0.001" mass="1e-6" contype="0"/>
        {point(0.024, M_UP)}
      </body>
    </body>
  </worldbody>
</mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    h0, h1 = int(m.joint("h0").qposadr[0]), int(m.joint("h1").qposadr[0])
    for i in range(round(total / dt)):
        m.qpos_spring[h0] = ref0 * min(1.0, i * dt / ramp)
        mujoco.mj_step(m, d)
    t0, t1 = float(d.qpos[h0]), float(d.qpos[h1])
    return math.degrees(abs(t0)), math.degrees(t1) * (1.0 if t0 >= 0 else -1.0)


#: scenes whose normal forces are not compared, and why
NO_NORMAL = {
    "table1": "the statics' contact_force has no table normal force (its table carries the "
    "weight through the friction band), MuJoCo's includes the table's",
    "table2": "as table1",
}
#: the scenes of the test (the pole's are the script's only: the statics with friction takes
#: about 90 s on the 22-module chain, most of its periods unconverged)
TEST_SCENES = tuple(n for n in SCENES if not n.startswith("pole"))


@dataclass
class Row:
    """One scene's comparison."""

    scene: Scene
    reference: dict[str, Any]
    readings: dict[str, Reading]
    checks: dict[str, bool | None]  # name -> passed (None: not applicable)
    numbers: dict[str, float]


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    """Largest relative difference of the forces that carry (above 1e-6 N in either)."""
    keep = (np.abs(a) > 1e-6) | (np.abs(b) > 1e-6)
    if not np.any(keep):
        return 0.0
    return float(np.max(np.abs(a[keep] - b[keep]) / np.maximum(np.abs(a[keep]), np.abs(b[keep]))))


def hold_forces(readings: dict[str, Reading]) -> tuple[float, float] | None:
    """The two engines' hold forces, N, or None where either summary has none."""
    st, mj = readings["statics"].hold_force, readings["mujoco"].hold_force
    if st is None or mj is None:
        return None
    return float(st), float(mj)


def compare(name: str) -> Row:
    """Run scene ``name`` under both engines and compare them and each with the reference."""
    scene = SCENES[name]
    runs = {e: run(scene, e) for e in ENGINES}
    sc, r, _ = runs["statics"]
    ref = scene.reference(sc, r, sample_index(r, scene.sample))
    st, mj = runs["statics"][2], runs["mujoco"][2]
    readings = {"statics": st, "mujoco": mj}
    checks: dict[str, bool | None] = {}
    numbers: dict[str, float] = {}
    checks["outcome"] = st.outcome == mj.outcome
    if ref.get("outcome"):
        checks["outcome_statics_ref"] = st.outcome == ref["outcome"]
        checks["outcome_mujoco_ref"] = mj.outcome == ref["outcome"]
    numbers["angle"] = float(np.max(np.abs(st.angles - mj.angles)))
    checks["angles"] = numbers["angle"] <= ANGLE_TOL
    if "angles" in ref:
        for e, rd in readings.items():
            numbers[f"angle_{e}_ref"] = float(np.max(np.abs(rd.angles - ref["angles"])))
            checks[f"angles_{e}_ref"] = numbers[f"angle_{e}_ref"] <= ANGLE_TOL
    if name in NO_NORMAL:
        checks["normal"] = None
        # the table carries every body's weight but module 0's basal element (welded to the
        # base): g (M_up + (n - 1) m), by hand; MuJoCo's table contacts sum to it
        n_mod = st.angles.shape[0]
        weight = G * (M_UP + (n_mod - 1) * MASS)
        numbers["table_mujoco_ref"] = abs(float(mj.normal.sum()) - weight) / weight
        checks["table_mujoco_ref"] = numbers["table_mujoco_ref"] <= FORCE_TOL
    else:
        numbers["normal"] = _rel(st.normal, mj.normal)
        checks["normal"] = numbers["normal"] <= FORCE_TOL
        if "normal" in ref:
            for e, rd in readings.items():
                numbers[f"normal_{e}_ref"] = _rel(rd.normal, ref["normal"])
                checks[f"normal_{e}_ref"] = numbers[f"normal_{e}_ref"] <= FORCE_TOL
    hold = hold_forces(readings)
    if hold is None:
        checks["hold"] = None
    else:
        numbers["hold"] = abs(hold[0] - hold[1]) / max(abs(hold[0]), abs(hold[1]))
        checks["hold"] = numbers["hold"] <= HOLD_TOL
    return Row(scene, ref, readings, checks, numbers)


def _angles(a: np.ndarray | None, limit: int = 3) -> str:
    if a is None:
        return "-"
    v = np.ravel(a)
    s = ", ".join(f"{x:.3f}" for x in v[:limit])
    return s + (f", ... ({v.size})" if v.size > limit else "") + " deg"


def _forces(f: np.ndarray | None) -> str:
    if f is None or not np.any(np.abs(f) > 1e-6):
        return ""
    v = [x for x in np.ravel(f) if abs(x) > 1e-6]
    more = f", ... ({len(v)} contacts)" if len(v) > 3 else ""
    return "; N " + ", ".join(f"{x:.4g}" for x in v[:3]) + more + " N"


def table(rows: list[Row]) -> str:
    """The Markdown table of docs/robot.md, "Engines compared"."""
    out = [
        "| scene | reference (by hand) | statics-friction | mujoco | differences |",
        "|---|---|---|---|---|",
    ]
    for row in rows:
        ref = row.reference
        refs = []
        if "angles" in ref:
            refs.append(_angles(ref["angles"]) + _forces(ref.get("normal")))
        if ref.get("outcome"):
            refs.append(f"`{ref['outcome']}`")
        cells = []
        for e in ENGINES:
            rd = row.readings[e]
            c = f"`{rd.outcome}`; {_angles(rd.angles)}{_forces(rd.normal)}"
            if rd.notes:
                c += f" ({rd.notes})"
            cells.append(c)
        n = row.numbers
        diff = [f"outcome {'same' if row.checks['outcome'] else 'differs'}",
                f"angles {n['angle']:.3g} deg"]  # fmt: skip
        if "angle_statics_ref" in n:
            diff.append(f"vs hand {n['angle_statics_ref']:.2g} / {n['angle_mujoco_ref']:.2g} deg")
        if "normal" in n and (
            np.any(row.readings["statics"].normal) or np.any(row.readings["mujoco"].normal)
        ):
            diff.append(f"normal {100 * n['normal']:.3g} %")
        if row.checks["normal"] is None:
            diff.append(
                "normal: not compared (" + NO_NORMAL["table1"].split(",")[0] + "); "
                f"MuJoCo's table force vs the weight by hand {100 * n['table_mujoco_ref']:.2g} %"
            )
        if row.scene.why_differ:
            diff.append("must differ: " + row.scene.why_differ)
        failed = [k for k, v in row.checks.items() if v is False]
        diff.append("**fails: " + ", ".join(failed) + "**" if failed else "all within")
        out.append(f"| {row.scene.title} | {'; '.join(refs) or '-'} | {cells[0]} | {cells[1]} | "
                   f"{'; '.join(diff)} |")  # fmt: skip
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    """Run the scenes named (default: all) and print the table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenes", nargs="*", help=f"scene names (default: all of {', '.join(SCENES)})")
    p.add_argument("--json", type=Path, help="also write the rows here as JSON")
    args = p.parse_args(argv)
    names = args.scenes or list(SCENES)
    unknown = [n for n in names if n not in SCENES]
    if unknown:
        p.error(f"unknown scene(s) {', '.join(unknown)}; known: {', '.join(SCENES)}")
    start = time.perf_counter()
    rows = []
    for n in names:
        rows.append(compare(n))
        print(f"{n}: {rows[-1].checks}", file=sys.stderr)
    print(table(rows))
    if "table2" in names:
        a0, a1 = independent_table_chain(0.05)
        print(f"\nA hand-written MuJoCo chain on the table (mu 0.05, not tendrilsim's export): "
              f"hinge 0 {a0:.3f} deg, hinge 1 {a1:.4f} deg (against hinge 0's way)")  # fmt: skip
    print(f"\n{len(rows)} scenes in {time.perf_counter() - start:.0f} s "
          f"(hold force: neither engine's summary has grasp.hold_force yet)"
          if all(r.checks["hold"] is None for r in rows) else
          f"\n{len(rows)} scenes in {time.perf_counter() - start:.0f} s")  # fmt: skip
    if args.json:
        from tendrilsim._io import write_text

        data = [
            {"scene": r.scene.name, "checks": r.checks, "numbers": r.numbers,
             "outcomes": {e: r.readings[e].outcome for e in ENGINES}}
            for r in rows
        ]  # fmt: skip
        write_text(args.json, json.dumps(data, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
