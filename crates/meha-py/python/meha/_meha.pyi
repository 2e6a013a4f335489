"""Type stub of meha's native module ``meha._meha`` (import ``meha``, not this module).

Checked against the built module by ``tests/test_stub.py``: every name, every signature and
every parameter class's field list must match.
"""

import os
from collections.abc import Iterable, Mapping
from typing import Any, ClassVar, Sequence, TypedDict, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ConfigError",
    "DesignError",
    "MehaError",
    "SimulationError",
    "Aero",
    "Design",
    "Fluid",
    "Limits",
    "Load",
    "Motor",
    "Requirement",
    "Grid",
    "frequency_response_run",
    "hypervolume",
    "optimize_run",
    "pareto_front",
    "pareto_order",
    "display_unit",
    "simulate_run",
    "size",
    "size_many",
    "_panic_for_tests",
    "__version__",
]

__version__: str

class MehaError(Exception):
    """Base class of every error meha raises on purpose."""

class ConfigError(MehaError):
    """Unusable input: file, TOML, unknown key, wrong type, simulation/grid setting."""

class DesignError(MehaError):
    """A design parameter outside its allowed range, or contradicting another."""

class SimulationError(MehaError):
    """The simulation diverged, or dt exceeds the design's stability limit."""

class _FieldInfo(TypedDict):
    """One field of a parameter class (``Design.fields()[key]``)."""

    default: float | str | None
    min: float
    max: float
    min_exclusive: bool
    integer: bool
    optional: bool
    range: str
    choices: list[str]

@final
class Design:
    """One MEHA design: transmission, pistons, lever, channels, accumulator, structure,
    friction and leakage, in user units (``lead_mm``). Config section ``[design]``.
    ``friction_model`` and ``channel_loss_model`` are model choices, given and read by
    name (``Design(friction_model="fixed")``)."""

    section: ClassVar[str]
    lead_mm: float
    gear_ratio: float
    motor_gear_teeth: float
    idler_gear_teeth: float
    idler_count: float
    gear_module_mm: float
    gear_face_width_mm: float
    input_piston_mm: float
    input_pistons_per_side: float
    output_piston_mm: float
    shaft_mm: float
    lever_mm: float
    neutral_length_mm: float
    input_stroke_margin_mm: float
    output_stroke_margin_mm: float
    channel_length_mm: float
    channel_mm: float
    bypass_length_mm: float
    bypass_mm: float
    channel_loss_coefficient: float
    bypass_loss_coefficient: float
    channel_loss_model: str
    accumulator_piston_mm: float
    accumulator_spring_n_per_mm: float
    accumulator_precompression_mm: float
    accumulator_safety_factor: float
    lever_breadth_mm: float
    lever_height_mm: float
    casing_wall_mm: float
    ballscrew_shaft_mm: float
    ballscrew_shaft_length_mm: float
    nut_mass_g: float
    steel_density_kg_per_m3: float
    casing_density_kg_per_m3: float
    friction_model: str
    seal_static_friction_n_per_mm: float
    seal_kinetic_friction_n_per_mm: float
    seal_pressure_friction_n_per_mm_mpa: float
    drivetrain_static_torque_mnm: float
    drivetrain_kinetic_torque_mnm: float
    input_static_friction_n: float
    input_kinetic_friction_n: float
    output_static_friction_n: float
    output_kinetic_friction_n: float
    stribeck_velocity_m_per_s: float
    internal_leakage_m3_per_pa_s: float
    external_leakage_m3_per_pa_s: float

    def __new__(cls, **fields: float | str) -> Design:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Design:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float | str]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float | str) -> Design:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float | str]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Motor:
    """The motor: Faulhaber 2232BX4 by default. Config section ``[motor]``."""

    section: ClassVar[str]
    resistance_ohm: float
    inductance_h: float
    torque_constant_nm_per_a: float
    back_emf_v_s_per_rad: float
    inertia_kg_m2: float
    no_load_speed_rpm: float
    mass_g: float
    diameter_mm: float

    def __new__(cls, **fields: float) -> Motor:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Motor:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float) -> Motor:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Fluid:
    """The hydraulic fluid. Config section ``[fluid]``."""

    section: ClassVar[str]
    viscosity_pa_s: float
    density_kg_per_m3: float
    bulk_modulus_pa: float
    thermal_expansion_per_k: float
    viscosity_40c_mm2_per_s: float
    viscosity_100c_mm2_per_s: float
    pour_point_c: float
    bulk_modulus_temperature_coefficient_per_k: float
    temperature_c: float | None

    def __new__(cls, **fields: float | None) -> Fluid:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Fluid:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float | None]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float | None) -> Fluid:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float | None]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Load:
    """The load at the output: hinge-moment slope and surface inertia. Config section ``[load]``."""

    section: ClassVar[str]
    hinge_moment_slope_nm_per_deg: float
    inertia_kg_m2: float

    def __new__(cls, **fields: float) -> Load:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Load:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float) -> Load:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Aero:
    """An aerodynamic control surface (eqs. 2-1..2-7); replaces ``Load.hinge_moment_slope_nm_per_deg``."""

    section: ClassVar[str]
    mach: float
    speed_of_sound_m_per_s: float
    air_density_kg_per_m3: float
    surface_area_m2: float
    aspect_ratio: float
    mean_chord_m: float
    hinge_line_m: float
    angle_of_attack_deg: float

    def __new__(cls, **fields: float) -> Aero:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Aero:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float) -> Aero:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Requirement:
    """The required motion (+-20 deg at 3 Hz by default). Config section ``[requirement]``."""

    section: ClassVar[str]
    amplitude_deg: float
    frequency_hz: float
    design_reduction_ratio: float

    def __new__(cls, **fields: float) -> Requirement:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Requirement:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float) -> Requirement:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Limits:
    """Supply, component ratings, strength and temperature limits. Config section ``[limits]``."""

    section: ClassVar[str]
    supply_voltage_v: float
    current_limit_a: float
    ballscrew_static_load_n: float
    ballscrew_dynamic_load_n: float
    ballscrew_speed_limit_rpm: float
    bearing_static_load_n: float
    seal_pressure_mpa: float
    casing_strength_mpa: float
    lever_strength_mpa: float
    gear_strength_mpa: float
    min_contact_ratio: float
    min_lever_mm: float
    temperature_nominal_c: float
    temperature_min_c: float
    temperature_max_c: float

    def __new__(cls, **fields: float) -> Limits:
        """Keys not given keep the prototype's values; raises ConfigError / DesignError."""
    @staticmethod
    def prototype() -> Limits:
        """The thesis prototype's values."""
    @staticmethod
    def fields() -> dict[str, _FieldInfo]:
        """Every field with its default and allowed range."""
    def to_dict(self) -> dict[str, float]:
        """Every field as ``{key: value}``."""
    def replace(self, **changes: float) -> Limits:
        """A validated copy with some fields changed."""
    def __dir__(self) -> list[str]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...


_DesignArg = Design | str | os.PathLike[str] | None

def size(
    design: _DesignArg = None,
    *,
    motor: Motor | None = None,
    fluid: Fluid | None = None,
    load: Load | None = None,
    aero: Aero | None = None,
    requirement: Requirement | None = None,
    limits: Limits | None = None,
    temperature_c: float | None = None,
    supply_voltage_v: float | None = None,
) -> dict[str, Any]:
    """Size one design: the object ``meha-explore size --json`` prints, as a dict."""

def size_many(
    designs: Iterable[Design] | Mapping[str, npt.ArrayLike],
    *,
    base: _DesignArg = None,
    motor: Motor | None = None,
    fluid: Fluid | None = None,
    load: Load | None = None,
    aero: Aero | None = None,
    requirement: Requirement | None = None,
    limits: Limits | None = None,
) -> dict[str, Any]:
    """Size many designs: numpy columns of every ``size()`` key, ``feasible``, ``violations``."""

def pareto_front(objectives: npt.ArrayLike, maximize: Sequence[bool]) -> npt.NDArray[np.int64]:
    """Row indices (ascending) of the non-dominated rows of an ``(n, m)`` objectives array."""

def pareto_order(
    objectives: npt.ArrayLike, maximize: Sequence[bool], index: npt.ArrayLike
) -> npt.NDArray[np.int64]:
    """The rows of ``pareto.csv`` in its order: the front, by first objective then index."""

def display_unit(name: str) -> tuple[str, str, float]:
    """``(label, unit, factor)``: how report.html shows a column (value × factor in unit)."""

_GridSource = str | os.PathLike[str] | Mapping[str, Any] | Grid

@final
class Grid:
    """A design grid (file, dict or TOML text): axes, modes, objectives, constraints."""

    def __new__(
        cls,
        source: _GridSource | None = None,
        *,
        text: str | None = None,
        path: str | os.PathLike[str] | None = None,
    ) -> Grid: ...
    def __len__(self) -> int: ...
    @property
    def name(self) -> str:
        """Grid name (``[grid] name``, default the file stem)."""
    @property
    def path(self) -> str:
        """The file it was read from (or ``<dict>``, ``<text>``)."""
    @property
    def text(self) -> str:
        """The grid's TOML text."""
    @property
    def sha256(self) -> str:
        """SHA-256 of the grid text."""
    @property
    def axes(self) -> list[tuple[str, npt.NDArray[np.float64]]]:
        """Axes in index order (the last varies fastest): ``[("section.key", values)]``."""
    @property
    def objectives(self) -> list[tuple[str, str]]:
        """``[(output name, "min" | "max")]``."""
    @property
    def modes(self) -> list[str]:
        """Simulated modes."""
    @property
    def columns(self) -> list[str]:
        """Column names of ``designs.csv`` / ``pareto.csv``."""
    @property
    def prototype_index(self) -> int | None:
        """Index of the thesis prototype in the grid, if it is on it."""
    def summary(self) -> dict[str, Any]:
        """The skeleton of ``summary.json`` for a whole run of this grid."""
    def evaluate(
        self,
        start: int = 0,
        stop: int | None = None,
        *,
        threads: int | None = None,
        progress: bool = False,
    ) -> tuple[dict[str, np.ndarray], int]:
        """Evaluate designs ``start..stop``: CSV columns as numpy arrays, and the number
        of designs simulated."""
    def robustness(
        self,
        designs: Sequence[Sequence[float]] | None = None,
        *,
        index: Sequence[int] | None = None,
        samples: int | None = None,
        seed: int | None = None,
        threads: int | None = None,
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """The Monte Carlo of ``[uncertainty]`` over ``designs`` (rows of variable values)
        or the grid's designs at ``index``: robust.csv's columns and the ``robust`` summary;
        see ``meha.robustness``."""
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, str]]: ...

def simulate_run(
    design: _DesignArg = None,
    scenario: str = "sine",
    *,
    mode: str | None = None,
    dt: float | None = None,
    gains: str | Sequence[float] | Mapping[str, float] | None = None,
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
) -> tuple[dict[str, float | None], dict[str, npt.NDArray[np.float64]], dict[str, float]]:
    """One closed-loop run: ``(metrics, trace columns, energy)``; see ``meha.simulate``."""

def frequency_response_run(
    design: _DesignArg = None,
    *,
    mode: str | None = None,
    amplitude_deg: float | None = None,
    frequencies_hz: npt.ArrayLike | None = None,
    from_hz: float = 0.5,
    to_hz: float = 50.0,
    points: int = 21,
    gains: str | Sequence[float] | Mapping[str, float] | None = None,
    linear_only: bool = False,
    motor: Motor | None = None,
    fluid: Fluid | None = None,
    load: Load | None = None,
    aero: Aero | None = None,
    requirement: Requirement | None = None,
    limits: Limits | None = None,
    temperature_c: float | None = None,
    supply_voltage_v: float | None = None,
) -> tuple[dict[str, Any], dict[str, npt.NDArray[np.float64]]]:
    """A design's frequency response: ``(report, columns)``; see ``meha.frequency_response``."""

def _panic_for_tests() -> None:
    """Panic in Rust on purpose (tests: a panic must surface as MehaError)."""

def hypervolume(
    objectives: npt.ArrayLike,
    maximize: Sequence[bool],
    ideal: Sequence[float],
    nadir: Sequence[float],
    reference: Sequence[float] | None = None,
) -> float:
    """Exact hypervolume of the rows of ``objectives``, normalised by ``ideal`` (0) and
    ``nadir`` (1), against ``reference`` (default 1.1 in each objective)."""

def optimize_run(
    source: _GridSource | None = None,
    *,
    text: str | None = None,
    path: str | os.PathLike[str] | None = None,
    population: int | None = None,
    generations: int | None = None,
    evaluations: int | None = None,
    seed: int | None = None,
    threads: int | None = None,
    progress: bool = False,
) -> tuple[
    dict[str, npt.NDArray[Any]],
    int,
    npt.NDArray[np.int64],
    dict[str, Any],
    dict[str, npt.NDArray[Any]],
]:
    """Search a file's variables (NSGA-II) in memory: designs, simulated count, pareto
    rows, summary, history (``meha.optimize`` builds on it)."""
