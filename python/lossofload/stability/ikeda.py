"""Viscous roll damping by Ikeda's simplified method, without its wave component.

The formulas are those of Kawahara, Maekawa & Ikeda (2009; "Kawahara et al." below), "A
simple prediction formula of roll damping of conventional cargo ships on the basis of
Ikeda's method and its limitation", 10th Int. Conf. on Stability of Ships and Ocean Vehicles
(STAB 2009), pp. 387-398. The dissertation (eq. 2.114) sums the
friction, eddy, lift and bilge-keel components; the wave component is left out because
the radiation model already carries it. The result is the equivalent linear roll damping
d44 of eq. (2.115), ``S_n_v = -[d44, 0, 0]^T S_omega_ES`` [N m s/rad], valid at the
roll amplitude and frequency it was evaluated at.

Non-dimensional damping (Kawahara et al.): ``B44_hat = B44 / (rho Vol B^2) sqrt(B / (2 g))``,
``w_hat = w sqrt(B / (2 g))``, with ``Vol = Lpp B d Cb``.

Components
----------
- friction (Kato): ``B_F = 4/(3 pi) rho S_f r_f^3 phi_a w c_f``; at forward speed U
  multiplied by ``1 + 4.1 U / (w Lpp)`` (Ikeda, Himeno & Tanaka 1978; not in Kawahara
  et al., who treat zero speed).
- eddy: the regression ``C_R`` of Kawahara et al., ``B_E_hat = 4 w_hat phi_a / (3 pi Cb (B/d)^3)
  C_R``; at forward speed multiplied by ``K^2 / (1 + K^2)``, ``K = 0.04 w Lpp / U`` (Ikeda
  et al. 1978; not in Kawahara et al.). **Policy:** the regression gives ``C_R < 0`` for Cb above
  about 0.843 even inside the validity range; a negative eddy damping is unphysical, so
  ``C_R`` is set to 0, with a warning and a note in the result.
- bilge keel: the regression of Kawahara et al. for a pair of bilge keels. It is the sum of the
  bilge keels' normal force and the pressure they induce on the hull; the simplified
  method does not separate the two, so it is one component here.
- lift: ``B_L = rho/2 Lpp d U k_N l_O l_R [1 - 1.4 OG/l_R + 0.7 OG^2 / (l_O l_R)]``, zero
  at zero speed (a heavy lift is at zero speed).

Conventions: SI units; the roll amplitude in radians (the regressions take it in
degrees internally, as Kawahara et al. define them); OG = d - KG, the distance from the calm water
surface down to the roll axis (the COG), usually negative.

Range of validity (Kawahara et al.): Cb 0.50-0.85, B/d 2.5-4.5, Cm 0.90-0.99, OG/d -1.5..0.2,
w_hat <= 1.0, bBK/B 0.01-0.06, lBK/Lpp 0.05-0.40. Outside it ``ikeda_roll_damping``
raises ValueError naming the parameter, unless ``clip=True``: then the method is
evaluated at the nearest point of the validity box (every out-of-range non-dimensional
parameter replaced by its bound wherever it enters the eddy and bilge-keel formulas,
w_hat included), with a warning and a record in ``IkedaDamping.clipped``. Friction and lift
are dimensional formulas of the actual particulars and are never clipped.

Quadratic model: a damping moment ``B1 p + B2 |p| p`` (p the roll rate) dissipates per
cycle of ``phi_a sin(w t)`` the same energy as the linear ``B_eq p`` when
``B_eq = B1 + 8/(3 pi) w phi_a B2`` (the usual energy equivalence). Friction and lift are
linear in the roll rate; eddy and bilge-keel damping come from drag and are taken as
quadratic, ``B2 = (B_E + B_BK) 3 pi / (8 w phi_a)``, so that both models dissipate the same
energy at the amplitude and frequency evaluated.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

from .._validate import finite_number
from ..constants import GRAVITY
from ..constants import RHO_SEAWATER as RHO
from ..errors import InputError

__all__ = ["BilgeKeel", "IkedaDamping", "IkedaRangeWarning", "VALIDITY", "demo_bilge_keels",
           "ikeda_roll_damping"]

#: kinematic viscosity of the original program (Kawahara et al.)
NU = 1.14e-6

#: validity ranges of the regressions (Kawahara et al.): name -> (low, high); None = unbounded
VALIDITY = {
    "block_coefficient": (0.50, 0.85),
    "beam_draught_ratio": (2.5, 4.5),
    "midship_coefficient": (0.90, 0.99),
    "og_draught_ratio": (-1.5, 0.2),
    "frequency_hat": (None, 1.0),
    "bilge_keel_span_ratio": (0.01, 0.06),
    "bilge_keel_length_ratio": (0.05, 0.40),
}


class IkedaRangeWarning(UserWarning):
    """A parameter outside the validity range of the regressions was clipped, or the
    eddy regression was negative and set to zero."""


@dataclass(frozen=True)
class BilgeKeel:
    """A pair of bilge keels (one on each side): ``span`` bBK, the breadth of one keel
    normal to the hull [m]; ``length`` lBK of one keel [m]."""

    span: float
    length: float

    def __post_init__(self):
        for name in ("span", "length"):
            finite_number(f"bilge keel {name}", getattr(self, name), positive=True, units="m")


def demo_bilge_keels(length_pp: float = 149.38) -> BilgeKeel:
    """Bilge keels for the demo heavy-lift ship (Lpp 149.38 m, B 27.5 m, d 9.0 m).

    Chosen by the usual rules of thumb for merchant ships, not from a drawing:

    - **length 0.25 Lpp** (37.3 m): bilge keels run along the middle body, where the flow
      follows the bilge; on merchant ships they cover typically 25-40 % of Lpp. The demo
      hull (``lossofload.demo.ship``) has a short parallel midbody (x = 47.34-77.34 m,
      30 m) with a bilge radius of 2.5 m; keels of 0.25 Lpp centred on it reach about
      3.7 m into the entrance and the run at each end, as bilge keels usually do,
      following the flow where the sections start to round off. A longer keel would
      run far into the fine ends, where it no longer acts at the bilge; 0.25 is the low
      end of the usual range and inside the regression's 0.05-0.40.
    - **span 0.45 m** (bBK/B = 0.0164): cargo ships of 120-180 m carry bilge keels of
      about 0.3-0.6 m, bBK/B about 0.01-0.025 (the example ship of Kawahara et al. has 0.025). A keel
      must stay inside the rectangle of the ship's side and bottom (not protrude beyond
      the beam or below the keel line, so it is not damaged alongside a quay or aground),
      which with a bilge radius R allows at most (sqrt(2) - 1) R, 1.04 m for the demo
      hull's R = 2.5 m; 0.45 m leaves room for the keel's fastening and stays in the
      usual proportion.

    ``length_pp`` scales the length with the ship's Lpp (default the demo ship's).
    """
    return BilgeKeel(span=0.45, length=0.25 * float(length_pp))


@dataclass(frozen=True)
class IkedaDamping:
    """Ikeda roll damping at one roll amplitude and frequency, wave component excluded.

    Dimensional components [N m s/rad] (equivalent linear at ``roll_amplitude`` and
    ``frequency``): ``friction``, ``eddy``, ``bilge_keel``, ``lift``; their sum ``d44``
    (eq. 2.114). Non-dimensional twins ``*_hat`` = value / ``scale``, with
    ``scale = rho Vol B^2 sqrt(2 g / B)``. ``clipped``: ((parameter, given, used), ...)
    when ``clip=True`` moved a parameter to its bound; ``notes``: other adjustments.
    """

    friction: float
    eddy: float
    bilge_keel: float
    lift: float
    scale: float
    roll_amplitude: float
    frequency: float
    frequency_hat: float
    speed: float
    clipped: tuple = field(default=())
    notes: tuple = field(default=())

    @property
    def d44(self) -> float:
        """Equivalent linear roll damping, eq. (2.114) [N m s/rad]."""
        return self.friction + self.eddy + self.bilge_keel + self.lift

    friction_hat = property(lambda self: self.friction / self.scale, doc="B_F_hat")
    eddy_hat = property(lambda self: self.eddy / self.scale, doc="B_E_hat")
    bilge_keel_hat = property(lambda self: self.bilge_keel / self.scale, doc="B_BK_hat")
    lift_hat = property(lambda self: self.lift / self.scale, doc="B_L_hat")
    d44_hat = property(lambda self: self.d44 / self.scale, doc="d44 / scale")

    def quadratic(self) -> tuple[float, float]:
        """(B1 [N m s/rad], B2 [N m s^2/rad^2]) of ``B1 p + B2 |p| p``: friction and lift
        linear, eddy and bilge keel quadratic, by ``B_eq = B1 + 8/(3 pi) w phi_a B2`` (the
        same energy per cycle at this amplitude and frequency)."""
        b1 = self.friction + self.lift
        b2 = (self.eddy + self.bilge_keel) * 3.0 * math.pi / (8.0 * self.frequency * self.roll_amplitude)
        return b1, b2

    def roll_damping(self, model: str = "linear"):
        """The damping as ``lossofload.RollDamping``: ``model="linear"`` (d44, eq. 2.115)
        or ``"quadratic"`` (see :meth:`quadratic`)."""
        from ..model.damping import RollDamping

        if model == "linear":
            return RollDamping(linear=self.d44)
        if model == "quadratic":
            b1, b2 = self.quadratic()
            return RollDamping(linear=b1, quadratic=b2)
        raise InputError(f"model must be 'linear' or 'quadratic', got {model!r}")

    def __str__(self) -> str:
        lines = [f"Ikeda roll damping (no wave component) at phi_a = {math.degrees(self.roll_amplitude):.3g} deg, "
                 f"w = {self.frequency:.4g} rad/s (w_hat = {self.frequency_hat:.4g}), U = {self.speed:.3g} m/s",
                 f"  {'component':<12}{'B44 [N m s/rad]':>18}{'B44_hat':>14}"]
        for name in ("friction", "eddy", "bilge_keel", "lift", "d44"):
            lines.append(f"  {name:<12}{getattr(self, name):>18.6g}{getattr(self, name + '_hat'):>14.5g}")
        for p, given, used in self.clipped:
            lines.append(f"  clipped: {p} = {given:.4g} -> {used:.4g}")
        lines.extend(f"  note: {n}" for n in self.notes)
        return "\n".join(lines)


def ikeda_roll_damping(*, length_pp: float, beam: float, draught: float, block_coefficient: float,
                       midship_coefficient: float, kg: float, roll_amplitude: float, frequency: float,
                       bilge_keels: BilgeKeel | None = None, speed: float = 0.0, rho: float = RHO,
                       g: float = GRAVITY, nu: float = NU, clip: bool = False) -> IkedaDamping:
    """Roll damping by Ikeda's simplified method without the wave component (Kawahara et al. 2009).

    Parameters
    ----------
    length_pp, beam, draught : Lpp, B, d [m]
    block_coefficient, midship_coefficient : Cb, Cm (displaced volume Vol = Lpp B d Cb)
    kg : height of the COG (the roll axis) above the keel [m]; OG = draught - kg
    roll_amplitude : phi_a [rad], > 0
    frequency : roll frequency w [rad/s] (the natural frequency for a decay), > 0
    bilge_keels : a :class:`BilgeKeel` pair, or None for none (bilge-keel damping 0)
    speed : forward speed U [m/s], >= 0; 0 for a heavy lift (lift damping 0)
    rho, g, nu : water density [kg/m^3], gravity [m/s^2], kinematic viscosity [m^2/s]
        (Kawahara et al.: the original program uses g = 9.81, nu = 1.14e-6)
    clip : outside the validity range, evaluate at the nearest bound with a warning
        (recorded in ``clipped``) instead of raising ValueError

    Returns
    -------
    IkedaDamping ; ``.d44`` is the equivalent linear d44 of eq. (2.115) [N m s/rad].
    """
    L = finite_number("length_pp", length_pp, positive=True)
    B = finite_number("beam", beam, positive=True)
    d = finite_number("draught", draught, positive=True)
    cb = finite_number("block_coefficient", block_coefficient, positive=True)
    cm = finite_number("midship_coefficient", midship_coefficient, positive=True)
    phi_a = finite_number("roll_amplitude [rad]", roll_amplitude, positive=True)
    w = finite_number("frequency [rad/s]", frequency, positive=True)
    rho = finite_number("rho", rho, positive=True)
    g = finite_number("g", g, positive=True)
    nu = finite_number("nu", nu, positive=True)
    kg = finite_number("kg", kg, units="m")
    U = finite_number("speed", speed, nonnegative=True, units="m/s")
    if bilge_keels is not None and not isinstance(bilge_keels, BilgeKeel):
        raise InputError(f"bilge_keels must be a BilgeKeel or None, got {bilge_keels!r}")
    if phi_a > math.pi / 2:
        raise InputError(f"roll_amplitude must be in radians (0 < phi_a <= pi/2), got {phi_a!r}")

    og = d - kg
    sqrt_b2g = math.sqrt(B / (2.0 * g))
    w_hat = w * sqrt_b2g
    vol = L * B * d * cb
    scale = rho * vol * B ** 2 / sqrt_b2g

    # ---- validity
    given = {"block_coefficient": cb, "beam_draught_ratio": B / d, "midship_coefficient": cm,
             "og_draught_ratio": og / d, "frequency_hat": w_hat}
    if bilge_keels is not None:
        given["bilge_keel_span_ratio"] = bilge_keels.span / B
        given["bilge_keel_length_ratio"] = bilge_keels.length / L
    used, clipped = {}, []
    for name, v in given.items():
        lo, hi = VALIDITY[name]
        c = v if lo is None or v >= lo else lo
        c = c if hi is None or c <= hi else hi
        if c != v:
            if not clip:
                raise InputError(
                    f"{name} = {v:.6g} is outside the validity range of Ikeda's simplified method "
                    f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}] (Kawahara et al. 2009); "
                    "pass clip=True to evaluate at the bound")
            clipped.append((name, v, c))
            warnings.warn(f"Ikeda: {name} = {v:.6g} outside [{lo}, {hi}], clipped to {c:.6g}",
                          IkedaRangeWarning, stacklevel=2)
        used[name] = c
    notes = []

    # ---- friction (Kato), actual particulars
    T = 2.0 * math.pi / w
    r_f = ((0.887 + 0.145 * cb) * (1.7 * d + cb * B) - 2.0 * og) / math.pi
    s_f = L * (1.75 * d + cb * B)
    c_f = 1.328 * (3.22 * r_f ** 2 * phi_a ** 2 / (T * nu)) ** -0.5
    b_f = 4.0 / (3.0 * math.pi) * rho * s_f * r_f ** 3 * phi_a * w * c_f
    if U > 0:
        b_f *= 1.0 + 4.1 * U / (w * L)

    # ---- eddy, regression on (possibly clipped) non-dimensional parameters
    x1, x2, x3, x4 = (used["beam_draught_ratio"], used["block_coefficient"], used["midship_coefficient"],
                      used["og_draught_ratio"])
    x5 = used["frequency_hat"]
    a_e = ((-0.0182 * x2 + 0.0155) * (x1 - 1.8) ** 3 - 79.414 * x2 ** 4 + 215.695 * x2 ** 3
           - 215.883 * x2 ** 2 + 93.894 * x2 - 14.848)
    b_e1 = ((-0.2 * x1 + 1.6) * (3.98 * x2 - 5.1525) * x4
            * ((0.9717 * x2 ** 2 - 1.55 * x2 + 0.723) * x4 + 0.04567 * x2 + 0.9408))
    b_e2 = (0.25 * x4 + 0.95) * x4 - 219.2 * x2 ** 3 + 443.7 * x2 ** 2 - 283.3 * x2 + 59.6
    b_e3 = (46.5 - 15.0 * x1) * x2 + 11.2 * x1 - 28.6
    c_r = a_e * math.exp(b_e1 + b_e2 * x3 ** b_e3)
    if c_r < 0:
        notes.append(f"eddy regression C_R = {c_r:.4g} < 0 (Cb = {x2:.4g}) set to 0")
        warnings.warn(f"Ikeda: the eddy regression is negative (C_R = {c_r:.4g}) at Cb = {x2:.4g}; "
                      "eddy damping set to 0", IkedaRangeWarning, stacklevel=2)
        c_r = 0.0
    b_e_hat = 4.0 * x5 * phi_a / (3.0 * math.pi * x2 * x1 ** 3) * c_r
    b_e = b_e_hat * scale
    if U > 0:
        k = 0.04 * w * L / U
        b_e *= k ** 2 / (1.0 + k ** 2)

    # ---- bilge keels
    if bilge_keels is None:
        b_bk = 0.0
    else:
        x6 = math.degrees(phi_a)
        x7, x8 = used["bilge_keel_span_ratio"], used["bilge_keel_length_ratio"]
        f1 = (-0.3651 * x2 + 0.3907) * (x1 - 2.83) ** 2 - 2.21 * x2 + 2.632
        f2 = 0.00255 * x6 ** 2 + 0.122 * x6 + 0.4794
        f3 = (-0.8913 * x7 ** 2 - 0.0733 * x7) * x8 ** 2 + (5.2857 * x7 ** 2 - 0.01185 * x7 + 0.00189) * x8
        b_bk1 = (5.0 * x7 + 0.3 * x1 - 0.2 * x8 + 0.00125 * x6 ** 2 - 0.0425 * x6 - 1.86) * x4
        b_bk2 = -15.0 * x7 + 1.2 * x2 - 0.1 * x1 - 0.0657 * x4 ** 2 + 0.0586 * x4 + 1.6164
        b_bk3 = 2.5 * x4 + 15.75
        b_bk = f1 * f2 * f3 * math.exp(b_bk1 + b_bk2 * x3 ** b_bk3) * x5 * scale

    # ---- lift (zero at zero speed)
    if U > 0:
        kappa = 0.0 if cm <= 0.92 else (0.1 if cm <= 0.97 else 0.3)
        k_n = 2.0 * math.pi * d / L + kappa * (4.1 * B / L - 0.045)
        l_o, l_r = 0.3 * d, 0.5 * d
        b_l = (0.5 * rho * L * d * U * k_n * l_o * l_r
               * (1.0 - 1.4 * og / l_r + 0.7 * og ** 2 / (l_o * l_r)))
    else:
        b_l = 0.0

    return IkedaDamping(friction=float(b_f), eddy=float(b_e), bilge_keel=float(b_bk), lift=float(b_l),
                        scale=float(scale), roll_amplitude=phi_a, frequency=w, frequency_hat=w_hat, speed=U,
                        clipped=tuple(clipped), notes=tuple(notes))
