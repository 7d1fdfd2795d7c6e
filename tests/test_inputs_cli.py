"""Bad input on the command line: one line on stderr naming the input and
the way out, exit code 2 for an input that can never work and 1 for a run that could not
go on, no traceback unless --debug; output paths checked before any computation."""
import re
import shutil
import sys
import warnings
from pathlib import Path

import pytest
import test_case_file
from lossofload import cli
from lossofload.cli import main
from lossofload.errors import SimulationError

CASE = test_case_file.CASE


def run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.err.strip(), captured.out


def one_line(err):
    assert "Traceback" not in err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("lossofload: error: ")
    return err


def write(tmp_path, text, name="case.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("verb", ["simulate", "check", "criteria", "sweep"])
def test_a_missing_case_file(tmp_path, capsys, verb):
    code, err, _ = run(capsys, verb, str(tmp_path / "nope.toml"))
    assert code == 2 and "case file" in one_line(err) and "nope.toml not found" in err


def test_a_case_path_that_is_a_folder(tmp_path, capsys):
    code, err, _ = run(capsys, "simulate", str(tmp_path))
    assert code == 2 and "is a folder" in one_line(err)


def test_a_binary_case_file(tmp_path, capsys):
    p = tmp_path / "case.toml"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    code, err, _ = run(capsys, "simulate", str(p))
    assert code == 2 and "is not a text file" in one_line(err) and "case.toml" in err


@pytest.mark.parametrize("kind, name", [("hull", "hull.stl"), ("table", "table.nc")])
def test_a_missing_hydrostatics_file(tmp_path, capsys, kind, name):
    text = CASE.replace('kind = "linear"', f'kind = "{kind}"\nfile = "{name}"')
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, text)))
    assert code == 2 and f"[hydrostatics] file {tmp_path / name} not found" in one_line(err)


def test_a_garbage_stl(tmp_path, capsys):
    (tmp_path / "hull.stl").write_bytes(b"solid nonsense\nthis is not an stl file at all\n\x00\x01")
    text = CASE.replace("inertia = [3.4e9, 3.3e10, 3.3e10]", "inertia = [3.4e9, 3.3e10, 3.3e10]\ncog = [0, 0, 5]")
    text = text.replace('kind = "linear"', 'kind = "hull"\nfile = "hull.stl"')
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, text)))
    assert code == 2 and "hull mesh" in one_line(err) and "hull.stl" in err and "right file" in err


@pytest.mark.parametrize("extra, message", [
    ('file = "bem.nc"', "[radiation] file {tmp}/bem.nc not found"),
    ('file = "."\nformat = "capytaine"', "is a folder: a capytaine file is needed"),
    ('file = "bem.1"\nformat = "wamit"\nrho = 1025.0\nreference_point = [0, 0, 0]', "is not a text file"),
])
def test_bad_bem_files(tmp_path, capsys, extra, message):
    (tmp_path / "bem.1").write_bytes(b"\xff\xfe\x00garbage")
    text = CASE.replace("[run]", f"[radiation]\n{extra}\n\n[run]")
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, text)))
    assert code == 2 and message.format(tmp=tmp_path) in one_line(err)


def test_a_huge_delay_range(tmp_path, capsys):
    text = CASE + "\n[study]\ndelay_range = [0.0, 1e9, 1e-3]\n"
    code, err, _ = run(capsys, "sweep", str(write(tmp_path, text)))
    assert code == 2 and "[study] delay_range" in one_line(err) and "larger step" in err


@pytest.mark.parametrize("study, message", [
    ('distribution = "gamma"\nn = 10\nseed = 1', "do not fit scipy.stats.gamma"),
    ('distribution = "uniform"\ndistribution_args = [0.0, -1.0]\nn = 10\nseed = 1', "do not fit scipy.stats.uniform"),
    ('distribution = "nonsense"\nn = 10\nseed = 1', "is not a scipy.stats distribution"),
])
def test_bad_distributions(tmp_path, capsys, study, message):
    text = CASE + f"\n[study]\n{study}\n"
    code, err, _ = run(capsys, "monte-carlo", str(write(tmp_path, text)))
    assert code == 2 and message in one_line(err)


def test_a_run_that_cannot_go_on_exits_1(tmp_path, capsys, monkeypatch):
    def fail(*a, **k):
        raise SimulationError("at t = 13.845 s, the ship left the table's heave range")

    monkeypatch.setattr("lossofload.simulate", fail)
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, CASE)))
    assert code == 1 and "13.845 s" in one_line(err)


def test_a_fault_of_our_own_says_so_and_debug_shows_it(tmp_path, capsys, monkeypatch):
    def fail(*a, **k):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr("lossofload.simulate", fail)
    path = str(write(tmp_path, CASE))
    code, err, _ = run(capsys, "simulate", path)
    assert code == 1 and "a fault of lossofload" in one_line(err) and "--debug" in err
    with pytest.raises(ZeroDivisionError):
        main(["--debug", "simulate", path])


def test_ctrl_c_exits_130_without_a_traceback(tmp_path, capsys, monkeypatch):
    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr("lossofload.simulate", interrupted)
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, CASE)))
    assert code == 130 and err == "lossofload: interrupted"


@pytest.mark.parametrize("verb", ["simulate", "sweep", "criteria"])
def test_an_output_path_that_cannot_be_written_is_found_before_the_computation(tmp_path, capsys, monkeypatch,
                                                                               verb):
    (tmp_path / "afile").write_text("")
    computed = []
    monkeypatch.setattr("lossofload.simulate", lambda *a, **k: computed.append(1))
    monkeypatch.setattr("lossofload.studies.sweep_delay", lambda *a, **k: computed.append(1))
    monkeypatch.setattr("lossofload.stability.loading.lift_criteria", lambda *a, **k: computed.append(1))
    text = CASE + "\n[study]\ndelays = [1.0]\n"
    code, err, _ = run(capsys, verb, str(write(tmp_path, text)), "--out", str(tmp_path / "afile" / "out.nc"))
    assert code == 2 and "output folder" in one_line(err) and "afile" in err
    assert not computed


def test_an_output_path_that_is_a_folder(tmp_path, capsys):
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, CASE)), "--out", str(tmp_path))
    assert code == 2 and "is a folder: give a file name" in one_line(err)


def test_the_error_helper_maps_os_errors_to_the_file():
    code, text = cli._error(FileNotFoundError(2, "No such file or directory", "/x/y.nc"))
    assert code == 2 and text == "/x/y.nc: No such file or directory"
    assert cli._error(MemoryError())[0] == 2


@pytest.mark.slow
def test_sweep_with_results_resumes_after_an_interruption(tmp_path, capsys, monkeypatch):
    import lossofload.studies.sweep as studies
    import numpy as np
    import xarray as xr

    text = CASE.replace("duration = 10.0", "duration = 3.0") + "\n[study]\ndelay_range = [0.0, 2.0, 0.01]\n"
    path = str(write(tmp_path, text))
    results, out = tmp_path / "keep" / "sweep.npz", tmp_path / "full.nc"
    assert main(["sweep", path, "--out", str(out)]) == 0
    real, calls = studies._sweep_chunk, []

    def interrupted(*a):
        if len(calls) == 1:
            raise KeyboardInterrupt
        calls.append(1)
        return real(*a)

    monkeypatch.setattr(studies, "_sweep_chunk", interrupted)
    code, err, _ = run(capsys, "sweep", path, "--results", str(results), "--out", str(tmp_path / "part.nc"))
    assert code == 130 and f"completed outcomes are in {results}" in err and "resume" in err
    monkeypatch.setattr(studies, "_sweep_chunk", lambda *a: (calls.append(1), real(*a))[1])
    calls.clear()
    assert main(["sweep", path, "--results", str(results), "--out", str(tmp_path / "resumed.nc")]) == 0
    assert len(calls) == int(np.ceil(201 / cli.RESULTS_CHUNK)) - 1  # the saved chunk is not run again
    with xr.open_dataset(out) as a, xr.open_dataset(tmp_path / "resumed.nc") as b:
        np.testing.assert_array_equal(a.roll_max.values, b.roll_max.values)


@pytest.mark.parametrize("old, new, key", [
    ("mass = 2.21e7", 'mass = "heavy"', r"\[ship\] mass must be number"),
    ("mass = 2.21e7", "mass = true", r"\[ship\] mass must be number"),
    ("mass = 1.2e6", "mass = -1.2e6", r"\[load\] mass must be positive"),
    ("hook_length = 14.89", "hook_length = [14.89]", r"\[cranes\] hook_length must be number"),
    ("tips = [[-3.34, 32.92, 41.58], [-15.98, 32.92, 41.58]]", "tips = [[-3.34, 32.92, 41.58]]",
     r"\[cranes\] tips must be matrix2x3"),
    ('kind = "linear"', 'kind = "nonlinear"', r"\[hydrostatics\] kind must be 'linear', 'table' or 'hull'"),
    ("stiffness = [3.3e7, 1.03e9, 4.6e10]", "stiffness = [3.3e7, 1.03e9]",
     r"\[hydrostatics\] stiffness must be vector3 or matrix3"),
    ("buoyancy = 2.286e8", "", r"\[hydrostatics\] buoyancy is required"),
    ("linear = 2e8", "linear = 2e8\nquadratic = \"x\"", r"\[damping\] quadratic must be number"),
    ("dt = 0.01", "dt = 0", "dt must be positive"),
    ("dt = 0.01", "dt = 0.013", "duration must be a whole number of time steps"),
    ("duration = 10.0", "duration = -1.0", "duration must be finite and >= 0"),
    ("delay = 6.6", "delay = -2.0", "delay must be finite and >= 0"),
    ("[output]", "[outputs]", "unknown key 'outputs'"),
    ('file = "out.nc"', 'file = "out.nc"\nformat = "nc"', r"\[output\]: unknown key 'format'"),
    ("[run]", "[radiation]\norder = 14\n\n[run]", r"\[radiation\] file is required"),
    ("[run]", "[radiation]\nfile = \"x.nc\"\nkind = \"fast\"\n\n[run]", r"\[radiation\] file .*x.nc not found"),
    ("gravity = 9.81", "gravity = -9.81", "gravity must be >= 0"),
    # the static start: the stiffness and the gravity are named, not the hull, the COG or the cranes
    ("stiffness = [3.3e7, 1.03e9, 4.6e10]", "stiffness = [0.0, 0.0, 0.0]",
     r"stiffness .* restores nothing in heave, roll and pitch: .* no static start"),
    ("stiffness = [3.3e7, 1.03e9, 4.6e10]", "stiffness = [3.3e7, 0.0, 4.6e10]",
     r"stiffness .* restores nothing in roll"),
    ("gravity = 9.81", "gravity = 0.0", "gravity = 0: nothing hangs on the ropes"),
])
def test_bad_case_keys_are_one_line_naming_the_key(tmp_path, capsys, old, new, key):
    assert old in CASE
    code, err, _ = run(capsys, "simulate", str(write(tmp_path, CASE.replace(old, new, 1))))
    assert code == 2
    assert __import__("re").search(key, one_line(err)), err


def test_a_capsize_is_said_once_in_the_summary(tmp_path, capsys):
    # negative GM: the run stops where the ship capsizes; the summary says so, without
    # the library's warning about it beside
    text = CASE.replace("stiffness = [3.3e7, 1.03e9, 4.6e10]", "stiffness = [3.3e7, -1.03e9, 4.6e10]")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, _, out = run(capsys, "simulate", str(write(tmp_path, text)))
    said = [str(w.message) for w in caught]
    assert code == 0 and "CAPSIZED: |roll| reached 90 deg at t = " in out
    assert any("statically unstable upright" in m for m in said) and not any("capsized" in m for m in said), said


JONSWAP = 'type = "jonswap"\nhs = 2.0\ntp = 8.0\nheading_deg = 90\nomega_range = [0.2, 2.0]\nexcitation = "exc.nc"\n'
REGULAR = 'type = "regular"\namplitude = 1.0\nperiod = 9.0\nheading_deg = 90\nexcitation = "exc.nc"\n'


@pytest.mark.parametrize("waves, base, key", [
    (JONSWAP + "height = 3.0\n", None, r"\[waves\]: unknown key 'height'; known keys: .*hs"),
    (JONSWAP + "amplitude = 1.0\n", None, r"\[waves\] amplitude is not a key of type = 'jonswap'"),
    (REGULAR + "gamma = 3.3\n", None, r"\[waves\] gamma is not a key of type = 'regular'"),
    (REGULAR.replace("type = \"regular\"", "type = \"swell\""), None, r"\[waves\] type must be one of 'regular'"),
    (REGULAR.replace("type = \"regular\"\n", ""), None, r"\[waves\] type is required"),
    (REGULAR + "omega = 0.7\n", None, r"\[waves\] give exactly one of period \[s\] and omega"),
    (REGULAR.replace("period = 9.0\n", ""), None, r"\[waves\] give exactly one of period \[s\] and omega"),
    (REGULAR.replace("amplitude = 1.0\n", ""), None, r"\[waves\] amplitude is required"),
    (REGULAR.replace("amplitude = 1.0", "amplitude = \"big\""), None, r"\[waves\] amplitude must be number"),
    (REGULAR.replace("amplitude = 1.0", "amplitude = -1.0"), None, r"\[waves\] RegularWave amplitude .*>= 0"),
    (REGULAR.replace("heading_deg = 90\n", ""), None, r"\[waves\] heading_deg is required"),
    (REGULAR.replace("heading_deg = 90", "heading_deg = 30"), None,
     r"\[waves\] the wave heading 30 deg is none of the excitation data's headings .*heading_deg"),
    (JONSWAP.replace("hs = 2.0\n", ""), None, r"\[waves\] hs is required"),
    (JONSWAP.replace("omega_range = [0.2, 2.0]", "omega_range = [0.2]"), None,
     r"\[waves\] omega_range must be two numbers \[lo, hi\]"),
    (JONSWAP.replace("omega_range = [0.2, 2.0]\n", ""), None,
     r"\[waves\] .*lie outside the excitation data's frequencies \[0.2, 2\] rad/s.*omega_range = \[lo, hi\]"),
    (JONSWAP + "seed = -1\n", None, r"\[waves\] IrregularWave seed"),
    (JONSWAP + 'wave_phase = "moving"\n', None, r"\[waves\] wave_phase must be one of 'mean', 'displaced'"),
    (JONSWAP.replace('excitation = "exc.nc"', 'excitation = "none.nc"'), None,
     r"\[waves\] excitation .*none.nc not found"),
    (JONSWAP.replace('excitation = "exc.nc"', 'excitation = "exc.nc"\nformat = "wamit"'), None,
     r"\[waves\] rho is required with format = 'wamit'"),
    # where the excitation is to come from: never guessed
    (JONSWAP.replace('excitation = "exc.nc"\n', ""), None,
     r"\[waves\] needs the ship's wave excitation: give \[waves\] excitation = \"file\""),
    (JONSWAP.replace('excitation = "exc.nc"\n', 'rho = 1025.0\n'), None,
     r"\[waves\] rho is a key of the excitation file: give \[waves\] excitation"),
    (JONSWAP.replace('excitation = "exc.nc"\n', ""), '[radiation]\nfile = "heave.nc"\n',
     r"\[waves\] needs the ship's wave excitation, and \[radiation\] file heave.nc holds none .*excitation = "),
    (JONSWAP, "no cog", r"\[ship\] cog is needed with \[waves\]"),
])
def test_bad_waves_keys_are_one_line_naming_the_key(tmp_path, capsys, waves, base, key):
    shutil.copy(test_case_file.BARGE_EXCITATION, tmp_path / "exc.nc")
    shutil.copy(Path(test_case_file.__file__).parent / "data" / "cylinder_heave.nc", tmp_path / "heave.nc")
    text = CASE if base == "no cog" else test_case_file.WAVE_CASE
    if base not in (None, "no cog"):
        text = text.replace("[run]", f"{base}\n[run]")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code, err, _ = run(capsys, "simulate", str(write(tmp_path, text + "\n[waves]\n" + waves)))
    assert code == 2
    assert re.search(key, one_line(err)), err


def test_study_verbs_without_waves_refuse_them(tmp_path, capsys):
    shutil.copy(test_case_file.BARGE_EXCITATION, tmp_path / "exc.nc")
    text = test_case_file.WAVE_CASE + "\n[study]\ndelays = [1.0]\nhook_lengths = [10.0]\nyaws_deg = [90.0]\n"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code, err, _ = run(capsys, "map", str(write(tmp_path, text + "\n[waves]\n" + JONSWAP)))
    assert code == 2
    assert ("lossofload map runs in calm water only ([waves] is read by simulate, sweep and monte-carlo)"
            in one_line(err))


def test_a_warning_is_one_line_on_stderr_and_the_library_keeps_its_format(monkeypatch, capsys):
    def warn_and_stop(args):
        warnings.warn("the data say\n  something", UserWarning, stacklevel=1)
        return 0

    monkeypatch.setattr(cli, "_check", warn_and_stop)
    before = warnings.formatwarning
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        # Python's default showwarning, writing to the stderr that capsys captures
        warnings.showwarning = lambda m, c, f, n, file=None, line=None: sys.stderr.write(
            warnings.formatwarning(m, c, f, n, line))
        assert main(["check", "case.toml"]) == 0
    err = capsys.readouterr().err
    assert err == "lossofload: warning (UserWarning): the data say something\n"
    assert warnings.formatwarning is before
