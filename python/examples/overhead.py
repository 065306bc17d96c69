"""What a call from Python costs beside the work, and a batch on two cores
(docs/python.md, "Cost").

    python overhead.py --hemopt target/release/hemopt

1. One evaluation (model No. 3, the paper's optimum of Table I against the
   baseline, the configured run-up), ``--repeat`` times: the wall time of
   ``hemopt.evaluate`` from Python, the part of it hemopt worked (its
   ``started_unix_s`` to ``finished_unix_s``), and the wall time of the same
   evaluation as ``hemopt objective`` (a process each, started by Python).
   Medians.
2. 64 designs (drawn in the design box, seed 1) in one ``hemopt.evaluate``,
   on one thread and on two: wall time and the process's CPU time.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import time

import numpy as np

import hemopt

PAPER_OPTIMUM = [0.51, 1.41, 0.68, 0.91, 0.72]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hemopt", default="hemopt", help="the hemopt binary, built in the same profile")
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--model", type=int, default=3)
    a = ap.parse_args()
    cfg = hemopt.Config.default()
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (a shared machine)")

    calls, work, cli = [], [], []
    ratios = ",".join(repr(r) for r in PAPER_OPTIMUM)
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = hemopt.evaluate(cfg, a.model, [PAPER_OPTIMUM], measures=True)
        calls.append(time.perf_counter() - t0)
        work.append(r["finished_unix_s"] - r["started_unix_s"])
        t0 = time.perf_counter()
        subprocess.run(
            [a.hemopt, "objective", "--model", str(a.model), "--ratios", ratios, "--json"],
            check=True,
            capture_output=True,
        )
        cli.append(time.perf_counter() - t0)
    m = statistics.median
    print(
        f"one evaluation, model No. {a.model} (design and baseline), median of {a.repeat}: "
        f"hemopt.evaluate {1e3 * m(calls):.2f} ms wall, of which hemopt worked {1e3 * m(work):.2f} ms "
        f"(overhead {1e3 * m(c - w for c, w in zip(calls, work)):.2f} ms); "
        f"hemopt objective {1e3 * m(cli):.2f} ms wall"
    )

    designs = np.random.default_rng(1).uniform(0.5, 2.0, size=(64, 5))
    runs = {}
    for threads in (1, 2):
        c0, t0 = time.process_time(), time.perf_counter()
        out = hemopt.evaluate(cfg, a.model, designs, threads=threads)
        runs[threads] = (time.perf_counter() - t0, time.process_time() - c0, out)
    (w1, c1, o1), (w2, c2, o2) = runs[1], runs[2]
    assert o1.tobytes() == o2.tobytes()
    print(
        f"64 designs, model No. {a.model}: one thread {w1:.2f} s wall, {c1:.2f} CPU-s; "
        f"two threads {w2:.2f} s wall, {c2:.2f} CPU-s; speed-up {w1 / w2:.2f} (wall)"
    )
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
