#!/usr/bin/env python3
"""ctest wrapper for `perisif campaign quick`: runs it, then holds its summary.json to the build
and to verification/known_shortfalls.toml.

Passes only when
  - the summary was written by this run of this build: its git commit and results fingerprint
    are the ones `perisif --version` prints, and it is newer than the start of this test (a
    summary left by an earlier or a foreign build is rejected, never read), and every run it
    reads was written by this build (none listed under runs_of_other_builds);
  - the campaign's exit status agrees with its checks (0 exactly when every counted check passes);
  - every counted check passes, except the listed shortfalls, each of which must still fail with
    its value inside the listed band (a shortfall that starts passing, drifts out of its band or
    turns NaN fails the test, as does a listed id the campaign no longer checks).
Report-only (INFO) checks carry no verdict and are not compared."""
import json
import math
import re
import subprocess
import sys
import time
import tomllib
from pathlib import Path

perisif, out, known_file = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
extra = sys.argv[4:]

version = subprocess.run([perisif, "--version"], capture_output=True, text=True).stdout
m = re.search(r"commit (\S+), results fingerprint ([0-9a-f]+)", version)
if not m:
    print(f"cannot read the build's commit and fingerprint from `perisif --version`: {version!r}")
    sys.exit(1)
commit, fingerprint = m.group(1), m.group(2)

started = time.time()
rc = subprocess.run([perisif, "campaign", "quick", "--out", str(out), *extra]).returncode
summary_file = out / "summary.json"
if not summary_file.exists():
    print(f"no {summary_file}: the campaign did not finish (exit {rc})")
    sys.exit(1)
problems = []
summary = json.loads(summary_file.read_text())
if summary.get("git_commit") != commit or summary.get("results_fingerprint") != fingerprint:
    problems.append(f"{summary_file} is not this build's: commit {summary.get('git_commit')}, "
                    f"fingerprint {summary.get('results_fingerprint')}; the build is {commit}, "
                    f"{fingerprint}")
if summary_file.stat().st_mtime < started:
    problems.append(f"{summary_file} is older than this test: the campaign did not write it")
if summary.get("no_run") or summary.get("runs_of_other_builds"):
    problems.append(f"{summary_file} takes runs of other builds "
                    f"({summary.get('runs_of_other_builds')}): their verdicts are not this build's")
if problems:  # a foreign or stale summary: none of its verdicts is read
    for p in problems:
        print("  " + p)
    sys.exit(1)

known = {}
for s in tomllib.loads(known_file.read_text()).get("shortfall", []):
    lo, hi = s["band"]
    known[s["id"]] = (float(lo), float(hi), s)
counted = [c for c in summary["checks"] if c.get("verdict") != "INFO"]
ids = {c["id"] for c in summary["checks"]}
for c in counted:
    cid, v = c["id"], c.get("value")
    if cid in known:
        lo, hi, _ = known[cid]
        if c["verdict"] == "PASS":
            problems.append(f"now PASSES, remove it from {known_file.name}: {cid} (value {v})")
        elif v is None or not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
            problems.append(f"shortfall left its band [{lo:g}, {hi:g}]: {cid} = {v}")
    elif c["verdict"] != "PASS":
        problems.append(f"FAILS: {cid}: value {v}, reference {c.get('reference')} "
                        f"({c.get('reference_source')})")
for cid in known:
    if cid not in ids:
        problems.append(f"listed in {known_file.name} but not checked by the campaign: {cid}")
    elif next(c for c in summary["checks"] if c["id"] == cid).get("verdict") == "INFO":
        problems.append(f"listed in {known_file.name} but only reported (INFO): {cid}")
failed = sum(c["verdict"] != "PASS" for c in counted)
if rc != (1 if failed else 0):
    problems.append(f"campaign exit status {rc} disagrees with its {failed} failing checks")
print(f"campaign quick: {len(counted) - failed} of {len(counted)} checks pass, "
      f"{len(summary['checks']) - len(counted)} reported; {len(known)} known shortfalls listed; "
      f"campaign exit status {rc}; build {commit} ({fingerprint})")
for p in problems:
    print("  " + p)
sys.exit(1 if problems or not counted else 0)
