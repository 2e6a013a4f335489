"""meha: design Miniature Electro-Hydrostatic Actuators (MEHA) for UAV control surfaces.

The analytical sizing of the thesis (chapters 3-4), the nonlinear closed-loop plant
(section 3.12) and the design-space explorer of the ``meha-explore`` CLI, as Python
objects, dicts and numpy arrays::

    import meha

    d = meha.Design.prototype().replace(lever_mm=25.0)
    report = meha.size(d)                      # dict, the keys of `meha-explore size --json`
    sim = meha.simulate(d, scenario="sine")    # .metrics (dict), .trace (numpy columns)
    res = meha.explore("examples/small.toml")  # .designs, .pareto, .summary, .to_pandas()

Every parameter uses the config file's key, with its unit in the name (``lead_mm``,
``bulk_modulus_pa``). Errors are :class:`MehaError` subclasses: :class:`ConfigError`
(unusable input), :class:`DesignError` (a parameter out of range) and
:class:`SimulationError` (the simulation failed). Long calls release the GIL and can be
interrupted with Ctrl-C. See ``docs/PYTHON.md``.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from typing import Any, Union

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
    pareto_front,
    size,
    size_many,
)
from ._results import Exploration, Simulation, assemble

GridSource = Union[str, "os.PathLike[str]", Mapping[str, Any], Grid]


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


__version__: str = _meha.__version__

__all__ = [
    "Aero",
    "ConfigError",
    "Design",
    "DesignError",
    "Exploration",
    "Fluid",
    "Grid",
    "Limits",
    "Load",
    "MehaError",
    "Motor",
    "Requirement",
    "Simulation",
    "SimulationError",
    "explore",
    "pareto_front",
    "size",
    "size_many",
]
