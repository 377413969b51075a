#!/usr/bin/env bash
# The default benchmark suite (a few minutes), its JSON named by commit, and the comparison with
# the newest baseline in benchmarks/baselines/ (compare.py flags > 10 % slower).
#
#   bash benchmarks/run_bench.sh                 # run, write $BUILD/bench/<commit>.json, compare
#   bash benchmarks/run_bench.sh --baseline      # run and write benchmarks/baselines/<commit>.json
#   bash benchmarks/run_bench.sh [--baseline] --benchmark_filter=Evaluate   # extra perisif_bench flags
#
# Environment: PERISIF_BUILD (default build/, else build-bench/), REPETITIONS (3; the median is
# compared). <commit> is `git rev-parse --short HEAD`, with "-dirty" when the tree has changes.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ -n "${PERISIF_BUILD:-}" ]]; then BUILD="$PERISIF_BUILD"
elif [[ -f "$ROOT/build/CMakeCache.txt" ]]; then BUILD="$ROOT/build"
else BUILD="$ROOT/build-bench"; fi
baseline=0
args=()
for a in "$@"; do
  if [[ "$a" == --baseline ]]; then baseline=1; else args+=("$a"); fi
done
# (the build output goes to a log: shown only when the build fails)
# Re-configure first: the commit compiled into the programs (build_info.hpp) is taken at
# configure time and would otherwise go stale when HEAD moves.
cmake -S "$ROOT" -B "$BUILD" > "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 &&
cmake --build "$BUILD" --target perisif_bench -j2 >> "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 ||
  { tail -40 "${TMPDIR:-/tmp}/perisif_bench_build.$$.log"; exit 1; }
commit="$(git -C "$ROOT" rev-parse --short HEAD)"
[[ -z "$(git -C "$ROOT" status --porcelain --untracked-files=no)" ]] || commit="$commit-dirty"
if ((baseline)); then out="$ROOT/benchmarks/baselines/$commit.json"
else mkdir -p "$BUILD/bench"; out="$BUILD/bench/$commit.json"; fi
prev="$(ls -t "$ROOT"/benchmarks/baselines/*.json 2>/dev/null | grep -v "/$commit.json$" | head -1 || true)"
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); commit $commit; load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/benchmarks/perisif_bench" --benchmark_repetitions="${REPETITIONS:-3}" \
  --benchmark_report_aggregates_only=true --benchmark_out="$out" --benchmark_out_format=json "${args[@]}"
echo "wrote $out"
if [[ -n "$prev" ]]; then
  echo
  /usr/bin/python3 "$ROOT/benchmarks/compare.py" "$prev" "$out"
fi
