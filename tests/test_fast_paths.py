"""The fast paths of the public step give the general paths' results and raise their errors.

``chain_frames`` and ``<shape>.clearance`` use float64 arrays as they are (any strides) and fuse
their checks into the compiled kernels; anything else, or any input that fails a fused check,
goes through the general checks (:mod:`tendrilsim._validation`). The references here are the
general path itself (contiguous copies, the NumPy checks) and hand-made invalid inputs.
"""

from __future__ import annotations

import numpy as np
import pytest

from tendrilsim._validation import check_transform, is_rigid_transform
from tendrilsim.geometry import Cylinder, Plane, Sphere
from tendrilsim.kinematics import chain_frames, section_transform

MM = 1e-3


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def _pose(rng: np.random.Generator) -> np.ndarray:
    B = np.eye(4)
    B[:3, :3] = _rotation(rng)
    B[:3, 3] = rng.normal(size=3) * 10 * MM
    return B


def _chain(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    k = rng.normal(0.0, 300.0, n) * (rng.random(n) < 0.6)
    length = rng.random(n) * MM
    phi = rng.normal(0.0, 2.0, n)
    return k, length, phi


# --------------------------------------------------------------------------------------------------
# chain_frames


def test_strided_inputs_equal_contiguous(rng: np.random.Generator) -> None:
    k, length, phi = _chain(rng, 60)
    B = _pose(rng)
    block = np.stack([k, length, phi], axis=1)  # columns: strided views
    Bs = np.zeros((8, 8))
    Bs[::2, ::2] = B  # a strided base
    got = chain_frames(block[:, 0], block[:, 1], block[:, 2], base=Bs[::2, ::2])
    ref = chain_frames(k.copy(), length.copy(), phi.copy(), base=B.copy())
    assert np.array_equal(got, ref)
    # reference independent of the kernel: the product of the section transforms
    F = B.copy()
    for i in range(k.size):
        F = F @ section_transform(k[i], length[i], phi[i])
    assert np.allclose(got[-1], F, atol=1e-12)


def test_fast_and_general_paths_agree(rng: np.random.Generator) -> None:
    k, length, phi = _chain(rng, 40)
    B = _pose(rng)
    fast = chain_frames(k, length, phi, base=B)
    general = chain_frames(k.tolist(), length.tolist(), phi.tolist(), base=B.tolist())
    assert np.array_equal(fast, general)
    out = np.empty_like(fast)
    assert chain_frames(k, length, phi, base=B, out=out) is out
    assert np.array_equal(out, fast)


def test_equal_runs_of_sections(rng: np.random.Generator) -> None:
    """The kernel reuses the trigonometry of equal (k, l) and equal phi: same result as fresh."""
    n = 30
    k = np.full(n, 120.0)
    length = np.full(n, 0.5 * MM)
    phi = np.repeat([0.0, 0.4, -1.3], 10)
    got = chain_frames(k, length, phi)
    F = np.eye(4)
    for i in range(n):
        F = F @ section_transform(k[i], length[i], phi[i])
        assert np.allclose(got[i + 1], F, atol=1e-14)


@pytest.mark.parametrize(
    ("which", "value", "match"),
    [
        ("k", np.nan, "curvature must be finite"),
        ("l", np.inf, "length must be finite"),
        ("l", -1e-3, "length must be >= 0"),
        ("phi", np.nan, "phi must be finite"),
    ],
)
def test_fast_path_bad_values_raise_general_errors(
    rng: np.random.Generator, which: str, value: float, match: str
) -> None:
    k, length, phi = _chain(rng, 20)
    arrays = {"k": k, "l": length, "phi": phi}
    arrays[which][7] = value
    with pytest.raises(ValueError, match=match):
        chain_frames(k, length, phi)


def test_fast_path_bad_shapes_and_base_raise_general_errors(rng: np.random.Generator) -> None:
    k, length, phi = _chain(rng, 5)
    with pytest.raises(ValueError, match="broadcast"):
        chain_frames(k, length[:4], phi)
    B = np.eye(4)
    B[0, 0] = 1.1
    with pytest.raises(ValueError, match="orthonormal"):
        chain_frames(k, length, phi, base=B)
    B = np.eye(4)
    B[3, 0] = 1e-3
    with pytest.raises(ValueError, match="last row"):
        chain_frames(k, length, phi, base=B)
    with pytest.raises(ValueError, match=r"shape \(4, 4\)"):
        chain_frames(k, length, phi, base=np.eye(3))
    B = np.eye(4)
    B[1, 3] = np.nan
    with pytest.raises(ValueError, match="base must be finite"):
        chain_frames(k, length, phi, base=B)
    with pytest.raises(ValueError, match="out must be"):
        chain_frames(k, length, phi, out=np.empty((5, 4, 4)))


def test_is_rigid_transform_matches_check_transform(rng: np.random.Generator) -> None:
    """The fused check accepts exactly what the NumPy checks accept (away from the tolerance)."""
    for trial in range(300):
        A = _pose(rng)
        kind = trial % 5
        if kind == 1:
            A[rng.integers(3), rng.integers(3)] += rng.choice([-1.0, 1.0]) * 1e-6
        elif kind == 2:
            A[:3, 0] = -A[:3, 0]  # a reflection: determinant -1
        elif kind == 3:
            A[3, rng.integers(4)] += 1e-7
        elif kind == 4:
            A[:3, :3] += rng.normal(size=(3, 3)) * 1e-12  # within tolerance
        try:
            check_transform(A.tolist(), "A")  # the general path (a list is not an array)
            ok = True
        except ValueError:
            ok = False
        assert is_rigid_transform(A, 1e-9) == ok, (trial, A)


# --------------------------------------------------------------------------------------------------
# clearance


SHAPES = [
    Cylinder([10 * MM, 10 * MM, 0.0], [0.0, 0.0, 1.0], 1 * MM, length=20 * MM),
    Sphere([1 * MM, 2 * MM, 3 * MM], 2 * MM),
    Plane([0.0, 0.0, 1 * MM], [0.2, 0.1, 1.0]),
]


@pytest.mark.parametrize("shape", SHAPES, ids=["cylinder", "sphere", "plane"])
def test_clearance_of_frame_views(rng: np.random.Generator, shape: object) -> None:
    k, length, phi = _chain(rng, 50)
    F = chain_frames(k * 0.2, length * 20, phi, base=_pose(rng))
    a, b = F[:-1, :3, 3], F[1:, :3, 3]
    assert not a.flags.c_contiguous
    got = shape.clearance(a, b)  # type: ignore[attr-defined]
    ref = shape.clearance(a.tolist(), b.tolist())  # type: ignore[attr-defined]
    assert np.array_equal(got, ref)
    # one segment at a time: the same numbers
    one = [shape.clearance(a[i], b[i])[0] for i in range(a.shape[0])]  # type: ignore[attr-defined]
    assert np.array_equal(got, one)
    out = np.empty(a.shape[0])
    assert shape.clearance(a, b, out=out) is out  # type: ignore[attr-defined]
    assert np.array_equal(out, got)


@pytest.mark.parametrize("shape", SHAPES, ids=["cylinder", "sphere", "plane"])
def test_clearance_fast_path_errors(shape: object) -> None:
    F = chain_frames(np.full(6, 100.0), np.full(6, 1 * MM), np.zeros(6))
    F[3, 1, 3] = np.nan
    with pytest.raises(ValueError, match="p0 must be finite"):
        shape.clearance(F[3:, :3, 3], F[:-3, :3, 3])  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match="p1 must be finite"):
        shape.clearance(F[:3, :3, 3], F[3:6, :3, 3])  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match="p0 and p1"):
        shape.clearance(np.zeros((4, 3)), np.zeros((5, 3)))  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match=r"p0 must have shape \(n, 3\)"):
        shape.clearance(np.zeros((4, 4)), np.zeros((4, 4)))  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match="out must be"):
        shape.clearance(np.zeros((4, 3)), np.zeros((4, 3)), out=np.empty(3))  # type: ignore[attr-defined]


# --------------------------------------------------------------------------------------------------
# the samples of a run: tips_into against the state and the chain at each time


def _case1(**changes: dict[str, object]) -> object:
    import copy
    import tomllib
    from pathlib import Path

    from tendrilsim.scenario import scenario_from_dict

    case = Path(__file__).resolve().parents[1] / "examples" / "paper_case1_ideal.toml"
    d = copy.deepcopy(tomllib.loads(case.read_text()))
    for table, fields in changes.items():
        d.setdefault(table, {}).update(fields)
    return scenario_from_dict(d)


SAMPLED = {
    "case 1": {},
    "case 1, 700 sections": {"tendril": {"sections": 700}},
    "growing, 2d": {
        "tendril": {"growth_rate": "0.1 mm/s", "max_length": "60 mm", "sections": 150},
        "circumnutation": {"mode": "2d"},
    },
    "stepping": {"coiling": {"method": "stepping", "angle_step": "0.5 deg"}},
    "no free coiling": {"free_coiling": {"enabled": False}},
}


@pytest.mark.parametrize("name", list(SAMPLED))
def test_tips_are_the_chain_at_each_sample(name: str) -> None:
    """Reference: state_into then chain_frames_into on the whole chain, at every sample time,
    in any order of the times (the general path) and in order (the run's), to the last bit."""
    import tendrilsim
    from tendrilsim.kinematics._kernels import chain_frames_into
    from tendrilsim.trajectory import _state as K

    r = tendrilsim.simulate(_case1(**SAMPLED[name]))  # type: ignore[arg-type]
    n = r.n_sections
    times = np.concatenate([r.time, np.linspace(0.0, r.time[-1], 37)])  # and between samples
    N = times.shape[0]
    ref_tip = np.empty((N, 3))
    ref_base = np.empty((N, 4, 4))
    k, length, frames = np.empty(n), np.empty(n), np.empty((n + 1, 4, 4))
    fcv = r.fc_vector()
    law, growth = r.search.pack(), r.growth.pack()
    for j, t in enumerate(times):
        K.state_into(
            t, law, growth, r.search_end, r.base_after_search, r.curvature,
            r.section_length, r.bend_start, r.bend_end, fcv, ref_base[j], k, length,
        )  # fmt: skip
        chain_frames_into(k, length, r.phi, ref_base[j], frames)
        ref_tip[j] = frames[n, :3, 3]
    args = (law, growth, r.search_end, r.base_after_search, r.curvature, r.phi)
    more = (r.section_length, r.bend_start, r.bend_end, fcv)
    ordered = np.argsort(times, kind="stable")
    for f, order in (
        (K.tips_into, np.arange(N)),  # times out of order: the general path
        (K.tips_into, ordered),  # in order: the in-order path
        (K._tips_general, ordered),
        (K._tips_in_order, ordered),
    ):
        base, tip = np.empty((N, 4, 4)), np.empty((N, 3))
        f(times[order], *args, *more, base, tip)
        assert np.array_equal(tip, ref_tip[order]), name
        assert np.array_equal(base, ref_base[order]), name
    # the run's own samples went through the in-order path
    assert np.array_equal(r.tip_position, ref_tip[: r.time.shape[0]])


# --------------------------------------------------------------------------------------------------
# events kept as arrays


def test_events_are_a_sequence_of_event() -> None:
    import math

    from tendrilsim.result import Event, Events

    listed = [
        Event(0.0, "start"),
        Event(1.5, "contact", 7, (1e-3, 2e-3, 3e-3), 0),
        Event(2.0, "coil_contact", 8, (4e-3, 5e-3, 6e-3), 0),
        Event(9.0, "grasp", 99, (7e-3, 8e-3, 9e-3), 1),
    ]
    ev = Events.concat([Events.of(listed[:2]), Events.of(listed[2:])])
    assert len(ev) == 4
    assert list(ev)[1:] == listed[1:]  # Event is a frozen dataclass: compared field by field
    e0 = ev[0]  # its point is NaN, which equals nothing: compared apart
    assert (e0.time, e0.kind, e0.section, e0.support) == (0.0, "start", -1, -1)
    assert all(math.isnan(x) for x in e0.point)
    assert ev[-1] == listed[-1] and ev[1:3][0] == listed[1]
    dicts = ev.as_dicts()
    assert dicts[0] == {"time": 0.0, "kind": "start", "section": -1, "point": None, "support": -1}
    assert dicts[2] == {
        "time": 2.0, "kind": "coil_contact", "section": 8, "point": [4e-3, 5e-3, 6e-3],
        "support": 0,
    }  # fmt: skip
    assert all(isinstance(d["kind"], str) for d in dicts)
    assert math.isnan(ev.point[0, 0])
    with pytest.raises(ValueError, match="one entry per event"):
        Events([0.0, 1.0], ["a"], [0], [[0.0, 0.0, 0.0]], [0])
