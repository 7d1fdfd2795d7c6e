"""Case files: a whole loss-of-load simulation described in TOML.

Every key is checked; an unknown key is refused with the list of known ones. Paths
are relative to the case file. Units SI, angles in radians unless the key ends in
``_deg``. Frames: docs/conventions.md. Example (the dissertation's test case with
linear hydrostatics)::

    [ship]
    mass = 2.21e7                      # kg, without the load
    inertia = [3.4e9, 3.3e10, 3.3e10]  # kg m^2, diagonal (or a 3x3 list); or radii_of_gyration = [..]
    # cog = [x, y, z]                  # hull coordinates; needed with a hull, table or BEM data
    # openings = [[x, y, z], ..]       # downflooding points (hull coordinates): phi_f of `lossofload criteria`

    [load]
    mass = 1.2e6
    radii_of_gyration = [1.50, 4.05, 4.24]
    eyes = [[6.32, 0.0, 2.92], [-6.32, 0.0, 2.92]]   # load axes from its COG: first to fail, remaining

    [cranes]
    tips = [[-3.34, 32.92, 41.58], [-15.98, 32.92, 41.58]]  # ship axes from the ship COG, same order
    hook_length = 14.89
    # tip_stiffness = [kx, ky, kz]     # N/m, ship axes (or a 3x3 list), both tips; needs [ropes] ea

    # [ropes]                          # optional: elastic ropes (default: the dissertation's rigid rods)
    # ea = 1.27e8                      # N, EA of one part of wire; hook stiffness falls * ea / hook_length
    # falls = 16; damping = 0.0        # parts of wire to the hook block; axial damping [N s/m]
    # breaking_load = 3.2e7            # N: the remaining rope fails when its tension exceeds it
    # breaking_duration = 0.0          # s above the breaking load before it fails

    [hydrostatics]
    kind = "linear"                    # "linear" | "table" (file = "table.nc") | "hull" (file = "hull.stl")
    stiffness = [3.3e7, 1.03e9, 4.6e10]
    buoyancy = 2.286e8
    # z_ref, roll_ref, pitch_ref (linear); heel_nodes, z = [lo, hi, n], trim = [lo, hi, n] (hull)
    # waterline = z                    # hull: the free surface's z in the mesh's coordinates (Hull.from_file)

    # [radiation]                      # optional: BEM data -> fitted state-space (or "convolution")
    # file = "bem.nc"; order = 14; kind = "state-space"; memory = 30.0
    # format = "capytaine"             # | "wamit" (.1) | "nemoh" (.tec or case folder) | "hams" (case folder);
    #                                    default from the extension (.nc capytaine, .1 wamit, .tec nemoh)
    # body = "float"                   # a multi-body file: Capytaine the name before __, WAMIT/Nemoh the number
    # reference_point = [x, y, z]      # hull coordinates; required for wamit, nemoh and hams (their files do
    #                                    not state it), for capytaine only where the file has no rotation_center
    # rho = 1025.0                     # required for wamit, nemoh, hams; capytaine: only where the file has none
    # nonpassive = "raise"             # | "drop": frequencies where the data's B is not positive semi-definite
    #                                    (irregular frequencies) stop the fit, or are dropped with a warning

    # [waves]                          # optional: the run's sea (lossofload simulate and sweep)
    # type = "jonswap"                 # | "pierson-moskowitz" (hs, tp) | "regular" (amplitude [m]; period [s]
    #                                    or omega [rad/s], exactly one; phase_deg)
    # hs = 2.0; tp = 8.0; gamma = 3.3  # m, s; gamma jonswap only (default 3.3)
    # heading_deg = 90.0               # required: the direction the waves travel to (0 towards +x of E),
    #                                    one of the excitation data's headings
    # seed = 0; n_components = 200     # spectra: the components' phases and frequencies (IrregularWave)
    # omega_range = [0.2, 2.0]         # spectra: the band of the components [rad/s] (default: all but 1e-4
    #                                    of m0); it must lie within the excitation data's frequencies
    # ramp = 24.0                      # s of smooth start from t = 0 (default three (peak) periods; 0: none)
    # wave_phase = "mean"              # | "displaced" (the phase at the ship COG's current plan position)
    # excitation = "exc.nc"            # the BEM file with the excitation (read as [radiation] file, with the
    #                                    [waves] keys format, body, reference_point, rho); default the
    #                                    [radiation] file, which must then hold it. Needs [ship] cog. The
    #                                    waves' depth and gravity are the excitation data's

    # [wind]                           # optional: the run's wind (lossofload simulate and sweep; needs [ship] cog)
    # speed = 20.0                     # required: 1-hour mean at 10 m [m/s]
    # direction_deg = -90.0            # required: where the wind blows to (the waves' heading convention)
    # area = 3000.0                    # required: projected lateral windage area upright [m^2]
    # centre = [70.0, 0.0, 25.0]       # required: the area's centre, hull coordinates [m]
    # coefficient = 1.0                # drag (shape) coefficient (default 1.0)
    # gust = "npd"; seed = 0           # | "api"; no gust: a steady wind (a seed needs a gust)
    # profile = "npd"                  # | "power" with profile_exponent = 0.125

    # [drag]                           # optional: the hull's cross-flow drag in sway and yaw (CrossFlowDrag)
    # coefficient = 1.0; length = 140.0  # required: C_D and the lateral plane's length [m]
    # draught = 9.0                    # default from a table's level floating (base line at hull z = 0)
    # centre = [70.0, 0.0, 4.5]        # default (cog x, 0, draught / 2), hull coordinates
    # strips = 20; rho = 1025.0

    # [damping]                        # optional viscous roll damping (eq. 2.115)
    # linear = 1e8; quadratic = 0.0

    # [study]                          # for lossofload sweep / map / compare / gm-threshold / monte-carlo
    # delay_range = [0.0, 30.0, 0.5]   # start, stop (inclusive), step [s]; or delays = [..]
    # hook_lengths = [5, 10, 15]; yaws_deg = [0, 45, 90]          (map: the grid;
    #                                      compare: pairs, configuration i = (hook_lengths[i], yaws_deg[i]))
    # kgs = [10.0, 11.0, 12.0]; tolerance = 0.01                 (gm-threshold; ship cog needed)
    # distribution = "uniform"; distribution_args = [0, 10]; n = 1000; seed = 1   (monte-carlo)
    # breaking_load_distribution = "norm"; breaking_load_distribution_args = [3.2e7, 1.6e6]
    #                                    (monte-carlo: the remaining rope's breaking load [N] drawn too)
    # first_failure_distribution = "uniform"; first_failure_distribution_args = [30, 30]
    # duration_after_failure = 60.0    (monte-carlo: the first failure [s] drawn per sample, each run that
    #                                    long after it; [run] duration then is left out; docs/exposed_waters.md)
    # breaking_loads = [2.5e7, 3.0e7, 3.5e7]   (lossofload breaking-load: one run per load [N])
    # early_stop = true; capsize_angle_deg = 90

    [run]
    delay = 6.6                        # s after the first failure; omit for "never"
    # first_failure = 0.0              # s; the load rides on both ropes until then (default 0)
    duration = 60.0
    dt = 0.01
    gravity = 9.81

    [output]
    file = "result.nc"                 # plot = "figure.png" (needs matplotlib)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validate import text_of
from ..errors import InputError

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

from ..model.bodies import RigidBody
from ..model.lift import TandemLift
from ..model.linear import LinearHydrostatics
from ..radiation.hydrodata import HydroData

if TYPE_CHECKING:  # imported where used at run time
    from ..hydrostatics.table import HydrostaticTable
    from ..model.damping import RollDamping
    from ..radiation.convolution import ConvolutionRadiation
    from ..radiation.model import RadiationModel
    from ..waves.wave import IrregularWave, RegularWave

_SCHEMA: dict[str, dict[str, str]] = {
    "ship": {"mass": "number", "inertia": "vector3|matrix3", "radii_of_gyration": "vector3", "cog": "vector3",
             "openings": "points"},
    "load": {"mass": "number", "inertia": "vector3|matrix3", "radii_of_gyration": "vector3", "eyes": "matrix2x3"},
    "cranes": {"tips": "matrix2x3", "hook_length": "number", "tip_stiffness": "vector3|matrix3"},
    "ropes": {"ea": "number", "falls": "integer", "damping": "number", "breaking_load": "number",
              "breaking_duration": "number"},
    "hydrostatics": {"kind": "string", "stiffness": "vector3|matrix3", "buoyancy": "number", "z_ref": "number",
                     "roll_ref": "number", "pitch_ref": "number", "file": "string", "heel_nodes": "integer",
                     "z": "range", "trim": "range", "rho": "number", "waterline": "number"},
    "radiation": {"file": "string", "order": "integer", "kind": "string", "memory": "number",
                  "body": "string|integer", "reference_point": "vector3", "format": "string", "rho": "number",
                  "nonpassive": "string"},
    "waves": {"type": "string", "amplitude": "number", "period": "number", "omega": "number", "phase_deg": "number",
              "hs": "number", "tp": "number", "gamma": "number", "seed": "integer", "n_components": "integer",
              "omega_range": "pair", "heading_deg": "number", "ramp": "number", "wave_phase": "string",
              "excitation": "string", "format": "string", "body": "string|integer", "reference_point": "vector3",
              "rho": "number"},
    "damping": {"linear": "number", "quadratic": "number"},
    # wind and the hull's lateral resistance
    "wind": {"speed": "number", "direction_deg": "number", "area": "number", "centre": "vector3",
             "coefficient": "number", "gust": "string", "seed": "integer", "profile": "string",
             "profile_exponent": "number"},
    "drag": {"coefficient": "number", "length": "number", "draught": "number", "centre": "vector3",
             "strips": "integer", "rho": "number"},
    "run": {"delay": "number", "duration": "number", "dt": "number", "gravity": "number", "first_failure": "number"},
    "output": {"file": "string", "plot": "string"},
    "study": {"delays": "list", "delay_range": "range", "hook_lengths": "list", "yaws_deg": "list",
              "kgs": "list", "distribution": "string", "distribution_args": "list", "n": "integer",
              "seed": "integer", "early_stop": "boolean", "capsize_angle_deg": "number", "tolerance": "number",
              "breaking_loads": "list", "breaking_load_distribution": "string",
              "breaking_load_distribution_args": "list",
              # exposed waters (monte-carlo): the first failure's distribution [s], the run after it [s]
              "first_failure_distribution": "string", "first_failure_distribution_args": "list",
              "duration_after_failure": "number"},
}
_REQUIRED = {"ship": ["mass"], "load": ["mass", "eyes"], "cranes": ["tips", "hook_length"],
             "hydrostatics": ["kind"], "run": ["duration", "dt"]}


#: The most delays a [study] range may hold (1e7 outcomes are already ~1 GB of results).
MAX_DELAYS = 10_000_000


class CaseError(InputError):
    """A case file that cannot be run: the message names the key."""


def _check(table: dict[str, Any], where: str, known: dict[str, str]) -> None:
    for key in table:
        if key not in known:
            raise CaseError(f"{where}: unknown key {key!r}; known keys: {', '.join(sorted(known))}")


def _get(section: dict, name: str, key: str, kind: str, default=None, required=False):
    if key not in section:
        if required:
            raise CaseError(f"[{name}] {key} is required")
        return default
    v = section[key]
    try:
        if kind == "number":
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise TypeError
            return float(v)
        if kind == "integer":
            if isinstance(v, bool) or not isinstance(v, int):
                raise TypeError
            return int(v)
        if kind == "string":
            if not isinstance(v, str):
                raise TypeError
            return v
        if kind == "boolean":
            if not isinstance(v, bool):
                raise TypeError
            return v
        if kind == "string|integer":
            if isinstance(v, bool) or not isinstance(v, (str, int)):
                raise TypeError
            return v
        if kind == "points":
            a = np.array(v, dtype=float)
            if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] != 3 or not np.all(np.isfinite(a)):
                raise TypeError
            return a
        if kind == "list":
            a = np.array(v, dtype=float)
            if a.ndim != 1 or a.size == 0:
                raise TypeError
            return a
        a = np.array(v, dtype=float)
        ok = {"vector3": a.shape == (3,), "matrix2x3": a.shape == (2, 3), "range": a.shape == (3,),
              "pair": a.shape == (2,), "vector3|matrix3": a.shape in ((3,), (3, 3))}[kind]
        if not ok:
            raise TypeError
        return np.diag(a) if kind == "vector3|matrix3" and a.shape == (3,) else a
    except (TypeError, ValueError):
        what = {"points": "a list of [x, y, z] points", "pair": "two numbers [lo, hi]"}.get(
            kind, kind.replace("|", " or "))
        raise CaseError(f"[{name}] {key} must be {what}, got {v!r}") from None


def _body(section: dict, name: str) -> RigidBody:
    mass = _get(section, name, "mass", "number", required=True)
    inertia = _get(section, name, "inertia", "vector3|matrix3")
    radii = _get(section, name, "radii_of_gyration", "vector3")
    if (inertia is None) == (radii is None):
        raise CaseError(f"[{name}] give exactly one of inertia and radii_of_gyration")
    if radii is not None:
        inertia = mass * np.diag(radii) ** 2
    try:
        return RigidBody(mass, inertia, cog=_get(section, name, "cog", "vector3"))
    except ValueError as exc:
        raise CaseError(f"[{name}] {exc}") from None


@dataclass
class Case:
    """A case file, read and checked: the lift and everything the verbs need.

    ``run``: the keyword arguments of ``simulate`` (delay, duration, dt, and with [waves]
    waves and wave_phase); ``outputs``:
    the [output] paths ("file", "plot"); ``study``: the [study] options
    (`study_options`); ``openings``: (k, 3) downflooding points in hull coordinates
    or None; ``hydro_data``: the BEM data the radiation model was made from (None
    without [radiation]); ``files``: every file the case read, in order; ``waves``:
    the [waves] sea (a RegularWave or IrregularWave, None: calm water) and
    ``excitation`` the BEM data of its excitation (the lift's; None without [waves])."""

    path: Path
    lift: TandemLift
    run: dict[str, Any]
    outputs: dict[str, Path]
    study: dict[str, Any]
    openings: np.ndarray | None = None
    hydro_data: HydroData | None = None
    files: list[Path] = field(default_factory=list)
    waves: RegularWave | IrregularWave | None = None
    excitation: HydroData | None = None
    wind: Any = None


def load_case(path: str | Path) -> tuple[TandemLift, dict[str, Any], Path | None]:
    """Reads a case file: returns (lift, simulate keyword arguments, output path or None)."""
    case = read_case(path)
    return case.lift, case.run, case.outputs.get("file")


def study_options(case: dict) -> dict[str, Any]:
    """The [study] section, checked, with delays expanded."""
    st = case.get("study", {})
    out: dict[str, Any] = {}
    if "delays" in st and "delay_range" in st:
        raise CaseError("[study] give delays or delay_range, not both")
    if "delay_range" in st:
        a, b, step = _get(st, "study", "delay_range", "range")
        if not step > 0 or b < a:
            raise CaseError("[study] delay_range must be [start, stop >= start, step > 0]")
        count = np.floor((b - a) / step + 1e-9) + 1
        if count > MAX_DELAYS:
            raise CaseError(f"[study] delay_range [{a:g}, {b:g}, {step:g}] holds {count:.3g} delays, more than "
                            f"{MAX_DELAYS:.0e}: use a larger step or a shorter range")
        out["delays"] = a + step * np.arange(int(count))
    elif "delays" in st:
        out["delays"] = _get(st, "study", "delays", "list")
    for key in ("hook_lengths", "kgs", "distribution_args", "breaking_loads", "breaking_load_distribution_args",
                "first_failure_distribution_args"):
        if key in st:
            out[key] = _get(st, "study", key, "list")
    if "yaws_deg" in st:
        out["yaws"] = np.radians(_get(st, "study", "yaws_deg", "list"))
    for key, kind in (("distribution", "string"), ("breaking_load_distribution", "string"), ("n", "integer"),
                      ("seed", "integer"),
                      ("early_stop", "boolean"), ("tolerance", "number"),
                      ("first_failure_distribution", "string"), ("duration_after_failure", "number")):
        if key in st:
            out[key] = _get(st, "study", key, kind)
    if "capsize_angle_deg" in st:
        out["capsize_angle"] = np.radians(_get(st, "study", "capsize_angle_deg", "number"))
    return out


def read_case(path: str | Path) -> Case:
    """Reads and checks a case file (every key, every file it names): a `Case`."""
    path = Path(path)
    try:
        case = tomllib.loads(text_of(path, "case file"))
    except InputError as exc:
        raise CaseError(str(exc)) from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{path}: not valid TOML: {exc}") from None
    _check(case, str(path), {k: "table" for k in _SCHEMA})
    for name, section in case.items():
        if not isinstance(section, dict):
            raise CaseError(f"{path}: {name} must be a table ([{name}])")
        _check(section, f"[{name}]", _SCHEMA[name])
    for name, keys in _REQUIRED.items():
        if name not in case:
            raise CaseError(f"{path}: section [{name}] is required")
        for key in keys:
            _get(case[name], name, key, _SCHEMA[name][key], required=True)
    base = path.parent
    files: list[Path] = [path]
    run = case["run"]
    gravity = _get(run, "run", "gravity", "number", 9.81)
    ship = _body(case["ship"], "ship")
    load = _body(case["load"], "load")
    h = case["hydrostatics"]
    kind = _get(h, "hydrostatics", "kind", "string")
    hydro: LinearHydrostatics | HydrostaticTable
    if kind == "linear":
        for key in ("stiffness", "buoyancy"):
            _get(h, "hydrostatics", key, _SCHEMA["hydrostatics"][key], required=True)
        hydro = LinearHydrostatics(_get(h, "hydrostatics", "stiffness", "vector3|matrix3"),
                                   _get(h, "hydrostatics", "buoyancy", "number"),
                                   _get(h, "hydrostatics", "z_ref", "number", 0.0),
                                   _get(h, "hydrostatics", "roll_ref", "number", 0.0),
                                   _get(h, "hydrostatics", "pitch_ref", "number", 0.0))
    elif kind in ("table", "hull"):
        from ..hydrostatics.hull import Hull
        from ..hydrostatics.table import HydrostaticTable

        file = base / _get(h, "hydrostatics", "file", "string", required=True)
        if not file.is_file():
            raise CaseError(f"[hydrostatics] file {file} " + ("is a folder" if file.is_dir() else "not found")
                            + " (paths are relative to the case file)")
        files.append(file)
        if kind == "table":
            hydro = HydrostaticTable.load(file)
        else:
            z = _get(h, "hydrostatics", "z", "range")
            trim = _get(h, "hydrostatics", "trim", "range")
            kw = {"n_heel": _get(h, "hydrostatics", "heel_nodes", "integer", 72)}
            if z is not None:
                kw["z"] = (z[0], z[1], int(z[2]))
            if trim is not None:
                kw["trim"] = (trim[0], trim[1], int(trim[2]))
            if "rho" in h:
                kw["rho"] = _get(h, "hydrostatics", "rho", "number")
            hull = Hull.from_file(file, waterline=_get(h, "hydrostatics", "waterline", "number"))
            hydro = HydrostaticTable.from_hull(hull, g=gravity, **kw)
    else:
        raise CaseError(f"[hydrostatics] kind must be 'linear', 'table' or 'hull', got {kind!r}")
    radiation: RadiationModel | ConvolutionRadiation | None = None
    hydro_data = None
    if "radiation" in case:
        r = case["radiation"]
        hydro_data = _read_bem(r, base, files)
        rkind = _get(r, "radiation", "kind", "string", "state-space")
        if rkind == "state-space":
            from ..radiation.fit import fit_radiation

            nonpassive = _get(r, "radiation", "nonpassive", "string", "raise")
            if nonpassive not in ("raise", "drop"):
                raise CaseError(f"[radiation] nonpassive must be 'raise' or 'drop', got {nonpassive!r}")
            radiation = fit_radiation(hydro_data, order=_get(r, "radiation", "order", "integer", 14),
                                      nonpassive=nonpassive)
        elif rkind == "convolution":
            from ..radiation.convolution import ConvolutionRadiation

            radiation = ConvolutionRadiation.from_hydro(hydro_data, dt=_get(run, "run", "dt", "number"),
                                                        memory=_get(r, "radiation", "memory", "number", 30.0))
        else:
            raise CaseError(f"[radiation] kind must be 'state-space' or 'convolution', got {rkind!r}")
    damping: RollDamping | None = None
    if "damping" in case:
        from ..model.damping import RollDamping

        d = case["damping"]
        damping = RollDamping(_get(d, "damping", "linear", "number", 0.0),
                              _get(d, "damping", "quadratic", "number", 0.0))
    excitation = _excitation(case, base, files, hydro_data)
    if excitation is not None and ship.cog is None:
        raise CaseError("[ship] cog is needed with [waves]: the ship's COG in the coordinates of the excitation "
                        "data's reference point")
    cranes = case["cranes"]
    ropes, tip_stiffness = _ropes(case.get("ropes"), cranes)
    try:
        lift = TandemLift(ship, load, _get(cranes, "cranes", "tips", "matrix2x3"),
                          _get(case["load"], "load", "eyes", "matrix2x3"),
                          _get(cranes, "cranes", "hook_length", "number"), hydrostatics=hydro, gravity=gravity,
                          radiation=radiation, damping=damping, ropes=ropes, tip_stiffness=tip_stiffness,
                          excitation=excitation, drag=_drag(case.get("drag")))
    except ValueError as exc:
        raise CaseError(f"{path}: {exc}") from None
    kwargs = {"delay": _get(run, "run", "delay", "number"), "duration": _get(run, "run", "duration", "number"),
              "dt": _get(run, "run", "dt", "number")}
    if "first_failure" in run:
        kwargs["first_failure"] = _get(run, "run", "first_failure", "number")
    waves = None
    if excitation is not None:
        waves, wave_phase = _waves(case["waves"], lift)
        kwargs.update(waves=waves, wave_phase=wave_phase)
    wind = _wind(case.get("wind"), lift)
    if wind is not None:
        kwargs.update(wind=wind)
    out = case.get("output", {})
    outputs = {k: base / _get(out, "output", k, "string") for k in ("file", "plot") if k in out}
    return Case(path=path, lift=lift, run=kwargs, outputs=outputs, study=study_options(case),
                openings=_get(case["ship"], "ship", "openings", "points"), hydro_data=hydro_data, files=files,
                waves=waves, excitation=excitation, wind=wind)


def _drag(d: dict | None):
    """The [drag] section's CrossFlowDrag (None without it)."""
    if d is None:
        return None
    from ..model.drag import DEFAULT_STRIPS, CrossFlowDrag

    try:
        return CrossFlowDrag(_get(d, "drag", "coefficient", "number", required=True),
                             _get(d, "drag", "centre", "vector3"), length=_get(d, "drag", "length", "number",
                                                                              required=True),
                             draught=_get(d, "drag", "draught", "number"),
                             strips=_get(d, "drag", "strips", "integer", DEFAULT_STRIPS),
                             **({"rho": _get(d, "drag", "rho", "number")} if "rho" in d else {}))
    except InputError as exc:
        raise CaseError(f"[drag] {exc}") from None


def _wind(w: dict | None, lift: TandemLift):
    """The [wind] section's Wind (None without it), checked on the lift (its centre above
    the water): direction_deg [deg] is where the wind blows to; profile "npd" (default)
    or "power" with profile_exponent."""
    if w is None:
        return None
    from ..wind import Wind

    profile: str | float = _get(w, "wind", "profile", "string", "npd")
    if profile == "power":
        profile = _get(w, "wind", "profile_exponent", "number", required=True)
    elif "profile_exponent" in w:
        raise CaseError("[wind] profile_exponent needs profile = \"power\"")
    try:
        wind = Wind(_get(w, "wind", "speed", "number", required=True),
                    math.radians(_get(w, "wind", "direction_deg", "number", required=True)),
                    _get(w, "wind", "area", "number", required=True),
                    _get(w, "wind", "centre", "vector3", required=True),
                    coefficient=_get(w, "wind", "coefficient", "number", 1.0), gust=_get(w, "wind", "gust", "string"),
                    seed=_get(w, "wind", "seed", "integer"), profile=profile)
        wind.force_model(lift)
    except InputError as exc:
        raise CaseError(f"[wind] {exc}") from None
    return wind


#: The [waves] keys of each type, beside the common ones (_WAVE_COMMON).
_WAVE_KEYS = {"regular": ("amplitude", "period", "omega", "phase_deg"),
              "jonswap": ("hs", "tp", "gamma", "seed", "n_components", "omega_range"),
              "pierson-moskowitz": ("hs", "tp", "seed", "n_components", "omega_range")}
_WAVE_COMMON = ("type", "heading_deg", "ramp", "wave_phase", "excitation", "format", "body", "reference_point", "rho")


def _excitation(case: dict, base: Path, files: list[Path], hydro_data: HydroData | None) -> HydroData | None:
    """The excitation data of [waves]: its excitation file, or else the [radiation]
    file's data, which must hold one; None without [waves] (the run is in calm water,
    whatever the data hold)."""
    w = case.get("waves")
    if w is None:
        return None
    if "excitation" in w:
        data = _read_bem(w, base, files, "waves", "excitation")
        where = f"[waves] excitation {data.source}"
    else:
        for key in ("format", "body", "reference_point", "rho"):
            if key in w:
                raise CaseError(f"[waves] {key} is a key of the excitation file: give [waves] excitation = \"file\" "
                                f"too, or leave {key} out (the [radiation] file is read by [radiation]'s keys)")
        if hydro_data is None:
            raise CaseError("[waves] needs the ship's wave excitation: give [waves] excitation = \"file\" (BEM data "
                            "of a run with diffraction), or a [radiation] file that holds the excitation")
        data, where = hydro_data, f"[radiation] file {hydro_data.source}"
    if data.excitation is None:
        raise CaseError(f"[waves] needs the ship's wave excitation, and {where} holds none (BEM data without "
                        "diffraction): give [waves] excitation = \"file\" with it")
    return data


def _waves(w: dict, lift: TandemLift) -> tuple[RegularWave | IrregularWave, str]:
    """The [waves] sea and its wave_phase, checked against the lift's excitation data
    (heading, frequencies; WaveWarning where a spectrum's energy lies outside them). The
    waves' depth and gravity are the data's, in whose water the excitation was computed."""
    import math

    from ..model.sea import WAVE_PHASES, coefficients
    from ..waves import Jonswap, PiersonMoskowitz
    from ..waves.wave import IrregularWave, RegularWave

    kind = _get(w, "waves", "type", "string", required=True)
    if kind not in _WAVE_KEYS:
        raise CaseError(f"[waves] type must be one of {', '.join(map(repr, _WAVE_KEYS))}, got {kind!r}")
    for key in w:
        if key not in _WAVE_COMMON and key not in _WAVE_KEYS[kind]:
            raise CaseError(f"[waves] {key} is not a key of type = {kind!r}; its keys: "
                            f"{', '.join(sorted(_WAVE_COMMON + _WAVE_KEYS[kind]))}")
    phase = _get(w, "waves", "wave_phase", "string", "mean")
    if phase not in WAVE_PHASES:
        raise CaseError(f"[waves] wave_phase must be one of {', '.join(map(repr, WAVE_PHASES))}, got {phase!r}")
    def given(key: str, kind: str) -> dict[str, Any]:
        """{key: value} where [waves] gives the key, else {} (the class's default)."""
        return {key: _get(w, "waves", key, kind)} if key in w else {}

    data = lift.excitation_at_cog
    common = dict(heading=math.radians(_get(w, "waves", "heading_deg", "number", required=True)),
                  **given("ramp", "number"), gravity=data.g,
                  depth=None if math.isinf(data.water_depth) else data.water_depth)
    waves: RegularWave | IrregularWave
    try:
        if kind == "regular":
            if ("period" in w) == ("omega" in w):
                raise CaseError("[waves] give exactly one of period [s] and omega [rad/s] for type = 'regular'")
            period = _get(w, "waves", "period", "number")
            omega = 2.0 * math.pi / period if period is not None else _get(w, "waves", "omega", "number")
            phase_kw = {"phase": math.radians(_get(w, "waves", "phase_deg", "number"))} if "phase_deg" in w else {}
            waves = RegularWave(_get(w, "waves", "amplitude", "number", required=True), omega, **phase_kw, **common)
        else:
            hs, tp = (_get(w, "waves", key, "number", required=True) for key in ("hs", "tp"))
            spectrum = (Jonswap(hs, tp, **given("gamma", "number")) if kind == "jonswap"
                        else PiersonMoskowitz(hs, tp))
            band = _get(w, "waves", "omega_range", "pair")
            waves = IrregularWave(spectrum, **given("seed", "integer"), **given("n_components", "integer"),
                                  omega_range=None if band is None else (float(band[0]), float(band[1])), **common)
        coefficients(lift, waves)
    except CaseError:
        raise
    except InputError as exc:
        raise CaseError(f"[waves] {exc} (the case file's keys for these: [waves] heading_deg [deg], omega_range = "
                        "[lo, hi] [rad/s])") from None
    return waves, phase


def _ropes(section: dict | None, cranes: dict):
    """The [ropes] section (one rope for both hooks; the breaking load is the remaining
    rope's, the first fails at t = 0) and [cranes] tip_stiffness (both tips)."""
    from ..model.rope import Rope

    tips = _get(cranes, "cranes", "tip_stiffness", "vector3|matrix3")
    if section is None:
        if tips is not None:
            raise CaseError("[cranes] tip_stiffness needs elastic ropes: give [ropes] ea")
        return None, None
    ea = _get(section, "ropes", "ea", "number")
    if ea is None and tips is not None:
        raise CaseError("[cranes] tip_stiffness needs elastic ropes: give [ropes] ea")
    common = dict(ea=ea, falls=_get(section, "ropes", "falls", "integer", 1),
                  damping=_get(section, "ropes", "damping", "number", 0.0))
    try:
        first = Rope(**common)
        remaining = Rope(**common, breaking_load=_get(section, "ropes", "breaking_load", "number"),
                         breaking_duration=_get(section, "ropes", "breaking_duration", "number", 0.0))
    except InputError as exc:
        raise CaseError(f"[ropes] {exc}") from None
    return [first, remaining], None if tips is None else [tips, tips]


_BEM_FORMATS = {".nc": "capytaine", ".1": "wamit", ".tec": "nemoh"}


def _read_bem(r: dict, base: Path, files: list[Path], name: str = "radiation", key: str = "file") -> HydroData:
    """The BEM data of section ``name``'s ``key`` (the [radiation] file, the [waves]
    excitation), by the reader of its format and the section's keys format, body,
    reference_point and rho; rho and the reference point are never guessed (required
    where the format does not state them)."""
    from . import bem

    where = f"[{name}] {key}"
    file = base / _get(r, name, key, "string", required=True)
    fmt = _get(r, name, "format", "string")
    if fmt is None:
        fmt = "nemoh" if file.is_dir() else _BEM_FORMATS.get(file.suffix.lower())
        if fmt is None:
            raise CaseError(f"{where} {file.name}: cannot tell the format from the extension "
                            f"{file.suffix!r}; give format = one of {', '.join(sorted(set(_BEM_FORMATS.values())))}")
    if not file.exists():
        raise CaseError(f"{where} {file} not found (paths are relative to the case file)")
    if file.is_dir() and fmt not in ("nemoh", "hams"):
        raise CaseError(f"{where} {file} is a folder: a {fmt} file is needed (format = 'nemoh' or "
                        "'hams' read a case folder)")
    files.append(file)
    body = _get(r, name, "body", "string|integer")
    reference_point = _get(r, name, "reference_point", "vector3")
    rho = _get(r, name, "rho", "number")
    if fmt == "capytaine":
        if body is not None and not isinstance(body, str):
            raise CaseError(f"[{name}] body of a Capytaine file is the body's name (before __), got {body!r}")
        return bem.read_capytaine(file, body=body, reference_point=reference_point, rho=rho)
    if fmt in ("wamit", "nemoh", "hams"):
        for k, value in (("rho", rho), ("reference_point", reference_point)):
            if value is None:
                raise CaseError(f"[{name}] {k} is required with format = {fmt!r}: its files do not state it")
        if body is not None and (isinstance(body, str) or body < 1):
            raise CaseError(f"[{name}] body of a {fmt} file is its number (1, 2, ..), got {body!r}")
        number = 1 if body is None else int(body)
        if fmt == "wamit":
            return bem.read_wamit(file, rho=rho, reference_point=reference_point, body=number)
        if fmt == "nemoh":
            return bem.read_nemoh(file, rho=rho, reference_point=reference_point, body=number)
        return bem.read_hams(file, rho=rho, reference_point=reference_point, body=number)
    raise CaseError(f"[{name}] format must be 'capytaine', 'wamit', 'nemoh' or 'hams', got {fmt!r}")
