"""CF attributes on the returned Datasets (lossofload.results): every data variable and
coordinate of each public function's Dataset is in the one table VARIABLES, has its
long_name, and, unless it has mixed units or is a label, a units string that pint parses;
no function writes units inline that the table contradicts."""
import contextlib
import importlib
import math
import pkgutil
import sys

import lossofload as lol
import numpy as np
import pytest
import scipy.stats
from conftest import make_lift
from lossofload.hydrostatics.hull import Hull
from lossofload.plot.results import energy_split
from lossofload.radiation.fit import fit_radiation
from lossofload.results import VARIABLES, describe
from lossofload.stability.criteria import loss_of_load

#: no units on purpose: mixed units (the long_name says which) or labels
UNITLESS = {"generalized_coordinates", "generalized_coordinate_rates", "force_model_states", "wrench", "hermite",
            "potential_hermite", "added_mass", "radiation_damping", "value", "required", "margin",
            "axis", "angle", "quaternion_component", "rope_angle", "coordinate", "configuration", "criterion",
            "kind", "waters", "component", "influenced_dof", "radiating_dof", "space_coordinate", "rope"}
#: units written inline that the table contradicts, as the datasets are made (describe replaces them)
INLINE_DISAGREEMENTS: list[str] = []


@contextlib.contextmanager
def _inline_units_recorded():
    """Every module's ``describe``, wrapped to record in INLINE_DISAGREEMENTS a ``units``
    attribute that a function wrote and that VARIABLES contradicts (describe() would
    replace it without a word, hiding a second home of the variable's units)."""
    for info in pkgutil.walk_packages(lol.__path__, "lossofload."):
        importlib.import_module(info.name)

    def checked(ds):
        for name, var in ds.variables.items():
            entry = VARIABLES.get(str(name))
            if entry is not None and "units" in var.attrs and var.attrs["units"] != entry.get("units"):
                INLINE_DISAGREEMENTS.append(f"{name}: units {var.attrs['units']!r} written inline, table "
                                            f"{entry.get('units')!r}")
        return describe(ds)

    with pytest.MonkeyPatch.context() as patch:
        for module in list(sys.modules.values()):
            if getattr(module, "__name__", "").startswith("lossofload") and \
                    getattr(module, "describe", None) is describe:
                patch.setattr(module, "describe", checked)
        yield


def _radiation_lift(cylinder, storage=False):
    """The floating cylinder of Section 2.5.5 as the ship, with radiation and viscous
    damping (works and force model states in the result; with its storage function, the
    stored energy)."""
    model = fit_radiation(cylinder, order=6)
    if storage:
        model.storage_function()
    mass, g = 242.0, 9.81
    ship = lol.RigidBody(mass, np.diag([10.0, 10.0, 5.0]), cog=model.reference_point)
    load = lol.RigidBody(1e-6, 1e-6 * np.eye(3))
    hydro = lol.LinearHydrostatics(np.diag([1000.0 * g * math.pi * 0.35**2, 1e4, 1e4]), buoyancy=mass * g, z_ref=0.0)
    return lol.TandemLift(ship, load, crane_tips=[[0.1, 0, 1.0], [-0.1, 0, 1.0]],
                          eyes=[[0.1, 0, 0.01], [-0.1, 0, 0.01]], hook_length=0.5, hydrostatics=hydro,
                          gravity=g, radiation=model, damping=lol.RollDamping(10.0))


def _gm_make_lift():
    length, beam, depth, draught, rho = 60.0, 12.0, 8.0, 3.0, 1025.0
    hull = Hull.box(length, beam, depth, reference_point=(length / 2, 0.0, 5.0), divisions=2)
    table = lol.HydrostaticTable.from_hull(hull, z=(-7.0, 11.0, 19), n_heel=36, trim=(-0.1, 0.1, 5))
    m_total = rho * length * beam * draught
    m_load, ms = 0.05 * m_total, 0.95 * m_total
    y_g = -m_load * 5.0 / ms

    def make(kg):
        ship = lol.RigidBody(ms, ms * np.diag([5.0, 15.0, 15.0]) ** 2, cog=(length / 2, y_g, kg))
        load = lol.RigidBody(m_load, m_load * np.eye(3))
        tips = np.array([[3.0, 5.0 - y_g, 18.0 - kg], [-3.0, 5.0 - y_g, 18.0 - kg]])
        return lol.TandemLift(ship, load, tips, [[3, 0, 1], [-3, 0, 1]], 4.0, hydrostatics=table,
                              gravity=table.g, damping=lol.RollDamping(1e7))
    return table, make


@pytest.fixture(scope="module")
def datasets(cylinder):
    with _inline_units_recorded():
        return _datasets(cylinder)


def _datasets(cylinder):
    lift = make_lift()
    rad = lol.simulate(_radiation_lift(cylinder), delay=0.0, duration=0.5, dt=0.01, save_states=True)
    stored = lol.simulate(_radiation_lift(cylinder, storage=True), delay=0.0, duration=0.5, dt=0.01, save_states=True)
    box = Hull.box(100.0, 20.0, 10.0)
    m_load = 0.05 * 1025.0 * 100 * 20 * 4
    loads = [((50.0, 10.0, 25.0), m_load * 9.81 / 2), ((50.0, 14.0, 25.0), m_load * 9.81 / 2)]
    report = loss_of_load(box, 1025.0 * 100 * 20 * 4 - m_load, (50.0, -0.5, 6.0), loads,
                          remaining_tip=(50.0, 14.0, 25.0), openings=[(50.0, -8.0, 10.0)], rho=1025.0, g=9.81)
    table, make = _gm_make_lift()
    out = {
        "simulate": lol.simulate(lift, 0.2, 0.4, 0.02),
        "simulate (radiation, damping, save_states)": rad,
        "energy_split": energy_split(rad),
        "simulate (radiation with its storage function)": stored,
        "energy_split (stored energy)": energy_split(stored),
        "simulate_many": lol.simulate_many(lift, [0.0, 0.2], 0.4, 0.02),
        "sweep_delay": lol.sweep_delay(lift, [0.0, 0.2], 0.4, 0.02),
        "monte_carlo": lol.monte_carlo(lift, scipy.stats.uniform(0.0, 0.4), 3, 1, 0.4, 0.02),
        "monte_carlo (inputs)": lol.monte_carlo(lift, scipy.stats.uniform(0.0, 0.4), 2, 1, 0.4, 0.02,
                                                inputs={"hook_length": scipy.stats.uniform(14.0, 1.0),
                                                        "yaw": scipy.stats.uniform(1.5, 0.1)}),
        "compare_configurations": lol.compare_configurations(lift, [14.89, 12.0], [1.57, 1.6], [0.0, 0.2], 0.4, 0.02),
        "sweep_configurations": lol.sweep_configurations(lift, [14.89], [1.57, 1.6], [0.0], 0.4, 0.02),
        "gm_threshold": lol.gm_threshold(make, [5.0], [0.0], 0.2, 0.02),
        "criteria": report.to_dataset(),
        "righting_lever": report.h2,
        "HydrostaticTable.to_dataset": table.to_dataset(),
        "HydroData.to_dataset": cylinder.to_dataset(),
    }
    return out


@pytest.mark.slow
def test_every_variable_and_coordinate_is_described(datasets):
    try:
        import pint
        ureg = pint.UnitRegistry()
    except ImportError:
        ureg = None
    missing, wrong = [], []
    for where, ds in datasets.items():
        for name, var in ds.variables.items():
            entry = VARIABLES.get(name)
            if entry is None:
                missing.append(f"{where}: {name}")
                continue
            if var.attrs.get("long_name") != entry["long_name"]:
                wrong.append(f"{where}: {name} long_name {var.attrs.get('long_name')!r}")
            if name in UNITLESS:
                if "units" in entry or "units" in var.attrs:
                    wrong.append(f"{where}: {name} is listed as unit-less but has units")
                continue
            units = var.attrs.get("units")
            if units is None or units != entry.get("units"):
                wrong.append(f"{where}: {name} units {units!r}, table {entry.get('units')!r}")
            elif ureg is not None:
                try:
                    ureg.Unit(units)
                except Exception as exc:  # noqa: BLE001 - any parse failure is a finding
                    wrong.append(f"{where}: {name} units {units!r} do not parse: {exc}")
    assert not missing, "variables without an entry in lossofload.results.VARIABLES:\n" + "\n".join(missing)
    assert not wrong, "\n".join(wrong)


def test_no_units_are_written_inline_that_the_table_contradicts(datasets):
    assert datasets  # made while every describe() records
    assert not INLINE_DISAGREEMENTS, "\n".join(INLINE_DISAGREEMENTS)


def test_the_cases_cover_the_optional_variables(datasets):
    rad = datasets["simulate (radiation, damping, save_states)"]
    for name in ("force_model_states", "radiation_work", "viscous_work"):
        assert name in rad
    assert "radiation_stored_energy" in datasets["simulate (radiation with its storage function)"]
    assert "radiation_stored" in datasets["energy_split (stored energy)"]
    assert "opening_height" in datasets["righting_lever"]
    assert "potential" in datasets["HydrostaticTable.to_dataset"]
    assert "roll_max_linear" in datasets["gm_threshold"]
    assert {"hook_length", "yaw"} <= set(datasets["monte_carlo (inputs)"].variables)


@pytest.mark.slow
def test_table_units_parse():
    pint = pytest.importorskip("pint")
    ureg = pint.UnitRegistry()
    for name, entry in VARIABLES.items():
        assert set(entry) <= {"long_name", "units"} and entry["long_name"], name
        if "units" in entry:
            ureg.Unit(entry["units"])


def test_describe_keeps_other_attributes_and_leaves_unknown_names():
    import xarray as xr

    ds = xr.Dataset({"phase": ("time", [0, 1], {"flag_values": [0, 1], "units": "mixed"}),
                     "generalized_coordinates": ("time", [0.0, 1.0], {"units": "m or rad"}),
                     "mystery": ("time", [1.0, 2.0], {"units": "furlong"})},
                    coords={"time": ("time", [0.0, 1.0], {"long_name": "t", "description": "kept"})})
    out = describe(ds)
    assert out.phase.attrs["flag_values"] == [0, 1] and out.phase.attrs["units"] == "1"
    assert "units" not in out.generalized_coordinates.attrs
    assert out.mystery.attrs == {"units": "furlong"}
    assert out.time.attrs == {"long_name": VARIABLES["time"]["long_name"], "units": "s", "description": "kept"}
    assert ds.phase.attrs["units"] == "mixed"  # the input is not changed
