"""The command line: bad input is reported without a traceback (the demo itself is
tested in test_demo.py)."""
from lossofload.cli import main


def test_demo_reports_bad_input_without_a_traceback(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--dt", "-1"]) == 2
    assert "dt must be positive" in capsys.readouterr().err


def test_demo_plots_without_matplotlib_is_refused_before_any_computation(tmp_path, capsys, monkeypatch):
    import importlib.util

    find_spec = importlib.util.find_spec

    def without_matplotlib(name, *args):
        return None if name == "matplotlib" else find_spec(name, *args)

    monkeypatch.setattr(importlib.util, "find_spec", without_matplotlib)
    assert main(["demo", "--out", str(tmp_path), "--plots"]) == 2
    err = capsys.readouterr().err
    assert "--plots needs matplotlib" in err and "pip install 'lossofload[plot]'" in err
    assert not (tmp_path / "demo.nc").exists()
