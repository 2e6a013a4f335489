"""meha: design Miniature Electro-Hydrostatic Actuators (MEHA) for UAV control surfaces.

The analytical sizing of the thesis (chapters 3-4), the nonlinear closed-loop plant
(section 3.12) and the design-space explorer of the ``meha-explore`` CLI, as Python
objects, dicts and numpy arrays::

    import meha

    d = meha.Design.prototype().replace(lever_mm=25.0)
    report = meha.size(d)                      # dict, the keys of `meha-explore size --json`
    sim = meha.simulate(d, scenario="sine")    # .metrics (dict), .trace (numpy columns)
    fr = meha.frequency_response(d)            # .bandwidths, .columns (Bode table), .gains
    res = meha.explore("examples/small.toml")  # .designs, .pareto, .summary, .to_pandas()
    opt = meha.optimize("examples/optimize.toml", seed=2)  # the same, plus .history

Every parameter uses the config file's key, with its unit in the name (``lead_mm``,
``bulk_modulus_pa``). Errors are :class:`MehaError` subclasses: :class:`ConfigError`
(unusable input), :class:`DesignError` (a parameter out of range) and
:class:`SimulationError` (the simulation failed). Long calls release the GIL and can be
interrupted with Ctrl-C. See ``docs/PYTHON.md``.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from . import _meha
from ._meha import (
    Aero,
    ConfigError,
    Design,
    DesignError,
    Fluid,
    Grid,
    Limits,
    Load,
    MehaError,
    Motor,
    Requirement,
    SimulationError,
    display_unit,
    hypervolume,
    pareto_front,
    size,
    size_many,
)
from ._results import (
    Exploration,
    FrequencyResponse,
    Optimization,
    Robustness,
    Simulation,
    assemble,
    frequency_response_of,
    take,
)

if TYPE_CHECKING:
    import numpy.typing as npt

GridSource = Union[str, "os.PathLike[str]", Mapping[str, Any], Grid]
DesignSource = Union[Design, str, "os.PathLike[str]", None]


def simulate(
    design: DesignSource = None,
    scenario: str = "sine",
    *,
    mode: str | None = None,
    dt: float | None = None,
    gains: str | tuple[float, ...] | Mapping[str, float] | None = None,
    fault_at: float | None = None,
    amplitude_deg: float | None = None,
    amplitude_increments: float | None = None,
    frequency_hz: float | None = None,
    duration_s: float | None = None,
    step_at_s: float = 0.0,
    start: str = "crest",
    t_s: npt.ArrayLike | None = None,
    command: npt.ArrayLike | None = None,
    trace: bool = True,
    max_points: int = 5000,
    motor: Motor | None = None,
    fluid: Fluid | None = None,
    load: Load | None = None,
    aero: Aero | None = None,
    requirement: Requirement | None = None,
    limits: Limits | None = None,
    temperature_c: float | None = None,
    supply_voltage_v: float | None = None,
) -> Simulation:
    """Simulate one closed-loop run of the nonlinear plant (thesis section 3.12).

    ``design``: a :class:`Design`, a design-file path (its ``[controller]`` and
    ``[simulation]`` sections apply too) or ``None`` (the prototype); ``motor=`` … replace
    sections. ``scenario``: ``"sine"`` (``amplitude_deg`` / ``amplitude_increments``,
    default the requirement's ±20°; ``frequency_hz``, default the requirement's 3 Hz;
    ``start="crest"`` (at rest on the crest, the explorer's run) or ``"rest"`` (from
    neutral, the thesis's runs); scored over whole periods after the transient),
    ``"step"`` (``amplitude_*`` at ``step_at_s``) or ``"series"`` (``t_s`` and ``command``
    arrays, in degrees or, with ``amplitude_increments=…`` set, encoder increments).
    ``mode``: ``"single"`` (default), ``"active-active"`` (default when ``fault_at`` is
    given) or ``"active-damped"``; ``fault_at`` (active-active only) opens the second
    MEHA's bypass at that time. The defaults are those of ``meha-explore simulate``. ``dt``: fixed step (s,
    default chosen per design; above the stability limit: :class:`SimulationError`).
    ``gains``: ``None`` (the design file's ``[controller]``, else ``auto``), ``"auto"``,
    ``(kp_position_per_s, kp_speed_v_s_per_rad, ki_speed_v_per_rad)`` or a dict of the
    ``[controller]`` keys. ``trace``/``max_points``: record a decimated trace.
    ``temperature_c`` (°C) / ``supply_voltage_v`` (V): the operating condition (``[fluid]
    temperature_c``, ``[limits] supply_voltage_v``), as the CLI's ``--temperature-c`` /
    ``--supply-voltage-v``; ``None`` keeps the design's.

    Returns a :class:`Simulation` (``.metrics``, ``.trace``, ``.energy``,
    ``.to_pandas()``). The GIL is released during the run.
    """
    metrics, trace_cols, energy = _meha.simulate_run(
        design,
        scenario,
        mode=mode,
        dt=dt,
        gains=gains,
        fault_at=fault_at,
        amplitude_deg=amplitude_deg,
        amplitude_increments=amplitude_increments,
        frequency_hz=frequency_hz,
        duration_s=duration_s,
        step_at_s=step_at_s,
        start=start,
        t_s=t_s,
        command=command,
        trace=trace,
        max_points=max_points,
        motor=motor,
        fluid=fluid,
        load=load,
        aero=aero,
        requirement=requirement,
        limits=limits,
        temperature_c=temperature_c,
        supply_voltage_v=supply_voltage_v,
    )
    return Simulation(metrics=metrics, trace=trace_cols, energy=energy)


def frequency_response(
    design: DesignSource = None,
    *,
    mode: str | None = None,
    amplitude_deg: float | None = None,
    frequencies_hz: npt.ArrayLike | None = None,
    from_hz: float = 0.5,
    to_hz: float = 50.0,
    points: int = 21,
    gains: str | tuple[float, ...] | Mapping[str, float] | None = None,
    linear_only: bool = False,
    motor: Motor | None = None,
    fluid: Fluid | None = None,
    load: Load | None = None,
    aero: Aero | None = None,
    requirement: Requirement | None = None,
    limits: Limits | None = None,
    temperature_c: float | None = None,
    supply_voltage_v: float | None = None,
) -> FrequencyResponse:
    """The frequency response of one design, as ``meha-explore response`` reports it.

    The linearised closed loop δ/δ_cmd and, unless ``linear_only``, one crest-started sine
    run of the nonlinear plant per frequency at ``amplitude_deg`` (default the
    requirement's ±20°), with the three bandwidths of thesis sec. 2.2's criterion (gain
    ≥ 0.707 and lag ≤ 45°): linear, small-signal (±4°, Table 2-2) and large-signal (± the
    requirement's amplitude), searched to a 1 % bracket. ``frequencies_hz``: the table's
    frequencies (Hz), else ``points`` log-spaced from ``from_hz`` to ``to_hz``. ``mode``:
    ``"single"`` (default), ``"active-active"`` or ``"active-damped"``; ``gains`` as in
    :func:`simulate`; ``temperature_c`` / ``supply_voltage_v`` set the operating condition as
    in :func:`simulate`. Returns a :class:`FrequencyResponse` (``.columns``, ``.bandwidths``,
    ``.gains``, ``.margins``, ``.report``, ``.to_pandas()``). The GIL is released.
    """
    report, columns = _meha.frequency_response_run(
        design,
        mode=mode,
        amplitude_deg=amplitude_deg,
        frequencies_hz=frequencies_hz,
        from_hz=from_hz,
        to_hz=to_hz,
        points=points,
        gains=gains,
        linear_only=linear_only,
        motor=motor,
        fluid=fluid,
        load=load,
        aero=aero,
        requirement=requirement,
        limits=limits,
        temperature_c=temperature_c,
        supply_voltage_v=supply_voltage_v,
    )
    return frequency_response_of(report, columns)


def explore(grid: GridSource, threads: int | None = None, progress: bool = False) -> Exploration:
    """Evaluate every design of a grid in memory, as ``meha-explore GRID.toml`` does.

    ``grid``: a grid file path, a dict with the file's structure, or a :class:`Grid`.
    ``threads``: worker threads (default one per core; the result does not depend on it).
    ``progress``: report designs done and designs/s on ``sys.stderr``.

    Returns an :class:`Exploration`: ``.designs`` (every design, index order) and
    ``.pareto`` (the front, sorted by the first objective) as dicts of numpy columns named
    as the CSV files, ``.summary`` (``summary.json``), ``.to_pandas()``. The GIL is released
    while designs are evaluated; Ctrl-C stops the call between chunks (KeyboardInterrupt).
    Raises :class:`ConfigError` / :class:`DesignError` for a bad grid.
    """
    g = grid if isinstance(grid, Grid) else Grid(grid)
    t0 = time.perf_counter()
    designs, simulated = g.evaluate(0, len(g), threads=threads, progress=progress)
    return assemble(g, designs, simulated, wall_time_s=time.perf_counter() - t0, threads=threads)


def robustness(
    grid: GridSource,
    designs: Exploration | Mapping[str, Any] | Sequence[int] | None = None,
    *,
    samples: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
) -> Robustness:
    """Monte Carlo robustness of designs of a grid, as ``meha-explore robust`` computes it.

    Every design is evaluated at ``samples`` perturbations of the parameters of the grid's
    ``[uncertainty]`` section (seeded; the same samples for every design), each through the
    explorer's evaluation (sizing, every ``[conditions]`` condition and mode, constraints).
    ``designs``: ``None`` (the front of ``meha.explore(grid)``), an :class:`Exploration`
    (its front), columns with one entry per variable of the grid (a dict of arrays or a
    DataFrame, e.g. rows of ``Exploration.designs``; an ``index`` column is kept), or grid
    indices. ``samples`` / ``seed`` replace the section's. ``threads``: worker threads (the
    result does not depend on it).

    Returns a :class:`Robustness`: ``.table`` (robust.csv's columns: ``yield``, the samples
    by status, each objective's 5th/50th/95th percentile, ``failures``), ``.summary``,
    ``.to_pandas()``. Raises :class:`ConfigError` when the grid has no ``[uncertainty]``.
    """
    g = grid if isinstance(grid, Grid) else Grid(grid)
    keys = [name.split(".", 1)[1] for name, _ in g.axes]
    index: list[int] | None = None
    if designs is None:
        designs = explore(g, threads=threads)
    if isinstance(designs, Exploration):
        designs = designs.pareto
    if isinstance(designs, Mapping) or hasattr(designs, "columns"):
        cols: Any = designs
        missing = [k for k in keys if k not in cols]
        if missing:
            raise ConfigError(
                f"robustness: the designs have no column {missing[0]!r} (the grid's "
                f"variables: {', '.join(keys)})"
            )
        arrays = [np.asarray(cols[k], dtype=np.float64) for k in keys]
        n = len(arrays[0]) if arrays else (len(np.asarray(cols["index"])) if "index" in cols else 0)
        rows = [[float(a[i]) for a in arrays] for i in range(n)]
        if "index" in cols:
            index = [int(i) for i in np.asarray(cols["index"])]
    else:
        table, summary = g.robustness(
            None, index=[int(i) for i in designs], samples=samples, seed=seed, threads=threads
        )
        return Robustness(table=table, summary=summary)
    table, summary = g.robustness(rows, index=index, samples=samples, seed=seed, threads=threads)
    return Robustness(table=table, summary=summary)


def optimize(
    config: GridSource,
    *,
    population: int | None = None,
    generations: int | None = None,
    evaluations: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
    progress: bool = False,
) -> Optimization:
    """Search a file's design space with NSGA-II, as ``meha-explore SEARCH.toml`` does, in
    memory.

    ``config``: a file path, a dict with the file's structure, or a :class:`Grid`. Its
    variables (``{ min, max }`` continuous, ``{ min, max, integer = true }``, lists and
    lattices) are searched with its objectives and constraints; its ``[search]`` settings
    apply, and ``population``, ``generations`` *or* ``evaluations`` (the budget) and
    ``seed`` replace them (a grid file's variables are searched with the defaults: 100 ×
    100 generations, seed 0; a dict without a ``"search"`` table is searched with
    ``method = "nsga2"``, so it may hold ``{"min": a, "max": b}`` ranges). ``threads``: worker threads (default one per core; the result
    does not depend on it). ``progress``: report each generation on ``sys.stderr``.

    Every generation is one batch through the explorer's evaluation (sizing, the simulation
    lanes, every constraint): the rows are bitwise those of the CLI's ``designs.csv``.
    Returns an :class:`Optimization`: ``.designs`` (every evaluation), ``.pareto`` (the front
    of all evaluations), ``.summary`` (with its ``search`` object) and ``.history`` (per
    generation: evaluations, front size, hypervolume). The GIL is released while designs are
    evaluated; Ctrl-C stops between generations (KeyboardInterrupt). Raises
    :class:`ConfigError` for a bad file or argument.
    """
    if isinstance(config, Mapping) and "search" not in config:
        # A dict states what to search; `{ min, max }` needs the search method.
        config = {**config, "search": {"method": "nsga2"}}
    designs, _simulated, pareto, summary, history = _meha.optimize_run(
        config,
        population=population,
        generations=generations,
        evaluations=evaluations,
        seed=seed,
        threads=threads,
        progress=progress,
    )
    return Optimization(
        designs=designs, pareto=take(designs, pareto), summary=summary, history=history
    )


__version__: str = _meha.__version__

__all__ = [
    "Aero",
    "ConfigError",
    "Design",
    "DesignError",
    "Exploration",
    "Fluid",
    "FrequencyResponse",
    "Grid",
    "Limits",
    "Load",
    "MehaError",
    "Motor",
    "Optimization",
    "Requirement",
    "Robustness",
    "Simulation",
    "SimulationError",
    "display_unit",
    "explore",
    "frequency_response",
    "hypervolume",
    "optimize",
    "pareto_front",
    "robustness",
    "simulate",
    "size",
    "size_many",
]
