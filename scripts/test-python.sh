#!/usr/bin/env bash
# The Python bindings' tests: builds python/ (PyO3, maturin) into a virtual environment under
# target/, with pytest, numpy and mypy (pinned: the tests run its stubtest and `mypy --strict`
# on the examples) from PyPI, and runs python/tests. The extension is built with
# the dev profile (optimized dependencies) in the root target directory, so that it reuses the
# core crate and the dependencies `cargo test` compiled: `pip install ./python` alone builds
# release.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
py="$venv/bin/python"
# maturin's build backend runs the maturin binary of the environment.
export PATH="$PWD/$venv/bin:$PATH"
"$py" -m pip install --quiet --disable-pip-version-check "maturin>=1.16,<2" "pytest>=8" "numpy>=2" "mypy==1.19.1"
CARGO_TARGET_DIR="$PWD/target" MATURIN_PEP517_ARGS="--profile dev" \
  "$py" -m pip install --quiet --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./python
"$py" -m pytest -q python/tests
