"""`lossofload demo` starts fast. The demo fits and searches nothing at
run time (the shipped condition, the cached table) and imports matplotlib only with
--plots; the user cache holds the demo table's spline node derivatives under the SHA-256
of their inputs. (Times are measured in benches/bench_demo.py, not here; the package's
lazy imports: tests/test_lazy_imports.py.)"""
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest
from lossofload import _cache, demo
from lossofload.demo import ship as demo_ship

pytestmark = pytest.mark.slow


def _run(code: str, env=None) -> str:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, check=True,
                          env=env).stdout


@pytest.mark.subprocess
def test_the_demo_fits_and_searches_nothing_and_plots_only_when_asked(tmp_path):
    """With the table in the cache, the demo runs with every search and fit replaced by
    an error: the KG search (loading_condition), the lever arms (righting_lever), Ikeda,
    the radiation fit and the table's spline; without --plots matplotlib is never
    imported, and SciPy's NetCDF writer and reader (0.15-0.35 s of import) never, not even
    in the first run, which reads the table's node values."""
    import os

    env = dict(os.environ, LOSSOFLOAD_CACHE_DIR=str(tmp_path / "cache"))
    run = f"""
        import sys
        from lossofload.cli import main
        assert main(["demo", "--out", {str(tmp_path)!r}, "--duration", "8"]) == 0
        """
    # the first run fills the cache, reading the demo's NetCDF3 files by lossofload's reader
    assert _run(run + 'print("scipy.io" in sys.modules)\n', env).splitlines()[-1] == "False"
    guarded = """
        from importlib import import_module
        eq, table, fit, ikeda, lc = (import_module(f"lossofload.{m}") for m in (
            "hydrostatics.equilibrium", "hydrostatics.table", "radiation.fit", "stability.ikeda", "stability.loading"))

        def refuse(*args, **kwargs):
            raise AssertionError("computed at run time")

        lc.loading_condition = eq.righting_lever = ikeda.ikeda_roll_damping = fit.fit_radiation = refuse
        table.HydrostaticTable._hermite = refuse
        """ + run + """
        print("matplotlib" in sys.modules, "scipy.io" in sys.modules)
        """
    # no matplotlib without --plots, and demo.nc by lossofload's NetCDF3 writer, not SciPy's
    assert _run(guarded, env).splitlines()[-1] == "False False"
    assert (tmp_path / "demo.nc").is_file() and not list(tmp_path.glob("*.png"))


def test_the_cached_table_is_the_table_computed_from_the_file(tmp_path, monkeypatch):
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(tmp_path))
    demo_ship._table.cache_clear()
    try:
        fresh = demo_ship._table_from_file()
        first = demo_ship.demo_table()  # computed, and written to the cache
        (entry,) = tmp_path.glob(f"{demo_ship.TABLE_CACHE}-*.npz")
        assert entry.name == f"{demo_ship.TABLE_CACHE}-{demo_ship.table_cache_key()}.npz"
        demo_ship._table.cache_clear()
        cached = demo_ship.demo_table()  # read from the cache
        assert cached is not first
        for name in ("z", "heel", "trim", "wrench", "hermite", "potential", "potential_hermite", "reference_point"):
            np.testing.assert_array_equal(getattr(cached, name), getattr(fresh, name), err_msg=name)
        assert (cached.rho, cached.g, cached.attrs) == (fresh.rho, fresh.g, fresh.attrs)
        poses = (np.array([0.3, -1.2]), np.array([0.2, 2.9]), np.array([0.01, -0.05]))
        np.testing.assert_array_equal(cached.evaluate(*poses), fresh.evaluate(*poses))
        # other inputs (table file or code): another key, so the entry is never found
        monkeypatch.setattr(demo_ship, "table_cache_key", lambda: "0" * 64)
        demo_ship._table.cache_clear()
        demo_ship.demo_table()
        assert len(list(tmp_path.glob(f"{demo_ship.TABLE_CACHE}-*.npz"))) == 2
    finally:
        demo_ship._table.cache_clear()


def test_an_unwritable_cache_is_said_and_the_table_computed(tmp_path, monkeypatch):
    blocker = tmp_path / "a file, not a folder"
    blocker.write_text("")
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(blocker))
    demo_ship._table.cache_clear()
    try:
        with pytest.warns(_cache.CacheWarning, match="LOSSOFLOAD_CACHE_DIR"):
            table = demo_ship.demo_table()
        np.testing.assert_array_equal(table.hermite, demo_ship._table_from_file().hermite)
    finally:
        demo_ship._table.cache_clear()


def test_a_damaged_cache_entry_is_computed_again(tmp_path, monkeypatch):
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(tmp_path))
    key = demo_ship.table_cache_key()
    _cache.entry_path(demo_ship.TABLE_CACHE, key).write_bytes(b"not an npz")
    demo_ship._table.cache_clear()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            table = demo_ship.demo_table()
        assert any(issubclass(w.category, _cache.CacheWarning) for w in caught)
        np.testing.assert_array_equal(table.hermite, demo_ship._table_from_file().hermite)
        assert _cache.load(demo_ship.TABLE_CACHE, key) is not None  # replaced by a good entry
    finally:
        demo_ship._table.cache_clear()


def test_cache_keys_separate_their_parts():
    assert _cache.key_of(b"ab", b"c") != _cache.key_of(b"a", b"bc")
    assert _cache.key_of("x") == _cache.key_of(b"x")


def test_the_demo_says_when_the_cache_cannot_be_written(tmp_path, monkeypatch, capsys):
    from lossofload.cli import main

    blocker = tmp_path / "not a folder"
    blocker.write_text("")
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(blocker))
    demo_ship._table.cache_clear()
    demo._demo_condition.cache_clear()  # so that the demo loads its table again
    try:
        with pytest.warns(_cache.CacheWarning, match="cannot be written"):
            assert main(["demo", "--out", str(tmp_path / "out"), "--duration", "8"]) == 0
    finally:
        demo_ship._table.cache_clear()
        demo._demo_condition.cache_clear()


@pytest.mark.subprocess
def test_the_lever_arm_figure_of_the_shipped_condition_needs_no_scipy():
    """`lossofload demo --plots` draws the lever arms of the shipped report: matplotlib,
    but not SciPy's spline (the import of scipy.interpolate took 0.3-1 s of the README's
    first command; Dask, when installed, imports scipy.sparse itself)."""
    out = _run("""
        import sys, warnings
        import matplotlib
        matplotlib.use("Agg")
        warnings.simplefilter("ignore")
        from lossofload import demo
        report = demo.demo_condition().report.with_phi_max(0.7)  # (a cold cache reads the table with SciPy)
        before = set(sys.modules)
        ax = report.plot()
        print(len(ax.collections) >= 2, sorted(m for m in set(sys.modules) - before if m.startswith("scipy")))
        """)
    assert out.splitlines()[-1] == "True []"
