"""Result plots: each writes its file and draws the result's own numbers."""
import cases
import lossofload as lol
import numpy as np
import pytest
from lossofload.plot.results import energy_split, plot_energies, plot_roll, plot_rope_tension

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def result():
    base = cases.dissertation_lift()
    lift = lol.TandemLift(base.ship, base.load, base.crane_tips, base.eyes, base.hook_length,
                          hydrostatics=base.hydrostatics, gravity=base.gravity, damping=lol.RollDamping(4e8))
    return lol.simulate(lift, delay=6.6, duration=30.0, dt=0.01)


@pytest.mark.slow
def test_plots_draw_the_result(result, tmp_path):
    fig = plot_roll(result, tmp_path / "roll.png")
    line = fig.axes[0].lines[0]
    np.testing.assert_array_equal(line.get_ydata(), np.degrees(result.ship_attitude.sel(angle="roll").values))
    fig = plot_rope_tension(result, tmp_path / "tension.png")
    assert fig.axes[0].lines[0].get_ydata().max() == pytest.approx(
        float(result.rope_tension.max()) / result.attrs["gravity"] / 1e3)
    plot_energies(result, tmp_path / "energy.png")
    for name in ("roll.png", "tension.png", "energy.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_energy_split_closes(result):
    # kinetic + potential + dissipated stays at the energy at t_d (the audit of Fig. 4.6)
    s = energy_split(result)
    i0 = int(np.searchsorted(result.time.values, result.attrs["delay"]))
    total = (s.kinetic + s.potential + s.viscous_dissipated).values[i0:]
    assert np.abs(total - total[0]).max() < 1e-6 * total[0]
    assert float(s.viscous_dissipated[-1]) > 0.1 * total[0]


@pytest.mark.slow
def test_study_plots_draw_their_data(tmp_path):
    import scipy.stats as st
    from lossofload.plot.studies import plot_configuration_map, plot_delay_sweep, plot_exceedance

    lift = cases.dissertation_lift().replace(damping=lol.RollDamping(6e8))
    sw = lol.sweep_delay(lift, np.arange(0.0, 7.1, 0.5), 20.0, 0.01)
    fig = plot_delay_sweep(sw, tmp_path / "sweep.png")
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), np.degrees(sw.roll_max.values))
    m = lol.sweep_configurations(lift, [8.0, 16.0], np.radians([0, 90, 180, 270]), [0.0, 3.0], 20.0, 0.01)
    plot_configuration_map(m, tmp_path / "map.png")
    mc = lol.monte_carlo(lift, st.uniform(0, 7), n=20, seed=1, duration=20.0, dt=0.01)
    fig = plot_exceedance(mc, tmp_path / "mc.png")
    from lossofload.plot.studies import plot_configurations
    from lossofload.studies.configurations import configuration_tips

    runs = {}
    for label, yaw in (("P1: e0 = 90 deg", 90.0), ("P2: e0 = 270 deg", 270.0)):
        config = lift.replace(crane_tips=configuration_tips(lift, np.radians(yaw)))
        runs[label] = (lol.simulate(config, None, 20.0, 0.01), lol.sweep_delay(config, [0.0, 2.0, 4.0], 20.0, 0.01))
    fig = plot_configurations(runs, tmp_path / "configs.png")
    p2_roll_max = np.degrees(runs["P2: e0 = 270 deg"][1].roll_max.values)
    np.testing.assert_allclose(fig.axes[1].lines[1].get_ydata(), p2_roll_max)
    cmp = lol.compare_configurations(lift, [lift.hook_length] * 2, np.radians([90.0, 270.0]), [0.0, 2.0, 4.0],
                                     20.0, 0.01)
    fig = plot_configurations(cmp)  # the Dataset draws the same curves
    np.testing.assert_allclose(fig.axes[1].lines[1].get_ydata(), p2_roll_max)
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(),
                               np.degrees(runs["P1: e0 = 90 deg"][0].ship_attitude.sel(angle="roll").values))
    for name in ("sweep.png", "map.png", "mc.png", "configs.png"):
        assert (tmp_path / name).stat().st_size > 10_000
