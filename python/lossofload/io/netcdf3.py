"""A NetCDF3 writer and reader of our own. The writer makes the classic format with
64-bit offsets (CDF-2, what SciPy's writer gives xarray as ``NETCDF3_64BIT``), for the
results of a run or a study; the reader (`read_netcdf3`) reads CDF-1 and CDF-2 files,
record variables included, whoever wrote them, and gives the Dataset that xarray gives
through SciPy (the same CF decoding, ``xarray.decode_cf``).

Why not SciPy's: ``import scipy.io`` loads its MATLAB reader, ``scipy.sparse`` and the
array-API layer (which imports ``numpy.f2py`` and ``numpy.testing``): 0.15-0.35 s of a
1.5 s demo, against about 2 ms for this module. The file is the same NetCDF3 that
xarray writes through SciPy: the variables and attributes are encoded by xarray's own CF
and NetCDF3 encoders (``xarray.conventions``, ``xarray.backends.netcdf3``), and only the
bytes are laid out here, after the format specification ("The NetCDF Classic Format
Specification", NetCDF Users Guide, Appendix: file format; big-endian throughout):

    header  = magic numrecs dim_list gatt_list var_list
    magic   = 'C' 'D' 'F' 0x02              (version 2: 64-bit offsets)
    numrecs = 0                              (no record dimension is written)
    dim_list, gatt_list, var_list = ABSENT | tag nelems [element ...]
    name    = nelems chars, padded to 4 bytes
    attr    = name nc_type nelems values, padded to 4 bytes
    var     = name ndims [dimid ...] vatt_list nc_type vsize begin (8-byte offset)
    data    = each variable's values at its begin, in order, padded to 4 bytes

Names are UTF-8, as the specification has them (netCDF-C reads them so; SciPy's reader
decodes them as latin-1, so a non-ASCII name comes back garbled through it, and SciPy's
writer cannot write most of them). tests/test_netcdf3.py reads the files with xarray
through SciPy and compares them with xarray's own SciPy-written ones.
"""
from __future__ import annotations

import struct
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:
    import xarray as xr

_MAGIC = b"CDF\x02"
_NC_DIMENSION, _NC_VARIABLE, _NC_ATTRIBUTE = 0x0A, 0x0B, 0x0C
#: NetCDF3 external types by NumPy dtype (big-endian on disk).
_NC_TYPES = {np.dtype("int8"): 1, np.dtype("S1"): 2, np.dtype("int16"): 3, np.dtype("int32"): 4,
             np.dtype("float32"): 5, np.dtype("float64"): 6}
_NC_CHAR = 2
#: A variable's vsize is a non-negative 32-bit INT: its bytes, padded to 4.
MAX_VARIABLE_BYTES = 2**31 - 4


def _pad(n: int) -> int:
    return -n % 4


def _name(name: str) -> bytes:
    raw = name.encode("utf-8")
    return struct.pack(">i", len(raw)) + raw + b"\0" * _pad(len(raw))


def _values(value: Any, what: str) -> tuple[int, int, bytes]:
    """(nc_type, nelems, bytes padded to 4) of an encoded attribute value or data array."""
    if isinstance(value, bytes):
        return _NC_CHAR, len(value), value + b"\0" * _pad(len(value))
    array = np.asarray(value)
    nc_type = _NC_TYPES.get(array.dtype.newbyteorder("="))
    if nc_type is None:
        raise InputError(f"NetCDF3 writer: {what} has dtype {array.dtype}, which NetCDF3 cannot hold after xarray's "
                         "encoding; convert it (e.g. to float64 or int32), or write NetCDF4 with "
                         "lol.io.to_netcdf(ds, path, engine='h5netcdf')")
    raw = array.astype(array.dtype.newbyteorder(">"), copy=False).tobytes()
    return nc_type, array.size, raw + b"\0" * _pad(len(raw))


def _attributes(attrs: dict[str, Any], what: str) -> bytes:
    if not attrs:
        return b"\0" * 8  # ABSENT
    out = [struct.pack(">ii", _NC_ATTRIBUTE, len(attrs))]
    for key, value in attrs.items():
        nc_type, n, raw = _values(value, f"attribute {key!r} of {what}")
        out += [_name(key), struct.pack(">ii", nc_type, n), raw]
    return b"".join(out)


def _not_object(variable, name):
    """xarray's ensure_dtype_not_object (in xarray.backends.common since 2025; before, in
    xarray.conventions, where cf_encoder applied it itself)."""
    try:
        from xarray.backends.common import ensure_dtype_not_object
    except ImportError:  # pragma: no cover - older xarray
        from xarray.conventions import ensure_dtype_not_object
    return ensure_dtype_not_object(variable, name=name)


def _encoded(ds: xr.Dataset) -> tuple[dict[str, Any], dict[str, Any]]:
    """Variables and attributes as xarray's SciPy backend encodes them for NetCDF3."""
    from xarray import conventions
    from xarray.backends.netcdf3 import encode_nc3_attr_value, encode_nc3_variable

    variables, attrs = conventions.encode_dataset_coordinates(ds)
    variables, attrs = conventions.cf_encoder(variables, attrs)
    # what xarray's writable stores do after cf_encoder: object arrays (pandas' strings,
    # None among them) to a native dtype
    variables = {k: _not_object(v, name=k) for k, v in variables.items()}
    names = [str(k) for k in variables] + [str(d) for v in variables.values() for d in v.dims]
    names += [str(k) for k in attrs] + [str(k) for v in variables.values() for k in v.attrs]
    bad = sorted({n for n in names if not n or "/" in n})
    if bad:
        raise InputError(f"NetCDF3 writer: {bad} are not NetCDF3 names (empty, or with a '/'); rename them with "
                         "ds.rename(...)")

    def encode(what, f, value):
        try:
            return f(value)
        except (ValueError, TypeError) as exc:
            raise InputError(f"NetCDF3 writer: {what} cannot be written as NetCDF3 ({exc}); convert it, or write "
                             "NetCDF4 with lol.io.to_netcdf(ds, path, engine='h5netcdf')") from exc

    return ({str(k): encode(f"variable {k!r}", encode_nc3_variable, v) for k, v in variables.items()},
            {str(k): encode(f"attribute {k!r}", encode_nc3_attr_value, v) for k, v in attrs.items()})


def write_netcdf3(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` as NetCDF3 with 64-bit offsets (module docstring); returns
    the path. Raises InputError for what NetCDF3 cannot hold (a dtype or name it lacks, a
    variable of 2 GiB or more, a dimension of length 0, which NetCDF3 takes for the record
    dimension), naming it and the way out."""
    path = Path(path)
    variables, attrs = _encoded(ds)
    dims: dict[str, int] = {}
    for v in variables.values():
        for d, n in zip(v.dims, v.shape):
            dims.setdefault(str(d), int(n))
    empty = [d for d, n in dims.items() if n == 0]
    if empty:
        raise InputError(f"NetCDF3 writer: dimension(s) {empty} have length 0, which NetCDF3 reads as its record "
                         "dimension; drop them, or write with lol.io.to_netcdf(ds, path, engine='scipy')")
    dim_ids = {d: i for i, d in enumerate(dims)}
    payloads = []
    for name, v in variables.items():
        nc_type, _, raw = _values(v.values, f"variable {name!r}")
        if len(raw) > MAX_VARIABLE_BYTES:
            raise InputError(f"NetCDF3 writer: variable {name!r} has {len(raw) / 2**30:.1f} GiB, NetCDF3 holds less "
                             "than 2 GiB a variable; write NetCDF4 with lol.io.to_netcdf(ds, path, engine='h5netcdf')")
        payloads.append((name, v, nc_type, raw))

    def header(begins: list[int]) -> bytes:
        out = [_MAGIC, struct.pack(">i", 0)]
        if dims:
            out.append(struct.pack(">ii", _NC_DIMENSION, len(dims)))
            out += [_name(d) + struct.pack(">i", n) for d, n in dims.items()]
        else:
            out.append(b"\0" * 8)
        out.append(_attributes(attrs, "the dataset"))
        if payloads:
            out.append(struct.pack(">ii", _NC_VARIABLE, len(payloads)))
        else:
            out.append(b"\0" * 8)
        for (name, v, nc_type, raw), begin in zip(payloads, begins):
            out += [_name(name), struct.pack(">i", v.ndim), struct.pack(f">{v.ndim}i", *(dim_ids[str(d)]
                                                                                     for d in v.dims)),
                    _attributes(v.attrs, f"variable {name!r}"), struct.pack(">iiq", nc_type, len(raw), begin)]
        return b"".join(out)

    size = len(header([0] * len(payloads)))  # the header's length does not depend on the offsets
    begins = list(np.cumsum([size] + [len(p[3]) for p in payloads[:-1]], dtype=np.int64).tolist()) if payloads else []
    with open(path, "wb") as f:
        f.write(header(begins))
        for *_, raw in payloads:
            f.write(raw)
    return path


_DTYPES = {code: dtype.newbyteorder(">") for dtype, code in _NC_TYPES.items()}


class _Header:
    """The cursor of the header of a classic or 64-bit offset file being read."""

    def __init__(self, data: bytes, path: Path):
        self.data, self.at, self.path = data, 4, path

    def fail(self, why: str):
        return InputError(f"{self.path}: not a NetCDF3 file that can be read ({why})")

    def truncated(self, why: str):
        return InputError(f"{self.path}: the NetCDF3 file is truncated ({why}): it was cut short (an "
                          "interrupted copy, download or write?); get the whole file again")

    def take(self, n: int) -> bytes:
        if n < 0:
            raise self.fail(f"a negative length ({n}) at byte {self.at}")
        if self.at + n > len(self.data):
            raise self.truncated(f"the header ends early: it goes on past the file's {len(self.data)} bytes")
        out = self.data[self.at:self.at + n]
        self.at += n
        return out

    def integer(self, fmt: str = ">i") -> int:
        return struct.unpack(fmt, self.take(struct.calcsize(fmt)))[0]

    def name(self) -> str:
        n = self.integer()
        return self.take(n + _pad(n))[:n].decode("utf-8", "replace")

    def items(self, tag: int, read):
        found, n = self.integer(), self.integer()
        if (found, n) == (0, 0):
            return []
        if found != tag or n < 0:
            raise self.fail(f"list tag {found:#x} where {tag:#x} belongs")
        return [read() for _ in range(n)]

    def attribute(self) -> tuple[str, Any]:
        name, code, n = self.name(), self.integer(), self.integer()
        if code not in _DTYPES:
            raise self.fail(f"attribute {name!r} of type {code}")
        size = n * _DTYPES[code].itemsize
        raw = self.take(size + _pad(size))
        if code == _NC_CHAR:
            # as SciPy's reader gives them to xarray (bytes without the trailing NULs),
            # decoded the way xarray's SciPy backend decodes them
            return name, raw[:n].rstrip(b"\x00").decode("utf-8", "replace")
        values = np.frombuffer(raw, _DTYPES[code], n).astype(_DTYPES[code].newbyteorder("="))
        return name, values[0] if n == 1 else values


def read_netcdf3(path: str | Path) -> xr.Dataset:
    """Read a NetCDF3 file (classic or 64-bit offset, whoever wrote it) into an xarray
    Dataset, decoded by xarray's CF decoder (`xarray.decode_cf`) just as
    ``xarray.open_dataset(path, engine="scipy")`` gives it, without importing SciPy.
    The data are read at once (the files lossofload reads are small). A file shorter than
    its header says (its last variable's data end past the end of the file, or the header
    itself does) is refused as truncated, with both sizes: it is never read with the
    missing values left out or made up."""
    import xarray as xr

    path = Path(path)
    data = path.read_bytes()
    head = _Header(data, path)
    if data[:3] != b"CDF" or data[3:4] not in (b"\x01", b"\x02"):
        raise head.fail(f"it starts with {data[:4]!r}, not CDF 1 or CDF 2")
    offset = ">i" if data[3] == 1 else ">q"
    numrecs = head.integer(">I")
    dims = head.items(_NC_DIMENSION, lambda: (head.name(), head.integer()))
    if any(length < 0 for _, length in dims):
        raise head.fail("a dimension of negative length")
    gattrs = dict(head.items(_NC_ATTRIBUTE, head.attribute))

    def variable():
        name, n = head.name(), head.integer()
        ids = [head.integer() for _ in range(n)]
        if any(not 0 <= i < len(dims) for i in ids):
            raise head.fail(f"variable {name!r} has a dimension id out of range")
        attrs = dict(head.items(_NC_ATTRIBUTE, head.attribute))
        code, vsize, begin = head.integer(), head.integer(), head.integer(offset)
        if code not in _DTYPES:
            raise head.fail(f"variable {name!r} of type {code}")
        return name, ids, attrs, _DTYPES[code], vsize, begin

    variables = head.items(_NC_VARIABLE, variable)
    if numrecs == 0xFFFFFFFF:
        raise head.fail("streaming (numrecs unknown), which lossofload does not read")
    is_record = [bool(ids) and dims[ids[0]][1] == 0 for _, ids, *_ in variables]
    n_record_vars = sum(is_record)
    record_size = sum(v[4] for v, rec in zip(variables, is_record) if rec)
    layout = []
    for (name, ids, attrs, dtype, _, begin), rec in zip(variables, is_record):
        shape = [numrecs if (rec and k == 0) else dims[i][1] for k, i in enumerate(ids)]
        count = int(np.prod(shape[1:] if rec else shape, dtype=np.int64))
        # a record variable among others: one slab a record, at its begin in each record
        # (of record_size bytes); alone, its records follow each other unpadded
        step = record_size if (rec and n_record_vars > 1) else count * dtype.itemsize
        starts = [begin + r * step for r in range(numrecs if rec else 1)]
        layout.append((name, ids, attrs, dtype, shape, count, starts))
    # the size the header describes: the end of the data of its last variable (unpadded)
    ends = [(starts[-1] + count * dtype.itemsize, name) for name, _, _, dtype, _, count, starts in layout if starts]
    if ends and max(ends)[0] > len(data):
        expected, last = max(ends)
        raise head.truncated(f"{len(data)} bytes, where its header describes {expected}: variable {last!r} runs "
                             "past the end of the file")
    out = {}
    for name, ids, attrs, dtype, shape, count, starts in layout:
        chunks = [np.frombuffer(data, dtype, count, at) for at in starts]
        values = np.concatenate(chunks) if chunks else np.zeros(0, dtype)
        values = values.reshape(shape).astype(dtype.newbyteorder("="))
        out[name] = xr.Variable([dims[i][0] for i in ids], values, attrs)
    return xr.decode_cf(xr.Dataset(out, attrs=gattrs))
