"""First-order wave excitation from every BEM reader, in the package's convention
(docs/conventions.md, "Waves and excitation"): a wave of elevation ``a cos(omega t + p)`` at the
reference point exerts ``Re(a e^{ip} X e^{i omega t})``.

Each reader gets a hand-written file whose values follow the program's own definition (WAMIT:
``Xbar = X / (rho g A L^m)`` in exp(+i omega t); HAMS: EFORCE's ``NREL + i NIMG = i EXFC / (rho g
A)`` with EXFC in exp(-i omega t) for its incident potential divided by i; Nemoh and Capytaine:
``|F| e^{i phase}`` in exp(-i omega t)) written from known X with phases that are neither 0 nor
180 deg, so a conjugated reader (phase sign) and a sign flip (180 deg) both fail. The data in
tests/data/cylinder_excitation* are one Capytaine computation (scripts/make_cylinder_excitation_bem.py)
in the four formats; the physics checks there use them against the long-wave limit and the
Haskind relation.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from lossofload.errors import InputError
from lossofload.io.bem import read_capytaine, read_hams, read_nemoh, read_wamit
from lossofload.radiation.hydrodata import HydroData, HydroDataWarning
from lossofload.waves import RegularWave, wave_number

DATA = Path(__file__).parent / "data"
RHO, G = 1025.0, 9.81
OMEGA = np.array([0.4, 0.9, 1.3])
HEADINGS_DEG = np.array([0.0, 30.0])
MODES = (1, 3, 5)  # surge, heave, pitch


def known_x():
    """X (n_omega, n_headings, 3) [N/m, N m/m]: magnitudes and phases (37, -118, 71 deg ...) that
    are neither 0 nor 180 deg."""
    mag = np.array([2.0e5, 7.0e5, 3.0e7])[None, None, :] * (1.0 + 0.1 * np.arange(3))[:, None, None]
    phase = np.radians(np.array([37.0, -118.0, 71.0]))[None, None, :] + np.radians(
        5.0 * np.arange(3))[:, None, None] + np.radians(HEADINGS_DEG / 3)[None, :, None]
    return mag * np.exp(1j * phase)


def radiation_lines(per_of, ulen=1.0):
    """``.1`` lines for a diagonal A, B of the three modes (the excitation tests need them only to be there)."""
    lines = []
    for w in OMEGA:
        for i in MODES:
            for j in MODES:
                value = 1.0 if i == j else 0.0
                lines.append(f"{per_of(w):14.6E}{i:6d}{j:6d}{value:14.6E}{value:14.6E}")
    return "\n".join(lines) + "\n"


def wamit_3_lines(x, *, per_of, ulen, convert):
    """``PER BETA I Mod Pha Re Im`` from X: ``convert(X, mode)`` the file's complex value."""
    lines = []
    for m, w in enumerate(OMEGA):
        for b, beta in enumerate(HEADINGS_DEG):
            for n, mode in enumerate(MODES):
                v = convert(x[m, b, n], mode)
                lines.append(f"{per_of(w):14.6E}{beta:14.6E}{mode:6d}{abs(v):14.6E}{math.degrees(np.angle(v)):14.6E}"
                             f"{v.real:14.6E}{v.imag:14.6E}")
    return "\n".join(lines) + "\n"


def test_wamit_3_scaling_and_phase_as_wamit_defines_it(tmp_path):
    """WAMIT: Xbar = X / (rho g A ULEN^m), m = 2 forces, 3 moments, exp(+i omega t) and the wave
    of elevation A cos(omega t) at the origin: the package's convention, X read as it is (a
    conjugated reader gives the phases' signs flipped: 37 deg read as -37 deg)."""
    ulen = 2.0
    x = known_x()
    per = lambda w: 2 * math.pi / w  # noqa: E731
    (tmp_path / "b.1").write_text(radiation_lines(per))
    (tmp_path / "b.3").write_text(wamit_3_lines(
        x, per_of=per, ulen=ulen, convert=lambda v, mode: v / (RHO * G * ulen ** (2 if mode <= 3 else 3))))
    h = read_wamit(tmp_path / "b.1", rho=RHO, g=G, ulen=ulen, reference_point=(0, 0, 0), estimate_inf=False)
    np.testing.assert_allclose(h.headings, np.radians(HEADINGS_DEG))
    np.testing.assert_allclose(h.excitation, x, rtol=2e-6)
    # without the .3, or told not to read it: none, the radiation as before
    assert read_wamit(tmp_path / "b.1", rho=RHO, g=G, ulen=ulen, reference_point=(0, 0, 0), estimate_inf=False,
                      excitation=False).excitation is None


def test_wamit_3_phase_not_the_angle_of_re_im_is_refused(tmp_path):
    per = lambda w: 2 * math.pi / w  # noqa: E731
    (tmp_path / "b.1").write_text(radiation_lines(per))
    text = wamit_3_lines(known_x(), per_of=per, ulen=1.0, convert=lambda v, mode: v / (RHO * G))
    lines = text.splitlines()
    tokens = lines[4].split()
    tokens[4] = f"{-float(tokens[4]):.6E}"  # the phase as a lag
    lines[4] = " ".join(tokens)
    (tmp_path / "b.3").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="line 5: Mod e\\^\\(i Pha\\)"):
        read_wamit(tmp_path / "b.1", rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)


def test_wamit_3_frequencies_and_modes_must_match_the_1(tmp_path):
    per = lambda w: 2 * math.pi / w  # noqa: E731
    (tmp_path / "b.1").write_text(radiation_lines(per))
    text = wamit_3_lines(known_x(), per_of=per, ulen=1.0, convert=lambda v, mode: v / (RHO * G))
    (tmp_path / "b.3").write_text("\n".join(text.splitlines()[1:]) + "\n")  # surge at the first period gone
    with pytest.raises(InputError, match="no line for period/frequency .* mode 1 \\(Surge\\)"):
        read_wamit(tmp_path / "b.1", rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)
    (tmp_path / "b.3").write_text(text.replace(f"{per(OMEGA[0]):14.6E}", f"{per(0.5):14.6E}"))
    with pytest.raises(InputError, match="not those of the .1 file"):
        read_wamit(tmp_path / "b.1", rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)


def write_hams_case(folder: Path, x):
    """A HAMS case folder (output type 3, omega) whose Buoy.3 holds X as PotentWavForce.f90 EFORCE
    writes it: EXFC is -i times the force for a wave of elevation A cos(omega t) at XW in
    exp(-i omega t) (VINP divides Capytaine's potential by i), that force being conj(X); then
    REL, IMG = Re, Im(EXFC) / (rho g A), NREL = -IMG, NIMG = REL."""
    (folder / "Input").mkdir(parents=True)
    (folder / "Output" / "Wamit_format").mkdir(parents=True)
    (folder / "Input" / "ControlFile.in").write_text(
        "   Waterdepth  -1.0D0\n    0_inf_frequency_limits      0\n    Input_frequency_type        3\n"
        "    Output_frequency_type       3\n"
        f"    Number_of_frequencies      {OMEGA.size}\n    " + " ".join(f"{w:.6f}D0" for w in OMEGA) + "\n"
        "    Reference_body_center   0.000   0.000   0.000\n")
    (folder / "Output" / "Wamit_format" / "Buoy.1").write_text(radiation_lines(lambda w: w))

    def eforce(v, mode):
        exfc = -1j * np.conj(v)
        rel, img = exfc.real / (RHO * G), exfc.imag / (RHO * G)
        return complex(-img, rel)

    (folder / "Output" / "Wamit_format" / "Buoy.3").write_text(
        wamit_3_lines(x, per_of=lambda w: w, ulen=1.0, convert=eforce))
    return folder


def test_hams_buoy_3_as_eforce_writes_it(tmp_path):
    x = known_x()
    case = write_hams_case(tmp_path / "case", x)
    h = read_hams(case, rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False, wave_point=(0.0, 0.0))
    np.testing.assert_allclose(h.excitation, x, rtol=2e-6)
    with pytest.warns(HydroDataWarning, match="Ref.pt incident wave"):
        read_hams(case, rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)
    assert read_hams(case, rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False,
                     excitation=False).excitation is None


def nemoh_force_text(force, *, title="Diffraction force", label=True):
    """A Nemoh force file as Results.f90 SaveTResults writes it, from F (n_omega, n_headings, 3)."""
    head = ['VARIABLES="w (rad/s)"'] + ([f'"abs(F   1{m:4d})" "angle(F   1{m:4d})"' for m in MODES] if label
                                       else ["..."] * 3)
    body = []
    for b, beta in enumerate(HEADINGS_DEG):
        body.append(f'Zone t="{title} - beta = {beta:7.3f} deg",I=   {OMEGA.size},F=POINT')
        for m, w in enumerate(OMEGA):
            body.append(f" {w:14.7E}" + "".join(f" {abs(f):14.7E} {np.angle(f):14.7E}" for f in force[m, b]))
    return "\n".join(head + body) + "\n"


def write_nemoh_case(folder: Path, x, xeff=(0.0, 0.0), split=False):
    """A Nemoh case folder: Nemoh.cal (its Environment block with XEFF YEFF), results/ with the
    radiation file and the force file(s). Nemoh's F is in exp(-i omega t) for the wave of
    elevation cos(omega t) at (XEFF, YEFF): F = conj(X at XEFF)."""
    (folder / "results").mkdir(parents=True)
    (folder / "Nemoh.cal").write_text(
        "--- Environment ---\n1025.0 ! RHO\n9.81 ! G\n0. ! DEPTH\n"
        f"{xeff[0]} {xeff[1]} ! XEFF YEFF\n--- Load cases to be solved ---\n{OMEGA.size} {OMEGA[0]} {OMEGA[-1]}\n")
    zones = []
    for j in range(3):
        zones.append(f'Zone t="Motion of body 1 in DoF {MODES[j]}",I= {OMEGA.size},F=POINT')
        for w in OMEGA:
            zones.append(f" {w:14.7E}" + "".join(f" {float(i == j):14.7E} {float(i == j):14.7E}" for i in range(3)))
    (folder / "results" / "RadiationCoefficients.tec").write_text('VARIABLES="w (rad/s)"\n' + "\n".join(zones) + "\n")
    force = np.conj(x)
    if split:
        fk = 0.3 * force * np.exp(0.4j)
        (folder / "results" / "FKForce.tec").write_text(nemoh_force_text(fk, title="FKforce"))
        (folder / "results" / "DiffractionForce.tec").write_text(nemoh_force_text(force - fk))
    else:
        (folder / "results" / "ExcitationForce.tec").write_text(nemoh_force_text(force))
    return folder


def test_nemoh_excitation_force_tec_and_its_xeff(tmp_path):
    """|F| and the phase in radians, exp(-i omega t): X = conj(F). Nemoh measures the wave at
    XEFF, YEFF of Nemoh.cal; read about (0, 0, 0), the phase moves to the wave at the origin,
    checked against the wave's own elevation (lossofload.waves): the wave with phase 0 at
    (XEFF, YEFF) has phase k (XEFF cos beta + YEFF sin beta) at the origin."""
    x = known_x()
    h = read_nemoh(write_nemoh_case(tmp_path / "a", x), rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)
    assert h.dofs == ("Surge", "Heave", "Pitch")
    np.testing.assert_allclose(h.excitation, x, rtol=2e-6)
    xeff = (3.0, -2.0)
    shifted = read_nemoh(write_nemoh_case(tmp_path / "b", x, xeff=xeff), rho=RHO, g=G, reference_point=(0, 0, 0),
                         estimate_inf=False)
    for m, w in enumerate(OMEGA):
        for b, beta in enumerate(np.radians(HEADINGS_DEG)):
            wave = RegularWave(amplitude=1.0, omega=w, heading=beta, ramp=0.0)
            eta_eff = complex(*[float(wave.elevation(t, x=xeff[0], y=xeff[1])) for t in (0.0, math.pi / (2 * w))])
            eta_0 = complex(*[float(wave.elevation(t)) for t in (0.0, math.pi / (2 * w))])
            # Re(c e^{i w t}) sampled at t = 0 and a quarter period gives (Re c, -Im c)
            c_eff, c_0 = np.conj(eta_eff), np.conj(eta_0)
            np.testing.assert_allclose(shifted.excitation[m, b], x[m, b] * c_eff / c_0, rtol=1e-6)
    split = read_nemoh(write_nemoh_case(tmp_path / "c", x, split=True), rho=RHO, g=G, reference_point=(0, 0, 0),
                       estimate_inf=False)
    np.testing.assert_allclose(split.excitation, x, rtol=2e-6)


def test_nemoh_force_zone_without_heading_is_refused(tmp_path):
    case = write_nemoh_case(tmp_path / "a", known_x())
    path = case / "results" / "ExcitationForce.tec"
    path.write_text(path.read_text().replace("beta =", "angle"))
    with pytest.raises(InputError, match="a zone without its heading"):
        read_nemoh(case, rho=RHO, g=G, reference_point=(0, 0, 0), estimate_inf=False)


def capytaine_dataset(x, complex_last=False, split=False):
    """A Capytaine-layout dataset: F = conj(X) (exp(-i omega t)), split along 'complex'."""
    dofs = ["Surge", "Heave", "Pitch"]
    force = np.conj(x)
    a = np.broadcast_to(np.eye(3), (OMEGA.size, 3, 3)).copy()
    dims = ("omega", "wave_direction", "influenced_dof")

    def split_complex(f):
        stacked = np.stack([f.real, f.imag], axis=-1 if complex_last else 0)
        return (dims + ("complex",) if complex_last else ("complex",) + dims), stacked

    variables = {"added_mass": (("omega", "influenced_dof", "radiating_dof"), a),
                 "radiation_damping": (("omega", "influenced_dof", "radiating_dof"), a)}
    if split:
        variables["Froude_Krylov_force"] = split_complex(0.25 * force)
        variables["diffraction_force"] = split_complex(0.75 * force)
    else:
        variables["excitation_force"] = split_complex(force)
    return xr.Dataset(variables, coords={
        "omega": OMEGA, "wave_direction": np.radians(HEADINGS_DEG), "influenced_dof": dofs, "radiating_dof": dofs,
        "complex": ["re", "im"], "rho": RHO, "g": G, "rotation_center": ("space_coordinate", [0.0, 0.0, 0.0])})


@pytest.mark.parametrize("complex_last", [False, True])
@pytest.mark.parametrize("split", [False, True])
def test_capytaine_excitation_is_the_conjugate(complex_last, split):
    x = known_x()
    h = read_capytaine(capytaine_dataset(x, complex_last, split), estimate_inf=False)
    np.testing.assert_allclose(h.excitation, x, rtol=1e-12)
    np.testing.assert_allclose(h.headings, np.radians(HEADINGS_DEG))


def test_to_dataset_round_trip_and_select_drop_carry_it():
    x = known_x()
    h = read_capytaine(capytaine_dataset(x), estimate_inf=False)
    h = HydroData(**{**{f: getattr(h, f) for f in ("omega", "added_mass", "radiation_damping", "dofs", "rho",
                                                     "g", "excitation", "headings")}, "added_mass_inf": np.eye(3)})
    back = read_capytaine(h.to_dataset())
    np.testing.assert_allclose(back.excitation, x, rtol=1e-12)
    np.testing.assert_allclose(h.select(["Pitch", "Surge"]).excitation, x[:, :, [0, 2]])
    np.testing.assert_allclose(h.drop_frequencies([OMEGA[1]]).excitation, x[[0, 2]])
    q = h.quality()
    np.testing.assert_allclose(q["excitation_max"].values, np.max(np.abs(x), axis=(0, 1)))


def test_hydrodata_refuses_excitation_without_headings_or_of_the_wrong_shape():
    base = dict(omega=OMEGA, added_mass=np.ones((3, 1, 1)), radiation_damping=np.ones((3, 1, 1)),
                added_mass_inf=np.ones((1, 1)), dofs=("Heave",))
    with pytest.raises(InputError, match="excitation and headings go together"):
        HydroData(**base, excitation=np.ones((3, 2, 1)))
    with pytest.raises(InputError, match="excitation has shape"):
        HydroData(**base, excitation=np.ones((3, 2, 1)), headings=[0.0, 1.0, 2.0])
    with pytest.raises(InputError, match="excitation is not finite at omega = 0.9 rad/s, heading 30 deg"):
        bad = np.ones((3, 2, 1), dtype=complex)
        bad[1, 1, 0] = np.nan
        HydroData(**base, excitation=bad, headings=np.radians([0.0, 30.0]))


# -- one body's data from Capytaine, in the four formats ------------------------------------

def read_all_four():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)  # the coarse mesh's asymmetry
        return {
            "capytaine": read_capytaine(DATA / "cylinder_excitation.nc", estimate_inf=False),
            "wamit": read_wamit(DATA / "cylinder_excitation_wamit" / "cylinder.1", rho=RHO, g=G,
                                reference_point=(0, 0, 0), estimate_inf=False),
            "nemoh": read_nemoh(DATA / "cylinder_excitation_nemoh", rho=RHO, g=G, reference_point=(0, 0, 0),
                                estimate_inf=False, wave_point=(0.0, 0.0)),
            "hams": read_hams(DATA / "cylinder_excitation_hams", rho=RHO, g=G, reference_point=(0, 0, 0),
                              estimate_inf=False, wave_point=(0.0, 0.0)),
        }


def test_four_readers_agree_on_one_body():
    """Capytaine's NetCDF, its own WAMIT exporter (which conjugates: its .3 holds conj(F) /
    (rho g), checked here by agreeing with the NetCDF read as the conjugate), its own Nemoh
    exporter, and the HAMS format: one complex X, to the files' printed digits (6 to 7)."""
    data = read_all_four()
    ref = data["capytaine"].excitation
    scale = np.max(np.abs(ref), axis=(0, 1))
    for name, h in data.items():
        np.testing.assert_allclose(h.headings, np.radians([0.0, 45.0, 90.0]), atol=1e-9)
        assert np.max(np.abs(h.excitation - ref) / scale) < 2e-6, name


def test_long_wave_limit_heave_is_buoyancy_in_phase_and_surge_leads_by_90_deg():
    """omega = 0.1 rad/s (k r = 1e-3): X_heave -> rho g A_wp (the mesh's 24-gon waterplane) with
    phase 0 (the buoyancy rises with the crest; a sign flip reads 180 deg); surge in head seas
    at +90 deg (the crest behind the body pushes it forward a quarter period before it passes;
    a conjugated reader gives -90 deg), sway the same at heading 90 deg."""
    h = read_all_four()["capytaine"]
    area = 0.5 * 24 * math.sin(2 * math.pi / 24)  # r = 1 m
    x0 = h.excitation[0]
    assert abs(abs(x0[0, 2]) / (RHO * G * area) - 1.0) < 3e-3
    assert abs(math.degrees(np.angle(x0[0, 2]))) < 0.5
    assert abs(math.degrees(np.angle(x0[0, 0])) - 90.0) < 0.5
    assert abs(math.degrees(np.angle(x0[2, 1])) - 90.0) < 0.5
    assert abs(math.degrees(np.angle(x0[0, 4])) + 90.0) < 0.5  # pitch: -z x F about the waterplane


def test_haskind_relation_with_the_radiation_damping():
    """Newman's relation in deep water, B_jj = k / (8 pi rho g c_g) int_0^2pi |X_j(beta)|^2 dbeta,
    c_g = g / (2 omega); for the axisymmetric cylinder |X_3| does not depend on beta and
    |X_1(beta)| = |X_1(0)| |cos beta|: B_33 = k |X_3|^2 / (4 rho g c_g), B_11 = k |X_1(0)|^2 /
    (8 rho g c_g). The radiation damping and the excitation are separate BEM problems; the
    coarse mesh (288 hull panels) meets the relation to 2.7 % in heave and 3.5 % in surge. A
    wrong scaling (rho, g, L^m, a factor omega) would miss it by far more."""
    h = read_all_four()["wamit"]
    k = h.omega ** 2 / G
    cg = G / (2 * h.omega)
    x = h.excitation
    b33 = k * np.abs(x[:, 0, 2]) ** 2 / (4 * RHO * G * cg)
    b11 = k * np.abs(x[:, 0, 0]) ** 2 / (8 * RHO * G * cg)
    np.testing.assert_allclose(b33, h.radiation_damping[:, 2, 2], rtol=0.04)
    np.testing.assert_allclose(b11, h.radiation_damping[:, 0, 0], rtol=0.05)
    np.testing.assert_allclose(np.abs(x[:, 1, 0]), np.abs(x[:, 0, 0]) * math.cos(math.pi / 4), rtol=1e-6)


def test_transferred_moves_moments_and_phase():
    """About Q the wrench is M_Q = M_P + (P - Q) x F (the radiation transfer's T), and the phase
    is that of the wave at Q's plan position: X_Q = X_P exp(i k (dx cos beta + dy sin beta))."""
    h = read_all_four()["capytaine"]
    q = np.array([0.4, -0.3, -0.5])
    moved = h.transferred(q)
    r = h.reference_point - q
    k = wave_number(h.omega)
    for m in range(h.omega.size):
        for b, beta in enumerate(h.headings):
            f, mom = h.excitation[m, b, :3], h.excitation[m, b, 3:]
            phase = np.exp(1j * k[m] * (q[0] * math.cos(beta) + q[1] * math.sin(beta)))
            np.testing.assert_allclose(moved.excitation[m, b, :3], f * phase, rtol=1e-12, atol=1e-9)
            np.testing.assert_allclose(moved.excitation[m, b, 3:], (mom + np.cross(r, f)) * phase,
                                       rtol=1e-12, atol=1e-6)
    back = moved.transferred(h.reference_point)
    np.testing.assert_allclose(back.excitation, h.excitation, rtol=1e-10, atol=1e-6)
