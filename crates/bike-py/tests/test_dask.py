"""bikedyn inside Dask workers: a 2-D sweep split over a LocalCluster of two worker processes
equals the single-process sweep exactly (same inputs, same code, so bit for bit)."""

import importlib.util
import pathlib

import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

from bikedyn import Bicycle

_PATH = pathlib.Path(__file__).parents[3] / "examples" / "dask_sweep.py"
_SPEC = importlib.util.spec_from_file_location("dask_sweep", _PATH)
dask_sweep = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(dask_sweep)


@pytest.fixture(scope="module")
def client():
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as c:
        yield c


def assert_same(a, b):
    assert a["keys"] == b["keys"]
    for key in ("values", "eigenvalues", "weave_speed", "capsize_speed"):
        assert a[key].shape == b[key].shape, key
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    assert a["errors"] == b["errors"]


def test_two_workers(client):
    assert len(client.scheduler_info()["workers"]) == 2


def test_benchmark_sweep_on_the_cluster_equals_one_process(client):
    bike = Bicycle.benchmark()
    vary = {"w": np.linspace(0.9, 1.3, 5), "mB": np.linspace(60.0, 100.0, 4)}
    speeds = np.linspace(0.0, 12.0, 121)
    assert_same(dask_sweep.sweep_on_cluster(client, bike, vary, speeds), bike.sweep(vary, speeds))


def test_designed_bicycle_and_failed_points_travel(client):
    # A bicycle built from its geometry keeps its design in the workers, and grid points that
    # cannot be built come back as the same errors.
    bike = Bicycle.preset("road-bike")
    vary = {"trail": [0.03, 0.06, 0.09], "wheelbase": [0.0, 0.98, 1.05]}
    distributed = dask_sweep.sweep_on_cluster(client, bike, vary, None)
    single = bike.sweep(vary)
    assert_same(distributed, single)
    assert any(e is not None for e in single["errors"])
    assert sum(e is None for e in single["errors"]) == 6


def test_simulations_come_back_from_the_workers(client):
    # A run is a value that pickles: simulated in worker processes, it comes back equal to
    # the same run made here.
    bike = Bicycle.benchmark()
    futures = client.map(lambda rate: bike.simulate(4.6, lean_rate=rate, duration=1.0), [0.2, 0.5])
    runs = client.gather(futures)
    assert runs == [bike.simulate(4.6, lean_rate=r, duration=1.0) for r in (0.2, 0.5)]


_MC_PATH = pathlib.Path(__file__).parents[3] / "examples" / "dask_monte_carlo.py"
_MC_SPEC = importlib.util.spec_from_file_location("dask_monte_carlo", _MC_PATH)
dask_monte_carlo = importlib.util.module_from_spec(_MC_SPEC)
_MC_SPEC.loader.exec_module(dask_monte_carlo)


def test_monte_carlo_on_the_cluster_equals_one_process(client):
    # 3,000 samples (12 chunks) in 5 uneven pieces over two worker processes: every number of
    # the merged run equals the single-process run bit for bit.
    bike = Bicycle.from_file(str(dask_monte_carlo.BROWSER))
    speeds = np.linspace(0.0, 10.0, 201)
    cluster = dask_monte_carlo.monte_carlo_on_cluster(client, bike, speeds, 3000, seed=5, tasks=5)
    single = bike.monte_carlo(speeds, samples=3000, seed=5)
    assert cluster.keys() == single.keys()
    for key, value in single.items():
        if isinstance(value, np.ndarray):
            assert value.shape == (201, 4, 2)
            assert np.array_equal(cluster[key], value, equal_nan=True), key
        else:
            assert cluster[key] == value, key
    assert single["samples"] == 3000 and single["invalid_samples"] == 0
    # Another seed draws other samples.
    other = bike.monte_carlo(speeds, samples=3000, seed=6)
    assert other["weave_speed_sigma"] != single["weave_speed_sigma"]


def test_monte_carlo_parts_pickle_exactly_and_refuse_repeats():
    import pickle

    bike = Bicycle.from_file(str(dask_monte_carlo.BROWSER))
    speeds = np.linspace(3.0, 6.0, 31)
    a = bike.monte_carlo_part(speeds, samples=700, chunks=(0, 2))
    b = pickle.loads(pickle.dumps(bike.monte_carlo_part(speeds, samples=700, chunks=(2, 3))))
    assert a.chunks == [0, 1] and b.chunks == [2]
    merged = bike.monte_carlo_merge(speeds, [b, pickle.loads(pickle.dumps(a))])
    single = bike.monte_carlo(speeds, samples=700)
    assert np.array_equal(merged["eigenvalue_sigmas"], single["eigenvalue_sigmas"])
    assert merged["weave_speed_interval"] == single["weave_speed_interval"]
    from bikedyn import InputError

    with pytest.raises(InputError, match="given twice"):
        bike.monte_carlo_merge(speeds, [a, a])
    with pytest.raises(InputError, match="speeds"):
        bike.monte_carlo_merge(np.linspace(3.0, 6.0, 11), [a])
