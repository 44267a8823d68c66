"""numba's cache is keyed on the compiled sources, so a change to a callee reaches every caller."""

from __future__ import annotations

import ast
import importlib
import os
import shutil
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numba
from numba.core.registry import CPUDispatcher

from qlkb import _jit

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "qlkb"
COMPILED = [p for p in _jit.compiled_sources(PACKAGE) if p.name != "_jit.py"]


def _module_name(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts)


def _copy_package(dest: Path) -> Path:
    shutil.copytree(PACKAGE, dest / "qlkb", ignore=shutil.ignore_patterns("__pycache__"))
    return dest / "qlkb"


#: Compiled but never cached on disk (none now: batchcall's functions call libswipl by name).
UNCACHED: set[str] = set()


def test_the_compiled_modules_are_the_learner_the_senses_the_fast_path_and_the_batch_terms():
    names = {p.relative_to(PACKAGE).as_posix() for p in COMPILED}
    assert names == {"learning/abstraction.py", "learning/qlearning.py", "learning/reward.py", "learning/rng.py",
                     "reactive/sensing.py", "reactive/world.py", "experiments/fast.py", "experiments/baselines.py",
                     "instinctive/batchcall.py", "experiments/lockstep.py"}


def test_the_cache_key_changes_when_a_callee_in_another_file_changes(tmp_path):
    """The victory reward set to 400 in reward.py must give train() (qlearning.py) a new cache."""
    copy = _copy_package(tmp_path)
    key = _jit.cache_key(copy)
    assert key == _jit.cache_key(PACKAGE)
    reward = copy / "learning" / "reward.py"
    text = reward.read_text()
    assert "    if z1 == VICTORY:\n        return 4.0\n" in text
    reward.write_text(text.replace("    if z1 == VICTORY:\n        return 4.0\n", "    if z1 == VICTORY:\n        return 400.0\n"))
    assert _jit.cache_key(copy) != key
    reward.write_text(text)
    assert _jit.cache_key(copy) == key


def test_the_cache_key_changes_with_every_compiled_module_and_only_with_them(tmp_path):
    copy = _copy_package(tmp_path)
    key = _jit.cache_key(copy)
    for p in COMPILED:
        target = copy / p.relative_to(PACKAGE)
        text = target.read_text()
        target.write_text(text + "\n# changed\n")
        assert _jit.cache_key(copy) != key, p
        target.write_text(text)
    cli = copy / "cli.py"
    cli.write_text(cli.read_text() + "\n# changed\n")
    assert _jit.cache_key(copy) == key


def test_every_compiled_module_takes_njit_from_qlkb_jit_and_caches_in_its_folder():
    assert numba.config.CACHE_DIR == str(_jit.CACHE_FOLDER)
    assert _jit.CACHE_FOLDER.name == _jit.cache_key(PACKAGE)
    for p in COMPILED:
        tree = ast.parse(p.read_text())
        sources = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                   for alias in node.names if alias.name == "njit"}
        assert sources == {"qlkb._jit"}, p
        module = importlib.import_module(_module_name(p))
        dispatchers = [v for v in vars(module).values() if isinstance(v, CPUDispatcher) and v.__module__ == module.__name__]
        assert dispatchers, p
        for d in dispatchers:
            if p.relative_to(PACKAGE).as_posix() in UNCACHED:
                assert not d._can_compile or type(d._cache).__name__ == "NullCache", (p, d)
            else:
                assert d._cache._cache_path.startswith(str(_jit.CACHE_FOLDER) + os.sep), (p, d)


def _names(code: types.CodeType) -> set[str]:
    names = set(code.co_names)
    for c in code.co_consts:
        if isinstance(c, types.CodeType):
            names |= _names(c)
    return names


def test_compiled_functions_read_globals_only_from_compiled_modules():
    """Only compiled modules are hashed, so a constant a compiled function freezes must live in one."""
    compiled = {_module_name(p) for p in COMPILED}
    for p in COMPILED:
        module = importlib.import_module(_module_name(p))
        origin: dict[str, str] = {}
        for node in ast.parse(p.read_text()).body:
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("qlkb"):
                for alias in node.names:
                    sub = f"{node.module}.{alias.name}"
                    origin[alias.asname or alias.name] = sub if sub in sys.modules else node.module
        for value in vars(module).values():
            if not (isinstance(value, CPUDispatcher) and value.__module__ == module.__name__):
                continue
            for name in _names(value.py_func.__code__):
                if name in origin:
                    assert origin[name] in compiled | {"qlkb._jit"}, (p.name, value.__name__, name, origin[name])


def _fake_package(root: Path, victory: str) -> None:
    pkg = root / "fakepkg"
    pkg.mkdir(exist_ok=True)
    (pkg / "__init__.py").write_text("")
    shutil.copy(PACKAGE / "_jit.py", pkg / "_jit.py")
    (pkg / "callee.py").write_text(textwrap.dedent(f"""
        from fakepkg._jit import njit

        @njit(cache=True)
        def reward():
            return {victory}
    """))
    (pkg / "caller.py").write_text(textwrap.dedent("""
        from fakepkg._jit import njit
        from fakepkg.callee import reward

        @njit(cache=True)
        def total(n):
            s = 0.0
            for _ in range(n):
                s += reward()
            return s
    """))


def _run_caller(root: Path) -> str:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env["PYTHONPATH"] = str(root)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    out = subprocess.run([sys.executable, "-c", "from fakepkg.caller import total; print(total(2))"], env=env,
                         cwd=root, capture_output=True, text=True, timeout=120, check=True)
    return out.stdout.strip()


def test_a_changed_callee_reaches_its_cached_caller_in_a_new_process(tmp_path):
    """numba alone would load the caller compiled with the old callee (numba issue #1833)."""
    _fake_package(tmp_path, "4.0")
    assert _run_caller(tmp_path) == "8.0"
    base = tmp_path / "fakepkg" / "__pycache__" / "numba"
    (first,) = base.iterdir()
    assert any(first.rglob("*.nbc"))  # the caller and the callee were cached
    _fake_package(tmp_path, "400.0")
    assert _run_caller(tmp_path) == "800.0"
    assert len(list(base.iterdir())) == 2  # a new folder for the new sources; the old one kept (KEEP = 3)


def test_pruning_keeps_the_current_and_the_most_recently_used_folders(tmp_path):
    keys = [f"{i:016x}" for i in range(6)]
    for i, k in enumerate(keys):
        (tmp_path / k).mkdir()
        os.utime(tmp_path / k, (1000 + i, 1000 + i))
    (tmp_path / "not-a-key").mkdir()
    removed = _jit.prune(tmp_path, keys[0], keep=3)
    assert sorted(p.name for p in removed) == keys[1:4]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([keys[0], keys[4], keys[5], "not-a-key"])


def test_the_cache_goes_under_numba_cache_dir_when_the_user_sets_it(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "user"))
    assert _jit.cache_base(PACKAGE) == tmp_path / "user" / "qlkb"


def test_an_unwritable_package_falls_back_to_the_user_cache(tmp_path, monkeypatch):
    copy = _copy_package(tmp_path)
    (copy / "__pycache__").write_text("a file, so no folder can be made here")
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    base = _jit.cache_base(copy)
    assert base.parent == tmp_path / "xdg" / "qlkb" / "numba"
