"""The interactive viewer: one offline HTML file; in a real browser it draws and it moves.

The browser test needs Debian's chromium (``scripts/ci_browser_deps.sh`` installs it) and the
Python package ``playwright`` (driving that chromium, no downloaded browser); without them it is
skipped with the reason.
"""

from __future__ import annotations

import io
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.result import Result

pytest.importorskip("plotly")

from tendrilsim import viz

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CHROMIUM = next(
    (p for p in ("/usr/bin/chromium", shutil.which("chromium") or "") if p and Path(p).exists()),
    None,
)
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
]


@pytest.fixture(scope="module")
def case1() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))


@pytest.fixture(scope="module")
def page1(case1: Result, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return viz.write_viewer(case1, tmp_path_factory.mktemp("viewer") / "viewer.html", frames=40)


def test_self_contained_with_summary_and_frames(case1: Result, page1: Path):
    text = page1.read_text(encoding="utf-8")
    # plotly.js is inlined: no script is fetched from anywhere
    assert "plotly.js v" in text
    assert not re.search(r"<script[^>]+src=", text)
    assert not re.search(r"<link[^>]+href=", text)
    # the summary's numbers and the events are on the page
    s = case1.summary
    assert "grasped" in text and f"{s['coils']:.2f} turns" in text
    assert f"{s['free_coiling']['l0'] * 1e3:.2f}" in text
    assert "first touch, section 49" in text and "free coiling starts" in text
    # one slider step per frame: 40 evenly spaced plus the events' times
    m = re.search(r"const FRAMES = (\[.*?\]);", text)
    assert m is not None
    frames = json.loads(m.group(1))
    keys = {e.time for e in case1.events if e.kind != "coil_contact"}
    assert 40 <= len(frames) <= 40 + len(keys)
    assert frames[0][1] == 0 and frames[-1][1] == 3


def test_write_is_atomic(case1: Result, tmp_path: Path):
    out = viz.write_viewer(case1, tmp_path / "v.html", frames=5)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert out.is_file() and names == [".tendrilsim-manifest.json", "v.html"]


def _shot(page, selector: str) -> np.ndarray:
    from PIL import Image

    png = page.locator(selector).screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(float)


def test_in_a_real_browser(page1: Path):
    """No console error; the 3D canvas is not blank; moving the slider changes the picture."""
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (scripts/ci_browser_deps.sh installs it)")
    sync = pytest.importorskip(
        "playwright.sync_api", reason="the playwright Python package is not installed"
    )
    from matplotlib.colors import to_rgb

    from tendrilsim.viz import _style as C

    errors: list[str] = []
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 800})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page1.resolve().as_uri())
            page.wait_for_selector("#tendril-view .gl-container canvas", timeout=30_000)
            page.wait_for_function("window.tendrilViewer !== undefined", timeout=30_000)
            page.wait_for_timeout(800)
            before = _shot(page, "#tendril-view")
            clock0 = page.locator("#clock").text_content()
            # the canvas is not blank: the tendril's green and the support's wood are drawn
            green = np.linalg.norm(before - np.array(to_rgb(C.TENDRIL)) * 255, axis=2) < 40
            assert green.sum() > 100, "the tendril is not drawn"
            assert before.std() > 10
            # move the slider by clicking its rail at 70 %
            rail = page.locator(".slider-rail-rect").bounding_box()
            assert rail is not None
            page.mouse.click(rail["x"] + 0.7 * rail["width"], rail["y"] + rail["height"] / 2)
            page.wait_for_timeout(800)
            after = _shot(page, "#tendril-view")
            clock1 = page.locator("#clock").text_content()
        finally:
            browser.close()
    assert errors == []
    assert clock0 != clock1 and "coiling" in (clock1 or "")
    changed = np.linalg.norm(after - before, axis=2) > 30
    assert changed.mean() > 0.002, "moving the slider did not change the picture"


def _ready_ms(browser, page_path: Path, ready: str) -> float:
    """Milliseconds from navigation until ``ready`` (a JavaScript expression) is a number."""
    page = browser.new_page(viewport={"width": 1200, "height": 800})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.goto(page_path.resolve().as_uri(), wait_until="commit", timeout=180_000)
        probe = f"try {{ return typeof ({ready}) === 'number'; }} catch (e) {{ return false; }}"
        page.wait_for_function(f"() => {{ {probe} }}", timeout=180_000, polling=20)
        ms = float(page.evaluate(ready))
    finally:
        page.close()
    assert errors == []
    return ms


def test_the_case1_page_is_interactive_within_5_s(
    case1: Result, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Time from navigation until the page is interactive (its first picture drawn, every time
    step loaded, the slider wired: ``window.tendrilViewer.readyMs``), for the case 1 page with
    plotly.js inline and beside, against an empty plotly.js page measured in the same browser
    (its 3D canvas created): the baseline a viewer cannot beat. Where that baseline alone takes
    over 2 s the machine is too busy for a time to mean anything, and the test says so (skip,
    with the times measured)."""
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (scripts/ci_browser_deps.sh installs it)")
    sync = pytest.importorskip(
        "playwright.sync_api", reason="the playwright Python package is not installed"
    )
    import plotly.graph_objects as go

    inline = viz.write_viewer(case1, tmp_path / "inline" / "viewer.html")
    beside = viz.write_viewer(case1, tmp_path / "beside" / "viewer.html", plotly_js="beside")
    empty = tmp_path / "empty.html"
    go.Figure(go.Scatter3d(x=[0, 1], y=[0, 1], z=[0, 1])).write_html(empty, include_plotlyjs=True)
    empty.write_text(
        empty.read_text().replace(
            "</body>",
            "<script>requestAnimationFrame(function () { requestAnimationFrame(function () {"
            " window.emptyReady = performance.now(); }); });</script></body>",
        )
    )
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            _ready_ms(browser, empty, "window.emptyReady")  # warm the browser's caches once
            base = _ready_ms(browser, empty, "window.emptyReady")
            t_inline = _ready_ms(browser, inline, "window.tendrilViewer.readyMs")
            t_beside = _ready_ms(browser, beside, "window.tendrilViewer.readyMs")
        finally:
            browser.close()
    with capsys.disabled():
        print(
            f"\ncase 1 viewer interactive after {t_inline:.0f} ms (plotly.js inline), "
            f"{t_beside:.0f} ms (beside); an empty plotly page {base:.0f} ms"
        )
    if base > 2000.0:  # an empty plotly page alone takes > 2 s: the CPU is shared, not ours
        pytest.skip(
            f"machine too busy to time the viewer: an empty plotly page took {base:.0f} ms "
            f"(the case 1 page {t_inline:.0f} ms inline, {t_beside:.0f} ms beside)"
        )
    for t in (t_inline, t_beside):
        assert t < 5000.0, (t, base)
