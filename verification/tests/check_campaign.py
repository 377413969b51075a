#!/usr/bin/env python3
"""ctest wrapper for `perisif campaign quick`: runs it, then compares its summary.json with
verification/known_shortfalls.toml. Passes when every check passes except the listed shortfalls,
and every listed shortfall still fails (a strict expected failure)."""
import json
import subprocess
import sys
import tomllib
from pathlib import Path

perisif, out, known_file = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
extra = sys.argv[4:]
rc = subprocess.run([perisif, "campaign", "quick", "--out", str(out), *extra]).returncode
summary_file = out / "summary.json"
if not summary_file.exists():
    print(f"no {summary_file}: the campaign did not finish (exit {rc})")
    sys.exit(1)
summary = json.loads(summary_file.read_text())
known = {s["check"]: s for s in tomllib.loads(known_file.read_text()).get("shortfall", [])}
problems = []
names = set()
for c in summary["checks"]:
    name = f'{c["case"]}: {c["name"]}'
    names.add(name)
    if name in known and c["pass"]:
        problems.append(f"now PASSES, remove it from {known_file.name}: {name} (value {c['value']})")
    elif name not in known and not c["pass"]:
        problems.append(f"FAILS: {name}: value {c['value']}, reference {c['reference']} ({c['reference_source']})")
for name in known:
    if name not in names:
        problems.append(f"listed in {known_file.name} but not checked by the campaign: {name}")
failed = sum(not c["pass"] for c in summary["checks"])
print(f"campaign quick: {len(summary['checks']) - failed} of {len(summary['checks'])} checks pass; "
      f"{len(known)} known shortfalls listed; campaign exit status {rc}")
for p in problems:
    print("  " + p)
sys.exit(1 if problems or not summary["checks"] else 0)
