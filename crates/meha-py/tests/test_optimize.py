"""`optimize` equals the CLI's search outputs; its history, overrides and errors;
`hypervolume`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import meha

from conftest import run_cli
from test_explore import assert_columns_equal_csv

# A small search over every variable kind: seconds in a release build.
SEARCH = """
[grid]
name = "tiny-search"

[search]
method = "nsga2"
population = 12
generations = 4
seed = 5

[design]
lead_mm = { min = 1.0, max = 3.0 }
gear_ratio = { start = 1.5, stop = 3.0, step = 0.25 }
output_piston_mm = [5.0, 6.0, 7.0]
motor_gear_teeth = { min = 10, max = 14, integer = true }

[[constraint]]
output = "peak_current_a"
max = 3.0
"""


@pytest.fixture(scope="module")
def search_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("search") / "tiny.toml"
    p.write_text(SEARCH)
    return p


@pytest.fixture(scope="module")
def cli_out(cli: Path, search_file: Path) -> Path:
    out = search_file.parent / "out"
    run_cli(cli, search_file, "--out", out, "--quiet", cwd=search_file.parent)
    return out


@pytest.fixture(scope="module")
def result(search_file: Path) -> meha.Optimization:
    return meha.optimize(search_file, threads=2)


def test_designs_and_front_equal_the_cli_files(result: meha.Optimization, cli_out: Path) -> None:
    assert isinstance(result, meha.Exploration)
    assert list(result.designs)[:2] == ["index", "generation"]
    assert_columns_equal_csv(result.designs, cli_out / "designs.csv")
    assert_columns_equal_csv(result.pareto, cli_out / "pareto.csv")
    assert len(result) == 48


def test_summary_and_history_equal_summary_json(
    result: meha.Optimization, cli_out: Path
) -> None:
    disk = json.loads((cli_out / "summary.json").read_text())
    ours = dict(result.summary)
    for k in ("run", "files", "complete"):
        disk.pop(k)
        ours.pop(k)
    # The file is named as given on each side; everything else is equal.
    disk["grid"].pop("file")
    ours["grid"].pop("file")
    assert ours == disk
    h = result.history
    assert list(h["generation"]) == [0, 1, 2, 3]
    assert list(h["evaluations"]) == [12, 24, 36, 48]
    for j, g in enumerate(disk["search"]["history"]):
        for k in ("evaluations", "ok", "front_size", "feasible_in_population"):
            assert h[k][j] == g[k], k
        if g["hypervolume"] is None:
            assert np.isnan(h["hypervolume"][j])
        else:
            assert h["hypervolume"][j] == g["hypervolume"]
    assert result.to_pandas("history").shape == (4, 6)
    assert "Optimization(" in repr(result)


def test_threads_do_not_change_the_result(search_file: Path, result: meha.Optimization) -> None:
    one = meha.optimize(search_file, threads=1)
    for k, v in result.designs.items():
        np.testing.assert_array_equal(one.designs[k], v, err_msg=k)
    for k, v in result.history.items():
        np.testing.assert_array_equal(one.history[k], v, err_msg=k)


def test_keyword_arguments_replace_the_files_settings(search_file: Path) -> None:
    r = meha.optimize(search_file, population=8, evaluations=20, seed=9)
    assert list(r.history["evaluations"]) == [8, 16, 20]
    s = r.summary["search"]
    assert (s["population"], s["seed"], s["budget"]) == (8, 9, {"evaluations": 20})
    other = meha.optimize(search_file, population=8, evaluations=20, seed=10)
    assert not np.array_equal(other.designs["lead_mm"], r.designs["lead_mm"])
    with pytest.raises(ValueError, match="not both"):
        meha.optimize(search_file, generations=2, evaluations=20)
    with pytest.raises(meha.ConfigError, match=r"population = 2: outside \[4, 1000000\]"):
        meha.optimize(search_file, population=2)


def test_a_grid_or_a_dict_is_searched_over_its_axes() -> None:
    grid = meha.Grid({"design": {"lead_mm": [1.0, 1.5, 2.0], "lever_mm": [20.0, 25.0]}})
    r = meha.optimize(grid, population=4, generations=2)
    assert set(r.designs["lead_mm"]) <= {1.0, 1.5, 2.0}
    assert set(r.designs["lever_mm"]) <= {20.0, 25.0}
    # A dict is a search: continuous ranges are allowed; bad values name file:line and key.
    r = meha.optimize({"design": {"lead_mm": {"min": 1.0, "max": 2.0}}}, population=4, generations=1)
    assert r.summary["search"]["variables"][0]["kind"] == "continuous"
    with pytest.raises(meha.ConfigError, match=r"<dict>:\d+: \[design\] lead_mm = 0.01"):
        meha.optimize({"design": {"lead_mm": {"min": 0.01, "max": 2.0}}})


def test_hypervolume_in_the_summary_convention(result: meha.Optimization) -> None:
    hv = result.summary["search"]["hypervolume"]
    names = [o["name"] for o in result.summary["objectives"]]
    maximize = [o["direction"] == "max" for o in result.summary["objectives"]]
    front = np.column_stack([result.pareto[n] for n in names])
    value = meha.hypervolume(front, maximize, hv["ideal"], hv["nadir"])
    assert value == hv["value"]
    # One point at the ideal owns the whole box [0, 1.1]^2 (exact in binary: 1.1 * 1.1).
    assert meha.hypervolume([[2.0, 1.0]], [True, False], [2.0, 1.0], [1.0, 3.0]) == 1.1 * 1.1
    assert meha.hypervolume([[1.5, 2.0]], [True, False], [2.0, 1.0], [1.0, 3.0], [1.0, 1.0]) == 0.25
    with pytest.raises(ValueError, match="ideal"):
        meha.hypervolume([[1.0, 1.0]], [True, False], [1.0, 1.0], [2.0, 2.0])
