"""Write results as NetCDF with whatever writer is installed: NetCDF4 through netCDF4
or h5netcdf (with h5py) when present, else NetCDF3 through scipy (always present)."""
from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    import xarray as xr

#: the NetCDF writers xarray's ``to_netcdf`` takes
NetCDFEngine = Literal["netcdf4", "scipy", "h5netcdf"]


def _engine() -> NetCDFEngine:
    if importlib.util.find_spec("netCDF4"):
        return "netcdf4"
    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        return "h5netcdf"
    return "scipy"


def to_netcdf(ds: xr.Dataset, path: str | Path, engine: NetCDFEngine | None = None) -> Path:
    """Write ``ds`` to ``path`` with ``engine`` (default: the first installed of the
    module docstring); returns the path."""
    path = Path(path)
    ds.to_netcdf(path, engine=engine or _engine())
    return path
