"""Stability criteria for the loss of a crane load (dissertation Section 1.1.1, Table 1.1)
and their adjustment for tandem lifts (Section 4.4).

Definitions (Fig. 1.5; docs/model.md, "Loss-of-load criteria")
--------------------------------------------------------------
- ``h1(phi)``: lever-arm curve before the loss, the ship with the load acting at the
  crane tip(s) (righting lever minus heeling lever); ``h2(phi)`` after the loss, the ship
  alone (with its counter-ballast). Both as returned by
  :func:`lossofload.hydrostatics.equilibrium.righting_lever`: ``h = -M_x / W`` [m], positive ``h``
  rights the ship towards smaller heel.
- ``phi1``: the equilibrium before the loss (zero of h1); ``phi2``: the equilibrium after
  it, the first zero of h2 (going - to + in increasing heel, i.e. a stable one) reached
  from phi1 in the direction the ship is pushed, ``sign(-h2(phi1))``.
- ``phi_v``: angle of vanishing stability, the next zero of h2 beyond phi2 in that
  direction; ``phi_f``: downflooding angle, the first immersion of an opening beyond phi2
  in that direction (computed with h2's floating positions, i.e. after the loss).
- ``A1 = -int_phi1^phi2 h2 dphi``: the area between h2 and the axis from phi1 to phi2
  (h2 lies on the heeling side there), the quasi-static energy the ship gains rolling
  from phi1 to phi2; ``A2 = int_phi2^phi_lim h2 dphi`` up to ``phi_lim``, the nearer of
  phi_f and phi_v (or a rule's own limit angle), the energy it can absorb beyond. Both
  oriented integrals, so the formulas hold whichever way the ship heels; both in m rad.

Signs (docs/conventions.md): positive heel lifts port. The cranes of the demo swing to
port, so the load heels the ship to negative heel; the counter-ballast (starboard) keeps
it upright; after the loss the ship heels to positive heel (starboard down): phi2 > phi1,
A1 lies over [phi1, phi2], A2 over [phi2, phi_lim]. All angles in the API are signed
radians; the report prints degrees.

Tandem adjustment (Section 4.4, eqs. 4.1-4.2)
---------------------------------------------
``phi_c`` is the static heel with the whole load on the remaining crane tip. Without
coupling or damping the ship, at rest at phi1 when the first rope fails, swings about
phi_c with amplitude ``|phi_c - phi1|`` between phi1 and

    phi_x = 2 phi_c - phi1

(the seed's eq. 4.2, ``phi_x = phi1 - 2 phi_a`` with ``phi_a = phi_c - phi1`` of eq. 4.1,
holds only with phi_a read as a magnitude towards the load side and heel positive
towards the load; with signed angles it puts phi_x on the wrong side, docs/model.md). The
second rope may fail at any moment of that swing; at the extremes the ship is at rest,
and the energy available after the failure is largest at the extreme further from phi2
(the load's moment, which the ship loses, does monotonic work over the swing). The
adjusted criterion therefore takes ``A1`` from ``phi_start``, the one of (phi1, phi_x)
further from phi2: phi_x when the whole load on the remaining tip heels the ship further
to the load side than the shared load (the inboard crane fails first, the dissertation's
worst case); phi1 otherwise (the report notes it).

Limits (Table 1.1, the defaults, :data:`TABLE_1_1`)
--------------------------------------------------
criterion, institution: sheltered waters | exposed waters

- max. static heel, DNV GL: 20 deg | 15 deg
- min. area ratio, USA: 1.00 | 1.00 + 37.18 mm rad / A1
- min. area ratio, Australia: 1.00 | 1.00 + 37.00 mm rad / A1
- min. area ratio, DNV GL: 1.15 | 1.40
- min. area ratio, IMO: 1.00 | 1.4 or 1.00 + 37.00 mm rad / A1
- max. dynamic roll, DNV GL (1): min(phi_f - 3 deg, phi_v - 7 deg) | not allowed
- max. dynamic roll, DNV GL (2): min(phi_f - 2 deg, phi_v - 7 deg) | not allowed
- max. dynamic roll, IMO: not finalised

(1) simulation with hydrodynamic forces by constant linear damping and added mass,
(2) by RANS-based CFD. The static heel compared is |phi2|, the heel of the new
equilibrium after the loss. The dynamic roll angle is the simulated maximum roll angle
``|phi_max|`` from upright (pass ``phi_max`` to :func:`assess`; the magnitude is taken, so
a roll of that size to either side counts), against phi_f and phi_v on the side of the heel
after the loss.
``1.00 + e / A1`` is ``A2 >= A1 + e``. The IMO exposed-waters row "1.4 or 1.00 +
37 mm rad / A1" is read as alternatives (pass if either holds: required ratio
``min(1.4, 1 + 0.037 / A1)``); ``Criterion.combine = "both"`` takes the stricter.
Where a rule's own text differs from the dissertation's table, give your own
:class:`Criterion` list. A result passes when its margin is >= 0 (at the limit passes).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np
import xarray as xr

from ..errors import InputError
from ..results import describe

__all__ = ["Criterion", "CriterionResult", "CriteriaReport", "TABLE_1_1", "assess", "lever_arm_roll", "loss_of_load",
           "tandem_phi_x", "DirectAssessment", "DYNAMIC_ROLL_CRITERION"]

_DEG = math.pi / 180.0
#: pass when margin >= -_TOL (absorbs round-off at a limit met exactly)
_TOL = 1e-9


@dataclass(frozen=True)
class Criterion:
    """One row of Table 1.1 for one kind of waters.

    kind : "static_heel" (|phi2| <= max_heel), "area_ratio" (A2/A1 >= required) or
        "dynamic_roll" (phi_max <= min(phi_f - flooding_margin, phi_v - vanishing_margin))
    max_heel : static heel limit [rad]
    ratio : required A2/A1; excess : e [m rad] of the form ``1 + e / A1``
        (``A2 >= A1 + e``); with both, ``combine`` "either" (pass if either holds) or
        "both"
    limit_angle : optional cap [rad, magnitude from upright] on the upper limit of A2
        (default: min(phi_f, phi_v) as in Section 1.1.1)
    flooding_margin, vanishing_margin : [rad] for the dynamic roll angle
    allowed : False where the table says "not allowed" / "not finalised"
    """

    institution: str
    kind: str
    waters: str
    max_heel: float | None = None
    ratio: float | None = None
    excess: float | None = None
    combine: str = "either"
    limit_angle: float | None = None
    flooding_margin: float | None = None
    vanishing_margin: float | None = None
    allowed: bool = True
    note: str = ""

    def __post_init__(self):
        if self.kind not in ("static_heel", "area_ratio", "dynamic_roll"):
            raise InputError(f"Criterion kind must be static_heel, area_ratio or dynamic_roll, got {self.kind!r}")
        if self.combine not in ("either", "both"):
            raise InputError(f"Criterion combine must be 'either' or 'both', got {self.combine!r}")
        if self.allowed:
            if self.kind == "static_heel" and self.max_heel is None:
                raise InputError("a static_heel criterion needs max_heel [rad]")
            if self.kind == "area_ratio" and self.ratio is None and self.excess is None:
                raise InputError("an area_ratio criterion needs ratio and/or excess [m rad]")
            if self.kind == "dynamic_roll" and self.flooding_margin is None and self.vanishing_margin is None:
                raise InputError("a dynamic_roll criterion needs flooding_margin and/or vanishing_margin [rad]")

    @property
    def name(self) -> str:
        return f"{self.institution} {self.kind.replace('_', ' ')} ({self.waters})"

    def limit_text(self) -> str:
        if not self.allowed:
            return self.note or "not allowed"
        if self.kind == "static_heel":
            assert self.max_heel is not None  # __post_init__: an allowed static_heel criterion has one
            return f"|phi2| <= {self.max_heel / _DEG:.4g} deg"
        if self.kind == "area_ratio":
            parts = []
            if self.ratio is not None:
                parts.append(f"{self.ratio:.3g}")
            if self.excess is not None:
                parts.append(f"1 + {self.excess * 1e3:.4g} mm rad / A1")
            return "A2/A1 >= " + (" or " if self.combine == "either" else " and ").join(parts)
        terms = []
        if self.flooding_margin is not None:
            terms.append(f"phi_f - {self.flooding_margin / _DEG:.3g}")
        if self.vanishing_margin is not None:
            terms.append(f"phi_v - {self.vanishing_margin / _DEG:.3g}")
        return f"phi_max <= min({', '.join(terms)}) deg"


def _table_1_1():
    rows = [Criterion("DNV GL", "static_heel", "sheltered", max_heel=20 * _DEG),
            Criterion("DNV GL", "static_heel", "exposed", max_heel=15 * _DEG)]
    for inst, (sh, ex) in {"USA": (dict(ratio=1.00), dict(excess=37.18e-3)),
                           "Australia": (dict(ratio=1.00), dict(excess=37.00e-3)),
                           "DNV GL": (dict(ratio=1.15), dict(ratio=1.40)),
                           "IMO": (dict(ratio=1.00), dict(ratio=1.4, excess=37.00e-3))}.items():
        rows.append(Criterion(inst, "area_ratio", "sheltered", **sh))
        rows.append(Criterion(inst, "area_ratio", "exposed", **ex))
    for inst, fm, note in (("DNV GL (linear hydrodynamics)", 3 * _DEG, "constant linear damping and added mass"),
                           ("DNV GL (CFD)", 2 * _DEG, "RANS-based CFD")):
        rows.append(Criterion(inst, "dynamic_roll", "sheltered", flooding_margin=fm, vanishing_margin=7 * _DEG,
                              note=note))
        rows.append(Criterion(inst, "dynamic_roll", "exposed", allowed=False, note="not allowed"))
    for w in ("sheltered", "exposed"):
        rows.append(Criterion("IMO", "dynamic_roll", w, allowed=False, note="not finalised"))
    return tuple(rows)


#: the limits of Table 1.1 of the dissertation (see the module docstring)
TABLE_1_1: tuple[Criterion, ...] = _table_1_1()

#: the dynamic-roll row of a simulation with linear hydrodynamics (this package's):
#: phi_max <= min(phi_f - 3 deg, phi_v - 7 deg), the limit of the direct assessment
DYNAMIC_ROLL_CRITERION: Criterion = next(c for c in TABLE_1_1 if c.kind == "dynamic_roll" and c.allowed
                                         and c.institution == "DNV GL (linear hydrodynamics)")


def _dynamic_roll_limit(c: Criterion, phi_f: float, phi_v: float) -> float:
    """The dynamic-roll limit of criterion ``c`` [rad, from upright]: the least of
    |phi_f| - flooding margin and |phi_v| - vanishing margin of those known (NaN if
    neither is)."""
    terms = []
    if c.flooding_margin is not None and math.isfinite(phi_f):
        terms.append(abs(phi_f) - c.flooding_margin)
    if c.vanishing_margin is not None and math.isfinite(phi_v):
        terms.append(abs(phi_v) - c.vanishing_margin)
    return min(terms) if terms else math.nan


@dataclass(frozen=True)
class DirectAssessment:
    """The direct assessment of a loss of load in exposed waters, where Table 1.1 allows
    no dynamic-roll criterion: the probability that phi_max exceeds the dynamic-roll
    limit ``limit`` [rad] (:data:`DYNAMIC_ROLL_CRITERION`) in the stated sea state
    ``sea``, from a Monte Carlo over the delay (``distribution``) and the sea's
    realisations (and ``wind``, its gusts', and ``first_failure``, the first failure's
    distribution, when the study had them): ``probability`` with its Clopper-Pearson ``confidence`` bounds
    (``lower``, ``upper``), ``exceedances`` of ``n`` samples with an outcome
    (``n_no_second_failure`` left out). Made by
    :meth:`lossofload.studies.monte_carlo.Exceedance.report` or
    ``lift_criteria(lift, ..., monte_carlo=outcomes)``."""

    limit: float
    probability: float
    lower: float
    upper: float
    confidence: float
    n: int
    exceedances: int
    n_no_second_failure: int = 0
    sea: str = ""
    distribution: str = ""
    wind: str = ""
    first_failure: str = ""

    def __str__(self) -> str:
        out = ["Direct assessment (exposed waters: the dynamic-roll criterion of Table 1.1 is not allowed there)",
               f"  sea state: {self.sea or 'calm water'}",
               f"  wind: {self.wind or 'none'}",
               f"  first failure: {self.first_failure}" if self.first_failure else "",
               f"  delay of the second failure: {self.distribution}" if self.distribution else "",
               f"  P(phi_max > {self.limit / _DEG:.2f} deg = {DYNAMIC_ROLL_CRITERION.limit_text().split('<= ')[1]}) "
               f"= {self.probability:.4f}, {self.confidence:.0%} interval [{self.lower:.4f}, {self.upper:.4f}] "
               f"(Clopper-Pearson): {self.exceedances} of {self.n} samples"]
        if self.n_no_second_failure:
            out.append(f"  {self.n_no_second_failure} samples left out: their delay is at or after the end of the run")
        return "\n".join(line for line in out if line)


@dataclass(frozen=True)
class CriterionResult:
    """The verdict on one criterion: ``value`` (|phi2| [rad], A2/A1 or phi_max [rad]),
    ``required`` (the limit in the same unit), ``margin`` (>= 0 passes: limit - value for
    angles, value - required for the ratio), ``passed`` (None: not evaluated or not
    allowed), ``tandem`` (area ratio with the Section 4.4 adjustment), ``detail``."""

    criterion: Criterion
    value: float
    required: float
    margin: float
    passed: bool | None
    tandem: bool = False
    detail: str = ""

    @property
    def name(self) -> str:
        return self.criterion.name + (" tandem-adjusted" if self.tandem else "")


def tandem_phi_x(phi1: float, phi_c: float) -> float:
    """The extreme of the undamped swing about phi_c that starts at rest at phi1, on the
    far side from phi1: ``phi_x = 2 phi_c - phi1`` (eqs. 4.1-4.2 with signed angles)."""
    return 2.0 * float(phi_c) - float(phi1)


@dataclass(frozen=True)
class CriteriaReport:
    """Loss-of-load stability of one loading condition (angles signed, rad; areas m rad).

    phi1, phi2, phi_f, phi_v, phi_limit (= nearer of phi_f, phi_v beyond phi2, NaN-free
    where one is known), A1, A2, ratio = A2/A1; tandem: phi_c, phi_x, phi_start (the
    start angle of the adjusted A1), A1_tandem, ratio_tandem (NaN without phi_c);
    phi_max: the simulated maximum roll angle if given; results: one CriterionResult per
    criterion (area-ratio criteria twice with phi_c: plain and tandem-adjusted); h1, h2:
    the lever-arm curves (xarray, or None); notes."""

    phi1: float
    phi2: float
    phi_f: float
    phi_v: float
    phi_limit: float
    A1: float
    A2: float
    phi_c: float
    phi_x: float
    phi_start: float
    A1_tandem: float
    phi_max: float
    results: tuple
    h1: xr.Dataset | None = None
    h2: xr.Dataset | None = None
    notes: tuple = field(default=())
    direct: DirectAssessment | None = None

    @property
    def dynamic_roll_limit(self) -> float:
        """The dynamic-roll limit [rad, from upright] of :data:`DYNAMIC_ROLL_CRITERION`,
        min(|phi_f| - 3 deg, |phi_v| - 7 deg) (NaN if neither angle is known)."""
        return _dynamic_roll_limit(DYNAMIC_ROLL_CRITERION, self.phi_f, self.phi_v)

    def with_direct_assessment(self, outcomes) -> CriteriaReport:
        """This report with the direct assessment of a :func:`lossofload.monte_carlo`
        of its lift (``outcomes``): the probability of exceeding this report's
        dynamic-roll limit in the outcomes' sea state (:class:`DirectAssessment`)."""
        from ..studies.monte_carlo import exceedance

        limit = self.dynamic_roll_limit
        if not math.isfinite(limit):
            raise InputError("the direct assessment needs the dynamic-roll limit: neither phi_f nor phi_v is known "
                             "(give the openings, or a heel range that reaches phi_v)")
        ex = exceedance(outcomes, level=limit)
        return replace(self, direct=replace(ex, dynamic_roll_limit=limit).report())

    @property
    def ratio(self) -> float:
        return self.A2 / self.A1 if self.A1 > 0 else math.inf

    @property
    def ratio_tandem(self) -> float:
        if not math.isfinite(self.A1_tandem):
            return math.nan
        return self.A2 / self.A1_tandem if self.A1_tandem > 0 else math.inf

    def with_phi_max(self, phi_max: float) -> CriteriaReport:
        """This report with the simulated maximum roll ``phi_max`` [rad, signed]: the
        dynamic-roll verdicts evaluated, everything else kept; the same report as
        :func:`assess` with ``phi_max``, without redoing the curves' work."""
        phi_max = float(phi_max)
        results = tuple(_dynamic_roll_verdict(r.criterion, self.phi_f, self.phi_v, phi_max)
                        if r.criterion.allowed and r.criterion.kind == "dynamic_roll" else r
                        for r in self.results)
        return replace(self, phi_max=phi_max, results=results)

    def result(self, institution: str, kind: str, waters: str, tandem: bool = False) -> CriterionResult:
        """The result for one criterion, e.g. ``result("IMO", "area_ratio", "sheltered")``."""
        for r in self.results:
            c = r.criterion
            if (c.institution, c.kind, c.waters, r.tandem) == (institution, kind, waters, tandem):
                return r
        raise KeyError(f"no result for {institution!r} {kind!r} {waters!r} tandem={tandem}")

    def to_dataset(self) -> xr.Dataset:
        """The report as an xarray Dataset (dimension ``criterion``; angles in rad)."""
        names = [r.name for r in self.results]
        ds = xr.Dataset(
            {"value": ("criterion", [r.value for r in self.results]),
             "required": ("criterion", [r.required for r in self.results]),
             "margin": ("criterion", [r.margin for r in self.results]),
             "passed": ("criterion", [np.nan if r.passed is None else float(r.passed) for r in self.results]),
             "kind": ("criterion", [r.criterion.kind for r in self.results]),
             "waters": ("criterion", [r.criterion.waters for r in self.results]),
             "tandem": ("criterion", [int(r.tandem) for r in self.results])},
            coords={"criterion": names})
        for k in ("phi1", "phi2", "phi_f", "phi_v", "phi_limit", "phi_c", "phi_x", "phi_start", "phi_max"):
            ds.attrs[k] = float(getattr(self, k))
            ds.attrs[k + "_deg"] = float(np.degrees(getattr(self, k)))
        for k in ("A1", "A2", "A1_tandem", "ratio", "ratio_tandem"):
            ds.attrs[k] = float(getattr(self, k))
        ds.attrs["notes"] = "; ".join(self.notes)
        if self.direct is not None:
            for k in ("limit", "probability", "lower", "upper", "confidence", "n", "exceedances", "sea"):
                ds.attrs[f"direct_{k}"] = getattr(self.direct, k)
        ds.attrs["conventions"] = "docs/conventions.md; positive heel lifts port; angles rad, areas m rad"
        return describe(ds)

    def plot(self, ax=None):
        """Lever-arm curves h1, h2 with A1 (and the tandem extension) and A2 shaded, as
        Fig. 1.5 / 3.4 (matplotlib, optional); heel in degrees. Returns the axes."""
        import matplotlib.pyplot as plt

        if self.h2 is None:
            raise InputError("the report holds no curves: make it from righting_lever Datasets")
        if ax is None:
            ax = plt.figure(figsize=(7, 4.5)).add_subplot()
        c2 = _Curve(self.h2, "h2")
        x = np.degrees(c2.heel)
        if self.h1 is not None:
            ax.plot(np.degrees(self.h1["heel"].values), self.h1["righting_lever"].values, label="h1 (before)")
        ax.plot(x, c2.lever, label="h2 (after)")
        ax.axhline(0.0, color="k", lw=0.8)

        def shade(a, b, **kw):
            # under the drawn line: the curve's own points between a and b, joined straight
            # (so the plot needs no spline, nor SciPy's 0.3-1 s import)
            if math.isfinite(a) and math.isfinite(b):
                lo, hi = min(a, b), max(a, b)
                t = np.concatenate([[lo], c2.heel[(c2.heel > lo) & (c2.heel < hi)], [hi]])
                ax.fill_between(np.degrees(t), np.interp(t, c2.heel, c2.lever), 0.0, **kw)

        if math.isfinite(self.phi_start) and self.phi_start != self.phi1:
            shade(self.phi_start, self.phi1, color="tab:red", alpha=0.15,
                  label=f"A1 tandem ({self.A1_tandem:.4f} m rad)")
        shade(self.phi1, self.phi2, color="tab:red", alpha=0.4, label=f"A1 ({self.A1:.4f} m rad)")
        shade(self.phi2, self.phi_limit, color="tab:green", alpha=0.4, label=f"A2 ({self.A2:.4f} m rad)")
        for name, v in (("phi1", self.phi1), ("phi2", self.phi2), ("phi_f", self.phi_f), ("phi_v", self.phi_v),
                        ("phi_x", self.phi_x)):
            if math.isfinite(v):
                ax.axvline(np.degrees(v), color="0.5", lw=0.7, ls=":")
                ax.annotate(name, (np.degrees(v), ax.get_ylim()[1]), fontsize=8, ha="center", va="bottom")
        ax.set_xlabel("heel [deg] (positive: port up)")
        ax.set_ylabel("lever arm [m]")
        ax.legend(fontsize=8)
        return ax

    def __str__(self) -> str:
        def deg(v):
            return "   n/a" if not math.isfinite(v) else f"{v / _DEG:7.2f}"

        out = ["Loss-of-load stability (heel positive = port up; deg, areas m rad)",
               f"  phi1 {deg(self.phi1)}   phi2 {deg(self.phi2)}   phi_f {deg(self.phi_f)}   "
               f"phi_v {deg(self.phi_v)}   A2 limit {deg(self.phi_limit)}",
               f"  A1 = {self.A1:.5f}   A2 = {self.A2:.5f}   A2/A1 = {self.ratio:.4f}"]
        if math.isfinite(self.phi_c):
            out.append(f"  tandem: phi_c {deg(self.phi_c)}   phi_x = 2 phi_c - phi1 {deg(self.phi_x)}   "
                       f"A1 from {deg(self.phi_start)}: {self.A1_tandem:.5f}   A2/A1 = {self.ratio_tandem:.4f}")
        if math.isfinite(self.phi_max):
            out.append(f"  simulated phi_max {deg(self.phi_max)}")
        w = max(len(r.name) for r in self.results) + 2
        wl = max(len(r.criterion.limit_text()) for r in self.results) + 2
        out.append(f"  {'criterion':<{w}}{'limit':<{wl}}{'value':>10}{'margin':>10}  verdict")
        for r in self.results:
            c = r.criterion
            if c.kind == "area_ratio":
                val, mar = f"{r.value:10.4f}", f"{r.margin:+10.4f}"
            else:
                val, mar = f"{r.value / _DEG:10.2f}", f"{r.margin / _DEG:+10.2f}"
            if r.passed is None:
                val, mar = (f"{'':>10}", f"{'':>10}") if not c.allowed else (val, mar)
                verdict = ("not allowed" if c.note == "not allowed" else c.note) if not c.allowed else r.detail
            else:
                verdict = "PASS" if r.passed else "FAIL"
            if not math.isfinite(r.value):
                val = f"{'n/a':>10}"
                mar = f"{'':>10}"
            out.append(f"  {r.name:<{w}}{c.limit_text():<{wl}}{val}{mar}  {verdict}")
        out.extend(f"  note: {n}" for n in self.notes)
        if self.direct is not None:
            out.extend("  " + line for line in str(self.direct).splitlines())
        return "\n".join(out)


def lever_arm_roll(report: CriteriaReport, tandem: bool = False) -> float:
    """The largest roll after the loss by the lever-arm curve alone [rad, signed]: the
    ship at rest at phi1 (``tandem``: at ``phi_start``, the worst start of the tandem
    swing) released onto h2 rolls, with the quasi-static lever and nothing dissipated,
    until the area it gained, A1, is given back beyond phi2: the first angle beyond phi2
    where ``int_start^phi h2 dphi = 0``. That energy balance is what the area-ratio
    criterion rests on; with A2/A1 = 1 the angle is phi_limit. NaN where h2's area
    beyond phi2 up to phi_v (or the curve's end) is smaller than A1: by the lever arms
    the ship capsizes."""
    if report.h2 is None:
        raise InputError("lever_arm_roll needs the report's h2 curve (a report of loss_of_load or assess with "
                         "the righting_lever Dataset)")
    start = report.phi_start if tandem else report.phi1
    if not (math.isfinite(start) and math.isfinite(report.phi2)):
        return math.nan
    c2 = _Curve(report.h2, "h2")
    s = 1.0 if report.phi2 > start else -1.0
    end = report.phi_v if math.isfinite(report.phi_v) else (c2.hi if s > 0 else c2.lo)
    a1 = -c2.integral(start, report.phi2)
    if a1 <= 0:
        return float(report.phi2)
    if c2.integral(report.phi2, end) < a1:
        return math.nan
    from scipy.optimize import brentq

    return float(brentq(lambda phi: c2.integral(report.phi2, phi) - a1, report.phi2, end, xtol=1e-10))


# ----------------------------------------------------------------------- curve work
class _Curve:
    """A lever-arm curve on its heel grid: cubic spline, zeros, oriented integrals."""

    def __init__(self, ds, name):
        if isinstance(ds, xr.Dataset):
            heel = np.asarray(ds["heel"].values, float)
            lev = np.asarray(ds["righting_lever"].values, float)
            self.attrs = dict(ds.attrs)
        else:
            try:
                heel, lev = (np.asarray(a, float).reshape(-1) for a in ds)
            except (TypeError, ValueError) as exc:
                raise InputError(f"{name} must be a righting_lever Dataset or (heel, lever) arrays") from exc
            self.attrs = {}
        if heel.size < 4 or heel.shape != lev.shape or not np.all(np.diff(heel) > 0):
            raise InputError(f"{name}: heel must be increasing with >= 4 angles and match the lever values")
        if not np.all(np.isfinite(lev)):
            raise InputError(f"{name}: lever values must be finite")
        self.heel, self.lever, self.name = heel, lev, name
        self.lo, self.hi = float(heel[0]), float(heel[-1])

    @functools.cached_property
    def spline(self):
        """The cubic spline through the points (made at its first use)."""
        from scipy.interpolate import CubicSpline

        return CubicSpline(self.heel, self.lever)

    def __call__(self, x):
        return self.spline(x)

    def integral(self, a, b):
        """Oriented integral from a to b."""
        if a == b:
            return 0.0
        if not (self.lo - 1e-12 <= min(a, b) and max(a, b) <= self.hi + 1e-12):
            raise InputError(f"{self.name}: integral over [{np.degrees(min(a, b)):.3f}, "
                             f"{np.degrees(max(a, b)):.3f}] deg leaves the heel range "
                             f"[{np.degrees(self.lo):.3f}, {np.degrees(self.hi):.3f}] deg: widen it")
        return float(self.spline.integrate(a, b))

    def zeros(self, up):
        """Zeros where the curve goes - to + (up) or + to - (not up) in increasing heel."""
        out = []
        for r in self.spline.roots(extrapolate=False):
            d = float(self.spline(r, 1))
            if (d > 0) if up else (d < 0):
                out.append(float(r))
        return sorted(set(out))

    def attr(self, key, near, tol):
        """Attribute ``key`` (refined by righting_lever) if it is within tol of ``near``."""
        v = self.attrs.get(key)
        if v is not None and math.isfinite(v) and abs(v - near) <= tol:
            return float(v)
        return near


def _first_beyond(cands, start, s):
    """First of cands strictly beyond start in direction s (+1 or -1)."""
    beyond = [c for c in cands if s * (c - start) > 0]
    return (min(beyond) if s > 0 else max(beyond)) if beyond else math.nan


def _downflooding(ds, phi2, s, step):
    """First immersion of an opening beyond phi2 in direction s, from the curve's
    ``opening_height`` (linear between grid angles, then righting_lever's refined value
    where it is the same crossing)."""
    if not isinstance(ds, xr.Dataset) or "opening_height" not in ds:
        return math.nan
    heel = ds["heel"].values
    low = ds["opening_height"].values.min(axis=1)
    crossings = []
    for i in range(len(heel) - 1):
        a, b = low[i], low[i + 1]
        if (a > 0) != (b > 0) or a == 0:
            if a == b:
                continue
            x = heel[i] - a * (heel[i + 1] - heel[i]) / (b - a)
            # immersion going in direction s: height goes + to - along s
            going_down = (b < a) if s > 0 else (a < b)
            if going_down:
                crossings.append(float(x))
    if float(np.interp(phi2, heel, low)) <= 0:
        # an opening is under water at the new equilibrium already: the last immersion
        # on the way there (or phi2 itself)
        before = [c for c in crossings if s * (c - phi2) <= 0]
        return (max(before) if s > 0 else min(before)) if before else float(phi2)
    phi_f = _first_beyond(crossings, phi2, s)
    if math.isfinite(phi_f):
        key = "downflooding_angle" if s > 0 else "downflooding_angle_negative"
        v = ds.attrs.get(key)
        if v is not None and math.isfinite(v) and abs(v - phi_f) <= 2 * step:
            phi_f = float(v)
    return phi_f


def assess(h1, h2, *, phi1: float | None = None, phi_c: float | None = None, phi_max: float | None = None,
           phi_f: float | None = None, criteria=TABLE_1_1) -> CriteriaReport:
    """Loss-of-load criteria from the lever-arm curves.

    Parameters
    ----------
    h1 : lever-arm curve before the loss (ship with the load at the crane tip(s)):
        a Dataset from :func:`lossofload.hydrostatics.equilibrium.righting_lever` or (heel, lever)
        arrays; only used for phi1 (may be None when ``phi1`` is given)
    h2 : lever-arm curve after the loss (the ship alone), same forms. Its heel range must
        cover phi1 (phi_x with the tandem adjustment) to phi_f or phi_v; with
        ``openings`` in righting_lever it gives phi_f.
    phi1 : equilibrium heel before the loss [rad]; default the zero of h1 nearest 0
        (righting_lever's ``equilibrium_heel``)
    phi_c : static heel with the whole load at the remaining crane tip [rad]: turns on the
        tandem adjustment of Section 4.4
    phi_max : simulated maximum roll angle [rad, signed] for the dynamic-roll criteria
    phi_f : downflooding angle [rad, signed] to use instead of h2's openings
    criteria : iterable of :class:`Criterion`, default :data:`TABLE_1_1`
    """
    c2 = _Curve(h2, "h2")
    step = float(np.max(np.diff(c2.heel)))
    notes = []
    if phi1 is None:
        if h1 is None:
            raise InputError("give h1 or phi1")
        c1 = _Curve(h1, "h1")
        ups = c1.zeros(up=True)
        if not ups:
            raise InputError("h1 has no stable equilibrium on its heel range: the ship capsizes with the load")
        phi1 = min(ups, key=abs)
        phi1 = c1.attr("equilibrium_heel", phi1, 2 * step)
    phi1 = float(phi1)
    if not (c2.lo <= phi1 <= c2.hi):
        raise InputError(f"phi1 = {np.degrees(phi1):.3f} deg is outside h2's heel range")

    h2_at_1 = float(c2(phi1))
    s = -1.0 if h2_at_1 > 0 else 1.0
    if h2_at_1 == 0:
        notes.append("h2 vanishes at phi1: no heel after the loss")
    ups2 = c2.zeros(up=True)
    downs2 = c2.zeros(up=False)
    phi2 = phi1 if h2_at_1 == 0 else _first_beyond(ups2, phi1, s)
    if math.isfinite(phi2):
        phi2 = c2.attr("equilibrium_heel", phi2, 2 * step)
        phi_v = _first_beyond(downs2, phi2, s)
        if math.isfinite(phi_v):
            key = "angle_of_vanishing_stability" if s > 0 else "angle_of_vanishing_stability_negative"
            phi_v = c2.attr(key, phi_v, 2 * step)
        if phi_f is None:
            phi_f = _downflooding(h2, phi2, s, step)
        phi_f = float(phi_f)
    else:
        phi_v, phi_f = math.nan, (math.nan if phi_f is None else float(phi_f))
        notes.append("h2 has no equilibrium beyond phi1 on the heel range: the ship capsizes after the loss")

    flooded = math.isfinite(phi_f) and math.isfinite(phi2) and s * (phi_f - phi2) <= 0
    if flooded:
        notes.append("downflooding at or before phi2: no residual area, A2 = 0")

    def limit_for(cap):
        if flooded:
            return phi2
        cands = [a for a in (phi_f, phi_v) if math.isfinite(a) and s * (a - phi2) > 0]
        if cap is not None:
            cands.append(s * float(cap))
        if not cands:
            return math.nan
        return min(cands) if s > 0 else max(cands)

    phi_lim = limit_for(None) if math.isfinite(phi2) else math.nan
    if math.isfinite(phi2) and not math.isfinite(phi_lim):
        phi_lim = c2.hi if s > 0 else c2.lo
        notes.append(f"neither phi_f nor phi_v on the heel range: A2 taken to its end ({np.degrees(phi_lim):.2f} deg)")

    def areas(start, lim):
        if not math.isfinite(phi2):
            return math.inf, 0.0
        return -c2.integral(start, phi2), (c2.integral(phi2, lim) if math.isfinite(lim) else 0.0)

    A1, A2 = areas(phi1, phi_lim)
    if phi_c is not None:
        phi_c = float(phi_c)
        phi_x = tandem_phi_x(phi1, phi_c)
        if math.isfinite(phi2) and s * (phi_x - phi1) > 0:
            phi_start = phi1
            notes.append("tandem: phi_x lies on phi2's side of phi1 (the whole load on the remaining tip heels "
                         "the ship less than the shared load, e.g. the remaining crane is the inboard one): the "
                         "worst start of the swing is phi1 itself")
        else:
            phi_start = phi_x
        if math.isfinite(phi2) and not (c2.lo <= phi_start <= c2.hi):
            raise InputError(f"phi_x = {np.degrees(phi_x):.3f} deg is outside h2's heel range: widen it")
        A1_t = areas(phi_start, phi_lim)[0]
    else:
        phi_c = phi_x = phi_start = A1_t = math.nan
    phi_max = math.nan if phi_max is None else float(phi_max)

    results = []
    for c in criteria:
        if not isinstance(c, Criterion):
            raise InputError(f"criteria must be Criterion objects, got {c!r}")
        if not c.allowed:
            results.append(CriterionResult(c, math.nan, math.nan, math.nan, None, detail=c.note))
            continue
        if c.kind == "static_heel":
            assert c.max_heel is not None  # __post_init__: an allowed static_heel criterion has one
            v = abs(phi2) if math.isfinite(phi2) else math.inf
            results.append(_verdict(c, v, c.max_heel, c.max_heel - v))
        elif c.kind == "area_ratio":
            lim = limit_for(c.limit_angle) if c.limit_angle is not None else phi_lim
            a2 = areas(phi1, lim)[1] if c.limit_angle is not None else A2
            results.append(_area_verdict(c, A1, a2, False))
            if math.isfinite(phi_c):
                results.append(_area_verdict(c, A1_t, a2, True))
        else:
            results.append(_dynamic_roll_verdict(c, phi_f, phi_v, phi_max))
    return CriteriaReport(phi1=phi1, phi2=phi2, phi_f=phi_f, phi_v=phi_v, phi_limit=phi_lim, A1=A1, A2=A2,
                          phi_c=phi_c, phi_x=phi_x, phi_start=phi_start, A1_tandem=A1_t, phi_max=phi_max,
                          results=tuple(results), h1=h1 if isinstance(h1, xr.Dataset) else None,
                          h2=h2 if isinstance(h2, xr.Dataset) else None, notes=tuple(notes))


def _dynamic_roll_verdict(c, phi_f: float, phi_v: float, phi_max: float) -> CriterionResult:
    """The verdict on a dynamic-roll criterion ``c`` (allowed) for the simulated phi_max."""
    if not math.isfinite(phi_max):
        return CriterionResult(c, math.nan, math.nan, math.nan, None, detail="not evaluated (no phi_max)")
    req = _dynamic_roll_limit(c, phi_f, phi_v)
    if not math.isfinite(req):
        return CriterionResult(c, abs(phi_max), math.nan, math.nan, None,
                               detail="not evaluated (neither phi_f nor phi_v known)")
    v = abs(phi_max)  # from upright, whichever side (the conservative reading)
    return _verdict(c, v, req, req - v)


def _verdict(c, value, required, margin, tandem=False, detail=""):
    return CriterionResult(c, float(value), float(required), float(margin), bool(margin >= -_TOL), tandem, detail)


def _area_verdict(c, a1, a2, tandem):
    if not (a1 > 0):
        # nothing to gain: the ship does not heel after the loss
        ratio = math.inf if a2 > 0 or a1 == 0 else 0.0
    else:
        ratio = a2 / a1 if math.isfinite(a1) else 0.0
    reqs = []
    if c.ratio is not None:
        reqs.append(c.ratio)
    if c.excess is not None:
        reqs.append(1.0 + c.excess / a1 if a1 > 0 else 1.0)
    req = min(reqs) if c.combine == "either" else max(reqs)
    margin = ratio - req if math.isfinite(ratio) else math.inf
    return _verdict(c, ratio, req, margin, tandem)


def loss_of_load(source, mass, cog, hook_loads, *, remaining_tip=None, openings=None, heel=None,
                 phi_max=None, phi_f=None, criteria=TABLE_1_1, free_trim=True, rho=None,
                 g=None) -> CriteriaReport:
    """Lever-arm curves, tandem phi_c and the criteria report of one loading condition.

    Parameters
    ----------
    source : Hull or HydrostaticTable
    mass, cog : the ship (with cranes and counter-ballast, without the load) [kg], hull
        coordinates [m]
    hook_loads : the load before the loss as vertical point loads at the crane tips,
        ``[(tip, force_N_down), ...]`` (righting_lever's ``heeling_loads``)
    remaining_tip : the crane tip that holds after the first rope fails (hull
        coordinates): phi_c is the static heel with the whole load weight (the sum of
        the hook loads) there, and the report adds the tandem-adjusted area ratios
    openings : (k, 3) downflooding points, hull coordinates
    heel : heel grid [rad] for both curves; default -60..120 deg every 0.5 deg (the
        spline through it integrates a box barge's curve to 3e-7, see the tests). It must
        reach phi_x on the load side and phi_f / phi_v on the other; where neither is
        reached, A2 ends at the grid's end (noted). A HydrostaticTable source is ~40
        times faster than the exact hull.
    phi_max : simulated maximum roll angle [rad] for the dynamic-roll criteria
    phi_f, criteria : as in :func:`assess`; free_trim, rho, g : as in ``righting_lever``
    """
    from ..hydrostatics.equilibrium import equilibrium, righting_lever

    heel = np.radians(np.arange(-60.0, 120.0 + 1e-9, 0.5)) if heel is None else np.asarray(heel, float)
    if not hook_loads:
        raise InputError("hook_loads must hold at least one (crane tip, force) load")
    h1 = righting_lever(source, mass, cog, heel, free_trim=free_trim, heeling_loads=hook_loads,
                        openings=openings, rho=rho, g=g)
    h2 = righting_lever(source, mass, cog, heel, free_trim=free_trim, openings=openings, rho=rho, g=g)
    phi1 = equilibrium(source, mass, cog, hook_loads, rho=rho, g=g).heel
    phi_c = None
    if remaining_tip is not None:
        total = float(sum(float(f) for _, f in hook_loads))
        phi_c = equilibrium(source, mass, cog, [(remaining_tip, total)], heel=phi1, rho=rho, g=g).heel
    return assess(h1, h2, phi1=phi1, phi_c=phi_c, phi_max=phi_max, phi_f=phi_f, criteria=criteria)
