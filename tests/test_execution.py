"""Execution of studies: a Dask LocalCluster gives the same outcomes
bit for bit, a worker killed mid-sweep loses no result, an interrupted sweep resumes
from its results file."""
import os
import threading
import time

import cases
import lossofload as lol
import lossofload.studies.sweep as studies
import numpy as np
import pytest
from lossofload.errors import InputError

distributed = pytest.importorskip("distributed")

pytestmark = pytest.mark.subprocess

DELAYS = np.arange(0.0, 12.0, 0.25)


def lift():
    return cases.dissertation_lift().replace(damping=lol.RollDamping(6e8, 2e9))


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.mark.slow
def test_dask_gives_the_local_outcomes_bit_for_bit(client):
    local = lol.sweep_delay(lift(), DELAYS, 30.0, 0.01)
    remote = lol.sweep_delay(lift(), DELAYS, 30.0, 0.01, executor=client, chunk_size=7)
    for name in local.data_vars:
        np.testing.assert_array_equal(remote[name].values, local[name].values)


@pytest.mark.slow
def test_a_killed_worker_loses_no_result(client, tmp_path):
    local = lol.sweep_delay(lift(), DELAYS, 60.0, 0.01, early_stop=False)
    workers = list(client.scheduler_info()["workers"])
    path = tmp_path / "progress.npz"
    killed_mid_sweep = []

    def kill():
        # once the first chunk is in (the results file exists), kill a worker process
        deadline = time.time() + 60
        while not path.exists() and time.time() < deadline:
            time.sleep(0.01)
        done = np.load(path)["done"]
        killed_mid_sweep.append(0 < done.sum() < done.size)
        try:
            client.run(os._exit, 1, workers=[workers[0]])
        except Exception:  # the worker dies before it answers
            pass

    t = threading.Thread(target=kill)
    t.start()
    remote = lol.sweep_delay(lift(), DELAYS, 60.0, 0.01, early_stop=False, executor=client, chunk_size=2,
                             results_file=path)
    t.join()
    assert killed_mid_sweep == [True]
    assert workers[0] not in client.scheduler_info()["workers"]  # it really died
    np.testing.assert_array_equal(remote.roll_max.values, local.roll_max.values)


@pytest.mark.slow
def test_an_interrupted_sweep_resumes_from_its_results_file(tmp_path, monkeypatch):
    path = tmp_path / "sweep.npz"
    full = lol.sweep_delay(lift(), DELAYS, 20.0, 0.01)
    real = studies._sweep_chunk
    calls = []

    def interrupted(*args):
        if len(calls) == 3:
            raise KeyboardInterrupt
        calls.append(len(args[2]))
        return real(*args)

    monkeypatch.setattr(studies, "_sweep_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        lol.sweep_delay(lift(), DELAYS, 20.0, 0.01, chunk_size=8, results_file=path)
    monkeypatch.setattr(studies, "_sweep_chunk", lambda *a: (calls.append(len(a[2])), real(*a))[1])
    calls.clear()
    resumed = lol.sweep_delay(lift(), DELAYS, 20.0, 0.01, chunk_size=8, results_file=path, progress=True)
    assert sum(calls) == len(DELAYS) - 3 * 8  # only what was left
    np.testing.assert_array_equal(resumed.roll_max.values, full.roll_max.values)
    # a file of another sweep is refused
    with pytest.raises(InputError, match="belongs to another sweep"):
        lol.sweep_delay(lift(), DELAYS, 25.0, 0.01, chunk_size=8, results_file=path)


@pytest.mark.slow
def test_monte_carlo_on_dask_equals_local_threads(client):
    import scipy.stats as st

    local = lol.monte_carlo(lift(), st.uniform(0, 10), n=40, seed=11, duration=20.0, dt=0.01)
    remote = lol.monte_carlo(lift(), st.uniform(0, 10), n=40, seed=11, duration=20.0, dt=0.01, executor=client,
                             chunk_size=6)
    np.testing.assert_array_equal(remote.roll_max.values, local.roll_max.values)
    np.testing.assert_array_equal(remote.exceedance.values, local.exceedance.values)


@pytest.mark.parametrize("change, part", [
    (lambda lft: lft.replace(damping=lol.RollDamping(linear=3e8)), "damping"),
    (lambda lft: lft.replace(ship=lol.RigidBody(lft.ship.mass, lft.ship.inertia * 1.01, cog=lft.ship.cog)), "ship"),
    (lambda lft: lft.replace(load=lol.RigidBody(lft.load.mass, lft.load.inertia * 0.99)), "load"),
    (lambda lft: lft.replace(hook_length=lft.hook_length + 0.5), "hook_length"),
])
def test_a_results_file_of_another_case_is_refused_naming_what_differs(tmp_path, change, part):
    """The results file's fingerprint holds every part of the lift (damping and inertias
    too), so a file of another case is not reused with its outcomes, and the error names
    the part that differs."""
    path = tmp_path / "sweep.npz"
    base = lift()
    lol.sweep_delay(base, DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    with pytest.raises(InputError, match=rf"belongs to another sweep: {part} differ"):
        lol.sweep_delay(change(base), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    # the same case again resumes (everything done: no run)
    again = lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    assert np.all(np.isfinite(again.roll_max.values))


@pytest.mark.parametrize("content", [b"not a zip file at all", b"PK\x03\x04broken"])
def test_a_corrupt_results_file_is_refused_naming_it(tmp_path, content):
    path = tmp_path / "sweep.npz"
    path.write_bytes(content)
    with pytest.raises(InputError, match=r"sweep.npz is not a lossofload sweep results file or is corrupt"):
        lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)


def test_a_foreign_npz_is_refused(tmp_path):
    path = tmp_path / "sweep.npz"
    np.savez(path, something=np.arange(3))
    with pytest.raises(InputError, match="not a lossofload sweep results file"):
        lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)


def test_a_results_file_with_other_outcome_columns_is_refused(tmp_path):
    """A results file keeps the names of its outcome columns (lol-core's order): one whose
    columns are named or ordered otherwise is not read as this version's, and one without
    names (an older file, in this order) resumes."""
    path = tmp_path / "sweep.npz"
    first = lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    with np.load(path) as f:
        saved = dict(f)
    assert tuple(saved["columns"]) == studies.OUTCOME_FIELDS
    np.savez(path, **{**saved, "columns": saved["columns"][::-1]})
    with pytest.raises(InputError, match="belongs to another sweep: the outcome columns differ"):
        lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    np.savez(path, **{k: v for k, v in saved.items() if k != "columns"})
    again = lol.sweep_delay(lift(), DELAYS[:4], 5.0, 0.01, chunk_size=2, results_file=path)
    np.testing.assert_array_equal(again.roll_max.values, first.roll_max.values)


@pytest.mark.slow
def test_dask_gives_a_sweep_in_waves_the_local_bits(client):
    from dataclasses import replace

    from lossofload.waves import IrregularWave, Jonswap

    with pytest.warns(UserWarning):
        hydro = lol.read_capytaine("tests/data/cylinder_excitation.nc")
    # the demo lift with the cylinder's excitation standing in for the ship's: the plumbing is tested
    demo = lol.demo.demo_lift()
    wavy = demo.replace(excitation=replace(hydro, reference_point=np.asarray(demo.ship.cog, float)))
    sea = IrregularWave(Jonswap(1.0, 8.0), heading=np.pi / 2, seed=11, n_components=40, omega_range=(0.3, 4.0))
    local = lol.sweep_delay(wavy, DELAYS[:12], 6.0, 0.01, waves=sea)
    remote = lol.sweep_delay(wavy, DELAYS[:12], 6.0, 0.01, waves=sea, executor=client, chunk_size=5)
    for name in local.data_vars:
        np.testing.assert_array_equal(remote[name].values, local[name].values)
    assert local.attrs["early_stop"].startswith("off")


@pytest.mark.slow
def test_dask_gives_a_monte_carlo_in_waves_the_local_bits(client):
    import scipy.stats as st
    from lossofload.waves import IrregularWave, Jonswap

    with pytest.warns(UserWarning):
        hydro = lol.read_capytaine("tests/data/cylinder_excitation.nc")
    # the demo lift with the cylinder's excitation standing in for the ship's: the plumbing is tested
    demo = lol.demo.demo_lift()
    from dataclasses import replace

    wavy = demo.replace(excitation=replace(hydro, reference_point=np.asarray(demo.ship.cog, float)))
    sea = IrregularWave(Jonswap(1.0, 8.0), heading=np.pi / 2, n_components=40, omega_range=(0.3, 3.0))
    local = lol.monte_carlo(wavy, st.uniform(0, 4), 9, 3, 6.0, 0.01, waves=sea)
    remote = lol.monte_carlo(wavy, st.uniform(0, 4), 9, 3, 6.0, 0.01, waves=sea, executor=client, chunk_size=2)
    for name in local.data_vars:
        np.testing.assert_array_equal(remote[name].values, local[name].values)
    assert len(set(local.wave_seed.values.tolist())) == 9


@pytest.mark.slow
def test_dask_gives_a_monte_carlo_in_exposed_waters_the_local_bits(client):
    """Waves, NPD gusts and the first failure drawn per sample, on Dask workers: the local
    outcomes, the same seeds and first failures."""
    import scipy.stats as st
    from lossofload.waves import IrregularWave, Jonswap

    with pytest.warns(UserWarning):
        hydro = lol.read_capytaine("tests/data/cylinder_excitation.nc")
    demo = lol.demo.demo_lift()
    from dataclasses import replace

    wavy = demo.replace(excitation=replace(hydro, reference_point=np.asarray(demo.ship.cog, float)),
                        drag=lol.demo.demo_drag())
    sea = IrregularWave(Jonswap(1.0, 8.0), heading=np.pi / 2, n_components=40, omega_range=(0.3, 3.0))
    kw = dict(waves=sea, wind=lol.demo.demo_wind(wavy, 15.0), first_failure_distribution=st.uniform(0.5, 2.0),
              duration_after_failure=3.0)
    local = lol.monte_carlo(wavy, st.uniform(0, 2), 7, 3, None, 0.01, **kw)
    remote = lol.monte_carlo(wavy, st.uniform(0, 2), 7, 3, None, 0.01, executor=client, chunk_size=2, **kw)
    for name in local.data_vars:
        np.testing.assert_array_equal(remote[name].values, local[name].values)
    assert len(set(local.gust_seed.values.tolist())) == 7 and np.all(local.first_failure.values > 0.5)
