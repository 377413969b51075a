"""ctest: `perisif campaign LEVEL --set KEY=VALUE` runs every PD run of the campaign on that model
variant, and a bad key is refused before anything is written.

Runs the quick campaign's CASE (PD runs only) twice, in OUT_DIR/default and OUT_DIR/variant
(--set KEY=VALUE), and passes only when
  - every PD run of the variant has KEY = VALUE in its scene.resolved.toml, and every PD run of
    the default has the scene's own value (the override reached the runs, and only those);
  - the variant's summary.json lists the override under "pd_overrides", the default's lists none;
  - `--set` with a misspelt key exits 2 with a message naming the key, leaves an earlier
    campaign's summary.json in place and creates no campaign directory where there was none.
Usage: check_campaign_set.py PERISIF OUT_DIR CASE KEY VALUE
"""
import json
import pathlib
import shutil
import subprocess
import sys
import tomllib

perisif, out, case, key, value = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), *sys.argv[3:6]
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)
problems = []


def campaign(name, *extra):
    r = subprocess.run([perisif, "campaign", "quick", "--out", str(out / name), "--threads", "1",
                        "--no-report", "--quiet", "--case", case, *extra],
                       capture_output=True, text=True)
    return r


def resolved(run_dir):
    node = tomllib.loads((run_dir / "scene.resolved.toml").read_text())
    for part in key.split("."):
        node = node.get(part, {}) if isinstance(node, dict) else {}
    return node


for name, extra in (("default", ()), ("variant", ("--set", f"{key}={value}"))):
    r = campaign(name, *extra)
    summary_file = out / name / "summary.json"
    if r.returncode not in (0, 1) or not summary_file.exists():
        print(r.stderr)
        sys.exit(f"FAIL: campaign {name} exited with {r.returncode} without a summary")
    summary = json.loads(summary_file.read_text())
    want = [f"{key}={value}"] if extra else []
    if summary.get("pd_overrides") != want:
        problems.append(f"{name}: pd_overrides = {summary.get('pd_overrides')!r}, expected {want!r}")
    pd = [r for r in summary["runs"] if r["method"] == "pd"]
    if not pd:
        problems.append(f"{name}: case {case} has no PD run: the test would prove nothing")
    for run in pd:
        got = resolved(out / name / "runs" / run["name"])
        if extra and got != value:
            problems.append(f"{name}: {run['name']} ran with {key} = {got!r}, expected {value!r}")
        if not extra and got == value:
            problems.append(f"default: {run['name']} ran with {key} = {got!r}, the variant's value")

# A misspelt key: exit 2, the key named, nothing written over the default's summary, no new
# campaign directory.
bad_key = key[:-1] + ("x" if key[-1] != "x" else "y")
before = (out / "default" / "summary.json").read_text()
for name in ("default", "fresh"):
    r = campaign(name, "--set", f"{bad_key}={value}")
    if r.returncode != 2 or bad_key not in r.stderr:
        problems.append(f"--set {bad_key}={value} into {name}: exit {r.returncode}, stderr "
                        f"{r.stderr.strip()!r}; expected exit 2 naming {bad_key}")
if (out / "default" / "summary.json").read_text() != before:
    problems.append("a refused --set removed or changed the earlier campaign's summary.json")
if (out / "fresh").exists():
    problems.append("a refused --set created the campaign directory")

for p in problems:
    print("FAIL:", p)
print(f"case {case}: --set {key}={value} {'failed' if problems else 'reached every PD run'}")
sys.exit(1 if problems else 0)
