"""The shared leaf types and readers of the parameter sets (tramdyn.params): one kind means the
same in every set, and the vehicle and drive loaders refuse the same fault with the same line."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from tramdyn.drive.parameters import DriveParameters, load_drive
from tramdyn.errors import InputError
from tramdyn.params.types import (
    Current,
    Length,
    Node,
    Quantity,
    Setting,
    choice,
    expected_units,
    input_error,
)
from tramdyn.vehicle.parameters import VehicleParameters, load_vehicle


class _Small(Node):
    """A two-leaf schema built from the shared kinds, as a parameter set would."""

    gauge: Length
    current: Current
    mode: choice(("step", "smooth"))


def _error(data: dict) -> InputError:
    with pytest.raises(ValidationError) as info:
        _Small.model_validate(data)
    return input_error(info.value, _Small, "small")


GOOD = {
    "gauge": {"value": 1.435, "unit": "m", "source": "assumption: standard gauge"},
    "current": {"value": 300, "unit": "A", "source": "assumption: a round number"},
    "mode": {"value": "step", "source": "assumption: the paper's"},
}


@pytest.mark.parametrize(
    "key, leaf, text",
    [
        ("gauge", {"value": -1.0, "unit": "m", "source": "x"}, "gauge = -1.0: must be positive"),
        ("gauge", {"value": 1.0, "unit": "mm", "source": "x"},
         "gauge.unit = 'mm': must be 'm'"),
        ("gauge", {"value": "wide", "unit": "m", "source": "x"},
         "gauge = 'wide': must be a number"),
        ("gauge", {"value": 1.0, "unit": "m", "source": " "},
         "gauge.source = ' ': must be a non-empty text: a key of sources (plus page or table) "
         "or 'assumption: ...'"),
        ("current", {"value": 1.0, "unit": "A", "source": "x", "sorce": "y"},
         "current.sorce = 'y': must be a known key (did you mean 'source'?)"),
        ("mode", {"value": "ramp", "source": "x"}, "mode = 'ramp': must be 'step' or 'smooth'"),
    ],
)
def test_a_bad_leaf_is_one_line_naming_key_value_and_what_is_allowed(key, leaf, text):
    assert str(_error({**GOOD, key: leaf})) == text


def test_good_leaves_keep_their_si_value_and_unit():
    small = _Small.model_validate(GOOD)
    assert isinstance(small.gauge, Quantity) and small.gauge.value == 1.435
    assert isinstance(small.mode, Setting) and small.mode.value == "step"
    assert expected_units(_Small) == {"gauge": "m", "current": "A"}


def test_a_kind_has_one_unit_in_every_set():
    """The kinds are shared: the drive's inertia, length and rotational damping carry the
    units of the vehicle's."""
    units = {**expected_units(VehicleParameters), **expected_units(DriveParameters)}
    assert units["bodies.bogie.mass"] == "kg"
    assert units["motor.rotor_inertia"] == units["bodies.wheel.spin_inertia"] == "kg m^2"
    assert units["design.wheel_radius"] == units["contact.nominal_radius"] == "m"
    assert units["escs.kp"] == units["suspension.articulation.roll_damping"] == "N m s/rad"


@pytest.mark.parametrize(
    "text, allowed",
    [
        ("motor: [1, 2\n", "valid YAML (expected ',' or ']', but got '<stream end>' at line 2, "
                           "column 1)"),
        ("- 1\n- 2\n", "a YAML mapping of parameter names to values (it holds a list)"),
        ("", "a YAML mapping of parameter names to values (it holds nothing)"),
    ],
)
def test_the_vehicle_and_the_drive_loader_refuse_a_bad_file_alike(tmp_path, text, allowed):
    path = tmp_path / "set.yaml"
    path.write_text(text, encoding="utf-8")
    for loader, what in ((load_vehicle, "vehicle file"), (load_drive, "drive file")):
        with pytest.raises(InputError) as info:
            loader(path)
        assert (info.value.field, info.value.allowed) == (what, allowed)
