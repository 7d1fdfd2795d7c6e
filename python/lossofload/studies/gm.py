"""Direct assessment of the required stability (Fig. 4.8): the capsizing threshold in
KG and GM (`gm_threshold`), and the GM of a lift at its static start.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import xarray as xr

from .._validate import as_float, delay_times, finite_scalar, finite_values
from ..model.lift import TandemLift
from ..results import describe
from .sweep import part_results, sweep_delay


def _static_loads(lift: TandemLift):
    """Crane-tip loads of the static start (hull coordinates, N down) and its heel, trim."""
    roll, pitch, _ = lift.static_state().ship_attitude()
    loads = [(lift.ship.cog + tip, t) for tip, t in zip(lift.crane_tips, lift.static_rope_tensions)]
    return loads, roll, pitch


def _linear_twin(lift: TandemLift) -> TandemLift:
    from ..model.linear import LinearHydrostatics

    loads, heel, trim = _static_loads(lift)
    lin = LinearHydrostatics.from_hull(lift.hydrostatics, lift.ship.mass, lift.ship.cog, loads, heel=heel, trim=trim)
    return lift.replace(hydrostatics=lin)


def gm_threshold(make_lift, kgs: Sequence[float] | np.ndarray, delays: Sequence[float] | np.ndarray, duration: float,
                 dt: float, *,
                 tolerance: float = 0.01, linear: bool = True, **sweep_kw) -> xr.Dataset:
    """Direct assessment of the required stability (Fig. 4.8).

    ``make_lift(kg)`` returns the TandemLift of the loading condition with the ship's
    COG at height ``kg`` [m] (hull coordinates) and hydrostatics from a
    :class:`~lossofload.HydrostaticTable`. For each KG of ``kgs`` the worst phi_max
    over ``delays`` is found (branched sweep), with GM from the hull's stiffness at the
    static start; then the capsizing threshold is bracketed between the highest
    non-capsizing and the lowest capsizing KG of the scan and bisected to
    ``tolerance`` [m] in KG: ``gm_cap`` is the GM there. With ``linear`` the same
    loading condition with its linearised hydrostatics (``LinearHydrostatics.from_hull``)
    is swept beside it: it shows no jump. The result is on dimension ``gm``, with
    ``kg`` as a coordinate beside it. ``sweep_kw`` go to :func:`~.sweep.sweep_delay`
    (e.g. ``first_failure`` [s]: the load on both ropes until then, the delays after it).
    """
    kgs = np.sort(finite_values("kgs", kgs))
    tolerance = finite_scalar("tolerance", tolerance, positive=True)
    delays, duration, dt = delay_times(delays), as_float("duration", duration), as_float("dt", dt)

    def outcome(kg, lin=False):
        lift = make_lift(float(kg))
        if lin:
            lift = _linear_twin(lift)
        sw = sweep_delay(lift, delays, duration, dt, **part_results(sweep_kw, f"{'linear-' if lin else ''}kg{kg!r}"))
        return float(sw.roll_max.max()), bool(sw.capsized.any()), lift.metacentric_height(), lift

    rows = [outcome(k) for k in kgs]
    roll = np.array([r[0] for r in rows])
    capsized = np.array([r[1] for r in rows])
    gm = np.array([r[2] for r in rows])
    data = {"roll_max": ("kg", roll, {"description": "worst phi_max over the delays"}),
            "capsized": ("kg", capsized), "gm": ("kg", gm)}
    if linear:
        lin_rows = [outcome(k, lin=True) for k in kgs]
        data["roll_max_linear"] = ("kg", np.array([r[0] for r in lin_rows]),
                                   {"description": "the same with linearised hydrostatics"})
        data["capsized_linear"] = ("kg", np.array([r[1] for r in lin_rows]))
    attrs: dict[str, Any] = {"tolerance": tolerance, "kg_cap": np.nan, "gm_cap": np.nan, "dt": dt,
                             "duration": duration}
    safe = np.flatnonzero(~capsized)
    bad = np.flatnonzero(capsized)
    if safe.size and bad.size and bad.min() == safe.max() + 1:
        lo, hi = kgs[safe.max()], kgs[bad.min()]
        while hi - lo > tolerance:
            mid = 0.5 * (lo + hi)
            if outcome(mid)[1]:
                hi = mid
            else:
                lo = mid
        kg_cap = 0.5 * (lo + hi)
        attrs.update(kg_cap=kg_cap, gm_cap=make_lift(kg_cap).metacentric_height(), kg_bracket=np.array([lo, hi]))
    elif safe.size and bad.size:
        attrs["note"] = "capsizing is not monotonic in KG over the scan: no single threshold"
    ds = xr.Dataset(data, coords={"kg": ("kg", kgs, {"description": "height of the ship COG"})},
                    attrs=attrs)
    # on dimension gm (GM with the load at the tips), KG beside it
    return describe(ds.set_coords("gm").swap_dims(kg="gm"))
