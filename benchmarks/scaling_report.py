#!/usr/bin/python3
"""Tables of benchmarks/scaling.sh: cost per particle-step against size, the 1 -> 2 thread
speed-up, and the peak RSS per particle.

    /usr/bin/python3 benchmarks/scaling_report.py scaling.json memory.jsonl [--l2 2048K]

The size criterion: from the smallest size whose model does not fit the L2 cache of one core
(model bytes estimated as the per-particle model memory of the largest run x particles) to the
largest, the cost per particle-step stays within 20 % of its value at that smallest size.
"""
import argparse
import json
import re
import sys


def parse_size(text):
    m = re.fullmatch(r"(\d+)\s*([KMG]?)i?B?", text.strip(), re.I)
    if not m:
        return 2 * 1024 * 1024
    return int(m[1]) * {"": 1, "K": 1024, "M": 1024**2, "G": 1024**3}[m[2].upper()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scaling")
    ap.add_argument("memory")
    ap.add_argument("--l2", default="2048K")
    args = ap.parse_args()
    l2 = parse_size(args.l2)
    bench = json.load(open(args.scaling))
    mem = [json.loads(line) for line in open(args.memory) if line.strip()]
    ok_all = True
    for dim in (2, 3):
        rows = {}
        for b in bench["benchmarks"]:
            m = re.match(rf"BM_Scaling{dim}D/m:3/side:(\d+)/threads:(\d+)", b["name"])
            if not m or b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            side, threads = int(m[1]), int(m[2])
            rows.setdefault(side, {})[threads] = b
        mems = {r["nx"]: r for r in mem if r["dim"] == dim}
        if not rows:
            continue
        per_particle = mems[max(mems)]["model_bytes_per_particle"] if mems else 200.0
        print(f"\n{dim}D, m = 3 (force evaluation), L2 per core {l2 / 1024**2:.3g} MiB, "
              f"model ~{per_particle:.0f} B/particle")
        print("| particles | model MiB | 1 thread s/particle-step | 1 thread CPU s/particle-step | "
              "2 threads s/particle-step | speed-up 1->2 | cpu_share 1/2 thr | peak RSS B/particle | "
              "model B/particle |")
        print("|---|---|---|---|---|---|---|---|---|")
        sides = sorted(rows)
        ref_side = next((s for s in sides if rows[s][1]["particles"] * per_particle > l2), sides[0])
        quiet = all(rows[s][t].get("cpu_share", 0) >= 0.9 for s in sides for t in rows[s])
        # Busy machine: judge on CPU time per particle-step (wall cost x cpu_share, 1 thread),
        # which leaves out the time other processes held the core.
        key = (lambda r: r["s_per_particle_step"]) if quiet else \
              (lambda r: r["s_per_particle_step"] * r.get("cpu_share", 1.0))
        worst = 0.0
        for s in sides:
            r1, r2 = rows[s][1], rows[s].get(2)
            N = r1["particles"]
            c1 = r1["s_per_particle_step"]
            c1cpu = c1 * r1.get("cpu_share", 1.0)
            c2 = r2["s_per_particle_step"] if r2 else float("nan")
            rel = key(r1) / key(rows[ref_side][1]) - 1
            if s >= ref_side:
                worst = max(worst, abs(rel))
            mm = mems.get(s, {})
            tag = " (reference)" if s == ref_side else (" (fits L2)" if s < ref_side else "")
            share2 = r2.get("cpu_share", 0) if r2 else 0
            print(f"| {N:.4g} | {N * per_particle / 1024**2:.3g} | {c1:.4g} | {c1cpu:.4g} ({rel:+.1%}{tag}) | "
                  f"{c2:.4g} | {c1 / c2:.2f} | {r1.get('cpu_share', 0):.2f}/{share2:.2f} | "
                  f"{mm.get('bytes_per_particle', float('nan')):.0f} | "
                  f"{mm.get('model_bytes_per_particle', float('nan')):.0f} |")
        ok = worst <= 0.20
        ok_all = ok_all and ok
        basis = "wall time" if quiet else "CPU time (the machine was busy: cpu_share < 0.9)"
        print(f"largest deviation of the cost per particle-step from the reference size, judged on {basis}: "
              f"{worst:.1%} -> {'within' if ok else 'NOT within'} 20 %")
    print(f"\nload average at the start of the benchmark run: {bench['context'].get('load_average_at_start', '?')}")
    print("(a cpu_share well below 1 means other work took the cores: those timings are not trustworthy)")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
