"""ctest: a campaign whose dynamic PD runs each run on several MPI ranks.

Runs the quick campaign's CASES (the arguments after OUT_DIR) with one thread per run twice:
  A  directly;
  B  with --ranks 2 --launcher 'mpirun -np {ranks} --oversubscribe {command}';
and passes only when B's summary lists the same runs with the same status and the same check
values and verdicts as A's (the runs are bitwise those of one rank), every dynamic PD run of B
reports 2 ranks and every quasi-static one 1, and --ranks 2 without a launcher is refused with
exit status 2.
Usage: check_campaign_ranks.py PERISIF OUT_DIR CASE...
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys

perisif, out, cases = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3:]
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)
# Open MPI refuses root without these (CI containers run as root).
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
problems = []


def campaign(name, *extra, expect=None):
    cmd = [perisif, "campaign", "quick", "--out", str(out / name), "--threads", "1", "--no-report"]
    for c in cases:
        cmd += ["--case", c]
    p = subprocess.run(cmd + list(extra), env=env, capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        problems.append(f"{name}: exit {p.returncode}, expected {expect}: {p.stderr[-2000:]}")
    return p


a = campaign("A")
b = campaign("B", "--ranks", "2", "--launcher",
             "OMP_NUM_THREADS={threads} mpirun -np {ranks} --oversubscribe --bind-to none {command}",
             expect=a.returncode)
sa, sb = (json.loads((out / n / "summary.json").read_text()) for n in ("A", "B"))


def runs(s):
    return [(r["case"], r["name"], r.get("status")) for r in s["runs"]]


def checks(s):
    return [(c["id"], c.get("value"), c.get("verdict")) for c in s["checks"]]


if runs(sa) != runs(sb):
    problems.append(f"runs differ:\n A {runs(sa)}\n B {runs(sb)}")
if checks(sa) != checks(sb):
    problems.append(f"checks differ:\n A {checks(sa)}\n B {checks(sb)}")
dynamic = 0
for d in sorted((out / "B" / "runs").iterdir()):
    rj, sc = d / "result.json", d / "scene.resolved.toml"
    if not rj.exists() or not sc.exists():
        continue
    r = json.loads(rj.read_text())
    if "ranks" not in r:
        continue  # a deal.II or computed run
    quasi = any(l.split("=")[0].strip() == "mode" and "quasi_static" in l
                for l in sc.read_text().splitlines())
    want = 1 if quasi else 2
    dynamic += not quasi
    if r["ranks"] != want:
        problems.append(f"{d.name}: ran on {r['ranks']} ranks, expected {want}")
if dynamic == 0:
    problems.append("no dynamic PD run among the cases: nothing ran on several ranks")
p = campaign("C", "--ranks", "2", expect=2)
if "--ranks" not in p.stderr:
    problems.append(f"--ranks without --launcher: the message does not name --ranks: {p.stderr}")
if problems:
    print("FAIL\n" + "\n".join(problems))
    sys.exit(1)
print(f"PASS: {len(sb['runs'])} runs, {dynamic} of them on 2 ranks; {len(sb['checks'])} checks "
      "identical to the campaign run directly")
