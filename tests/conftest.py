import importlib.util
import os
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parent.parent
KBS = sorted((ROOT / "kbs").glob("goto_ball_*.pl"))
ALL_KBS = sorted((ROOT / "kbs").glob("*.pl"))
KB = ROOT / "kbs" / "goto_ball_500000.pl"       # the shipped goal KB the agent tests drive with
ESCAPE = ROOT / "kbs" / "escape_500000.pl"      # and its escape KB

settings.register_profile("qlkb", deadline=None, print_blob=True)
settings.load_profile("qlkb")


def _check_extras():
    """scripts/check_extras.py, the list of what scripts/bootstrap.sh installs."""
    spec = importlib.util.spec_from_file_location("check_extras", ROOT / "scripts" / "check_extras.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def pytest_configure(config):
    """Stop the run, loudly, if an extra the bootstrap installs is missing: no test is ever skipped
    for want of one (the tests import them unconditionally)."""
    problems = _check_extras().missing(load=False)
    if problems:
        raise pytest.UsageError("the test suite needs everything scripts/bootstrap.sh installs:\n  "
                                + "\n  ".join(problems) + "\nrun `make install` (scripts/bootstrap.sh)")


@pytest.fixture(scope="session")
def swipl():
    path = shutil.which("swipl")
    assert path, "SWI-Prolog (swipl) is not on PATH; `make test` installs it"
    return path


@pytest.fixture(scope="session")
def engine():
    from qlkb.instinctive.engine import engine as get

    return get()


@pytest.fixture(scope="session")
def kbs(engine):
    """The shipped goal KB and escape KB, loaded into the engine."""
    return engine.load_kb(KB), engine.load_kb(ESCAPE)


@pytest.fixture(scope="session")
def spawn_pool():
    """Two spawned worker processes, shared by the tests that check a pool gives the results of
    one process (each starts its own SWI-Prolog: starting them once saves seconds)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield pool


@pytest.fixture(scope="session")
def dask_executor():
    """An executor of a Dask LocalCluster of two worker processes on loopback, shared likewise."""
    import dask.distributed as distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  # its web servers on loopback, on a free port: None still means 8787
                                  dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0") as cluster, \
            distributed.Client(cluster) as client:
        yield client.get_executor()


@pytest.fixture
def in_tmp(tmp_path):
    old = os.getcwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(old)


def train_cli(out, episodes, seed, *options):
    """``qlkb train --episodes N --seed S --quiet OPTIONS --out OUT`` in process; the KB's path (the
    abstraction, merge and collision-band tests' small KBs)."""
    from click.testing import CliRunner

    from qlkb.cli import main

    res = CliRunner().invoke(main, ["train", "--episodes", str(episodes), "--seed", str(seed), "--quiet", *options,
                                    "--out", str(out)])
    assert res.exit_code == 0, res.output
    return out


def result_with_policy(params, policy, rng):
    """A TrainingResult of ``params`` whose greedy policy is ``policy`` (one action a Q-table row),
    with random Q-values, visits and rewards (the merge and collision-band property tests)."""
    import numpy as np

    from qlkb.learning.qlearning import TrainingResult

    n = len(policy)
    q = rng.normal(size=(n, 8))
    q[np.arange(n), policy] = q.max(axis=1) + 1.0
    visits = rng.integers(0, 5, size=(n, 8))
    return TrainingResult(params=params, episodes=1, q=q, visits=visits,
                          reward_sum=rng.uniform(-4, 4, size=(n, 8)) * visits, safe_moves=1,
                          safe_reward_sum=0.0, victories=1, collisions=0, timeouts=0, not_safe_moves=1,
                          seconds=0.0)
