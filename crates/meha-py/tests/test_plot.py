"""`Exploration.plot()` (matplotlib) and `_repr_html_`: the front in report.html's
engineering units, the prototype marked, binning above `max_points`, and a notebook table
with one row per front design."""

from __future__ import annotations

import re

import numpy as np
import pytest

import meha
from meha import _meha

from conftest import EXAMPLES

mpl = pytest.importorskip("matplotlib")
mpl.use("Agg")


@pytest.fixture(scope="module")
def result() -> meha.Exploration:
    return meha.explore(EXAMPLES / "small.toml")


def test_display_units_are_the_reports() -> None:
    assert _meha.display_unit("power_density_w_per_m3") == ("power density", "kW/m³", 1e-3)
    assert _meha.display_unit("rms_error_deg") == ("RMS error", "°", 1.0)
    assert _meha.display_unit("max_pressure_pa")[1:] == ("MPa", 1e-6)


def test_plot_draws_the_front_in_engineering_units(result: meha.Exploration) -> None:
    ax = result.plot()
    front = [ln for ln in ax.get_lines() if ln.get_label().startswith("Pareto front")]
    assert len(front) == 1
    x, y = front[0].get_data()
    # kW/m³ is W/m³ × 1e-3 exactly as computed; the degree column is unchanged.
    np.testing.assert_array_equal(x, np.asarray(result.pareto["power_density_w_per_m3"]) * 1e-3)
    np.testing.assert_array_equal(y, np.asarray(result.pareto["rms_error_deg"]))
    assert "kW/m³" in ax.get_xlabel() and "°" in ax.get_ylabel()
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "thesis prototype" in labels  # small.toml holds the prototype
    ax.figure.canvas.draw()
    ticks = [t.get_text() for t in ax.get_xticklabels() + ax.get_yticklabels()]
    assert ticks and not any(re.search(r"\de[-+]?\d", t) for t in ticks), ticks
    assert not ax.xaxis.get_offset_text().get_text()


def test_plot_bins_many_designs(result: meha.Exploration) -> None:
    from matplotlib.collections import QuadMesh

    ax = result.plot(max_points=10, bins=(20, 10))
    meshes = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(meshes) == 1
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("binned 20 × 10" in t for t in legend), legend
    ok = int(np.count_nonzero(np.asarray(result.designs["status"]) == "ok"))
    # Every finite ok design lands in one bin: the histogram counts sum to the ok count.
    assert int(np.nansum(meshes[0].get_array())) == ok


def test_repr_html_has_one_row_per_front_design(result: meha.Exploration) -> None:
    h = result._repr_html_()
    n = len(result.pareto["index"])
    assert h.count("<tr>") == n + 1
    assert "power density (kW/m³)" in h and "lever (mm)" in h
    first = float(result.pareto["power_density_w_per_m3"][0]) * 1e-3
    assert f"{first:.5g}" in h
