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
# Each side's median is over the problems it solved; the last columns take only the problems
# both solved (the robots differ: the two Pandas' fingers and joint limits, see
# docs/benchmarks.md).
set -euo pipefail

problems=${1:?usage: VAMP_PYTHONPATH=DIR scripts/vamp_compare.sh PROBLEMS.json [OUT_DIR]}
out=${2:-target/mbm}
: "${VAMP_PYTHONPATH:?set VAMP_PYTHONPATH to a folder with a build of the VAMP Python module}"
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

# The paths given are the caller's; tetherplan runs in the project's root, where its default
# robot files are.
problems=$(realpath "$problems")
out=$(realpath "$out")
(cd "$root" && nice -n 10 cargo build --release --locked -q -p tetherplan-cli)
# Its table goes to $out/tetherplan.json; its errors stay on stderr.
(cd "$root" && target/release/tetherplan bench mbm "$problems" --json "$out/tetherplan.json" >/dev/null)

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
tp_runs = {(r["set"], r["index"]): r for r in tether["runs"]}
shown = lambda value, scale, form: "-" if value is None else format(value * scale, form)
print("| set | VAMP valid/solved | VAMP median | tetherplan valid/solved | tetherplan median "
      "| ratio | both solved | ratio on those |")
print("|---|---|---|---|---|---|---|---|")
ratios, common_ratios = [], []
for summary in tether["sets"]:
    name = summary["set"]
    runs = [r for r in vamp if r["set"] == name]
    v_median = quantile([r["time_s"] for r in runs if r["solved"]], 0.5)
    t_median = summary["median_s"]
    ratio = t_median / v_median if v_median and t_median else None
    # The problems both solved: the same starts, goals and obstacles on both sides.
    both = [(r, tp_runs[(name, r["index"])]) for r in runs
            if r["solved"] and tp_runs.get((name, r["index"]), {}).get("solved")]
    v_both = quantile([v["time_s"] for v, _ in both], 0.5)
    t_both = quantile([t["time_s"] for _, t in both], 0.5)
    common = t_both / v_both if v_both and t_both else None
    ratios += [ratio] if ratio else []
    common_ratios += [common] if common else []
    solved = sum(r["solved"] for r in runs)
    valid = sum(r["valid"] for r in runs)
    print(f"| {name} | {valid}/{solved} of {len(runs)} | {shown(v_median, 1e6, '.0f')} µs | "
          f"{summary['valid']}/{summary['solved']} of {summary['problems']} | "
          f"{shown(t_median, 1e3, '.2f')} ms | {shown(ratio, 1, '.1f')}× | {len(both)} | "
          f"{shown(common, 1, '.1f')}× |")
if ratios:
    print(f"\nmedian of the {len(ratios)} per-set ratios: {statistics.median(ratios):.1f}× "
          f"(on the problems both solved: {statistics.median(common_ratios):.1f}×)")
EOF
