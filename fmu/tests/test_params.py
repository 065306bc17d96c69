"""Parameters through the FMU act as the same ``[hem]`` keys do; a value out
of range is refused with the message ``[hem]`` gives, and nothing breaks."""

import subprocess

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

import mount

FREQUENCY_HZ = 12.0
AMPLITUDE_MM = 1.0


def toml(changes):
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return f'"{v}"'
        return repr(v)

    return "[hem]\n" + "".join(f"{k} = {value(v)}\n" for k, v in changes.items())


@pytest.mark.parametrize(
    "changes",
    [
        {"k_r": 620.0e3, "i_i": 4.0e6},
        {"decoupler": "locked", "bell": False},
    ],
    ids=["reals", "switches"],
)
def test_a_parameter_set_through_the_fmu_acts_as_its_hem_key(
    fmu, hemopt, library, tmp_path, changes
):
    config = tmp_path / "mount.toml"
    config.write_text(toml(changes))
    f, x = FREQUENCY_HZ, AMPLITUDE_MM * 1e-3
    ((_, k_default, _),) = mount.dynstiff(hemopt, AMPLITUDE_MM, f, 2 * f, 1, tmp_path)
    ((_, k_config, _),) = mount.dynstiff(hemopt, AMPLITUDE_MM, f, 2 * f, 1, tmp_path, config)
    # the change is large against the tolerance
    assert abs(k_config - k_default) > 0.05 * abs(k_default)
    k_set, _ = mount.cosim(fmu, f, x, parameters=changes)
    dk, da, ok = mount.agree(k_set, k_config, 2e-3)
    assert ok, (dk, da)
    # the same mount written into an FMU with --config: its resources carry it
    other = tmp_path / "configured.fmu"
    subprocess.run(
        [str(hemopt), "--config", str(config), "fmu", "--out", str(other), "--library", str(library)],
        check=True,
        capture_output=True,
    )
    md = read_model_description(str(other))
    starts = {v.name: v.start for v in md.modelVariables}
    for k, v in changes.items():
        if isinstance(v, float):
            assert float(starts[k]) == v
    configured = mount.Fmu(other, extract(str(other), unzipdir=str(tmp_path / "x")), md)
    k_configured, _ = mount.cosim(configured, f, x)
    dk, da, ok = mount.agree(k_configured, k_config, 2e-3)
    assert ok, (dk, da)


def test_a_negative_compliance_is_refused_and_the_process_goes_on(fmu):
    c_1 = fmu.vr["c_1"]
    s = fmu.slave()
    try:
        configured = s.getReal([c_1])[0]
        with pytest.raises(FMICallException) as e:
            s.setReal([c_1], [-2e-11])
        assert e.value.status == fmi2Error
        status, category, message = fmu.messages[-1]
        assert (status, category) == (fmi2Error, "logStatusError")
        assert message == "fmi2SetReal: hem.c_1 = -2e-11 is out of range: allowed (0, 0.001]"
        assert s.getReal([c_1]) == [configured], "nothing was changed"
        with pytest.raises(FMICallException):
            s.enterInitializationMode()  # in the error mode until reset
        s.reset()
        s.setReal([c_1], [1.5 * configured])
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.setReal([fmu.vr["v"]], [0.01])
        s.doStep(0.0, 1e-3)
        assert s.getReal([fmu.vr["F_T"]])[0] != 0.0
    finally:
        s.terminate()
        s.freeInstance()
