"""The demo heavy-lift ship: a synthetic hull with the particulars of the seed's test case.

The dissertation's ship (Hatecke 2016, Chapter 3; docs/model.md, "Test case") is not public;
its main particulars are. This module builds a parametric hull with those particulars
and loads the data made from it that ship with the package (``lossofload/demo/data/``,
described in its README):

* ``demo_hull()``: the hull mesh (:class:`~lossofload.hydrostatics.Hull`), from the committed
  mesh file;
* ``demo_table()``: its hydrostatic table
  (:class:`~lossofload.hydrostatics.HydrostaticTable`), full circle of heel;
* ``demo_hydrodata()``: Capytaine radiation data, 6 DOF, deep water, with A_inf
  (:class:`~lossofload.radiation.HydroData`);
* ``demo_excitation()``: the same with the first-order wave excitation at eight headings;
* ``demo_radiation(order=14)``: the passive state-space radiation model
  (:func:`~lossofload.radiation.fit_radiation`), shipped for order 14 (other orders are
  fitted at the first call, a few seconds).

Hull coordinates (docs/conventions.md): x forward from the aft perpendicular (AP), y
from the centre line to port, z up from the base line (BL), metres. The **reference
point** of the hull, of the table and of the radiation data is midship on the centre
line at the design waterline, ``REFERENCE_POINT = (Lpp / 2, 0, 9.00)``. Move the
radiation data to the ship COG with ``demo_hydrodata().transferred(cog)`` (``cog`` in
hull coordinates).

The hull (``make_demo_hull``)
-----------------------------
The generator is lossofload.hulls.parametric's (``HullParticulars.demo()`` is this ship);
the demo's values:

* Lpp 149.38 m, beam 27.50 m, depth 16.70 m, design draught 9.00 m.
* Sections: a flat bottom, a bilge, straight sides, a flat deck. In the parallel
  midbody the bilge is a circle of radius 2.5 m and the sides are vertical. Towards
  the ends the bilge becomes an ellipse whose horizontal semi-axis grows to 0.9 of the
  local half-breadth and whose vertical one grows to 5 m above the design waterline,
  so the end sections are fine U-sections below the waterline; the bow sides flare
  out above the bilge (deck edge within the beam).
* Waterlines: parallel midbody from x = 47.34 to 77.34 m (the pontoon's length); the
  half-breadth falls as ``1 - (1 - s) u**p`` over the entrance (to a stem of half-
  breadth 0.02 B/2) and over the run (to a transom of half-breadth 0.5 B/2), ``u``
  running from 0 at the end of the midbody to 1 at the end of the ship, the fullness
  exponent ``p`` the same fore and aft (p > 1: no knuckle at the shoulders).
* Profile: vertical stem at the forward perpendicular with a forefoot rounded up over
  the last 12 m; aft the bottom rises as a parabola from x = 45 m, crosses the design
  waterline at the AP and ends in a transom 4 m aft of the AP, 1.7 m above the design
  waterline (dry in the design condition).
* The fullness exponent ``p`` is solved (brentq on the exact hydrostatics of the mesh,
  ``solve_fullness``) so that hull and pontoon displace 23,300 t at 9.00 m in sea water
  of 1025 kg/m^3; p = 1.2224, Cb of the hull alone 0.568 (0.615 with the pontoon).

The stability pontoon
---------------------
A box fixed to the starboard side shell of the parallel midbody: 30 m long
(x = 47.34 .. 77.34 m, centred at 62.34 m between the two crane tips at x = 56.02 and
68.66 m), 11.5 m wide (y = -13.75 .. -25.25 m), from 4.0 m above the base line to the
deck (16.7 m): 5 m immersed at the design draught, 345 m^2 of waterplane.

Why: the cranes swing to port with the 1,200 t load 31.22 m off the centre line;
counter-ballast on starboard keeps the ship upright. The pontoon on that side puts
waterplane far from the centre line (its centroid 19.5 m off), which raises the
transverse metacentre by about 5 m: the hull alone, a fine hull of Cb 0.57, has a
slightly negative GM at the test case's KG of 11.61 m (the dissertation calls the
pontoon *necessary*), with the pontoon GM is 4.48 m (free trim; the dissertation's
4.49 m; the width was chosen for that, the other dimensions as a plausible pontoon:
as long as the crane pair's span, deep enough to stay immersed to about 11 deg of
heel towards the load, up to the deck so that it keeps adding buoyancy when the ship
rolls away from the load). Longitudinally off the hull's centre of flotation, it
rotates the waterplane's principal axes, so heel and trim couple (the dissertation's
"free trim" GM).
"""
from __future__ import annotations

import functools
from dataclasses import replace
from importlib import resources
from pathlib import Path

import numpy as np

from ..constants import RHO_SEAWATER as RHO  # sea water
from ..hulls import parametric
from ..hulls.parametric import HullShape, Resolution, make_hull
from ..hydrostatics.hull import Hull

__all__ = ["DemoShipParameters", "LPP", "BEAM", "DEPTH", "DRAUGHT", "DISPLACEMENT", "RHO",
           "REFERENCE_POINT", "Resolution", "make_demo_hull", "solve_fullness", "demo_hull",
           "demo_parameters", "demo_table", "demo_hydrodata", "demo_excitation", "demo_radiation", "data_path"]

LPP = 149.38  # m, length between perpendiculars
BEAM = 27.50  # m
DEPTH = 16.70  # m
DRAUGHT = 9.00  # m, design draught
DISPLACEMENT = 23.3e6  # kg, ship with the 1200 t load (Table 3.3)

REFERENCE_POINT = (LPP / 2, 0.0, DRAUGHT)  # midship, centre line, design waterline

MESH_FILE = "demo_ship_hull.npz"
TABLE_FILE = "demo_ship_hydrostatics.nc"
BEM_FILE = "demo_ship_bem.nc"
EXCITATION_FILE = "demo_ship_excitation.nc"
# the order-14 fit of BEM_FILE, shipped so that nothing is fitted at run time
# (scripts/make_demo_radiation.py; used when its data key matches, see demo_radiation)
RADIATION_FILE = "demo_ship_radiation.npz"
RADIATION_ORDER = 14


#: the demo's shape parameters: the parametric generator's (lossofload.hulls.parametric),
#: whose defaults are the demo ship's
DemoShipParameters = HullShape


def make_demo_hull(params: DemoShipParameters | None = None, resolution: Resolution | None = None,
                   *, name: str = "demo heavy-lift ship") -> Hull:
    """Build the demo hull mesh from its parameters (hull coordinates, see module doc)."""
    return make_hull(params, resolution, name=name)


def solve_fullness(params: DemoShipParameters | None = None, resolution: Resolution | None = None, *,
                   displacement: float = DISPLACEMENT, rho: float = RHO, bracket=(0.8, 8.0),
                   xtol: float = 1e-6) -> DemoShipParameters:
    """The parameters with ``fullness`` such that the hull (with pontoon) displaces
    ``displacement`` [kg] upright at the design draught in water of density ``rho``
    (brentq on the exact hydrostatics of the mesh)."""
    return parametric.solve_fullness(params or DemoShipParameters(), resolution, volume=displacement / rho,
                                     bracket=bracket, xtol=xtol)


# ---------------------------------------------------------------------- package data
def data_path(name: str):
    """A file of the package data directory (``importlib.resources`` traversable)."""
    return resources.files("lossofload.demo") / "data" / name


@functools.cache
def demo_hull() -> Hull:
    """The demo hull, from the committed mesh (``data/demo_ship_hull.npz``)."""
    with resources.as_file(data_path(MESH_FILE)) as path, np.load(path) as z:
        return Hull(z["vertices"], z["faces"], z["reference_point"], name=str(z["name"]))


def demo_parameters() -> DemoShipParameters:
    """The shape parameters the committed mesh was made with."""
    with resources.as_file(data_path(MESH_FILE)) as path, np.load(path) as z:
        return replace(DemoShipParameters(), fullness=float(z["fullness"]))


#: the name of the demo table's entry in the user's cache (lossofload._cache)
TABLE_CACHE = "demo_table"


def table_cache_key() -> str:
    """What the demo table's node derivatives depend on: the SHA-256 of the table file's
    bytes and of the code that computes them (lossofload/hydrostatics/table.py)."""
    from .. import _cache
    from ..hydrostatics import table as table_module

    return _cache.key_of(data_path(TABLE_FILE).read_bytes(), Path(table_module.__file__).read_bytes())


def _table_from_file():
    """The demo table from the committed node values, the spline's node derivatives computed."""
    from ..hydrostatics.table import HydrostaticTable
    from ..io.netcdf3 import read_netcdf3

    with resources.as_file(data_path(TABLE_FILE)) as path:
        ds = read_netcdf3(path)
    potential = ds["potential"].transpose("z", "heel", "trim").values if "potential" in ds else None
    return HydrostaticTable(ds["z"].values, ds["heel"].values, ds["trim"].values,
                            ds["wrench"].transpose("z", "heel", "trim", "component").values,
                            reference_point=np.asarray(ds.attrs["reference_point"], float),
                            rho=float(ds.attrs["rho"]), g=float(ds.attrs["g"]), potential=potential,
                            attrs={"hull": str(ds.attrs.get("hull", "")),
                                   "hull_faces": int(ds.attrs.get("hull_faces", 0))})


@functools.cache
def _table():
    from .. import _cache
    from ..hydrostatics.table import HydrostaticTable

    key = table_cache_key()
    a = _cache.load(TABLE_CACHE, key)
    if a is None:
        table = _table_from_file()
        _cache.store(TABLE_CACHE, key, {
            "z": table.z, "heel": table.heel, "trim": table.trim, "wrench": table.wrench, "hermite": table.hermite,
            "potential": table.potential, "potential_hermite": table.potential_hermite,
            "reference_point": table.reference_point, "rho_g": np.array([table.rho, table.g]),
            "hull": np.array(table.attrs["hull"]), "hull_faces": np.array(table.attrs["hull_faces"])})
        return table
    return HydrostaticTable(a["z"], a["heel"], a["trim"], a["wrench"], reference_point=a["reference_point"],
                            rho=float(a["rho_g"][0]), g=float(a["rho_g"][1]), hermite=a["hermite"],
                            potential=a["potential"], potential_hermite=a["potential_hermite"],
                            attrs={"hull": str(a["hull"]), "hull_faces": int(a["hull_faces"])})


def demo_table():
    """The hydrostatic table of the demo hull (sea water, 1025 kg/m^3), with its potential,
    from the committed node values; the spline's node derivatives are computed at the
    first load and kept in the user's cache (lossofload._cache), keyed by the SHA-256 of
    the table file and of the code that computes them (``table_cache_key``). Grid and
    measured accuracy: ``data/README.md``."""
    return _table()


def _read_bem(name: str, source: str):
    """A Capytaine file of the package data, about the reference point in hull coordinates."""
    from ..io.bem import read_capytaine
    from ..io.netcdf3 import read_netcdf3

    with resources.as_file(data_path(name)) as path:
        ds = read_netcdf3(path)
    # Capytaine's frame has z = 0 on the design waterline: the reference point (the
    # rotation centre) is given in hull coordinates (z from BL) like every other point of
    # the demo ship; x and y are the hull's, so the excitation's phase, that of the wave at
    # (0, 0) of the mesh, is moved from the AP to the reference point
    centre = np.asarray(ds.attrs["rotation_center"], float) + np.array([0.0, 0.0, float(ds.attrs["mesh_z_shift"])])
    ds.attrs["source"] = source
    return read_capytaine(ds, reference_point=centre)


@functools.cache
def _hydrodata():
    return _read_bem(BEM_FILE, "demo ship (Capytaine)")


def demo_hydrodata():
    """Capytaine radiation data of the demo ship at its design draught: 6 DOF, deep water,
    sea water, about ``REFERENCE_POINT`` (in hull coordinates), with A_inf."""
    return _hydrodata()


@functools.cache
def _excitation():
    return _read_bem(EXCITATION_FILE, "demo ship excitation (Capytaine)")


def demo_excitation():
    """Capytaine radiation and first-order wave excitation of the demo ship at its design
    draught (``data/demo_ship_excitation.nc``): 6 DOF, deep water, sea water, about
    ``REFERENCE_POINT`` (in hull coordinates), with A_inf; the excitation (``excitation``,
    package convention: the phase that of the wave at the reference point's plan position)
    at the headings 0, 45, .., 315 deg (``headings`` [rad], the direction the waves travel
    to: 0 forward, waves from astern; pi/2 towards port, waves from starboard) and the
    frequencies of `demo_hydrodata`, whose radiation the same solve repeats. Cached."""
    return _excitation()


def radiation_data_key(order: int) -> str:
    """What the shipped fit depends on: the SHA-256 of the BEM file's bytes and the order."""
    import hashlib

    return hashlib.sha256(data_path(BEM_FILE).read_bytes() + f"|order={int(order)}".encode()).hexdigest()


@functools.cache
def _radiation(order: int):
    from ..radiation.model import load_model

    if order == RADIATION_ORDER:
        with resources.as_file(data_path(RADIATION_FILE)) as path:
            if path.exists():
                model, extra = load_model(path)
                if extra.get("data_key") == radiation_data_key(order):
                    return model
    from ..radiation.fit import fit_radiation  # only when there is something to fit

    return fit_radiation(demo_hydrodata(), order=order)


def demo_radiation(order: int = 14):
    """The passive state-space radiation model of the demo ship (order ``order`` per
    element, Prony refined in the frequency domain), cached. Order 14 is shipped
    (``data/demo_ship_radiation.npz``, made by ``scripts/make_demo_radiation.py``) and
    loaded when its data key (hash of the BEM file and the order) matches; any other
    order is fitted to ``demo_hydrodata()`` at the first call (a few seconds)."""
    return _radiation(int(order))
