"""Each function of the package against the command line's output for the same
inputs: numbers from ``--json`` equal to the last digit (bit for bit), the
CSV of ``simulate`` equal to the ten digits it prints."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import hemopt
from conftest import ratios_arg

DESIGNS = np.array(
    [
        [1.0, 1.0, 1.0, 1.0, 1.0],
        [0.51, 1.41, 0.68, 0.91, 0.72],
        [0.6, 1.2, 0.7, 1.3, 0.8],
    ]
)


def same(a: float, b: float) -> bool:
    """Equal to the last bit (NaN equal to NaN)."""
    return np.float64(a).tobytes() == np.float64(b).tobytes()


@pytest.mark.parametrize(
    "model,duty",
    [(3, "run-up"), (2, "run-up"), (1, "run-up"), (3, "idle"), (2, "road"), (1, "idle+road")],
)
def test_evaluate_equals_hemopt_objective_to_the_last_digit(quick, quick_file, cli, model, duty):
    r = hemopt.evaluate(quick, model, DESIGNS, duty, measures=True)
    assert r["objective"].shape == (len(DESIGNS),)
    assert r["mount_relative_motion_rms_mm"].shape == (len(DESIGNS), 1 if model == 3 else 3)
    objectives = hemopt.evaluate(quick, model, DESIGNS, duty)
    assert objectives.tobytes() == r["objective"].tobytes()
    # The last design only: the others are covered by the same code path,
    # and each run of the command line links and starts a whole process.
    for i in (0, len(DESIGNS) - 1):
        doc = cli.json(
            "objective",
            "--model",
            str(model),
            "--ratios",
            ratios_arg(DESIGNS[i]),
            "--duty",
            duty.replace("run-up", "runup"),
            config=quick_file,
        )
        assert same(r["objective"][i], doc["objective"]), (r["objective"][i], doc["objective"])
        assert same(r["baseline_objective"], doc["baseline_objective"])
        assert same(r["improvement_percent"][i], doc["improvement_percent"])
        assert same(r["peak"][i], doc["peak"])
        assert r["objective_unit"] == doc["objective_unit"]
        assert r["signal"] == doc["signal"]
        if duty != "run-up":
            assert same(r["wk_peak"][i], doc["signal_wk_peak"])
            assert same(r["shake_rms_mm"][i], doc["shake_rms_mm"])
            for k, m in enumerate(doc["mounts"]):
                assert same(r["mount_relative_motion_rms_mm"][i, k], m["relative_motion_rms_mm"])
                assert same(r["mount_relative_motion_peak_mm"][i, k], m["relative_motion_peak_mm"])


def test_dynamic_stiffness_equals_hemopt_dynstiff(cli):
    cfg = hemopt.Config.default()
    doc = cli.json(
        "dynstiff", "--amplitude-mm", "1", "--fmin", "2", "--fmax", "60", "--points", "5", "--out", "d.svg"
    )
    f = hemopt.log_frequencies(2.0, 60.0, 5)
    k, loss = hemopt.dynamic_stiffness(cfg, f, 1e-3)
    assert k.shape == loss.shape == (5,)
    for i, p in enumerate(doc["points"]):
        assert same(f[i], p["frequency_hz"])
        assert same(k[i], p["stiffness_n_per_m"])
        assert same(loss[i], p["loss_angle_deg"])
    # Any frequencies, in any order: each point is its own periodic steady state,
    # found to the solver's tolerance from a start that follows the order (measured
    # 4e-7 in |K| and 1.4e-4 deg apart), so equal to within that, not bit for bit.
    k2, loss2 = hemopt.dynamic_stiffness(cfg, f[::-1].tolist(), 1e-3)
    assert np.allclose(k2[::-1], k, rtol=1e-5, atol=0.0)
    assert np.allclose(loss2[::-1], loss, rtol=0.0, atol=1e-3)


@pytest.mark.parametrize(
    "model,args,kwargs",
    [
        (3, [], {}),
        (2, ["--duty", "road"], {"duty": "road"}),
        (1, ["--rpm", "1500", "--duration", "0.2"], {"rpm": 1500.0, "duration_s": 0.2}),
    ],
)
def test_simulate_equals_hemopt_simulate_to_the_printed_digit(quick, quick_file, cli, model, args, kwargs):
    design = DESIGNS[1]
    series = hemopt.simulate(quick, model, design, **kwargs)
    cli.run("simulate", "--model", str(model), "--ratios", ratios_arg(design), *args, "--out", "s.csv", config=quick_file).check_returncode()
    with open(cli.cwd / "s.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert list(series) == header
    for j, name in enumerate(header):
        column = series[name]
        assert column.shape == (len(body),), name
        printed = np.array([float(r[j]) for r in body])
        # The CSV has ten significant digits: the package's values rounded so.
        ours = np.array([float(f"{v:.9e}") for v in column])
        assert ours.tobytes() == printed.tobytes(), name


def test_optimize_equals_hemopt_optimize(quick, quick_file, cli):
    r = hemopt.optimize(quick, 3, budget=25, seed=3)
    doc = cli.json("optimize", "--model", "3", "--budget", "25", "--seed", "3", config=quick_file)
    assert set(r) == set(doc)
    for d in (r, doc):
        assert set(d["work"]) == {"estimated_cpu_s", "cpu_s"}
        d.pop("work")
    assert r == doc
    assert r["evaluations"] == 25
    assert r["global"]["improvement_percent"] > 0


def test_fit_of_files_and_of_a_dataframe_equals_hemopt_fit(cli):
    pd = pytest.importorskip("pandas")
    # Measurements made by the command line from another mount.
    mount = cli.cwd / "mount.toml"
    mount.write_text("[hem]\nk_r = 620e3\ni_i = 8e6\n")
    cli.run(
        "dynstiff", "--amplitude-mm", "1", "--fmin", "2", "--fmax", "40", "--points", "4", "--out", "rig.svg", config=mount
    ).check_returncode()
    doc = cli.json("fit", "--data", "rig.csv", "--params", "k_r,i_i", "--starts", "1", "--out", "fitted")
    cfg = hemopt.Config.default()
    r = hemopt.fit(cfg, cli.cwd / "rig.csv", params=["k_r", "i_i"], starts=1)
    # The same file read as a table (pandas reads each number to the float
    # nearest its digits, as Rust does).
    table = pd.read_csv(cli.cwd / "rig.csv")
    t = hemopt.fit(cfg, table, params="k_r,i_i", starts=1)
    fitted = r.pop("config")
    assert fitted == t.pop("config")
    for d in (r, t, doc):
        d.pop("seconds")
        # The estimate and the CPU time taken, as the command line gives
        # them; the time differs from run to run.
        assert set(d.pop("work")) == {"estimated_cpu_s", "cpu_s"}
    doc.pop("out")
    assert r == doc
    assert t == doc
    values = {p["name"]: p["value"] for p in doc["parameters"]}
    assert fitted["k_r"] == values["k_r"] and fitted["i_i"] == values["i_i"]
    assert math.isclose(values["k_r"], 620e3, rel_tol=1e-3)
    assert math.isclose(values["i_i"], 8e6, rel_tol=1e-3)
    # A dict of arrays without an amplitude column, the amplitude given.
    cols = {k: table[k].to_numpy() for k in ("frequency_hz", "stiffness_n_per_m", "loss_angle_deg")}
    d = hemopt.fit(cfg, cols, params=["k_r", "i_i"], starts=1, amplitude_mm=1.0)
    assert [p["value"] for p in d["parameters"]] == [p["value"] for p in doc["parameters"]]


@pytest.mark.parametrize("rubber_only", [False, True])
def test_modes_equal_hemopt_modes(cli, rubber_only):
    cfg = hemopt.Config.default()
    design = [0.6, 1.2, 0.7, 1.3, 0.8]
    r = hemopt.modes(cfg, 2, design, rubber_only=rubber_only)
    args = ["modes", "--model", "2", "--ratios", ratios_arg(design)] + (["--rubber-only"] if rubber_only else [])
    doc = cli.json(*args)
    assert doc.pop("campbell_svg") is None
    assert r == doc
    assert len(r["damped"]) == 2 and all(len(d["modes"]) > 0 for d in r["damped"])


def test_config_reads_writes_and_validates_the_mount_as_the_command_line_does(cli, tmp_path):
    cfg = hemopt.Config.default()
    for p in hemopt.parameters():
        assert cfg[p["name"]] == p["default"], p["name"]
    assert cfg.keys() == [p["name"] for p in hemopt.parameters()]
    # What the command line prints as the default configuration is this one.
    printed = cli.run("config", "--print-default").stdout
    assert hemopt.Config.from_toml(printed) == cfg
    # Set by key; to_toml reads back to the same values; from_file too.
    cfg["k_r"] = 6.2e5
    cfg["c_r"] = 250
    assert cfg["k_r"] == 6.2e5 and cfg["c_r"] == 250.0 and "k_r" in cfg and "bell" not in cfg
    back = hemopt.Config.from_toml(cfg.to_toml())
    assert back == cfg and back.to_toml() == cfg.to_toml()
    f = tmp_path / "c.toml"
    f.write_text(cfg.to_toml())
    assert hemopt.Config.from_file(f) == cfg
    assert cfg.with_hem(k_r=6.2e5, c_r=250.0) == cfg
    assert repr(cfg) == "hemopt.Config(k_r=620000.0, c_r=250.0)"
    # And the command line reads it as the package does.
    assert cli.json("objective", "--model", "3", config=f)["baseline_objective"] == float(
        hemopt.evaluate(hemopt.Config.from_file(f), 3, [[1.0] * 5], measures=True)["baseline_objective"]
    )
    v = cfg.design_variables()
    assert [x["name"] for x in v] == ["k_r", "c_1", "i_i", "r_i", "c_b"]
    assert all(x["lower"] == 0.5 and x["upper"] == 2.0 for x in v)
