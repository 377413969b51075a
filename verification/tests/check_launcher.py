"""ctest: campaign runs handed to a launcher template, and several runs at once.

Runs the quick campaign's CASES (the arguments after OUT_DIR, each given to --case) with one
thread per run three times, each in its own directory:
  A  directly, --jobs 1;
  B  through verification/tests/record_launch.py as --launcher, --jobs 1;
  C  through the same launcher, --jobs 2, the launcher holding the first run until the second is
     launched (so the two were out at once),
and passes only when
  - every PD and deal.II run of B and C went through the launcher exactly once, with
    {ranks} = 1, {threads} = 1, {name} and {dir} the run's, and {command} the run's own command
    (`perisif run ...` for a PD run); no Computed run did;
  - B's and C's summaries list the same runs in the same order with the same status and the same
    check values and verdicts as A's (the launcher and the number of runs at once change nothing);
  - C run again resumes: every completed PD run "up to date", the launcher not called for any of
    them, the same check values;
  - a template without {command}, or with an unknown placeholder, is refused with exit 2 and a
    message naming --launcher.
Usage: check_launcher.py PERISIF OUT_DIR CASE...
"""
import json
import os
import pathlib
import shlex
import shutil
import subprocess
import sys

perisif, out, cases = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3:]
here = pathlib.Path(__file__).resolve().parent
launcher = here / "record_launch.py"
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)
problems = []


def campaign(name, *extra):
    # The quasi-static runs' FIRE budget is cut, the same in A, B and C: the test compares the
    # three campaigns with one another, not with a reference, and the edge crack's load steps
    # past its first broken bond (the 3D slab's most of all) would otherwise take most of its
    # time.
    cmd = [perisif, "campaign", "quick", "--out", str(out / name), "--threads", "1",
           "--no-report", "--set", "solver.fire_max_iterations=200"]
    for c in cases:
        cmd += ["--case", c]
    r = subprocess.run(cmd + list(extra), stderr=subprocess.PIPE, text=True)
    summary = out / name / "summary.json"
    if r.returncode not in (0, 1) or not summary.exists():
        print(r.stderr)
        print(f"FAIL: campaign {name} exited with {r.returncode} without a summary")
        sys.exit(1)
    return json.loads(summary.read_text()), r.stderr


def template(record, wait_for=0):
    wait = f"--wait-for {wait_for} " if wait_for else ""
    return (f"{shlex.quote(sys.executable)} {shlex.quote(str(launcher))} {wait}"
            f"{shlex.quote(str(record))} {{name}} {{ranks}} {{threads}} {{dir}} {{command}}")


def values(summary):
    """What may not depend on the launcher or on --jobs: the runs in order, their status, every
    check's value, reference and verdict."""
    runs = [(r["name"], r["method"], r["ok"], r["failure"]) for r in summary["runs"]]
    checks = [(c["id"], c.get("value"), c.get("reference"), c.get("verdict"))
              for c in summary["checks"]]
    return runs, checks


def compare(label, got, want):
    for what, g, w in zip(("runs", "checks"), values(got), values(want)):
        if g != w:
            problems.append(f"{label}: the {what} differ: {g} against {w}")


def records(record):
    if not record.exists():
        return []
    return [json.loads(line) for line in record.read_text().splitlines() if line.strip()]


def check_launches(label, summary, record, campaign_dir):
    launched = records(record)
    if any(e.get("waited_out") for e in launched):
        problems.append(f"{label}: the first run waited out its launcher: "
                        "no second run was launched while it was out")
    launched = [e for e in launched if not e.get("waited_out")]
    expected = [r["name"] for r in summary["runs"] if r["method"] != "computed"]
    names = [e["name"] for e in launched]
    if sorted(names) != sorted(expected):
        problems.append(f"{label}: launched {sorted(names)}, expected every PD and deal.II run "
                        f"once: {sorted(expected)}")
    exe = os.path.realpath(perisif)
    for e in launched:
        run = next((r for r in summary["runs"] if r["name"] == e["name"]), None)
        if run is None:
            continue
        if e["ranks"] != "1" or e["threads"] != "1":
            problems.append(f"{label}: {e['name']} launched with ranks {e['ranks']}, "
                            f"threads {e['threads']}; expected 1 and 1")
        if pathlib.Path(e["dir"]) != campaign_dir / "runs" / e["name"]:
            problems.append(f"{label}: {e['name']} launched with dir {e['dir']}")
        cmd = e["command"]
        if run["method"] == "pd":
            if cmd[:2] != [exe, "run"] or "--out" not in cmd or \
                    cmd[cmd.index("--out") + 1] != e["dir"] or \
                    cmd[cmd.index("--threads") + 1] != "1":
                problems.append(f"{label}: {e['name']} launched as {cmd}, expected "
                                f"{exe} run SCENE ... --out {e['dir']} --threads 1 ...")
        elif "--out" not in cmd or cmd[cmd.index("--out") + 1] != e["dir"]:
            problems.append(f"{label}: {e['name']} launched as {cmd}")


# A template the campaign must refuse before any run (no case selected: a campaign that took the
# template would end at once, with exit 1).
for bad, why in (("srun -n {ranks}", "{command}"), ("srun -c {thread} {command}", "{thread}")):
    r = subprocess.run([perisif, "campaign", "quick", "--out", str(out / "bad"), "--no-report",
                        "--case", "no_such_case", "--launcher", bad],
                       capture_output=True, text=True)
    if r.returncode != 2 or "--launcher" not in r.stderr or why not in r.stderr:
        problems.append(f"--launcher {bad!r}: exit {r.returncode}, stderr {r.stderr.strip()!r}; "
                        f"expected exit 2 and a message naming --launcher and {why}")
if (out / "bad").exists():
    problems.append("a refused --launcher still started the campaign")

a, _ = campaign("direct")
record_b, record_c = out / "launches-b.jsonl", out / "launches-c.jsonl"
b, _ = campaign("launcher", "--launcher", template(record_b))
c, _ = campaign("launcher-jobs2", "--jobs", "2", "--launcher", template(record_c, wait_for=2))
check_launches("--launcher", b, record_b, out / "launcher")
check_launches("--launcher --jobs 2", c, record_c, out / "launcher-jobs2")
compare("--launcher against direct", b, a)
compare("--jobs 2 against --jobs 1", c, b)
if not any(r["method"] == "pd" for r in a["runs"]):
    problems.append(f"cases {cases} have no PD run: the test would prove nothing")

# Resume through the launcher: no completed PD run is launched again (a failed one is: the
# time-step runs above the stable limit fail by design and are rerun).
completed = {r["name"] for r in c["runs"] if r["method"] == "pd" and r["ok"]}
if not completed:
    problems.append("no PD run completed: the resume proves nothing")
before = len(records(record_c))
c2, err = campaign("launcher-jobs2", "--jobs", "2", "--launcher", template(record_c))
relaunched = [e["name"] for e in records(record_c)[before:] if e["name"] in completed]
if relaunched:
    problems.append(f"resume through the launcher relaunched the completed PD runs {relaunched}")
for name in sorted(completed):
    if f"{name} ... up to date" not in err:
        problems.append(f"resume: {name} not reported up to date")
compare("resumed --jobs 2 against --jobs 1", c2, b)

print(f"cases {' '.join(cases)}: {len(a['runs'])} runs, {len(a['checks'])} checks; "
      f"launched {len(records(record_b))} (jobs 1) and {len(records(record_c))} (jobs 2, with "
      f"the resume)")
for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
