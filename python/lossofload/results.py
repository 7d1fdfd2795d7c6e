"""One table of CF attributes (``long_name``, ``units``) for every data variable and
coordinate of the Datasets the package returns, and :func:`describe`, which applies it
(after Capytaine's ``io/xarray.py`` ``VARIABLES_ATTRIBUTES``); and what is computed
from a result rather than by a run: the ship's energy split (:func:`energy_split`,
drawn by ``lossofload.plot.plot_energies``).

Units are UDUNITS strings that ``pint`` and ``cf_units`` both parse ("1": dimensionless,
flags and probabilities included). A variable whose elements carry different units
(generalized coordinates, a wrench, a matrix of added masses) has no ``units`` entry:
its ``long_name`` says which unit each element has. Label coordinates (strings) have
none either. Conventions of signs and axes: docs/conventions.md.

The table is the one home of a variable's units: the functions that make the Datasets
write none inline (a ``description`` says what a variable means where it is made), and
:func:`describe` gives each its ``long_name`` and ``units``.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["VARIABLES", "describe", "energy_split"]

_Q = "unit quaternion [w, x, y, z] of the rotation from {} axes to earth axes"

#: name -> {"long_name": ..., "units": ...} ("units" absent: mixed units or a label)
VARIABLES: dict[str, dict[str, str]] = {
    # ------------------------------------------------ simulate, simulate_many (model/simulation.py)
    "time": {"long_name": "time since the first rope failure", "units": "s"},
    "ship_position": {"long_name": "position of the ship COG, earth axes", "units": "m"},
    "ship_quaternion": {"long_name": _Q.format("ship"), "units": "1"},
    "ship_attitude": {"long_name": "Tait-Bryan angles of the ship (roll, pitch, yaw)", "units": "rad"},
    "ship_velocity": {"long_name": "velocity of the ship COG, earth axes", "units": "m/s"},
    "ship_angular_velocity": {"long_name": "angular velocity of the ship, ship axes", "units": "rad/s"},
    "load_position": {"long_name": "position of the load COG, earth axes", "units": "m"},
    "load_quaternion": {"long_name": _Q.format("load"), "units": "1"},
    "load_attitude": {"long_name": "Tait-Bryan angles of the load (roll, pitch, yaw)", "units": "rad"},
    "load_velocity": {"long_name": "velocity of the load COG, earth axes", "units": "m/s"},
    "load_angular_velocity": {"long_name": "angular velocity of the load, load axes", "units": "rad/s"},
    "rope_angles": {"long_name": "angles alpha, beta of the remaining rope", "units": "rad"},
    "rope_angle_rates": {"long_name": "rates of the rope angles alpha, beta", "units": "rad/s"},
    # mixed: positions in m, angles in rad (one coordinate each)
    "generalized_coordinates": {"long_name": "generalized coordinates (m for positions, rad for angles)"},
    # mixed: m/s for positions, rad/s for angles
    "generalized_coordinate_rates": {"long_name": "rates of the generalized coordinates "
                                                  "(m/s for positions, rad/s for angles)"},
    "rope_tension": {"long_name": "tension in the remaining rope", "units": "N"},
    "rope_tensions": {"long_name": "tension in each rope (first, remaining)", "units": "N"},
    "rope_stretch": {"long_name": "stretch of each elastic rope (negative: slack)", "units": "m"},
    "rope_slack": {"long_name": "the rope carries nothing (1) or pulls (0)", "units": "1"},
    "tip_deflection": {"long_name": "deflection of each crane tip, ship axes", "units": "m"},
    "strain_energy": {"long_name": "strain energy of the remaining elastic rope and its crane tip", "units": "J"},
    "rope": {"long_name": "crane rope (first to fail, remaining)"},
    "phase": {"long_name": "phase of the loss of load (0: coupled, 1: free)", "units": "1"},
    "kinetic_energy_ship": {"long_name": "kinetic energy of the ship", "units": "J"},
    "potential_energy_ship": {"long_name": "potential energy of the ship (gravity and hydrostatics)", "units": "J"},
    "kinetic_energy_load": {"long_name": "kinetic energy of the load", "units": "J"},
    "potential_energy_load": {"long_name": "potential energy of the load (gravity)", "units": "J"},
    "total_energy": {"long_name": "total energy of ship and load", "units": "J"},
    # mixed: the internal states of whatever force models the ship has (radiation)
    "force_model_states": {"long_name": "internal states of the ship's force models (mixed units)"},
    "radiation_work": {"long_name": "work done on the ship by the radiation memory force", "units": "J"},
    "viscous_work": {"long_name": "work done on the ship by the viscous roll damping", "units": "J"},
    "wave_work": {"long_name": "work done on the ship by the wave excitation", "units": "J"},
    "drag_work": {"long_name": "work done on the ship by the hull's cross-flow drag", "units": "J"},
    "wind_work": {"long_name": "work done on the ship by the wind", "units": "J"},
    "wave_elevation": {"long_name": "incident wave elevation at the wave frame's origin", "units": "m"},
    "radiation_stored_energy": {"long_name": "energy held in the radiation states (storage function)", "units": "J"},
    "energy_budget": {"long_name": "total energy minus the work of the non-conservative ship forces",
                      "units": "J"},
    "axis": {"long_name": "Cartesian axis"},
    "angle": {"long_name": "Tait-Bryan angle"},
    "quaternion_component": {"long_name": "quaternion component"},
    "rope_angle": {"long_name": "rope angle"},
    "coordinate": {"long_name": "generalized coordinate"},
    # ------------------------------------------------ studies/
    "delay": {"long_name": "delay of the second rope failure after the first", "units": "s"},
    "roll_at_delay": {"long_name": "ship roll at the second rope failure", "units": "rad"},
    "roll_max": {"long_name": "largest ship roll away from the load side (phi_max)", "units": "rad"},
    "time_of_roll_max": {"long_name": "time of the largest roll", "units": "s"},
    "failed": {"long_name": "the remaining rope failed within the run", "units": "1"},
    "rope_tension_at_delay": {"long_name": "tension in the remaining rope just before the second failure",
                              "units": "N"},
    "capsized": {"long_name": "the ship capsized", "units": "1"},
    "peak_rope_tension": {"long_name": "peak tension in the remaining rope", "units": "N"},
    "end_time": {"long_name": "end time of the run", "units": "s"},
    "failure_time": {"long_name": "time of the second rope failure (at the delay, or by tension)", "units": "s"},
    "breaking_load": {"long_name": "breaking load of the remaining rope", "units": "N"},
    "sample": {"long_name": "Monte Carlo sample number", "units": "1"},
    "roll_level": {"long_name": "roll level for the exceedance probability", "units": "rad"},
    "exceedance": {"long_name": "probability that phi_max exceeds the roll level", "units": "1"},
    "exceedance_lower": {"long_name": "lower confidence bound of the exceedance probability", "units": "1"},
    "exceedance_upper": {"long_name": "upper confidence bound of the exceedance probability", "units": "1"},
    "capsize_probability": {"long_name": "probability of capsizing", "units": "1"},
    "capsize_probability_lower": {"long_name": "lower confidence bound of the capsize probability", "units": "1"},
    "capsize_probability_upper": {"long_name": "upper confidence bound of the capsize probability", "units": "1"},
    "n_no_second_failure": {"long_name": "number of samples whose delay is at or after the end of the run",
                            "units": "1"},
    "hook_length": {"long_name": "suspended length of the rope (crane tip to load eye)", "units": "m"},
    "yaw": {"long_name": "load yaw e0 of the lifting configuration", "units": "rad"},
    "configuration": {"long_name": "lifting configuration"},
    "coupled_roll": {"long_name": "ship roll of the coupled phase (second rope intact)", "units": "rad"},
    "delay_of_roll_max": {"long_name": "delay of the largest roll over the delays", "units": "s"},
    "kg": {"long_name": "height of the ship COG above the keel (KG)", "units": "m"},
    "gm": {"long_name": "transverse metacentric height with the load at the crane tips (GM)", "units": "m"},
    "roll_max_linear": {"long_name": "largest ship roll (phi_max) with linearised hydrostatics", "units": "rad"},
    "capsized_linear": {"long_name": "the ship capsized with linearised hydrostatics", "units": "1"},
    # ------------------------------------------------ stability/criteria.py (CriteriaReport.to_dataset)
    "criterion": {"long_name": "stability criterion"},
    # mixed: rad for heel and roll criteria, 1 for area ratios (see "kind")
    "value": {"long_name": "value compared with the criterion (rad for angles, 1 for area ratios)"},
    "required": {"long_name": "limit of the criterion (rad for angles, 1 for area ratios)"},
    "margin": {"long_name": "margin to the limit, >= 0 passes (rad for angles, 1 for area ratios)"},
    "passed": {"long_name": "the criterion is met (NaN: not evaluated)", "units": "1"},
    "kind": {"long_name": "kind of criterion"},
    "waters": {"long_name": "sheltered or exposed waters"},
    "tandem": {"long_name": "area ratio with the tandem adjustment", "units": "1"},
    # ------------------------------------------------ hydrostatics/ (righting_lever, HydrostaticTable)
    "heel": {"long_name": "heel angle", "units": "rad"},
    "trim": {"long_name": "trim angle", "units": "rad"},
    "z": {"long_name": "height of the hull reference point above calm water", "units": "m"},
    "z_cog": {"long_name": "height of the ship COG above calm water", "units": "m"},
    "righting_lever": {"long_name": "net righting lever about the common COG", "units": "m"},
    "opening_height": {"long_name": "height of the opening above calm water", "units": "m"},
    "component": {"long_name": "wrench component"},
    # mixed: N for fz, N m for mx and my
    "wrench": {"long_name": "still-water wrench about the hull reference point (N for fz, N m for mx, my)"},
    # mixed: the wrench's units per m and per rad
    "hermite": {"long_name": "node derivatives of the wrench spline (SI units per m and per rad)"},
    # also energy_split's ship potential energy (above its minimum over the run)
    "potential": {"long_name": "potential energy", "units": "J"},
    # mixed: J per m and per rad
    "potential_hermite": {"long_name": "node derivatives of the potential spline (J per m and per rad)"},
    "d_z": {"long_name": "order of the derivative in z", "units": "1"},
    "d_heel": {"long_name": "order of the derivative in heel", "units": "1"},
    "d_trim": {"long_name": "order of the derivative in trim", "units": "1"},
    # ------------------------------------------------ radiation/ (HydroData.to_dataset, Capytaine's layout)
    "omega": {"long_name": "angular frequency", "units": "rad/s"},
    # mixed: kg, kg m, kg m^2 by the element's pair of DOFs
    "added_mass": {"long_name": "added mass (kg, kg m or kg m^2 by the pair of DOFs)"},
    # mixed: N s/m, N s, N m s by the pair of DOFs
    "radiation_damping": {"long_name": "radiation damping (N s/m, N s or N m s by the pair of DOFs)"},
    # mixed: N/m for forces, N m/m for moments, per unit wave amplitude
    "excitation_force": {"long_name": "first-order wave excitation per unit amplitude (N/m or N m/m by the DOF), "
                                      "Capytaine's Re(F e^{-i omega t})"},
    "wave_direction": {"long_name": "direction the waves travel to", "units": "rad"},
    "influenced_dof": {"long_name": "influenced degree of freedom"},
    "radiating_dof": {"long_name": "radiating degree of freedom"},
    "rho": {"long_name": "water density", "units": "kg/m^3"},
    "g": {"long_name": "gravitational acceleration", "units": "m/s^2"},
    "water_depth": {"long_name": "water depth", "units": "m"},
    "rotation_center": {"long_name": "reference point of the rotational DOFs", "units": "m"},
    "space_coordinate": {"long_name": "Cartesian axis"},
    # ------------------------------------------------ waves/rao.py (rao)
    # mixed: m/m for surge, sway, heave, rad/m for roll, pitch, yaw (dof_units)
    "rao": {"long_name": "response amplitude operator of the ship COG, complex (m/m for translations, rad/m "
                         "for angles)"},
    "rao_amplitude": {"long_name": "amplitude of the response amplitude operator (m/m for translations, rad/m "
                                   "for angles)"},
    "rao_phase": {"long_name": "phase lead of the motion over the wave elevation at the wave frame's origin",
                  "units": "rad"},
    "heading": {"long_name": "wave heading, the direction the waves travel to", "units": "rad"},
    "dof": {"long_name": "degree of freedom of the ship COG"},
    "dof_units": {"long_name": "units of the degree of freedom's response per metre of wave amplitude"},
    # ------------------------------------------------ fleet/ (run_fleet, assess)
    "ship": {"long_name": "fleet member"},
    "lpp": {"long_name": "length between perpendiculars", "units": "m"},
    "beam": {"long_name": "moulded beam of the hull", "units": "m"},
    "depth": {"long_name": "moulded depth of the hull", "units": "m"},
    "draught": {"long_name": "design draught (the ship with its load floats level there)", "units": "m"},
    "bilge_radius": {"long_name": "bilge radius of the midship section", "units": "m"},
    "block_coefficient": {"long_name": "block coefficient of the displacement on Lpp, beam and draught",
                          "units": "1"},
    "pontoon": {"long_name": "stability pontoon (empty: none)"},
    "displacement": {"long_name": "displacement of the ship with its load", "units": "kg"},
    "load_mass": {"long_name": "mass of the tandem load", "units": "kg"},
    "area_ratio": {"long_name": "IMO area ratio A2/A1 of the loading condition", "units": "1"},
    "area_ratio_tandem": {"long_name": "area ratio A2/A1 with the tandem adjustment (A1 from phi_start)",
                          "units": "1"},
    "phi1": {"long_name": "equilibrium heel before the loss", "units": "rad"},
    "phi2": {"long_name": "equilibrium heel after the loss", "units": "rad"},
    "phi_f": {"long_name": "downflooding angle after the loss", "units": "rad"},
    "phi_v": {"long_name": "angle of vanishing stability after the loss", "units": "rad"},
    "phi_c": {"long_name": "static heel with the whole load on the remaining crane tip", "units": "rad"},
    "phi_x": {"long_name": "extreme of the swing after the first failure, 2 phi_c - phi1", "units": "rad"},
    "roll_lever_arm": {"long_name": "largest roll after the loss by the lever-arm curve alone, from phi1",
                       "units": "rad"},
    "roll_lever_arm_tandem": {"long_name": "largest roll after the loss by the lever-arm curve alone, from "
                                           "phi_start", "units": "rad"},
    "roll_allowed": {"long_name": "allowed dynamic roll min(phi_f - 3 deg, phi_v - 7 deg) (DNV GL)",
                     "units": "rad"},
    "roll_period": {"long_name": "roll period of the swing after the first failure, the delays' span",
                    "units": "s"},
    "roll_damping": {"long_name": "Ikeda's equivalent linear roll damping d44 (NaN: none)", "units": "N m s/rad"},
    "energy_kinetic": {"long_name": "ship's kinetic energy at phi_max / its energy at the second failure",
                       "units": "1"},
    "energy_potential": {"long_name": "ship's potential energy at phi_max / its energy at the second failure",
                         "units": "1"},
    "energy_radiation_dissipated": {"long_name": "energy taken by radiation up to phi_max / the ship's energy at "
                                                 "the second failure", "units": "1"},
    "energy_viscous_dissipated": {"long_name": "energy taken by viscous roll damping up to phi_max / the ship's "
                                               "energy at the second failure", "units": "1"},
    "passed_area_ratio": {"long_name": "the IMO area-ratio criterion (sheltered waters) is met", "units": "1"},
    "passed_dynamic_roll": {"long_name": "phi_max is within the allowed dynamic roll (DNV GL, sheltered)",
                            "units": "1"},
    "bem_time": {"long_name": "wall time of the ship's BEM solve (0: data given or cached)", "units": "s"},
    "sweep_time": {"long_name": "wall time of the ship's delay sweep", "units": "s"},
    "evaluate_time": {"long_name": "wall time of the ship's chain after the BEM (fit, condition, Ikeda, sweep, "
                                   "energy run)", "units": "s"},
    "n_delays": {"long_name": "number of delays of the sweep", "units": "1"},
    "from_store": {"long_name": "the ship's result was read from the fleet store", "units": "1"},
    # ------------------------------------------------ energy_split (below)
    "kinetic": {"long_name": "kinetic energy of the ship", "units": "J"},
    "radiation_dissipated": {"long_name": "energy taken out of the ship by radiation", "units": "J"},
    "viscous_dissipated": {"long_name": "energy taken out of the ship by viscous roll damping", "units": "J"},
    "radiation_stored": {"long_name": "energy held in the radiation states, relative to the reference time",
                         "units": "J"},
}


def describe(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with ``long_name`` and ``units`` from :data:`VARIABLES` on every variable
    and coordinate it names (a shallow copy; the data are not copied).

    The table wins: a ``units`` attribute it disagrees with is replaced, and removed
    where the table gives none (mixed units or a label: the ``long_name`` says which).
    A different existing ``long_name`` is kept as ``description`` unless there is one.
    Other attributes (description, flag_values, ...) and unknown names are left alone."""
    out = ds.copy(deep=False)
    for name, var in out.variables.items():
        entry = VARIABLES.get(str(name))
        if entry is None:
            continue
        attrs = var.attrs
        old = attrs.get("long_name")
        if old is not None and old != entry["long_name"]:
            attrs.setdefault("description", old)
        attrs["long_name"] = entry["long_name"]
        if "units" in entry:
            attrs["units"] = entry["units"]
        else:
            attrs.pop("units", None)
    return out


def energy_split(res: xr.Dataset) -> xr.Dataset:
    """The ship's energy relative to its value at the second failure (or the start):
    kinetic, potential, and what radiation and viscous damping took out (Fig. 4.6). With
    the stored radiation energy (``simulate(..., save_states=True)`` of a model with its
    storage function) the radiation's part splits into what its states hold
    (``radiation_stored``) and what has been radiated away for good."""
    td = res.attrs.get("delay", np.nan)
    i0 = int(np.searchsorted(res.time.values, td)) if np.isfinite(td) else 0
    i0 = min(i0, res.sizes["time"] - 1)
    ke = res.kinetic_energy_ship
    pe = res.potential_energy_ship - float(res.potential_energy_ship.min())
    out = {"kinetic": ke, "potential": pe}
    for name in ("radiation_work", "viscous_work"):
        if name in res:
            out[name.replace("_work", "_dissipated")] = -(res[name] - float(res[name][i0]))
    if "radiation_stored_energy" in res and "radiation_dissipated" in out:
        stored = res.radiation_stored_energy - float(res.radiation_stored_energy[i0])
        out["radiation_stored"] = stored
        out["radiation_dissipated"] = out["radiation_dissipated"] - stored
    ds = xr.Dataset(out)
    total0 = float(ke[i0] + pe[i0])
    return describe(ds.assign_attrs(reference_time=float(res.time[i0]), reference_energy=total0,
                                    description="ship energies [J]; potential relative to its minimum over the run"))
