"""`meha.robustness` equals `meha-explore robust` (robust.csv and the summary's `robust`
object), is deterministic for any thread count, and refuses a grid without
`[uncertainty]`; the per-condition columns of `meha.explore` are the CLI's."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

import meha

from conftest import run_cli

GRID = """
[grid]
name = "robust-py"

[design]
lead_mm = [1.0, 1.5, 2.0]
lever_mm = [23.33, 26.0]

[conditions]
names = ["cold", "hot"]
temperature_c = [10, 70]

[uncertainty]
samples = 16
seed = 4
input_static_friction_n = { normal = 0.25, relative = true, shared = "friction" }
input_kinetic_friction_n = { normal = 0.25, relative = true, shared = "friction" }
resistance_ohm = { uniform = [-0.08, 0.08], relative = true }
"""


@pytest.fixture(scope="module")
def grid_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("robust") / "robust-py.toml"
    p.write_text(GRID)
    return p


@pytest.fixture(scope="module")
def cli_dir(cli: Path, grid_file: Path) -> Path:
    out = grid_file.parent / "out"
    run_cli(cli, grid_file, "--out", out, "--quiet", "--robust")
    return out


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_table_equals_csv(table: dict[str, np.ndarray], path: Path) -> None:
    header, rows = read_csv(path)
    assert list(table) == header
    for j, name in enumerate(header):
        col = table[name]
        assert len(col) == len(rows)
        for i, row in enumerate(rows):
            text, value = row[j], col[i]
            if col.dtype.kind == "f":
                # Empty cell = NaN; else the shortest round-trip text of the same double.
                assert (np.isnan(value) if text == "" else float(text) == value), (name, i)
            elif col.dtype.kind == "i":
                assert int(text) == value, (name, i)
            else:
                assert text == value, (name, i)


def test_robustness_equals_the_cli(grid_file: Path, cli_dir: Path) -> None:
    r = meha.robustness(grid_file)
    assert len(r) > 0  # the front is not empty: real rows are compared
    assert_table_equals_csv(r.table, cli_dir / "robust.csv")
    cli_summary = json.loads((cli_dir / "summary.json").read_text())["robust"]
    ours = dict(r.summary)
    for s in (ours, cli_summary):
        s.pop("run")
        s.pop("designs_from")
    assert ours == cli_summary
    assert "robust.csv" in json.loads((cli_dir / "summary.json").read_text())["files"]
    # Yield is a fraction of the samples, and the counts add up.
    statuses = ["ok", "infeasible", "rejected", "diverged", "error"]
    total = sum(np.asarray(r.table[s]) for s in statuses)
    assert np.all(total == r.table["samples"])
    assert np.allclose(r.table["yield"], np.asarray(r.table["ok"]) / 16, rtol=0, atol=0)


def test_robustness_is_the_same_for_any_thread_count_and_source(grid_file: Path) -> None:
    ex = meha.explore(grid_file)
    a = meha.robustness(grid_file, ex, threads=1)
    b = meha.robustness(grid_file, ex.pareto, threads=2)
    c = meha.robustness(grid_file, list(ex.pareto["index"]), threads=3)
    for other in (b, c):
        assert list(other.table) == list(a.table)
        for k in a.table:
            x, y = np.asarray(a.table[k]), np.asarray(other.table[k])
            if x.dtype.kind == "f":
                assert np.array_equal(x, y, equal_nan=True), k
            else:
                assert list(x) == list(y), k
    # Another seed draws other samples.
    d = meha.robustness(grid_file, ex, seed=5)
    assert d.summary["seed"] == 5
    assert len(a) == len(ex.pareto["index"])
    assert "Robustness(" in repr(a)
    assert list(a.to_pandas().columns) == list(a.table)


def test_per_condition_columns_equal_the_cli(grid_file: Path, cli_dir: Path) -> None:
    ex = meha.explore(grid_file)
    header, _ = read_csv(cli_dir / "designs.csv")
    assert list(ex.designs) == header
    assert "cold_active_damped_rms_error_deg" in header
    assert "hot_channel_drop_pa" in header
    assert ex.summary["conditions"][0]["name"] == "cold"


def test_robustness_refuses_what_it_cannot_judge(tmp_path: Path) -> None:
    with pytest.raises(meha.ConfigError, match=r"no \[uncertainty\] section"):
        meha.robustness({"design": {"lead_mm": [1.0, 1.5]}}, [0])
    with pytest.raises(meha.ConfigError, match="no column 'lever_mm'"):
        meha.robustness(GRID_DICT, {"lead_mm": [1.0]})
    with pytest.raises(meha.DesignError):
        meha.robustness(GRID_DICT, [99])
    with pytest.raises(meha.ConfigError, match=r"σ must be >= 0"):
        meha.Grid(text=GRID.replace("normal = 0.25", "normal = -0.25"))


GRID_DICT = {
    "design": {"lead_mm": [1.0, 1.5], "lever_mm": [23.33, 26.0]},
    "uncertainty": {"samples": 2},
}
