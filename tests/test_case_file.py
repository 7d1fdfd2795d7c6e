"""Case files (`lossofload simulate CASE.toml`): the same run as the API, every key
checked, unknown keys refused with the known ones."""
import math
import re
import shutil
import textwrap
import warnings
from pathlib import Path

import cases
import lossofload as lol
import numpy as np
import pytest
import xarray as xr
from lossofload.cli import main
from lossofload.io.bem import read_capytaine
from lossofload.io.case import CaseError, load_case, read_case

CASE = textwrap.dedent("""
    [ship]
    mass = 2.21e7
    inertia = [3.4e9, 3.3e10, 3.3e10]

    [load]
    mass = 1.2e6
    radii_of_gyration = [1.50, 4.05, 4.24]
    eyes = [[6.32, 0.0, 2.92], [-6.32, 0.0, 2.92]]

    [cranes]
    tips = [[-3.34, 32.92, 41.58], [-15.98, 32.92, 41.58]]
    hook_length = 14.89

    [hydrostatics]
    kind = "linear"
    stiffness = [3.3e7, 1.03e9, 4.6e10]
    buoyancy = 2.286e8

    [damping]
    linear = 2e8

    [run]
    delay = 6.6
    duration = 10.0
    dt = 0.01
    gravity = 9.81

    [output]
    file = "out.nc"
""")


def write(tmp_path, text):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


@pytest.mark.slow
def test_case_file_runs_the_same_simulation_as_the_api(tmp_path, capsys):
    path = write(tmp_path, CASE)
    assert main(["simulate", str(path)]) == 0
    assert "peak roll phi_max" in capsys.readouterr().out
    lift = lol.TandemLift(lol.RigidBody(2.21e7, np.diag([3.4e9, 3.3e10, 3.3e10])),
                          lol.RigidBody(1.2e6, 1.2e6 * np.diag(cases.LOAD_RADII_OF_GYRATION) ** 2),
                          cases.CRANE_TIPS, cases.EYES, cases.HOOK_LENGTH,
                          hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS, 2.286e8),
                          damping=lol.RollDamping(2e8))
    ref = lol.simulate(lift, delay=6.6, duration=10.0, dt=0.01)
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        np.testing.assert_array_equal(saved.ship_attitude.values, ref.ship_attitude.values)


@pytest.mark.parametrize("edit, match", [
    (("[run]", "[run]\nspeed = 3"),
     r"\[run\]: unknown key 'speed'; known keys: delay, dt, duration, first_failure, gravity"),
    (("[output]", "[outputs]"), r"unknown key 'outputs'; known keys: .*output"),
    (("hook_length = 14.89", ""), r"\[cranes\] hook_length is required"),
    (("dt = 0.01", "dt = \"fast\""), r"\[run\] dt must be number, got 'fast'"),
    (("kind = \"linear\"", "kind = \"magic\""), r"\[hydrostatics\] kind must be 'linear', 'table' or 'hull'"),
    (("radii_of_gyration = [1.50, 4.05, 4.24]", "radii_of_gyration = [1.5, 4.05]"),
     r"\[load\] radii_of_gyration must be vector3"),
    (("mass = 1.2e6", "mass = -1.2e6"), r"\[load\] mass must be positive"),
    (("inertia = [3.4e9, 3.3e10, 3.3e10]", ""), r"\[ship\] give exactly one of inertia and radii_of_gyration"),
])
def test_bad_case_files_are_refused_naming_the_key(tmp_path, edit, match):
    path = write(tmp_path, CASE.replace(*edit, 1))
    with pytest.raises(CaseError, match=match):
        load_case(path)


def test_cli_reports_case_errors_without_a_traceback(tmp_path, capsys):
    path = write(tmp_path, CASE.replace("[run]", "[run]\nspeed = 3", 1))
    assert main(["simulate", str(path)]) == 2
    assert "unknown key 'speed'" in capsys.readouterr().err


STUDY = CASE.replace("duration = 10.0", "duration = 20.0") + textwrap.dedent("""
    [study]
    delay_range = [0.0, 6.0, 1.5]
    hook_lengths = [8.0, 16.0]
    yaws_deg = [90.0, 270.0]
    distribution = "uniform"
    distribution_args = [0.0, 6.0]
    n = 12
    seed = 5
""")


@pytest.mark.slow
@pytest.mark.parametrize("verb", ["sweep", "map", "compare", "monte-carlo"])
def test_study_verbs_give_the_api_results(tmp_path, verb, capsys):
    import scipy.stats

    path = write(tmp_path, STUDY.replace('file = "out.nc"', 'file = "out.nc"\nplot = "out.png"'))
    assert main([verb, str(path)]) == 0
    assert (tmp_path / "out.png").stat().st_size > 10_000
    lift, run, _ = load_case(path)
    delays = np.arange(0.0, 6.01, 1.5)
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        if verb == "sweep":
            ref = lol.sweep_delay(lift, delays, run["duration"], run["dt"])
        elif verb == "map":
            ref = lol.sweep_configurations(lift, [8.0, 16.0], np.radians([90.0, 270.0]), delays, run["duration"],
                                           run["dt"])
        elif verb == "compare":
            ref = lol.compare_configurations(lift, [8.0, 16.0], np.radians([90.0, 270.0]), delays, run["duration"],
                                             run["dt"])
            np.testing.assert_array_equal(saved.coupled_roll.values, ref.coupled_roll.values)
        else:
            ref = lol.monte_carlo(lift, scipy.stats.uniform(0.0, 6.0), n=12, seed=5, duration=run["duration"],
                                  dt=run["dt"])
        np.testing.assert_array_equal(saved.roll_max.values, ref.roll_max.values)


def test_study_verb_names_missing_study_keys(tmp_path, capsys):
    path = write(tmp_path, CASE)
    assert main(["map", str(path)]) == 2
    assert "[study] needs delays, hook_lengths, yaws for lossofload map" in capsys.readouterr().err


ROPES = """
[ropes]
ea = 1.27e8
falls = 16
damping = 1e5
breaking_load = 1.0e7
"""


@pytest.mark.slow
def test_elastic_ropes_from_the_case_file_run_as_the_api(tmp_path, capsys):
    text = CASE.replace("hook_length = 14.89", "hook_length = 14.89\ntip_stiffness = [6e6, 6e6, 1.2e7]")
    text = text.replace("delay = 6.6\n", "") + ROPES
    path = write(tmp_path, text)
    lift, run, _ = load_case(path)
    assert run["delay"] is None
    first, remaining = lift.ropes
    assert (first.ea, first.falls, first.damping, first.breaking_load) == (1.27e8, 16, 1e5, None)
    assert remaining.breaking_load == 1.0e7
    np.testing.assert_array_equal(lift.tip_stiffness[1], np.diag([6e6, 6e6, 1.2e7]))
    assert main(["simulate", str(path)]) == 0
    out = capsys.readouterr().out
    api = lol.simulate(lift, delay=None, duration=10.0, dt=0.01)
    t_f = api.attrs["failure_time"]
    assert 0 < t_f < 10.0  # the tension decides
    assert f"second failure at t = {t_f:.2f} s (by tension)" in out
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        np.testing.assert_array_equal(saved.rope_tensions.values, api.rope_tensions.values)


@pytest.mark.parametrize("extra, message", [
    ("[ropes]\nfalls = 0\nea = 1e8\n", r"\[ropes\] Rope falls must be a whole number"),
    ("[ropes]\nea = -1.0\n", r"\[ropes\] Rope ea must be positive"),
    ("[ropes]\nbogus = 1\n", r"\[ropes\]: unknown key 'bogus'"),
])
def test_bad_rope_keys_are_refused_with_the_key(tmp_path, extra, message):
    with pytest.raises(CaseError, match=message):
        load_case(write(tmp_path, CASE + extra))


def test_tip_stiffness_without_elastic_ropes_is_refused(tmp_path):
    text = CASE.replace("hook_length = 14.89", "hook_length = 14.89\ntip_stiffness = [6e6, 6e6, 1.2e7]")
    with pytest.raises(CaseError, match=r"tip_stiffness needs elastic ropes: give \[ropes\] ea"):
        load_case(write(tmp_path, text))


@pytest.mark.slow
@pytest.mark.parametrize("verb", ["sweep", "map", "compare", "monte-carlo"])
def test_every_study_verb_keeps_and_resumes_from_its_results(tmp_path, verb, monkeypatch):
    """--results FILE: the same outcomes as without it; run again, nothing is computed
    again (a study of many sweeps keeps one file per sweep, FILE's stem.<part>.npz)."""
    import lossofload.studies.sweep as sweeps

    path = write(tmp_path, STUDY)
    results = tmp_path / "keep" / "study.npz"
    assert main([verb, str(path), "--out", str(tmp_path / "plain.nc")]) == 0
    assert main([verb, str(path), "--results", str(results), "--out", str(tmp_path / "kept.nc")]) == 0
    files = sorted(p.name for p in results.parent.iterdir())
    assert files == (["study.npz"] if verb in ("sweep", "monte-carlo") else
                     [f"study.{'map' if verb == 'map' else 'configuration'}{k}.npz" for k in
                      (["0-0", "0-1", "1-0", "1-1"] if verb == "map" else ["0", "1"])])
    calls = []
    monkeypatch.setattr(sweeps, "_sweep_chunk", lambda *a: calls.append(1))
    assert main([verb, str(path), "--results", str(results), "--out", str(tmp_path / "again.nc")]) == 0
    assert calls == []  # everything came from the files
    with xr.open_dataset(tmp_path / "plain.nc") as a, xr.open_dataset(tmp_path / "kept.nc") as b, \
            xr.open_dataset(tmp_path / "again.nc") as c:
        np.testing.assert_array_equal(a.roll_max.values, b.roll_max.values)
        np.testing.assert_array_equal(a.roll_max.values, c.roll_max.values)


@pytest.mark.slow
def test_breaking_load_verbs_give_the_api_results(tmp_path, capsys):
    """[study] breaking_loads (lossofload breaking-load) and breaking_load_distribution
    (lossofload monte-carlo) from a case file with elastic ropes: the API's outcomes."""
    import scipy.stats

    text = CASE.replace("delay = 6.6\n", "").replace("duration = 10.0", "duration = 6.0") + ROPES.replace(
        "breaking_load = 1.0e7\n", "") + textwrap.dedent("""
        [study]
        breaking_loads = [6.5e6, 8.0e6, 1.0e9]
        breaking_load_distribution = "norm"
        breaking_load_distribution_args = [8.0e6, 1.0e6]
        n = 6
        seed = 3
        """)
    path = write(tmp_path, text)
    lift, run, _ = load_case(path)
    assert main(["breaking-load", str(path), "--out", str(tmp_path / "b.nc")]) == 0
    ref = lol.sweep_breaking_load(lift, [6.5e6, 8.0e6, 1.0e9], run["duration"], run["dt"], delay=None)
    with xr.open_dataset(tmp_path / "b.nc") as saved:
        np.testing.assert_array_equal(saved.roll_max.values, ref.roll_max.values)
        np.testing.assert_array_equal(saved.failure_time.values, ref.failure_time.values)
    assert np.isfinite(ref.failure_time.values[0]) and np.isnan(ref.failure_time.values[-1])  # 1 GN never reached
    assert main(["monte-carlo", str(path), "--out", str(tmp_path / "m.nc")]) == 0
    mc = lol.monte_carlo(lift, None, n=6, seed=3, duration=run["duration"], dt=run["dt"],
                         breaking_load_distribution=scipy.stats.norm(8.0e6, 1.0e6))
    with xr.open_dataset(tmp_path / "m.nc") as saved:
        np.testing.assert_array_equal(saved.roll_max.values, mc.roll_max.values)
    assert main(["breaking-load", str(path), "--results", str(tmp_path / "r.npz")]) == 2
    assert "leave out --results" in capsys.readouterr().err


def test_check_states_the_axial_mode_and_the_step_limit_of_elastic_ropes(tmp_path, capsys):
    text = CASE + ROPES
    path = write(tmp_path, text)
    lift, run, _ = load_case(path)
    omega, dt_max = lift.axial_mode()
    assert dt_max == pytest.approx(2.0 / omega)  # RK4's dt omega <= 2 (docs/conventions.md)
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"axial mode {omega:.3g} rad/s, RK4 needs dt <= {dt_max:.3g} s" in out
    assert "breaking load 10 MN" in out


def test_monte_carlo_verb_says_over_how_many_samples_its_probability_is(tmp_path, capsys):
    # delays U(0, 40) in a 20 s run: some samples have no second failure within it
    path = write(tmp_path, STUDY.replace("distribution_args = [0.0, 6.0]", "distribution_args = [0.0, 40.0]"))
    with pytest.warns(UserWarning, match="sampled delays are at or after the end of the run"):
        assert main(["monte-carlo", str(path)]) == 0
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        within = 12 - int(saved.n_no_second_failure)
        assert within == int(np.sum(saved.delay.values < 20.0)) and 0 < within < 12
    assert f"over the {within} whose delay is within the run" in capsys.readouterr().out


def test_a_hull_case_says_where_the_free_surface_is_in_the_mesh(tmp_path):
    """[hydrostatics] waterline: the free surface's z in the mesh file. A BEM mesh that
    ends there (a box's wetted surface, lid at z = 2 m, body origin 2 m under water) is
    refused for the table; without the key its flat top is flagged."""
    from lossofload.errors import InputError
    from lossofload.hydrostatics.hull import MeshWarning
    from lossofload.io.mesh import write_gdf_mesh

    box = lol.Hull.box(20.0, 8.0, 6.0)
    write_gdf_mesh(tmp_path / "lid.gdf", box.vertices - np.array([0.0, 0.0, 4.0]), box.faces)  # z in [-4, 2]
    hull_case = CASE.replace("mass = 2.21e7\n", "mass = 2.21e7\ncog = [10.0, 0.0, 1.0]\n", 1).replace(
        'kind = "linear"\nstiffness = [3.3e7, 1.03e9, 4.6e10]\nbuoyancy = 2.286e8\n',
        'kind = "hull"\nfile = "lid.gdf"\nheel_nodes = 8\n')
    with pytest.raises(InputError, match=r"'lid' ends at its waterline z = 2 m \(no freeboard.*a hydrostatic table "
                                         r"needs the hull above water"):
        load_case(write(tmp_path, hull_case.replace('heel_nodes = 8\n', 'heel_nodes = 8\nwaterline = 2.0\n')))
    with pytest.warns(MeshWarning, match=r"lid.gdf: its top is one flat plane, z = 2 m"):
        lift, _, _ = load_case(write(tmp_path, hull_case))
    assert isinstance(lift.hydrostatics, lol.HydrostaticTable)


BARGE_EXCITATION = Path(__file__).parent / "data" / "box_barge_excitation.nc"
# the test case with a COG (the excitation data's coordinates) and the box barge's excitation
WAVE_CASE = CASE.replace("inertia = [3.4e9, 3.3e10, 3.3e10]", "inertia = [3.4e9, 3.3e10, 3.3e10]\ncog = [0, 0, 5]")


def waves_case(tmp_path, waves: str, base: str = WAVE_CASE) -> Path:
    """The case with a [waves] section (the box barge's excitation file, copied beside it)."""
    shutil.copy(BARGE_EXCITATION, tmp_path / "exc.nc")
    return write(tmp_path, base + "\n[waves]\n" + textwrap.dedent(waves))


def barge_excitation():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", lol.radiation.HydroDataWarning)
        return read_capytaine(BARGE_EXCITATION)


@pytest.mark.parametrize("waves, expected", [
    ('type = "regular"\namplitude = 0.5\nperiod = 8.0\nheading_deg = 90\nphase_deg = 30\nramp = 12.0',
     lambda: lol.waves.RegularWave(0.5, 2 * math.pi / 8.0, math.pi / 2, math.radians(30.0), ramp=12.0)),
    ('type = "regular"\namplitude = 1.0\nomega = 0.7\nheading_deg = 180',
     lambda: lol.waves.RegularWave(1.0, 0.7, math.pi)),
    ('type = "jonswap"\nhs = 2.5\ntp = 9.0\ngamma = 2.0\nheading_deg = 45\nseed = 7\nn_components = 50\n'
     'omega_range = [0.3, 1.9]\nramp = 0',
     lambda: lol.waves.IrregularWave(lol.waves.Jonswap(2.5, 9.0, 2.0), math.radians(45.0), 7, 50, (0.3, 1.9),
                                     ramp=0.0)),
    ('type = "pierson-moskowitz"\nhs = 1.5\ntp = 7.0\nheading_deg = 0\nomega_range = [0.2, 2.0]',
     lambda: lol.waves.IrregularWave(lol.waves.PiersonMoskowitz(1.5, 7.0), 0.0, omega_range=(0.2, 2.0))),
])
def test_each_wave_type_reads_to_the_wave_built_in_python(tmp_path, waves, expected):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", lol.radiation.HydroDataWarning)
        warnings.simplefilter("ignore", lol.waves.WaveWarning)  # the spectra's tails beyond the data
        case = read_case(waves_case(tmp_path, waves + '\nexcitation = "exc.nc"\n'))
    wave = expected()
    assert case.waves == wave and type(case.waves) is type(wave)
    # the same components, so the same sea (equality compares the inputs only)
    for got, want in zip(case.waves.components(), wave.components()):
        np.testing.assert_array_equal(got, want)
    assert case.run["waves"] == wave and case.run["wave_phase"] == "mean"
    assert case.excitation is not None and case.lift.excitation is case.excitation
    assert case.files[-1] == tmp_path / "exc.nc"


@pytest.mark.slow
def test_a_bem_file_with_excitation_and_no_waves_runs_calm(tmp_path):
    # the [radiation] file holds an excitation; without [waves] the lift has none and
    # simulate gets no waves (the same run as before [waves] existed)
    shutil.copy(BARGE_EXCITATION, tmp_path / "exc.nc")
    text = WAVE_CASE.replace("[run]", '[radiation]\nfile = "exc.nc"\nnonpassive = "drop"\norder = 4\n\n[run]')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = read_case(write(tmp_path, text))
    assert case.hydro_data.excitation is not None
    assert case.waves is None and case.excitation is None and case.lift.excitation is None
    assert set(case.run) == {"delay", "duration", "dt"}


@pytest.mark.slow
def test_simulate_with_waves_gives_the_bits_of_the_api_call(tmp_path, capsys):
    path = waves_case(tmp_path, 'type = "jonswap"\nhs = 2.0\ntp = 8.0\nheading_deg = 90\nseed = 3\n'
                                'omega_range = [0.2, 2.0]\nwave_phase = "displaced"\nexcitation = "exc.nc"\n')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["simulate", str(path)]) == 0
        lift = lol.TandemLift(lol.RigidBody(2.21e7, np.diag([3.4e9, 3.3e10, 3.3e10]), cog=[0.0, 0.0, 5.0]),
                              lol.RigidBody(1.2e6, 1.2e6 * np.diag(cases.LOAD_RADII_OF_GYRATION) ** 2),
                              cases.CRANE_TIPS, cases.EYES, cases.HOOK_LENGTH,
                              hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS, 2.286e8),
                              damping=lol.RollDamping(2e8), excitation=barge_excitation())
        wave = lol.waves.IrregularWave(lol.waves.Jonswap(2.0, 8.0), math.pi / 2, seed=3, omega_range=(0.2, 2.0))
        ref = lol.simulate(lift, delay=6.6, duration=10.0, dt=0.01, waves=wave, wave_phase="displaced")
        calm = lol.simulate(lift, delay=6.6, duration=10.0, dt=0.01)
    assert "in waves: IrregularWave(spectrum=Jonswap(hs=2.0, tp=8.0" in capsys.readouterr().out
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        np.testing.assert_array_equal(saved.ship_attitude.values, ref.ship_attitude.values)
        np.testing.assert_array_equal(saved.wave_elevation.values, ref.wave_elevation.values)
        assert saved.attrs["waves"] == repr(wave) and saved.attrs["wave_phase"] == "displaced"
    # the sea acts: a 2 m beam sea moves the roll by more than a rounding
    assert np.max(np.abs(ref.ship_attitude.values - calm.ship_attitude.values)) > 1e-4


@pytest.mark.slow
def test_sweep_passes_the_waves(tmp_path, capsys):
    text = WAVE_CASE + "\n[study]\ndelays = [2.0, 6.6]\n"
    path = waves_case(tmp_path, 'type = "regular"\namplitude = 1.0\nperiod = 9.0\nheading_deg = 90\n'
                                'excitation = "exc.nc"\n', base=text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["sweep", str(path), "--out", str(tmp_path / "sweep.nc")]) == 0
        case = read_case(path)
        ref = lol.sweep_delay(case.lift, [2.0, 6.6], 10.0, 0.01, waves=lol.waves.RegularWave(1.0, 2 * math.pi / 9.0,
                                                                                             math.pi / 2))
    with xr.open_dataset(tmp_path / "sweep.nc") as saved:
        np.testing.assert_array_equal(saved.roll_max.values, ref.roll_max.values)
        assert "RegularWave(amplitude=1.0" in saved.attrs["waves"]


@pytest.mark.slow
def test_monte_carlo_samples_the_sea_of_the_waves_and_prints_the_exceedance(tmp_path, capsys):
    import scipy.stats

    text = WAVE_CASE.replace('file = "out.nc"', 'file = "out.nc"\nplot = "mc.png"') + textwrap.dedent("""
        [study]
        distribution = "uniform"
        distribution_args = [0.0, 6.0]
        n = 6
        seed = 3
    """)
    path = waves_case(tmp_path, 'type = "jonswap"\nhs = 2.0\ntp = 8.0\nheading_deg = 90\nn_components = 40\n'
                                'omega_range = [0.2, 2.0]\nexcitation = "exc.nc"\n', base=text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["monte-carlo", str(path)]) == 0
        case = read_case(path)
        ref = lol.monte_carlo(case.lift, scipy.stats.uniform(0.0, 6.0), 6, 3, 10.0, 0.01, waves=case.waves)
    out = capsys.readouterr().out
    assert "P(phi_max > level) over 6 samples in long-crested JONSWAP Hs 2 m, Tp 8 s" in out
    assert "level [deg]         P     lower     upper       k       n" in out
    assert "no dynamic-roll limit: the criteria need the lever-arm curves of a hull" in out
    assert (tmp_path / "mc.png").stat().st_size > 10_000
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        np.testing.assert_array_equal(saved.roll_max.values, ref.roll_max.values)
        np.testing.assert_array_equal(saved.wave_seed.values, ref.wave_seed.values)


def test_check_reports_the_excitation_and_the_energy_outside(tmp_path, capsys):
    # Pierson-Moskowitz hs 2 m, tp 8 s on the barge's data (0.2 .. 2.0 rad/s): its m0
    # below omega is hs^2/16 exp(-5/4 (wp/omega)^4), so the fraction outside the data is
    # 1 - exp(-5/4 (wp/2)^4) + exp(-5/4 (wp/0.2)^4) = 2.93 %, above the 1 % of the warning
    path = waves_case(tmp_path, 'type = "pierson-moskowitz"\nhs = 2.0\ntp = 8.0\nheading_deg = 90\n'
                                'omega_range = [0.2, 2.0]\nexcitation = "exc.nc"\n')
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "wave excitation exc.nc: headings 0, 45, 90, 135, 180 deg" in out and "25 frequencies 0.2 .. 2 rad/s" in out
    assert "largest excitation per metre of wave amplitude over frequency and heading: Surge " in out
    wp = 2 * math.pi / 8.0
    expected = 1 - math.exp(-1.25 * (wp / 2.0) ** 4) + math.exp(-1.25 * (wp / 0.2) ** 4)
    found = re.search(r"waves: ([0-9.]+)% of the spectrum's energy \(m0\) lies outside the excitation data's "
                      r"frequencies \[0.2, 2\] rad/s: above 1%", out)
    assert found is not None, out
    assert abs(float(found.group(1)) / 100 - expected) <= 5e-5  # printed to 0.01 %
    assert "warning: WaveWarning: 2.93% of the wave spectrum's energy (m0) lies outside" in out


@pytest.mark.slow
def test_check_notes_excitation_data_without_waves(tmp_path, capsys):
    shutil.copy(BARGE_EXCITATION, tmp_path / "exc.nc")
    text = WAVE_CASE.replace("[run]", '[radiation]\nfile = "exc.nc"\nnonpassive = "drop"\norder = 4\n\n[run]')
    assert main(["check", str(write(tmp_path, text))]) == 0
    out = capsys.readouterr().out
    assert "wave excitation exc.nc: headings" in out and "no [waves]: the run is in calm water" in out
    assert main(["check", str(write(tmp_path, CASE))]) == 0
    assert "wave excitation: none in the data; the run is in calm water" in capsys.readouterr().out


# [wind] and [drag]: the case's wind and the hull's lateral resistance
WIND_CASE = CASE.replace("inertia = [3.4e9, 3.3e10, 3.3e10]",
                         "inertia = [3.4e9, 3.3e10, 3.3e10]\ncog = [70.0, 0.0, 11.0]") + """
[wind]
speed = 20.0
direction_deg = -90.0
area = 3000.0
centre = [70.0, 0.0, 25.0]
gust = "npd"
seed = 4

[drag]
coefficient = 1.0
length = 140.0
draught = 9.0
"""


@pytest.mark.slow
def test_wind_and_drag_sections_run_the_apis_simulation_and_check_reports_them(tmp_path, capsys):
    """[wind] and [drag] give the Wind and CrossFlowDrag of the API, bit for bit; check
    reports the wind's height and mean speed and the drag's draught."""
    path = write(tmp_path, WIND_CASE)
    assert main(["simulate", str(path)]) == 0
    ship = lol.RigidBody(2.21e7, np.diag([3.4e9, 3.3e10, 3.3e10]), cog=(70.0, 0.0, 11.0))
    lift = lol.TandemLift(ship, lol.RigidBody(1.2e6, 1.2e6 * np.diag(cases.LOAD_RADII_OF_GYRATION) ** 2),
                          cases.CRANE_TIPS, cases.EYES, cases.HOOK_LENGTH,
                          hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS, 2.286e8),
                          damping=lol.RollDamping(2e8), drag=lol.CrossFlowDrag(1.0, length=140.0, draught=9.0))
    wind = lol.Wind(20.0, np.radians(-90.0), 3000.0, (70.0, 0.0, 25.0), gust="npd", seed=4)
    ref = lol.simulate(lift, delay=6.6, duration=10.0, dt=0.01, wind=wind)
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        np.testing.assert_array_equal(saved.ship_attitude.values, ref.ship_attitude.values)
        assert float(np.abs(saved.wind_work).max()) > 0.0
    capsys.readouterr()
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "wind: Wind(speed=20.0" in out and "cross-flow drag: C_D 1, length 140 m, draught 9 m" in out


def test_a_case_files_first_failure_reaches_the_run_and_check_says_it(tmp_path, capsys):
    path = write(tmp_path, CASE.replace("[run]", "[run]\nfirst_failure = 2.5", 1))
    _, run, _ = load_case(path)
    assert run["first_failure"] == 2.5
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "first rope fails at t = 2.5 s (the load on both ropes until then), the second at t = 9.1 s" in out


@pytest.mark.slow
def test_monte_carlo_of_a_case_in_wind_with_its_first_failure_drawn_gives_the_apis_outcomes(tmp_path, capsys):
    """[wind], [drag] and [study] first_failure_distribution, duration_after_failure: the
    API's Monte Carlo, bit for bit, with the exceedance table stating the wind."""
    import scipy.stats

    text = WIND_CASE.replace('file = "out.nc"', 'file = "out.nc"\nplot = "mc.png"') + textwrap.dedent("""
        [study]
        distribution = "uniform"
        distribution_args = [0.0, 2.0]
        first_failure_distribution = "uniform"
        first_failure_distribution_args = [0.5, 1.5]
        duration_after_failure = 4.0
        n = 4
        seed = 3
    """)
    path = write(tmp_path, text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["monte-carlo", str(path)]) == 0
        case = read_case(path)
        ref = lol.monte_carlo(case.lift, scipy.stats.uniform(0.0, 2.0), 4, 3, None, 0.01, wind=case.wind,
                              first_failure_distribution=scipy.stats.uniform(0.5, 1.5), duration_after_failure=4.0)
    out = capsys.readouterr().out
    assert "each sample runs 4 s after its first failure ([run] duration is not used)" in out
    assert "P(phi_max > level) over 4 samples in calm water, wind 20 m/s (1-hour mean at 10 m)" in out
    assert (tmp_path / "mc.png").stat().st_size > 10_000
    with xr.open_dataset(tmp_path / "out.nc") as saved:
        for name in ("roll_max", "first_failure", "gust_seed", "failure_time"):
            np.testing.assert_array_equal(saved[name].values, ref[name].values)
