"""The ships of a fleet study: each a hull with its BEM data and the tandem lift it
carries (docs/fleet.md).

* :class:`Lift`: the lift of a member: the load, its eyes, the crane tips, the hook,
  the ship's radii of gyration, its openings and bilge keels. ``Lift.demo()`` is the
  demo's; ``Lift.like_demo(lpp, beam, depth, displacement)`` scales it to another ship
  by the rules of its docstring.
* :class:`DataMember`: a ship given by its data: a closed hull mesh (the table is
  integrated from it), BEM data (``HydroData``), its particulars and lift.
  :func:`demo_member` is the demo ship with its shipped table, BEM data and radiation fit.
* :class:`CaseMember`: a user's ship from a case file (docs/own_ship.md): its mesh, BEM
  file, ship, load, cranes, openings and damping as the case file gives them.
* :class:`ParametricMember`: a ship given by its hull particulars
  (``lossofload.hulls.HullParticulars``): the mesh, the BEM solve (``lossofload.bem.capytaine``)
  and, by default, the lift (``Lift.like_demo``) come from them.

``member.scaled(lam)`` is the member at Froude scale ``lam`` (model / ship): lengths x lam,
masses x lam^3, inertias x lam^5, times x sqrt(lam), frequencies / sqrt(lam); a
parametric member's mesh is scaled and its BEM solved again at that scale, a data
member's mesh and BEM data are scaled (:func:`froude_hydrodata`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import finite_array, finite_number
from ..errors import InputError

__all__ = ["CaseMember", "DataMember", "Lift", "ParametricMember", "demo_member", "froude_hydrodata"]


def _points(name: str, value, rows: int | None = None) -> tuple:
    a = np.asarray(value, dtype=float) if value is not None else None
    if a is None:
        raise InputError(f"{name} is missing")
    if a.ndim != 2 or a.shape[1] != 3 or (rows is not None and a.shape[0] != rows) or a.shape[0] == 0:
        want = f"({rows}, 3)" if rows is not None else "(k, 3)"
        raise InputError(f"{name} must be {want} points [x, y, z] in metres, got shape {a.shape}")
    a = finite_array(name, a, a.shape)
    return tuple(tuple(float(v) for v in row) for row in a)


@dataclass(frozen=True)
class Lift:
    """The tandem lift of a fleet member, in SI units and hull coordinates (x forward
    from the AP, y to port, z up from the base line; docs/conventions.md).

    ``load_mass`` [kg], ``load_radii`` (3) [m] its radii of gyration; ``eyes`` (2, 3) in
    load axes from its COG, first to fail first; ``crane_tips`` (2, 3) in hull
    coordinates, same order; ``hook_length`` [m]; ``roll_radius``, ``pitch_radius`` [m]:
    the ship's radii of gyration (yaw = pitch); ``openings`` (k, 3) downflooding points or
    None; ``bilge_keel`` (span, length) [m] or None (Ikeda); ``roll_amplitude`` [rad] of
    Ikeda's equivalent linear damping; ``kg_bracket`` [m]: where the KG search for the
    target A2/A1 looks."""

    load_mass: float
    load_radii: tuple
    eyes: tuple
    crane_tips: tuple
    hook_length: float
    roll_radius: float
    pitch_radius: float
    openings: tuple | None = None
    bilge_keel: tuple | None = None
    roll_amplitude: float = math.radians(15.0)
    kg_bracket: tuple = (5.0, 20.0)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "load_mass", finite_number("lift load_mass [kg]", self.load_mass, positive=True))
        set_(self, "load_radii", tuple(finite_number("lift load_radii [m]", r, positive=True)
                                       for r in np.atleast_1d(np.asarray(self.load_radii, float))))
        if len(self.load_radii) != 3:
            raise InputError(f"lift load_radii must be three radii of gyration [m], got {len(self.load_radii)}")
        set_(self, "eyes", _points("lift eyes", self.eyes, 2))
        set_(self, "crane_tips", _points("lift crane_tips", self.crane_tips, 2))
        for name in ("hook_length", "roll_radius", "pitch_radius", "roll_amplitude"):
            set_(self, name, finite_number(f"lift {name}", getattr(self, name), positive=True))
        if self.openings is not None:
            set_(self, "openings", _points("lift openings", self.openings))
        if self.bilge_keel is not None:
            bk = tuple(finite_number("lift bilge_keel (span, length) [m]", v, positive=True)
                       for v in np.atleast_1d(np.asarray(self.bilge_keel, float)))
            if len(bk) != 2:
                raise InputError("lift bilge_keel must be (span, length) [m] of one keel, or None")
            set_(self, "bilge_keel", bk)
        lo, hi = (finite_number("lift kg_bracket [m]", v) for v in self.kg_bracket)
        if not lo < hi:
            raise InputError(f"lift kg_bracket must be (low, high) with low < high [m], got {self.kg_bracket}")
        set_(self, "kg_bracket", (lo, hi))

    @classmethod
    def demo(cls) -> Lift:
        """The demo's lift (``lossofload.demo``: docs/model.md, "Test case")."""
        from .. import demo
        from ..demo import ship as demo_ship
        from ..stability.ikeda import demo_bilge_keels

        bk = demo_bilge_keels(demo_ship.LPP)
        return cls(load_mass=demo.LOAD_MASS, load_radii=demo.LOAD_RADII, eyes=demo.EYES, crane_tips=demo.CRANE_TIPS,
                   hook_length=demo.HOOK_LENGTH, roll_radius=demo.ROLL_RADIUS,
                   pitch_radius=demo.PITCH_RADIUS_FRACTION * demo_ship.LPP, openings=demo.OPENINGS,
                   bilge_keel=(bk.span, bk.length), roll_amplitude=demo.DAMPING_AMPLITUDE,
                   kg_bracket=demo.KG_BRACKET)

    @classmethod
    def like_demo(cls, lpp: float, beam: float, depth: float, displacement: float) -> Lift:
        """The demo's lift carried over to a ship of ``lpp``, ``beam``, ``depth`` [m] and
        ``displacement`` [kg] (with the load), by these rules (demo values ``_0``):

        * crane tips and openings at the demo's fractions of Lpp (x), beam (y) and depth (z);
        * load mass ``m = m_0 displacement / displacement_0``: with the tips' y at the same
          fraction of the beam, the heeling moment ``m g y_tip`` is the same fraction of
          ``displacement g beam`` as on the demo;
        * the load geometrically similar: its radii of gyration and the eyes' height x
          ``(m / m_0)^(1/3)``; the eyes along the load as far apart as the tips (vertical ropes);
        * hook length x depth / depth_0 (the tips' height above the deck scales with depth);
        * the ship's roll radius of gyration at the demo's fraction of the beam, pitch and
          yaw at 0.25 Lpp; bilge keels 0.25 Lpp long, their span x beam / beam_0;
        * Ikeda's roll amplitude 15 deg; the KG search between the demo's fractions of depth.
        """
        from ..demo import ship as demo_ship

        lpp, beam, depth = (finite_number(n, v, positive=True, units="m")
                            for n, v in (("lpp", lpp), ("beam", beam), ("depth", depth)))
        displacement = finite_number("displacement", displacement, positive=True, units="kg")
        d0 = cls.demo()
        l0, b0, h0 = demo_ship.LPP, demo_ship.BEAM, demo_ship.DEPTH
        scale = np.array([lpp / l0, beam / b0, depth / h0])
        mass = d0.load_mass * displacement / demo_ship.DISPLACEMENT
        s_load = (mass / d0.load_mass) ** (1.0 / 3.0)
        tips = np.asarray(d0.crane_tips) * scale
        half = 0.5 * abs(tips[0, 0] - tips[1, 0])
        eye_z = d0.eyes[0][2] * s_load
        eyes = ((half, 0.0, eye_z), (-half, 0.0, eye_z)) if tips[0, 0] > tips[1, 0] else \
            ((-half, 0.0, eye_z), (half, 0.0, eye_z))
        openings = None if d0.openings is None else np.asarray(d0.openings) * scale
        assert d0.bilge_keel is not None  # the demo has bilge keels
        return cls(load_mass=mass, load_radii=tuple(r * s_load for r in d0.load_radii), eyes=eyes, crane_tips=tips,
                   hook_length=d0.hook_length * depth / h0, roll_radius=d0.roll_radius * beam / b0,
                   pitch_radius=0.25 * lpp, openings=openings,
                   bilge_keel=(d0.bilge_keel[0] * beam / b0, 0.25 * lpp), roll_amplitude=d0.roll_amplitude,
                   kg_bracket=(d0.kg_bracket[0] * depth / h0, d0.kg_bracket[1] * depth / h0))

    def scaled(self, lam: float) -> Lift:
        """This lift at Froude scale ``lam``: lengths x lam, the load's mass x lam^3."""
        lam = finite_number("lam", lam, positive=True)

        def pts(p):
            return None if p is None else tuple(tuple(lam * v for v in row) for row in p)

        return replace(self, load_mass=self.load_mass * lam**3, load_radii=tuple(lam * r for r in self.load_radii),
                       eyes=pts(self.eyes), crane_tips=pts(self.crane_tips), hook_length=lam * self.hook_length,
                       roll_radius=lam * self.roll_radius, pitch_radius=lam * self.pitch_radius,
                       openings=pts(self.openings),
                       bilge_keel=None if self.bilge_keel is None else tuple(lam * v for v in self.bilge_keel),
                       kg_bracket=tuple(lam * v for v in self.kg_bracket))


#: per DOF: 0 for a translation, 1 for a rotation (the extra length in its units)
_ROTATION = {"surge": 0, "sway": 0, "heave": 0, "roll": 1, "pitch": 1, "yaw": 1}


def froude_hydrodata(hydro, lam: float):
    """BEM data at Froude scale ``lam`` (model / ship, same fluid): frequencies /
    sqrt(lam), added mass of DOFs (i, j) x lam^(3 + r_i + r_j) and damping x
    lam^(2.5 + r_i + r_j) (r = 1 for a rotation, 0 for a translation), the hydrostatic
    stiffness x lam^(2 + r_i + r_j), the excitation per metre of wave x lam^(2 + r_i), the
    reference point x lam. Exact for a BEM solve of the geometrically similar body:
    the boundary-value problem is the same in Froude-scaled variables."""
    lam = finite_number("lam", lam, positive=True)
    try:
        r = np.array([_ROTATION[str(d).lower()] for d in hydro.dofs], float)
    except KeyError as exc:
        raise InputError(f"froude_hydrodata: unknown DOF {exc} in the BEM data ({hydro.dofs})") from None
    pair = r[:, None] + r[None, :]
    a, b, k = lam ** (3.0 + pair), lam ** (2.5 + pair), lam ** (2.0 + pair)

    def opt(x, f):
        return None if x is None else np.asarray(x) * f

    return replace(hydro, omega=np.asarray(hydro.omega, float) / math.sqrt(lam),
                   added_mass=np.asarray(hydro.added_mass) * a,
                   radiation_damping=np.asarray(hydro.radiation_damping) * b,
                   added_mass_inf=opt(hydro.added_mass_inf, a), added_mass_zero=opt(hydro.added_mass_zero, a),
                   hydrostatic_stiffness=opt(hydro.hydrostatic_stiffness, k),
                   excitation=None if hydro.excitation is None else np.asarray(hydro.excitation) * lam ** (2.0 + r),
                   reference_point=np.asarray(hydro.reference_point, float) * lam,
                   source=f"{hydro.source} at Froude scale {lam:g}")


@dataclass(frozen=True)
class Particulars:
    """The main particulars a fleet study reports and Ikeda needs [m]: Lpp, beam, depth,
    design draught (the ship with its load floats level there), the bilge radius of the
    midship section, and a label of the pontoon (empty: none)."""

    lpp: float
    beam: float
    depth: float
    draught: float
    bilge_radius: float
    pontoon: str = ""

    def __post_init__(self):
        for name in ("lpp", "beam", "depth", "draught", "bilge_radius"):
            object.__setattr__(self, name, finite_number(name, getattr(self, name), positive=True, units="m"))
        if not self.draught < self.depth:
            raise InputError(f"the draught ({self.draught} m) must be less than the depth ({self.depth} m)")

    def scaled(self, lam: float) -> Particulars:
        return replace(self, lpp=lam * self.lpp, beam=lam * self.beam, depth=lam * self.depth,
                       draught=lam * self.draught, bilge_radius=lam * self.bilge_radius)


@dataclass(frozen=True)
class DataMember:
    """A fleet member given by its data: ``hull`` (a closed :class:`Hull` with its part
    above water, hull coordinates), ``hydrodata`` (BEM data about a point in hull
    coordinates), its ``particulars`` and ``lift``. ``table`` and ``radiation``: a
    hydrostatic table and radiation model made already (the demo's shipped ones);
    otherwise the table is integrated from the hull and the radiation fitted to the data
    on the study's settings. ``lam``: the Froude scale this member was scaled by (1: as
    given)."""

    name: str
    hull: Any
    hydrodata: Any
    particulars: Particulars
    lift: Lift
    table: Any = None
    radiation: Any = None
    lam: float = 1.0

    def scaled(self, lam: float, name: str | None = None) -> DataMember:
        """This member at Froude scale ``lam`` (:func:`froude_hydrodata`); a table or radiation
        model made already is dropped (made again from the scaled hull and data)."""
        from ..hydrostatics.hull import Hull

        lam = finite_number("lam", lam, positive=True)
        h = self.hull
        hull = Hull(np.asarray(h.vertices) * lam, h.faces, np.asarray(h.reference_point) * lam,
                    name=f"{h.name} at scale {lam:g}")
        return replace(self, name=name or f"{self.name} 1:{1 / lam:g}", hull=hull,
                       hydrodata=froude_hydrodata(self.hydrodata, lam), particulars=self.particulars.scaled(lam),
                       lift=self.lift.scaled(lam), table=None, radiation=None, lam=self.lam * lam)

    def fingerprint(self) -> dict:
        """What this member's results depend on (hashed by the study)."""
        h = self.hull
        hd = self.hydrodata
        out: dict[str, Any] = {
            "hull": (np.asarray(h.vertices), np.asarray(h.faces), np.asarray(h.reference_point)),
            "hydrodata": {k: getattr(hd, k) for k in ("omega", "added_mass", "radiation_damping", "added_mass_inf",
                                                       "dofs", "rho", "g", "water_depth", "reference_point")},
            "particulars": self.particulars, "lift": self.lift, "lam": self.lam}
        if self.table is not None:
            t = self.table
            out["table"] = (t.z, t.heel, t.trim, t.wrench, t.potential, t.reference_point, t.rho, t.g)
        if self.radiation is not None:
            out["radiation"] = _radiation_fingerprint(self.radiation)
        return out

    def hydro(self, settings):
        """(table, BEM data, BEM seconds): the BEM data are given, so 0 s."""
        from .chain import table_of

        table = self.table if self.table is not None else table_of(self.hull, self.particulars.depth, settings,
                                                                   self.hydrodata.rho, self.hydrodata.g)
        return table, self.hydrodata, 0.0


def _radiation_fingerprint(model) -> dict:
    """A radiation model's fitted elements (poles and residues), A_inf and reference point."""
    return {"dofs": model.dofs, "elements": model.elements, "added_mass_inf": np.asarray(model.added_mass_inf),
            "reference_point": np.asarray(model.reference_point)}


def demo_member(name: str = "demo") -> DataMember:
    """The demo ship as a fleet member: its shipped mesh, table, BEM data and order-14
    radiation fit, the demo's lift (``Lift.demo``)."""
    from ..demo import ship as demo_ship

    p = demo_ship.demo_parameters()
    return DataMember(name=name, hull=demo_ship.demo_hull(), hydrodata=demo_ship.demo_hydrodata(),
                      particulars=Particulars(demo_ship.LPP, p.beam, p.depth, p.draught, p.bilge_radius,
                                              pontoon="starboard"),
                      lift=Lift.demo(), table=demo_ship.demo_table(),
                      radiation=demo_ship.demo_radiation(demo_ship.RADIATION_ORDER))


@dataclass(frozen=True)
class ParametricMember:
    """A fleet member given by its hull particulars (:class:`lossofload.hulls.HullParticulars`):
    the hull mesh (``hull()``, the hydrostatic resolution: the table), the BEM data
    (``lossofload.bem.capytaine`` on ``bem_hull``, cached on disk by it) and, unless
    ``lift`` is given, the lift (``Lift.like_demo`` of its Lpp, beam, depth and
    displacement at the draught) all come from them."""

    name: str
    hull_particulars: Any
    lift: Lift | None = None

    def __post_init__(self):
        from ..hulls.parametric import HullParticulars

        if not isinstance(self.hull_particulars, HullParticulars):
            raise InputError(f"fleet member {self.name!r}: hull_particulars must be a "
                             f"lossofload.hulls.HullParticulars, got {type(self.hull_particulars).__name__}")
        if self.lift is not None and not isinstance(self.lift, Lift):
            raise InputError(f"fleet member {self.name!r}: lift must be a lossofload.fleet.Lift or None")

    @property
    def particulars(self) -> Particulars:
        p = self.hull_particulars
        pt = p.pontoon
        label = "" if pt is None else f"{pt.width:.3g}x{pt.x_fore - pt.x_aft:.3g} m"
        return Particulars(p.lpp, p.beam, p.depth, p.draught, p.shape().bilge_radius, pontoon=label)

    def the_lift(self, displacement: float) -> Lift:
        """The given lift, or the demo's carried over (``Lift.like_demo``)."""
        if self.lift is not None:
            return self.lift
        p = self.hull_particulars
        return Lift.like_demo(p.lpp, p.beam, p.depth, displacement)

    def scaled(self, lam: float, name: str | None = None) -> ParametricMember:
        """This member at Froude scale ``lam``: its particulars scaled (``HullParticulars.scaled``:
        the meshes are this one's times ``lam``, the BEM solved again at that scale), a given
        lift scaled."""
        lam = finite_number("lam", lam, positive=True)
        return replace(self, name=name or f"{self.name} 1:{1 / lam:g}",
                       hull_particulars=self.hull_particulars.scaled(lam),
                       lift=None if self.lift is None else self.lift.scaled(lam))

    def fingerprint(self) -> dict:
        """The hull mesh (at the hydrostatic resolution), its particulars and the lift."""
        p = self.hull_particulars
        h = p.hull()
        return {"hull_particulars": repr(p), "mesh": (np.asarray(h.vertices), np.asarray(h.faces)),
                "lift": self.lift}


@dataclass(frozen=True)
class CaseMember:
    """A user's ship from a case file (``lossofload.io.case``, docs/own_ship.md): the
    table from its ``[hydrostatics]`` hull, the radiation model from its ``[radiation]``
    BEM file, the ship, load, cranes and ``[ship] openings`` as it gives them, the
    viscous damping of its ``[damping]``. The study sets the KG (target A2/A1 or a stated
    KG) unless ``keep_kg``: then the case's ``[ship] cog`` is kept. ``kg_bracket`` [m]:
    where the KG search looks (default 0.25 to 2.5 times the case's KG)."""

    name: str
    path: Path
    keep_kg: bool = False
    kg_bracket: tuple | None = None

    def __post_init__(self):
        object.__setattr__(self, "path", Path(self.path))
        if not self.path.is_file():
            raise InputError(f"fleet member {self.name!r}: case file {self.path} not found")
        if self.kg_bracket is not None:
            lo, hi = (finite_number(f"fleet member {self.name!r} kg_bracket [m]", v) for v in self.kg_bracket)
            if not lo < hi:
                raise InputError(f"fleet member {self.name!r}: kg_bracket must be (low, high) with low < high")
            object.__setattr__(self, "kg_bracket", (lo, hi))

    def fingerprint(self) -> dict:
        """The bytes of the case file and of the data files it names ([hydrostatics] and
        [radiation] file, [waves] excitation; a folder by its files), without reading the
        case (which fits its radiation)."""
        import tomllib

        from .._validate import text_of

        try:
            doc = tomllib.loads(text_of(self.path, "case file"))
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"fleet member {self.name!r}: {self.path}: not valid TOML: {exc}") from None
        named = [doc.get(section, {}).get(key) for section, key in
                 (("hydrostatics", "file"), ("radiation", "file"), ("waves", "excitation"))]
        parts: list = [("case", self.path.read_bytes())]
        for name in (n for n in named if isinstance(n, str)):
            f = self.path.parent / name
            files = sorted(f.rglob("*")) if f.is_dir() else [f]
            parts += [(str(g.relative_to(self.path.parent)), g.read_bytes() if g.is_file() else b"")
                      for g in files if g.is_file() or not g.exists()]
        return {"files": parts, "keep_kg": self.keep_kg, "kg_bracket": self.kg_bracket}

    def scaled(self, lam: float, name: str | None = None):
        raise InputError(f"fleet member {self.name!r} is a case file: scale its mesh and BEM file, or give the ship "
                         "as a DataMember (froude_hydrodata) to scale it")
