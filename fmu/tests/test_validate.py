"""The FMU as FMPy's validator and a careful reader see it, and the command
that writes it."""

import subprocess
import zipfile

import pytest
from fmpy.validation import validate_fmu


def test_fmpy_finds_no_problem(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_the_fmu_holds_both_interfaces_and_its_library(fmu, fmu_path):
    md = fmu.md
    assert md.fmiVersion == "2.0"
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "hemopt_mount"
    assert md.modelExchange.providesDirectionalDerivative
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canInterpolateInputs
    assert md.numberOfContinuousStates == 7
    names = zipfile.ZipFile(fmu_path).namelist()
    assert "binaries/linux64/hemopt_mount.so" in names
    assert "resources/hemopt-mount.txt" in names


def test_start_values_and_resources_are_the_same_values(fmu, fmu_path):
    text = zipfile.ZipFile(fmu_path).read("resources/hemopt-mount.txt").decode()
    resource = dict(
        line.split(" = ", 1) for line in text.splitlines() if line and not line.startswith("#")
    )
    assert resource["guid"] == fmu.md.guid
    params = [v for v in fmu.md.modelVariables if v.causality == "parameter"]
    assert len(params) == 24 + 2 + 2  # the [hem] reals, the two tolerances, bell, decoupler
    for v in params:
        if v.type == "Real":
            assert float(v.start) == float(resource[v.name]), v.name
            assert float(v.min) <= float(v.start) <= float(v.max), v.name
            assert v.name in ("cs_rtol", "cs_atol") or v.unit, v.name
    assert resource["bell"] == "true"
    assert resource["decoupler"] == "nonlinear"


def test_states_have_the_nominal_values_of_a_millimetre_stroke(fmu):
    states = {v.name: v for v in fmu.md.modelVariables if v.name in ("p_1", "q_i", "x_d")}
    nominal = {k: float(v.nominal) for k, v in states.items()}
    # A_p x / C_1 with A_p = 3e-3 m², C_1 = 2.06e-11 m⁵/N; A_p x 2π 50 Hz; X_d-max
    assert nominal["p_1"] == pytest.approx(3e-3 * 1e-3 / 2.06e-11, rel=1e-12)
    assert nominal["q_i"] == pytest.approx(3e-3 * 1e-3 * 2 * 3.141592653589793 * 50, rel=1e-12)
    assert nominal["x_d"] == 0.5e-3
    m = fmu.model()
    try:
        m.setupExperiment()
        m.enterInitializationMode()
        m.exitInitializationMode()
        from ctypes import c_double

        buf = (c_double * 7)()
        m.getNominalsOfContinuousStates(buf, 7)
        order = [v.name for v in fmu.md.modelVariables if v.nominal is not None]
        for name, value in zip(order, buf):
            xml = next(v for v in fmu.md.modelVariables if v.name == name)
            assert float(xml.nominal) == value, name
    finally:
        m.terminate()
        m.freeInstance()


def test_hemopt_fmu_refuses_what_is_not_an_fmu(hemopt, library, tmp_path):
    for args in (
        ["fmu", "--out", str(tmp_path / "mount.zip"), "--library", str(library)],
        ["fmu", "--out", str(tmp_path / "mount.fmu"), "--library", str(hemopt)],
    ):
        r = subprocess.run([str(hemopt), *args], capture_output=True, text=True)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and ("--out" in lines[0] or "--library" in lines[0]), lines
    assert list(tmp_path.iterdir()) == [], "nothing written"
