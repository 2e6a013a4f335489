"""The parameter classes: construction, validation, round trips."""

from __future__ import annotations

import copy
import math
import pickle

import pytest

import meha

CLASSES = [
    meha.Design,
    meha.Motor,
    meha.Fluid,
    meha.Load,
    meha.Aero,
    meha.Requirement,
    meha.Limits,
]


def changed(cls: type) -> dict[str, float | str]:
    """A valid non-prototype value for every field: the middle of its range (whole for
    counts), kept consistent with the cross-field rules by starting from the defaults."""
    out: dict[str, float | str] = {}
    for key, info in cls.fields().items():
        if info["choices"]:
            # A model choice: another of its names.
            out[key] = next(c for c in info["choices"] if c != info["default"])
            continue
        lo, hi, d = info["min"], info["max"], info["default"]
        if info["optional"]:  # absent by default: any value in range is a change
            out[key] = (lo + hi) / 4
            continue
        v = d + 1.0 if info["integer"] else d * 1.01 if d != 0 else (lo + hi) / 4
        out[key] = min(max(v, lo), hi)

    return out


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
class TestRoundTrips:
    def test_prototype_equals_defaults(self, cls: type) -> None:
        p = cls.prototype()
        assert p == cls()
        assert p.to_dict() == {k: f["default"] for k, f in cls.fields().items()}
        assert repr(p) == f"{cls.__name__}()"

    def test_dict_round_trip(self, cls: type) -> None:
        values = changed(cls)
        p = cls(**values)
        assert p.to_dict() == values
        assert cls(**p.to_dict()) == p
        assert p != cls.prototype()
        for key, v in values.items():
            assert getattr(p, key) == v
            assert key in dir(p)

    def test_optional_fields_are_absent_by_default(self, cls: type) -> None:
        p = cls.prototype()
        for key, info in cls.fields().items():
            if not info["optional"]:
                continue
            assert info["default"] is None and getattr(p, key) is None
            set_ = p.replace(**{key: info["max"]})
            assert getattr(set_, key) == info["max"]
            assert key in repr(set_)
            assert eval(repr(set_), {cls.__name__: cls}) == set_
            assert set_.replace(**{key: None}) == p  # None makes it absent again
            q = pickle.loads(pickle.dumps(set_))
            assert q == set_

    def test_replace_pickle_copy_repr(self, cls: type) -> None:
        key, info = next(iter(cls.fields().items()))
        v = info["default"] + 1.0 if info["integer"] else info["default"] * 1.5 + 0.25
        v = min(v, info["max"])
        p = cls.prototype().replace(**{key: v})
        assert getattr(p, key) == v
        assert cls.prototype() == cls()  # replace made a copy
        for q in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p)):
            assert q == p and type(q) is cls
        assert eval(repr(p), {cls.__name__: cls}) == p

    def test_frozen(self, cls: type) -> None:
        p = cls.prototype()
        key = next(iter(cls.fields()))
        with pytest.raises(AttributeError):
            setattr(p, key, 1.0)

    def test_unknown_key_is_config_error_with_hint(self, cls: type) -> None:
        key = next(iter(cls.fields()))
        with pytest.raises(meha.ConfigError, match=f"did you mean `{key}`"):
            cls(**{key + "x": 1.0})
        with pytest.raises(meha.ConfigError, match="unknown key"):
            cls.prototype().replace(**{"zzzzzzzzzzzzzzzzzzzz": 1.0})

    def test_wrong_type_is_config_error(self, cls: type) -> None:
        key = next(iter(cls.fields()))
        for bad in ("1.0", None, True, [1.0]):
            with pytest.raises(meha.ConfigError, match=key):
                cls(**{key: bad})

    def test_out_of_range_is_design_error_naming_field_value_range(self, cls: type) -> None:
        for key, info in cls.fields().items():
            if info["choices"]:
                continue  # names, not numbers: test_model_choices_are_names
            bad = info["max"] * 2 + 1
            with pytest.raises(meha.DesignError) as e:
                cls(**{key: bad})
            msg = str(e.value)
            assert key in msg and info["range"] in msg and f"[{cls.section}]" in msg
            with pytest.raises(meha.DesignError, match="finite"):
                cls(**{key: math.nan})


def test_integer_fields_and_cross_field_rules() -> None:
    with pytest.raises(meha.DesignError, match="whole number"):
        meha.Design(motor_gear_teeth=12.5)
    assert meha.Design(motor_gear_teeth=13).motor_gear_teeth == 13.0
    with pytest.raises(meha.DesignError, match="static friction"):
        meha.Design(input_kinetic_friction_n=500.0)
    with pytest.raises(meha.DesignError, match="temperature"):
        meha.Limits(temperature_min_c=60.0)
    # DesignError and ConfigError are MehaErrors and distinct.
    assert issubclass(meha.DesignError, meha.MehaError)
    assert issubclass(meha.ConfigError, meha.MehaError)
    assert issubclass(meha.SimulationError, meha.MehaError)
    assert not issubclass(meha.DesignError, meha.ConfigError)


def test_model_choices_are_names() -> None:
    d = meha.Design(friction_model="fixed", channel_loss_model="quadratic")
    assert d.friction_model == "fixed" and d.channel_loss_model == "quadratic"
    assert meha.Design().friction_model == "seals"
    assert meha.Design.fields()["friction_model"]["choices"] == ["fixed", "seals"]
    assert repr(d) == "Design(channel_loss_model='quadratic', friction_model='fixed')"
    assert eval(repr(d), {"Design": meha.Design}) == d
    with pytest.raises(meha.ConfigError, match='friction_model = "fixd": unknown choice'):
        meha.Design(friction_model="fixd")
    with pytest.raises(meha.ConfigError, match="expected a name"):
        meha.Design(friction_model=0)
    # The choice reaches the plant: the prototype's friction losses differ between the models
    # (the seal model adds pressure friction to the same zero-pressure forces).
    def friction_j(**kw: float | str) -> float:
        e = meha.simulate(meha.Design(**kw), trace=False).energy
        return e["friction_input_j"] + e["friction_output_j"]

    assert friction_j() > friction_j(friction_model="fixed")


def test_numpy_scalars_are_numbers() -> None:
    import numpy as np
    assert meha.Design(lever_mm=np.float32(25.0)).lever_mm == 25.0
    assert meha.Design(motor_gear_teeth=np.int64(14)).motor_gear_teeth == 14.0


def test_unknown_attribute() -> None:
    with pytest.raises(AttributeError, match="did you mean `lever_mm`"):
        meha.Design.prototype().lever_m  # noqa: B018


def test_a_rust_panic_is_a_meha_error() -> None:
    from meha import _meha

    with pytest.raises(meha.MehaError, match="internal error.*deliberate panic") as e:
        _meha._panic_for_tests()
    assert type(e.value) is meha.MehaError


def test_fluid_temperature_key_and_cross_field_rule() -> None:
    f = meha.Fluid()
    assert f.temperature_c is None and f.to_dict()["temperature_c"] is None
    assert meha.Fluid(temperature_c=-40).temperature_c == -40.0
    # Absolute zero and below are refused, naming key, value and range.
    for bad in ("-273.15", "-300"):
        with pytest.raises(meha.DesignError, match=rf"temperature_c = {bad}:.*\(-273.15, 200\]"):
            meha.Fluid(temperature_c=float(bad))
    # The 100 °C viscosity must lie below the 40 °C one.
    with pytest.raises(meha.DesignError, match=r"viscosity_100c_mm2_per_s = 40.*\[2, 32\)"):
        meha.Fluid(viscosity_100c_mm2_per_s=40.0)
    with pytest.raises(meha.DesignError, match=r"viscosity_40c_mm2_per_s = 0.*\[2, 100000\]"):
        meha.Fluid(viscosity_40c_mm2_per_s=0.0)
