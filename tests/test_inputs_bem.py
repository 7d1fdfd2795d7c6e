"""Bad BEM data: the readers' arguments (density, gravity, reference point, length
scale), missing files and bodies, files cut short, a frequency range that stops too early
for the radiation fit, the reference point of a Capytaine file, HydroData's arrays and the
fit's order, the passivity test's tolerance and rounds. Each is refused with an InputError
naming it, or warned about saying what was done."""
import math
from pathlib import Path

import lossofload as lol
import numpy as np
import pytest
from conftest import each_call_refused
from lossofload.errors import InputError

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize("reader, kwargs", [
    ("read_wamit", dict(path=DATA / "cylinder_heave.1", reference_point=(0, 0, 0))),
    ("read_nemoh", dict(path=DATA / "cylinder_heave_nemoh", reference_point=(0, 0, 0))),
])
@pytest.mark.parametrize("name, value", [("rho", -1000.0), ("rho", 0.0), ("rho", math.nan), ("rho", True),
                                         ("g", -9.81), ("g", "9.81x")])
def test_readers_refuse_a_density_or_gravity_that_is_not_positive(reader, kwargs, name, value):
    args = dict(kwargs, rho=1025.0)
    args[name] = value
    path = args.pop("path")
    with pytest.raises(InputError, match=rf"^{name} must be"):
        getattr(lol, reader)(path, **args)


@pytest.mark.parametrize("point", [(0, 0), (0, 0, math.inf), "abc"])
def test_readers_refuse_a_reference_point_that_is_not_three_finite_numbers(point):
    with pytest.raises(InputError, match="reference_point"):
        lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=point)


def test_a_negative_wamit_length_scale_is_refused():
    with pytest.raises(InputError, match="^ulen must be positive"):
        lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=(0, 0, 0), ulen=-1.0)


def _hydro():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lol.read_capytaine(DATA / "cylinder_heave.nc")


CASES = {
    # the radiation fit
    "fit order 0": (lambda: lol.fit_radiation(_hydro(), order=0), "^order must be >= 1"),
    "fit order -2": (lambda: lol.fit_radiation(_hydro(), order=-2), "^order must be >= 1"),
    "fit order 2.5": (lambda: lol.fit_radiation(_hydro(), order=2.5), "^order must be a whole number"),
    "fit order True": (lambda: lol.fit_radiation(_hydro(), order=True), "^order must be a whole number"),
    "fit order shape": (lambda: lol.fit_radiation(_hydro(), order=np.full((2, 2), 4)), "^order must be an int or"),
    "fit order all zero": (lambda: lol.fit_radiation(_hydro(), order=np.zeros((1, 1), int)), "^order must be >= 1"),
    "fit nonpassive": (lambda: lol.fit_radiation(_hydro(), nonpassive="ignore"), "nonpassive"),
    # readers
    "read_capytaine missing": (lambda: lol.read_capytaine(DATA / "nope.nc"), "nope.nc"),
    "read_capytaine body": (lambda: lol.read_capytaine(DATA / "cylinder_heave.nc", body="hull"), "body"),
    "read_wamit missing": (lambda: lol.read_wamit(DATA / "nope.1", rho=1000.0, reference_point=(0, 0, 0)),
                           "nope.1 not found"),
    "read_wamit body 0": (lambda: lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=(0, 0, 0),
                                                 body=0), "body"),
    "read_nemoh missing": (lambda: lol.read_nemoh(DATA / "nope.tec", rho=1000.0, reference_point=(0, 0, 0)),
                           "nope.tec"),
    "read_hams missing": (lambda: lol.read_hams(DATA / "nope", rho=1000.0, reference_point=(0, 0, 0)), "nope"),
    # hydro data
    "HydroData one frequency": (lambda: lol.HydroData(np.array([1.0]), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
                                                      np.ones((1, 1)), dofs=("Heave",)), "at least two"),
    "HydroData decreasing": (lambda: lol.HydroData(np.array([2.0, 1.0]), np.ones((2, 1, 1)), np.ones((2, 1, 1)),
                                                   np.ones((1, 1)), dofs=("Heave",)), "increase strictly"),
    "HydroData shape": (lambda: lol.HydroData(np.array([1.0, 2.0]), np.ones((2, 2, 2)), np.ones((2, 1, 1)),
                                              np.ones((1, 1)), dofs=("Heave",)), "added_mass has shape"),
    "HydroData dof": (lambda: lol.HydroData(np.array([1.0, 2.0]), np.ones((2, 1, 1)), np.ones((2, 1, 1)),
                                            np.ones((1, 1)), dofs=("Bob",)), "unknown degree of freedom 'Bob'"),
    "drop_frequencies unknown": (lambda: _hydro().drop_frequencies([123.0]), "123"),
}

test_every_bad_argument_names_itself = each_call_refused(CASES)


HydroDataWarning = lol.HydroDataWarning


def test_a_cut_capytaine_netcdf3_file_is_refused_as_truncated_without_xarrays_engines(tmp_path, monkeypatch):
    """xarray's netCDF4 engine reads a cut NetCDF3 file without a word; read_capytaine reads
    NetCDF3 with lossofload's reader, which compares the file's size with its header's, so no
    engine of xarray is asked (open_dataset is made to fail here to show it)."""
    import xarray as xr

    def no_engine(*args, **kwargs):
        raise AssertionError("xarray.open_dataset called for a NetCDF3 file")

    monkeypatch.setattr(xr, "open_dataset", no_engine)
    raw = (DATA / "cylinder_heave.nc").read_bytes()
    assert len(raw) == 15032
    for keep in (len(raw) // 2, len(raw) - 1):
        cut = tmp_path / f"cut_{keep}.nc"
        cut.write_bytes(raw[:keep])
        with pytest.raises(InputError, match=rf"cut_{keep}\.nc: the NetCDF3 file is truncated \({keep} bytes, where "
                                             r"its header describes 15032: .*get the whole file again"):
            lol.read_capytaine(cut)
    head = tmp_path / "head.nc"
    head.write_bytes(raw[:100])
    with pytest.raises(InputError, match=r"head\.nc: the NetCDF3 file is truncated \(the header ends early: it goes "
                                         r"on past the file's 100 bytes\)"):
        lol.read_capytaine(head)


def test_a_cut_capytaine_netcdf4_file_is_refused_as_truncated_before_any_engine(tmp_path):
    """An HDF5 file states its own size (the end-of-file address of its superblock)."""
    pytest.importorskip("h5netcdf")
    from lossofload.io.netcdf3 import read_netcdf3

    whole = tmp_path / "whole.nc"
    read_netcdf3(DATA / "cylinder_heave.nc").to_netcdf(whole, engine="h5netcdf")
    raw = whole.read_bytes()
    cut = tmp_path / "cut.nc"
    cut.write_bytes(raw[:len(raw) // 2])
    with pytest.raises(InputError, match=rf"cut\.nc: the NetCDF4 \(HDF5\) file is truncated \({len(raw) // 2} bytes, "
                                         rf"where its superblock describes {len(raw)}\)"):
        lol.read_capytaine(cut)
    with pytest.warns(HydroDataWarning, match="dropped 4 frequencies"):  # the whole file reads
        assert lol.read_capytaine(whole).omega.size == 196


NEMOH = DATA / "cylinder_heave_nemoh" / "RadiationCoefficients.tec"
NEMOH_ARGS = dict(rho=1000.0, reference_point=(0.0, 0.0, 0.0), water_depth=3.0)


def _nemoh_cal(folder: Path, n: int, version3: bool = False) -> None:
    """The lines of a Nemoh.cal around its frequencies (the reader looks at those only)."""
    line = f"1 {n} 0.25 10.0\t! Freq type 1,2,3=[rad/s,Hz,s], Number of wave frequencies, Min, and Max" if version3 \
        else f"{n}\t0.25\t10.0\t\t! Number of wave frequencies, Min, and Max (rad/s)"
    (folder / "Nemoh.cal").write_text("--- Environment ---\n1000.\t! RHO\n9.81\t! G\n3.\t! DEPTH\n0. 0.\t! XEFF YEFF\n"
                                      "--- Load cases to be solved ---\n" + line + "\n"
                                      "1\t0.\t0.\t! Number of wave directions, Min and Max (degrees)\n")


def test_half_a_nemoh_file_is_refused_against_nemoh_cal_and_warned_about_without_it(tmp_path):
    """Capytaine's Nemoh export of the cylinder (196 frequencies, one zone, no I=), its first
    101 lines (98 frequencies): a case folder's Nemoh.cal (Nemoh 2 and 3 layouts) asks for
    196, refused; without a Nemoh.cal nothing states the count, and the warning says what
    was read. The whole file next to a Nemoh.cal of 196 gives no such warning."""
    import warnings

    lines = NEMOH.read_text().splitlines(keepends=True)
    assert len(lines) == 199
    for version3 in (False, True):
        case = tmp_path / f"case{int(version3)}"
        (case / "results").mkdir(parents=True)
        (case / "results" / "RadiationCoefficients.tec").write_text("".join(lines[:101]))
        _nemoh_cal(case, 196, version3)
        with pytest.raises(InputError, match=rf"98 frequencies in each zone, but case{int(version3)}/Nemoh.cal asks "
                                             r"for 196: the file is cut short"):
            lol.read_nemoh(case, **NEMOH_ARGS)
    alone = tmp_path / "alone.tec"
    alone.write_text("".join(lines[:101]))
    with pytest.warns(HydroDataWarning, match=r"alone\.tec: read 98 frequencies, omega = 0\.25 \.\. 5.1 rad/s, in 1 "
                                              r"zone\(s\)\. .*no Nemoh.cal beside it.*cannot be told from a whole one"):
        lol.read_nemoh(alone, **NEMOH_ARGS)
    whole = tmp_path / "whole"
    (whole / "results").mkdir(parents=True)
    (whole / "results" / "RadiationCoefficients.tec").write_text("".join(lines))
    _nemoh_cal(whole, 196)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert lol.read_nemoh(whole, **NEMOH_ARGS).omega.size == 196
    assert [str(w.message) for w in caught if "frequencies, omega" in str(w.message)] == []


def test_a_nemoh_file_cut_inside_a_line_or_a_zone_is_refused(tmp_path):
    lines = NEMOH.read_text().splitlines(keepends=True)
    path = tmp_path / "RadiationCoefficients.tec"
    # cut inside the last number of line 101, "8.845743e+00" to "8.845743": that still reads as a number
    # (one cut from "...e-03" so would be 1000 times off); the missing end of line tells
    path.write_text("".join(lines[:100]) + lines[100].rstrip()[:-4])
    with pytest.raises(InputError, match=r"ends inside its last line, 101 .*cut short.*end the file with a newline"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    path.write_text("".join(lines[:100]) + lines[100].rstrip()[:-2] + "\n" + "".join(lines[101:]))
    with pytest.raises(InputError, match=r"line 101: '5\.1.*8\.845743e\+' is not a line of numbers; is the file"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    # Nemoh's own layout: each zone line says its number of frequencies (I=)
    head = 'VARIABLES="w (rad/s)"\n"A   1   3" "B   1   3"\n"A   1   5" "B   1   5"\n'
    zone = 'Zone t="Motion of body   1 in DoF   {}",I=     4,F=POINT\n'
    rows = "".join(f" {w:.7E} {10 * w:.7E} {w:.7E} {0.1 * w:.7E} {0.01 * w:.7E}\n" for w in (0.5, 1.0, 1.5, 2.0))
    path.write_text(head + zone.format(3) + rows + zone.format(5) + "".join(rows.splitlines(keepends=True)[:2]))
    with pytest.raises(InputError, match=r"zone 2 \(DOF 5\) has 2 lines of data, but its zone line says I=4 "
                                         r"frequencies: the file is cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    path.write_text(head + zone.format(3) + rows + zone.format(5))
    with pytest.raises(InputError, match=r"its last zone \(2\) has no lines of data: the file is cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    # Capytaine's layout (no I=): zones of different lengths
    path.write_text("...\n...\n...\nHeave\n" + rows + "Pitch\n" + "".join(rows.splitlines(keepends=True)[:3]))
    with pytest.raises(InputError, match=r"its zones have different numbers of frequencies \(\[4, 3\], .*cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)


@pytest.mark.slow
def test_a_fit_from_frequencies_that_stop_at_half_a_radian_per_second_says_so():
    """The cylinder's heave damping peaks at 2.95 rad/s: its data up to 0.5 rad/s end while
    it still rises, and the taper above makes a third of K(0). The whole range (to
    10 rad/s, B down to 1e-5 of its peak) gives no such warning."""
    import warnings

    from lossofload.radiation.retardation import RadiationWarning

    with pytest.warns(HydroDataWarning):
        cylinder = lol.read_capytaine(DATA / "cylinder_heave.nc")
    short = cylinder.drop_frequencies(cylinder.omega > 0.5 + 1e-9)
    with pytest.warns(RadiationWarning, match=r"cylinder_heave\.nc: the BEM frequencies \(0\.25 \.\. 0\.5 rad/s\) stop "
                                              r"before the damping has fallen off \(Heave: B at 0\.5 rad/s is 100% of "
                                              r"its peak in the data \(still rising\), the taper makes 3\d% of K\(0\)\)"
                                              r".*Compute the BEM data up to higher frequencies"):
        lol.fit_radiation(short, order=6)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        lol.fit_radiation(cylinder, order=6)
    assert [str(w.message) for w in caught if "stop before" in str(w.message)] == []


def test_a_capytaine_rotation_centre_that_is_only_an_attribute_is_not_taken_for_the_origin():
    """The demo ship's BEM file states its rotation centre as an attribute, in Capytaine's frame
    (hull = mesh + (0, 0, 9), its mesh_z_shift): without reference_point= the reader does
    not take (0, 0, 0) but names the point to pass."""
    import warnings

    from lossofload.io.netcdf3 import read_netcdf3

    ds = read_netcdf3(Path(lol.__file__).parent / "demo" / "data" / "demo_ship_bem.nc")
    ds.attrs["source"] = "demo_ship_bem.nc"
    with pytest.raises(InputError, match=r"demo_ship_bem\.nc: no reference_point given, and the dataset states its "
                                         r"rotation centre only as an attribute, rotation_center = \(74\.69, 0\.0, "
                                         r"0\.0\), in the frame of the mesh .*pass reference_point= that point in "
                                         r"body axes, e\.g\. reference_point=\(74\.69, 0\.0, 9\.0\) if the dataset's "
                                         r"mesh_z_shift = 9 are the shift"):
        lol.read_capytaine(ds)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        h = lol.read_capytaine(ds, reference_point=(74.69, 0.0, 9.0))
    np.testing.assert_array_equal(h.reference_point, [74.69, 0.0, 9.0])
    barge = read_netcdf3(Path(__file__).parents[1] / "examples" / "crane_barge" / "barge_bem.nc")
    barge.attrs["source"] = "barge_bem.nc"
    with pytest.warns(HydroDataWarning, match=r"barge_bem\.nc: no rotation_center in the dataset; the reference point "
                                              r"is taken as \(0, 0, 0\) in the frame of the mesh\. Pass reference_point"
                                              r"= .*reference_point=\(50\.0, 0\.0, 4\.0\) if the dataset's "
                                              r"mesh_x_shift = 50, mesh_z_shift = 4"):
        lol.read_capytaine(barge)


def test_the_rotation_centre_of_one_body_of_a_capytaine_multi_body_file():
    """Capytaine writes rotation_center over (body, space_coordinate) for several bodies."""
    import xarray as xr

    names = ["float__Heave", "float__Roll", "barge__Heave", "barge__Roll"]
    omega = np.array([0.5, 1.0, 1.5])
    a = np.broadcast_to(np.diag([10.0, 20.0, 40.0, 80.0]), (3, 4, 4)) * (1.0 + 0.1 * omega)[:, None, None]
    dims = ("omega", "radiating_dof", "influenced_dof")
    ds = xr.Dataset({"added_mass": (dims, a.copy()), "radiation_damping": (dims, a * omega[:, None, None] / 10)},
                    coords={"omega": omega, "radiating_dof": names, "influenced_dof": names, "rho": 1025.0,
                            "g": 9.81, "water_depth": np.inf, "body": ["float", "barge"],
                            "rotation_center": (("body", "space_coordinate"), [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])})
    h = lol.read_capytaine(ds, body="barge", estimate_inf=False)
    np.testing.assert_array_equal(h.reference_point, [4.0, 5.0, 6.0])
    assert np.array_equal(lol.read_capytaine(ds, body="float", estimate_inf=False).reference_point, [1.0, 2.0, 3.0])



# the exact passivity test of a radiation model
@pytest.mark.parametrize("eps", [0.0, -1e-9, float("nan"), float("inf")])
def test_passivity_certificate_needs_a_positive_eps(eps):
    from lossofload.demo.ship import demo_radiation

    model = demo_radiation(14)
    with pytest.raises(InputError, match=r"eps must be a positive fraction of the damping scales .*H \+ eps I"):
        model.passivity(eps)


def test_enforcement_needs_a_whole_number_of_rounds():
    from lossofload.demo.ship import demo_radiation
    from lossofload.radiation.passivity import enforce_passivity

    with pytest.raises(InputError, match="max_rounds must be >= 0, got -1"):
        enforce_passivity(demo_radiation(14), max_rounds=-1)


# -- lossofload.bem.capytaine: every input is checked before Capytaine is imported or run
def _box(**kw):
    return lol.Hull.box(10.0, 6.0, 6.0, reference_point=(5.0, 0.0, 3.0), **kw)


def _solve(hull=None, **kw):
    from lossofload import bem

    kw.setdefault("waterline", 3.0)
    return bem.capytaine(_box() if hull is None else hull, **kw)


CAPYTAINE = {
    "hull type": (lambda: _solve(hull="box.stl"), "hull must be a lossofload Hull or HullParticulars, got str"),
    "no waterline": (lambda: _solve(waterline=None), r"box: give waterline= \(z of the still waterline"),
    "waterline text": (lambda: _solve(waterline="3"), r"^waterline must be a number \[m\]"),
    "waterline above the hull": (lambda: _solve(waterline=7.0), "the hull does not cross its waterline z = 7.0 m"),
    "panel size of a Hull": (lambda: _solve(panel_size=1.0), "panel_size is for a parametric hull"),
    "convergence True of a Hull": (lambda: _solve(convergence=True), "for a Hull pass convergence= a coarser Hull"),
    "convergence text": (lambda: _solve(convergence="yes"), "convergence must be False or a coarser Hull"),
    "frequencies one": (lambda: _solve(frequencies=[1.0]), "frequencies must be at least two finite, positive"),
    "frequencies decreasing": (lambda: _solve(frequencies=[1.0, 0.5]), "strictly increasing"),
    "frequencies negative": (lambda: _solve(frequencies=[-1.0, 0.5]), "positive"),
    "frequencies text": (lambda: _solve(frequencies="fast"), r"frequencies must be numbers \[rad/s\]"),
    "headings repeated": (lambda: _solve(headings=[0.0, 0.0]), r"headings must be finite and distinct \[rad\]"),
    "rho": (lambda: _solve(rho=-1025.0), r"^rho must be positive and finite \[kg/m\^3\]"),
    "g": (lambda: _solve(g="9.81"), r"^g must be a number \[m/s\^2\]"),
    "water depth": (lambda: _solve(water_depth=-10.0), r"^water_depth must be positive and finite \[m\] \(or inf\)"),
    "water depth above the keel": (lambda: _solve(water_depth=2.0), "water_depth 2.0 m is not below the hull's keel"),
    "reference point": (lambda: _solve(reference_point=(0.0, 0.0)), r"reference_point must be a finite point"),
    "lid": (lambda: _solve(lid="yes"), "lid must be True or False"),
    "n_jobs": (lambda: _solve(n_jobs=0), "n_jobs must be >= 1"),
    "n_threads": (lambda: _solve(n_threads=1.5), "n_threads must be a whole number"),
    "gm without radius": (lambda: _solve(gm=1.0), "give gm= and roll_radius= together"),
    "gm negative": (lambda: _solve(gm=-1.0, roll_radius=3.0), r"^gm must be positive and finite \[m\]"),
}

test_every_bad_capytaine_argument_names_itself = each_call_refused(CAPYTAINE)


def test_without_capytaine_the_message_names_the_extra(monkeypatch):
    import sys

    from lossofload import bem

    monkeypatch.setitem(sys.modules, "capytaine", None)  # import capytaine raises ImportError
    with pytest.raises(ImportError, match=r'needs Capytaine: pip install "lossofload\[bem\]"'):
        bem.capytaine(_box(), waterline=3.0, frequencies=[0.5, 1.0, 1.5, 2.0, 2.5])
