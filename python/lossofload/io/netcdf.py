"""Write results as NetCDF with whatever writer is installed: NetCDF4 through netCDF4
or h5netcdf (with h5py) when present, else NetCDF3 through lossofload's own writer
(`lossofload.io.netcdf3`: the file xarray writes through SciPy, without SciPy's
0.15-0.25 s import)."""
from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    import xarray as xr

#: the NetCDF writers: xarray's ``to_netcdf`` engines, and "netcdf3", ours
NetCDFEngine = Literal["netcdf4", "h5netcdf", "netcdf3", "scipy"]


def _engine() -> NetCDFEngine:
    if importlib.util.find_spec("netCDF4"):
        return "netcdf4"
    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        return "h5netcdf"
    return "netcdf3"


def to_netcdf(ds: xr.Dataset, path: str | Path, engine: NetCDFEngine | None = None) -> Path:
    """Write ``ds`` to ``path`` with ``engine`` (default: the first installed of the
    module docstring); returns the path. "netcdf3" is lossofload's NetCDF3 writer
    (64-bit offsets, as xarray's "scipy" engine writes it)."""
    path = Path(path)
    engine = engine or _engine()
    if engine == "netcdf3":
        from .netcdf3 import write_netcdf3

        return write_netcdf3(ds, path)
    ds.to_netcdf(path, engine=engine)
    return path
