#!/usr/bin/env bash
# Installs what tetherplan needs on a Debian 12 machine with Rust and is missing:
# pkg-config and OMPL (Debian's libompl-dev); Node.js and npm, which install three.js (pinned
# by viewer/package-lock.json) for the HTML viewer; and Chromium, in which the viewer's test
# runs; valgrind, under which CI runs the OMPL bridge's tests; urdfdom's check_urdf
# (liburdfdom-tools), which a test runs on every bundled URDF; python3 and its venv module
# (python3-venv), in which scripts/test-python.sh builds and tests the Python bindings (PyO3
# needs no Python headers for an extension module); pip and unzip, with which
# scripts/fetch-robots.sh fetches the public test robots (PyPI's example-robot-data), which it
# runs last; and Debian's ompl-demos, whose ompl_benchmark_statistics turns an OMPL benchmark
# log into a Planner Arena database (a test runs it on `tetherplan bench`'s logs). Safe to run
# again: it installs and fetches nothing that is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v pkg-config >/dev/null 2>&1 || need+=(pkg-config)
if ! pkg-config --exists ompl 2>/dev/null; then need+=(libompl-dev); fi
command -v c++ >/dev/null 2>&1 || need+=(g++)
command -v node >/dev/null 2>&1 || need+=(nodejs)
command -v npm >/dev/null 2>&1 || need+=(npm)
[ -x /usr/bin/chromium ] || need+=(chromium)
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
[ -x /usr/bin/ompl_benchmark_statistics ] || need+=(ompl-demos)
command -v check_urdf >/dev/null 2>&1 || need+=(liburdfdom-tools)
command -v python3 >/dev/null 2>&1 || need+=(python3)
python3 -c 'import ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
command -v unzip >/dev/null 2>&1 || need+=(unzip)
command -v pip >/dev/null 2>&1 || python3 -m pip --version >/dev/null 2>&1 || need+=(python3-pip)

if [ "${#need[@]}" -gt 0 ]; then
  echo "bootstrap: installing ${need[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi

# three.js for the viewer, exactly as the lock file pins it; again only when the lock file
# changed since the last install.
installed=viewer/node_modules/.package-lock.json
if [ ! -f "$installed" ] || [ viewer/package-lock.json -nt "$installed" ]; then
  echo "bootstrap: npm ci in viewer/" >&2
  (cd viewer && npm ci --no-audit --no-fund >&2)
fi

# The public test robots (dual Panda, Baxter) and their scenes; cached, so again only once.
bash scripts/fetch-robots.sh >&2
