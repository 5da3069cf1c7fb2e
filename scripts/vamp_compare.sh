#!/usr/bin/env bash
# VAMP's RRTConnect against tetherplan's on the same Panda MotionBenchMaker problems, on this
# machine, one thread each: per set VAMP's median, tetherplan's median and their ratio, then
# the median of the per-set ratios. Not part of the test command.
#
#   VAMP_PYTHONPATH=DIR scripts/vamp_compare.sh PROBLEMS.json [OUT_DIR]
#
# PROBLEMS.json: from scripts/mbm_problems.py. VAMP_PYTHONPATH: a folder where `import vamp`
# finds a build of VAMP's Python module with the Panda (VAMP's README says how to build it;
# this project keeps no recipe of it). VAMP_PYTHON (default python3): an interpreter with
# numpy for it. OUT_DIR (default target/mbm): vamp.json and tetherplan.json, every problem's
# result. tetherplan is built in release mode here (nice -n 10).
#
# VAMP runs as its scripts/evaluate_mbm.py does: `configure_robot_and_planner_with_kwargs`
# ("panda", "rrtc": range 1.0, its defaults otherwise), the Halton sampler reset per
# problem, the environment from `problem_dict_to_vamp`, a problem valid when `validate`
# passes its start and a goal; the time is its planning time (`nanoseconds`, no
# simplification). tetherplan: `tetherplan bench mbm` (its doc comment says what is timed).
set -euo pipefail

problems=${1:?usage: VAMP_PYTHONPATH=DIR scripts/vamp_compare.sh PROBLEMS.json [OUT_DIR]}
out=${2:-target/mbm}
: "${VAMP_PYTHONPATH:?set VAMP_PYTHONPATH to a folder with a build of VAMP's Python module}"
python=${VAMP_PYTHON:-python3}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$root" rev-parse --short HEAD)"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "load before: $(uptime)"

PYTHONPATH="$VAMP_PYTHONPATH" "$python" - "$problems" "$out/vamp.json" <<'EOF'
import json
import sys

import vamp

problems, out = sys.argv[1], sys.argv[2]
data = json.load(open(problems))
module, planner, settings, _ = vamp.configure_robot_and_planner_with_kwargs("panda", "rrtc")
sampler = module.halton()
runs = []
for name, pset in data["problems"].items():
    for problem in pset:
        env = vamp.problem_dict_to_vamp(problem)
        valid = module.validate(problem["start"], env) and any(
            module.validate(goal, env) for goal in problem["goals"])
        run = {"set": name, "index": problem["index"], "valid": bool(valid), "solved": False,
               "time_s": 0.0}
        if valid:
            sampler.reset()
            result = planner(problem["start"], problem["goals"], env, settings, sampler)
            run.update(solved=bool(result.solved), time_s=result.nanoseconds * 1e-9,
                       iterations=result.iterations)
        runs.append(run)
json.dump({"range": settings.range, "runs": runs}, open(out, "w"))
print(f"VAMP: {len(runs)} problems, {sum(r['solved'] for r in runs)} solved", file=sys.stderr)
EOF

(cd "$root" && nice -n 10 cargo build --release --locked -q -p tetherplan-cli)
"$root/target/release/tetherplan" bench mbm "$problems" --json "$out/tetherplan.json" >/dev/null 2>&1

echo "load after: $(uptime)"
python3 - "$out/vamp.json" "$out/tetherplan.json" <<'EOF'
import json
import statistics
import sys


def quantile(values, p):
    """pandas' describe(): linear between the nearest ranks."""
    values = sorted(values)
    if not values:
        return None
    position = p * (len(values) - 1)
    below = int(position)
    above = min(below + 1, len(values) - 1)
    return values[below] + (values[above] - values[below]) * (position - below)


vamp = json.load(open(sys.argv[1]))["runs"]
tether = json.load(open(sys.argv[2]))
tp_sets = {s["set"]: s for s in tether["sets"]}
print("| set | VAMP valid/solved | VAMP median | tetherplan valid/solved | tetherplan median | ratio |")
print("|---|---|---|---|---|---|")
ratios = []
for name, summary in tp_sets.items():
    runs = [r for r in vamp if r["set"] == name]
    times = [r["time_s"] for r in runs if r["solved"]]
    v_median = quantile(times, 0.5)
    t_median = summary["median_s"]
    ratio = t_median / v_median if v_median and t_median else None
    if ratio:
        ratios.append(ratio)
    valid = sum(r["valid"] for r in runs)
    shown = lambda value, scale, form: "-" if value is None else format(value * scale, form)
    print(f"| {name} | {valid}/{len(times)} of {len(runs)} | "
          f"{shown(v_median, 1e6, '.0f')} µs | {summary['valid']}/{summary['solved']} of "
          f"{summary['problems']} | {shown(t_median, 1e3, '.3f')} ms | "
          f"{shown(ratio, 1, '.1f')}× |")
if ratios:
    print(f"\nmedian of the {len(ratios)} per-set ratios: {statistics.median(ratios):.1f}×")
EOF
