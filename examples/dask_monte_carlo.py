"""A large Monte Carlo run of a measured bicycle split over the workers of a Dask cluster.

The run is cut into pieces of whole chunks (250 samples each, ``Bicycle.monte_carlo_chunks``);
each task computes one piece (``Bicycle.monte_carlo_part``), and the pieces are merged in
sample order (``Bicycle.monte_carlo_merge``). Every sample draws from a random stream of its
own and the statistics are combined chunk by chunk in a fixed order, so the result is the
same bit for bit as one process's ``Bicycle.monte_carlo`` with the same seed.

Run it with ``python examples/dask_monte_carlo.py`` (a local cluster with two worker
processes), or pass a scheduler's address. Needs ``dask[distributed]``.
"""

import pathlib
import sys

import numpy as np

from bikedyn import Bicycle

BROWSER = (
    pathlib.Path(__file__).parents[1]
    / "tests/data/bicycleparameters/measured/raw/bicycles/Browser/RawData/BrowserMeasured.txt"
)


def monte_carlo_on_cluster(client, bike, speeds, samples, seed=0, tasks=8):
    """``bike.monte_carlo(speeds, samples=samples, seed=seed)``, its chunks split into about
    ``tasks`` pieces computed by the cluster's workers."""
    n = Bicycle.monte_carlo_chunks(samples)
    bounds = np.linspace(0, n, min(tasks, n) + 1).round().astype(int)
    futures = [
        client.submit(bike.monte_carlo_part, speeds, samples=samples, seed=seed,
                      chunks=(int(a), int(b)), pure=False)
        for a, b in zip(bounds[:-1], bounds[1:])
    ]
    return bike.monte_carlo_merge(speeds, client.gather(futures))


def main(address=None, samples=20_000):
    from dask.distributed import Client, LocalCluster

    bike = Bicycle.from_file(str(BROWSER))
    speeds = np.linspace(0.0, 10.0, 1001)
    if address is None:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        cluster, client = None, Client(address)
    try:
        result = monte_carlo_on_cluster(client, bike, speeds, samples)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    w, (a, b) = result["weave_speed_sigma"], result["weave_speed_interval"]
    print(f"{samples} samples: weave speed sigma {w:.4f} m/s, 95 % of samples in "
          f"{a:.3f} to {b:.3f} m/s")
    return result


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
