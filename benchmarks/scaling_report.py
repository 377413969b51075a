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
        print("| particles | model MiB | 1 thread s/particle-step | 2 threads s/particle-step | speed-up 1->2 | "
              "cost vs reference (1 thr) | cpu_share 1/2 | peak RSS B/particle | model B/particle |")
        print("|---|---|---|---|---|---|---|---|---|")
        sides = sorted(rows)
        ref_side = next((s for s in sides if rows[s][1]["particles"] * per_particle > l2), sides[0])
        worst = 0.0
        for s in sides:
            r1, r2 = rows[s].get(1), rows[s].get(2)
            N = r1["particles"]
            c1 = r1["s_per_particle_step"]
            c2 = r2["s_per_particle_step"] if r2 else None
            rel = c1 / rows[ref_side][1]["s_per_particle_step"] - 1
            if s >= ref_side:
                worst = max(worst, abs(rel))
            mm = mems.get(s)
            tag = " (reference)" if s == ref_side else (" (fits L2)" if s < ref_side else "")
            print(f"| {N:.4g} | {N * per_particle / 1024**2:.3g} | {c1:.4g} | {c2:.4g} | {c1 / c2:.2f} | "
                  f"{rel:+.1%}{tag} | {r1.get('cpu_share', 0):.2f}/{r2.get('cpu_share', 0) if r2 else 0:.2f} | "
                  f"{mm['bytes_per_particle']:.0f} | {mm['model_bytes_per_particle']:.0f} |" if mm else
                  f"| {N:.4g} | | {c1:.4g} | {c2} | | {rel:+.1%}{tag} | | | |")
        ok = worst <= 0.20
        ok_all = ok_all and ok
        print(f"largest deviation from the reference size: {worst:.1%} -> "
              f"{'within' if ok else 'NOT within'} 20 %")
    print(f"\nload average at the start of the benchmark run: {bench['context'].get('load_average_at_start', '?')}")
    print("(a cpu_share well below 1 means other work took the cores: those timings are not trustworthy)")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
