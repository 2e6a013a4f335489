"""report.html in headless Chromium (Debian's `chromium`, driven by Playwright over CDP;
Playwright's own browser downloads are never used).

One run of examples/small.toml writes the report; the page must draw every figure with no
console error and no network request, show as many front points as pareto.csv has rows, show
a front design's variables on hover and on click, and leave screenshots in
target/report-screenshots/ for a person to look at.
"""

from __future__ import annotations

import csv
import os
import pathlib
import shutil
import subprocess

import pytest

playwright = pytest.importorskip("playwright.sync_api")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHOTS = ROOT / "target" / "report-screenshots"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _bin() -> str:
    b = os.environ.get("MEHA_EXPLORE_BIN") or str(ROOT / "target" / "release" / "meha-explore")
    if not pathlib.Path(b).is_file():
        pytest.fail(f"no meha-explore binary at {b} (set MEHA_EXPLORE_BIN)")
    return b


def _chromium() -> str:
    c = shutil.which("chromium") or "/usr/bin/chromium"
    if not pathlib.Path(c).exists():
        pytest.fail("chromium is not installed (.ci/python.sh installs Debian's chromium)")
    return c


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("report") / "small"
    subprocess.run(
        [_bin(), "examples/small.toml", "--out", str(out), "--quiet", "--force"],
        cwd=ROOT,
        check=True,
    )
    assert (out / "report.html").is_file()
    return out


@pytest.fixture(scope="module")
def page_session(run_dir: pathlib.Path):
    # Playwright starts Chromium with a fresh temporary profile (its --user-data-dir) and
    # its own --headless; the other flags are the ones that work on this machine.
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=_chromium(),
            headless=True,
            args=[f for f in FLAGS if f != "--headless"],
        )
        context = browser.new_context(viewport={"width": 1300, "height": 900})
        requests: list[str] = []
        errors: list[str] = []

        # Record every request; let only the report file itself through.
        def route(r):
            requests.append(r.request.url)
            if r.request.url.startswith("file://"):
                r.continue_()
            else:
                r.abort()

        context.route("**/*", route)
        page = context.new_page()
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url}"))
        page.goto((run_dir / "report.html").as_uri())
        page.wait_for_function("window.mehaReady === true", timeout=60_000)
        yield page, requests, errors
        context.close()
        browser.close()


def _pareto(run_dir: pathlib.Path) -> list[dict[str, str]]:
    with open(run_dir / "pareto.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_plots_draw_without_errors_or_network(page_session, run_dir):
    page, requests, errors = page_session
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "report-full.png"), full_page=True)
    for fig in ["front-plot", "parcoords-plot", "failures-plot", "bites-plot", "sensitivity-plot", "trace-plot"]:
        # plotly adds its .main-svg to every drawn figure.
        n = page.locator(f"#{fig} .main-svg").count()
        assert n > 0, f"{fig} was not drawn"
    assert errors == [], errors
    # The only request is the file itself: no CDN, no font, no tile.
    assert [u for u in requests if not u.startswith("file://")] == []
    assert len(requests) == 1, requests


def test_front_shows_every_pareto_row(page_session, run_dir):
    page, _, _ = page_session
    rows = _pareto(run_dir)
    drawn = page.evaluate(
        """() => {
        const g = Array.from(document.querySelectorAll('#front-plot .scatterlayer .trace'))
            .find(t => t.__data__ && t.__data__[0].trace.uid === 'front');
        return g ? g.querySelectorAll('path.point').length : -1;
    }"""
    )
    assert drawn == len(rows) > 0
    assert page.locator("#front-table tbody tr").count() == len(rows)


def test_hover_and_click_show_the_design_variables(page_session, run_dir):
    page, _, errors = page_session
    rows = _pareto(run_dir)
    page.locator("#front-plot").scroll_into_view_if_needed()
    # The front point farthest from its neighbours on screen (two front designs a pixel
    # apart share one hover spot; plotly then labels either).
    box = page.evaluate(
        """() => {
        const g = Array.from(document.querySelectorAll('#front-plot .scatterlayer .trace'))
            .find(t => t.__data__ && t.__data__[0].trace.uid === 'front');
        const c = Array.from(g.querySelectorAll('path.point')).map(p => {
            const r = p.getBoundingClientRect();
            return {x: r.x + r.width / 2, y: r.y + r.height / 2};
        });
        let best = 0, gap = -1;
        c.forEach((p, i) => {
            const d = Math.min(...c.filter((_, j) => j !== i).map(q => Math.hypot(p.x - q.x, p.y - q.y)), 1e9);
            if (d > gap) { gap = d; best = i; }
        });
        return {k: best, x: c[best].x, y: c[best].y, gap: gap};
    }"""
    )
    k = box["k"]
    assert box["gap"] > 12, box
    page.mouse.move(box["x"], box["y"])
    hover = page.locator("#front-plot .hoverlayer .hovertext")
    hover.first.wait_for(timeout=10_000)
    texts = [t or "" for t in hover.all_text_contents()]
    text = next((t for t in texts if "front design" in t), texts[0])
    row = rows[k]
    assert f"front design {row['index']}" in text, text
    # Each design variable with its value (4 significant digits, the hover's format).
    for key, label in [("lead_mm", "lead"), ("gear_ratio", "gear ratio"), ("lever_mm", "lever")]:
        v = float(row[key])
        assert f"{label} = {float(f'{v:.4g}'):g}" in text, (key, text)
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.locator("#front-plot").screenshot(path=str(SHOTS / "front-hover.png"))

    page.mouse.click(box["x"], box["y"])
    page.wait_for_function(
        "(i) => window.mehaSelected === i", arg=int(row["index"]), timeout=10_000
    )
    details = page.locator("#details").inner_text()
    assert f"Front design {row['index']}" in details
    for key in ["lead_mm", "input_piston_mm", "output_piston_mm", "shaft_mm", "lever_mm"]:
        assert f"{float(row[key]):g}" in details, (key, details)
    page.locator("#details-section").scroll_into_view_if_needed()
    page.wait_for_timeout(300)
    page.screenshot(path=str(SHOTS / "details.png"))
    assert errors == [], errors
