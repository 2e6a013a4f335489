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

from . import _meha
from ._meha import (
    Aero,
    ConfigError,
    Design,
    DesignError,
    Fluid,
    Limits,
    Load,
    MehaError,
    Motor,
    Requirement,
    SimulationError,
    size,
    size_many,
)

__version__: str = _meha.__version__

__all__ = [
    "Aero",
    "ConfigError",
    "Design",
    "DesignError",
    "Fluid",
    "Limits",
    "Load",
    "MehaError",
    "Motor",
    "Requirement",
    "SimulationError",
    "size",
    "size_many",
]
