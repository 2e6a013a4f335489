"""`simulate`: metrics, traces, scenarios, errors; the explorer's standard run agrees."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import meha

from conftest import EXAMPLES, cli_json, run_cli

TRACE_COLUMNS = [
    "t_s",
    "command_deg",
    "deflection_deg",
    "motor_speed_rad_per_s",
    "current_a",
    "voltage_v",
    "p_a_pa",
    "p_b_pa",
    "p_acc_pa",
    "motor_angle_rad",
]
METRIC_KEYS = {
    "rise_time_s",
    "overshoot_deg",
    "overshoot_increments",
    "settling_time_s",
    "steady_error_deg",
    "amplitude_ratio",
    "phase_lag_deg",
    "rms_error_deg",
    "max_error_deg",
    "peak_current_a",
    "peak_voltage_v",
    "saturated_fraction",
    "peak_pressure_pa",
    "min_pressure_pa",
    "input_peak_pressure_pa",
    "input_min_pressure_pa",
    "energy_per_period_j",
    "fault_deviation_deg",
    # The gains the run used (issue 11).
    "kp_position_per_s",
    "ki_position_per_s2",
    "kp_speed_v_s_per_rad",
    "ki_speed_v_per_rad",
}


def test_sine_metrics_and_trace() -> None:
    sim = meha.simulate()
    assert METRIC_KEYS <= set(sim.metrics)
    m = sim.metrics
    assert m["rise_time_s"] is None and m["amplitude_ratio"] is not None
    assert 0.7 < m["amplitude_ratio"] < 1.3 and m["rms_error_deg"] > 0
    assert list(sim.trace) == TRACE_COLUMNS
    n = len(sim.trace["t_s"])
    assert 0 < n <= 5001
    assert all(len(v) == n and v.dtype == np.float64 for v in sim.trace.values())
    assert np.all(np.diff(sim.trace["t_s"]) > 0)
    # The command is the requirement's ±20° sine.
    assert np.max(np.abs(sim.trace["command_deg"])) == pytest.approx(20.0, rel=1e-3)
    df = sim.to_pandas()
    assert list(df.columns) == TRACE_COLUMNS and len(df) == n
    assert sim.energy["electrical_j"] > 0
    assert repr(sim) == f"Simulation(rms_error_deg={m['rms_error_deg']!r}, trace={n} rows)"


def test_same_inputs_same_metrics_and_no_trace() -> None:
    a = meha.simulate(meha.Design(lever_mm=25.0), mode="active-damped")
    b = meha.simulate(meha.Design(lever_mm=25.0), mode="active_damped", trace=False)
    assert a.metrics == b.metrics
    assert all(len(v) == 0 for v in b.trace.values())
    # The energy budget does not need the trace: the same numbers, never 0.0 J (issue 15).
    assert a.energy == b.energy
    assert b.energy["electrical_j"] > 0 and b.energy["friction_input_j"] > 0
    # It closes: electrical in = losses + work + stored-energy change, to the scheme's O(dt)
    # residue: 0.1 %. Measured on this tracking run (levers 20/25/30 mm x 3 modes, default
    # 1e-4 s step) 0.0011-0.0023 %. Issue 16's round four had raised this bound to 0.2 % for
    # a residue of 0.056-0.131 %: the hinge work booked at the step's mean rate instead of as
    # the hinge spring's energy change (docs/MODEL.md, "Integrator and step size");
    # tests/plant_validation.rs asserts 0.02 % on the same runs.
    e = b.energy
    booked = sum(v for k, v in e.items() if k != "electrical_j")
    assert booked == pytest.approx(e["electrical_j"], rel=1e-3)
    assert len(meha.simulate(max_points=100).trace["t_s"]) <= 101


def test_matches_the_explorers_standard_run(tmp_path: Path) -> None:
    """The explorer scores each mode on a crest-started sine at the requirement: the same
    run through `simulate` gives the same metrics as the grid's prototype row."""
    res = meha.explore(EXAMPLES / "small.toml")
    g = meha.Grid(EXAMPLES / "small.toml")
    i = g.prototype_index
    assert i is not None
    for mode, col in (("active-active", "active_active"), ("active-damped", "active_damped")):
        m = meha.simulate(mode=mode, trace=False).metrics
        for key in ("rms_error_deg", "amplitude_ratio", "phase_lag_deg", "peak_current_a"):
            assert res.designs[f"{col}_{key}"][i] == m[key], (mode, key)


def test_step_in_increments_and_degrees() -> None:
    inc = meha.simulate(scenario="step", amplitude_increments=18333).metrics
    assert inc["rise_time_s"] is not None and inc["rise_time_s"] > 0
    assert inc["amplitude_ratio"] is None
    deg = meha.simulate(scenario="step", amplitude_deg=5.0, step_at_s=0.01).metrics
    assert deg["rise_time_s"] is not None and deg["steady_error_deg"] is not None
    assert deg["max_error_deg"] == pytest.approx(5.0)


def test_series_scenario() -> None:
    t = np.linspace(0.0, 0.2, 21)
    cmd = 5.0 * np.sin(2 * np.pi * 5 * t)
    sim = meha.simulate(scenario="series", t_s=t, command=cmd)
    assert sim.trace["t_s"][-1] == pytest.approx(0.2, abs=1e-3)
    with pytest.raises(ValueError, match="21 samples but command has 3"):
        meha.simulate(scenario="series", t_s=t, command=[1.0, 2.0, 3.0])
    with pytest.raises(meha.ConfigError, match="needs t_s"):
        meha.simulate(scenario="series")


def test_fault_scenario() -> None:
    m = meha.simulate(mode="active-active", fault_at=0.2).metrics
    assert m["fault_deviation_deg"] is not None and m["fault_deviation_deg"] >= 0
    with pytest.raises(meha.ConfigError, match="active-active"):
        meha.simulate(mode="single", fault_at=0.2)


def test_gains() -> None:
    auto = meha.simulate(gains="auto").metrics
    assert auto == meha.simulate().metrics
    explicit = meha.simulate(gains=(30.0, 0.04, 4.0)).metrics
    as_dict = meha.simulate(
        gains={"kp_position_per_s": 30.0, "kp_speed_v_s_per_rad": 0.04, "ki_speed_v_per_rad": 4.0}
    ).metrics
    assert explicit == as_dict and explicit != auto
    with pytest.raises(meha.ConfigError, match="auto"):
        meha.simulate(gains="manual")
    with pytest.raises(meha.ConfigError, match="got 2"):
        meha.simulate(gains=(1.0, 2.0))
    with pytest.raises(meha.ConfigError, match="unknown key `kp_position`"):
        meha.simulate(gains={"kp_position": 1.0})
    with pytest.raises(meha.ConfigError, match="kp_speed_v_s_per_rad"):
        meha.simulate(gains=(30.0, -1.0, 4.0))


def test_bad_settings_raise_the_right_class() -> None:
    with pytest.raises(meha.SimulationError, match="stability limit"):
        meha.simulate(dt=0.5)
    with pytest.raises(meha.ConfigError, match="mode `sideways`"):
        meha.simulate(mode="sideways")
    with pytest.raises(meha.ConfigError, match="scenario `ramp`"):
        meha.simulate(scenario="ramp")
    with pytest.raises(meha.ConfigError, match="frequency_hz"):
        meha.simulate(frequency_hz=-1.0)
    with pytest.raises(meha.ConfigError, match="not both"):
        meha.simulate(amplitude_deg=1.0, amplitude_increments=10.0)
    with pytest.raises(meha.ConfigError, match="crest"):
        meha.simulate(start="middle")
    with pytest.raises(ValueError, match="max_points"):
        meha.simulate(max_points=0)
    with pytest.raises(TypeError):
        meha.simulate(motor=meha.Load())  # type: ignore[arg-type]


def test_design_file_sections_apply(tmp_path: Path) -> None:
    f = tmp_path / "d.toml"
    f.write_text("[design]\nlever_mm = 25.0\n[simulation]\ndt_s = 5e-5\n")
    from_file = meha.simulate(f, trace=False).metrics
    direct = meha.simulate(meha.Design(lever_mm=25.0), dt=5e-5, trace=False).metrics
    assert from_file == direct
    assert not math.isnan(from_file["rms_error_deg"])


@pytest.fixture()
def design_file(tmp_path: Path) -> Path:
    f = tmp_path / "d.toml"
    f.write_text("[design]\nlever_mm = 25.0\nlead_mm = 1.2\n[motor]\nresistance_ohm = 11.0\n")
    return f


@pytest.mark.parametrize(
    "args, kwargs",
    [
        ([], {}),
        (["--mode", "active-active"], {"mode": "active-active"}),
        (["--mode", "active-damped", "--frequency-hz", "2"], {"mode": "active-damped", "frequency_hz": 2.0}),
        (["--amplitude-deg", "10", "--duration-s", "1.2"], {"amplitude_deg": 10.0, "duration_s": 1.2}),
        (["--fault-at", "0.2"], {"fault_at": 0.2}),
        (["--gains", "30,0.04,4"], {"gains": (30.0, 0.04, 4.0)}),
        (["--dt", "5e-5"], {"dt": 5e-5}),
    ],
)
def test_sine_metrics_equal_cli_json(cli: Path, tmp_path: Path, design_file: Path, args: list[str], kwargs: dict) -> None:
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    for f, design in ((empty, None), (design_file, design_file)):
        expected = cli_json(cli, "simulate", f, "--scenario", "sine", "--json", *args)
        got = meha.simulate(design, "sine", trace=False, **kwargs).metrics
        assert got == expected  # same keys, same values bit for bit


def test_step_metrics_equal_cli_json(cli: Path, design_file: Path) -> None:
    # 15000 increments: 18.3° on this design's N = 98 (18333, the prototype's 20°, would be
    # 22.4° and reach its end stop, an error).
    expected = cli_json(
        cli, "simulate", design_file, "--scenario", "step", "--amplitude-increments", "15000", "--json"
    )
    got = meha.simulate(design_file, "step", amplitude_increments=15000, trace=False).metrics
    assert got == expected
    expected = cli_json(cli, "simulate", design_file, "--scenario", "step", "--json")
    assert meha.simulate(design_file, "step").metrics == expected


def test_trace_equals_cli_trace_csv(cli: Path, tmp_path: Path, design_file: Path) -> None:
    out = tmp_path / "trace.csv"
    run_cli(cli, "simulate", design_file, "--scenario", "sine", "--trace", out)
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    sim = meha.simulate(design_file, "sine", max_points=20_000)
    assert header == TRACE_COLUMNS[: len(header)]
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    assert len(rows) == len(sim.trace["t_s"])
    for j, name in enumerate(header):
        np.testing.assert_array_equal(sim.trace[name], [r[j] for r in rows], err_msg=name)


def test_operating_condition_equals_cli_json(cli: Path, design_file: Path) -> None:
    # The CLI's --temperature-c / --supply-voltage-v, bit for bit.
    for t, u in [(-20.0, 24.0), (70.0, 32.0)]:
        expected = cli_json(
            cli, "simulate", design_file, "--scenario", "sine", "--json",
            "--temperature-c", str(t), "--supply-voltage-v", str(u),
        )
        got = meha.simulate(design_file, temperature_c=t, supply_voltage_v=u, trace=False)
        assert got.metrics == expected
    # A lower supply cannot raise the peak voltage above it.
    low = meha.simulate(supply_voltage_v=24.0, trace=False).metrics
    assert low["peak_voltage_v"] <= 24.0
    with pytest.raises(meha.DesignError, match="temperature_c"):
        meha.simulate(temperature_c=-274.0)
