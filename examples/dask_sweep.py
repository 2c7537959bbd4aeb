"""A 2-D design sweep (trail x steer axis tilt) split over the workers of a Dask cluster.

Each task sweeps all tilts at one trail, so the grid is cut along its outer axis; the parts
are joined back in grid order. ``bikedyn`` needs nothing special inside the workers: a
``Bicycle`` pickles, and its sweeps release the GIL.

Run it with ``python examples/dask_sweep.py`` (it starts a local cluster with two worker
processes); on a real cluster pass the scheduler's address: ``python examples/dask_sweep.py
tcp://scheduler:8786``. Needs ``dask[distributed]``.
"""

import sys

import numpy as np

from bikedyn import Bicycle


def sweep_on_cluster(client, bike, vary, speeds):
    """``bike.sweep(vary, speeds)`` for two keys, one task per value of the first key.

    Returns the same dict as the single-process sweep: arrays are concatenated along the
    grid axis, ``errors`` joined in order.
    """
    (outer, outer_values), (inner, inner_values) = vary.items()
    futures = [
        client.submit(bike.sweep, {outer: [value], inner: list(inner_values)}, speeds, pure=False)
        for value in outer_values
    ]
    parts = client.gather(futures)
    out = {"keys": parts[0]["keys"], "errors": [e for p in parts for e in p["errors"]]}
    for key in ("values", "eigenvalues", "weave_speed", "capsize_speed"):
        out[key] = np.concatenate([p[key] for p in parts])
    return out


def main(address=None):
    from dask.distributed import Client, LocalCluster

    bike = Bicycle.benchmark()
    vary = {"c": np.linspace(0.02, 0.14, 13), "lam": np.linspace(0.2, 0.45, 11)}
    speeds = np.linspace(0.0, 10.0, 101)
    if address is None:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        cluster, client = None, Client(address)
    try:
        result = sweep_on_cluster(client, bike, vary, speeds)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    single = bike.sweep(vary, speeds)
    for key in ("values", "eigenvalues", "weave_speed", "capsize_speed"):
        # Same inputs, same code: the numbers are equal bit for bit (NaN where no speed).
        assert np.array_equal(result[key], single[key], equal_nan=True), key
    assert result["errors"] == single["errors"]
    weave = result["weave_speed"].reshape(13, 11)
    print("weave speed (m/s), trail down, tilt across:")
    for c, row in zip(vary["c"], weave):
        print(f"c = {c:.3f} m: " + " ".join(f"{w:5.2f}" for w in row))
    return result


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
