"""Bad inputs of lossofload.fleet: members, lifts, settings, the fleet file; each is an
InputError (a CaseError for the fleet file) that names the input and the way out."""
from types import SimpleNamespace

import pytest
from conftest import each_call_refused
from lossofload import fleet
from lossofload.fleet.fleet_file import read_fleet

BASE = dict(load_mass=1.2e6, load_radii=(1.5, 4.05, 4.24), eyes=((6.32, 0, 2.92), (-6.32, 0, 2.92)),
            crane_tips=((68.66, 31.22, 51.05), (56.02, 31.22, 51.05)), hook_length=14.89, roll_radius=12.43,
            pitch_radius=37.3)


def _lift(**kw):
    return fleet.Lift(**{**BASE, **kw})


def _fleet_file(tmp_path, text):
    path = tmp_path / "fleet.toml"
    path.write_text(text)
    return lambda: read_fleet(path)


CASES = {
    "lift tips not (2, 3)": (lambda: _lift(crane_tips=[[1.0, 2.0, 3.0]]), r"crane_tips must be \(2, 3\)"),
    "lift negative load": (lambda: _lift(load_mass=-1.0), "load_mass"),
    "lift two radii": (lambda: _lift(load_radii=(1.0, 2.0)), "load_radii must be three"),
    "lift bracket reversed": (lambda: _lift(kg_bracket=(10.0, 5.0)), "kg_bracket must be"),
    "lift bilge keel of three": (lambda: _lift(bilge_keel=(1.0, 2.0, 3.0)), r"bilge_keel must be \(span, length\)"),
    "settings dt above the delay step": (lambda: fleet.FleetSettings(dt=1.0, delay_step=0.5), "delay_step"),
    "settings nonpassive": (lambda: fleet.FleetSettings(nonpassive="ignore"), "nonpassive must be"),
    "settings viscous not a flag": (lambda: fleet.FleetSettings(viscous="yes"), "viscous must be true or false"),
    "settings bem panel size": (lambda: fleet.FleetSettings(bem_options={"panel_size": 2.0}), "bem_panels"),
    "settings negative kg": (lambda: fleet.FleetSettings(kg=-1.0), "kg"),
    "parametric member of a dict": (lambda: fleet.ParametricMember("x", {"lpp": 100.0}), "HullParticulars"),
    "case member without its file": (lambda: fleet.CaseMember("x", "no/such/case.toml"), "not found"),
    "case member scaled": (lambda: fleet.CaseMember("x", __file__).scaled(0.5), "scale its mesh"),
    "no members": (lambda: fleet.run_fleet([]), "no members"),
    "two members of one name": (lambda: fleet.run_fleet([SimpleNamespace(name="a"), SimpleNamespace(name="a")]),
                                "names must differ; repeated: a"),
    "settings of another kind": (lambda: fleet.assess(SimpleNamespace(name="a"), settings={"dt": 0.01}),
                                 "settings must be a FleetSettings"),
    "a member of another kind": (lambda: fleet.prepare(SimpleNamespace(name="a"), fleet.FleetSettings()),
                                 "must be a DataMember, CaseMember or ParametricMember"),
}
test_bad_fleet_inputs_are_refused = each_call_refused(CASES)


@pytest.mark.parametrize("text, match", [
    ("[settings]\ndt = 0.01\n", "no \\[\\[member\\]\\] tables"),
    ("[ship]\n", "unknown section"),
    ("[settings]\nstep = 1\n[[member]]\nname='d'\ndemo=true\n", "unknown key\\(s\\) step"),
    ("[settings]\nexecutor = 'dask'\n[[member]]\nname='d'\ndemo=true\n", "executor must be"),
    ("[[member]]\ndemo=true\n", "name is required"),
    ("[[member]]\nname='d'\ndemo=true\ncase='x.toml'\n", "not demo and case"),
    ("[[member]]\nname='d'\ndemo=true\nlpp=100.0\n", "a demo member takes no other keys"),
    ("[[member]]\nname='d'\nlpp=100.0\nbeam=20.0\n", "HullParticulars"),
    ("[[member]]\nname='d'\nlpp=100.0\nbeam=20.0\ndepth=10.0\ndraught=12.0\nblock_coefficient=0.6\n",
     "draught 12.0 m must be less than the depth"),
    ("[[member]]\nname='d'\ncase='missing.toml'\n", "not found"),
    ("[settings]\ntrim = [0.1, 0.2]\n[[member]]\nname='d'\ndemo=true\n", "trim must be"),
    ("[settings]\nkg = 'high'\n[[member]]\nname='d'\ndemo=true\n", "kg"),
])
def test_bad_fleet_files_are_refused(tmp_path, text, match):
    from lossofload.io.case import CaseError

    with pytest.raises(CaseError, match=match):
        _fleet_file(tmp_path, text)()
