"""Both interfaces on a shaker against ``hemopt dynstiff``, and against each
other: ``|K|`` to 2e-3 relative and the loss angle to 2e-3 rad (0.11°)."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

import mount

#: hemopt dynstiff's log-spaced points: 1, 6.30, 39.7 and 250 Hz.
FMIN, FMAX, POINTS = 1.0, 250.0, 4
AMPLITUDES_MM = (1.0, 0.05)
TOL = 2e-3


@pytest.fixture(scope="module")
def reference(hemopt, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("dynstiff")
    return {a: mount.dynstiff(hemopt, a, FMIN, FMAX, POINTS, tmp) for a in AMPLITUDES_MM}


def check(what, k, ref, tol=TOL):
    dk, da, ok = mount.agree(k, ref, tol)
    assert ok, (
        f"{what}: |K| {abs(k):.1f} N/m against {abs(ref):.1f} N/m (relative {dk:.1e}), "
        f"loss angle {math.degrees(mount.loss_angle(k)):.3f}° against "
        f"{math.degrees(mount.loss_angle(ref)):.3f}° ({da:.1e} rad)"
    )


@pytest.mark.parametrize("amplitude_mm", AMPLITUDES_MM)
@pytest.mark.parametrize("point", range(POINTS))
def test_both_interfaces_give_hemopts_dynamic_stiffness(fmu, reference, amplitude_mm, point):
    f, k_ref, _ = reference[amplitude_mm][point]
    x = amplitude_mm * 1e-3
    k_cs, n_cs = mount.cosim(fmu, f, x)
    k_me, n_me = mount.model_exchange(fmu, f, x)
    assert n_cs < mount.MAX_CYCLES and n_me < mount.MAX_CYCLES, "steady"
    where = f"{f:.2f} Hz, {amplitude_mm} mm"
    check(f"Co-Simulation at {where}", k_cs, k_ref)
    check(f"Model Exchange at {where}", k_me, k_ref)
    check(f"Model Exchange against Co-Simulation at {where}", k_me, k_cs)


def test_fmpys_own_master_holds_the_inputs_and_lags_as_predicted(fmu, fmu_path, reference):
    """``fmpy.simulate_fmu`` (Co-Simulation, inputs held over each step, 256
    steps a cycle): the recorded force at ``t_k+1`` has the rubber's ``K_r x +
    C_r v`` of ``t_k`` (a delay of one step, ``e^(-iwh)``) and the fluid driven
    by a held ``v`` (half a step, ``sinc(wh/2) e^(-iwh/2)``): that is what the
    exact loop's ``K`` becomes, and it lags it by ``wh/2`` = 0.7° of loss angle."""
    f, _, _ = reference[AMPLITUDES_MM[1]][2]
    x = AMPLITUDES_MM[1] * 1e-3
    k_exact, cycles = mount.cosim(fmu, f, x)
    start = {v.name: float(v.start) for v in fmu.md.modelVariables if v.name in ("k_r", "c_r")}
    w, n = 2 * math.pi * f, 256
    h = 1 / (f * n)
    rubber = complex(start["k_r"], w * start["c_r"])
    held = rubber * np.exp(-1j * w * h) + (k_exact - rubber) * np.sinc(w * h / 2 / np.pi) * np.exp(
        -0.5j * w * h
    )
    t = np.arange(cycles * n + 1) * h
    signals = np.zeros(len(t), dtype=[("time", float), ("x", float), ("v", float)])
    signals["time"] = t
    signals["x"] = x * np.sin(w * t)
    signals["v"] = x * w * np.cos(w * t)
    result = simulate_fmu(
        str(fmu_path),
        fmi_type="CoSimulation",
        stop_time=t[-1],
        output_interval=h,
        input=signals,
        relative_tolerance=mount.RTOL,
        output=["F_T"],
    )
    last = result[-n:]
    k = mount.harmonic(last["time"], last["F_T"], w, x)
    check("simulate_fmu against the held-input prediction", k, complex(held), tol=5e-4)
    lag = mount.loss_angle(k_exact) - mount.loss_angle(k)
    assert lag > 0.5 * math.pi / n, f"lag {lag:.2e} rad"
