"""Bad input raises ``hemopt.InputError`` (a ``ValueError``) with the message
the command line gives for the same input, and never takes the interpreter
down."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hemopt


def test_a_negative_compliance_is_refused_with_the_command_line_s_message(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[hem]\nc_1 = -2e-11\n")
    expected = cli.error("objective", "--model", "3", config=bad)
    assert expected == "hem.c_1 = -2e-11 is out of range: allowed (0, 0.001]"
    cfg = hemopt.Config.default()
    with pytest.raises(hemopt.InputError) as e:
        cfg["c_1"] = -2e-11
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)
    assert cfg["c_1"] == 2.06e-11, "a refused value leaves the configuration as it was"
    for make in (
        lambda: hemopt.Config.from_toml(bad.read_text()),
        lambda: hemopt.Config.from_file(bad),
        lambda: cfg.with_hem(c_1=-2e-11),
        lambda: cfg.with_hem(c_1=-2e-11, c_2=2e-9),
    ):
        with pytest.raises(hemopt.InputError) as e:
            make()
        assert str(e.value) == expected


def test_unknown_keys_and_tables_are_refused_as_in_a_file(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[hem]\nk_rr = 1.0\n")
    expected = cli.error("objective", "--model", "3", config=bad)
    with pytest.raises(hemopt.InputError) as e:
        hemopt.Config.from_toml(bad.read_text())
    assert str(e.value) == expected
    cfg = hemopt.Config.default()
    for f in (lambda: cfg["k_rr"], lambda: cfg.__setitem__("k_rr", 1.0), lambda: cfg.with_hem(k_rr=1.0, k_r=1e5)):
        with pytest.raises(hemopt.InputError, match=r"^hem\.k_rr: `k_rr` is not a value of \[hem\]; allowed: k_r, "):
            f()


@pytest.mark.parametrize(
    "ratios,row",
    [("nan,1,1,1,1", [np.nan, 1, 1, 1, 1]), ("1,1,3,1,1", [1, 1, 3, 1, 1]), ("1,1,1,1,0.1", [1, 1, 1, 1, 0.1])],
)
def test_a_bad_design_is_refused_with_the_command_line_s_message(cli, ratios, row):
    expected = cli.error("objective", "--model", "3", "--ratios", ratios)
    assert expected.startswith("--ratios: ")
    designs = np.ones((3, 5))
    designs[2] = row
    with pytest.raises(hemopt.InputError) as e:
        hemopt.evaluate(hemopt.Config.default(), 3, designs)
    assert str(e.value) == "designs[2]: " + expected.removeprefix("--ratios: ")


@pytest.mark.parametrize(
    "designs,message",
    [
        (np.ones(5), r"^designs: an array of shape \(5,\): give a 2-D array of shape \(n, k\)"),
        (np.ones((2, 5, 1)), r"^designs: an array of shape \(2, 5, 1\): give a 2-D array"),
        (np.ones((2, 4)), r"^designs\[0\]: expected 5 ratios K_r,C_1,I_i,R_i,C_b, got 4$"),
    ],
)
def test_a_wrong_array_shape_is_refused(designs, message):
    with pytest.raises(hemopt.InputError, match=message):
        hemopt.evaluate(hemopt.Config.default(), 3, designs)


def test_other_arguments_are_refused_naming_them(quick):
    cases = [
        (lambda: hemopt.evaluate(quick, 4, [[1.0] * 5]), "model: 4 is not a model: allowed 1, 2 or 3"),
        (lambda: hemopt.evaluate(quick, -300, [[1.0] * 5]), "model: -300 is not a model: allowed 1, 2 or 3"),
        (lambda: hemopt.evaluate(quick, 3, [[1.0] * 5], "rundown"), "duty: `rundown` is not a duty: allowed runup, idle, road, idle+road"),
        (lambda: hemopt.evaluate(quick, 3, [[1.0] * 5], threads=0), "threads: 0 is out of range: allowed [1, 1024] or None (one per core)"),
        (lambda: hemopt.dynamic_stiffness(quick, [10.0], 0.02), "amplitude_m: 0.02 is out of range: allowed (0, 0.01]"),
        (lambda: hemopt.dynamic_stiffness(quick, [10.0, 5000.0], 1e-3), "frequencies_hz[1]: 5000 is out of range: allowed [0.001, 2000]"),
        (lambda: hemopt.dynamic_stiffness(quick, [[10.0]], 1e-3), "frequencies_hz: an array of 2 dimensions: give a 1-D array"),
        (lambda: hemopt.optimize(quick, 3, budget=-1), "budget: -1 is negative: give a whole number"),
        (lambda: hemopt.optimize(quick, 3, budget=0), "budget: 0 is out of range: allowed [1, 1e6]"),
        (lambda: hemopt.optimize(quick, 3, via=2), "via: the multi-fidelity strategy optimizes model No. 1 through a cheap model: give model=1, not 3, or leave via out"),
        (lambda: hemopt.optimize(quick, 1, via=1), "via: 1 is not a cheap model: allowed 2 or 3"),
        (lambda: hemopt.optimize(quick, 3, objective="best"), "objective: `best` is not an objective: allowed paper, two-duty"),
        (lambda: hemopt.simulate(quick, 3, rpm=-5.0), "rpm: -5 is out of range: allowed (0, 20000]"),
        (lambda: hemopt.simulate(quick, 3, duty="idle", rpm=900.0), "duty: is a scenario of its own: give duty, or rpm (and duration_s), not both"),
        (lambda: hemopt.modes(quick, 3), "model: 3 has no modal analysis: allowed 1 or 2"),
        (lambda: hemopt.fit(quick, {"frequency_hz": [1.0], "stiffness_n_per_m": [1e5, 2e5]}), "data: the columns differ in length (frequency_hz 1, stiffness_n_per_m 2): give each the same"),
        (lambda: hemopt.fit(quick, {"frequency_hz": [10.0, 20.0], "stiffness_n_per_m": [5e5, 6e5], "loss_angle_deg": [200.0, 3.0]}, amplitude_mm=1.0, params="k_r"), "data: table line 2, column loss_angle_deg: 200 is out of range: allowed [-180, 180] degrees"),
        (lambda: hemopt.fit(quick, {"frequency_hz": [10.0], "stiffness_n_per_m": [5e5], "loss_angle_deg": [3.0]}, params="k_r"), "data: the table has no amplitude column: add one named amplitude_mm or amplitude_m, or give amplitude_mm"),
    ]
    for call, message in cases:
        with pytest.raises(hemopt.InputError) as e:
            call()
        assert str(e.value) == message


def test_a_vehicle_model_refuses_a_changed_rubber_as_the_command_line_does(cli, tmp_path):
    f = tmp_path / "k.toml"
    f.write_text("[hem]\nk_r = 6e5\n")
    expected = cli.error("objective", "--model", "2", config=f)
    with pytest.raises(hemopt.InputError) as e:
        hemopt.evaluate(hemopt.Config.from_file(f), 2, [[1.0] * 5])
    assert str(e.value) == expected


def test_bad_input_never_takes_the_interpreter_down(tmp_path):
    # In a child interpreter: a crash (a Rust panic that escaped, an abort)
    # would end it with a signal or another status than 0.
    script = textwrap.dedent(
        """
        import numpy as np, hemopt
        cfg = hemopt.Config.default()
        bad = [
            lambda: cfg.__setitem__("c_1", -1.0),
            lambda: cfg.__setitem__("k_r", float("inf")),
            lambda: hemopt.evaluate(cfg, 3, np.full((2, 5), np.nan)),
            lambda: hemopt.evaluate(cfg, 3, np.ones((0, 0))),
            lambda: hemopt.evaluate(cfg, 3, np.ones((3, 7))),
            lambda: hemopt.evaluate(cfg, 3, [[1e308] * 5]),
            lambda: hemopt.dynamic_stiffness(cfg, [float("nan")], 1e-3),
            lambda: hemopt.dynamic_stiffness(cfg, [10.0], -1.0),
            lambda: hemopt.simulate(cfg, 3, [1.0, 1.0], rpm=1000.0),
            lambda: hemopt.simulate(cfg, 3, rpm=1000.0, duration_s=1e-9),
            lambda: hemopt.log_frequencies(5.0, 1.0, 3),
            lambda: hemopt.Config.from_toml("[hem\\n"),
            lambda: hemopt.Config.from_file("/nonexistent/c.toml"),
        ]
        for f in bad:
            try:
                f()
            except hemopt.InputError as e:
                assert str(e) and "\\n" not in str(e), e
            else:
                raise SystemExit(f"accepted: {f}")
        print("ok", len(bad))
        """
    )
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "ok 13"
    # Nothing was written where the child ran, nothing said on stderr.
    assert p.stderr == ""
