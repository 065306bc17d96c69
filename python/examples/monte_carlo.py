"""The paper's optimum under production tolerances: a Monte Carlo on a Dask
cluster (docs/python.md).

Each sample is the built-in configuration with every ``[hem]`` value ``v``
drawn as ``v (1 + rsd z)``, ``z`` a standard normal truncated to |z| ≤ 3 (a
mount as built, within three standard deviations of its drawing); the design
is the global optimum of model No. 3 in the paper's Table I. Each sample's
run-up improvement is taken twice: against the nominal baseline (the mount
as drawn, built exactly) and against the same sample's baseline (the original
mount built with the same deviations).

    python monte_carlo.py --samples 200 --rsd 0.05 --workers 2

runs the samples on a ``LocalCluster`` of ``--workers`` processes of one
thread each; ``--scheduler ADDRESS`` uses a running cluster instead (one
started by dask-jobqueue, say).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from distributed import Client, LocalCluster

import hemopt
import hemopt.distributed

# Table I of the paper: model No. 3's global optimum G, ratios of K_r, C_1,
# I_i, R_i, C_b to the original mount's.
PAPER_OPTIMUM = [0.51, 1.41, 0.68, 0.91, 0.72]


def scattered(config: hemopt.Config, rsd: float, rng: np.random.Generator) -> hemopt.Config:
    """``config`` with every ``[hem]`` value scattered by the relative
    standard deviation ``rsd`` (a draw outside the allowed ranges drawn
    again)."""
    while True:
        values = {}
        for key, v in config.hem().items():
            z = rng.standard_normal()
            while abs(z) > 3.0:
                z = rng.standard_normal()
            values[key] = v * (1.0 + rsd * z)
        try:
            return config.with_hem(**values)
        except hemopt.InputError:
            continue


def summary(name: str, x: np.ndarray) -> str:
    p5, p50, p95 = np.percentile(x, [5, 50, 95])
    return (
        f"{name}: mean {x.mean():.2f} %, standard deviation {x.std(ddof=1):.2f} %, "
        f"5/50/95th percentiles {p5:.2f} / {p50:.2f} / {p95:.2f} %, range {x.min():.2f} to {x.max():.2f} %"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--rsd", type=float, default=0.05, help="relative standard deviation of every [hem] value")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--model", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2, help="worker processes of a LocalCluster")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler instead")
    a = ap.parse_args()

    nominal = hemopt.Config.default()
    rng = np.random.default_rng(a.seed)
    samples = [scattered(nominal, a.rsd, rng) for _ in range(a.samples)]
    exact = hemopt.evaluate(nominal, a.model, [PAPER_OPTIMUM], measures=True)

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    with client:
        client.wait_for_workers(1)
        t0 = time.perf_counter()
        r = hemopt.distributed.evaluate_configs(client, samples, [PAPER_OPTIMUM], a.model)
        wall = time.perf_counter() - t0
        threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())

    j0 = exact["baseline_objective"]
    j = r["objective"][:, 0]
    print(
        f"model No. {a.model}, design {PAPER_OPTIMUM} (Table I, G), {a.samples} samples, "
        f"every [hem] value scattered by {100 * a.rsd:g} % (seed {a.seed})"
    )
    print(f"as drawn: improvement {exact['improvement_percent'][0]:.2f} % ({j0:.6e} {exact['objective_unit']} to {exact['objective'][0]:.6e})")
    print(summary("against the nominal baseline", 100.0 * (j0 - j) / j0))
    print(summary("against each sample's own baseline", r["improvement_percent"][:, 0]))
    print(f"wall time {wall:.1f} s on {threads} worker thread(s)")


if __name__ == "__main__":
    main()
