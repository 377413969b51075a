#!/usr/bin/env bash
# Scaling with work (benchmarks/README.md): cost per particle-step of the force evaluation from
# 1e4 to 4e6 particles (2D, m = 3) and to 2e6 (3D slab, 7 periodic layers, m = 3) at 1 and 2
# threads, and the peak RSS per particle, one process per size (perisif_bench_memory). Then
# scaling_report.py prints the tables and whether the cost stays within 20 % from the smallest
# size that does not fit the L2 cache to the largest.
#
#   bash benchmarks/scaling.sh          # about 5–10 minutes on 2 quiet cores, 1.5 GB of memory
#
# Environment: PERISIF_BUILD (default build/, else build-bench/), OUT (default $BUILD/scaling).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ -n "${PERISIF_BUILD:-}" ]]; then BUILD="$PERISIF_BUILD"
elif [[ -f "$ROOT/build/CMakeCache.txt" ]]; then BUILD="$ROOT/build"
else BUILD="$ROOT/build-bench"; fi
OUT="${OUT:-$BUILD/scaling}"
mkdir -p "$OUT"
# (the build output goes to a log: shown only when the build fails)
# Re-configure first: the commit compiled into the programs (build_info.hpp) is taken at
# configure time and would otherwise go stale when HEAD moves.
cmake -S "$ROOT" -B "$BUILD" > "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 &&
cmake --build "$BUILD" --target perisif_bench perisif_bench_memory -j2 >> "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 ||
  { tail -40 "${TMPDIR:-/tmp}/perisif_bench_build.$$.log"; exit 1; }
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); commit $(git -C "$ROOT" rev-parse --short HEAD); load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/benchmarks/perisif_bench" --scaling --benchmark_filter='BM_Scaling' \
  --benchmark_out="$OUT/scaling.json" --benchmark_out_format=json
: > "$OUT/memory.jsonl"
for side in 100 200 400 800 1400 2000; do
  "$BUILD/benchmarks/perisif_bench_memory" 2 "$side" 3 5 | tee -a "$OUT/memory.jsonl"
done
for side in 38 76 151 302 535; do
  "$BUILD/benchmarks/perisif_bench_memory" 3 "$side" 3 5 | tee -a "$OUT/memory.jsonl"
done
L2="$(cat /sys/devices/system/cpu/cpu0/cache/index2/size 2>/dev/null || echo 2048K)"
/usr/bin/python3 "$ROOT/benchmarks/scaling_report.py" "$OUT/scaling.json" "$OUT/memory.jsonl" --l2 "$L2"
