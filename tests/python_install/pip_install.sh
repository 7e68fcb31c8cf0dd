#!/usr/bin/env bash
# `pip install .` of the source tree into a fresh venv, then the Python tests (python/tests)
# against the installed package gran, not the build tree's:
#   pip_install.sh SOURCE_DIR
# ctest (tests/python_install/CMakeLists.txt) sets GRAN_BIN, GRAN_FORMATS_FIXTURES and
# GRAN_TEST_TMP, which the tests need, and GRAN_PYTHON, Debian's interpreter: the venv sees its
# packages (--system-site-packages: scikit-build-core, pytest, h5py, MDAnalysis, ...).
# Exit 77 (skipped) if that interpreter has no scikit-build-core (Debian 12).
set -euo pipefail
source_dir=$(cd "${1:?usage: pip_install.sh SOURCE_DIR}" && pwd)
python=${GRAN_PYTHON:-/usr/bin/python3}
unset PYTHONPATH  # nothing of a build tree: only the installed gran can be imported

if ! "$python" -c "import scikit_build_core" 2>/dev/null; then
  echo "skipped: $python cannot import scikit_build_core, the build backend of pyproject.toml" \
    "(python3-scikit-build-core, Debian 13 on)"
  exit 77
fi

mkdir -p "${GRAN_TEST_TMP:-/tmp}"
tmp=$(mktemp -d "${GRAN_TEST_TMP:-/tmp}/pip-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
venv=$tmp/venv
"$python" -m venv --system-site-packages "$venv"

# Offline: the build backend and pybind11 are the system's, numpy too (--no-deps). The build
# directories (pip's and scikit-build-core's temporary ones) go under $tmp as well, no wheel
# into a pip cache.
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1 PIP_NO_CACHE_DIR=1 TMPDIR=$tmp
"$venv/bin/python" -m pip install --no-build-isolation --no-deps --no-index "$source_dir"
"$venv/bin/python" -m pip show --files gran  # what the wheel installed

# Away from the source tree (python -m puts the working directory on sys.path).
cd "$tmp"
file=$("$venv/bin/python" -c "import gran; print(gran.__file__)")
echo "gran imported from $file"
[[ $file == "$venv"/* ]] || { echo "gran is not the one installed in $venv" >&2; exit 1; }

# The tests themselves run with the same check (pytest puts python/tests on sys.path).
mkdir "$tmp/plugin"
cat >"$tmp/plugin/gran_installed.py" <<PY
import gran
assert gran.__file__.startswith("$venv/"), f"gran imported from {gran.__file__}"
PY
PYTHONPATH=$tmp/plugin "$venv/bin/python" -m pytest -q -p no:cacheprovider -p gran_installed \
  "$source_dir/python/tests"
