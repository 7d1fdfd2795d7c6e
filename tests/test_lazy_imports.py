"""`import lossofload` and `lossofload --help` load neither NumPy,
xarray, pandas, SciPy, matplotlib nor Dask: the package's names are imported at their
first use (lossofload._lazy), and are the same objects as before."""
import subprocess
import sys
import textwrap

import pytest

HEAVY = ("numpy", "xarray", "pandas", "scipy", "matplotlib", "dask")


def _run(code: str) -> str:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          check=True).stdout


@pytest.mark.subprocess
def test_importing_the_package_and_the_cli_help_load_no_heavy_library():
    out = _run(f"""
        import contextlib, io, sys
        import lossofload, lossofload.cli
        with contextlib.redirect_stdout(io.StringIO()) as text:
            try:
                lossofload.cli.main(["--help"])
            except SystemExit:
                pass
        assert "demo" in text.getvalue()
        print(sorted(m for m in sys.modules if m.split(".")[0] in {HEAVY!r}))
        """)
    assert out.strip() == "[]"


def test_lazy_names_are_the_same_objects_as_their_modules():
    import lossofload as lol
    from lossofload.hydrostatics.exact import hydrostatics
    from lossofload.radiation.prony import prony
    from lossofload.studies.sweep import sweep_delay

    assert lol.sweep_delay is sweep_delay and lol.hydrostatics is hydrostatics  # the function, not the subpackage
    assert lol.radiation.prony is prony
    from lossofload.fleet.study import run_fleet

    assert lol.fleet.run_fleet is run_fleet
    assert set(lol.__all__) <= set(dir(lol))
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        lol.not_a_name  # noqa: B018
