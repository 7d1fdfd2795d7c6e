"""Typing regression test: a user script that builds a TandemLift on a HydrostaticTable and
runs the studies must type-check against the package's annotations and the stub of the
extension (python/lossofload/_core.pyi). The script is only checked, not run."""
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import lossofload
import pytest

pytestmark = [pytest.mark.slow, pytest.mark.subprocess]

pytest.importorskip("mypy")

USER_SCRIPT = """\
import numpy as np
import xarray as xr

import lossofload as lol

hull = lol.Hull.box(120.0, 20.0, 12.0, reference_point=(60.0, 0.0, 0.0))
table = lol.HydrostaticTable.from_hull(hull, z=(-5.0, 7.0, 25), n_heel=72, trim=(-0.1, 0.1, 9))
ship = lol.RigidBody(2.0e7, np.diag([1.0e10, 2.0e11, 2.0e11]), cog=np.array([60.0, 0.0, 8.0]))
load = lol.RigidBody(1.2e6, np.diag([2.0e6, 2.0e7, 2.0e7]))
lift = lol.TandemLift(ship, load, [[6.3, 31.2, 43.0], [-6.3, 31.2, 43.0]], [[6.32, 0.0, 2.92], [-6.32, 0.0, 2.92]],
                      14.89, hydrostatics=table, damping=lol.RollDamping(linear=1.0e8))
run: xr.Dataset = lol.simulate(lift, 6.6, 30.0, 0.01)
sweep: xr.Dataset = lol.sweep_delay(lift, np.linspace(0.0, 10.0, 11), 30.0, 0.01, early_stop=False)
sweep_list: xr.Dataset = lol.sweep_delay(lift, [0.0, 2.0, 4.0], 30.0, 0.01)
wrench: np.ndarray = table.evaluate(np.array([0.5]), 0.1, 0.0)
"""

# the same call with a wrong argument: mypy must report it (else the check above is vacuous)
WRONG_SCRIPT = """\
import lossofload as lol

ship = lol.RigidBody(2.0e7, [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
lift = lol.TandemLift(ship, ship, [[0.0, 0, 0], [1.0, 0, 0]], [[0.0, 0, 0], [1.0, 0, 0]], 10.0, hydrostatics="table")
"""


def _mypy(script: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    package_root = str(Path(lossofload.__file__).resolve().parent.parent)
    if "site-packages" not in package_root:  # a source checkout (PYTHONPATH=python), not an installed package
        env["MYPYPATH"] = package_root
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--no-error-summary", "--show-error-codes", "--no-pretty",
         "--cache-dir", str(tmp_path / "mypy_cache"), "--python-version", "3.11", str(script)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)


def test_user_script_type_checks(tmp_path):
    script = tmp_path / "user_script.py"
    script.write_text(textwrap.dedent(USER_SCRIPT))
    out = _mypy(script, tmp_path)
    assert out.returncode == 0, f"mypy on a correct user script:\n{out.stdout}{out.stderr}"

    wrong = tmp_path / "wrong_script.py"
    wrong.write_text(WRONG_SCRIPT)
    out = _mypy(wrong, tmp_path)
    assert out.returncode == 1, f"mypy missed a wrong hydrostatics argument:\n{out.stdout}{out.stderr}"
    assert 'Argument "hydrostatics" to "TandemLift" has incompatible type "str"' in out.stdout, out.stdout
