#!/usr/bin/python3
"""Compare two Google Benchmark JSON files (perisif_bench --benchmark_out=...) and flag every
benchmark that got slower than the baseline by more than the threshold (default 10 %).

    /usr/bin/python3 benchmarks/compare.py BASELINE.json NEW.json [--threshold 0.10]

The time compared is the wall time per iteration (the suite uses real time throughout); with
--benchmark_repetitions the median aggregate is used, else the single run. Benchmarks present in
only one file are listed, not flagged. A run whose cpu_share counter is below 0.8 was starved by
other work on the machine: it is marked "noisy" (its change says little either way).
Exit status: 1 if any benchmark is flagged, 0 otherwise, 2 for unreadable input.
"""
import argparse
import json
import statistics
import sys

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        print(f"cannot read {path}: {e}", file=sys.stderr)
        sys.exit(2)
    runs, medians = {}, {}
    for b in data.get("benchmarks", []):
        if b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        entry = {"time_ns": b["real_time"] * UNIT_NS[b.get("time_unit", "ns")],
                 "cpu_share": b.get("cpu_share"), "label": b.get("label", "")}
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = entry
        else:
            runs.setdefault(name, []).append(entry)
    out = {}
    for name, entries in runs.items():
        out[name] = {"time_ns": statistics.median(e["time_ns"] for e in entries),
                     "cpu_share": min((e["cpu_share"] for e in entries if e["cpu_share"] is not None), default=None),
                     "label": entries[0]["label"]}
    for name, entry in medians.items():  # the median aggregate wins over the single runs
        share = out.get(name, {}).get("cpu_share", entry["cpu_share"])
        out[name] = dict(entry, cpu_share=share)
    return data.get("context", {}), out


def fmt_time(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.4g} {unit}"
    return f"{ns:.4g} ns"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("baseline")
    ap.add_argument("new")
    ap.add_argument("--threshold", type=float, default=0.10, help="relative slow-down that is flagged (0.10)")
    args = ap.parse_args()
    ctx_b, base = load(args.baseline)
    ctx_n, new = load(args.new)
    for tag, ctx, path in (("baseline", ctx_b, args.baseline), ("new", ctx_n, args.new)):
        print(f"{tag:8s} {path}: commit {ctx.get('perisif_commit', '?')}, {ctx.get('num_cpus', '?')} CPUs, "
              f"load average {ctx.get('load_average_at_start', '?')}, OMP_WAIT_POLICY {ctx.get('OMP_WAIT_POLICY', '?')}, "
              f"{ctx.get('date', '?')}")
    flagged = []
    width = max((len(n) for n in base.keys() | new.keys()), default=10)
    print(f"\n{'benchmark':{width}s}  {'baseline':>10s}  {'new':>10s}  {'change':>8s}")
    for name in sorted(base.keys() & new.keys(), key=lambda n: list(new).index(n)):
        b, n = base[name], new[name]
        change = n["time_ns"] / b["time_ns"] - 1
        noisy = any(x["cpu_share"] is not None and x["cpu_share"] < 0.8 for x in (b, n))
        mark = ""
        if change > args.threshold:
            mark = "SLOWER"
            flagged.append(name)
        elif change < -args.threshold:
            mark = "faster"
        if noisy:
            mark += " (noisy)"
        print(f"{name:{width}s}  {fmt_time(b['time_ns']):>10s}  {fmt_time(n['time_ns']):>10s}  {change:+8.1%}  {mark}")
    only_b, only_n = sorted(base.keys() - new.keys()), sorted(new.keys() - base.keys())
    if only_b:
        print("\nonly in the baseline: " + ", ".join(only_b))
    if only_n:
        print("\nonly in the new run: " + ", ".join(only_n))
    if flagged:
        print(f"\n{len(flagged)} benchmark(s) slower than the baseline by more than {args.threshold:.0%}:")
        for name in flagged:
            print(f"  {name}")
        return 1
    print(f"\nno benchmark slower than the baseline by more than {args.threshold:.0%}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
