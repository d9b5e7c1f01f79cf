"""MJCF of a climb at one time: the stem, every tendril born by then, the supports (SI units).

The scene is static, a snapshot of a :class:`~tendrilsim.climber.ClimberResult` at one of its
samples (``docs/export.md``, *A climb to MJCF*):

- the stem: capsules ``stem{i}`` from point ``i`` to point ``i + 1`` of the stem's body at that
  sample (the result's ``stem_shape``: its rod's balance, evenly spaced from the base to the
  top), of the stem's radius; a site ``node{k}`` at each node born (``k`` from 1, as the
  result's nodes, on the body) and ``top`` at the top;
- tendril ``c`` (the result's cycle ``c``, at node ``cycle_node[c]``): capsules ``t{c}_{i}``
  along its centre line at that sample (the result's section ends, from its node), of the
  tendril's radius; a
  site ``t{c}_tip`` at its tip. A tendril the result holds no line of then (NaN) has none; a
  tendril of radius 0 is drawn :data:`FALLBACK_TENDRIL_RADIUS` thick;
- the supports and trellis bars: static geoms ``support{j}`` / ``obstacle{j}`` of the same shapes
  (an infinite cylinder is a finite one reaching past the stem, a plane MuJoCo's plane).

Everything sits in ``worldbody``: MuJoCo loads it and answers distance queries between any two
geoms (``mj_geomDistance``), which the tests use to check that no tendril passes through a support.
Only the standard library's XML and NumPy are used here.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.errors import InputError
from tendrilsim.export._chain import rotation_to
from tendrilsim.export._io import fmt, fmt_vec, xml_text
from tendrilsim.export._mjcf import _pose

__all__ = ["ClimberMJCF", "climber_mjcf", "climber_sample"]

FloatArray = NDArray[np.float64]

#: the drawn radius of a tendril of radius 0 (a centre line), or of one whose result does not
#: record its radius (written before it did), m
FALLBACK_TENDRIL_RADIUS = 0.5e-3


@dataclass
class ClimberMJCF:
    """The MJCF text of a climb at one sample and what it holds.

    Attributes
    ----------
    xml : str
    sample : int
        The result's sample index.
    time : float
        Its time, s.
    stem : list of str
        The stem's capsules, from the base.
    tendrils : dict of int to list of str
        Each tendril's capsules (key: the cycle index), from its node.
    """

    xml: str
    sample: int
    time: float
    stem: list[str]
    tendrils: dict[int, list[str]]


def climber_sample(result: Any, at: str | float) -> int:
    """The sample of ``result`` (a climb) for ``at``: ``"initial"``, ``"final"``, or a time (s, or
    a string with units, ``"300 s"``), the nearest sample to it.

    Raises
    ------
    InputError
        For a time outside the run, naming ``--at`` and the run's span.
    """
    time = np.asarray(result.time, dtype=float)
    if at == "initial":
        return 0
    if at == "final":
        return int(time.shape[0] - 1)
    if isinstance(at, str):
        from tendrilsim.units import to_si

        try:
            t = float(at)
        except ValueError:
            t = to_si(at, "time", "--at")
    else:
        t = float(at)
    t0, t1 = float(time[0]), float(time[-1])
    if not (math.isfinite(t) and t0 - 1e-9 <= t <= t1 + 1e-9):
        raise InputError(
            f"--at: {at!r} is outside the climb ({t0:.6g} to {t1:.6g} s); give initial, final or "
            "a time in it"
        )
    return int(np.argmin(np.abs(time - t)))


def _capsules(
    world: ET.Element, prefix: str, points: FloatArray, radius: float, cls: str
) -> list[str]:
    """Capsules between consecutive finite points (the points not born yet, NaN, left out: the
    stem's last node born joins its top); a repeated point (zero length) is skipped."""
    names: list[str] = []
    points = points[np.all(np.isfinite(points), axis=1)]
    for i in range(points.shape[0] - 1):
        a, b = points[i], points[i + 1]
        if float(np.linalg.norm(b - a)) <= 1e-12:
            continue
        name = f"{prefix}{i}"
        ET.SubElement(
            world, "geom",
            {"name": name, "class": cls, "fromto": fmt_vec([*a, *b]), "size": fmt(radius)},
        )  # fmt: skip
        names.append(name)
    return names


def _support(world: ET.Element, j: int, s: dict[str, Any], center: FloatArray, L: float) -> None:
    name = f"{s.get('role', 'support')}{j}"
    attrs = {"name": name, "class": "shape"}
    T = np.eye(4)
    kind = s["kind"]
    if kind == "cylinder":
        c, a = np.asarray(s["center"], float), np.asarray(s["axis"], float)
        a = a / np.linalg.norm(a)
        length = s.get("length")
        half = 0.5 * length if length is not None else abs(float(a @ (center - c))) + 2.0 * L
        attrs.update(type="cylinder", size=fmt_vec([s["radius"], half]))
        T[:3, :3] = rotation_to(a)
        T[:3, 3] = c
    elif kind == "sphere":
        attrs.update(type="sphere", size=fmt(s["radius"]))
        T[:3, 3] = np.asarray(s["center"], float)
    elif kind == "plane":
        n = np.asarray(s["normal"], float)
        n = n / np.linalg.norm(n)
        p = np.asarray(s["point"], float)
        foot = center - float((center - p) @ n) * n
        attrs.update(type="plane", size=fmt_vec([2.0 * L, 2.0 * L, 0.1 * L]))
        T[:3, :3] = rotation_to(n)
        T[:3, 3] = foot
    else:
        raise InputError(
            f"MJCF of a climb: a {kind!r} support has no MuJoCo shape yet (cylinders, spheres, "
            "planes)"
        )
    geom = ET.SubElement(world, "geom", attrs)
    _pose(geom, T)


def climber_mjcf(
    result: Any, at: str | float = "final", *, comment: str | None = None
) -> ClimberMJCF:
    """The MJCF of a climb (a :class:`~tendrilsim.climber.ClimberResult`) at one sample.

    Parameters
    ----------
    result : ClimberResult
        Read by its arrays (``time``, ``stem_points``, ``stem_shape``, ``tendril_points``,
        ``cycle_node``, ``node_birth``) and ``summary`` (``stem.radius``, ``tendril_radius``,
        ``supports``, ``gravity``).
    at : {"initial", "final"} or float or str
        The sample: :func:`climber_sample`.
    comment : str, optional
        Put before the root element.

    Returns
    -------
    ClimberMJCF
    """
    k = climber_sample(result, at)
    s = result.summary
    t = float(result.time[k])
    stem = np.asarray(result.stem_points[k], dtype=float)  # base, nodes, top
    body = np.asarray(result.stem_shape[k], dtype=float)  # the stem's body, base to top
    tendrils = np.asarray(result.tendril_points[k], dtype=float)
    r_stem = float((s.get("stem") or {}).get("radius", 2e-3))
    r_tendril = float(s.get("tendril_radius") or FALLBACK_TENDRIL_RADIUS)
    finite = np.concatenate([body.reshape(-1, 3), stem.reshape(-1, 3), tendrils.reshape(-1, 3)])
    finite = finite[np.all(np.isfinite(finite), axis=1)]
    if finite.shape[0] == 0:
        raise InputError(f"MJCF of a climb: nothing is born at t = {t:.6g} s")
    lo, hi = finite.min(axis=0), finite.max(axis=0)
    center, L = 0.5 * (lo + hi), max(float(np.linalg.norm(hi - lo)), 1e-3)
    root = ET.Element("mujoco", {"model": str(s.get("scenario", "climb"))})
    ET.SubElement(root, "compiler", {"angle": "radian"})
    ET.SubElement(root, "option", {"gravity": fmt_vec(s.get("gravity", [0.0, 0.0, -9.81]))})
    ET.SubElement(root, "statistic", {"center": fmt_vec(center), "extent": fmt(L)})
    default = ET.SubElement(root, "default")
    for cls, rgba in (("stem", "0.35 0.55 0.25 1"), ("tendril", "0.55 0.75 0.3 1"),
                      ("shape", "0.45 0.35 0.25 0.6")):  # fmt: skip
        d = ET.SubElement(default, "default", {"class": cls})
        ET.SubElement(d, "geom", {"type": "capsule", "rgba": rgba, "contype": "1",
                                  "conaffinity": "1"})  # fmt: skip
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(
        world, "light", {"directional": "true", "pos": fmt_vec(hi + L), "dir": "-1 -1 -1"}
    )
    for j, sup in enumerate(s.get("supports", [])):
        _support(world, j, sup, center, L)
    stem_names = _capsules(world, "stem", body, r_stem, "stem")
    born = np.asarray(result.node_birth, dtype=float) <= t + 1e-12
    for i in range(1, stem.shape[0] - 1):
        if i - 1 < born.shape[0] and born[i - 1] and np.all(np.isfinite(stem[i])):
            ET.SubElement(world, "site", {"name": f"node{i}", "pos": fmt_vec(stem[i]),
                                          "size": fmt(1.2 * r_stem)})  # fmt: skip
    if np.all(np.isfinite(stem[-1])):
        ET.SubElement(world, "site", {"name": "top", "pos": fmt_vec(stem[-1]),
                                      "size": fmt(1.2 * r_stem)})  # fmt: skip
    out: dict[int, list[str]] = {}
    for c in range(tendrils.shape[0]):
        names = _capsules(world, f"t{c}_", tendrils[c], r_tendril, "tendril")
        if names:
            out[c] = names
            pts = tendrils[c][np.all(np.isfinite(tendrils[c]), axis=1)]
            ET.SubElement(world, "site", {"name": f"t{c}_tip", "pos": fmt_vec(pts[-1]),
                                          "size": fmt(1.5 * r_tendril)})  # fmt: skip
    return ClimberMJCF(xml_text(root, comment), k, t, stem_names, out)
