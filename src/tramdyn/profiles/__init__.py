"""Wheel and rail profiles: the canonical profile type, built-in profiles and file readers."""

from tramdyn.profiles.base import Profile, ProfileSamples
from tramdyn.profiles.grooved import RI60N, GroovedRailDimensions, grooved_rail
from tramdyn.profiles.library import (
    MANCHESTER_SETUP,
    TRAM_SETUP,
    ContactJump,
    FlangeClearances,
    WheelRailSetup,
    centre_rail_head,
    distances_to_profile,
    flange_clearances,
    gauge_point_y,
    incline,
    load_profile,
    profile_names,
    rail_in_track,
    tread_flange_jump,
    wheel_in_track,
    wheel_rest_height,
)
from tramdyn.profiles.plot import plot_profiles
from tramdyn.profiles.readers import read_csv_profile, read_simpack, write_csv_profile
from tramdyn.profiles.standard import s1002, uic60
from tramdyn.profiles.tram_wheel import (
    TRAM_WHEEL,
    TRAM_WHEEL_WORN,
    TramWheelDimensions,
    tram_wheel,
    tram_wheel_worn,
)
from tramdyn.profiles.zones import DEFAULT_TREAD_START_SLOPE, default_tread_start_y

__all__ = [
    "DEFAULT_TREAD_START_SLOPE",
    "MANCHESTER_SETUP",
    "RI60N",
    "TRAM_SETUP",
    "TRAM_WHEEL",
    "TRAM_WHEEL_WORN",
    "ContactJump",
    "FlangeClearances",
    "GroovedRailDimensions",
    "Profile",
    "ProfileSamples",
    "TramWheelDimensions",
    "WheelRailSetup",
    "centre_rail_head",
    "default_tread_start_y",
    "distances_to_profile",
    "flange_clearances",
    "gauge_point_y",
    "grooved_rail",
    "incline",
    "load_profile",
    "plot_profiles",
    "profile_names",
    "rail_in_track",
    "read_csv_profile",
    "read_simpack",
    "s1002",
    "tram_wheel",
    "tram_wheel_worn",
    "tread_flange_jump",
    "uic60",
    "wheel_in_track",
    "wheel_rest_height",
    "write_csv_profile",
]
