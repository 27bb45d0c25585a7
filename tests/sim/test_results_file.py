"""The results file: written with netCDF4 (fast), read back with h5netcdf identical."""

from __future__ import annotations

import xarray as xr

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.results import write_dataset


def test_written_file_reads_back_identical_with_h5netcdf(tmp_path):
    data = build_simulation(
        load_scenario("edcs", ["vehicle.name=module-a", "duration=2.5"])
    ).run()
    assert data.attrs["status"] == "ok" and data.sizes["event"] >= 1  # string variables too
    path = tmp_path / "run.nc"
    write_dataset(data, path)
    assert not list(tmp_path.glob("*.tmp*"))  # atomic: only the final file is left
    with xr.open_dataset(path, engine="h5netcdf") as back:
        xr.testing.assert_identical(back.load(), data)
    # and the same file as the previous writer (h5netcdf) would have written it
    other = tmp_path / "h5netcdf.nc"
    data.to_netcdf(other, engine="h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as a, xr.open_dataset(other) as b:
        xr.testing.assert_identical(a.load(), b.load())
