#!/usr/bin/env bash
# The physical cross-check of LAMMPS and perisif (verification/lammps/README.md): one scene as
# the 3D periodic slab, written for LAMMPS by perisif_lammps_input, run by LAMMPS (peri/lps) and
# by perisif with the same Δt; LAMMPS' dumps post-processed by `perisif post --lammps` into a
# run directory; the displacements compared particle by particle; perisif's integration replayed
# against every dump with LAMMPS' weighted volumes (the one term that differs); K from both
# codes through the same J-integral, and against deal.II where its program is built.
#
#   bash verification/lammps/crosscheck.sh [kw|edge_crack] [DX]
#
# Environment: PERISIF_BUILD (build folder with perisif and verification/lammps/*; default
# build-nofem/, else build/), OUT (default runs/lammps-crosscheck/<case>-dx<DX>), NP (LAMMPS MPI
# ranks, default 1; >1 runs `mpirun -np NP lmp`), THREADS (perisif's, default 1), FEM (the
# deal.II program: default build/reference/fem/perisif_fem_kalthoff or _edge_crack if built;
# FEM=none skips it). Completed steps are skipped when their outputs exist (FORCE=1 redoes
# them). Exit status 0, 1 if a program failed, 2 for bad arguments.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
CASE="${1:-kw}"
DX="${2:-1e-3}"
case "$CASE" in
  kw) SCENE="$ROOT/verification/scenes/kalthoff_winkler.toml"; SETS="$ROOT/verification/lammps/kw_sif_slab.set";
      FEM_DEFAULT="$ROOT/build/reference/fem/perisif_fem_kalthoff" ;;
  edge_crack) SCENE="$ROOT/verification/scenes/edge_crack.toml"; SETS="$ROOT/verification/lammps/edge_crack_slab.set";
      FEM_DEFAULT="$ROOT/build/reference/fem/perisif_fem_edge_crack" ;;
  *) echo "crosscheck.sh: unknown case '$CASE' (expected kw or edge_crack)" >&2; exit 2 ;;
esac
if [[ -n "${PERISIF_BUILD:-}" ]]; then BUILD="$PERISIF_BUILD"
elif [[ -x "$ROOT/build-nofem/solver/app/perisif" ]]; then BUILD="$ROOT/build-nofem"
else BUILD="$ROOT/build"; fi
OUT="${OUT:-$ROOT/runs/lammps-crosscheck/$CASE-dx$DX}"
NP="${NP:-1}"
THREADS="${THREADS:-1}"
FEM="${FEM:-$FEM_DEFAULT}"
FORCE="${FORCE:-0}"
PY=/usr/bin/python3
PERISIF="$BUILD/solver/app/perisif"
GEN="$BUILD/verification/lammps/perisif_lammps_input"
REPLAY="$BUILD/verification/lammps/perisif_lammps_replay"
COMPARE="$BUILD/verification/lammps/perisif_compare_fields"
for p in "$PERISIF" "$GEN" "$REPLAY" "$COMPARE"; do
  [[ -x "$p" ]] || { echo "crosscheck.sh: $p is not built (cmake --build $BUILD)" >&2; exit 2; }
done
LMP="$(command -v lmp || true)"
[[ -n "$LMP" ]] || { echo "crosscheck.sh: no lmp on PATH (apt-get install lammps)" >&2; exit 2; }

# The scene's overrides, one per line of the .set file, and the spacing.
sets=()
while IFS= read -r line; do
  [[ -z "${line// }" || "$line" == \#* ]] && continue
  sets+=(--set "$line")
done < "$SETS"
sets+=(--set "discretization.dx=$DX")
if [[ "$CASE" == kw ]]; then
  sets+=(--set "geometry.size=[0.1, 0.1, $($PY -c "print(7*$DX)")]")  # 7 layers of dx
fi
if [[ "$CASE" == edge_crack ]]; then
  # 7 layers of dx; contours of at least 2δ = 6 dx that fit the body beside the 40 mm notch.
  sets+=(--set "geometry.size=[0.2, 0.2, $($PY -c "print(7*$DX)")]")
  sets+=(--set "jintegral.contours=[$($PY -c "print(max(0.03, 7*$DX))"), 0.04]")
fi

mkdir -p "$OUT"
echo "cross-check $CASE, dx = $DX m, in $OUT ($(nproc) cores: $(lscpu | sed -n 's/^Model name: *//p'))"
now() { date +%s.%N; }
done_or_force() { [[ "$FORCE" != 1 && -e "$1" ]]; }

# 1. The LAMMPS input.
if ! done_or_force "$OUT/lammps/generated.json"; then
  "$GEN" "$SCENE" "${sets[@]}" --out "$OUT/lammps"
fi
DT="$($PY -c "import json; print(repr(json.load(open('$OUT/lammps/generated.json'))['dt']))")"
# Field frames every n steps, n the multiple of the dump interval nearest 20 µs: both codes then
# write the 20 µs frame the displacements are compared at.
FI="$($PY -c "import json; g = json.load(open('$OUT/lammps/generated.json')); k = g['dump_interval']; print(max(k, k * round(20e-6 / g['dt'] / k)))")"

# 2. LAMMPS.
if ! done_or_force "$OUT/lammps/lammps.log" || ! grep -q "Total wall time" "$OUT/lammps/lammps.log"; then
  rm -f "$OUT/lammps/dumps/"*.txt
  t0=$(now)
  if [[ "$NP" -gt 1 ]]; then
    (cd "$OUT/lammps" && mpirun --allow-run-as-root --oversubscribe -np "$NP" "$LMP" -in in.lammps \
      -log lammps.log -screen none)
  else
    (cd "$OUT/lammps" && "$LMP" -in in.lammps -log lammps.log -screen none)
  fi
  echo "{\"wall_time_s\": $($PY -c "print($(now) - $t0)"), \"np\": $NP}" > "$OUT/lammps/wall.json"
fi

# 3. perisif on the same scene and Δt.
if ! done_or_force "$OUT/perisif/result.json"; then
  # bash's time: the run's CPU share ((user + sys) / real), as LAMMPS' "% CPU use".
  TIMEFORMAT='{"real_s": %R, "user_s": %U, "sys_s": %S}'
  { time "$PERISIF" run "$SCENE" "${sets[@]}" --set "solver.dt=$DT" --set "output.field_interval=$FI" \
      --out "$OUT/perisif" --threads "$THREADS" --quiet --force; } 2> "$OUT/perisif_time.json"
fi

# 4. LAMMPS' dumps through perisif's post-processor.
if ! done_or_force "$OUT/lammps_post/result.json"; then
  "$PERISIF" post --lammps "$OUT/lammps/dumps/"*.txt --scene "$SCENE" "${sets[@]}" \
    --set "solver.dt=$DT" --set "output.field_interval=$FI" --lammps-log "$OUT/lammps/lammps.log" \
    --out "$OUT/lammps_post" --threads "$THREADS" --quiet --force
fi

# 5. Displacements particle by particle (at 20 µs for the KW scene, the load step otherwise),
#    and the term-by-term replay.
when=(--time 20e-6); [[ "$CASE" == edge_crack ]] && when=()  # quasi-static: the last load step
"$COMPARE" "$OUT/lammps_post" "$OUT/perisif" "${when[@]}" --json "$OUT/compare_u.json" \
  --probe 0.0005,0.0125,0.0035 --probe 0.05,0.0245,0.0035 --probe 0.06,0.025,0.0035 \
  --probe 0.03,0.06,0.0035
if [[ "$CASE" == kw ]] && ! done_or_force "$OUT/replay_lammps_volume.json"; then
  "$REPLAY" "$OUT/lammps" --lammps-weighted-volume --threads "$THREADS" --json "$OUT/replay_lammps_volume.json"
fi

# 6. deal.II (2D plane strain: the slab is a plane-strain body).
if [[ "$FEM" != none && -x "$FEM" ]] && ! done_or_force "$OUT/fem/result.json"; then
  if [[ "$CASE" == kw ]]; then
    "$FEM" --scene "$SCENE" --out "$OUT/fem" --set 'fem.cell_sizes=[1e-3, 5e-4]' \
      --set fem.dt_halving=false --set 'jintegral.contours=[7.5e-3, 15e-3]' \
      --cache "$ROOT/runs/fem-cache" --quiet
  else
    "$FEM" --scene "$SCENE" --out "$OUT/fem" --cache "$ROOT/runs/fem-cache" --quiet
  fi
fi

"$PY" "$ROOT/verification/lammps/crosscheck_summary.py" "$OUT"
