"""The own-ship example (docs/own_ship.md, examples/crane_barge/): the doc's commands run
as shown and print what it shows, its Python block runs, and the crane barge's numbers
hold against independent references: GM against the box formula KB + BM - KG, the
counter-ballast against the moment balance, phi2 and phi_f against a 2-D polygon
computation of the box section, the synchronous loss against the energy balance of the
lever-arm curve, and the Capytaine data against the long-wave limits of heave."""
import contextlib
import io
import math
import re
import shlex
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from lossofload import cli, simulate
from lossofload.io.case import read_case
from lossofload.stability.loading import lift_criteria
from polygon_reference import rect_clip_reference
from scipy.integrate import quad
from scipy.optimize import brentq
from test_readme import python_blocks

pytestmark = pytest.mark.slow

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "own_ship.md"
EXAMPLE = ROOT / "examples" / "crane_barge"
FILES = ("barge.gdf", "barge_bem.nc", "case.toml")
# the barge as README.md states it, independently of the case file's derived numbers
RHO, G = 1025.0, 9.81
LENGTH, BEAM, DEPTH, DRAUGHT = 100.0, 32.0, 7.5, 4.0
DEG = math.pi / 180

_CONSOLE = re.compile(r"^```console[ \t]*\n(.*?)^```[ \t]*$", re.DOTALL | re.MULTILINE)
_TIMING = re.compile(r"\bin \d+(\.\d+)? m?s\b")


def console_sessions(text: str) -> list[tuple[list[str], list[str]]]:
    """(argv after ``lossofload``, the output lines the doc shows) of every ``$ lossofload``
    line in the doc's ```console blocks, in order; a line ``...`` marks left-out output."""
    sessions: list[tuple[list[str], list[str]]] = []
    for block in _CONSOLE.finditer(text):
        for line in block.group(1).splitlines():
            if line.startswith("$ "):
                words = shlex.split(line[2:])
                assert words[0] == "lossofload", f"the doc's console line {line!r} is not a lossofload command"
                sessions.append((words[1:], []))
            elif sessions and line.strip() not in ("", "..."):
                sessions[-1][1].append(line)
    return sessions


_NEGATIVE_ZERO = re.compile(r"-(0\.0+)(?!\d)")


def _normal(line: str) -> str:
    """Timings vary, and so does the sign of a rounded zero."""
    return _NEGATIVE_ZERO.sub(r" \1", _TIMING.sub("in <time>", line.rstrip()))


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A copy of the example folder (the commands write their results there)."""
    d = tmp_path_factory.mktemp("crane_barge")
    for name in FILES:
        shutil.copy(EXAMPLE / name, d / name)
    return d


@pytest.fixture(scope="module")
def runs(workdir):
    """Every command of the doc, run in the copy: (argv, exit code, stdout, shown lines)."""
    out = []
    with pytest.MonkeyPatch.context() as mp, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the data's known warnings: examples/crane_barge/README.md
        mp.chdir(workdir)
        for argv, shown in console_sessions(DOC.read_text(encoding="utf-8")):
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                rc = cli.main(argv)
            out.append((argv, rc, buf.getvalue(), shown))
    return out


@pytest.fixture(scope="module")
def case(workdir):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c = read_case(workdir / "case.toml")
    raw = tomllib.loads((workdir / "case.toml").read_text())
    return c.lift, c, raw


# ---------------------------------------------------------------- the 2-D box section
# tests/polygon_reference.py: the heeled rectangle (CL, BL at the origin) lowered by t,
# clipped at the water z = 0, its area and centroid in earth axes (y, z)
def _sinkage(phi, mass):
    """How far the section's origin (CL, BL) lies below the water when it floats ``mass``."""
    need = mass / (RHO * LENGTH)
    reach = math.hypot(BEAM / 2, DEPTH)
    return brentq(lambda t: rect_clip_reference(BEAM, DEPTH, phi, t)[0] - need, -reach, reach, xtol=1e-13)


def _lever(phi, mass, g_yz):
    """h = y_G - y_B in earth axes [m] (positive rights towards smaller heel)."""
    _, yb, _ = rect_clip_reference(BEAM, DEPTH, phi, _sinkage(phi, mass))
    return g_yz[0] * math.cos(phi) - g_yz[1] * math.sin(phi) - yb


def _above_water(phi, point_yz, mass):
    return point_yz[0] * math.sin(phi) + point_yz[1] * math.cos(phi) - _sinkage(phi, mass)


@pytest.fixture(scope="module")
def box(case):
    """phi2, A1 and the dynamic angle of the ship alone after the loss, and phi_f of the
    case's openings, from the 2-D section (the box has no trim: COG over x = L/2)."""
    lift, _, raw = case
    ms, cog = lift.ship.mass, lift.ship.cog
    g_yz = (cog[1], cog[2])
    phi2 = brentq(lambda p: _lever(p, ms, g_yz), 0.01 * DEG, 30 * DEG, xtol=1e-13)
    a1 = -quad(lambda p: _lever(p, ms, g_yz), 0.0, phi2, epsabs=1e-12)[0]
    # the ship at rest upright when both ropes go: with no damping it rolls to where the
    # area under h2 beyond phi2 has taken up A1 (energy), damping stops it earlier
    phi_dyn = brentq(lambda x: quad(lambda p: _lever(p, ms, g_yz), phi2, x, epsabs=1e-12)[0] - a1,
                     phi2 + 1e-6, 40 * DEG, xtol=1e-13)
    step = 1e-4  # the slope of the lever at phi2: the GM of the ship alone at its equilibrium
    gm2 = (_lever(phi2 + step, ms, g_yz) - _lever(phi2 - step, ms, g_yz)) / (2 * step)
    openings = raw["ship"].get("openings", [])
    # the starboard side goes down after the loss: its openings flood first
    phi_f = min((brentq(_above_water, phi2, 60 * DEG, args=((o[1], o[2]), ms), xtol=1e-13)
                 for o in openings if o[1] < 0), default=math.nan)
    return dict(phi2=phi2, A1=a1, phi_dyn=phi_dyn, phi_f=phi_f, gm2=gm2)


# ---------------------------------------------------------------- the doc runs as shown
def test_the_doc_takes_the_case_through_every_verb():
    verbs = [argv[0] for argv, _ in console_sessions(DOC.read_text(encoding="utf-8"))]
    assert verbs == ["check", "criteria", "simulate", "sweep"]
    assert console_sessions("```console\n$ lossofload x a.toml\nout\n...\n\nmore\n```\n") == [
        (["x", "a.toml"], ["out", "more"])]


def test_doc_commands_exit_zero_and_print_what_the_doc_shows(runs):
    for argv, rc, stdout, shown in runs:
        assert rc == 0, f"lossofload {' '.join(argv)} exited {rc}"
        printed = [_normal(line) for line in stdout.splitlines()]
        for line in shown:
            assert _normal(line) in printed, f"lossofload {' '.join(argv)} did not print {line!r}:\n{stdout}"


_PRINTS = re.compile(r"^It prints[ \t]*\n\n```text[ \t]*\n(.*?)^```[ \t]*$", re.DOTALL | re.MULTILINE)


def test_doc_python_block_runs_and_prints_what_the_doc_shows(workdir, capsys):
    text = DOC.read_text(encoding="utf-8")
    blocks = python_blocks(text)
    shown = _PRINTS.search(text)
    assert blocks and shown, "docs/own_ship.md has no ```python block followed by what it prints"
    namespace: dict = {"__name__": "__own_ship__"}
    with pytest.MonkeyPatch.context() as mp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mp.chdir(workdir)
        for line, code in blocks:
            exec(compile("\n" * (line - 1) + code, str(DOC), "exec"), namespace)
    out = capsys.readouterr().out
    assert [_normal(v) for v in out.splitlines()] == [_normal(v) for v in shown.group(1).splitlines()]


# ---------------------------------------------------------------- physics of the barge
def test_the_mesh_is_the_closed_box():
    """The GDF holds the whole hull to the deck, in hull coordinates (transom, CL, base)."""
    from lossofload import Hull

    hull = Hull.from_file(EXAMPLE / "barge.gdf", waterline=4.0)  # the design draught, as in case.toml
    assert hull.volume == pytest.approx(LENGTH * BEAM * DEPTH, rel=1e-12)
    np.testing.assert_allclose(hull.bounds, [[0.0, -BEAM / 2, 0.0], [LENGTH, BEAM / 2, DEPTH]], atol=1e-12)


def test_gm_against_the_box_formula(case, box):
    """GM = KB + BM - KG with the load's weight at the crane tips (a suspended load acts
    there): KB = T/2, BM = B^2 / (12 T) for the box at the draught of ship and load. The
    ship alone after the loss sits heeled at phi2 = 4 deg: its GM is the slope of the
    lever there (0.21 m above its upright KM - KG, the wall-sided terms in phi2)."""
    lift, _, _ = case
    ms, ml = lift.ship.mass, lift.load.mass
    tips_z = lift.ship.cog[2] + lift.crane_tips[:, 2]
    assert np.allclose(tips_z, tips_z[0])
    t = (ms + ml) / (RHO * LENGTH * BEAM)
    assert t == pytest.approx(DRAUGHT, abs=1e-9)
    kg = (ms * lift.ship.cog[2] + ml * tips_z[0]) / (ms + ml)
    gm_box = t / 2 + BEAM ** 2 / (12 * t) - kg
    # the load at its hanging COG instead of the tips would be 1.0 m off, no load 2.3 m
    assert lift.metacentric_height() == pytest.approx(gm_box, abs=0.02)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the table's spline at the heeled equilibrium
        gm2 = lift.metacentric_height("ship_alone")
    assert gm2 == pytest.approx(box["gm2"], abs=0.02)


def test_gm_printed_by_check(runs, case, box):
    lift, _, _ = case
    stdout = next(s for argv, _, s, _ in runs if argv[0] == "check")
    found = re.search(r"GM with the load at the crane tips (-?\d+\.\d+) m; ship alone after the loss "
                      r"(-?\d+\.\d+) m", stdout)
    assert found, f"check printed no GM:\n{stdout}"
    ms, ml = lift.ship.mass, lift.load.mass
    kg = (ms * lift.ship.cog[2] + ml * (lift.ship.cog[2] + lift.crane_tips[0, 2])) / (ms + ml)
    assert float(found.group(1)) == pytest.approx(DRAUGHT / 2 + BEAM ** 2 / (12 * DRAUGHT) - kg, abs=0.02)
    assert float(found.group(2)) == pytest.approx(box["gm2"], abs=0.02)


def test_counter_ballast_floats_the_barge_upright(case):
    """The ship COG's y puts ship and load over the centre line (moment balance), and
    the static start is then upright and level (a ballast on the wrong side: 9.3 deg)."""
    from lossofload import _core

    lift, _, _ = case
    tips_hull = lift.ship.cog + lift.crane_tips
    ms, ml = lift.ship.mass, lift.load.mass
    assert ms * lift.ship.cog[1] + ml * tips_hull[:, 1].mean() == pytest.approx(0.0, abs=1e-5 * ml * BEAM)
    assert lift.ship.cog[0] == pytest.approx(LENGTH / 2) and tips_hull[:, 0].mean() == pytest.approx(LENGTH / 2)
    roll, pitch, _ = _core.tait_bryan_angles(lift.static_state().vector[None, 3:7])[0]
    assert abs(roll) < 0.01 * DEG and abs(pitch) < 0.01 * DEG


def test_phi2_and_phi_f_against_the_2d_section(case, box):
    """The heel after the loss and the downflooding angle of the starboard air pipe,
    against the polygon clipping of the section (with the load still aboard phi_f would
    be 1.0 deg smaller; the deck edge is under water from 13.2 deg)."""
    lift, c, raw = case
    assert raw["ship"]["openings"], "the case file names its openings"
    np.testing.assert_array_equal(c.openings, raw["ship"]["openings"])
    r = lift_criteria(lift, openings=c.openings)
    assert r.phi2 == pytest.approx(box["phi2"], abs=0.05 * DEG)
    assert r.A1 == pytest.approx(box["A1"], rel=0.01)
    assert r.phi_f == pytest.approx(box["phi_f"], abs=0.05 * DEG)


def test_phi_f_printed_by_criteria(runs, box):
    stdout = next(s for argv, _, s, _ in runs if argv[0] == "criteria")
    found = re.search(r"phi_f\s+(-?\d+\.\d+)", stdout)
    assert found, f"criteria printed no phi_f:\n{stdout}"
    assert float(found.group(1)) == pytest.approx(box["phi_f"] / DEG, abs=0.05)


def test_synchronous_loss_rolls_to_the_energy_balance(case, box):
    """Both ropes at t = 0: the ship, at rest upright, rolls past phi2; without damping
    and radiation to the angle where the lever-arm area has taken up A1 (within 3 %:
    heave and sway share the energy), with them less far."""
    lift, _, _ = case

    def peak(lt):
        res = simulate(lt, delay=0.0, duration=20.0, dt=0.01)
        return float(np.max(res.ship_attitude.sel(angle="roll").values))

    free = peak(lift.replace(damping=None, radiation=None))
    assert free == pytest.approx(box["phi_dyn"], rel=0.03)
    damped = peak(lift)
    assert box["phi2"] < damped < free


# ---------------------------------------------------------------- the BEM data
def test_capytaine_heave_against_long_wave_and_plate_limits(case):
    """Heave of the barge from barge_bem.nc (read as the case file reads it):

    - B33 at omega <= 0.2 rad/s (kL <= 0.4) against Haskind's relation with the long-wave
      exciting force X = rho g Awp - omega^2 (rho V + A33) per unit amplitude (deep water:
      B33 = omega^3 X^2 / (2 rho g^3)), within 5 %; Capytaine's data agree to 1.5 %.
    - A33 at omega = inf against strip theory of the flat-plate section, rho pi B^2 L / 8:
      within [0.7, 1.3] of it; the ends take some off (a 3-D plate of this aspect ratio
      has about 0.83 of the strip value), the 4 m draught (B/T = 8) adds some. A wrong
      normalisation (a factor 2, rho 1000 for a 1025 file, the wrong DOF) falls outside.
    """
    lift, _, raw = case
    from lossofload import read_capytaine

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hd = read_capytaine(EXAMPLE / raw["radiation"]["file"],
                            reference_point=raw["radiation"]["reference_point"])
    assert hd.rho == RHO and math.isinf(hd.water_depth)
    awp, vol = LENGTH * BEAM, LENGTH * BEAM * DRAUGHT
    k = hd.dofs.index("Heave")
    low = hd.omega <= 0.2 + 1e-9
    assert low.sum() >= 2
    w, a33, b33 = hd.omega[low], hd.added_mass[low, k, k], hd.radiation_damping[low, k, k]
    x = RHO * G * awp - w ** 2 * (RHO * vol + a33)
    np.testing.assert_allclose(b33, w ** 3 * x ** 2 / (2 * RHO * G ** 3), rtol=0.05)
    strip = RHO * math.pi * BEAM ** 2 * LENGTH / 8
    assert 0.7 < hd.added_mass_inf[k, k] / strip < 1.3
    # radiated power >= 0: B positive semi-definite at every frequency, to BEM noise
    # (-2.0e-4 measured, scaled by the diagonal peaks)
    scale = np.sqrt(np.max(np.abs(np.einsum("wii->wi", hd.radiation_damping)), axis=0))
    scaled = hd.radiation_damping / scale[None, :, None] / scale[None, None, :]
    assert np.linalg.eigvalsh((scaled + scaled.transpose(0, 2, 1)) / 2).min() > -1e-3
    # the damping of heave and roll has fallen to a few per cent of its peak at 3 rad/s
    for dof in ("Heave", "Roll"):
        b = hd.radiation_damping[:, hd.dofs.index(dof), hd.dofs.index(dof)]
        assert b[-1] < 0.05 * b.max() and np.all(b >= 0)


def test_the_roll_damping_is_the_stated_fraction_of_critical(case):
    """[damping] linear = 5.1 % of critical for the ship alone after the loss (README):
    2 sqrt(C44 (I44 + A44(omega_n))) with C44 = m g (KB + BM - KG) of the box, A44 of the
    BEM data moved to the ship COG, omega_n from the fixed point of the two."""
    lift, c, _ = case
    ms = lift.ship.mass
    t = ms / (RHO * LENGTH * BEAM)
    c44 = ms * G * (t / 2 + BEAM ** 2 / (12 * t) - lift.ship.cog[2])
    data = c.hydro_data.transferred(lift.ship.cog)
    k = data.dofs.index("Roll")
    omega = 1.0
    for _ in range(50):
        a44 = np.interp(omega, data.omega, data.added_mass[:, k, k])
        omega = math.sqrt(c44 / (lift.ship.inertia[0, 0] + a44))
    critical = 2 * math.sqrt(c44 * (lift.ship.inertia[0, 0] + a44))
    assert omega == pytest.approx(0.815, abs=0.005)
    assert lift.damping.linear / critical == pytest.approx(0.051, abs=0.0005)


def test_the_simulated_lift_conserves_energy(runs, workdir):
    """result.nc of `lossofload simulate`: total energy minus the work of the radiation
    and roll-damping forces is constant through both failures and the load's swing
    (largest drift 3.7e-5 measured), while those forces take 1.8 % of it: leaving out either
    work, or a force that does work unaccounted, would break the balance."""
    import xarray as xr

    assert any(argv[0] == "simulate" for argv, _, _, _ in runs)
    with xr.open_dataset(workdir / "result.nc") as res:
        budget = res.energy_budget.values
        dissipated = -(res.radiation_work.values[-1] + res.viscous_work.values[-1])
    assert np.max(np.abs(budget - budget[0])) < 1e-4 * abs(budget[0])
    assert dissipated > 0.01 * abs(budget[0])
