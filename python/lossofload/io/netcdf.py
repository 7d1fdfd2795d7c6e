"""Write results as NetCDF with whatever writer is installed: NetCDF4 through netCDF4
or h5netcdf (with h5py) when present, else NetCDF3 through lossofload's own writer
(`lossofload.io.netcdf3`: the file xarray writes through SciPy, without SciPy's
0.15-0.35 s import). `open_netcdf` reads them back, whichever wrote them, with the reader
their format needs: NetCDF3 by lossofload's own, NetCDF4 by h5netcdf or netCDF4."""
from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    import xarray as xr

#: the NetCDF writers: xarray's ``to_netcdf`` engines, and "netcdf3", ours
NetCDFEngine = Literal["netcdf4", "h5netcdf", "netcdf3", "scipy"]
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def _installed(*modules: str) -> bool:
    return all(importlib.util.find_spec(m) is not None for m in modules)


def _engine() -> NetCDFEngine:
    if _installed("netCDF4"):
        return "netcdf4"
    if _installed("h5netcdf", "h5py"):
        return "h5netcdf"
    return "netcdf3"


def read_engine(path: str | Path) -> NetCDFEngine:
    """The reader of the NetCDF file ``path``, from its first bytes: "netcdf3"
    (lossofload's, `lossofload.io.netcdf3`) for NetCDF3 classic and 64-bit offset files,
    whoever wrote them; "h5netcdf" or "netcdf4" for NetCDF4 (HDF5); "netcdf4" for CDF-5.
    Raises InputError when the file is not NetCDF, or when the reader its format needs is
    not installed (with what to install)."""
    from ..errors import InputError

    with open(path, "rb") as f:
        magic = f.read(8)
    if magic[:3] == b"CDF" and magic[3:4] in (b"\x01", b"\x02"):
        return "netcdf3"
    hdf5 = magic == _HDF5_SIGNATURE
    if hdf5 or magic[:4] == b"CDF\x05":
        if hdf5 and _installed("h5netcdf", "h5py"):
            return "h5netcdf"
        if _installed("netCDF4"):
            return "netcdf4"
        kind, need = (("NetCDF4 (HDF5)", "h5netcdf: pip install 'lossofload[netcdf]'") if hdf5 else
                      ("NetCDF3 64-bit data (CDF-5)", "netCDF4: pip install netCDF4"))
        raise InputError(f"{path}: a {kind} file, and no reader for it is installed; reading it needs {need}")
    raise InputError(f"{path}: not a NetCDF file (it starts with {magic!r}, not CDF or HDF5)")


def _hdf5_described_size(path: str | Path) -> int | None:
    """The size in bytes an HDF5 file's superblock gives it (base address + end-of-file
    address; "HDF5 File Format Specification", Superblock, versions 0-3), or None when the
    superblock is not found (at 0, 512, 1024, ... bytes) or the file is too short for it."""
    with open(path, "rb") as f:
        data = f.read(4096)  # a user block is at most 2 kB in practice; the superblock is small
    at = 0
    while at + 8 <= len(data) and data[at:at + 8] != _HDF5_SIGNATURE:
        at = 512 if at == 0 else 2 * at
    if at + 8 > len(data):
        return None
    version = data[at + 8]
    if version in (0, 1):
        size, fields = data[at + 13], at + (24 if version == 0 else 28)
    elif version in (2, 3):
        size, fields = data[at + 9], at + 12
    else:
        return None
    if size not in (2, 4, 8) or fields + 3 * size > len(data):
        return None
    base = int.from_bytes(data[fields:fields + size], "little")
    end = int.from_bytes(data[fields + 2 * size:fields + 3 * size], "little")
    return base + end


def open_netcdf(path: str | Path, engine: NetCDFEngine | None = None) -> xr.Dataset:
    """The NetCDF file ``path`` as an xarray Dataset, loaded, read by ``engine`` (an
    xarray engine, or "netcdf3": lossofload's NetCDF3 reader; default: `read_engine`).
    A truncated file (shorter than its NetCDF3 header or HDF5 superblock says) raises an
    InputError with both sizes, whichever engines are installed: by default NetCDF3 goes to
    lossofload's reader, which checks it (xarray's netCDF4 engine reads a cut NetCDF3 file
    without a word), and the HDF5 superblock's size is checked here before any engine."""
    import xarray as xr

    from ..errors import InputError

    engine = engine or read_engine(path)
    if engine == "netcdf3":
        from .netcdf3 import read_netcdf3

        return read_netcdf3(path)
    described, actual = _hdf5_described_size(path), Path(path).stat().st_size
    if described is not None and actual < described:
        raise InputError(f"{path}: the NetCDF4 (HDF5) file is truncated ({actual} bytes, where its superblock "
                         f"describes {described}): it was cut short (an interrupted copy, download or write?); "
                         "get the whole file again")
    with xr.open_dataset(path, engine=engine) as ds:
        return ds.load()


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
