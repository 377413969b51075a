#!/usr/bin/python3
"""The same answers at any rank count: one small fracture run with the J-integral on, run on
1 rank and under `mpirun -np N` for each N given, then compared with the 1-rank run.

Displacements and damage (final_state.h5) and every history column that is a per-particle
state (bonds broken, the tip) must be bitwise equal; the history's reductions (energies, J, K)
within 1e-12 relative, since only the external work and the absorbed energy are sums formed
per rank and then added. With --restart, a run interrupted on 2 ranks continues on each rank
count and must end in the state of the uninterrupted 1-rank run.

With --failures, on 2 ranks: a scene error is reported once and every rank exits 2 with
nothing written; a completed run directory is refused the same way and left untouched; a run
that diverges (Δt at 1.9× the stable limit) stops on every rank with the 1-rank diagnosis.

With --compare-fields TOOL (perisif_compare_fields), every field frame of each run on several
ranks (a .pvtu of per-rank pieces) must hold the 1-rank frame's particles with the same u and v,
bit for bit.

usage: check_ranks.py PERISIF OUT_DIR [--ranks 2 3 4] [--dim 2|3] [--restart] [--failures]
                      [--compare-fields TOOL] [--set KEY=VALUE]...
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys

import h5py
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENE = ROOT / "verification" / "scenes" / "kalthoff_winkler_impact.toml"

# The Kalthoff-Winkler impact at a coarse spacing, to 40 µs: the crack initiates at the notch
# tip and runs (bonds break across the slab cuts), with J on the 15 mm ring (2δ = 12 mm at this spacing) every 10 steps.
SETS_2D = [
    "discretization.dx=2e-3",
    "jintegral.contours=[15e-3]",
    "solver.end_time=40e-6",
    "jintegral.interval=10",
    "output.history_interval=10",
    "output.field_interval=30",
]
# The same as the 3D periodic slab of docs/scenes.md §2 (7 layers, impact face unbounded in z).
SETS_3D = SETS_2D + [
    "discretization.dimension=3",
    "discretization.periodic_z=true",
    "discretization.layers_z=7",
    "geometry.size=[0.1, 0.1, 0.014]",
    "geometry.origin=[0, 0, 0]",
    "set[1].max=[1.0, 0.025, 1.0]",
]

# Open MPI refuses root without these (CI containers run as root).
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1")


def mpirun(n):
    # --oversubscribe: more ranks than this machine's cores (CI has 2).
    return ["mpirun", "-np", str(n), "--oversubscribe", "--bind-to", "none"] if n > 1 else []


def run(perisif, n, sets, out, extra=(), expect=0):
    cmd = mpirun(n) + [perisif, "run", str(SCENE), "--quiet", "--threads", "1", "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    cmd += list(extra)
    p = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode} (expected {expect})\n{p.stderr}")
    return p


def state(d):
    with h5py.File(d / "final_state.h5", "r") as f:
        return {k: f[k][()] for k in ("ux", "uy", "uz", "damage")}, float(f.attrs["time"])


def history(d):
    with h5py.File(d / "history.h5", "r") as f:
        out = {}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu" and obj.ndim == 1:
                out[name] = obj[()].astype(float)

        f.visititems(visit)
        return out


def compare(ref, other, label, reductions_tol=1e-12):
    """Returns a table row; exits on a difference."""
    (su, t0), (so, t1) = state(ref), state(other)
    bad = []
    if t0 != t1:
        bad.append(f"time {t0!r} != {t1!r}")
    du = max(float(np.max(np.abs(su[k] - so[k]))) for k in ("ux", "uy", "uz"))
    umax = max(float(np.max(np.abs(su[k]))) for k in ("ux", "uy", "uz"))
    if du != 0:
        bad.append(f"max |du| = {du:.3g} (not bitwise)")
    if not np.array_equal(su["damage"], so["damage"]):
        bad.append("damage differs")
    damaged0 = int(np.count_nonzero(su["damage"] > 0))
    damaged1 = int(np.count_nonzero(so["damage"] > 0))
    h0, h1 = history(ref), history(other)
    if set(h0) != set(h1):
        bad.append(f"history columns differ: {sorted(set(h0) ^ set(h1))}")
    worst, worst_key = 0.0, ""
    for k in sorted(set(h0) & set(h1)):
        a, b = h0[k], h1[k]
        if a.shape != b.shape:
            bad.append(f"{k}: {a.shape} rows against {b.shape}")
            continue
        if "wall" in k or "seconds" in k:
            continue
        fin = np.isfinite(a) & np.isfinite(b)
        if not np.array_equal(np.isfinite(a), np.isfinite(b)):
            bad.append(f"{k}: NaN pattern differs")
        scale = max(float(np.max(np.abs(a[fin]))) if fin.any() else 0.0, 1e-300)
        rel = float(np.max(np.abs(a[fin] - b[fin]))) / scale if fin.any() else 0.0
        exact = any(s in k for s in ("broken", "tip", "step", "time"))
        if exact and rel != 0:
            bad.append(f"{k}: differs by {rel:.3g} relative (must be bitwise)")
        if rel > worst:
            worst, worst_key = rel, k
    if worst > reductions_tol:
        bad.append(f"{worst_key}: differs by {worst:.3g} relative (> {reductions_tol:g})")
    k_keys = [k for k in h0 if k.split("/")[-1].startswith("K")]
    dk = 0.0
    for k in k_keys:
        a, b = h0[k], h1[k]
        fin = np.isfinite(a) & np.isfinite(b)
        if fin.any():
            dk = max(dk, float(np.max(np.abs(a[fin] - b[fin]))) / max(float(np.max(np.abs(a[fin]))), 1e-300))
    row = (f"| {label} | {du:.3g} (of max |u| {umax:.3g}) | {dk:.3g} | {damaged1} (1 rank: {damaged0}) "
           f"| {worst:.3g} ({worst_key}) |")
    if bad:
        print(row)
        sys.exit(f"FAIL: {label} against 1 rank: " + "; ".join(bad))
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("perisif")
    ap.add_argument("out")
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--restart", action="store_true")
    ap.add_argument("--failures", action="store_true")
    ap.add_argument("--compare-fields")
    ap.add_argument("--set", action="append", default=[],
                    help="an extra scene override for every run, e.g. a model variant")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    sets = (SETS_3D if a.dim == 3 else SETS_2D) + a.set
    run(a.perisif, 1, sets, out / "np1")
    r1 = json.loads((out / "np1" / "result.json").read_text())
    if r1["bonds_broken"] == 0:
        sys.exit("FAIL: the reference run breaks no bond; the comparison would not test fracture")
    print(f"{a.dim}D, {r1['model']['particles'] if 'particles' in r1['model'] else ''} particles, "
          f"{r1['steps']} steps, {r1['bonds_broken']} bonds broken")
    print("| ranks | max abs du | max rel dK | damaged particles | worst history column (rel) |")
    print("|---|---|---|---|---|")
    for n in a.ranks:
        d = out / f"np{n}"
        run(a.perisif, n, sets, d)
        print(compare(out / "np1", d, f"{n}"), flush=True)
        if a.compare_fields:
            frames(a.compare_fields, out / "np1", d)
    if a.restart:
        # Interrupted on 2 ranks after 60 steps (the test hook writes the checkpoint), continued
        # on 1, 2 and 3 ranks.
        base = out / "stopped"
        run(a.perisif, 2, sets, base, ["--stop-after-step", "60"], expect=1)
        for n in (1, 2, 3):
            d = out / f"restart_np{n}"
            shutil.copytree(base, d)
            cmd = mpirun(n) + [a.perisif, "run", "--restart", str(d), "--quiet", "--threads", "1"]
            p = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}\n{p.stderr}")
            print(compare(out / "np1", d, f"restart 2 -> {n}"), flush=True)
    if a.failures:
        failures(a.perisif, sets, out)
    print("PASS")


def frames(tool, ref, other):
    """Every frame of `other` (pieces) against the same frame of `ref`: u and v bitwise."""
    import re
    times = [float(t) for t in re.findall(r'timestep="([^"]+)"', (ref / "fields.pvd").read_text())]
    files = re.findall(r'file="([^"]+)"', (other / "fields.pvd").read_text())
    if len(files) != len(times) or not all(f.endswith(".pvtu") for f in files):
        sys.exit(f"FAIL: {other}: frames {files}, expected {len(times)} .pvtu frames")
    for t in times:
        j = other / "cmp.json"
        p = subprocess.run([tool, str(other), str(ref), "--time", repr(t), "--json", str(j)],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"FAIL: {tool} {other} {ref} --time {t}: {p.stderr}")
        r = json.loads(j.read_text())
        if r["u_max_abs_difference"] != 0 or r["v_max_abs_difference"] != 0:
            sys.exit(f"FAIL: the frame at t = {t} s of {other} differs: {r}")
    msg = "u and v"
    try:  # VTK's own reader of the pieces (ParaView's), where Debian's python3-vtk9 is installed
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        vtk = None
    if vtk is not None:
        ref_files = re.findall(r'file="([^"]+)"', (ref / "fields.pvd").read_text())
        for fa, fb in zip(files, ref_files):
            grids = []
            for path, reader in ((other / fa, vtk.vtkXMLPUnstructuredGridReader()),
                                 (ref / fb, vtk.vtkXMLUnstructuredGridReader())):
                reader.SetFileName(str(path))
                reader.Update()
                if reader.GetErrorCode() != 0:
                    sys.exit(f"FAIL: VTK cannot read {path}")
                grids.append(reader.GetOutput())
            pts = [vtk_to_numpy(g.GetPoints().GetData()) for g in grids]
            order = [np.lexsort((p[:, 0], p[:, 1], p[:, 2])) for p in pts]
            if pts[0].shape != pts[1].shape or not np.array_equal(pts[0][order[0]], pts[1][order[1]]):
                sys.exit(f"FAIL: {other / fa} holds other particles than {ref / fb}")
            pd = [g.GetPointData() for g in grids]
            names = sorted(pd[1].GetArrayName(i) for i in range(pd[1].GetNumberOfArrays()))
            for name in names:
                a, b = (vtk_to_numpy(d.GetArray(name)) for d in pd)
                if not np.array_equal(a[order[0]], b[order[1]]):
                    sys.exit(f"FAIL: {name} of {other / fa} differs from {ref / fb}")
        msg = "every array (" + ", ".join(names) + "), read by VTK's parallel reader,"
    print(f"  {len(times)} field frames of {other.name} (pieces): {msg} bitwise those of 1 rank")


def failures(perisif, sets, out):
    def errors(p):
        return [l for l in p.stderr.splitlines() if l.startswith("perisif: error")]

    bad = out / "bad_scene"
    p = run(perisif, 2, sets + ["material.E=-1"], bad, expect=2)
    if len(errors(p)) != 1:
        sys.exit(f"FAIL: a scene error on 2 ranks printed {len(errors(p))} error lines:\n{p.stderr}")
    if any(out.glob("bad_scene*")):
        sys.exit("FAIL: a refused scene left files: " + str(list(out.glob("bad_scene*"))))
    print(f"scene error on 2 ranks: exit 2, reported once: {errors(p)[0]}")

    # 50 rows (dx 2 mm) and a 3-row halo: at most 16 ranks; 17 are refused before any work.
    p = run(perisif, 17, sets, out / "too_many", expect=2)
    if len(errors(p)) != 1 or "ranks" not in errors(p)[0] or any(out.glob("too_many*")):
        sys.exit(f"FAIL: 17 ranks for 50 rows:\n{p.stderr}")
    print(f"17 ranks for 50 rows: exit 2, reported once, nothing written: {errors(p)[0]}")

    done = out / "np1" / "result.json"
    before = done.read_bytes(), done.stat().st_mtime_ns
    p = run(perisif, 2, sets, out / "np1", expect=2)
    if len(errors(p)) != 1 or (done.read_bytes(), done.stat().st_mtime_ns) != before:
        sys.exit(f"FAIL: a completed run directory on 2 ranks:\n{p.stderr}")
    if any(out.glob("np1.partial*")):
        sys.exit("FAIL: a refused run directory left a partial directory")
    print(f"completed run directory on 2 ranks: exit 2, reported once, untouched: {errors(p)[0]}")

    msgs = []
    for n in (1, 2):
        d = out / f"diverging_np{n}"
        run(perisif, n, sets + ["solver.safety=1.9"], d, expect=1)
        msgs.append(json.loads((d / "result.json").read_text())["failure"])
    if msgs[0] != msgs[1]:
        sys.exit(f"FAIL: the diverging run's diagnosis differs:\n 1 rank: {msgs[0]}\n 2 ranks: {msgs[1]}")
    print(f"diverging run on 2 ranks: exit 1, the 1-rank diagnosis: {msgs[1][:120]}...")


if __name__ == "__main__":
    main()
