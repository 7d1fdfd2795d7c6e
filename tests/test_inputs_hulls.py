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


# -- parametric hulls from main particulars (lossofload.hulls.parametric)
def _particulars(**change):
    from lossofload.hulls.parametric import HullParticulars, Pontoon

    args = dict(lpp=120.0, beam=24.0, depth=12.0, draught=6.5, block_coefficient=0.7,
                pontoon=Pontoon(42.0, 60.0, 8.0, 3.0))
    args.update(change)
    return HullParticulars(**args)


def _pontoon(*args):
    from lossofload.hulls.parametric import Pontoon

    return _particulars(pontoon=Pontoon(*args))


PARTICULARS = {
    "lpp negative": (lambda: _particulars(lpp=-1.0), r"^lpp must be positive and finite \[m\], got -1.0"),
    "beam text": (lambda: _particulars(beam="24"), r"^beam must be a number \[m\], got '24'"),
    "depth nan": (lambda: _particulars(depth=float("nan")), r"^depth must be positive and finite"),
    "draught over depth": (lambda: _particulars(draught=12.0), r"draught 12.0 m must be less than the depth 12.0 m"),
    "no Cb nor fullness": (lambda: _particulars(block_coefficient=None), "give exactly one of block_coefficient="),
    "Cb and fullness": (lambda: _particulars(fullness=2.0), "give exactly one of block_coefficient="),
    "Cb above 1": (lambda: _particulars(block_coefficient=1.2), "block_coefficient must be below 1"),
    "fullness out of range": (lambda: _particulars(block_coefficient=None, fullness=20.0),
                              r"fullness must lie in 0.8 .. 8.0"),
    "bilge over half beam": (lambda: _particulars(bilge_radius=13.0), "bilge_radius 13.0 m must be less than half"),
    "bilge over draught": (lambda: _particulars(bilge_radius=7.0), "bilge_radius 7.0 m must be less than half"),
    "pontoon outside midbody": (lambda: _pontoon(30.0, 60.0, 8.0, 3.0), r"the pontoon \(x = 30.0 .. 60.0 m\) must "
                                                                        r"lie in the parallel midbody"),
    "pontoon below the bilge": (lambda: _pontoon(42.0, 60.0, 8.0, 1.0), "the pontoon's z_bottom 1.0 m"),
    "pontoon width": (lambda: _pontoon(42.0, 60.0, -8.0, 3.0), r"^pontoon width must be positive"),
    "midbody reversed": (lambda: _particulars(midbody=(60.0, 40.0), pontoon=None), r"midbody \(60.0, 40.0\) must"),
    "midbody aft of the run": (lambda: _particulars(midbody=(20.0, 70.0), pontoon=None),
                               "aft of where the bottom starts to rise"),
    "no transom": (lambda: _particulars(depth=7.0), "leaves no transom"),
    "scale": (lambda: _particulars().scaled(0.0), r"^lam must be positive"),
    "panel size": (lambda: _particulars().bem_resolution(-2.0), r"^panel_size must be positive"),
}

test_every_bad_particular_names_itself = each_call_refused(PARTICULARS)


@pytest.mark.slow
def test_a_block_coefficient_the_generator_cannot_make_names_the_range():
    """The range is the volumes of the two ends of the fullness range: two hull meshes."""
    with pytest.raises(InputError, match=r"block_coefficient 0.95 is outside what the hull generator makes for these "
                                         r"particulars \(0\.\d+ \.\. 0\.\d+, pontoon included\)"):
        _particulars(block_coefficient=0.95).shape()
