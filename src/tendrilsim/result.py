"""Results of a simulation: trajectory, events, outcome; saved and loaded as plain files.

A result folder holds two files that open without tendrilsim:

``result.npz``
    NumPy arrays, SI units (the ``units`` entry, a JSON string, names the unit of each array):

    ==============================  ==========  ============================================
    name                            shape       meaning
    ==============================  ==========  ============================================
    ``format_version``              ()          integer, :data:`FORMAT_VERSION`
    ``time``                        (N,)        sample times, s
    ``phase``                       (N,)        0 search, 1 coiling, 2 free coiling, 3 stopped
    ``base_transform``              (N, 4, 4)   stem (base) pose in the world
    ``fc_length``                   (N,)        free-coiling length from the stem to the first
                                                contact, m (the whole length before contact)
    ``stem_position``               (N, 3)      m
    ``tip_position``                (N, 3)      m
    ``section_length``              (n,)        arc length of each section before free coiling, m
    ``curvature``                   (n,)        final curvature of each section, 1/m
    ``phi``                         (n,)        bending-plane angle of each section, rad
    ``bend_start``, ``bend_end``    (n,)        when each section started/ended bending, s
                                                (NaN: never bent)
    ``event_time``                  (E,)        s
    ``event_section``               (E,)        section index (-1: none)
    ``event_point``                 (E, 3)      m (NaN: none)
    ``event_kind``                  (E,)        string
    ``final_clearance``             (n,)        each chord's clearance to the nearest shape in
                                                the final state, m
    ``search_law``                  ()          the circumnutation law, a JSON string:
                                                ``{"mode": "3d", "period": s, "cone_angle":
                                                rad, "cone_growth": rad/period,
                                                "start_azimuth": rad, "direction": +1 ccw /
                                                -1 cw}`` (the fields of the mode's law class,
                                                :mod:`tendrilsim.trajectory.circumnutation`)
    ``growth``                      ()          growth while searching, a JSON string:
                                                ``{"rate": m/s, "initial": m, "maximum": m}``
    ``search_end``                  ()          when the search stopped, s
    ``base_after_search``           (4, 4)      stem pose from then until the free coiling
    ``fc``                          (7,)        free coiling: sections that shorten, start
                                                time (s), end time (s), pull distance (m),
                                                pull direction (3, unit)
    ==============================  ==========  ============================================

    A section bends at a constant rate, so its curvature at time ``t`` is
    ``curvature * clip((t - bend_start) / (bend_end - bend_start), 0, 1)`` (0 before it bends);
    ``phi`` is constant. During free coiling the sections from the stem to the first contact
    shorten together so that the grasp point stays fixed (see :meth:`Result.state_at`).

    Format version 1 (tendrilsim 0.1) stored the law and the growth positionally as
    ``search_params`` (9,): mode (0 3d, 1 2d), cone angle, growth, period, start angle, direction,
    growth rate, initial length, maximum length; :func:`load_result` still reads it.

``summary.json``
    The outcome and the numbers of the run (see ``docs/scenario.md``), SI units, with a
    ``units`` table.
"""

from __future__ import annotations

import gc
import json
import math
import os
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from tendrilsim import _plots
from tendrilsim._json import dumps, jsonable
from tendrilsim._repr import short_repr, time_span
from tendrilsim._typing import Figure
from tendrilsim.errors import InputError
from tendrilsim.trajectory import ChainState, Cone3D, Growth, SearchLaw, Sweep2D, state_into

__all__ = [
    "FORMAT_VERSION",
    "OUTCOMES",
    "PHASES",
    "RESULT_FILES",
    "Event",
    "Events",
    "Result",
    "is_old_result",
    "load_result",
    "write_result_folder",
]

FORMAT_VERSION = 2

PHASES = ("search", "coiling", "free_coiling", "stopped")

#: every outcome of a run, with its meaning
OUTCOMES: dict[str, str] = {
    "grasped": "coiling reached the tip (or the end of the support) with at least min_turns "
    "turns about its axis; then the free-coiling pull (if enabled)",
    "short_wrap": "coiling ended with fewer turns about the support's axis than min_turns: "
    "the wrap is too short to hold",
    "self_contact": "the tendril met its own body: while it coiled, the section bending or the "
    "straight rest it turns came within a tendril diameter of the stem or of the part coiled "
    "already, and the coiling stopped there (or the finished coil's turns lie closer than a "
    "diameter)",
    "slipped": "the support is wider than D_max: the tendril touched it and stopped",
    "no_grip": "elastic law: the rest curvature is below the arrival helix's "
    "(kappa0 <= sin^2(alpha_0) / a), so the tendril's own curve encloses the support without "
    "pressing on it; it touched and did not coil",
    "too_thin": "the support radius is below the smallest coilable radius (section / limit)",
    "too_close": "the first contact is nearer the stem than l_min",
    "limit_reached": "a section reached the limit angle without touching (or the coiling law "
    "needs more than the limit angle per section)",
    "not_found": "the search ended without contact",
    "obstructed": "the tendril hit an obstacle, or another support, and stopped",
    "tip_contact": "the first contact is on the last section: nothing is left to coil",
    "stopped": "the coiling controller stopped the coiling",
}

UNITS: dict[str, str] = {
    "time": "s",
    "base_transform": "m (translation), 1 (rotation)",
    "fc_length": "m",
    "stem_position": "m",
    "tip_position": "m",
    "section_length": "m",
    "curvature": "1/m",
    "phi": "rad",
    "bend_start": "s",
    "bend_end": "s",
    "event_time": "s",
    "event_point": "m",
    "final_clearance": "m",
}


@dataclass(frozen=True)
class Event:
    """Something that happened during a run.

    Attributes
    ----------
    time : float
        s.
    kind : str
        ``start``, ``contact`` (first touch), ``coil_contact``, ``limit``, ``grasp``, ``slip``,
        ``too_thin``, ``too_close``, ``obstructed``, ``tip_contact``, ``fc_start``, ``fc_end``,
        ``not_found``.
    section : int
        Section index, -1 if none.
    point : tuple of float
        World point (m), NaN if none.
    support : int
        Index of the shape in the scenario's ``support`` list, -1 if none.
    """

    time: float
    kind: str
    section: int = -1
    point: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    support: int = -1


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause Python's cycle collector inside the block (as it was before, after it).

    For building a run's many small records at once (a long coil's touches and events): the
    collector would run every few hundred new containers and, as the heap grows, over all of
    them, which costs several times the building itself. The records hold no reference cycle,
    so nothing is lost by letting it wait.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class Events(Sequence[Event]):
    """The events of a run, in order, kept as arrays (the ``event_*`` arrays of ``result.npz``).

    A sequence of :class:`Event`: indexing and iterating make the objects on demand, so that a
    run with many thousands of coil contacts holds no Python object per event.

    Parameters
    ----------
    time : array-like, shape (m,)
        s.
    kind : array-like of str, shape (m,)
    section : array-like of int, shape (m,)
        -1 if none.
    point : array-like, shape (m, 3)
        m, NaN if none.
    support : array-like of int, shape (m,)
        -1 if none.
    """

    __slots__ = ("kind", "point", "section", "support", "time")

    def __init__(
        self,
        time: Any,
        kind: Any,
        section: Any,
        point: Any,
        support: Any,
    ) -> None:
        self.time = np.asarray(time, dtype=np.float64).reshape(-1)
        self.kind = np.asarray(kind, dtype="U16").reshape(-1)
        self.section = np.asarray(section, dtype=np.int64).reshape(-1)
        self.point = np.asarray(point, dtype=np.float64).reshape(-1, 3)
        self.support = np.asarray(support, dtype=np.int64).reshape(-1)
        m = self.time.shape[0]
        if not (self.kind.shape[0] == self.section.shape[0] == self.point.shape[0] == m) or (
            self.support.shape[0] != m
        ):
            raise ValueError("the event arrays must have one entry per event each")

    @classmethod
    def of(cls, events: Iterable[Event]) -> Events:
        """The events of a list of :class:`Event`."""
        ev = list(events)
        return cls(
            [e.time for e in ev],
            [e.kind for e in ev],
            [e.section for e in ev],
            [e.point for e in ev],
            [e.support for e in ev],
        )

    @classmethod
    def concat(cls, parts: Iterable[Events]) -> Events:
        """The events of ``parts``, one after the other."""
        ps = list(parts)
        return cls(
            np.concatenate([p.time for p in ps]) if ps else [],
            np.concatenate([p.kind for p in ps]) if ps else [],
            np.concatenate([p.section for p in ps]) if ps else [],
            np.concatenate([p.point for p in ps]) if ps else np.zeros((0, 3)),
            np.concatenate([p.support for p in ps]) if ps else [],
        )

    def __len__(self) -> int:
        return int(self.time.shape[0])

    @overload
    def __getitem__(self, i: int) -> Event: ...

    @overload
    def __getitem__(self, i: slice) -> Events: ...

    def __getitem__(self, i: int | slice) -> Event | Events:
        if isinstance(i, slice):
            return Events(
                self.time[i], self.kind[i], self.section[i], self.point[i], self.support[i]
            )
        p = self.point[i]
        return Event(
            float(self.time[i]),
            str(self.kind[i]),
            int(self.section[i]),
            (float(p[0]), float(p[1]), float(p[2])),
            int(self.support[i]),
        )

    def __iter__(self) -> Iterator[Event]:
        return (self[i] for i in range(len(self)))

    def __repr__(self) -> str:
        return f"Events({len(self)} events: {sorted(set(self.kind.tolist()))})"

    def as_dicts(self) -> list[dict[str, Any]]:
        """The events as ``summary.json`` lists them: time, kind, section, point (None if none),
        support."""
        with collector_paused():  # many small acyclic containers
            points: list[Any] = self.point.tolist()
            for i in np.nonzero(np.isnan(self.point[:, 0]))[0].tolist():
                points[i] = None
            return [
                {"time": t, "kind": k, "section": s, "point": p, "support": sp}
                for t, k, s, p, sp in zip(
                    self.time.tolist(),
                    self.kind.tolist(),
                    self.section.tolist(),
                    points,
                    self.support.tolist(),
                    strict=True,
                )
            ]


@dataclass
class Result:
    """A run's trajectory, events, outcome and summary (SI units).

    Attributes are the arrays of ``result.npz`` (see the module documentation) and
    ``summary``, the dictionary of ``summary.json``.
    """

    time: NDArray[np.float64]
    phase: NDArray[np.int64]
    base_transform: NDArray[np.float64]
    fc_length: NDArray[np.float64]
    stem_position: NDArray[np.float64]
    tip_position: NDArray[np.float64]
    section_length: NDArray[np.float64]
    curvature: NDArray[np.float64]
    phi: NDArray[np.float64]
    bend_start: NDArray[np.float64]
    bend_end: NDArray[np.float64]
    final_clearance: NDArray[np.float64]
    events: Events  #: a list of Event is accepted and converted
    summary: dict[str, Any]
    search: SearchLaw  #: the circumnutation law
    growth: Growth  #: the growth while searching
    search_end: float  #: time the search stopped (s)
    base_after_search: NDArray[np.float64]  #: (4, 4) stem pose from then until free coiling
    fc_sections: int = 0  #: sections 0..fc_sections-1 shorten during free coiling
    fc_start: float = math.nan
    fc_end: float = math.nan
    fc_pull: float = 0.0
    fc_direction: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        if not isinstance(self.events, Events):
            self.events = Events.of(self.events)

    # ---------------------------------------------------------------------------------------------
    @property
    def outcome(self) -> str:
        """The outcome, one of :data:`OUTCOMES`."""
        return str(self.summary["outcome"])

    @property
    def n_sections(self) -> int:
        """Number of sections."""
        return int(self.curvature.shape[0])

    def state_at(self, t: float) -> ChainState:
        """The chain at time ``t``: a :class:`~tendrilsim.trajectory.ChainState` ``(base (4, 4),
        curvature (n,), phi (n,), length (n,))``.

        Exact, not interpolated between samples: the search pose comes from the circumnutation
        law (``search``), each section's curvature from its bending times, and the free
        coiling shortens sections ``0 .. fc_sections - 1`` together while the stem moves by
        ``fc_pull`` along ``fc_direction``. ``state_at(t).frames()`` gives the world frames.
        """
        base = np.empty((4, 4))
        k = np.empty(self.n_sections)
        length = np.empty(self.n_sections)
        state_into(
            float(t), self.search.pack(), self.growth.pack(), self.search_end,
            self.base_after_search,
            self.curvature, self.section_length, self.bend_start, self.bend_end,
            self.fc_vector(), base, k, length,
        )  # fmt: skip
        return ChainState(base, k, self.phi.copy(), length)

    def fc_vector(self) -> NDArray[np.float64]:
        """The free-coiling parameters as stored in ``result.npz`` (``fc``, shape (7,))."""
        return np.array(
            [self.fc_sections, self.fc_start, self.fc_end, self.fc_pull, *self.fc_direction],
            dtype=np.float64,
        )

    def section_history(
        self, times: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Per-section curvature and length at each time: ``(curvature (N, n), length (N, n))``.

        ``times`` defaults to the sample times ``self.time``; ``phi`` is constant (``self.phi``).
        Memory is ``2 N n`` floats: the file stores the compact form (final values and bending
        times) instead.
        """
        t = self.time if times is None else np.asarray(times, dtype=np.float64).reshape(-1)
        k = np.empty((t.shape[0], self.n_sections))
        length = np.empty_like(k)
        for i, ti in enumerate(t):
            _, k[i], _, length[i] = self.state_at(float(ti))
        return k, length

    def frames_at(self, t: float) -> NDArray[np.float64]:
        """World frames ``(n + 1, 4, 4)`` of the chain at time ``t``."""
        return self.state_at(t).frames()

    def final_state(self) -> ChainState:
        """The final state, as stored in ``summary['final']``."""
        fin = self.summary["final"]
        return ChainState(
            *(np.asarray(fin[k], dtype=np.float64)
              for k in ("base_transform", "curvature", "phi", "length"))
        )  # fmt: skip

    def final_frames(self) -> NDArray[np.float64]:
        """World frames ``(n + 1, 4, 4)`` of the final state (from ``summary['final']``)."""
        return self.final_state().frames()

    def plot(self, which: str = "trajectory", **kw: Any) -> Figure:
        """One of the run's figures (matplotlib), drawn by :mod:`tendrilsim.viz`.

        Parameters
        ----------
        which : str
            The figure: ``circumnutation``, ``touch``, ``coiling``, ``free_coiling``,
            ``trajectory`` (the default: the tip's path in every phase) or ``joint_angles``;
            those that apply to the run are :func:`tendrilsim.viz.available_figures`.
        **kw
            Passed to the figure function (``elev``, ``azim`` in degrees for the 3D ones).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            For an unknown name, or a figure that does not apply to the run.

        See Also
        --------
        tendrilsim.viz.plot : every figure at once, as ``{name: Figure}``.
        """
        return _plots.figure("tendril", self, which, **kw)

    def __repr__(self) -> str:
        return short_repr(
            "Result", scenario=str(self.summary.get("scenario", "")), outcome=self.outcome,
            sections=self.n_sections, samples=int(self.time.shape[0]),
            time=time_span(self.time), events=len(self.events),
        )  # fmt: skip

    # ---------------------------------------------------------------------------------------------
    def arrays(self) -> dict[str, Any]:
        """The arrays written to ``result.npz``."""
        return {
            "format_version": np.int64(FORMAT_VERSION),
            "units": json.dumps(UNITS),
            "time": self.time,
            "phase": self.phase,
            "base_transform": self.base_transform,
            "fc_length": self.fc_length,
            "stem_position": self.stem_position,
            "tip_position": self.tip_position,
            "section_length": self.section_length,
            "curvature": self.curvature,
            "phi": self.phi,
            "bend_start": self.bend_start,
            "bend_end": self.bend_end,
            "final_clearance": self.final_clearance,
            "event_time": self.events.time,
            "event_kind": self.events.kind,
            "event_section": self.events.section,
            "event_point": self.events.point,
            "event_support": self.events.support,
            "search_law": json.dumps(self.search.to_dict()),
            "growth": json.dumps(self.growth.to_dict()),
            "search_end": np.float64(self.search_end),
            "base_after_search": self.base_after_search,
            "fc": self.fc_vector(),
        }

    def save(self, directory: str | os.PathLike[str]) -> Path:
        """Write ``result.npz`` and ``summary.json`` into ``directory``, atomically.

        Both files are written into a staging folder inside ``directory`` first, then moved into
        place together (:func:`tendrilsim._io.staged`): on any failure (or Ctrl-C, or the process
        being killed) ``directory`` keeps its previous result. Only files tendrilsim wrote are
        replaced (other files in the folder are left alone); concurrent saves to one folder are
        serialised by a lock.

        Returns
        -------
        Path
            The folder written.
        """
        return write_result_folder(directory, self.arrays(), self.summary)


def write_result_folder(
    directory: str | os.PathLike[str], arrays: dict[str, Any], summary: dict[str, Any]
) -> Path:
    """Write ``result.npz`` (``arrays``) and ``summary.json`` into ``directory``, atomically.

    Both files are staged inside ``directory`` and moved into place together
    (:func:`tendrilsim._io.staged`): on any failure (or Ctrl-C, or the process being killed)
    ``directory`` keeps its previous result. Only files tendrilsim wrote are replaced (other
    files in the folder are left alone; a ``result.npz`` or ``summary.json`` it did not write is
    refused); concurrent writers are serialised by a lock. Per-section lists of the summary go
    into ``result.npz`` (see :func:`_split_summary`). Shared by every kind of result (the
    tendril's :class:`Result`, the robot's).

    Returns
    -------
    Path
        The folder written.
    """
    from tendrilsim import _io

    out = Path(directory)
    small, moved = _split_summary(summary)
    _io.adopt(out, RESULT_FILES, lambda: is_old_result(out))  # a result from before
    with _io.staged(out, RESULT_FILES) as st:
        with open(st.file("result.npz"), "wb") as f:
            np.savez_compressed(f, **arrays, **moved)
        st.file("summary.json").write_text(dumps(small) + "\n", encoding="utf-8")
    return out


#: the files of a result folder
RESULT_FILES = ("result.npz", "summary.json")


def is_old_result(d: Path) -> bool:
    """Whether ``d`` holds a result an older tendrilsim wrote (before the manifest existed).

    ``result.npz`` must open without unpickling and hold ``format_version``, and
    ``summary.json`` must be a JSON object with ``format_version`` or ``outcome``.
    """
    try:
        with np.load(d / "result.npz", allow_pickle=False) as z:
            if "format_version" not in z.files:
                return False
        js = json.loads((d / "summary.json").read_text(encoding="utf-8"))
    except Exception:  # anything unreadable is not ours to replace
        return False
    return isinstance(js, dict) and ("format_version" in js or "outcome" in js)


#: summary entries that are per-section lists, stored in ``result.npz`` (as ``summary.<path>``)
#: so that ``summary.json`` stays small; the others only when longer than _JSON_LIST_MAX
_PER_SECTION = (("final", "curvature"), ("final", "phi"), ("final", "length"))
_LONG_LISTS = (
    ("contact_sections",),
    ("touch_order",),
    ("demand", "coiled_sections"),
    ("demand", "strain"),
    ("demand", "moment"),
    ("demand", "overstrained_sections"),
)
_JSON_LIST_MAX = 100


def _split_summary(summary: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The summary for ``summary.json`` and the arrays moved out of it into ``result.npz``."""
    out = jsonable(summary)  # a deep copy, of plain data
    moved: dict[str, Any] = {}
    for path in (*_PER_SECTION, *_LONG_LISTS):
        node = out
        for key in path[:-1]:
            node = node.get(key) if isinstance(node, dict) else None
        if not isinstance(node, dict) or not isinstance(node.get(path[-1]), list):
            continue
        values = node[path[-1]]
        if path in _LONG_LISTS and len(values) <= _JSON_LIST_MAX:
            continue
        name = "summary." + ".".join(path)
        moved[name] = np.asarray(values)
        node[path[-1]] = {"stored_in": "result.npz", "array": name, "count": len(values)}
    events = out.get("events")
    if isinstance(events, list) and len(events) > _JSON_LIST_MAX:
        out["events"] = {
            "stored_in": "result.npz",
            "arrays": "event_time, event_kind, event_section, event_point, event_support",
            "count": len(events),
        }
    return out, moved


def _join_summary(summary: dict[str, Any], data: Any, where: str) -> None:
    """Put the arrays :func:`_split_summary` moved back into ``summary`` (in place)."""

    def walk(node: Any) -> None:
        items = node.items() if isinstance(node, dict) else []
        for key, value in list(items):
            if isinstance(value, dict) and value.get("stored_in") == "result.npz":
                name = value.get("array")
                if name is None:
                    continue
                if name not in data:
                    raise InputError(
                        f"{where}: summary.json refers to an array {name!r} "
                        "that result.npz does not hold"
                    )
                node[key] = data[name].tolist()
            else:
                walk(value)

    walk(summary)
    ev = summary.get("events")
    if isinstance(ev, dict) and ev.get("stored_in") == "result.npz":
        pts = data["event_point"]
        summary["events"] = [
            {
                "time": float(t),
                "kind": str(k),
                "section": int(s),
                "point": None if math.isnan(p[0]) else [float(x) for x in p],
                "support": int(sp),
            }
            for t, k, s, p, sp in zip(
                data["event_time"], data["event_kind"], data["event_section"], pts,
                data["event_support"], strict=True,
            )
        ]  # fmt: skip


#: the arrays of result.npz: name -> (dtype kind, shape; "N" samples, "n" sections, "E" events)
_ARRAYS: dict[str, tuple[str, tuple[int | str, ...]]] = {
    "format_version": ("i", ()),
    "time": ("f", ("N",)),
    "phase": ("i", ("N",)),
    "base_transform": ("f", ("N", 4, 4)),
    "fc_length": ("f", ("N",)),
    "stem_position": ("f", ("N", 3)),
    "tip_position": ("f", ("N", 3)),
    "section_length": ("f", ("n",)),
    "curvature": ("f", ("n",)),
    "phi": ("f", ("n",)),
    "bend_start": ("f", ("n",)),
    "bend_end": ("f", ("n",)),
    "final_clearance": ("f", ("n",)),
    "event_time": ("f", ("E",)),
    "event_kind": ("U", ("E",)),
    "event_section": ("i", ("E",)),
    "event_point": ("f", ("E", 3)),
    "event_support": ("i", ("E",)),
    "search_end": ("f", ()),
    "base_after_search": ("f", (4, 4)),
    "fc": ("f", ("F",)),
}


def _read_arrays(npz: Path) -> dict[str, Any]:
    """The arrays of ``result.npz``, checked (names, kinds, shapes); InputError if damaged."""
    import zipfile

    where = str(npz)
    try:
        with np.load(npz, allow_pickle=False) as data:
            if not isinstance(data, np.lib.npyio.NpzFile):
                raise InputError(f"{where}: not a NumPy .npz archive")
            names = set(data.files)
            missing = [k for k in _ARRAYS if k not in names]
            if missing:
                raise InputError(
                    f"{where}: not a complete tendrilsim result (missing arrays: "
                    f"{', '.join(missing)})"
                )
            out = {k: data[k] for k in data.files if k != "units"}
    except InputError:
        raise
    except ValueError as exc:
        if "pickle" in str(exc):
            raise InputError(
                f"{where}: holds Python objects, which tendrilsim never loads (not a tendrilsim "
                "result)"
            ) from None
        raise InputError(f"{where}: damaged or not a NumPy .npz archive ({exc})") from None
    except (OSError, EOFError, zipfile.BadZipFile, KeyError, RuntimeError) as exc:
        raise InputError(
            f"{where}: damaged or truncated (cannot read it: {exc or type(exc).__name__})"
        ) from None
    except Exception as exc:  # zlib.error and the like from a corrupted member
        raise InputError(f"{where}: damaged ({type(exc).__name__}: {exc})") from None
    sizes: dict[str, int] = {}
    for name, (kind, shape) in _ARRAYS.items():
        a = out[name]
        ok = a.dtype.kind == kind or (kind == "f" and a.dtype.kind == "i")
        ok = ok or (kind == "i" and a.dtype.kind == "u")
        ok = ok and a.ndim == len(shape)
        for dim, want in zip(a.shape, shape, strict=False):
            if not ok:
                break
            if isinstance(want, str):
                ok = sizes.setdefault(want, dim) == dim
            else:
                ok = dim == want
        if not ok:
            raise InputError(
                f"{where}: array {name!r} has dtype {a.dtype} and shape {a.shape}; expected "
                f"{'numbers' if kind != 'U' else 'text'} of shape "
                f"({', '.join(str(d) for d in shape)}) (damaged, or not a tendrilsim result)"
            )
    return out


def load_result(directory: str | os.PathLike[str]) -> Result:
    """Load a result folder written by :meth:`Result.save`.

    Never unpickles anything; checks every array's kind and shape.

    Raises
    ------
    InputError
        If the folder is not a tendrilsim result, is damaged (naming the file and what is wrong),
        or was written by a newer format version.
    """
    from tendrilsim import _io

    d = Path(directory)
    npz, js = d / "result.npz", d / "summary.json"
    if not d.is_dir():
        what = "it does not exist" if not d.exists() else "it is a file"
        raise InputError(
            f"{d}: not a tendrilsim result folder ({what}; a result folder holds result.npz "
            "and summary.json)"
        )
    try:
        lock = _io.locked_folder(d, create=False)
        lock.__enter__()
    except InputError:
        lock = None  # a read-only or foreign folder: read it without the lock
    try:
        missing = [p.name for p in (npz, js) if not p.is_file()]
        if missing and (d / "_sweep.json").is_file():
            raise InputError(
                f"{d}: a sweep folder, not a result: its table is tendrilsim.sweep.read_sweep "
                "(or tendrilsim.load, which reads every kind); `tendrilsim render` draws its maps"
            )
        if missing:
            raise InputError(
                f"{d}: not a tendrilsim result folder (no {' and no '.join(missing)} in it)"
            )
        try:
            raw = js.read_bytes()
            summary = json.loads(raw.decode("utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            raise InputError(f"{js}: damaged or not JSON ({exc})") from None
        if not isinstance(summary, dict) or "outcome" not in summary:
            raise InputError(
                f"{js}: not a tendrilsim summary (expected a JSON object with an 'outcome')"
            )
        if summary.get("kind") == "climber":
            raise InputError(
                f"{d}: a climber result, not a tendril's: `tendrilsim render` draws it, "
                "`tendrilsim view` shows it; in Python, tendrilsim.climber.load_climber_result (or "
                "tendrilsim.load, which reads every kind)"
            )
        if summary.get("kind") == "robot":
            raise InputError(
                f"{d}: a robot result, not a tendril's: `tendrilsim render` draws it, "
                "`tendrilsim view` shows it; in Python, tendrilsim.robot.load_robot_result (or "
                "tendrilsim.load, which reads every kind)"
            )
        data = _read_arrays(npz)
    finally:
        if lock is not None:
            lock.__exit__(None, None, None)
    version = int(data["format_version"])
    if version > FORMAT_VERSION:
        raise InputError(
            f"{d}: result format version {version} is newer than this tendrilsim reads "
            f"({FORMAT_VERSION}); upgrade tendrilsim"
        )
    needed = ("search_law", "growth") if version >= 2 else ("search_params",)
    missing = [k for k in needed if k not in data]
    if missing:
        raise InputError(
            f"{npz}: not a complete tendrilsim result (missing arrays: {', '.join(missing)})"
        )
    if summary["outcome"] not in OUTCOMES:
        raise InputError(
            f"{js}: unknown outcome {summary['outcome']!r} (known: {', '.join(OUTCOMES)})"
        )
    _join_summary(summary, data, str(js))
    fin: Any = summary.get("final")
    n = data["curvature"].shape[0]
    ok = isinstance(fin, dict)
    try:
        ok = ok and all(len(fin[k]) == n for k in ("curvature", "phi", "length"))
        ok = ok and np.asarray(fin["base_transform"], dtype=np.float64).shape == (4, 4)
    except (KeyError, TypeError, ValueError):
        ok = False
    if not ok:
        raise InputError(
            f"{js}: 'final' must hold base_transform (4 x 4) and curvature, phi, length of the "
            f"{n} sections (damaged, or not a tendrilsim result)"
        )
    events = Events(
        data["event_time"],
        data["event_kind"],
        data["event_section"],
        data["event_point"],
        data["event_support"],
    )
    fc = data["fc"]
    try:
        if version >= 2:
            search = SearchLaw.from_dict(json.loads(str(data["search_law"])))
            growth = Growth.from_dict(json.loads(str(data["growth"])))
        else:
            search, growth = _search_v1(data["search_params"], data["section_length"])
    except (KeyError, ValueError, InputError) as exc:
        raise InputError(f"{d}: unreadable circumnutation law ({exc})") from None
    return Result(
        time=data["time"],
        phase=data["phase"],
        base_transform=data["base_transform"],
        fc_length=data["fc_length"],
        stem_position=data["stem_position"],
        tip_position=data["tip_position"],
        section_length=data["section_length"],
        curvature=data["curvature"],
        phi=data["phi"],
        bend_start=data["bend_start"],
        bend_end=data["bend_end"],
        final_clearance=data["final_clearance"],
        events=events,
        summary=summary,
        search=search,
        growth=growth,
        search_end=float(data["search_end"]),
        base_after_search=data["base_after_search"],
        fc_sections=int(fc[0]),
        fc_start=float(fc[1]),
        fc_end=float(fc[2]),
        fc_pull=float(fc[3]),
        fc_direction=np.asarray(fc[4:7], dtype=np.float64),
    )


def _search_v1(
    p: NDArray[np.float64], section_length: NDArray[np.float64]
) -> tuple[SearchLaw, Growth]:
    """The law and growth of a format-1 ``search_params`` array (see the module documentation)."""
    law_cls = Cone3D if p[0] == 0.0 else Sweep2D
    law = law_cls(
        period=float(p[3]), cone_angle=float(p[1]), cone_growth=float(p[2]),
        start_azimuth=float(p[4]), direction=float(p[5]),
    )  # fmt: skip
    if p.shape[0] > 8:
        return law, Growth(float(p[6]), float(p[7]), float(p[8]))
    length = float(np.sum(section_length))
    return law, Growth(0.0, length, length)
