"""The mount FMU driven as a shaker drives a mount, through FMPy.

Both interfaces run from the fluid at rest with ``x = X sin(wt)``, ``v = X w
cos(wt)`` (the protocol of ``hemopt dynstiff``), sampling the force ``F_T``
``n`` times a cycle, cycle after cycle until the first harmonic of consecutive
cycles agrees to ``steady`` (relative) ``need`` times in a row:

- Co-Simulation: FMPy's ``FMU2Slave``, one ``fmi2DoStep`` per sample, ``x``
  and ``v`` set exactly at each communication point with the derivatives of
  their paths (``x``: 1st, ``v``: 1st and 2nd) by ``fmi2SetRealInputDerivatives``;
- Model Exchange: FMPy's ``FMU2Model`` integrated by FMPy's CVODE solver
  (``fmpy.sundials.CVodeSolver``, BDF, absolute tolerances = relative tolerance
  x each state's nominal), the inputs set exactly at every time CVODE asks for
  (FMPy's own ``simulate_fmu`` holds them between output points).

The dynamic stiffness is ``K = (2/n) sum F_T (sin wt + i cos wt) / X`` over
the last cycle: ``|K|`` and the loss angle ``atan2(K'', K')``.
"""

import ctypes
import json
import math
import subprocess

import numpy as np
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.sundials import CVodeSolver

#: Samples of the force per cycle.
SAMPLES = 128
#: Relative change of the first harmonic between cycles that counts as steady.
STEADY = 1e-4
#: Cycles in a row that must be steady.
NEED = 2
#: The most cycles run.
MAX_CYCLES = 120
#: The relative tolerance given to both interfaces.
RTOL = 1e-6


#: What the FMUs gave the logger: (status, category, message).
MESSAGES = []


def _log(_env, _name, status, category, message):
    MESSAGES.append((status, category.decode(), message.decode()))


def _callbacks():
    """One set of callbacks for the whole run: FMPy's logger proxy (which
    formats the FMU's printf-style message) keeps the last logger it was given
    in one place, so each new set would leave the earlier instances' logger
    dangling."""
    from fmpy.logging import addLoggerProxy

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(_log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(ctypes.byref(cb))
    return cb


CALLBACKS = _callbacks()


class Fmu:
    """An FMU extracted once: its model description and value references."""

    def __init__(self, path, unzipdir, model_description):
        self.path = path
        self.unzipdir = unzipdir
        self.md = model_description
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.messages = MESSAGES
        self.callbacks = CALLBACKS

    def slave(self):
        """A new, instantiated Co-Simulation instance (FMPy's ``freeInstance``
        unloads the library, so each run has its own)."""
        fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="cs",
        )
        fmu.instantiate(callbacks=self.callbacks)
        return fmu

    def model(self):
        """A new, instantiated Model Exchange instance."""
        fmu = FMU2Model(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.modelExchange.modelIdentifier,
            instanceName="me",
        )
        fmu.instantiate(callbacks=self.callbacks)
        return fmu


def harmonic(t, f, w, amplitude):
    """The complex stiffness ``K' + i K''`` (N/m) of one cycle's samples."""
    t = np.asarray(t)
    f = np.asarray(f)
    n = len(t)
    return complex(
        2 * np.sum(f * np.sin(w * t)) / n / amplitude,
        2 * np.sum(f * np.cos(w * t)) / n / amplitude,
    )


def loss_angle(k):
    """The loss angle (rad) of a complex stiffness."""
    return math.atan2(k.imag, k.real)


class Steady:
    """Cycles until the first harmonic is steady."""

    def __init__(self):
        self.prev = None
        self.run = 0
        self.cycles = 0

    def done(self, k):
        self.cycles += 1
        if self.prev is not None and abs(k - self.prev) <= STEADY * abs(k):
            self.run += 1
        else:
            self.run = 0
        self.prev = k
        return self.run >= NEED


def cosim(fmu, f, amplitude, parameters=None, rtol=RTOL):
    """``K`` (N/m) and the cycles run, through Co-Simulation."""
    s = fmu.slave()
    try:
        s.setupExperiment(tolerance=rtol, startTime=0.0)
        if parameters:
            set_parameters(fmu, s, parameters)
        s.enterInitializationMode()
        s.exitInitializationMode()
        w = 2 * math.pi * f
        h = 1 / (f * SAMPLES)
        x, v = fmu.vr["x"], fmu.vr["v"]
        force = fmu.vr["F_T"]
        steady = Steady()
        k = 0
        while True:
            ts, fs = [], []
            for _ in range(SAMPLES):
                t = k * h
                sn, cs = math.sin(w * t), math.cos(w * t)
                s.setReal([x, v], [amplitude * sn, amplitude * w * cs])
                s.setRealInputDerivatives(
                    [x, v, v],
                    [1, 1, 2],
                    [amplitude * w * cs, -amplitude * w * w * sn, -amplitude * w**3 * cs],
                )
                s.doStep(t, h)
                k += 1
                t = k * h
                s.setReal([x, v], [amplitude * math.sin(w * t), amplitude * w * math.cos(w * t)])
                ts.append(t)
                fs.append(s.getReal([force])[0])
            K = harmonic(ts, fs, w, amplitude)
            if steady.done(K) or steady.cycles >= MAX_CYCLES:
                return K, steady.cycles
    finally:
        s.terminate()
        s.freeInstance()


def max_order(f):
    """The highest BDF order CVODE may use at ``f`` Hz: 2 (A-stable) for slow
    excitations, whose long steps would meet the bell passage's lightly
    damped 1 kHz mode outside higher orders' stability region; 5 otherwise."""
    return 2 if f < 2 else 5


def model_exchange(fmu, f, amplitude, parameters=None, rtol=RTOL):
    """``K`` (N/m) and the cycles run, through Model Exchange and CVODE."""
    from fmpy.sundials.libraries import sundials_cvode

    m = fmu.model()
    try:
        m.setupExperiment(startTime=0.0)
        if parameters:
            set_parameters(fmu, m, parameters)
        m.enterInitializationMode()
        m.exitInitializationMode()
        m.newDiscreteStates()
        m.enterContinuousTimeMode()
        w = 2 * math.pi * f
        h = 1 / (f * SAMPLES)
        xv = [fmu.vr["x"], fmu.vr["v"]]
        force = fmu.vr["F_T"]

        def set_time(t):
            m.setTime(t)
            m.setReal(xv, [amplitude * math.sin(w * t), amplitude * w * math.cos(w * t)])

        solver = CVodeSolver(
            nx=fmu.md.numberOfContinuousStates,
            nz=0,
            get_x=m.getContinuousStates,
            set_x=m.setContinuousStates,
            get_dx=m.getDerivatives,
            get_z=m.getEventIndicators,
            get_nominals=m.getNominalsOfContinuousStates,
            set_time=set_time,
            input=None,
            startTime=0.0,
            relativeTolerance=rtol,
            maxNumSteps=1_000_000,
        )
        set_max_ord = sundials_cvode.CVodeSetMaxOrd
        set_max_ord.argtypes = [ctypes.c_void_p, ctypes.c_int]
        assert set_max_ord(solver.cvode_mem, max_order(f)) == 0
        steady = Steady()
        k = 0
        while True:
            ts, fs = [], []
            for _ in range(SAMPLES):
                k += 1
                t = k * h
                solver.step(t - h, t)
                set_time(t)
                m.completedIntegratorStep()
                ts.append(t)
                fs.append(m.getReal([force])[0])
            K = harmonic(ts, fs, w, amplitude)
            if steady.done(K) or steady.cycles >= MAX_CYCLES:
                return K, steady.cycles
    finally:
        m.terminate()
        m.freeInstance()


def set_parameters(fmu, instance, parameters):
    """Set ``{name: value}`` through ``fmi2SetReal`` (``bell`` through
    ``fmi2SetBoolean``, ``decoupler`` by its item name through
    ``fmi2SetInteger``)."""
    for name, value in parameters.items():
        vr = fmu.vr[name]
        if name == "bell":
            instance.setBoolean([vr], [bool(value)])
        elif name == "decoupler":
            (decoupler,) = [t for t in fmu.md.typeDefinitions if t.name == "Decoupler"]
            (item,) = [i for i in decoupler.items if i.name == value]
            instance.setInteger([vr], [int(item.value)])
        else:
            instance.setReal([vr], [float(value)])


def dynstiff(hemopt, amplitude_mm, fmin, fmax, points, tmp, config=None):
    """``hemopt dynstiff --json``: ``{frequency: K}`` (N/m) and the points."""
    cmd = [str(hemopt)]
    if config is not None:
        cmd += ["--config", str(config)]
    cmd += [
        "dynstiff",
        "--json",
        "--amplitude-mm",
        repr(amplitude_mm),
        "--fmin",
        repr(fmin),
        "--fmax",
        repr(fmax),
        "--points",
        str(points),
        "--out",
        str(tmp / "dynstiff.svg"),
    ]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    pts = json.loads(out)["points"]
    return [
        (p["frequency_hz"], complex(p["storage_n_per_m"], p["loss_n_per_m"]), p) for p in pts
    ]


def agree(k, reference, tol):
    """Relative ``|K|`` difference and loss-angle difference (rad), and
    whether both are within ``tol``."""
    dk = abs(abs(k) / abs(reference) - 1)
    da = abs(loss_angle(k) - loss_angle(reference))
    return dk, da, dk <= tol and da <= tol
