#!/usr/bin/env bash
# Fetches the real UR3 and Panda URDFs, with their collision meshes, from PyPI's
# `example-robot-data` wheel (about 131 MB) into a cache that is never committed:
#   ${TETHERPLAN_ROBOTS:-${XDG_CACHE_HOME:-$HOME/.cache}/tetherplan/robots}
# and prints the two URDF paths. Running it again reuses the unpacked cache.
#
# The benches and the opt-in test `TETHERPLAN_ROBOTS=... cargo test -p tetherplan --test
# spheres` read the robots from that folder.
set -euo pipefail

VERSION="6.0.0"
CACHE="${TETHERPLAN_ROBOTS:-${XDG_CACHE_HOME:-$HOME/.cache}/tetherplan/robots}"
# The URDFs name their meshes `package://example-robot-data/robots/...`: the unpacked
# folder is called `example-robot-data` so that the loader finds it.
ROBOTS="$CACHE/$VERSION/example-robot-data"
UR3="$ROBOTS/robots/ur_description/urdf/ur3_robot.urdf"
PANDA="$ROBOTS/robots/panda_description/urdf/panda.urdf"

if [[ ! -f "$UR3" || ! -f "$PANDA" ]]; then
    command -v pip >/dev/null || { echo "fetch-robots: pip is needed" >&2; exit 1; }
    command -v unzip >/dev/null || { echo "fetch-robots: unzip is needed" >&2; exit 1; }
    mkdir -p "$CACHE/wheel"
    pip download --quiet --no-deps "example-robot-data==$VERSION" -d "$CACHE/wheel"
    wheel=$(ls "$CACHE/wheel"/example_robot_data-"$VERSION"-*.whl | head -n 1)
    unpack="$CACHE/unpack.$$"
    rm -rf "$unpack"
    unzip -q "$wheel" 'cmeel.prefix/share/example-robot-data/robots/ur_description/*' \
        'cmeel.prefix/share/example-robot-data/robots/panda_description/*' -d "$unpack"
    rm -rf "$ROBOTS"
    mkdir -p "$ROBOTS"
    mv "$unpack/cmeel.prefix/share/example-robot-data/robots" "$ROBOTS/robots"
    rm -rf "$unpack"
fi
for urdf in "$UR3" "$PANDA"; do
    [[ -f "$urdf" ]] || { echo "fetch-robots: $urdf missing after unpacking" >&2; exit 1; }
done
echo "UR3:   $UR3"
echo "Panda: $PANDA"
