import os
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parent.parent
KBS = sorted((ROOT / "kbs").glob("goto_ball_*.pl"))
ALL_KBS = sorted((ROOT / "kbs").glob("*.pl"))

settings.register_profile("qlkb", deadline=None, print_blob=True)
settings.load_profile("qlkb")


@pytest.fixture(scope="session")
def swipl():
    path = shutil.which("swipl")
    assert path, "SWI-Prolog (swipl) is not on PATH; `make test` installs it"
    return path


@pytest.fixture(scope="session")
def engine():
    from qlkb.instinctive.engine import engine as get

    return get()


@pytest.fixture
def in_tmp(tmp_path):
    old = os.getcwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(old)
