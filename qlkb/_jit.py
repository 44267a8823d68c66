"""Numba's on-disk cache, keyed on the package's compiled sources.

numba's ``cache=True`` checks only the source file of the function it loads: a compiled caller is
not recompiled when a compiled function it calls, in another file, changes ("Cache invalidation
fails to recognize changes in functions defined in a different file", numba issue #1833). So
``train()`` would keep running an old ``reward()`` after reward.py changed.

This module fixes that by giving numba a cache folder per version of the compiled code: the
folder's name is a hash of every module of the package that imports numba (:func:`cache_key`),
so a change to any compiled function, or to a module constant that compiled code reads, moves
every compiled module to a new, empty folder and everything is compiled afresh. Every compiled
module imports :data:`njit` from here, so the folder is set (``numba.config.CACHE_DIR``) before
the first function is decorated.

Where the folders live (:func:`cache_base`): under ``$NUMBA_CACHE_DIR/qlkb`` if the user set
NUMBA_CACHE_DIR; otherwise in the package's own ``__pycache__/numba`` if that is writable (a
clone or an editable install), else in the user's cache directory, else in the temporary
directory. Only the most recently used :data:`KEEP` folders are kept; older ones are removed.

Compiled functions may read module globals only from compiled modules (modules that import
numba), since only those are hashed; ``tests/test_jit.py`` checks that.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

#: The package directory whose compiled sources are hashed.
PACKAGE = Path(__file__).resolve().parent
#: How many cache folders (versions of the compiled code) are kept, the current one included.
KEEP = 3

_USES_NUMBA = re.compile(rb"^\s*(?:import numba\b|from numba\b|from [\w.]*\b_jit import)", re.MULTILINE)
_KEY = re.compile(r"^[0-9a-f]{16}$")


def compiled_sources(package: Path = PACKAGE) -> list[Path]:
    """The package's modules whose code numba compiles: those that import numba (or this module)."""
    return sorted(p for p in package.rglob("*.py") if "__pycache__" not in p.parts and _USES_NUMBA.search(p.read_bytes()))


def cache_key(package: Path = PACKAGE) -> str:
    """A hash (16 hex digits) of the names and contents of :func:`compiled_sources`."""
    h = hashlib.sha256()
    for p in compiled_sources(package):
        h.update(p.relative_to(package).as_posix().encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def cache_base(package: Path = PACKAGE) -> Path:
    """The folder that holds one cache folder per :func:`cache_key` (see the module docstring)."""
    user = os.environ.get("NUMBA_CACHE_DIR")
    where = hashlib.sha256(str(package).encode()).hexdigest()[:12]
    candidates = [Path(user) / "qlkb"] if user else []
    candidates.append(package / "__pycache__" / "numba")
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    candidates.append(Path(xdg) / "qlkb" / "numba" / where)
    candidates.append(Path(tempfile.gettempdir()) / f"qlkb-numba-{os.getuid() if hasattr(os, 'getuid') else 0}" / where)
    for c in candidates:
        if _writable(c):
            return c
    raise OSError(f"no writable folder for numba's cache among {', '.join(map(str, candidates))}; "
                  "set NUMBA_CACHE_DIR to one")


def prune(base: Path, current: str, keep: int = KEEP) -> list[Path]:
    """Remove all but the ``keep`` most recently used cache folders in ``base`` (never ``current``).

    Returns the folders removed. A process still running an old version is not harmed: numba
    recreates a folder it saves into, and a missing cache only means compiling again.
    """
    others = []
    for p in base.iterdir():
        if p.name != current and _KEY.match(p.name) and p.is_dir():
            try:
                others.append((p.stat().st_mtime, p))
            except OSError:
                continue
    others.sort(reverse=True)
    removed = [p for _, p in others[max(keep - 1, 0):]]
    for p in removed:
        shutil.rmtree(p, ignore_errors=True)
    return removed


def configure(package: Path = PACKAGE) -> Path:
    """Point numba's cache at this version's folder, mark it used, prune old ones; returns it."""
    import numba

    base = cache_base(package)
    key = cache_key(package)
    folder = base / key
    folder.mkdir(parents=True, exist_ok=True)
    now = time.time()
    os.utime(folder, (now, now))
    prune(base, key)
    numba.config.CACHE_DIR = str(folder)
    return folder


#: This process's cache folder.
CACHE_FOLDER = configure()

from numba import njit  # noqa: E402  (only after the cache folder is set)

__all__ = ["CACHE_FOLDER", "KEEP", "cache_base", "cache_key", "compiled_sources", "configure", "njit", "prune"]
