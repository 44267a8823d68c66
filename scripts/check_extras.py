"""Check that qlkb, its dependencies and every extra that scripts/bootstrap.sh installs are there.

One list for both users: scripts/bootstrap.sh runs ``python scripts/check_extras.py --import``
after installing (a real import of each module, so a broken install fails the bootstrap), and
tests/conftest.py calls :func:`missing` with ``load=False`` at the start of every test run (so a
missing extra stops the run with this message instead of turning into skipped tests).
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import io
import sys

#: The modules each part of ``pip install -e '.[test,irsim,dask,orca,video]'`` provides ("" = qlkb itself).
IMPORTS: dict[str, tuple[str, ...]] = {
    "": ("qlkb", "numpy", "numba", "click", "pyswip", "matplotlib", "gymnasium"),
    "test": ("pytest", "hypothesis", "ruff", "cosmic_ray", "jsonschema", "xdist"),
    "irsim": ("irsim",),
    "dask": ("dask", "distributed", "dask.distributed"),
    "orca": ("pyrvo",),
    "video": ("moviepy", "imageio_ffmpeg"),
}


def missing(load: bool = True) -> list[str]:
    """One line per module that cannot be imported (``load``) or is not installed (not ``load``)."""
    problems = []
    for extra, modules in IMPORTS.items():
        what = f"extra [{extra}]" if extra else "qlkb's dependencies"
        for name in modules:
            try:
                if load:
                    with contextlib.redirect_stdout(io.StringIO()):  # IR-SIM prints on import
                        importlib.import_module(name)
                    continue
                if importlib.util.find_spec(name) is not None:
                    continue
                problems.append(f"{name} ({what}) is not installed")
            except Exception as e:  # any failure to import is the problem being reported
                problems.append(f"{name} ({what}) cannot be imported: {type(e).__name__}: {e}")
    return problems


def main(argv: list[str]) -> int:
    problems = missing(load="--import" in argv)
    for p in problems:
        print(f"bootstrap: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
