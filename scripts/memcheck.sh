#!/usr/bin/env bash
# Runs the OMPL bridge's test binaries under valgrind's memcheck: any invalid memory access,
# use of uninitialised memory or definite leak fails the run (exit 1).
#
#   bash scripts/memcheck.sh            # all three binaries
#   bash scripts/memcheck.sh time_limit # one of them
#
# Binaries: tests/ompl_bridge.rs (every planner of the table, errors, panics, logging),
# tests/time_limit.rs (slow checker, cancellation from another thread: a stopped plan frees
# everything), tests/concurrency.rs (plans from several threads at once).
#
# scripts/memcheck.supp suppresses OMPL 1.5.2's own defects, each named there; nothing of
# tetherplan's. Under valgrind everything runs 20-50 times slower: the overruns that
# tests/time_limit.rs allows and the time limit of the test of every planner in
# tests/ompl_bridge.rs are scaled (TETHERPLAN_TEST_TIME_SCALE), and the two tests whose
# planners must *succeed* within a short wall-clock limit are skipped. Valgrind runs one
# thread at a time; --fair-sched=yes hands the core round in turn, without which a planner's
# worker thread can starve the thread that checks for a solution (PRM's roadmap grew for
# 200 s without its solution check running, in a CI run on 2026-12-24).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v valgrind >/dev/null 2>&1; then
  echo "memcheck: valgrind is not installed (apt-get install valgrind)" >&2
  exit 2
fi

tests=("$@")
[ "${#tests[@]}" -gt 0 ] || tests=(ompl_bridge time_limit concurrency)

export RUST_BACKTRACE=0  # capturing backtraces of the expected panics is slow under valgrind
export TETHERPLAN_TEST_TIME_SCALE=20

for name in "${tests[@]}"; do
  binary=$(cargo test --locked -p tetherplan --test "$name" --no-run --message-format=json 2>/dev/null |
    grep '"kind":\["test"\]' | grep "\"name\":\"$name\"" |
    grep -o '"executable":"[^"]*"' | tail -n 1 | sed 's/^"executable":"//; s/"$//')
  if [ -z "$binary" ]; then
    echo "memcheck: could not build tests/$name.rs" >&2
    exit 2
  fi
  echo "memcheck: $name ($binary)" >&2
  valgrind --fair-sched=yes --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
    --error-exitcode=1 --suppressions=scripts/memcheck.supp --quiet \
    "$binary" --test-threads=1 --skip optimizing_planners_respect_the_time_limit \
    --skip bitrrt_joins_its_trees_at_a_fine_resolution
done
echo "memcheck: no memory errors, no definite leaks" >&2
