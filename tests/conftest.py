"""Shared fixtures and helpers: the dissertation's test case (Chapter 3, docs/model.md)
with linear hydrostatics as stand-in (tests/cases.py), the demo lift, the table-driven
bad-input test, and the check that a test which starts a Python process is marked so."""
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


# ---------------------------------------------------------------- the subprocess marker is checked
# A test that starts a Python process (a child interpreter, a Dask or multiprocessing
# worker) must be marked ``subprocess`` (pyproject.toml registers the markers): such a
# test costs a second or more, and the fast lane, ``-m "not slow"``, is kept fast by
# marking them. Any other program (fc-list run by matplotlib, say) is not counted.
_running: list = []  # the test whose setup, call or teardown runs now
_unmarked: set[str] = set()  # tests that started a Python process without the marker


def _runs_python(args) -> bool:
    """Whether ``subprocess.Popen(args)`` starts a Python interpreter."""
    first = os.fsdecode(args if isinstance(args, (str, bytes, os.PathLike)) else next(iter(args), ""))
    program = first.split(maxsplit=1)[0] if first.strip() else ""
    return program == sys.executable or Path(program).name.startswith("python")


def _note_python_process() -> None:
    if _running and _running[-1].get_closest_marker("subprocess") is None:
        _unmarked.add(_running[-1].nodeid)


def pytest_configure(config):
    import multiprocessing.process

    patch = pytest.MonkeyPatch()
    config.add_cleanup(patch.undo)
    popen_init, process_start = subprocess.Popen.__init__, multiprocessing.process.BaseProcess.start

    def popen(self, args, *rest, **kwargs):
        if _runs_python(args):
            _note_python_process()
        popen_init(self, args, *rest, **kwargs)

    def start(self):
        _note_python_process()
        process_start(self)

    patch.setattr(subprocess.Popen, "__init__", popen)
    patch.setattr(multiprocessing.process.BaseProcess, "start", start)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    _running.append(item)
    try:
        yield
    finally:
        _running.pop()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if item.nodeid in _unmarked and report.passed:
        _unmarked.discard(item.nodeid)
        report.outcome = "failed"
        report.longrepr = (f"{item.nodeid} starts a Python process but is not marked: add "
                           "@pytest.mark.subprocess (and @pytest.mark.slow if it takes over about 0.5 s)")
