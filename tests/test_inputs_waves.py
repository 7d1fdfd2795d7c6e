"""Bad arguments of the waves and spectra (lossofload.waves): each is refused with an
InputError that names the argument with its unit."""
import math

import lossofload as lol
import numpy as np
from conftest import each_call_refused

WAVE_CASES = {
    "Jonswap hs 0": (lambda: lol.Jonswap(0.0, 10.0), r"Jonswap hs \[m\] must be positive"),
    "Jonswap hs nan": (lambda: lol.Jonswap(math.nan, 10.0), r"Jonswap hs \[m\] must be finite"),
    "Jonswap tp -1": (lambda: lol.Jonswap(4.0, -1.0), r"Jonswap tp \[s\] must be positive"),
    "Jonswap tp inf": (lambda: lol.Jonswap(4.0, math.inf), r"Jonswap tp \[s\] must be finite"),
    "Jonswap gamma 0.5": (lambda: lol.Jonswap(4.0, 10.0, gamma=0.5), r"Jonswap gamma must be >= 1"),
    "Jonswap gamma text": (lambda: lol.Jonswap(4.0, 10.0, gamma="3.3x"), r"Jonswap gamma must be a number"),
    "PiersonMoskowitz hs -1": (lambda: lol.PiersonMoskowitz(-1.0, 10.0), r"PiersonMoskowitz hs \[m\] must be positive"),
    "PiersonMoskowitz tp True": (lambda: lol.PiersonMoskowitz(4.0, True),
                                 r"PiersonMoskowitz tp \[s\] must be a number"),
    "TabulatedSpectrum unsorted": (lambda: lol.TabulatedSpectrum([0.5, 0.3, 0.8], [1.0, 2.0, 0.0]),
                                   r"omega must increase strictly \(sort the table\): omega\[0\] = 0.5"),
    "TabulatedSpectrum negative": (lambda: lol.TabulatedSpectrum([0.3, 0.5, 0.8], [1.0, -2.0, 0.0]),
                                   r"TabulatedSpectrum density must be >= 0, got -2 at omega = 0.5"),
    "TabulatedSpectrum nan": (lambda: lol.TabulatedSpectrum([0.3, 0.5], [1.0, math.nan]),
                              r"TabulatedSpectrum density \[m\^2 s/rad\] contains NaN"),
    "TabulatedSpectrum inf omega": (lambda: lol.TabulatedSpectrum([0.3, math.inf], [1.0, 1.0]),
                                    r"TabulatedSpectrum omega \[rad/s\] contains NaN or infinite"),
    "TabulatedSpectrum lengths": (lambda: lol.TabulatedSpectrum([0.3, 0.5, 0.7], [1.0, 1.0]),
                                  r"TabulatedSpectrum density must have one value per frequency \(3\)"),
    "TabulatedSpectrum one point": (lambda: lol.TabulatedSpectrum([0.3], [1.0]), r"at least two frequencies"),
    "TabulatedSpectrum zero": (lambda: lol.TabulatedSpectrum([0.3, 0.5], [0.0, 0.0]), r"density is zero everywhere"),
    "TabulatedSpectrum 2-D": (lambda: lol.TabulatedSpectrum(np.ones((2, 2)), np.ones((2, 2))), r"one-dimensional"),
    "TabulatedSpectrum peak at 0": (lambda: lol.TabulatedSpectrum([0.0, 0.5], [1.0, 0.5]), r"largest at omega = 0"),
    "TabulatedSpectrum omega < 0": (lambda: lol.TabulatedSpectrum([-0.1, 0.5], [1.0, 1.0]), r"omega must be >= 0"),
    "moment order 3": (lambda: lol.Jonswap(4.0, 10.0).moment(3), r"moment's order n must be 0, 1 or 2"),
    "quantile above m0": (lambda: lol.Jonswap(4.0, 10.0).quantile(2.0),
                          r"energy must lie between 0 and the spectrum's m0"),
    "quantile nan": (lambda: lol.PiersonMoskowitz(4.0, 10.0).quantile([0.5, math.nan]), r"energy must lie between"),
    "RegularWave amplitude -1": (lambda: lol.RegularWave(-1.0, 0.5), r"RegularWave amplitude \[m\] must be >= 0"),
    "RegularWave omega 0": (lambda: lol.RegularWave(1.0, 0.0), r"RegularWave omega \[rad/s\] must be positive"),
    "RegularWave heading degrees": (lambda: lol.RegularWave(1.0, 0.5, heading=90.0),
                                    r"RegularWave heading is in radians .* math.radians\(90\)"),
    "RegularWave phase nan": (lambda: lol.RegularWave(1.0, 0.5, phase=math.nan), r"RegularWave phase \[rad\] must be"),
    "RegularWave ramp -1": (lambda: lol.RegularWave(1.0, 0.5, ramp=-1.0),
                            r"RegularWave ramp \[s\] \(0 for none\) must"),
    "RegularWave ramp_start inf": (lambda: lol.RegularWave(1.0, 0.5, ramp_start=math.inf),
                                   r"RegularWave ramp_start \[s\] must be finite"),
    "RegularWave depth 0": (lambda: lol.RegularWave(1.0, 0.5, depth=0.0), r"depth \[m\] \(None for deep water\) must"),
    "RegularWave gravity 0": (lambda: lol.RegularWave(1.0, 0.5, gravity=0.0), r"RegularWave gravity \[m/s\^2\] must"),
    "IrregularWave spectrum": (lambda: lol.IrregularWave((4.0, 10.0)), r"IrregularWave spectrum must be a Jonswap"),
    "IrregularWave seed -1": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), seed=-1),
                              r"IrregularWave seed must be >= 0"),
    "IrregularWave seed 1.5": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), seed=1.5),
                               r"IrregularWave seed must be a whole number"),
    "IrregularWave n_components 0": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), n_components=0),
                                     r"IrregularWave n_components must be >= 1"),
    "IrregularWave n_components 2.5": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), n_components=2.5),
                                       r"IrregularWave n_components must be a whole number"),
    "IrregularWave heading degrees": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), heading=-180.0),
                                      r"IrregularWave heading is in radians"),
    "IrregularWave omega_range one": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), omega_range=0.5),
                                      r"IrregularWave omega_range must be two frequencies"),
    "IrregularWave omega_range reversed": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), omega_range=(2.0, 0.5)),
                                           r"omega_max must be above omega_min = 2 rad/s"),
    "IrregularWave omega_range empty": (lambda: lol.IrregularWave(lol.TabulatedSpectrum([0.3, 0.5], [1.0, 1.0]),
                                                                  omega_range=(1.0, 2.0)),
                                        r"omega_range \[1, 2\] rad/s holds none of the spectrum's energy"),
    "energy_outside negative": (lambda: lol.Jonswap(4.0, 10.0).energy_outside(-1.0, 2.0),
                                r"omega_min \[rad/s\] must be >= 0"),
    "energy_outside nan": (lambda: lol.PiersonMoskowitz(4.0, 10.0).energy_outside(0.2, math.nan),
                           r"omega_max must be above omega_min"),
    "warn_outside threshold": (lambda: lol.Jonswap(4.0, 10.0).warn_outside(0.2, 2.0, threshold=-0.1),
                               r"threshold must be >= 0"),
    "elevation t nan": (lambda: lol.RegularWave(1.0, 0.5).elevation([0.0, math.nan]), r"t \[s\] contains NaN"),
    "elevation x text": (lambda: lol.RegularWave(1.0, 0.5).elevation(0.0, x="a"), r"x \[m\] must be numeric"),
    "wave_number omega 0": (lambda: lol.wave_number([0.5, 0.0]), r"omega must be positive and finite \[rad/s\]"),
    "wave_number depth -5": (lambda: lol.wave_number(0.5, depth=-5.0), r"depth \[m\] \(None for deep water\) must"),
}


test_every_bad_wave_argument_names_itself = each_call_refused(WAVE_CASES)


# wind and the hull's cross-flow drag (lossofload.wind, lossofload.model.drag)
def _demo():
    """The dissertation's lift with the ship's COG 11 m above its hull origin (the
    waterline of its linear hydrostatics at the COG's static height 0)."""
    import cases

    return cases.dissertation_lift().replace(ship=lol.RigidBody(cases.SHIP_MASS, cases.SHIP_INERTIA,
                                                                cog=(70.0, 0.0, 11.0)))


C = (70.0, 0.0, 25.0)  # a windage centre, hull coordinates
WIND_CASES = {
    "Wind speed -1": (lambda: lol.Wind(-1.0, 0.0, 100.0, C), r"Wind speed must be >= 0"),
    "Wind direction nan": (lambda: lol.Wind(10.0, math.nan, 100.0, C), r"Wind direction must be finite"),
    "Wind area text": (lambda: lol.Wind(10.0, 0.0, "big", C), r"Wind area must be a number"),
    "Wind centre 2 values": (lambda: lol.Wind(10.0, 0.0, 100.0, (1.0, 2.0)), r"Wind centre"),
    "Wind gust unknown": (lambda: lol.Wind(10.0, 0.0, 100.0, C, gust="kaimal"), r"gust must be None .* 'npd' or 'api'"),
    "Wind gust without seed": (lambda: lol.Wind(10.0, 0.0, 100.0, C, gust="npd"), r"needs a seed"),
    "Wind seed without gust": (lambda: lol.Wind(10.0, 0.0, 100.0, C, seed=3), r"seed is given without a gust"),
    "Wind seed negative": (lambda: lol.Wind(10.0, 0.0, 100.0, C, gust="api", seed=-1), r"Wind seed must be >= 0"),
    "Wind profile unknown": (lambda: lol.Wind(10.0, 0.0, 100.0, C, profile="log"), r"profile must be 'npd'"),
    "Wind centre under water": (lambda: lol.simulate(_demo(), None, 1.0, 0.01,
                                                     wind=lol.Wind(10.0, 0.0, 100.0, (70.0, 0.0, 9.0))),
                                r"height above the sea must be > 0 m.*the Wind centre"),
    "wind not a Wind": (lambda: lol.simulate(_demo(), None, 1.0, 0.01, wind=12.0), r"wind must be a lol.Wind"),
    "CrossFlowDrag coefficient -1": (lambda: lol.CrossFlowDrag(-1.0, length=100.0),
                                     r"CrossFlowDrag coefficient must be >= 0"),
    "CrossFlowDrag length 0": (lambda: lol.CrossFlowDrag(1.0, length=0.0), r"CrossFlowDrag length must be positive"),
    "CrossFlowDrag strips 0": (lambda: lol.CrossFlowDrag(1.0, length=100.0, strips=0),
                               r"CrossFlowDrag strips must be >= 1"),
    "drag not a CrossFlowDrag": (lambda: _demo().replace(drag="quadratic"), r"drag must be a CrossFlowDrag"),
    "CrossFlowDrag without draught": (lambda: _demo().replace(drag=lol.CrossFlowDrag(1.0, length=100.0)),
                                      r"CrossFlowDrag needs draught= with hydrostatics other than a HydrostaticTable"),
}

test_every_bad_wind_argument_names_itself = each_call_refused(WIND_CASES)
