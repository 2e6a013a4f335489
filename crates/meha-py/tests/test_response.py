"""`frequency_response`: the report of `meha-explore response --json` and the columns of its
`--csv`, bit for bit; the bandwidths; the gains `.metrics` report; errors."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

import meha

from conftest import EXAMPLES, cli_json

COLUMNS = [
    "frequency_hz",
    "linear_amplitude_ratio",
    "linear_gain_db",
    "linear_phase_deg",
    "nonlinear_amplitude_ratio",
    "nonlinear_gain_db",
    "nonlinear_phase_deg",
]


def test_equals_the_cli_json_and_csv(cli: Path, tmp_path: Path) -> None:
    """Python and CLI run the same Rust function: the report is the `--json` object key for
    key (Python's float parsing is exact, so equality is bitwise), the columns the CSV's."""
    proto = EXAMPLES / "prototype.toml"
    args = ["--mode", "active-damped", "--from-hz", "1", "--to-hz", "20", "--points", "5"]
    want = cli_json(cli, "response", proto, *args, "--json", "--csv", tmp_path / "bode.csv")
    fr = meha.frequency_response(proto, mode="active-damped", from_hz=1, to_hz=20, points=5)
    assert fr.report == want
    assert list(fr.columns) == COLUMNS
    assert all(v.dtype == np.float64 and len(v) == 5 for v in fr.columns.values())
    with open(tmp_path / "bode.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [float(r["frequency_hz"]) for r in rows] == list(fr.columns["frequency_hz"])
    # The CSV rounds (6 decimals of the ratio); the columns are the full values.
    for r, a in zip(rows, fr.columns["nonlinear_amplitude_ratio"]):
        assert float(r["nonlinear_amplitude_ratio"]) == pytest.approx(a, abs=5e-7)
    df = fr.to_pandas()
    assert list(df.columns) == COLUMNS and len(df) == 5


def test_bandwidths_gains_and_margins() -> None:
    fr = meha.frequency_response(mode="active-damped", points=3, from_hz=1, to_hz=10)
    b = fr.bandwidths
    # At ±20° saturation separates the large-signal bandwidth from the others.
    assert 3.0 < b["bandwidth_large_signal_hz"] < b["bandwidth_small_signal_hz"]
    assert b["bandwidth_small_signal_hz"] <= 1.01 * b["bandwidth_linear_hz"]
    assert b["bandwidth_linear_hz"] == min(b["bandwidth_linear_gain_hz"], b["bandwidth_linear_phase_hz"])
    assert b["tracking_margin"] == b["bandwidth_large_signal_hz"] / 3.0
    # The gains are the ones `auto` picks, the same `simulate` reports in `.metrics`.
    m = meha.simulate(mode="active-damped", trace=False).metrics
    for k in ("kp_position_per_s", "kp_speed_v_s_per_rad", "ki_speed_v_per_rad"):
        assert fr.gains[k] == m[k]
    assert fr.margins["phase_margin_deg"] >= 45.0 - 1e-6
    assert fr.margins["gain_margin_db"] >= 6.0 - 1e-6
    assert "bandwidth_large_signal_hz" in repr(fr)


def test_linear_only_explicit_frequencies_and_gains() -> None:
    f = np.array([0.5, 3.0, 30.0])
    fr = meha.frequency_response(
        frequencies_hz=f, linear_only=True, gains=(100.0, 0.04, 6.0)
    )
    assert fr.bandwidths["bandwidth_small_signal_hz"] is None
    assert fr.bandwidths["tracking_margin"] is None
    assert list(fr.columns["frequency_hz"]) == list(f)
    assert np.all(np.isnan(fr.columns["nonlinear_amplitude_ratio"]))
    assert fr.gains["kp_position_per_s"] == 100.0 and fr.gains["ki_speed_v_per_rad"] == 6.0
    # The thesis gains through a rigid-enough loop: unity gain at low frequency, less the
    # fluid compliance under the hinge load (≈ 1 %).
    assert fr.columns["linear_amplitude_ratio"][0] == pytest.approx(0.989, abs=0.005)
    assert fr.columns["linear_phase_deg"][1] < 0


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        ({"amplitude_deg": -1.0}, meha.ConfigError, ["amplitude_deg", "(0, 90]"]),
        ({"from_hz": 0.0}, meha.ConfigError, ["from_hz = 0"]),
        ({"points": 0}, meha.ConfigError, ["points = 0"]),
        ({"frequencies_hz": [2000.0]}, meha.ConfigError, ["frequency_hz", "2000"]),
        ({"mode": "both"}, meha.ConfigError, ["mode `both`"]),
    ],
)
def test_bad_input_names_key_and_range(kwargs: dict, error: type, words: list[str]) -> None:
    with pytest.raises(error) as e:
        meha.frequency_response(linear_only=True, **kwargs)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_explore_reports_bandwidths_and_gains_per_mode() -> None:
    """The explorer's rows carry the three bandwidths, the margin and the gains per mode;
    with `[simulation] bandwidth = false` (examples/small.toml) the nonlinear two are NaN."""
    res = meha.explore(
        {"design": {"lever_mm": [20.0, 23.33]}, "simulation": {"modes": ["active-damped"]}}
    )
    d = res.designs
    ok = np.asarray(d["status"]) == "ok"
    assert ok.any()
    for name in ("bandwidth_linear_hz", "bandwidth_small_signal_hz", "bandwidth_large_signal_hz"):
        v = d[f"active_damped_{name}"][ok]
        assert np.all(v > 0) and np.all(np.isfinite(v))
    assert np.all(d["active_damped_tracking_margin"][ok] > 1.0)
    assert np.all(d["active_damped_kp_position_per_s"][ok] > 10.0)
    small = meha.explore(EXAMPLES / "small.toml")
    oks = np.asarray(small.designs["status"]) == "ok"
    assert np.all(np.isnan(small.designs["bandwidth_large_signal_hz"][oks]))
    assert np.all(small.designs["bandwidth_linear_hz"][oks] > 0)
    assert not math.isnan(float(small.designs["active_active_ki_speed_v_per_rad"][oks][0]))
