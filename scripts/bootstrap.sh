#!/usr/bin/env bash
# Installs what tetherplan needs on a Debian 12 machine with Rust and is missing:
# pkg-config and OMPL (Debian's libompl-dev). Safe to run again: it installs nothing that
# is already there.
set -euo pipefail

need=()
command -v pkg-config >/dev/null 2>&1 || need+=(pkg-config)
if ! pkg-config --exists ompl 2>/dev/null; then need+=(libompl-dev); fi
command -v c++ >/dev/null 2>&1 || need+=(g++)

if [ "${#need[@]}" -gt 0 ]; then
  echo "bootstrap: installing ${need[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi
