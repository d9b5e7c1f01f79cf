"""The scenarios of a sweep, by index: full factorial (grid), zipped, random or Latin hypercube.

Scenario ``i`` is a pure function of the sweep and ``i``, so that any range of indices can be
made on its own (the engine sends ranges to the workers, and a resumed sweep makes only the
missing ones). Grid order is C order over the axes as listed: the last axis varies fastest.
Random, Latin-hypercube and Sobol' designs are seeded; their values are drawn once for the whole
design (:func:`unit_samples`: numpy's generator and :mod:`scipy.stats.qmc`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.sweep._spec import Axis, FieldPath, Sweep

__all__ = ["Design", "Row", "unit_samples"]


def unit_samples(method: str, n: int, d: int, seed: int | None) -> NDArray[np.float64]:
    """``n`` points of the unit cube ``[0, 1)^d`` from a seeded generator, shape (n, d).

    ``"random"``: independent uniform draws (``numpy.random.default_rng(seed)``); ``"lhs"``: a
    Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube`: on every axis each of the ``n``
    equal strata holds one point); ``"sobol"``: a scrambled Sobol' sequence
    (:class:`scipy.stats.qmc.Sobol`; its balance holds for ``n`` a power of two). The same
    seed gives the same points on every run.
    """
    import warnings

    from scipy.stats import qmc

    rng = np.random.default_rng(seed)
    if method == "random":
        return rng.random((n, d))
    if method == "lhs":
        return np.asarray(qmc.LatinHypercube(d=d, rng=rng).random(n), dtype=np.float64)
    if method == "sobol":
        with warnings.catch_warnings():  # n not a power of two: scipy warns of the balance
            warnings.simplefilter("ignore", UserWarning)
            return np.asarray(qmc.Sobol(d=d, scramble=True, rng=rng).random(n), dtype=np.float64)
    raise ValueError(f"unknown sampling method {method!r}")


@dataclass(frozen=True)
class Row:
    """One scenario of a sweep.

    Attributes
    ----------
    index : int
        The scenario index (0 .. len(sweep) - 1).
    columns : dict
        Axis column -> value in SI (what the table stores).
    overrides : list of (path, value)
        Scenario fields and their values as the scenario file takes them; a derived field whose
        expression fails has the error message instead of a path (``(None, message)``).
    """

    index: int
    columns: dict[str, Any]
    overrides: list[tuple[FieldPath | None, Any]]


class Design:
    """The rows of a sweep, made on demand."""

    def __init__(self, sweep: Sweep) -> None:
        self.sweep = sweep

    def __len__(self) -> int:
        return self.sweep.count

    @cached_property
    def _unit_samples(self) -> NDArray[np.float64]:
        """(count, axes) numbers in [0, 1) of a random, Latin-hypercube or Sobol design."""
        sw = self.sweep
        return unit_samples(sw.method, sw.count, len(sw.axes), sw.seed)

    def _sampled(self, axis: Axis, u: float) -> tuple[Any, Any]:
        """(SI value, value as written) at the unit sample ``u`` of a sampled axis."""
        if axis.bounds is None:  # values = [...]: uniform choice
            k = min(int(u * len(axis.values)), len(axis.values) - 1)
            return axis.si[k], axis.values[k]
        lo, hi = axis.bounds
        if axis.kind == "integer":
            lo_i, hi_i = math.ceil(lo), math.floor(hi)
            k = min(lo_i + int(u * (hi_i - lo_i + 1)), hi_i)
            return k, k
        if u >= 1.0:  # the upper end (an optimiser's bound), exactly
            return hi, axis.written(hi)
        x = math.exp(math.log(lo) + u * math.log(hi / lo)) if axis.log else lo + u * (hi - lo)
        return x, axis.written(x)

    def row(self, i: int) -> Row:
        """Scenario ``i``."""
        sw = self.sweep
        if not 0 <= i < sw.count:
            raise IndexError(f"scenario {i} is not in 0..{sw.count - 1}")
        if sw.method == "grid":
            if sw.zip:
                picks = [i] * len(sw.axes)
            else:
                picks, rest = [], i
                for n in reversed(sw.shape):
                    rest, k = divmod(rest, n)
                    picks.append(k)
                picks.reverse()
            chosen = [(a.si[k], a.values[k]) for a, k in zip(sw.axes, picks, strict=True)]
        else:
            return self.row_at(i, self._unit_samples[i])
        return self._row(i, chosen)

    def row_at(self, index: int, u: Any) -> Row:
        """The row at the point ``u`` of the unit cube (one number in [0, 1] per axis, in the
        axes' order; 1 is the upper end): what an optimiser working in the unit cube asks."""
        sw = self.sweep
        if len(u) != len(sw.axes):
            raise ValueError(f"{len(u)} coordinates for {len(sw.axes)} axes")
        chosen = [self._sampled(a, min(max(float(u[j]), 0.0), 1.0)) for j, a in enumerate(sw.axes)]
        return self._row(index, chosen)

    def _row(self, i: int, chosen: list[tuple[Any, Any]]) -> Row:
        sw = self.sweep
        columns: dict[str, Any] = {}
        overrides: list[tuple[FieldPath | None, Any]] = []
        named: dict[str, float] = {}
        for a, (si, written) in zip(sw.axes, chosen, strict=True):
            columns[a.column] = si
            if a.field is not None:
                overrides.append((a.field, written))
            if a.name is not None and a.kind != "categorical":
                named[a.name] = float(si)
        for d in sw.derived:
            try:
                overrides.append((d.field, d.written(d.expression(named))))
            except ValueError as exc:
                overrides.append((None, f"{d.label.split(': ', 1)[-1]}: {exc}"))
        return Row(index=i, columns=columns, overrides=overrides)

    def rows(self, start: int, stop: int) -> list[Row]:
        """Scenarios ``start .. stop - 1``."""
        return [self.row(i) for i in range(start, stop)]
