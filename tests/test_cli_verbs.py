"""`lossofload check` and `lossofload criteria` on case files: the criteria of a box barge
with its load on two crane tips and a downflooding opening, read from a case file,
against the independent 2-D computation of tests/test_criteria.py; the case file's
openings and BEM keys; check's report and its exit codes."""
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
import test_criteria as box
import xarray as xr
from lossofload.cli import main
from lossofload.hydrostatics.hull import Hull
from lossofload.io.case import CaseError, read_case
from lossofload.io.mesh import write_gdf_mesh
from test_case_file import CASE

# The box of test_criteria: the same ship, the load's weight split over two tips whose
# mean is the mean of test_criteria's two tips (the lever-arm curves and phi1 see only
# the total and its centre); the tips and eyes 12 m apart fore and aft, symmetric about
# midship, so the ropes hang vertically with half the weight each at any heel.
TIPS_HULL = np.array([[56.0, 12.0, 25.0], [44.0, 12.0, 25.0]])
EYES = [[6.0, 0.0, 2.0], [-6.0, 0.0, 2.0]]
M_LOAD = box.M_LOAD
DATA_DEMO = Path(__file__).parents[1] / "python" / "lossofload" / "demo" / "data" / "demo_ship_bem.nc"


def _case(tmp_path, openings=True, extra=""):
    write_gdf_mesh(tmp_path / "box.gdf", *_box_mesh())
    cog = [float(v) for v in box.COG]
    tips = TIPS_HULL - np.array(cog)
    text = textwrap.dedent(f"""
        [ship]
        mass = {float(box.M_SHIP)!r}
        radii_of_gyration = [7.0, 25.0, 25.0]
        cog = [{cog[0]!r}, {cog[1]!r}, {cog[2]!r}]
        {f"openings = [{list(box.OPENING)}]" if openings else ""}

        [load]
        mass = {float(M_LOAD)!r}
        radii_of_gyration = [2.0, 4.0, 4.0]
        eyes = {EYES}

        [cranes]
        tips = {tips.tolist()}
        hook_length = 10.0

        [hydrostatics]
        kind = "hull"
        file = "box.gdf"
        rho = {box.RHO}
        heel_nodes = 144
        z = [-6.0, 6.0, 49]
        trim = [-0.02, 0.02, 3]

        [run]
        delay = 2.0
        duration = 5.0
        dt = 0.01
        gravity = {box.G}
        {extra}
    """)
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def _box_mesh():
    hull = Hull.box(box.L, box.B, box.D)
    return hull.vertices, hull.faces


@pytest.fixture(scope="module")
def criteria_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("criteria")
    path = _case(tmp)
    return path, tmp


@pytest.mark.slow
def test_criteria_verb_against_the_independent_box_computation(criteria_run, capsys):
    path, tmp = criteria_run
    out_file = tmp / "report.nc"
    assert main(["criteria", str(path), "--out", str(out_file)]) == 0
    text = capsys.readouterr().out
    ref = box.box_reference()
    with xr.open_dataset(out_file) as ds:
        a = dict(ds.attrs)
    # the case's table (heel every 2.5 deg, heave every 0.25 m) against the exact box;
    # measured: angles within 4.6e-6 rad (phi_f), A1 1.7e-7 and A2 4.0e-5 relative
    assert a["phi1"] == pytest.approx(ref["phi1"], abs=2e-5)
    assert a["phi2"] == pytest.approx(ref["phi2"], abs=2e-5)
    assert a["phi_f"] == pytest.approx(ref["phi_f"], abs=2e-5)
    assert a["phi_limit"] == pytest.approx(ref["phi_f"], abs=2e-5)  # the opening floods before phi_v
    assert ref["phi_f"] < ref["phi_v"] - 5 * box.DEG
    assert a["A1"] == pytest.approx(ref["A1"], rel=2e-4)
    assert a["A2"] == pytest.approx(ref["A2"], rel=2e-4)
    # A2 to phi_v instead of phi_f would be far off
    assert abs(a["A2"] - ref["A2"]) < 0.1 * abs(_a2_to(ref["phi_v"], ref) - ref["A2"])
    assert f"phi_f {math.degrees(ref['phi_f']):7.2f}" in text
    assert "1 openings" in text


def _a2_to(limit, ref):
    from scipy.integrate import quad

    return quad(box._h2, ref["phi2"], limit, limit=200)[0]


@pytest.mark.slow
def test_criteria_without_openings_says_so_and_ends_at_phi_v(tmp_path, capsys):
    path = _case(tmp_path, openings=False)
    assert main(["criteria", str(path)]) == 0
    text = capsys.readouterr().out
    assert "no [ship] openings" in text
    ref = box.box_reference()
    assert f"phi_v {math.degrees(ref['phi_v']):7.2f}" in text
    assert "phi_f    n/a" in text


@pytest.mark.slow
def test_check_reports_the_condition_and_what_would_run(criteria_run, capsys):
    path, _ = criteria_run
    assert main(["check", str(path)]) == 0
    text = capsys.readouterr().out
    assert "box.gdf" in text
    ref = box.box_reference()
    assert f"phi_f {math.degrees(ref['phi_f']):.2f} deg" in text
    assert "second at t = 2 s; 5 s at dt = 0.01 s (500 steps)" in text
    # the static start: half the load's weight in each rope (symmetric fore and aft)
    w = M_LOAD * box.G / 1e6
    assert f"rope tensions {w / 2:.4g} and {w / 2:.4g} MN" in text
    assert "no errors" in text


@pytest.mark.slow
def test_case_openings_are_read_and_checked(tmp_path):
    case = read_case(_case(tmp_path))
    np.testing.assert_array_equal(case.openings, [box.OPENING])
    bad = _case(tmp_path, openings=False).read_text().replace("[load]", "openings = [[1.0, 2.0]]\n\n[load]")
    (tmp_path / "bad.toml").write_text(bad)
    with pytest.raises(CaseError, match=r"\[ship\] openings must be a list of \[x, y, z\] points"):
        read_case(tmp_path / "bad.toml")


@pytest.mark.slow
def test_check_exits_non_zero_on_a_bad_file(tmp_path, capsys):
    path = _case(tmp_path, openings=False, extra='[radiation]\nfile = "missing.nc"\n')
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "missing.nc not found" in err


@pytest.mark.parametrize("fmt, missing", [("wamit", "rho"), ("nemoh", "rho")])
def test_radiation_formats_without_a_stated_density_are_refused(tmp_path, fmt, missing):
    (tmp_path / "data.1").write_text("0.0 1 1 1.0\n")
    path = _case(tmp_path, openings=False,
                 extra=f'[radiation]\nfile = "data.1"\nformat = "{fmt}"\nreference_point = [50.0, 0.0, 4.0]\n')
    with pytest.raises(CaseError, match=rf"\[radiation\] {missing} is required with format = '{fmt}'"):
        read_case(path)


@pytest.mark.slow
def test_radiation_format_from_an_unknown_extension_is_refused(tmp_path):
    (tmp_path / "data.xyz").write_text("")
    path = _case(tmp_path, openings=False, extra='[radiation]\nfile = "data.xyz"\n')
    with pytest.raises(CaseError, match="cannot tell the format from the extension '.xyz'"):
        read_case(path)


# the linear case of test_case_file with a ship COG and a [radiation] section
_INERTIA = "inertia = [3.4e9, 3.3e10, 3.3e10]"
LINEAR_WITH_BEM = (CASE.replace("{", "{{").replace("}", "}}")
                   .replace(_INERTIA, _INERTIA + "\ncog = [74.69, 0.0, 11.5]")
                   .replace("[run]", '[radiation]\nfile = "{file}"\nreference_point = [0.0, 0.0, 0.0]\n'
                                     '{extra}\n\n[run]')
                   .replace("[output]\nfile = \"out.nc\"", ""))


@pytest.mark.slow
def test_check_prints_the_data_quality_report_of_the_bem_file(tmp_path, capsys):
    from lossofload.demo.ship import demo_hydrodata

    hydro = demo_hydrodata()
    q = hydro.quality()
    file = DATA_DEMO
    path = tmp_path / "case.toml"
    path.write_text(LINEAR_WITH_BEM.format(file=file, extra=""))
    assert main(["check", str(path)]) == 0
    text = capsys.readouterr().out
    worst = float(q["radiation_damping_asymmetry"].max())
    assert f"B symmetric to {worst:.2%}" in text
    assert "B positive semi-definite at every frequency" in text
    # the demo data's known spike (lossofload/demo/data/README.md) is reported
    spikes = [float(q.omega[k]) for k, i, j in zip(*np.nonzero(q["radiation_damping_spike_flag"].values)) if i <= j]
    assert spikes and all(f"at omega = {w:.4g} rad/s" in text for w in spikes)
    assert "radiation fit:" in text and "passive: True" in text


@pytest.mark.slow
def test_check_names_the_frequencies_where_the_data_are_not_passive(tmp_path, capsys):
    # the cylinder computed without a lid: a real irregular frequency near 8.2 rad/s
    path = tmp_path / "case.toml"
    nolid = Path(__file__).parent / "data" / "cylinder_heave_nolid.nc"
    path.write_text(LINEAR_WITH_BEM.format(file=nolid, extra=""))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert "not passive" in err and "8.2" in err and "Heave" in err
    path.write_text(LINEAR_WITH_BEM.format(file=nolid, extra='nonpassive = "drop"'))
    assert main(["check", str(path)]) == 0
    assert "dropped" in capsys.readouterr().out


def test_a_hams_case_folder_from_the_case_file(tmp_path):
    import test_bem_hams as hams

    hams.write_case(tmp_path / "hams_run", kind=2, depth=20.0)
    path = tmp_path / "case.toml"
    path.write_text(LINEAR_WITH_BEM.format(file="hams_run", extra='format = "hams"\nrho = 1025.0\n'
                                           'kind = "convolution"'))
    case = read_case(path)
    a, b = hams.coefficients(hams.OMEGA)
    np.testing.assert_allclose(case.hydro_data.omega, hams.OMEGA, rtol=2e-6)
    scale = np.sqrt(np.outer(np.diag(hams.B0), np.diag(hams.B0)))
    assert np.max(np.abs(case.hydro_data.radiation_damping - b) / scale) < 1e-5
    path.write_text(LINEAR_WITH_BEM.format(file="hams_run", extra='format = "hams"'))
    with pytest.raises(CaseError, match=r"\[radiation\] rho is required with format = 'hams'"):
        read_case(path)
