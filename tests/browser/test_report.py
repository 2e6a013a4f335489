"""report.html in headless Chromium (Debian's `chromium`, driven by Playwright over CDP;
Playwright's own browser downloads are never used).

One run of examples/small.toml writes the report; the page must draw every figure with no
console error and no network request, show as many front points as pareto.csv has rows, show
a front design's variables on hover and on click with its Bode plot, and leave screenshots in
target/report-screenshots/ for a person to look at. A small search's report must do the same
and show its history.
"""

from __future__ import annotations

import csv
import json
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


# 96 evaluations of three variables (two continuous) in two modes, with the nonlinear
# bandwidth searches (the default): three bandwidths per mode to mark on the Bode plot.
SEARCH = """[grid]
name = "browser-search"
description = "a small search for the browser test"
[search]
method = "nsga2"
population = 16
generations = 6
seed = 4
[simulation]
modes = ["active-active", "active-damped"]
[design]
lead_mm = { min = 1.0, max = 3.0 }
gear_ratio = { min = 1.5, max = 3.0 }
lever_mm = { start = 20, stop = 30, step = 2.5 }
"""


@pytest.fixture(scope="module")
def search_dir(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    base = tmp_path_factory.mktemp("search")
    (base / "s.toml").write_text(SEARCH)
    out = base / "out"
    subprocess.run([_bin(), "s.toml", "--out", str(out), "--quiet"], cwd=base, check=True)
    assert (out / "report.html").is_file()
    return out


@pytest.fixture(scope="module")
def browser():
    # One Playwright and one Chromium for the module (Playwright's sync API cannot run two at
    # once); Chromium gets a fresh temporary profile (its --user-data-dir) and its own
    # --headless; the other flags are the ones that work on this machine.
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=_chromium(),
            headless=True,
            args=[f for f in FLAGS if f != "--headless"],
        )
        yield b
        b.close()


def _open(browser, report: pathlib.Path):
    """A fresh context showing `report`: (page, requests, console errors)."""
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
    page.goto(report.as_uri())
    page.wait_for_function("window.mehaReady === true", timeout=60_000)
    return context, (page, requests, errors)


@pytest.fixture(scope="module")
def page_session(browser, run_dir: pathlib.Path):
    context, session = _open(browser, run_dir / "report.html")
    yield session
    context.close()


@pytest.fixture(scope="module")
def search_session(browser, search_dir: pathlib.Path):
    context, session = _open(browser, search_dir / "report.html")
    yield session
    context.close()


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


def _front_point(page, plot: str, uid: str) -> dict:
    """Screen position of the point of trace `uid` in `plot` farthest from its neighbours."""
    return page.evaluate(
        """([plot, uid]) => {
        const g = Array.from(document.querySelectorAll('#' + plot + ' .scatterlayer .trace'))
            .find(t => t.__data__ && t.__data__[0].trace.uid === uid);
        const c = Array.from(g.querySelectorAll('path.point')).map(p => {
            const r = p.getBoundingClientRect();
            return {x: r.x + r.width / 2, y: r.y + r.height / 2};
        });
        let best = 0, gap = -1;
        c.forEach((p, i) => {
            const d = Math.min(...c.filter((_, j) => j !== i).map(q => Math.hypot(p.x - q.x, p.y - q.y)), 1e9);
            if (d > gap) { gap = d; best = i; }
        });
        return {k: best, x: c[best].x, y: c[best].y, gap: gap, n: c.length};
    }""",
        [plot, uid],
    )


def _bode_traces(page) -> dict:
    """What the Bode plot draws: its curves per panel and its bandwidth markers."""
    return page.evaluate(
        """() => {
        const el = document.getElementById('bode-plot');
        if (!el || !el.data || el.style.display === 'none') return null;
        const lines = el.data.filter(t => t.mode === 'lines' && t.legendgroup && !t.legendgroup.startsWith('−'));
        return {
            gain: el.data.filter(t => t.yaxis === 'y' && t.x.length > 2).length,
            phase: el.data.filter(t => t.yaxis === 'y2' && t.x.length > 2).length,
            marks: el.data.filter(t => t.mode === 'markers').map(t => t.x[0]),
            xtype: el.layout.xaxis.type,
            titles: [el.layout.yaxis.title.text, el.layout.yaxis2.title.text, el.layout.xaxis.title.text],
            drawn: el.querySelectorAll('.main-svg').length,
        };
    }"""
    )


def _assert_bode(page, row: dict[str, str], modes: list[str]) -> None:
    b = _bode_traces(page)
    assert b is not None, "no Bode plot shown"
    assert b["drawn"] > 0
    # One gain and one phase curve per mode (plus the −3 dB / −45° lines), log frequency,
    # units on the axes.
    assert b["gain"] >= len(modes) and b["phase"] >= len(modes), b
    assert b["xtype"] == "log"
    assert b["titles"] == ["gain (dB)", "phase (°)", "frequency (Hz)"], b
    # The row's bandwidths are marked (each on both panels), at their values.
    want = sorted(
        float(row[f"{m}_{c}"])
        for m in modes
        for c in ["bandwidth_linear_hz", "bandwidth_small_signal_hz", "bandwidth_large_signal_hz"]
        if row.get(f"{m}_{c}")
    )
    assert want, "the row has no bandwidth"
    got = sorted(b["marks"])
    assert len(got) == 2 * len(want), (got, want)
    for w, g in zip(want, got[::2]):
        # The page carries 4 significant digits.
        assert abs(g - w) <= 1e-3 * w, (g, w)


def test_grid_click_shows_a_bode_plot(page_session, run_dir):
    page, _, errors = page_session
    rows = _pareto(run_dir)
    page.locator("#front-plot").scroll_into_view_if_needed()
    box = _front_point(page, "front-plot", "front")
    page.mouse.click(box["x"], box["y"])
    row = rows[box["k"]]
    page.wait_for_function("(i) => window.mehaSelected === i", arg=int(row["index"]), timeout=10_000)
    page.wait_for_timeout(300)
    _assert_bode(page, row, ["active_damped", "active_active"])
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.locator("#bode-plot").scroll_into_view_if_needed()
    page.locator("#bode-plot").screenshot(path=str(SHOTS / "bode-grid.png"))
    assert errors == [], errors


def test_search_report_draws_its_history_without_errors_or_network(search_session, search_dir):
    page, requests, errors = search_session
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "search-full.png"), full_page=True)
    for fig in ["front-plot", "history-plot", "generations-plot", "parcoords-plot", "sensitivity-plot", "trace-plot"]:
        assert page.locator(f"#{fig} .main-svg").count() > 0, f"{fig} was not drawn"
    # The history: one point per generation (the hypervolume trace's markers).
    summary = json.loads((search_dir / "summary.json").read_text())
    gens = len(summary["search"]["history"])
    drawn = page.evaluate(
        "() => document.getElementById('history-plot').data[0].x.length"
    )
    assert drawn == gens == 6
    page.locator("#history").scroll_into_view_if_needed()
    page.wait_for_timeout(200)
    page.locator("#history-plot").screenshot(path=str(SHOTS / "search-history.png"))
    page.locator("#generations-plot").screenshot(path=str(SHOTS / "search-generations.png"))
    assert errors == [], errors
    assert [u for u in requests if not u.startswith("file://")] == []
    assert len(requests) == 1, requests


def test_search_click_shows_variables_and_a_bode_plot(search_session, search_dir):
    page, _, errors = search_session
    rows = _pareto(search_dir)
    assert page.evaluate(
        """() => Array.from(document.querySelectorAll('#front-plot .scatterlayer .trace'))
            .find(t => t.__data__ && t.__data__[0].trace.uid === 'front')
            .querySelectorAll('path.point').length"""
    ) == len(rows) > 0
    page.locator("#front-plot").scroll_into_view_if_needed()
    box = _front_point(page, "front-plot", "front")
    page.mouse.click(box["x"], box["y"])
    row = rows[box["k"]]
    page.wait_for_function("(i) => window.mehaSelected === i", arg=int(row["index"]), timeout=10_000)
    details = page.locator("#details").inner_text()
    assert f"Front design {row['index']}" in details
    # Continuous variables: the page shows 5 significant digits.
    for key in ["lead_mm", "gear_ratio", "lever_mm"]:
        v = float(row[key])
        assert f"{float(f'{v:.5g}'):g}" in details, (key, details)
    page.wait_for_timeout(300)
    _assert_bode(page, row, ["active_damped", "active_active"])
    page.locator("#details-section").scroll_into_view_if_needed()
    page.wait_for_timeout(200)
    page.screenshot(path=str(SHOTS / "search-details.png"))
    page.locator("#bode-plot").scroll_into_view_if_needed()
    page.locator("#bode-plot").screenshot(path=str(SHOTS / "bode-search.png"))
    assert errors == [], errors
