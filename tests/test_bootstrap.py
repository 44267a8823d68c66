"""scripts/bootstrap.sh installs every extra, checks every one imports, and hides only noise."""

import re
import subprocess
import tomllib

from .conftest import ROOT, _check_extras

BOOTSTRAP = (ROOT / "scripts" / "bootstrap.sh").read_text()

SETUPTOOLS_NOTICE = """\
  /tmp/pip-build-env-1zgsihgu/overlay/lib/python3.11/site-packages/setuptools/command/editable_wheel.py:354: BuildBackendWarning: Editable installation.
  !!

          ********************************************************************************
          Please be careful with folders in your working directory with the same
          name as your package as they may take precedence during imports.
          ********************************************************************************

  !!
    with strategy, WheelFile(wheel_path, "w") as wheel_obj:
WARNING: Location 'file:///opt/pypi-more/simple/dask/' is ignored: it is neither a file nor a directory.
"""


def test_the_bootstrap_installs_and_checks_every_extra_of_pyproject():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    imports = _check_extras().IMPORTS
    assert set(imports) == {""} | set(extras)
    assert all(imports[e] for e in extras)
    installed = re.search(r"^EXTRAS=([\w,]+)$", BOOTSTRAP, re.M).group(1).split(",")
    assert sorted(installed) == sorted(extras)
    assert "scripts/check_extras.py --import" in BOOTSTRAP and "|| true" not in BOOTSTRAP


def _filter(tmp_path, text):
    log = tmp_path / "pip.log"
    log.write_text(text)
    function = re.search(r"^show_unless_noise\(\) \{.*?^\}$", BOOTSTRAP, re.M | re.S).group(0)
    out = subprocess.run(["bash", "-c", f'{function}\nshow_unless_noise'], env={"LOG": str(log), "PATH": "/usr/bin:/bin"},
                         capture_output=True, text=True, check=True)
    return out.stderr


def test_the_bootstrap_hides_the_editable_install_notice_and_nothing_else(tmp_path):
    assert _filter(tmp_path, SETUPTOOLS_NOTICE) == ""
    errors = "ERROR: No matching distribution found for dask>=2099\n  a detail, indented\n!! not a notice\n"
    assert _filter(tmp_path, SETUPTOOLS_NOTICE + errors) == errors
    assert _filter(tmp_path, errors + SETUPTOOLS_NOTICE) == errors


def test_the_bootstrap_readme_and_pyproject_name_the_same_pythons():
    requires = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"]
    assert requires == ">=3.11,<3.14"
    assert 'PYTHONS="3.11, 3.12 or 3.13"' in BOOTSTRAP
    assert "not (3, 11) <= sys.version_info[:2] < (3, 14)" in BOOTSTRAP
    readme = (ROOT / "README.md").read_text()
    assert "Python 3.11, 3.12 or 3.13" in readme and "or newer" not in readme


def test_the_bootstraps_first_run_names_what_it_installs(tmp_path):
    """The first run (no qlkb in .venv) says it installs qlkb and lists every requirement it pulls in."""
    snippet = re.search(r"deps=\$\(\.venv/bin/python - \"\$EXTRAS\" <<'PY'\n(.*?)\nPY\n", BOOTSTRAP, re.S).group(1)
    extras = re.search(r"^EXTRAS=([\w,]+)$", BOOTSTRAP, re.M).group(1)
    out = subprocess.run(["python3", "-c", snippet, extras], cwd=ROOT, capture_output=True, text=True, check=True)
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    listed = out.stdout.strip().split(", ")
    assert listed == project["dependencies"] + [r for e in extras.split(",") for r in project["optional-dependencies"][e]]
    assert 'echo "bootstrap: first run: installing qlkb into .venv (editable) with its extras [$EXTRAS]: $deps"' in BOOTSTRAP
