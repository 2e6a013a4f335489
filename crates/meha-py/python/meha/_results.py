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
    pos = pos[status[pos] == "ok"]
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
