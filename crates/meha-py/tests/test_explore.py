"""`explore` equals the CLI's outputs on examples/small.toml; Grid; the GIL is released."""

from __future__ import annotations

import csv
import json
import pickle
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import meha

from conftest import EXAMPLES, run_cli

SMALL = EXAMPLES / "small.toml"


@pytest.fixture(scope="module")
def cli_out(cli: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cli") / "small"
    run_cli(cli, SMALL, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="module")
def result() -> meha.Exploration:
    return meha.explore(SMALL)


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_columns_equal_csv(cols: dict[str, np.ndarray], path: Path) -> None:
    header, rows = read_csv(path)
    assert list(cols) == header
    for j, name in enumerate(header):
        col = cols[name]
        assert len(col) == len(rows), name
        for i, row in enumerate(rows):
            text, value = row[j], col[i]
            if col.dtype.kind == "f":
                # Empty cell = NaN; otherwise the CLI prints the shortest round-trip text,
                # so float() recovers the same double exactly.
                if text == "":
                    assert np.isnan(value), (name, i)
                else:
                    assert float(text) == value, (name, i, text, value)
            elif col.dtype.kind == "i":
                assert int(text) == value, (name, i)
            else:
                assert text == value, (name, i)


def test_pareto_equals_cli_pareto_csv(result: meha.Exploration, cli_out: Path) -> None:
    assert_columns_equal_csv(result.pareto, cli_out / "pareto.csv")
    assert len(result.pareto["index"]) > 1


def test_designs_equal_cli_designs_csv(result: meha.Exploration, cli_out: Path) -> None:
    assert_columns_equal_csv(result.designs, cli_out / "designs.csv")
    assert result.designs["index"].tolist() == list(range(1024))


def test_summary_equals_cli_summary_but_timing(result: meha.Exploration, cli_out: Path) -> None:
    cli: dict[str, Any] = json.loads((cli_out / "summary.json").read_text())
    ours = dict(result.summary)
    for key in ("run", "files"):
        cli.pop(key)
        ours.pop(key)
    assert ours == cli
    assert result.summary["run"]["wall_time_s"] > 0


def test_front_is_non_dominated_and_complete(result: meha.Exploration) -> None:
    names = ["power_density_w_per_m3", "rms_error_deg"]
    ok = result.designs["status"] == "ok"
    pts = np.column_stack([result.designs[n][ok] for n in names])
    front = {tuple(p) for p in np.column_stack([result.pareto[n] for n in names])}
    for p in pts:
        dominated = np.any(
            (pts[:, 0] >= p[0]) & (pts[:, 1] <= p[1]) & ((pts[:, 0] > p[0]) | (pts[:, 1] < p[1]))
        )
        assert dominated != (tuple(p) in front)


def test_to_pandas_and_repr(result: meha.Exploration) -> None:
    assert repr(result).startswith("Exploration(grid='small', designs=1024 rows")
    df = result.to_pandas()
    assert list(df.columns) == list(result.designs)
    assert len(df) == 1024
    assert len(result.to_pandas("pareto")) == result.summary["pareto_size"]
    with pytest.raises(ValueError):
        result.to_pandas("nope")


def test_threads_do_not_change_the_result(result: meha.Exploration) -> None:
    one = meha.explore(SMALL, threads=1)
    for k, v in result.designs.items():
        assert np.array_equal(v, one.designs[k], equal_nan=v.dtype.kind == "f"), k


def test_grid_object_dict_and_pickle(result: meha.Exploration) -> None:
    g = meha.Grid(SMALL)
    assert len(g) == 1024 and g.name == "small"
    assert g.objectives == [("power_density_w_per_m3", "max"), ("rms_error_deg", "min")]
    assert g.columns == list(result.designs)
    assert g.prototype_index is not None
    assert result.designs["lever_mm"][g.prototype_index] == 23.33
    g2 = pickle.loads(pickle.dumps(g))
    assert len(g2) == len(g) and g2.text == g.text and g2.sha256 == g.sha256
    part, simulated = g.evaluate(100, 110)
    assert part["index"].tolist() == list(range(100, 110))
    assert 0 <= simulated <= 10
    grid_dict = {
        "grid": {"name": "mini"},
        "design": {"lever_mm": np.array([20.0, 23.33]), "lead_mm": [1, 1.5]},
    }
    mini = meha.explore(grid_dict)
    assert len(mini) == 4 and mini.summary["grid"]["name"] == "mini"
    # Axes are in the canonical (section, field) order whatever the dict order: lead_mm is
    # declared before lever_mm, so lever_mm varies fastest.
    np.testing.assert_array_equal(mini.designs["lever_mm"], [20.0, 23.33, 20.0, 23.33])
    np.testing.assert_array_equal(mini.designs["lead_mm"], [1.0, 1.0, 1.5, 1.5])
    assert meha.explore(meha.Grid(text=g.text, path="small.toml")).designs.keys() == result.designs.keys()


def test_bad_grids(tmp_path: Path) -> None:
    with pytest.raises(meha.ConfigError, match="cannot read"):
        meha.explore(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[design]\nlever_m = [20.0, 21.0]\n")
    with pytest.raises(meha.ConfigError, match="lever_m"):
        meha.explore(bad)
    with pytest.raises(meha.ConfigError):
        meha.explore({"design": {"lever_mm": {"start": 30.0, "stop": 20.0, "step": 1.0}}})
    with pytest.raises(meha.ConfigError, match="lead_mm"):
        meha.explore({"design": {"lead_mm": [-1.0, 1.0]}})
    with pytest.raises(meha.ConfigError, match="expected a number"):
        meha.explore({"design": {"lead_mm": [object()]}})
    with pytest.raises(TypeError):
        meha.explore(3)  # type: ignore[arg-type]
    g = meha.Grid(SMALL)
    with pytest.raises(ValueError, match="not inside"):
        g.evaluate(0, 2000)


def test_gil_is_released_during_explore() -> None:
    """With a huge switch interval the main thread never hands the GIL over by itself, so a
    spinning thread advances during a call only if the call releases the GIL. The control
    (pure-Python work, GIL held) shows that the test can fail."""
    counter = [0]
    stop = threading.Event()
    ready = threading.Event()

    def spin() -> None:
        ready.set()
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)  # releases the GIL, so the main thread can run between spins

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    t = threading.Thread(target=spin, daemon=True)
    try:
        t.start()
        ready.wait()
        before = counter[0]
        sum(i * i for i in range(2_000_000))  # holds the GIL
        control = counter[0] - before
        before = counter[0]
        meha.explore(SMALL, threads=1)
        during = counter[0] - before
    finally:
        stop.set()
        sys.setswitchinterval(old)
        t.join()
    assert control == 0
    assert during > 0


def test_ctrl_c_stops_a_long_evaluation_between_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    """A signal the kernel delivers while designs are evaluated (GIL released) raises
    KeyboardInterrupt at the next chunk boundary instead of finishing the grid. 200,000
    infeasible designs (lever below the 20 mm limit: sized, not simulated) make 98 chunks of
    2,048 (≈ 2–3 s in all here). A real-time timer (``setitimer``: delivered by the kernel,
    no thread that needs the GIL, so no scheduling race) raises SIGALRM 0.3 s into the call;
    its handler is Python's SIGINT handler. The observable is the progress line written
    after each chunk, through ``list.append`` (``flush``: ``list.__len__``), C code: no
    Python bytecode runs between the chunks, so only the call's own signal check can
    raise there. Without that check the call would finish, all 98 lines written, and raise
    only after returning."""
    import re
    import signal
    import types

    g = meha.Grid(
        {
            "design": {
                "lever_mm": {"start": 5.0, "stop": 19.0, "n": 500},
                "lead_mm": {"start": 0.5, "stop": 2.0, "n": 400},
            }
        }
    )
    assert len(g) == 200_000
    lines: list[str] = []
    old = signal.signal(signal.SIGALRM, signal.default_int_handler)
    progress = types.SimpleNamespace(write=lines.append, flush=lines.__len__)
    monkeypatch.setattr(sys, "stderr", progress)
    try:
        with pytest.raises(KeyboardInterrupt):
            signal.setitimer(signal.ITIMER_REAL, 0.3)
            g.evaluate(threads=1, progress=True)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    found = (re.search(r"(\d+)/200000 designs", x) for x in lines)
    counts = [int(m.group(1)) for m in found if m]
    # An interrupt inside the first chunk raises before any line is written.
    assert not counts or counts[-1] < 200_000, lines
