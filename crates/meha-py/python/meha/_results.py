"""Result classes (`Simulation`, `Exploration`) and the assembly of an exploration from
evaluated columns, shared by `meha.explore` and `meha.distributed.explore_dask`."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _meha

if TYPE_CHECKING:  # pandas is optional
    import pandas as pd

Columns = dict[str, np.ndarray]


def _rows(cols: Mapping[str, np.ndarray]) -> int:
    return len(next(iter(cols.values()))) if cols else 0


@dataclass(frozen=True, repr=False)
class Simulation:
    """One simulated run.

    ``metrics``: the metrics dict, the same keys as ``meha-explore simulate --json``
    (``None`` where a metric does not apply to the scenario). ``trace``: the decimated trace
    as numpy columns with the trace CSV's names (``t_s``, ``command_deg``,
    ``deflection_deg``, ``motor_speed_rad_per_s``, ``current_a``, ``voltage_v``, ``p_a_pa``,
    ``p_b_pa``, ``p_acc_pa``), empty arrays when ``trace=False``. ``energy``: the energy
    budget of one active MEHA over the scored window (J), computed with or without a trace:
    ``electrical_j`` = the losses (``resistive_j``, ``friction_input_j``,
    ``friction_output_j``, ``throttling_j``, ``refeed_j``) + ``mechanical_j`` + the changes of
    the stored energy (``stored_kinetic_j``, ``stored_magnetic_j``, ``stored_hydraulic_j``,
    ``stored_accumulator_j``), to the scheme's O(dt) residue.
    """

    metrics: dict[str, float | None]
    trace: Columns
    energy: dict[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        rms = self.metrics.get("rms_error_deg")
        return f"Simulation(rms_error_deg={rms!r}, trace={_rows(self.trace)} rows)"

    def to_pandas(self) -> pd.DataFrame:
        """The trace as a DataFrame (one row per recorded step, the columns of ``trace``)."""
        import pandas as pd

        return pd.DataFrame(self.trace)


@dataclass(frozen=True, repr=False)
class FrequencyResponse:
    """A design's frequency response in one mode (``meha.frequency_response``).

    ``columns``: the Bode table as numpy columns, the names of ``meha-explore response
    --csv`` (``frequency_hz``, ``linear_amplitude_ratio``, ``linear_gain_db``,
    ``linear_phase_deg``, ``nonlinear_amplitude_ratio``, ``nonlinear_gain_db``,
    ``nonlinear_phase_deg``; phase negative = lag; NaN where a nonlinear run failed or was not
    made). ``bandwidths``: ``bandwidth_linear_hz`` (with ``bandwidth_linear_gain_hz`` and
    ``bandwidth_linear_phase_hz``, where −3 dB and −45° are first crossed),
    ``bandwidth_small_signal_hz`` (±4°), ``bandwidth_large_signal_hz`` (± the requirement's
    amplitude) and ``tracking_margin`` (Hz, –; ``None`` with ``linear_only``). ``gains``: the
    gains of every run; ``margins``: phase and gain margins of the linearised position loop.
    ``report``: the whole object of ``meha-explore response --json``.
    """

    columns: Columns
    bandwidths: dict[str, float | None]
    gains: dict[str, float]
    margins: dict[str, float]
    report: dict[str, Any]

    def __repr__(self) -> str:
        b = self.bandwidths
        return (
            f"FrequencyResponse(mode={self.report.get('mode')!r}, "
            f"bandwidth_linear_hz={b.get('bandwidth_linear_hz')!r}, "
            f"bandwidth_small_signal_hz={b.get('bandwidth_small_signal_hz')!r}, "
            f"bandwidth_large_signal_hz={b.get('bandwidth_large_signal_hz')!r}, "
            f"points={_rows(self.columns)})"
        )

    def to_pandas(self) -> pd.DataFrame:
        """The Bode table as a DataFrame (the columns of ``columns``)."""
        import pandas as pd

        return pd.DataFrame(self.columns)


BANDWIDTH_KEYS = (
    "bandwidth_linear_hz",
    "bandwidth_linear_gain_hz",
    "bandwidth_linear_phase_hz",
    "bandwidth_small_signal_hz",
    "bandwidth_large_signal_hz",
    "tracking_margin",
)


def frequency_response_of(report: dict[str, Any], columns: Columns) -> FrequencyResponse:
    """The result class of ``_meha.frequency_response_run``'s ``(report, columns)``."""
    return FrequencyResponse(
        columns=columns,
        bandwidths={k: report[k] for k in BANDWIDTH_KEYS},
        gains=dict(report["gains"]),
        margins=dict(report["margins"]),
        report=report,
    )


@dataclass(frozen=True, repr=False)
class Exploration:
    """The result of exploring a grid.

    ``designs``: every design in index order, ``{column: numpy array}`` with exactly the
    columns of ``designs.csv`` (NaN where the CSV cell is empty; ``status`` and ``reasons``
    are object arrays of str). ``pareto``: the non-dominated ``ok`` designs, same columns,
    sorted by the first objective (then index) as in ``pareto.csv``. ``summary``: the
    content of ``summary.json`` (counts by status, front size, objectives, timing …).
    """

    designs: Columns
    pareto: Columns
    summary: dict[str, Any]

    def __repr__(self) -> str:
        grid = self.summary.get("grid", {}).get("name", "?")
        return (
            f"Exploration(grid={grid!r}, designs={_rows(self.designs)} rows x "
            f"{len(self.designs)} columns, pareto={_rows(self.pareto)} rows, "
            f"counts={self.summary.get('counts')})"
        )

    def to_pandas(self, which: str = "designs") -> pd.DataFrame:
        """``designs`` (default) or ``pareto`` as a DataFrame with the CSV's columns."""
        import pandas as pd

        if which not in ("designs", "pareto"):
            raise ValueError(f"which must be 'designs' or 'pareto', not {which!r}")
        return pd.DataFrame(self.designs if which == "designs" else self.pareto)

    def __len__(self) -> int:
        return len(self.designs["index"]) if "index" in self.designs else 0

    def _objectives(self) -> list[tuple[str, str]]:
        return [(o["name"], o["direction"]) for o in self.summary.get("objectives", [])]

    def plot(self, ax: Any = None, *, max_points: int = 20_000, bins: tuple[int, int] = (120, 80)) -> Any:
        """The front over the ``ok`` designs, first objective on x and second on y, in the
        engineering units of report.html (kW/m³, °, …); the prototype marked when it is on
        the grid. With more than ``max_points`` ok designs they are drawn as a 2-D histogram
        of ``bins`` cells (said in the legend). Needs matplotlib; returns the Axes."""
        import matplotlib.pyplot as plt

        objectives = self._objectives()
        if len(objectives) < 2:
            raise ValueError("plot() needs at least two objectives")
        (xn, xd), (yn, yd) = objectives[0], objectives[1]
        (xl, xu, xf), (yl, yu, yf) = _meha.display_unit(xn), _meha.display_unit(yn)
        if ax is None:
            _, ax = plt.subplots(figsize=(8, 5.5))
        status = np.asarray(self.designs.get("status", []))
        ok = status == "ok"
        x = np.asarray(self.designs.get(xn, []), dtype=np.float64)[ok] * xf
        y = np.asarray(self.designs.get(yn, []), dtype=np.float64)[ok] * yf
        keep = np.isfinite(x) & np.isfinite(y)
        x, y = x[keep], y[keep]
        if x.size > max_points:
            ax.hist2d(x, y, bins=bins, cmin=1, cmap="Greys")
            # A legend entry for the histogram (a QuadMesh has no legend handle).
            ax.scatter([], [], marker="s", c="0.45", label=f"ok designs ({x.size:,}, binned {bins[0]} × {bins[1]})")
        elif x.size:
            ax.scatter(x, y, s=6, c="0.6", alpha=0.5, lw=0, label=f"ok designs (all {x.size:,})")
        px = np.asarray(self.pareto.get(xn, []), dtype=np.float64) * xf
        py = np.asarray(self.pareto.get(yn, []), dtype=np.float64) * yf
        ax.plot(px, py, "-o", color="#d62728", ms=6, lw=2, label=f"Pareto front ({px.size} designs)")
        proto = self.summary.get("prototype_index")
        if proto is not None and "index" in self.designs:
            at = np.flatnonzero(np.asarray(self.designs["index"]) == proto)
            if at.size:
                vx = float(np.asarray(self.designs[xn], dtype=np.float64)[at[0]]) * xf
                vy = float(np.asarray(self.designs[yn], dtype=np.float64)[at[0]]) * yf
                if np.isfinite(vx) and np.isfinite(vy):
                    ax.plot([vx], [vy], "*", ms=16, color="#ffbf00", mec="black", label="thesis prototype")
        unit = lambda u: f" ({u})" if u else ""  # noqa: E731
        better = {"max": "→ better", "min": "← better"}
        ax.set_xlabel(f"{xl}{unit(xu)} {better[xd]}")
        ax.set_ylabel(f"{yl}{unit(yu)} {'↑' if yd == 'max' else '↓'} better")
        ax.ticklabel_format(style="plain", useOffset=False)
        ax.set_title(f"Pareto front: {yl} vs {xl}")
        ax.grid(True, color="0.92")
        ax.legend(loc="best", fontsize="small")
        return ax

    def _repr_html_(self) -> str:
        """A notebook summary: counts by status and the front as a table in engineering units."""
        import html

        s = self.summary
        grid = s.get("grid", {})
        counts = s.get("counts", {})
        head = ", ".join(f"{v:,} {k}" for k, v in counts.items())
        cols = [a.split(".")[-1] for a, _ in grid.get("axes", [])]
        cols += [n for n, _ in self._objectives() if n not in cols]
        cols = [c for c in cols if c in self.pareto]
        out = [
            f"<div class='meha-exploration'><b>meha exploration: {html.escape(str(grid.get('name', '?')))}</b> — "
            f"{len(self):,} designs ({html.escape(head)}); Pareto front of {_rows(self.pareto)} designs",
            "<table><thead><tr><th>design</th>",
        ]
        for c in cols:
            label, unit, _ = _meha.display_unit(c)
            out.append(f"<th>{html.escape(label)}{' (' + html.escape(unit) + ')' if unit else ''}</th>")
        out.append("</tr></thead><tbody>")
        for r in range(_rows(self.pareto)):
            out.append(f"<tr><td>{int(self.pareto['index'][r])}</td>")
            for c in cols:
                _, _, f = _meha.display_unit(c)
                v = float(self.pareto[c][r]) * f
                out.append(f"<td style='text-align:right'>{v:.5g}</td>" if np.isfinite(v) else "<td></td>")
            out.append("</tr>")
        out.append("</tbody></table></div>")
        return "".join(out)


@dataclass(frozen=True, repr=False)
class Robustness:
    """The Monte Carlo of a grid's ``[uncertainty]`` over some of its designs.

    ``table``: one row per design with exactly the columns of ``robust.csv`` (``index``, the
    variables, ``samples``, ``yield``, the samples by status, ``scored``, each objective's
    ``_p5`` / ``_p50`` / ``_p95``, ``failures``). ``summary``: the ``robust`` object of
    ``summary.json`` (samples, seed, parameters, counts, yield range, timing).
    """

    table: Columns
    summary: dict[str, Any]

    def __repr__(self) -> str:
        y = self.table.get("yield")
        span = "" if y is None or len(y) == 0 else f", yield {np.min(y):.3g}..{np.max(y):.3g}"
        return (
            f"Robustness(designs={_rows(self.table)}, samples={self.summary.get('samples')}, "
            f"seed={self.summary.get('seed')}{span})"
        )

    def to_pandas(self) -> pd.DataFrame:
        """``table`` as a DataFrame with robust.csv's columns."""
        import pandas as pd

        return pd.DataFrame(self.table)

    def __len__(self) -> int:
        return _rows(self.table)


@dataclass(frozen=True, repr=False)
class Optimization(Exploration):
    """The result of a search (``meha.optimize``): an :class:`Exploration` of every
    evaluated design, plus the search's history.

    ``designs``: every evaluation in order, the columns of the search's ``designs.csv``
    (``index`` is the evaluation number; ``generation`` follows it). ``pareto``: the front
    of all evaluations, as ``pareto.csv``. ``summary``: ``summary.json``, whose ``search``
    object holds the settings, the variables as searched, the violation measure and the
    hypervolume convention. ``history``: one entry per generation as numpy columns
    (``generation``, ``evaluations``, ``ok``, ``front_size``, ``feasible_in_population``,
    ``hypervolume`` — NaN where undefined), the ``search.history`` of ``summary.json``.
    """

    history: Columns = field(default_factory=dict)

    def __repr__(self) -> str:
        name = self.summary.get("grid", {}).get("name", "?")
        hv = self.summary.get("search", {}).get("hypervolume", {}).get("value")
        return (
            f"Optimization(name={name!r}, evaluations={_rows(self.designs)}, "
            f"generations={_rows(self.history)}, pareto={_rows(self.pareto)} rows, "
            f"hypervolume={hv!r})"
        )

    def to_pandas(self, which: str = "designs") -> pd.DataFrame:
        """``designs`` (default), ``pareto`` or ``history`` as a DataFrame."""
        import pandas as pd

        if which == "history":
            return pd.DataFrame(self.history)
        return super().to_pandas(which)


def pareto_rows(
    grid: _meha.Grid, designs: Mapping[str, np.ndarray], among: np.ndarray | None = None
) -> np.ndarray:
    """Positions (into the columns) of the rows of ``pareto.csv``, in its order: the
    non-dominated ``ok`` rows among ``among`` (default every row), sorted as the CLI sorts
    them (``_meha.pareto_order``: by the first objective, then by index)."""
    names = [n for n, _ in grid.objectives]
    maximize = [d == "max" for _, d in grid.objectives]
    status = np.asarray(designs["status"])
    pos: np.ndarray = np.arange(len(status)) if among is None else np.sort(np.asarray(among, dtype=np.int64))
    pos = np.asarray(pos[status[pos] == "ok"])  # numpy >= 2.4 types a masked index as Any
    if pos.size == 0:
        return pos
    objectives = np.column_stack([np.asarray(designs[n], dtype=np.float64)[pos] for n in names])
    index = np.asarray(designs["index"])[pos]
    rows: np.ndarray = pos[_meha.pareto_order(objectives, maximize, index)]
    return rows


def take(designs: Mapping[str, np.ndarray], pos: np.ndarray) -> Columns:
    return {k: np.asarray(v)[pos] for k, v in designs.items()}


def concat(parts: Sequence[Mapping[str, np.ndarray]], grid: _meha.Grid) -> Columns:
    """Columns of consecutive chunks joined in order (an empty grid gives empty columns)."""
    if not parts:
        empty, _ = grid.evaluate(0, 0)
        return dict(empty)
    return {k: np.concatenate([np.asarray(p[k]) for p in parts]) for k in parts[0]}


def assemble(
    grid: _meha.Grid,
    designs: Columns,
    simulated: int,
    *,
    wall_time_s: float,
    threads: int | None,
    front: np.ndarray | None = None,
) -> Exploration:
    """An Exploration from every design's columns; ``front``: positions of a superset of
    the front (the union of chunk fronts), default every row."""
    order = pareto_rows(grid, designs, front)
    pareto = take(designs, order)
    summary = grid.summary()
    status = np.asarray(designs["status"])
    for name in summary["counts"]:
        summary["counts"][name] = int(np.count_nonzero(status == name))
    n = len(status)
    summary["complete"] = True
    summary["simulated"] = int(simulated)
    summary["pareto_size"] = len(order)
    wall = max(wall_time_s, 1e-9)
    summary["run"].update(
        threads=threads if threads else os.cpu_count(),
        wall_time_s=wall_time_s,
        designs_per_s=n / wall,
        simulated_designs_per_s=simulated / wall,
        simulations_per_s=simulated
        * len(summary["modes"])
        * max(1, len(summary.get("conditions", [])))
        * (2 if summary.get("rest_start") else 1)
        / wall,
        merged_shards=0,
    )
    return Exploration(designs=designs, pareto=pareto, summary=summary)
