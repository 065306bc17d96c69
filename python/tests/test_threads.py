"""The GIL is released while hemopt works, and Ctrl-C stops a long call."""

from __future__ import annotations

import _thread
import signal
import threading
import time

import numpy as np

import hemopt

PAPER_G = [0.51, 1.41, 0.68, 0.91, 0.72]


def test_two_python_threads_evaluate_at_the_same_time():
    # Each call's work (the design and the baseline, on one hemopt thread of
    # its own) is stamped where it runs, after the GIL was released. Were the
    # GIL held, the second call could only start after the first had ended:
    # the two intervals could not overlap. On a loaded machine a thread may
    # be scheduled late, so three tries; one overlap proves it.
    cfg = hemopt.Config.default()
    overlaps = []
    for _ in range(3):
        barrier = threading.Barrier(2)
        out: list = [None, None]

        def call(k: int) -> None:
            barrier.wait()
            out[k] = hemopt.evaluate(cfg, 3, [PAPER_G], measures=True, threads=1)

        ts = [threading.Thread(target=call, args=(k,)) for k in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        a, b = out
        assert a["objective"].tobytes() == b["objective"].tobytes()
        start = max(a["started_unix_s"], b["started_unix_s"])
        end = min(a["finished_unix_s"], b["finished_unix_s"])
        overlaps.append(end - start)
        if end > start:
            break
    assert max(overlaps) > 0, f"the two calls ran one after the other: overlaps {overlaps} s"


def test_the_main_thread_runs_python_while_evaluate_works_in_another():
    cfg = hemopt.Config.default()
    done = threading.Event()
    result: dict = {}

    def work() -> None:
        result["r"] = hemopt.evaluate(cfg, 3, [PAPER_G] * 4, measures=True, threads=1)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = []
    while not done.is_set():
        ticks.append(time.time())
        time.sleep(0.001)
    t.join()
    r = result["r"]
    during = [x for x in ticks if r["started_unix_s"] < x < r["finished_unix_s"]]
    assert during, "no Python ran in the main thread while the work ran"


def test_ctrl_c_stops_a_long_evaluate():
    # 2000 designs of the full run-up: minutes of work. Ctrl-C (simulated
    # with interrupt_main, as the terminal's SIGINT is) after 0.3 s.
    # Python's own SIGINT handler, as in a terminal: a process started with
    # SIGINT ignored (a background job of a shell without job control) has
    # none, and interrupt_main then does nothing.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    cfg = hemopt.Config.default()
    designs = np.tile(PAPER_G, (2000, 1))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    try:
        hemopt.evaluate(cfg, 3, designs)
    except KeyboardInterrupt:
        elapsed = time.monotonic() - t0
    else:
        raise AssertionError("the batch ran to its end")
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    # Stopped between designs: within a few designs' time of the signal, far
    # from the minutes of the whole batch.
    assert elapsed < 20, elapsed
    # And the package still works.
    assert hemopt.evaluate(cfg, 3, [[1.0] * 5]).shape == (1,)
