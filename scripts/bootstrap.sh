#!/usr/bin/env bash
# Install what `make demo` and `make test` need on a fresh Debian machine with Python 3.11-3.13:
# SWI-Prolog (Debian package swi-prolog-nox), Python's venv module, a virtual environment at
# .venv and qlkb in it in editable mode with its extras (test, irsim, dask, orca, video). Safe to run again.
# It fails, saying why, if an install fails or anything it installs cannot be imported
# (scripts/check_extras.py, the same list tests/conftest.py checks before every test run).
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"; return; fi
  echo "bootstrap: '$*' needs root. Run it yourself (e.g. with sudo), then run make again." >&2
  exit 1
}
apt_install() {
  if ! command -v apt-get >/dev/null 2>&1; then
    echo "bootstrap: install the package(s) $* with your system's package manager, then run make again." >&2
    exit 1
  fi
  if [ "$(id -u)" != 0 ]; then
    echo "bootstrap: qlkb needs the Debian package(s) $*: run 'sudo apt-get install $*', then make again." >&2
    exit 1
  fi
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

if ! command -v swipl >/dev/null 2>&1; then
  echo "bootstrap: installing SWI-Prolog (swi-prolog-nox)" >&2
  apt_install swi-prolog-nox
fi

# The Pythons pyproject.toml's requires-python (">=3.11,<3.14") allows; tests/test_bootstrap.py
# checks that this range, the README's and pyproject's agree.
PYTHONS="3.11, 3.12 or 3.13"
if ! command -v "$PYTHON" >/dev/null 2>&1; then
  echo "bootstrap: $PYTHON not found; qlkb needs Python $PYTHONS (set PYTHON=...)" >&2
  exit 1
fi
if ! "$PYTHON" -c 'import sys; sys.exit(not (3, 11) <= sys.version_info[:2] < (3, 14))'; then
  echo "bootstrap: $PYTHON is $("$PYTHON" -V 2>&1); qlkb needs Python $PYTHONS (set PYTHON=...)" >&2
  exit 1
fi

if [ ! -x .venv/bin/python ]; then
  if ! "$PYTHON" -m venv .venv >/dev/null 2>&1; then
    rm -rf .venv
    ver=$("$PYTHON" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
    echo "bootstrap: Python's venv module is missing; installing python${ver}-venv" >&2
    apt_install "python${ver}-venv"
    "$PYTHON" -m venv .venv
  fi
fi

# pip's output goes to a log; on success only what is not routine noise is shown, on failure
# all of it, and the bootstrap stops. The noise: pip's "WARNING: Location ..." lines, and the
# warning setuptools gives on every editable install ("...: BuildBackendWarning: Editable
# installation." with a message framed by two "!!" lines, then the line of source it came from).
LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT
show_unless_noise() {
  awk '
    /^WARNING: Location/ { next }
    /Warning: Editable installation\.$/ { skip = 1; bangs = 0; next }
    skip && /^ *!! *$/ { if (++bangs == 2) { skip = 0; source = 1 } next }
    skip { next }
    source { source = 0; if (/^    /) next }
    { print }
  ' "$LOG" >&2
}
pip_install() {  # pip_install WHAT PIP-ARGS...
  local what=$1; shift
  if ! .venv/bin/python -m pip install --quiet --disable-pip-version-check "$@" >"$LOG" 2>&1; then
    cat "$LOG" >&2
    echo "bootstrap: installing $what into .venv failed (pip's messages above)" >&2
    exit 1
  fi
  show_unless_noise
}

EXTRAS=test,irsim,dask,orca,video
if ! .venv/bin/python -c "import importlib.metadata as m; m.version('qlkb')" >/dev/null 2>&1; then
  deps=$(.venv/bin/python - "$EXTRAS" <<'PY'
import sys, tomllib
project = tomllib.load(open("pyproject.toml", "rb"))["project"]
extras = project["optional-dependencies"]
names = [r for r in project["dependencies"]] + [r for e in sys.argv[1].split(",") for r in extras[e]]
print(", ".join(names))
PY
)
  echo "bootstrap: first run: installing qlkb into .venv (editable) with its extras [$EXTRAS]: $deps" >&2
  echo "bootstrap: this downloads and installs the packages above and takes a few minutes" >&2
fi
pip_install "pip>=23" --upgrade "pip>=23"
pip_install "qlkb and its extras [$EXTRAS]" -e ".[$EXTRAS]"
if ! .venv/bin/python scripts/check_extras.py --import; then
  echo "bootstrap: pip reported success, but the modules above cannot be imported from .venv; fix the" \
    "install (or delete .venv and run make again)" >&2
  exit 1
fi
