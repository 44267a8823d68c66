#!/usr/bin/env bash
# Install what `make demo` and `make test` need on a fresh Debian machine with Python 3.11:
# SWI-Prolog (Debian package swi-prolog-nox), Python's venv module, a virtual environment at
# .venv and qlkb in it in editable mode with its test dependencies. Safe to run again.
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

if ! command -v "$PYTHON" >/dev/null 2>&1; then
  echo "bootstrap: $PYTHON not found; qlkb needs Python 3.11 or newer (set PYTHON=...)" >&2
  exit 1
fi
if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
  echo "bootstrap: $PYTHON is $("$PYTHON" -V 2>&1); qlkb needs Python 3.11 or newer (set PYTHON=...)" >&2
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

.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade "pip>=23" 2>&1 | grep -v '^WARNING: Location' >&2 || true
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e '.[test,irsim,dask,orca]' 2>&1 | grep -v '^WARNING: Location' >&2 || true
.venv/bin/python -c 'import qlkb, numba, pyswip, click, hypothesis' || {
  echo "bootstrap: installing qlkb into .venv failed (see the messages above)" >&2
  exit 1
}
