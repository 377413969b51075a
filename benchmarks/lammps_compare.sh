#!/usr/bin/env bash
# The LAMMPS comparison (benchmarks/README.md): the LAMMPS PERI example equivalent
# (benchmarks/lammps/peri_lps.in) on 1 MPI rank and on $LAMMPS_NP ranks, perisif on the same
# scene (verification/scenes/lammps_peri_example.toml) with 1 and 2 threads, in one session, and
# a table of particle-steps/s, bond-updates/s and the perisif/LAMMPS ratios. The four runs are
# repeated REPS times, interleaved (LAMMPS 1, LAMMPS NP, perisif 1, perisif 2, then again), and
# the table gives the best (fastest) repetition of each, with the spread of all of them: on a
# shared machine the best is the least disturbed. Then the kinetic-energy cross-check of perisif
# against the plain scalar reference (perisif_reference_check).
#
#   bash benchmarks/lammps_compare.sh            # everything (about 8 minutes on 2 quiet cores)
#
# Environment: PERISIF_BUILD (build folder; default build/, else build-bench/), OUT (where the
# runs and lammps_compare.json go; default $PERISIF_BUILD/lammps_compare), LAMMPS_NP (2),
# REPS (3), PERISIF_BIN (a perisif binary to use instead of building one), SKIP_REFERENCE=1
# (leave out the reference check). Installs Debian's lammps if no
# LAMMPS binary (lmp, lmp_serial, lmp_stable) is found. Exit status: 0, or 1 if a run or the
# reference check failed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SCENE="$ROOT/verification/scenes/lammps_peri_example.toml"
INPUT="$ROOT/benchmarks/lammps/peri_lps.in"
NP="${LAMMPS_NP:-2}"
REPS="${REPS:-3}"
PY=/usr/bin/python3

if [[ -n "${PERISIF_BUILD:-}" ]]; then BUILD="$PERISIF_BUILD"
elif [[ -x "$ROOT/build/solver/app/perisif" ]]; then BUILD="$ROOT/build"
else BUILD="$ROOT/build-bench"; fi
OUT="${OUT:-$BUILD/lammps_compare}"
PERISIF="${PERISIF_BIN:-$BUILD/solver/app/perisif}"
REFCHECK="$BUILD/benchmarks/perisif_reference_check"

# --- programs --------------------------------------------------------------------------------
# Always the (incremental) build, so that the runs use the sources as they are (PERISIF_BIN: a
# given perisif binary instead, e.g. an earlier build kept for a before/after comparison).
need=()
[[ -n "${PERISIF_BIN:-}" ]] || need+=(perisif)
[[ "${SKIP_REFERENCE:-0}" == 1 ]] || need+=(perisif_reference_check)
if ((${#need[@]})); then
  echo "building ${need[*]} in $BUILD"
  # (the build output goes to a log: shown only when the build fails)
  # Re-configure first: the commit compiled into the programs (build_info.hpp) is taken at
  # configure time and would otherwise go stale when HEAD moves.
  cmake -S "$ROOT" -B "$BUILD" > "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 &&
    cmake --build "$BUILD" --target "${need[@]}" -j2 >> "${TMPDIR:-/tmp}/perisif_bench_build.$$.log" 2>&1 ||
    { tail -40 "${TMPDIR:-/tmp}/perisif_bench_build.$$.log"; exit 1; }
fi

find_lammps() {
  for b in lmp lmp_serial lmp_stable; do
    if command -v "$b" >/dev/null 2>&1; then command -v "$b"; return 0; fi
  done
  return 1
}
if ! LMP="$(find_lammps)"; then
  echo "no LAMMPS binary found; Debian's package:"
  apt-cache policy lammps || true
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  if ! apt-cache policy lammps 2>/dev/null | grep -q 'Candidate: [0-9]'; then
    $SUDO apt-get update   # no package lists yet, or an old one without lammps
  fi
  $SUDO apt-get install -y lammps
  LMP="$(find_lammps)" || { echo "LAMMPS did not install" >&2; exit 1; }
fi
LMP_HELP="$("$LMP" -h 2>&1 || true)"
grep -q 'peri/lps' <<<"$LMP_HELP" || { echo "$LMP has no pair_style peri/lps (PERI package)" >&2; exit 1; }
MPIRUN="$(command -v mpirun || true)"

mkdir -p "$OUT"
cd "$OUT"
load() { cut -d' ' -f1-3 /proc/loadavg; }
LOAD_START="$(load)"
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); commit $(git -C "$ROOT" rev-parse --short HEAD)"
echo "load average at the start: $LOAD_START"

# --- the runs, interleaved ---------------------------------------------------------------------
status=0
TIMEFORMAT='%R %U %S'
for rep in $(seq 1 "$REPS"); do
  echo "repetition $rep of $REPS (load average $(load))"
  echo "  LAMMPS ($LMP), 1 rank ..."
  "$LMP" -in "$INPUT" -log "lammps_np1_rep$rep.log" -screen none -echo none || status=1
  if [[ -n "$MPIRUN" && "$NP" -gt 1 ]]; then
    echo "  LAMMPS, $NP MPI ranks ..."
    "$MPIRUN" --allow-run-as-root --oversubscribe -np "$NP" "$LMP" -in "$INPUT" \
      -log "lammps_np${NP}_rep$rep.log" -screen none -echo none || status=1
  fi
  for t in 1 2; do
    echo "  perisif, $t thread(s) ..."
    # bash's `time` gives the whole run's wall, user and system time: its CPU share tells whether
    # perisif had its cores (as LAMMPS' "% CPU use" does for LAMMPS).
    d="$OUT/perisif_t${t}_rep$rep"
    { time "$PERISIF" run "$SCENE" --out "$d" --threads "$t" --quiet --force \
        2>"$d.err" || status=1; } 2>"$d.time"
    cat "$d.err" >&2
  done
done
LOAD_END="$(load)"

# --- the table ---------------------------------------------------------------------------------
"$PY" - "$OUT" "$NP" "$REPS" "$LOAD_START" "$LOAD_END" <<'EOF' || status=1
import json, os, re, sys
out, np_, reps, load_start, load_end = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]

def lammps(log, ranks):
    if not os.path.exists(log):
        return None
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        return None
    loop, procs, steps, atoms = float(m[1]), int(m[2]), int(m[3]), int(m[4])
    b = re.search(r"total # of bonds = (\d+)", text)
    bonds = int(b[1]) if b else None
    cpu = re.search(r"([0-9.]+)% CPU use", text)
    return {"code": "LAMMPS peri/lps", "parallel": f"{procs} MPI rank(s)", "cores": procs,
            "particles": atoms, "bonds": bonds, "steps": steps, "loop_time_s": loop,
            "particle_steps_per_s": atoms * steps / loop,
            "bond_updates_per_s": bonds * steps / loop if bonds else None,
            "cpu_use_percent": float(cpu[1]) if cpu else None}

def perisif(d, threads):
    p = os.path.join(d, "result.json")
    if not os.path.exists(p):
        return None
    r = json.load(open(p))
    cpu = None
    try:  # "real user sys" of the whole run (bash time), for its CPU share
        real, user, sys_ = map(float, open(d + ".time").read().split()[-3:])
        cpu = 100.0 * (user + sys_) / (real * threads)
    except (OSError, ValueError):
        pass
    return {"code": "perisif", "parallel": f"{r['threads']} OpenMP thread(s)", "cores": threads,
            "particles": r["model"]["particles"], "bonds": r["model"]["bonds"], "steps": r["steps"],
            "loop_time_s": r["loop_time_s"], "particle_steps_per_s": r.get("particle_steps_per_s"),
            "bond_updates_per_s": r.get("bond_updates_per_s"), "peak_rss_bytes": r.get("peak_rss_bytes"),
            "kinetic_energy_J": r["energy"]["kinetic"], "cpu_use_percent": cpu, "dir": d}

# Every repetition of each configuration; the table shows the fastest (the least disturbed on a
# shared machine) and the spread.
configs = [("lammps", 1)] + ([("lammps", np_)] if np_ > 1 else []) + [("perisif", 1), ("perisif", 2)]
runs = {}
for code, n in configs:
    got = []
    for rep in range(1, reps + 1):
        r = (lammps(os.path.join(out, f"lammps_np{n}_rep{rep}.log"), n) if code == "lammps"
             else perisif(os.path.join(out, f"perisif_t{n}_rep{rep}"), n))
        if r:
            r["repetition"] = rep
            got.append(r)
    runs[(code, n)] = got
best = {k: max(v, key=lambda r: r["particle_steps_per_s"]) for k, v in runs.items() if v}
for k, r in best.items():
    r["repetitions"] = len(runs[k])
    r["all_particle_steps_per_s"] = [x["particle_steps_per_s"] for x in runs[k]]
lmp = {n: best[("lammps", n)] for c, n in configs if c == "lammps" and ("lammps", n) in best}
per = {t: best.get(("perisif", t)) for t in (1, 2)}
rows = [r for r in list(lmp.values()) + list(per.values()) if r]

def f(x, fmt="{:.4g}"):
    return "—" if x is None else fmt.format(x)

print()
print(f"best of {reps} interleaved repetitions each; spread: slowest–fastest particle-steps/s")
print(f"| code | parallel | particles | bonds | steps | loop time s | particle-steps/s | spread | bond-updates/s | "
      f"CPU use | perisif / LAMMPS (same cores) | the same per CPU second |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    ratio = cpu_ratio = None
    if r["code"] == "perisif":
        ref = lmp.get(r["cores"])
        if ref:
            ratio = r["particle_steps_per_s"] / ref["particle_steps_per_s"]
            r["ratio_vs_lammps_same_cores"] = ratio
            # Each rate over its own CPU share: the ratio had both codes had their cores.
            if r.get("cpu_use_percent") and ref.get("cpu_use_percent"):
                cpu_ratio = ratio * ref["cpu_use_percent"] / r["cpu_use_percent"]
                r["ratio_vs_lammps_per_cpu_second"] = cpu_ratio
    rates = r["all_particle_steps_per_s"]
    spread = f"{min(rates):.3e}–{max(rates):.3e}"
    print(f"| {r['code']} | {r['parallel']} | {r['particles']} | {f(r['bonds'], '{:.0f}')} | {r['steps']} | "
          f"{f(r['loop_time_s'])} | {f(r['particle_steps_per_s'], '{:.4e}')} | {spread} | "
          f"{f(r['bond_updates_per_s'], '{:.4e}')} | {f(r['cpu_use_percent'], '{:.0f} %')} | "
          f"{f(ratio, '{:.2f}x')} | {f(cpu_ratio, '{:.2f}x')} |")
if per.get(1) and per.get(2):
    print(f"perisif 2 threads / 1 thread: "
          f"{per[2]['particle_steps_per_s'] / per[1]['particle_steps_per_s']:.2f}x")
if lmp.get(1) and per.get(1) and per[1]["bonds"] != lmp[1]["bonds"]:
    print(f"NOTE: bond counts differ (perisif {per[1]['bonds']}, LAMMPS {lmp[1]['bonds']})")
for r in rows:
    if r.get("cpu_use_percent") is not None and r["cpu_use_percent"] < 90:
        print(f"NOTE: {r['code']} ({r['parallel']}) had {r['cpu_use_percent']:.0f} % CPU use in its "
              f"best repetition: the machine was busy")
print(f"load average: start {load_start}, end {load_end}")
json.dump({"rows": rows, "repetitions": reps,
           "all_runs": {f"{c} {n}": v for (c, n), v in runs.items()},
           "load_average_start": load_start, "load_average_end": load_end},
          open(os.path.join(out, "lammps_compare.json"), "w"), indent=2)
missing = [f"{c} {n} repetition {rep}" for c, n in configs for rep in range(1, reps + 1)
           if rep not in [r["repetition"] for r in runs[(c, n)]]]
if missing:  # every run must have produced its numbers
    print(f"ERROR: {len(missing)} run(s) produced no result: {', '.join(missing)}")
    sys.exit(1)
EOF

# --- the kinetic-energy cross-check ------------------------------------------------------------
if [[ "${SKIP_REFERENCE:-0}" != 1 ]]; then
  echo
  echo "kinetic energy after 100 steps: perisif against the plain scalar reference"
  "$REFCHECK" "$SCENE" --result "$OUT/perisif_t1_rep1/result.json" || status=1
fi
echo "runs and lammps_compare.json in $OUT"
exit $status
