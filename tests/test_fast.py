"""The fast paths agree with the references: learner vs plain Python, memoised vs per-tick
decisions, one process vs several (spawn) vs a Dask cluster."""

import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from qlkb.experiments.evaluate import ControllerSpec, evaluate
from qlkb.learning.qlearning import train
from qlkb.params import Params, SimParams

from .conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
from reference import evaluate_reference, train_reference  # noqa: E402

P, SIM = Params(), SimParams()
KB = str(ROOT / "kbs" / "goto_ball_500000.pl")
SPECS = [ControllerSpec("kb", KB), ControllerSpec("kb", str(ROOT / "kbs" / "goto_ball_10000.pl")),
         ControllerSpec("qtable", qtable=str(ROOT / "kbs" / "goto_ball_500000.qtable.json")),
         ControllerSpec("greedy")]


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**40), episodes=st.integers(50, 1500), gamma=st.sampled_from([0.9, 0.5]))
def test_compiled_learner_equals_the_plain_python_reference(seed, episodes, gamma):
    params = P.replace(episodes=episodes, seed=seed, gamma=gamma)
    (fast,) = train(params)
    assert np.array_equal(train_reference(params, episodes), fast.q)


def test_memoised_decisions_give_the_rows_of_asking_prolog_every_tick():
    memo = evaluate(SPECS, [3, 6, 9], 12, 2, P, SIM)
    assert memo == evaluate(SPECS, [3, 6, 9], 12, 2, P, SIM, decisions="prolog")
    assert memo[:6] == evaluate_reference([KB, SPECS[1].kb], [3, 6, 9], 12, 2, P, SIM)


def test_one_and_two_spawned_workers_give_identical_tables():
    specs = SPECS + [ControllerSpec("agent", KB, str(ROOT / "kbs" / "escape_500000.pl"))]
    alone = evaluate(specs, [4, 8], 10, 5, P, SIM, chunk=4)
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        assert evaluate(specs, [4, 8], 10, 5, P, SIM, executor=pool, chunk=4) == alone


def test_a_dask_local_cluster_gives_the_same_table():
    distributed = pytest.importorskip("dask.distributed")
    alone = evaluate(SPECS, [5], 16, 7, P, SIM, chunk=5)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        assert evaluate(SPECS, [5], 16, 7, P, SIM, executor=client.get_executor(), chunk=5) == alone
