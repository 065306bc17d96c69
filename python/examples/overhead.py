"""What a call from Python costs beside the work, and a batch on two cores
(docs/python.md, "Cost").

    python overhead.py --hemopt target/release/hemopt

1. One evaluation (model No. 3, the paper's optimum of Table I against the
   baseline, the configured run-up), ``--repeat`` times: the CPU time of
   ``hemopt.evaluate`` from Python (this process's, on one hemopt thread)
   and the CPU time of the same evaluation as ``hemopt objective --json``
   (a process each, started by Python; its user and system time). Medians:
   CPU time, since the machine may be shared.
2. 64 designs (drawn in the design box, seed 1) in one ``hemopt.evaluate``,
   on one thread and on two: wall time and the process's CPU time.
"""

from __future__ import annotations

import argparse
import os
import resource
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
    cmd = [a.hemopt, "objective", "--model", str(a.model), "--ratios", ratios, "--json"]
    for _ in range(a.repeat):
        c0 = time.process_time()
        r = hemopt.evaluate(cfg, a.model, [PAPER_OPTIMUM], measures=True, threads=1)
        calls.append(time.process_time() - c0)
        work.append(r["finished_unix_s"] - r["started_unix_s"])
        u0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(cmd, check=True, capture_output=True)
        u1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cli.append((u1.ru_utime - u0.ru_utime) + (u1.ru_stime - u0.ru_stime))
    m = statistics.median
    print(
        f"one evaluation, model No. {a.model} (the design and the baseline), median of {a.repeat}: "
        f"hemopt.evaluate {1e3 * m(calls):.1f} ms CPU (its work {1e3 * m(work):.1f} ms wall); "
        f"hemopt objective {1e3 * m(cli):.1f} ms CPU (a process: start, configuration, output); "
        f"difference {1e3 * (m(calls) - m(cli)):+.1f} ms CPU"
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
