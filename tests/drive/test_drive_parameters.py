"""The packaged drive set against the issue's requirements, the kernel arrays, the refusals."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from tramdyn.drive import dcs, edcs, escs
from tramdyn.drive.parameters import (
    DEFAULT_DRIVE,
    DriveParameters,
    drive_from_mapping,
    drive_names,
    drive_parameter_table,
    load_drive,
)
from tramdyn.errors import InputError

FILE = Path(__file__).resolve().parents[2] / "src" / "tramdyn" / "params" / "drive-hub-motor.yaml"
RAW = yaml.safe_load(FILE.read_text(encoding="utf-8"))

WHEEL_RADIUS = 0.33
TOP_SPEED = 70.0 / 3.6


def bad(path: str, value) -> dict:
    data = copy.deepcopy(RAW)
    node = data
    *parents, last = path.split(".")
    for part in parents:
        node = node[part]
    node[last] = value
    return data


def error(data: dict) -> InputError:
    with pytest.raises(InputError) as info:
        drive_from_mapping(data)
    assert "\n" not in str(info.value) and str(info.value).startswith(info.value.field)
    return info.value


def test_packaged_set_loads():
    assert drive_names()[0] == DEFAULT_DRIVE == "drive-hub-motor"
    drive = load_drive()
    assert isinstance(drive, DriveParameters)
    assert load_drive(FILE) == drive


def test_torque_limit_is_the_continuous_rating_at_40_km_h():
    """The torque of the 46.6 kW continuous rating at 40 km/h (the file's reasoning), within the
    current limit, and enough for the paper's 0.9 m/s^2 braking with room for the shaft."""
    drive = load_drive()
    m = drive.motor
    rated = m.continuous_power.value / ((40.0 / 3.6) / WHEEL_RADIUS)
    assert rated == pytest.approx(1384.0, abs=1.0)
    assert m.torque_limit.value == pytest.approx(rated, rel=0.02)
    assert m.torque_limit.value <= m.current_limit.value * drive.torque_constant
    assert m.current_limit.value * drive.torque_constant < 1.1 * m.torque_limit.value
    braking = 863.1  # [N m] per wheel, 0.9 m/s^2 at full load (docs/sweep.md)
    assert m.torque_limit.value - braking > 500.0
    # 16 wheels: a tram's service acceleration, not more (1.2 - 1.8 m/s^2 at tare, 41.6 t)
    assert 1.2 < 16 * m.torque_limit.value / WHEEL_RADIUS / 41600.0 < 1.8


def test_escs_output_range_lets_the_request_exceed_what_the_drives_apply():
    """The request range D = output_range x limit reaches opposite limits from any driver torque
    (D >= 2 limit) and bounds the EDCS threshold from above (the largest request difference)."""
    drive = load_drive()
    limit = drive.motor.torque_limit.value
    assert drive.escs_output_limit == drive.escs.output_range.value * limit >= 2.0 * limit
    assert drive.edcs.torque_threshold.value < 2.0 * drive.escs_output_limit
    assert drive.escs_array()[escs.E_OUTPUT_LIMIT] == drive.escs_output_limit
    too_high = drive.with_values  # a threshold at the largest request difference is refused
    with pytest.raises(InputError, match="edcs.torque_threshold"):
        too_high({"edcs.torque_threshold": 2.0 * drive.escs_output_limit})


def test_back_emf_fits_the_supply_at_top_speed_with_i_d_zero():
    drive = load_drive()
    speed = TOP_SPEED / WHEEL_RADIUS
    emf = drive.back_emf(speed)
    assert emf == pytest.approx(16 * 0.32 * speed)
    assert emf < 0.75 * drive.voltage_limit
    assert drive.voltage_limit == pytest.approx(600.0 / math.sqrt(2.0))
    # even the full torque fits at top speed with i_d = 0
    m = drive.motor
    i_q = m.torque_limit.value / drive.torque_constant
    v_q = m.resistance.value * i_q + emf
    v_d = -m.pole_pairs.value * speed * m.inductance.value * i_q
    assert math.hypot(v_d, v_q) < drive.voltage_limit


def test_current_loop_tuning():
    drive = load_drive()
    assert drive.current_loop_time_constant == pytest.approx(1e-3, rel=1e-5)
    assert abs(drive.current_loop_cancellation_error) < 1e-5
    # tracking time of both anti-windups equal to the integral time kp/ki
    assert drive.dcs.tracking_time.value == pytest.approx(
        drive.dcs.kp.value / drive.dcs.ki.value, rel=1e-5)
    assert drive.escs.tracking_time.value == pytest.approx(
        drive.escs.kp.value / drive.escs.ki.value, rel=1e-9)


def test_arrays_carry_the_values():
    drive = load_drive()
    a = drive.drive_array()
    assert a.shape == (dcs.N_DRIVE_PARAMS,)
    assert a[dcs.P_RESISTANCE] == 0.03 and a[dcs.P_POLE_PAIRS] == 16
    assert a[dcs.P_VOLTAGE_LIMIT] == pytest.approx(424.264, rel=1e-6)
    assert a[dcs.P_TRACKING_RATE] == pytest.approx(1 / drive.dcs.tracking_time.value)
    assert a[dcs.P_DECOUPLING] == 1.0
    e = drive.escs_array()
    assert e.shape == (escs.N_ESCS_PARAMS,)
    assert e[escs.E_TORQUE_LIMIT] == drive.motor.torque_limit.value
    c = drive.edcs_array(1.0 / 3000.0)
    # the default criterion 'tolerant' averages over tangent_window (0.5 s), 'paper' over 2 s
    assert drive.edcs.criterion.value == "tolerant"
    assert c[edcs.C_WINDOW_SAMPLES] == 1500
    paper = drive.with_values({"edcs.criterion": "paper"})
    assert paper.edcs_array(1.0 / 3000.0)[edcs.C_WINDOW_SAMPLES] == 6000
    assert c[edcs.C_OFF_RATE] == pytest.approx(10.0)
    smooth = drive.with_values({"edcs.switching": "smooth", "edcs.ramp_rate": 0.5})
    assert smooth.edcs_array(1e-3)[edcs.C_OFF_RATE] == 0.5
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(e))


def test_every_leaf_has_a_source_and_the_table_lists_it():
    drive = load_drive()
    table = drive_parameter_table(drive)
    for key, leaf in drive.leaves().items():
        assert leaf.source
        assert f"`{key}`" in table


def test_with_values_overrides_and_rechecks():
    drive = load_drive()
    changed = drive.with_values({"edcs.hold_time": 0.4, "escs.ki": 2e6})
    assert changed.edcs.hold_time.value == 0.4 and changed.escs.ki.value == 2e6
    assert "overridden" in changed.edcs.hold_time.source
    with pytest.raises(InputError) as info:
        drive.with_values({"edcs.hold_tme": 0.4})
    assert "hold_time" in str(info.value)
    with pytest.raises(InputError) as info:
        drive.with_values({"escs.kp": -1.0})
    assert info.value.field == "escs.kp"


# ----------------------------------------------------------------------------------------------
# refusals
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("path, value, field", [
    ("escs.kp.value", -3e4, "escs.kp"),
    ("escs.ki.value", -1.0, "escs.ki"),
    ("escs.kd.value", -6.0, "escs.kd"),
    ("dcs.kp.value", -0.5, "dcs.kp"),
    ("dcs.kp.value", 0.0, "dcs.kp"),
    ("dcs.ki.value", -31.8, "dcs.ki"),
    ("motor.torque_limit.value", 0.0, "motor.torque_limit"),
    ("motor.torque_limit.value", -2200.0, "motor.torque_limit"),
    ("motor.torque_limit.value", 2000.0, "motor.torque_limit"),  # beyond the current limit
    ("motor.resistance.value", 0.0, "motor.resistance"),
    ("motor.pole_pairs.value", 2.5, "motor.pole_pairs"),
    ("motor.magnet_flux.value", 0.5, "motor.magnet_flux"),  # back-EMF 471 V > 424 V
    ("edcs.torque_threshold.value", -4000.0, "edcs.torque_threshold"),
    ("edcs.torque_threshold.value", 5600.0, "edcs.torque_threshold"),  # = 2 x output limit
    ("edcs.speed_threshold.value", -0.05, "edcs.speed_threshold"),
    ("edcs.hold_time.value", -0.5, "edcs.hold_time"),
    ("edcs.switch_off_time.value", -0.1, "edcs.switch_off_time"),
    ("edcs.average_window.value", 0.0, "edcs.average_window"),
    ("edcs.ramp_rate.value", 0.0, "edcs.ramp_rate"),
    ("edcs.switching.value", "instant", "edcs.switching"),
    ("edcs.average.value", 3, "edcs.average"),
    ("dcs.decoupling.value", "yes", "dcs.decoupling"),
    ("motor.resistance.unit", "mohm", "motor.resistance.unit"),
    ("escs.ki.unit", "N m", "escs.ki.unit"),
    ("motor.inductance.value", "big", "motor.inductance"),
    ("motor.inductance.source", "a catalogue", "motor.inductance.source"),
    ("motor.inductance.source", "", "motor.inductance.source"),
])
def test_bad_values_name_the_dotted_key(path, value, field):
    assert error(bad(path, value)).field == field


def test_both_shaft_gains_zero_is_refused():
    data = bad("escs.kp.value", 0.0)
    data["escs"]["ki"]["value"] = 0.0
    assert error(data).field == "escs.kp"


def test_unknown_and_missing_keys():
    data = copy.deepcopy(RAW)
    data["motor"]["resistence"] = data["motor"].pop("resistance")
    e = error(data)
    assert e.field == "motor.resistence" and "resistance" in str(e)
    data = copy.deepcopy(RAW)
    del data["edcs"]["hold_time"]
    assert error(data).field == "edcs.hold_time"
    data = copy.deepcopy(RAW)
    data["escs"] = 5
    assert error(data).field == "escs"


def test_bad_files(tmp_path):
    with pytest.raises(InputError) as info:
        load_drive("no-such-drive")
    assert info.value.field == "drive.parameters"
    with pytest.raises(InputError):
        load_drive(tmp_path / "missing.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("motor: [1, 2\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        load_drive(broken)
    assert info.value.field == "drive file"
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n", encoding="utf-8")
    with pytest.raises(InputError):
        load_drive(listed)
