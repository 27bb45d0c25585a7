"""tramdyn.drive: wheel-hub PMSM drives and the three control layers of the paper.

* :mod:`~tramdyn.drive.pmsm`: the motor in its (d, q) frame (paper eq. 2);
* :mod:`~tramdyn.drive.dcs`: Drive Control System (vector control, two per-unit PI current
  controllers, saturations, anti-windup) and the drive-state layout :class:`DriveLayout`;
* :mod:`~tramdyn.drive.escs`: Electric Shaft Control System (PID on an axle's speed
  difference, +-dT on the driver torque);
* :mod:`~tramdyn.drive.edcs`: Electronic Differential Control System (per-bogie switching
  logic, discrete, once per step);
* :mod:`~tramdyn.drive.torque_program`: driver torque programs;
* :mod:`~tramdyn.drive.parameters`: the YAML parameter sets (``drive-hub-motor``).

Kernels are numba functions on plain float64 arrays; equations, tuning and parameters are in
docs/drive.md.
"""

from tramdyn.drive.dcs import (
    DriveLayout,
    drive_derivatives,
    drive_power,
    drive_voltages,
    steady_drive_state,
)
from tramdyn.drive.edcs import EdcsBuffers, edcs_parameter_array, edcs_update, event_capacity
from tramdyn.drive.escs import (
    drive_system_derivatives,
    escs_references,
    initialise_escs_state,
)
from tramdyn.drive.parameters import DriveParameters, load_drive
from tramdyn.drive.torque_program import TorqueProgram, driver_torque, torque_program_from_spec

__all__ = [
    "DriveLayout",
    "DriveParameters",
    "EdcsBuffers",
    "TorqueProgram",
    "drive_derivatives",
    "drive_power",
    "drive_system_derivatives",
    "drive_voltages",
    "driver_torque",
    "edcs_parameter_array",
    "edcs_update",
    "event_capacity",
    "escs_references",
    "initialise_escs_state",
    "load_drive",
    "steady_drive_state",
    "torque_program_from_spec",
]
