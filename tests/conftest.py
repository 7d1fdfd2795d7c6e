"""Shared fixtures and helpers: the dissertation's test case (Chapter 3, docs/model.md)
with linear hydrostatics as stand-in (tests/cases.py), the demo lift and the table-driven
bad-input test."""
import os
import subprocess
import sys
from pathlib import Path

import cases
import pytest
from cases import CRANE_TIPS as TIPS  # noqa: F401 (re-exported to tests)
from cases import EYES, LOAD_MASS, SHIP_MASS  # noqa: F401 (re-exported to tests)
from cases import LINEAR_STIFFNESS as STIFFNESS  # noqa: F401 (re-exported to tests)


def make_lift(gravity=9.81, hydrostatics=True, upright=False, **kw):
    """The test case; by default heeled by the load (no counter-ballast)."""
    return cases.dissertation_lift(gravity=gravity, hydrostatics=hydrostatics, upright=upright, **kw)


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory):
    """The tests' own user cache (lossofload._cache), not the user's; set for the whole
    session, subprocesses included, unless LOSSOFLOAD_CACHE_DIR is set already."""
    if "LOSSOFLOAD_CACHE_DIR" not in os.environ:
        os.environ["LOSSOFLOAD_CACHE_DIR"] = str(tmp_path_factory.mktemp("lossofload-cache"))
        yield
        del os.environ["LOSSOFLOAD_CACHE_DIR"]
    else:
        yield


@pytest.fixture
def lift():
    return make_lift()


@pytest.fixture(scope="session")
def demo_lift():
    """The demo ship's lift (lossofload.demo), without its data's known BEM and table warnings."""
    import warnings

    import lossofload

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lossofload.demo.demo_lift()


def each_call_refused(calls):
    """A test over ``calls``, {test id: (call, pattern)}: each call raises InputError with a
    message that matches the pattern. Each file of bad-input tests keeps its own table."""
    from lossofload.errors import InputError

    @pytest.mark.parametrize("name", sorted(calls))
    def test(name):
        call, match = calls[name]
        with pytest.raises(InputError, match=match):
            call()

    return test


def output_with_threads(code: str, threads: str) -> str:
    """stdout of ``python -c code`` run from the repository root with RAYON_NUM_THREADS
    set (rayon's pool is fixed once per process, so each count needs its own process)."""
    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, RAYON_NUM_THREADS=threads)
    return subprocess.run([sys.executable, "-c", code], cwd=root, env=env, capture_output=True, text=True,
                          check=True).stdout


@pytest.fixture(scope="module")
def cylinder():
    """Capytaine heave data of the floating cylinder of Section 2.5.5 (tests/data)."""
    import warnings

    from lossofload.io.bem import read_capytaine
    from lossofload.radiation.hydrodata import HydroDataWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        return read_capytaine(Path(__file__).parent / "data" / "cylinder_heave.nc")
