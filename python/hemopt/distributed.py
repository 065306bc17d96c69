"""hemopt over a Dask cluster: the same evaluations as ``hemopt.evaluate``,
split over a ``distributed.Client``'s workers.

- ``evaluate(client, config, designs, model, duty)``: one configuration, many
  designs. The designs are split over the workers in proportion to their
  threads; each worker runs its share as one hemopt batch with one hemopt
  thread per worker thread (so a worker of 4 threads on 4 cores runs 4
  designs at a time). The result equals ``hemopt.evaluate`` in one process bit
  for bit.
- ``evaluate_configs(client, configs, designs, model, duty)``: many
  configurations (a Monte Carlo over production tolerances, a sweep of a
  vehicle parameter), the same designs in each: one task per configuration,
  each on one hemopt thread, scheduled by Dask.

What goes to the workers is plain data: each configuration as its TOML text,
the designs as a numpy array; each worker imports ``hemopt`` itself (install
the package on every machine of the cluster). Each part of a split runs the
baseline once beside its designs, so a split over ``w`` workers costs ``w - 1``
baseline runs more than one process does.

The same code runs on a batch-scheduled cluster through ``dask-jobqueue``
(``SLURMCluster``, ``PBSCluster``): docs/python.md.
"""

from __future__ import annotations

import re
from typing import Any, Sequence

import numpy as np

from . import Config, HemoptError, InputError, _native
from . import evaluate as _evaluate

__all__ = ["evaluate", "evaluate_configs"]

_DESIGN = re.compile(r"^designs\[(\d+)\]")

# The entries of a measures dict that hold one value per design; the others
# (the baseline's objective, the unit, the signal, the times) are per batch.
_PER_DESIGN = (
    "objective",
    "improvement_percent",
    "peak",
    "wk_rms",
    "wk_peak",
    "shake_rms_mm",
    "mount_relative_motion_rms_mm",
    "mount_relative_motion_peak_mm",
)


def _toml(config: Config | str) -> str:
    if isinstance(config, Config):
        return config.to_toml()
    if isinstance(config, str):
        return config
    raise InputError(f"config: give a hemopt.Config or its TOML text, not {type(config).__name__}")


def _part(text: str, model: int, designs: np.ndarray, duty: str, first: int, threads: int | None) -> Any:
    """One worker's share: ``designs`` (rows ``first`` on of the whole) as one
    batch on ``threads`` hemopt threads (default: the worker's own)."""
    if threads is None:
        try:
            from distributed import get_worker

            threads = get_worker().state.nthreads
        except (ImportError, ValueError, AttributeError):
            threads = 1
    cfg = Config.from_toml(text)
    try:
        return _evaluate(cfg, model, designs, duty, measures=True, threads=threads)
    except (InputError, HemoptError) as e:
        # Name the design by its row in the whole array, not in this share.
        message = _DESIGN.sub(lambda m: f"designs[{int(m.group(1)) + first}]", str(e), count=1)
        raise type(e)(message) from None


def _shares(n: int, weights: Sequence[int]) -> list[tuple[int, int]]:
    """``[start, end)`` of each of ``len(weights)`` consecutive shares of ``n``
    rows, in proportion to ``weights`` (the largest remainders rounded up)."""
    total = sum(weights)
    exact = [n * w / total for w in weights]
    sizes = [int(x) for x in exact]
    order = sorted(range(len(weights)), key=lambda i: exact[i] - sizes[i], reverse=True)
    for i in order[: n - sum(sizes)]:
        sizes[i] += 1
    out, start = [], 0
    for s in sizes:
        out.append((start, start + s))
        start += s
    return out


def _merge(parts: list[dict]) -> dict:
    first = parts[0]
    out = {k: v for k, v in first.items() if k not in _PER_DESIGN}
    for k in _PER_DESIGN:
        out[k] = np.concatenate([p[k] for p in parts], axis=0)
    out["started_unix_s"] = min(p["started_unix_s"] for p in parts)
    out["finished_unix_s"] = max(p["finished_unix_s"] for p in parts)
    return out


def evaluate(
    client: Any,
    config: Config | str,
    designs: Any,
    model: int,
    duty: str = "run-up",
    *,
    measures: bool = False,
) -> Any:
    """``hemopt.evaluate(config, model, designs, duty)`` split over the
    workers of the Dask ``client``: the ``(n,)`` objectives, or with
    ``measures=True`` the dict of every measure (as ``hemopt.evaluate`` gives
    them, ``started_unix_s`` the earliest start and ``finished_unix_s`` the
    latest end of the parts). The arguments are checked here first, so bad
    input raises ``hemopt.InputError`` before anything is sent.
    """
    text = _toml(config)
    cfg = config if isinstance(config, Config) else Config.from_toml(text)
    designs = np.ascontiguousarray(designs, dtype=np.float64)
    _native._check(cfg, model, designs, duty)
    workers = client.scheduler_info().get("workers", {})
    if not workers:
        raise HemoptError("the Dask client has no workers: start some, or wait for them (client.wait_for_workers)")
    addresses = sorted(workers)
    threads = [max(1, int(workers[a].get("nthreads", 1))) for a in addresses]
    n = designs.shape[0]
    futures: list[Any] = []
    for address, nthreads, (lo, hi) in zip(addresses, threads, _shares(n, threads)):
        if hi == lo and (futures or n > 0):
            continue
        futures.append(
            client.submit(
                _part,
                text,
                model,
                designs[lo:hi],
                duty,
                lo,
                None,
                workers=[address],
                allow_other_workers=True,
                pure=False,
            )
        )
    r = _merge(client.gather(futures))
    return r if measures else r["objective"]


def evaluate_configs(
    client: Any,
    configs: Sequence[Config | str],
    designs: Any,
    model: int,
    duty: str = "run-up",
) -> dict:
    """The same ``designs`` under each of ``configs``, one Dask task per
    configuration on one hemopt thread: the measures of ``hemopt.evaluate``
    stacked along a first axis of ``len(configs)`` (``objective`` of shape
    ``(len(configs), n)``, ``baseline_objective`` of ``(len(configs),)``, …;
    ``objective_unit`` and ``signal`` once)."""
    texts = [_toml(c) for c in configs]
    if not texts:
        raise InputError("configs: give at least one configuration")
    designs = np.ascontiguousarray(designs, dtype=np.float64)
    first = configs[0] if isinstance(configs[0], Config) else Config.from_toml(texts[0])
    _native._check(first, model, designs, duty)
    futures = [
        client.submit(_part, t, model, designs, duty, 0, 1, pure=False) for t in texts
    ]
    parts = client.gather(futures)
    out: dict = {}
    for k, v in parts[0].items():
        if isinstance(v, str):
            out[k] = v
        else:
            out[k] = np.stack([np.asarray(p[k]) for p in parts])
    return out
