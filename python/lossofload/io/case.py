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
    # breaking_loads = [2.5e7, 3.0e7, 3.5e7]   (lossofload breaking-load: one run per load [N])
    # early_stop = true; capsize_angle_deg = 90

    [run]
    delay = 6.6                        # s; omit for "never"
    duration = 60.0
    dt = 0.01
    gravity = 9.81

    [output]
    file = "result.nc"                 # plot = "figure.png" (needs matplotlib)
"""
from __future__ import annotations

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
    "damping": {"linear": "number", "quadratic": "number"},
    "run": {"delay": "number", "duration": "number", "dt": "number", "gravity": "number"},
    "output": {"file": "string", "plot": "string"},
    "study": {"delays": "list", "delay_range": "range", "hook_lengths": "list", "yaws_deg": "list",
              "kgs": "list", "distribution": "string", "distribution_args": "list", "n": "integer",
              "seed": "integer", "early_stop": "boolean", "capsize_angle_deg": "number", "tolerance": "number",
              "breaking_loads": "list", "breaking_load_distribution": "string",
              "breaking_load_distribution_args": "list"},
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
              "vector3|matrix3": a.shape in ((3,), (3, 3))}[kind]
        if not ok:
            raise TypeError
        return np.diag(a) if kind == "vector3|matrix3" and a.shape == (3,) else a
    except (TypeError, ValueError):
        what = {"points": "a list of [x, y, z] points"}.get(kind, kind.replace("|", " or "))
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

    ``run``: the keyword arguments of ``simulate`` (delay, duration, dt); ``outputs``:
    the [output] paths ("file", "plot"); ``study``: the [study] options
    (`study_options`); ``openings``: (k, 3) downflooding points in hull coordinates
    or None; ``hydro_data``: the BEM data the radiation model was made from (None
    without [radiation]); ``files``: every file the case read, in order."""

    path: Path
    lift: TandemLift
    run: dict[str, Any]
    outputs: dict[str, Path]
    study: dict[str, Any]
    openings: np.ndarray | None = None
    hydro_data: HydroData | None = None
    files: list[Path] = field(default_factory=list)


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
    for key in ("hook_lengths", "kgs", "distribution_args", "breaking_loads", "breaking_load_distribution_args"):
        if key in st:
            out[key] = _get(st, "study", key, "list")
    if "yaws_deg" in st:
        out["yaws"] = np.radians(_get(st, "study", "yaws_deg", "list"))
    for key, kind in (("distribution", "string"), ("breaking_load_distribution", "string"), ("n", "integer"),
                      ("seed", "integer"),
                      ("early_stop", "boolean"), ("tolerance", "number")):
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
    cranes = case["cranes"]
    ropes, tip_stiffness = _ropes(case.get("ropes"), cranes)
    try:
        lift = TandemLift(ship, load, _get(cranes, "cranes", "tips", "matrix2x3"),
                          _get(case["load"], "load", "eyes", "matrix2x3"),
                          _get(cranes, "cranes", "hook_length", "number"), hydrostatics=hydro, gravity=gravity,
                          radiation=radiation, damping=damping, ropes=ropes, tip_stiffness=tip_stiffness)
    except ValueError as exc:
        raise CaseError(f"{path}: {exc}") from None
    kwargs = {"delay": _get(run, "run", "delay", "number"), "duration": _get(run, "run", "duration", "number"),
              "dt": _get(run, "run", "dt", "number")}
    out = case.get("output", {})
    outputs = {k: base / _get(out, "output", k, "string") for k in ("file", "plot") if k in out}
    return Case(path=path, lift=lift, run=kwargs, outputs=outputs, study=study_options(case),
                openings=_get(case["ship"], "ship", "openings", "points"), hydro_data=hydro_data, files=files)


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


def _read_bem(r: dict, base: Path, files: list[Path]) -> HydroData:
    """The [radiation] section's BEM data, by the reader of its format; rho and the
    reference point are never guessed (required where the format does not state them)."""
    from . import bem

    file = base / _get(r, "radiation", "file", "string", required=True)
    fmt = _get(r, "radiation", "format", "string")
    if fmt is None:
        fmt = "nemoh" if file.is_dir() else _BEM_FORMATS.get(file.suffix.lower())
        if fmt is None:
            raise CaseError(f"[radiation] file {file.name}: cannot tell the format from the extension "
                            f"{file.suffix!r}; give format = one of {', '.join(sorted(set(_BEM_FORMATS.values())))}")
    if not file.exists():
        raise CaseError(f"[radiation] file {file} not found (paths are relative to the case file)")
    if file.is_dir() and fmt not in ("nemoh", "hams"):
        raise CaseError(f"[radiation] file {file} is a folder: a {fmt} file is needed (format = 'nemoh' or "
                        "'hams' read a case folder)")
    files.append(file)
    body = _get(r, "radiation", "body", "string|integer")
    reference_point = _get(r, "radiation", "reference_point", "vector3")
    rho = _get(r, "radiation", "rho", "number")
    if fmt == "capytaine":
        if body is not None and not isinstance(body, str):
            raise CaseError(f"[radiation] body of a Capytaine file is the body's name (before __), got {body!r}")
        return bem.read_capytaine(file, body=body, reference_point=reference_point, rho=rho)
    if fmt in ("wamit", "nemoh", "hams"):
        for key, value in (("rho", rho), ("reference_point", reference_point)):
            if value is None:
                raise CaseError(f"[radiation] {key} is required with format = {fmt!r}: its files do not state it")
        if body is not None and (isinstance(body, str) or body < 1):
            raise CaseError(f"[radiation] body of a {fmt} file is its number (1, 2, ..), got {body!r}")
        number = 1 if body is None else int(body)
        if fmt == "wamit":
            return bem.read_wamit(file, rho=rho, reference_point=reference_point, body=number)
        if fmt == "nemoh":
            return bem.read_nemoh(file, rho=rho, reference_point=reference_point, body=number)
        return bem.read_hams(file, rho=rho, reference_point=reference_point, body=number)
    raise CaseError(f"[radiation] format must be 'capytaine', 'wamit', 'nemoh' or 'hams', got {fmt!r}")
