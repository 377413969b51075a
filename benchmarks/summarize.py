#!/usr/bin/python3
"""A markdown table of a perisif_bench JSON file (--benchmark_out), for benchmarks/README.md.

    /usr/bin/python3 benchmarks/summarize.py benchmarks/baselines/<commit>.json

Per benchmark (the median aggregate when there are repetitions): wall time per iteration,
particle-steps/s and bond-updates/s (wall time), threads, allocations per iteration and
cpu_share. "CPU-normalised" = the wall rate / cpu_share: what the run would have reached had it
had its cores to itself (meaningful for 1 thread; with 2 threads the spinning of idle OpenMP
threads counts as CPU time too).
"""
import json
import sys

UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def si(x):
    if x is None:
        return "—"
    for p, s in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(x) >= p:
            return f"{x / p:.3g} {s}"
    return f"{x:.3g}"


def main():
    data = json.load(open(sys.argv[1]))
    ctx = data.get("context", {})
    print(f"commit {ctx.get('perisif_commit', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
          f"{ctx.get('mhz_per_cpu', '?')} MHz, load average at the start {ctx.get('load_average_at_start', '?')}, "
          f"{ctx.get('date', '?')}\n")
    print("| benchmark | threads | time/iter | particle-steps/s | bond-updates/s | CPU-normalised particle-steps/s "
          "| cpu_share | allocs/iter | other |")
    print("|---|---|---|---|---|---|---|---|---|")
    seen = set()
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        if name in seen:
            continue
        seen.add(name)
        t = b["real_time"] * UNIT_S[b.get("time_unit", "ns")]
        ps, bu, share = b.get("particle_steps_per_s"), b.get("bond_updates_per_s"), b.get("cpu_share")
        norm = ps / share if ps and share else None
        other = []
        for k in ("fire_iterations_per_s", "evaluations_per_s", "particles_per_s", "bonds_per_s",
                  "bonds_checked_per_s", "allocs_per_fire_iteration", "contours"):
            if k in b:
                other.append(f"{k} {si(b[k])}")
        short = name.replace("/real_time", "")
        threads = b.get("threads", "1")
        print(f"| {short} | {threads:.0f} | {t * 1e3:.4g} ms | {si(ps)} | {si(bu)} | {si(norm)} | "
              f"{share:.2f} | {b.get('allocs_per_iter', 0):.3g} | {', '.join(other)} |" if share is not None else
              f"| {short} | {threads} | {t * 1e3:.4g} ms | {si(ps)} | {si(bu)} | — | — | "
              f"{b.get('allocs_per_iter', 0):.3g} | {', '.join(other)} |")


if __name__ == "__main__":
    main()
