#!/usr/bin/env bash
# Fetches tetherplan's public test robots from PyPI's `example-robot-data` wheel (about
# 131 MB, downloaded once) into a cache that is never committed:
#   ${TETHERPLAN_ROBOTS:-${XDG_CACHE_HOME:-$HOME/.cache}/tetherplan/robots}
# It unpacks the UR, Panda and Baxter descriptions (URDFs, collision meshes, SRDFs), then
# composes (scripts/compose_robots.py) the dual Panda (two panda.urdf arms with hands on a
# common stand, prefixed names, a TCP frame per hand) and Baxter with a TCP frame per arm,
# samples the dual Panda's SRDF pairs between the arms (the srdf_pairs example, as MoveIt's
# setup assistant does), and writes assets/scenes/{dual_panda,baxter,baxter_handover}.toml.
# It links assets/robots/fetched to the cache (git ignores the link) so that the scenes find
# the robots. Running it again reuses the wheel, the unpacked files and the sampled SRDF.
#
# Tests that need these robots skip without them, and fail under TETHERPLAN_REQUIRE_ROBOTS=1
# (set by .ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."

VERSION="6.0.0"
CACHE="${TETHERPLAN_ROBOTS:-${XDG_CACHE_HOME:-$HOME/.cache}/tetherplan/robots}"
OUT="$CACHE/$VERSION"
# The URDFs name their meshes `package://example-robot-data/robots/...`: the unpacked
# folder is called `example-robot-data` so that the loader finds it from the composed URDFs
# beside it.
ROBOTS="$OUT/example-robot-data"
UR3="$ROBOTS/robots/ur_description/urdf/ur3_robot.urdf"
PANDA="$ROBOTS/robots/panda_description/urdf/panda.urdf"
BAXTER="$ROBOTS/robots/baxter_description/urdf/baxter.urdf"

if [[ ! -f "$UR3" || ! -f "$PANDA" || ! -f "$BAXTER" ]]; then
    pip=(pip)
    command -v pip >/dev/null || pip=(python3 -m pip)
    "${pip[@]}" --version >/dev/null 2>&1 || { echo "fetch-robots: pip is needed" >&2; exit 1; }
    command -v unzip >/dev/null || { echo "fetch-robots: unzip is needed" >&2; exit 1; }
    mkdir -p "$CACHE/wheel"
    if ! ls "$CACHE/wheel"/example_robot_data-"$VERSION"-*.whl >/dev/null 2>&1; then
        "${pip[@]}" download --quiet --no-deps "example-robot-data==$VERSION" -d "$CACHE/wheel"
    fi
    wheel=$(ls "$CACHE/wheel"/example_robot_data-"$VERSION"-*.whl | head -n 1)
    unpack="$CACHE/unpack.$$"
    rm -rf "$unpack"
    share='cmeel.prefix/share/example-robot-data/robots'
    unzip -q "$wheel" "$share/ur_description/*" "$share/panda_description/*" \
        "$share/baxter_description/*" -d "$unpack"
    rm -rf "$ROBOTS"
    mkdir -p "$ROBOTS"
    mv "$unpack/$share" "$ROBOTS/robots"
    rm -rf "$unpack"
fi
for urdf in "$UR3" "$PANDA" "$BAXTER"; do
    [[ -f "$urdf" ]] || { echo "fetch-robots: $urdf missing after unpacking" >&2; exit 1; }
done

python3 scripts/compose_robots.py "$ROBOTS" "$OUT" assets/scenes
SRDF="$OUT/dual_panda/dual_panda.srdf"
# The sampled pairs depend on the composed robot, its per-arm SRDF and the sampling code:
# sample again when any one's content changed since. (They are sampled on the collision
# model of the time; a tighter model later leaves them conservative.)
key=$(cat "$OUT/dual_panda/dual_panda.urdf" "$OUT/dual_panda/dual_panda_arms.srdf" \
    crates/tetherplan/examples/srdf_pairs.rs crates/tetherplan/src/collision/sampling.rs \
    | sha256sum | cut -d' ' -f1)
if [[ ! -f "$SRDF" || "$(cat "$OUT/dual_panda/.sampled-key" 2>/dev/null)" != "$key" ]]; then
    echo "fetch-robots: sampling the dual Panda's pairs between the arms" >&2
    cargo run --quiet --locked -p tetherplan --example srdf_pairs -- \
        "$OUT/dual_panda/dual_panda.urdf" "$OUT/dual_panda/dual_panda_arms.srdf" \
        "$SRDF" left_ right_
    echo "$key" >"$OUT/dual_panda/.sampled-key"
fi

mkdir -p assets/robots
if [[ "$(readlink assets/robots/fetched 2>/dev/null)" != "$OUT" ]]; then
    rm -f assets/robots/fetched
    ln -s "$OUT" assets/robots/fetched
fi
echo "UR3:        $UR3"
echo "Panda:      $PANDA"
echo "Baxter:     $OUT/baxter/baxter.urdf"
echo "Dual Panda: $OUT/dual_panda/dual_panda.urdf ($SRDF)"
echo "scenes:     assets/scenes/dual_panda.toml, baxter.toml, baxter_handover.toml"
