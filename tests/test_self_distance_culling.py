"""The culled self-distance of a chain against every pair (the brute-force reference)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tendrilsim.geometry import chain_self_distance
from tendrilsim.geometry._self import _self_distance, _self_distance_brute


def _arc(P: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])


@pytest.mark.parametrize("seed", range(4))
def test_culled_self_distance_is_the_brute_force_one_on_random_chains(seed: int) -> None:
    # reference: every pair of chords, the original arithmetic (``_seg_seg``), first of the nearest
    rng = np.random.default_rng(seed)
    for _ in range(60):
        m = int(rng.integers(2, 300))
        P = np.cumsum(rng.normal(size=(m + 1, 3)) * rng.uniform(0.01, 1.0), axis=0)
        s = _arc(P)
        min_sep = float(rng.uniform(0.0, s[-1] / 2))
        reach = float(rng.uniform(0.01, 5.0))
        d, i, j = _self_distance(P, s, min_sep, reach)
        d0, i0, j0 = _self_distance_brute(P, s, min_sep, reach)
        assert (i, j) == (i0, j0)
        assert (math.isinf(d) and math.isinf(d0)) or d == pytest.approx(d0, abs=1e-12, rel=0)


@pytest.mark.parametrize("n", [40, 400, 1600])
def test_culled_self_distance_on_a_touching_helix(n: int) -> None:
    # a helix of radius R and pitch p: turns one pitch apart along its axis, so the nearest
    # chords more than half a turn apart are p apart, less the chords' sagitta (hand geometry)
    R, p = 1.75e-3, 1.5e-3
    th = np.linspace(0.0, 2 * math.pi * 2.3, n + 1)
    P = np.c_[R * np.cos(th), R * np.sin(th), p * th / (2 * math.pi)]
    s = _arc(P)
    reach = p + 4 * s[-1] / n
    d, i, j = _self_distance(P, s, math.pi * R, reach)
    d0, i0, j0 = _self_distance_brute(P, s, math.pi * R, reach)
    assert (i, j) == (i0, j0)
    assert d == pytest.approx(d0, abs=1e-12, rel=0)
    assert d == pytest.approx(p, rel=0.02)
    assert chain_self_distance(P, math.pi * R, reach)[0] == pytest.approx(d0, abs=1e-12, rel=0)


def test_culled_self_distance_beyond_reach_is_inf() -> None:
    # a straight line of 199 equal chords: the nearest chords at least 0.5 apart along it are
    # ceil(0.5 * 199) = 100 chords apart, 100 / 199 (hand), beyond a reach of 0.1
    P = np.c_[np.zeros(200), np.zeros(200), np.linspace(0.0, 1.0, 200)]
    assert _self_distance(P, _arc(P), 0.5, 0.1) == (math.inf, -1, -1)
    d, i, j = _self_distance(P, _arc(P), 0.5, 1.0)
    assert d == pytest.approx(100 / 199, abs=1e-12)
    assert (i, j) == _self_distance_brute(P, _arc(P), 0.5, 1.0)[1:]
