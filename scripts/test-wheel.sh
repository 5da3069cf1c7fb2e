#!/usr/bin/env bash
# Builds the Python bindings' one abi3 wheel (CPython >= 3.9) and tests it as a user installs
# it: in a fresh virtual environment on Python 3.9 with numpy 1.26 and on Python 3.12 with
# numpy 2 (pyenv's, or PY39=/path PY312=/path), it installs the wheel, checks with ldd that
# the extension finds OMPL and its boost libraries inside the wheel (maturin's auditwheel
# repair grafts them into tetherplan.libs/ with patchelf), runs the mplib-style example and
# the pytest suite (stubtest and mypy --strict included). Not part of the main test command:
# the release build alone takes minutes. The wheel is left in target/wheels/.
#
#     bash scripts/test-wheel.sh            # build, then test on both Pythons
#     WHEEL=target/wheels/x.whl bash scripts/test-wheel.sh   # test a wheel built before
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

pyenv_python() { # the newest pyenv CPython of minor version $1
  local dir
  dir=$(ls -d "$HOME"/.pyenv/versions/"$1".* 2>/dev/null | sort -V | tail -1)
  [ -n "$dir" ] && echo "$dir/bin/python" || echo "python$1"
}
py39=${PY39:-$(pyenv_python 3.9)}
py312=${PY312:-$(pyenv_python 3.12)}

if [ -z "${WHEEL:-}" ]; then
  build=target/wheel-build-venv
  [ -x "$build/bin/python" ] || python3 -m venv "$build"
  "$build/bin/python" -m pip install --quiet --disable-pip-version-check "maturin>=1.16,<2" "patchelf>=0.17"
  rm -f target/wheels/tetherplan-*.whl
  # --auditwheel repair: copy every shared library outside the manylinux policy (OMPL, boost)
  # into the wheel and point the extension's RPATH at it (patchelf, from PyPI above).
  # RUSTFLAGS set (empty unless the caller chose flags) replaces .cargo/config.toml's
  # target-cpu=x86-64-v3: a manylinux wheel must run on any x86-64 CPU.
  PATH="$root/$build/bin:$PATH" CARGO_TARGET_DIR="$root/target" RUSTFLAGS="${RUSTFLAGS-}" \
    "$build/bin/maturin" build --release --strip --auditwheel repair \
    --manifest-path python/Cargo.toml --out target/wheels
  WHEEL=$(ls target/wheels/tetherplan-*.whl)
fi
[ "$(echo "$WHEEL" | wc -w)" -eq 1 ] || { echo "test-wheel: expected one wheel, got: $WHEEL" >&2; exit 1; }
case "$WHEEL" in
  *-cp39-abi3-*) ;;
  *) echo "test-wheel: $WHEEL is not a cp39-abi3 wheel" >&2; exit 1 ;;
esac
echo "wheel: $WHEEL ($(du -h "$WHEEL" | cut -f1))"
wheel_abs=$(realpath "$WHEEL")

test_on() { # python, numpy requirement
  local python=$1 numpy=$2 venv
  venv=$(mktemp -d /tmp/tetherplan-wheel-XXXXXX)
  "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$wheel_abs" "$numpy" "pytest>=8" "mypy==1.19.1"
  echo "== $("$venv/bin/python" --version), numpy $("$venv/bin/python" -c 'import numpy; print(numpy.__version__)'), $venv"
  local extension
  extension=$("$venv/bin/python" -c 'import tetherplan._native as m; print(m.__file__)')
  # Every OMPL and boost library the extension loads must come from the wheel.
  local outside
  outside=$(ldd "$extension" | grep -E 'libompl|libboost' | grep -v "/tetherplan.libs/" || true)
  ldd "$extension" | grep -E 'libompl|libboost|not found' || true
  if [ -n "$outside" ] || ldd "$extension" | grep -q 'not found'; then
    echo "test-wheel: the extension does not resolve its libraries inside the wheel" >&2
    exit 1
  fi
  # From outside the repository, so that nothing but the installed wheel is imported.
  (cd "$venv" && "$venv/bin/python" "$root/examples/python/mplib_style.py")
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "$root/python/tests"
  rm -rf "$venv"
}

test_on "$py39" "numpy==1.26.4"
test_on "$py312" "numpy>=2,<3"
echo "test-wheel: $WHEEL passed on Python 3.9 (numpy 1.26) and 3.12 (numpy 2)"
