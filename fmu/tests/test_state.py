"""Saved states and partial derivatives through FMPy."""

import math
from ctypes import c_double

import pytest

import mount


def run(s, fmu, t0, steps, h=2e-4, f=40.0):
    w = 2 * math.pi * f
    x, v = fmu.vr["x"], fmu.vr["v"]
    out = []
    for k in range(steps):
        t = t0 + k * h
        s.setReal([x, v], [1e-3 * math.sin(w * t), 1e-3 * w * math.cos(w * t)])
        s.setRealInputDerivatives([v], [1], [-1e-3 * w * w * math.sin(w * t)])
        s.doStep(t, h)
        out.append(s.getReal([fmu.vr["F_T"], fmu.vr["x_d"]]))
    return out


def test_a_saved_state_takes_the_run_back(fmu):
    s = fmu.slave()
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        run(s, fmu, 0.0, 50)
        state = s.getFMUstate()
        first = run(s, fmu, 50 * 2e-4, 50)
        s.setFMUstate(state)
        assert run(s, fmu, 50 * 2e-4, 50) == first, "the same run from the same state"
        blob = s.serializeFMUstate(state)
        s.freeFMUstate(state)
        s.reset()
        again = s.deSerializeFMUstate(blob)
        s.setFMUstate(again)
        third = run(s, fmu, 50 * 2e-4, 50)
        s.freeFMUstate(again)
        for a, b in zip(first, third):
            # the integrator's step size is not serialized: equal to the tolerance
            assert a == pytest.approx(b, rel=1e-4, abs=1e-9)
    finally:
        s.terminate()
        s.freeInstance()


def test_directional_derivatives_are_the_jacobian(fmu):
    m = fmu.model()
    try:
        m.setupExperiment()
        m.enterInitializationMode()
        m.exitInitializationMode()
        m.newDiscreteStates()
        m.enterContinuousTimeMode()
        states = [v for v in fmu.md.modelVariables if v.nominal is not None]
        ders = [v for v in fmu.md.modelVariables if v.name.startswith("der(")]
        s0 = [0.3 * float(v.nominal) * (-1) ** i for i, v in enumerate(states)]
        m.setReal([fmu.vr["x"], fmu.vr["v"]], [2e-4, 0.03])
        x = (c_double * 7)(*s0)
        m.setContinuousStates(x, 7)

        def f():
            d = (c_double * 7)()
            m.getDerivatives(d, 7)
            return list(d)

        base = f()
        nominal = [float(v.nominal) for v in states]
        analytic, numeric = [], []
        for j, sj in enumerate(states):
            analytic.append(
                m.getDirectionalDerivative([d.valueReference for d in ders], [sj.valueReference], [1.0])
            )
            h = 1e-7 * nominal[j]
            shifted = list(s0)
            shifted[j] += h
            m.setContinuousStates((c_double * 7)(*shifted), 7)
            numeric.append([(a - b) / h for a, b in zip(f(), base)])
            m.setContinuousStates(x, 7)
        # each entry against its row's largest, both in the states' nominal units
        for i, der in enumerate(ders):
            row = max(abs(analytic[j][i]) * nominal[j] for j in range(7))
            for j, sj in enumerate(states):
                a, b = analytic[j][i] * nominal[j], numeric[j][i] * nominal[j]
                assert abs(a - b) <= 1e-5 * row, (der.name, sj.name, a, b)
        assert analytic[1][0] == 0.0 and analytic[4][1] != 0.0, "the sparsity of eqs. (1)-(6)"
    finally:
        m.terminate()
        m.freeInstance()
