"""The CPU time of one simulated second of a 1 mm, 50 Hz sine: the FMU in
Co-Simulation and in Model Exchange (FMPy's CVODE) driven from Python, against
``hemopt dynstiff``'s own integration of the same mount (its CPU time over the
cycles it integrated, scaled to 50 cycles; process start-up included). A
measurement for ``docs/fmu.md``, not a test:

    target/python-venv/bin/python fmu/tests/cost.py HEMOPT FMU
"""

import json
import math
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))

from fmpy import extract, read_model_description  # noqa: E402

import mount  # noqa: E402

F, X = 50.0, 1e-3


def one_second_cs(fmu, n):
    s = fmu.slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    w, h = 2 * math.pi * F, 1 / (F * n)
    x, v = fmu.vr["x"], fmu.vr["v"]
    t0 = time.process_time()
    for k in range(int(F) * n):
        t = k * h
        sn, cs = math.sin(w * t), math.cos(w * t)
        s.setReal([x, v], [X * sn, X * w * cs])
        s.setRealInputDerivatives(
            [x, x, v, v], [1, 2, 1, 2], [X * w * cs, -X * w * w * sn, -X * w * w * sn, -X * w**3 * cs]
        )
        s.doStep(t, h)
        s.getReal([fmu.vr["F_T"]])
    cpu = time.process_time() - t0
    s.terminate()
    s.freeInstance()
    return cpu


def one_second_me(fmu):
    saved = mount.SAMPLES, mount.MAX_CYCLES, mount.NEED
    mount.SAMPLES, mount.MAX_CYCLES, mount.NEED = 128, int(F), 10**9
    t0 = time.process_time()
    mount.model_exchange(fmu, F, X)
    cpu = time.process_time() - t0
    mount.SAMPLES, mount.MAX_CYCLES, mount.NEED = saved
    return cpu


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    hemopt, path = sys.argv[1], sys.argv[2]
    fmu = mount.Fmu(path, extract(path), read_model_description(path))
    print("one simulated second of a 1 mm, 50 Hz sine (CPU seconds):")
    for n in (64, 128, 256):
        print(f"  Co-Simulation through FMPy, {n} steps a cycle: {one_second_cs(fmu, n):.3f}")
    print(f"  Model Exchange, FMPy's CVODE, rtol {mount.RTOL}: {one_second_me(fmu):.3f}")
    with tempfile.TemporaryDirectory() as tmp:
        runs = []
        for _ in range(3):
            c0 = children_cpu()
            out = subprocess.run(
                [hemopt, "dynstiff", "--json", "--amplitude-mm", "1", "--fmin", "50",
                 "--fmax", "51", "--points", "1", "--out", f"{tmp}/d.svg"],
                check=True, capture_output=True, text=True,
            ).stdout
            runs.append((children_cpu() - c0, json.loads(out)["points"][0]["cycles"]))
        cpu, cycles = min(runs)
        c0 = children_cpu()
        subprocess.run([hemopt, "config", "--print-default"], check=True, capture_output=True)
        start = children_cpu() - c0
        print(
            f"  hemopt dynstiff: {cpu:.3f} for {cycles} cycles, so {cpu * F / cycles:.3f} for 50"
            f" ({(cpu - start) * F / cycles:.3f} without the {start:.3f} of starting hemopt)"
        )


if __name__ == "__main__":
    main()
