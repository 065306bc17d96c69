"""``hemopt.distributed`` on a two-worker Dask ``LocalCluster`` equals the
evaluation in one process bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import hemopt

distributed = pytest.importorskip("distributed")
import hemopt.distributed as hd  # noqa: E402

RNG = np.random.default_rng(7)
DESIGNS = RNG.uniform(0.5, 2.0, size=(7, 5))


@pytest.fixture(scope="module")
def client():
    # Two worker processes of one thread each (the machine's two cores).
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        c.wait_for_workers(2)
        yield c


def bits(a) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float64).tobytes()


@pytest.mark.parametrize("duty", ["run-up", "road"])
def test_split_over_two_workers_equals_one_process_bit_for_bit(client, quick, duty):
    model = 2 if duty == "road" else 3
    local = hemopt.evaluate(quick, model, DESIGNS, duty, measures=True)
    spread = hd.evaluate(client, quick, DESIGNS, model, duty, measures=True)
    for k, v in local.items():
        if k in ("started_unix_s", "finished_unix_s"):
            continue
        if isinstance(v, np.ndarray):
            assert v.shape == spread[k].shape, k
            assert bits(v) == bits(spread[k]), k
        else:
            assert v == spread[k], k
    # A configuration given as its TOML text.
    assert bits(hd.evaluate(client, quick.to_toml(), DESIGNS, model, duty)) == bits(local["objective"])


def test_many_configurations_each_as_in_one_process(client, quick):
    configs = [quick.with_hem(k_r=k) for k in (4.0e5, 5.0e5, 6.0e5)]
    r = hd.evaluate_configs(client, configs, DESIGNS[:2], 3)
    assert r["objective"].shape == (3, 2)
    assert r["baseline_objective"].shape == (3,)
    for i, c in enumerate(configs):
        local = hemopt.evaluate(c, 3, DESIGNS[:2], measures=True)
        assert bits(r["objective"][i]) == bits(local["objective"])
        assert bits(r["improvement_percent"][i]) == bits(local["improvement_percent"])
        assert r["baseline_objective"][i] == local["baseline_objective"]
    assert r["objective_unit"] == "N^2"


def test_bad_input_is_refused_before_anything_is_sent(client, quick):
    bad = DESIGNS.copy()
    bad[5, 1] = np.nan
    with pytest.raises(hemopt.InputError, match=r"^designs\[5\]: C_1 = NaN is out of range"):
        hd.evaluate(client, quick, bad, 3)
    with pytest.raises(hemopt.InputError, match=r"^designs: an array of shape \(5,\)"):
        hd.evaluate(client, quick, DESIGNS[0], 3)
    with pytest.raises(hemopt.InputError, match=r"^model: 5 is not a model"):
        hd.evaluate_configs(client, [quick], DESIGNS, 5)


def test_a_share_of_no_rows_and_more_workers_than_designs(client, quick):
    one = DESIGNS[:1]
    assert bits(hd.evaluate(client, quick, one, 3)) == bits(hemopt.evaluate(quick, 3, one))
    none = np.empty((0, 5))
    r = hd.evaluate(client, quick, none, 3, measures=True)
    assert r["objective"].shape == (0,)
    assert r["baseline_objective"] == hemopt.evaluate(quick, 3, none, measures=True)["baseline_objective"]
