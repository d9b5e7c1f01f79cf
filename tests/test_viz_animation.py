"""Animations: the whole run, frames that change with the phase, MP4 and GIF through ffmpeg."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.result import Result

pytest.importorskip("matplotlib")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")

from tendrilsim import viz  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SIZE = (320, 240)


@pytest.fixture(scope="module")
def case1() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))


def _read(path: Path) -> tuple[list[np.ndarray], tuple[int, int]]:
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(h, w, 3) for f in gen]
    return frames, (w, h)


def test_mp4_has_the_frames_and_they_change(case1: Result, tmp_path: Path):
    calls: list[tuple[int, int]] = []
    out = viz.animate(
        case1, tmp_path / "run.mp4", fps=10, duration=1.0, size=SIZE, dpi=40,
        progress=lambda i, n: calls.append((i, n)),
    )  # fmt: skip
    assert out == tmp_path / "run.mp4" and out.stat().st_size > 1000
    assert calls == [(i, 10) for i in range(1, 11)]
    assert not list(tmp_path.glob(".*partial*"))
    frames, size = _read(out)
    assert size == SIZE and len(frames) == 10
    first, last = frames[0].astype(float), frames[-1].astype(float)
    assert np.mean(np.abs(first - last)) > 1.0  # search vs the end of the free coiling


def test_gif(case1: Result, tmp_path: Path):
    from PIL import Image

    out = viz.animate(case1, tmp_path / "run.gif", fps=5, duration=1.0, size=(161, 121), dpi=30)
    assert out.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    with Image.open(out) as im:
        assert im.n_frames == 5
        assert im.size == (162, 122)  # rounded up to even sizes


@pytest.mark.parametrize(
    ("name", "kw", "match"),
    [
        ("a.avi", {}, r"\.mp4 or \.gif"),
        ("a.mp4", {"fps": 0}, "fps must be > 0"),
        ("a.mp4", {"duration": -1.0}, "duration must be > 0"),
    ],
)
def test_bad_arguments(case1: Result, tmp_path: Path, name: str, kw: dict, match: str):
    with pytest.raises(ValueError, match=match):
        viz.animate(case1, tmp_path / name, **kw)
    assert not (tmp_path / name).exists()
