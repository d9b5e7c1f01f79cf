"""The body check's culled distance (blocks, sub-blocks, candidate blocks) against every chord."""

from __future__ import annotations

import numpy as np
import pytest

from tendrilsim.behaviour._body import (
    BLOCK,
    _distance,
    _seg_seg_rows,
    body_add,
    body_reset,
    new_body,
)


@pytest.mark.parametrize("seed", range(3))
def test_culled_body_distance_is_the_nearest_chords(seed: int) -> None:
    # reference: the smallest distance over every chord 0 .. last - 1, capped at cap (brute force)
    rng = np.random.default_rng(seed)
    for _ in range(40):
        n = int(rng.integers(3, 400))
        P, S, cnt, dev = new_body(n)
        pts = np.cumsum(rng.normal(size=(n + 2, 3)) * 1e-3, axis=0)
        body_reset(P, S, cnt, dev, pts[0], pts[1], 1e-3)
        s = 1e-3
        for k in range(2, int(rng.integers(3, n + 2))):
            s += float(np.linalg.norm(pts[k] - pts[k - 1]))
            body_add(P, S, cnt, dev, pts[k], s)
        c = int(cnt[0])
        last = int(rng.integers(1, c))
        for _ in range(5):
            e0, e1 = rng.normal(size=3) * 5e-3, rng.normal(size=3) * 5e-3
            cap = float(rng.uniform(1e-4, 2e-2))
            ref = [_seg_seg_rows(e0, e1, P, i, i + 1) for i in range(last)]
            i0 = int(np.argmin(ref))
            want = (ref[i0], i0) if ref[i0] < cap else (cap, -1)
            nblk = (last + BLOCK - 1) // BLOCK
            cand = np.arange(dev.shape[0], dtype=np.int64)
            lb = np.empty(dev.shape[0])
            got = _distance(e0, e1, P, c, dev, last, cap, lb, cand, nblk, 1e-15)
            assert got == want


def test_last_chord_by_bisection_is_the_linear_scans() -> None:
    # reference: the scan from the last node back (the largest k with s_start - S[k] >= min_sep)
    from tendrilsim.behaviour._body import _last_chord

    rng = np.random.default_rng(11)
    for _ in range(300):
        cnt = int(rng.integers(1, 60))
        S = np.cumsum(rng.uniform(1e-4, 1e-3, size=cnt))
        s_start = float(S[-1] + rng.uniform(0.0, 5e-3))
        min_sep = float(rng.uniform(0.0, 2e-2))
        k = cnt - 1
        while k > 0 and s_start - S[k] < min_sep:
            k -= 1
        assert _last_chord(S, cnt, s_start, min_sep) == k
