"""Bad hull meshes, hydrostatic tables and inputs of the stability criteria: each is
refused with an InputError that names the file or argument and what is wrong with it."""
from pathlib import Path

import lossofload as lol
import numpy as np
import pytest
from cases import dissertation_lift as _lift
from conftest import each_call_refused
from lossofload.demo.ship import demo_table
from lossofload.errors import InputError

DATA = Path(__file__).parent / "data"


CASES = {
    # hulls and tables
    "Hull faces": (lambda: lol.Hull(np.eye(4, 3), np.array([[0, 1, 5], [0, 2, 1], [0, 3, 2], [1, 2, 3]])), "faces"),
    "Hull.from_file format": (lambda: lol.Hull.from_file(DATA / "cylinder_heave.nc"), "unknown hull mesh format"),
    "Hull.from_file missing": (lambda: lol.Hull.from_file(DATA / "nope.gdf"), "nope.gdf not found"),
    "table evaluate out of range": (lambda: demo_table().evaluate(100.0, 0.0, 0.0), "heave z"),
    # the criteria
    "lift_criteria linear": (lambda: __import__("lossofload.stability.loading", fromlist=["x"]).lift_criteria(_lift()),
                             "the criteria need the lever-arm curves of a hull"),
    "lift_criteria openings": (lambda: __import__("lossofload.stability.loading", fromlist=["x"]).lift_criteria(
        lol.demo.demo_lift(), openings=[[1.0, 2.0]]), "openings must be a list of"),
    "assess nothing": (lambda: __import__("lossofload.stability.criteria", fromlist=["x"]).loss_of_load(
        demo_table(), 2.2e7, (70.0, 0.0, 11.0), []), "hook_loads"),
}

test_every_bad_argument_names_itself = each_call_refused(CASES)


def test_a_file_that_is_no_stl_or_obj_says_what_is_wrong_with_it(tmp_path):
    """Bytes that are no mesh, and a binary STL cut in half: the reason is the file's
    (its size against its triangle count, its bytes that are no text), not a module that
    trimesh would have wanted for guessing a text encoding."""
    trimesh = pytest.importorskip("trimesh")
    garbage = bytes(range(256)) * 8
    (tmp_path / "garbage.stl").write_bytes(garbage)
    (tmp_path / "garbage.obj").write_bytes(garbage)
    with pytest.raises(InputError, match=r"garbage.stl is not an STL file: as a binary STL its header counts "
                                         r"\d+ triangles.*nor is it an ASCII STL, text starting with 'solid'"):
        lol.Hull.from_file(tmp_path / "garbage.stl")
    with pytest.raises(InputError, match=r"garbage.obj is not a text file \(byte 128 is not UTF-8 text\)"):
        lol.Hull.from_file(tmp_path / "garbage.obj")
    sphere = lol.Hull.sphere(1.0, subdivisions=1)  # 80 triangles: 84 + 50 x 80 = 4084 bytes as binary STL
    whole = tmp_path / "sphere.stl"
    trimesh.Trimesh(sphere.vertices, sphere.faces, process=False).export(whole)
    assert whole.stat().st_size == 4084
    half = tmp_path / "half.stl"
    half.write_bytes(whole.read_bytes()[:2042])
    with pytest.raises(InputError, match=r"half.stl is not an STL file: as a binary STL its header counts 80 "
                                         r"triangles, which take 84 \+ 50 x 80 = 4084 bytes, but the file has 2042 "
                                         r"\(cut short"):
        lol.Hull.from_file(half)
    assert lol.Hull.from_file(whole).volume == pytest.approx(sphere.volume, rel=1e-6)  # float32 corners


def test_a_flat_mesh_is_no_hull(tmp_path):
    """A square with both faces twice (opposite ways): it bounds nothing."""
    trimesh = pytest.importorskip("trimesh")
    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    f = np.array([[0, 1, 2], [1, 3, 2], [0, 2, 1], [1, 2, 3]])
    p = tmp_path / "square.stl"
    trimesh.Trimesh(v, f, process=False).export(p)
    flat = (r"the mesh is flat: all its 4 vertices lie in one plane, so it encloses no volume; a hull is a closed "
            r"surface around a solid")
    with pytest.raises(InputError, match=r"hull mesh \S*square.stl: " + flat):
        lol.Hull.from_file(p)
    with pytest.raises(InputError, match="^" + flat):
        lol.Hull(v, f)


def test_a_netcdf_file_that_is_no_table_says_what_it_lacks(tmp_path):
    import xarray as xr
    from lossofload.io.netcdf import to_netcdf

    p = tmp_path / "other.nc"
    to_netcdf(xr.Dataset({"a": ("x", [1.0, 2.0])}), p)
    with pytest.raises(InputError, match=r"NetCDF file \S*other.nc is not a hydrostatic table: it has no variable "
                                         r"'z', .*no variable 'wrench', .*no attribute 'rho'.*what "
                                         r"HydrostaticTable.save writes"):
        lol.HydrostaticTable.load(p)
    with pytest.raises(InputError, match=r"table file \S*nope.nc not found"):
        lol.HydrostaticTable.load(tmp_path / "nope.nc")
    ds = lol.HydrostaticTable.from_hull(lol.Hull.box(10.0, 4.0, 2.0), n_heel=8, trim=(-0.1, 0.1, 3),
                                        n_z=5).to_dataset()
    with pytest.raises(InputError, match=r"^the dataset is not a hydrostatic table: it has no variable 'hermite'\. "):
        lol.HydrostaticTable.from_dataset(ds.drop_vars("hermite"))
    with pytest.raises(InputError, match=r"variable 'wrench' over \('z', 'heel', 'trim', 'part'\), not"):
        lol.HydrostaticTable.from_dataset(ds.rename_dims({"component": "part"}))
