"""lossofload's NetCDF3 writer and reader (lossofload.io.netcdf3) against xarray's own
NetCDF3 writer and reader (SciPy's, an implementation independent of ours): our file and
SciPy's are read back by xarray through SciPy and must give the same Dataset, and our
reader must give what xarray through SciPy gives, for both files."""
import warnings

import lossofload as lol
import numpy as np
import pytest
import xarray as xr
from lossofload import demo
from lossofload.errors import InputError
from lossofload.io import netcdf, netcdf3

scipy_io = pytest.importorskip("scipy.io")


def _both(ds: xr.Dataset, tmp_path) -> tuple[xr.Dataset, xr.Dataset]:
    ours, theirs = tmp_path / "ours.nc", tmp_path / "scipy.nc"
    netcdf3.write_netcdf3(ds, ours)
    ds.to_netcdf(theirs, engine="scipy", format="NETCDF3_64BIT")
    with xr.open_dataset(ours, engine="scipy") as a, xr.open_dataset(theirs, engine="scipy") as b:
        a, b = a.load(), b.load()
    xr.testing.assert_identical(netcdf3.read_netcdf3(ours), a)
    xr.testing.assert_identical(netcdf3.read_netcdf3(theirs), b)
    return a, b


@pytest.fixture(scope="module")
def demo_result():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lol.simulate(demo.demo_lift(), delay=6.6, duration=20.0, dt=0.01)


def test_a_result_reads_back_as_xarray_writes_it_and_as_it_was(demo_result, tmp_path):
    ours, theirs = _both(demo_result, tmp_path)
    xr.testing.assert_identical(ours, theirs)
    xr.testing.assert_identical(ours, demo_result)  # float64, int32 and text exactly
    with scipy_io.netcdf_file(tmp_path / "ours.nc", "r", mmap=False) as f:
        assert f.version_byte == 2  # 64-bit offsets, as xarray's NETCDF3_64BIT
        assert f.variables["phase"].data.dtype == np.dtype(">i4")
        assert f.variables["ship_attitude"].dimensions == ("time", "angle")


def test_what_xarray_encodes_for_netcdf3_reads_back_the_same(tmp_path):
    """Scalars, bools, int64, float32, int8, NaN, unicode text in variables and
    attributes, an empty attribute, a datetime coordinate, a non-dimension coordinate,
    array attributes: whatever xarray's NetCDF3 encoding makes of them, our bytes hold."""
    t = np.array(["2026-12-17T00:00", "2026-12-17T06:00", "2026-12-18T00:00"], dtype="datetime64[ns]")
    ds = xr.Dataset(
        {"x": (("t", "k"), np.array([[1.5, np.nan], [-0.0, 1e300], [2.0, -3.25]])),
         "flag": ("t", np.array([True, False, True])),
         "count": ("k", np.array([3, -7], dtype=np.int64)),
         "small": ("k", np.array([1, -2], dtype=np.int8)),
         "single": ("t", np.array([0.1, 0.2, 0.3], dtype=np.float32)),
         "label": ("k", np.array(["heel", "Kränkung °"])),
         "scalar": ((), 4.0)},
        coords={"t": t, "k": [10, 20], "hour": ("t", np.array([0.0, 6.0, 24.0]))},
        attrs={"title": "résumé °C", "empty": "", "numbers": np.array([1.0, 2.5]), "n": 3, "pi": np.pi})
    ds["x"].attrs = {"units": "m", "valid": np.array([-1, 1], dtype=np.int32)}
    ours, theirs = _both(ds, tmp_path)
    xr.testing.assert_identical(ours, theirs)
    assert ours["label"].values.tolist() == ["heel", "Kränkung °"] and ours.attrs["title"] == "résumé °C"
    np.testing.assert_array_equal(ours["t"].values, t)
    assert ours.attrs["empty"] == ""


def test_object_strings_big_endian_data_and_names_netcdf_c_reserves_are_written_as_xarray_writes_them(tmp_path):
    """pandas' object strings with a missing value, non-native byte order, a variable
    named like a CDL type: what xarray's SciPy path writes, ours writes the same."""
    import pandas as pd

    for ds in (pd.DataFrame({"name": ["a", "bc", None], "v": [1.0, 2.0, 3.0]}).to_xarray(),
               xr.Dataset({"s": ("x", np.array(["a", "", "abc"], dtype=object))}),
               xr.Dataset({"v": ("x", np.arange(3, dtype=">f8")), "int": ("x", np.arange(3, dtype=">i4"))})):
        ours, theirs = _both(ds, tmp_path)
        xr.testing.assert_identical(ours, theirs)


def test_an_empty_dataset_and_a_dataset_without_dimensions(tmp_path):
    for ds in (xr.Dataset(), xr.Dataset({"v": ((), 1.0)}, attrs={"a": "b"})):
        ours, theirs = _both(ds, tmp_path)
        xr.testing.assert_identical(ours, theirs)


def test_what_netcdf3_cannot_hold_is_refused_with_the_way_out(tmp_path, monkeypatch):
    cases = [
        (xr.Dataset({"v": ("t", np.array([2**40]))}), "variable 'v'"),  # int64 beyond int32
        (xr.Dataset({"a/b": ("t", np.zeros(2))}), "not NetCDF3 names"),
        (xr.Dataset({"v": ("t", np.zeros(0))}), "length 0"),
        (xr.Dataset({"v": ("t", np.zeros(2, dtype=complex))}), "complex"),
    ]
    for ds, said in cases:
        with pytest.raises(InputError, match=said) as err:
            netcdf3.write_netcdf3(ds, tmp_path / "x.nc")
        assert "h5netcdf" in str(err.value) or "rename" in str(err.value) or "engine='scipy'" in str(err.value)
    monkeypatch.setattr(netcdf3, "MAX_VARIABLE_BYTES", 64)
    with pytest.raises(InputError, match="variable 'big' has .* GiB, NetCDF3 holds less than 2 GiB"):
        netcdf3.write_netcdf3(xr.Dataset({"big": ("t", np.zeros(9))}), tmp_path / "x.nc")


def test_to_netcdf_falls_back_to_our_writer_without_a_netcdf4_library(demo_result, tmp_path, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name in ("netCDF4", "h5netcdf") else real(name, *a))
    assert netcdf._engine() == "netcdf3"
    path = netcdf.to_netcdf(demo_result, tmp_path / "r.nc")
    with xr.open_dataset(path, engine="scipy") as back:
        xr.testing.assert_identical(back.load(), demo_result)


def test_our_reader_reads_record_variables_and_the_classic_format_as_scipy_does(tmp_path):
    """Files lossofload's writer never makes but others do: an unlimited (record)
    dimension shared by several variables (one slab a record each), and CDF-1."""
    ds = xr.Dataset({"x": ("t", np.arange(5.0)), "n": (("t", "k"), np.arange(10, dtype="int32").reshape(5, 2)),
                     "c": ("t", np.array(list("abcde"))), "s": ((), np.int8(3))},
                    coords={"t": np.arange(5) * 0.5}, attrs={"title": "h\u00e9", "v": [1.0, 2.0]})
    for name, kwargs in [("record.nc", {"unlimited_dims": ["t"]}), ("classic.nc", {"format": "NETCDF3_CLASSIC"}),
                         ("one_record_variable.nc", {"unlimited_dims": ["t"]})]:
        data = ds[["x"]] if name.startswith("one") else ds
        data.to_netcdf(tmp_path / name, engine="scipy", **kwargs)
        with xr.open_dataset(tmp_path / name, engine="scipy") as theirs:
            xr.testing.assert_identical(netcdf3.read_netcdf3(tmp_path / name), theirs.load())


def test_a_file_our_reader_cannot_read_is_refused_with_the_reason(tmp_path):
    good = tmp_path / "good.nc"
    netcdf3.write_netcdf3(xr.Dataset({"x": ("t", np.arange(100.0))}), good)
    cut = tmp_path / "cut.nc"
    cut.write_bytes(good.read_bytes()[:-200])
    with pytest.raises(InputError, match="cut.nc.*'x' runs past the end"):
        netcdf3.read_netcdf3(cut)
    head = tmp_path / "head.nc"
    head.write_bytes(good.read_bytes()[:30])
    with pytest.raises(InputError, match="head.nc.*the header ends early"):
        netcdf3.read_netcdf3(head)
    bad = bytearray(good.read_bytes())
    bad[16:20] = (-5).to_bytes(4, "big", signed=True)  # the first dimension's name length
    (tmp_path / "bad.nc").write_bytes(bytes(bad))
    with pytest.raises(InputError, match="bad.nc.*a negative length"):
        netcdf3.read_netcdf3(tmp_path / "bad.nc")
    other = tmp_path / "hdf5.nc"
    other.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(100))
    with pytest.raises(InputError, match="not CDF 1 or CDF 2"):
        netcdf3.read_netcdf3(other)
