"""ctest: a campaign interrupted by SIGINT resumes without recomputing its finished runs.

Runs `perisif campaign stability --case stability_rate` (five dynamic runs of a few seconds),
sends SIGINT 0.7 s after the first run directory is complete (inside the second run), checks that the campaign stopped before
the end (exit 130 from an interrupted run, or death by the signal between runs), then runs the
same command again and checks that the finished runs are reported "up to date" with their
result.json untouched, and that the campaign completes.
Usage: check_resume.py PERISIF OUT_DIR
"""
import hashlib
import pathlib
import shutil
import signal
import subprocess
import sys
import time

perisif, out = sys.argv[1], pathlib.Path(sys.argv[2])
shutil.rmtree(out, ignore_errors=True)
cmd = [perisif, "campaign", "stability", "--case", "stability_rate", "--out", str(out),
       "--threads", "2", "--no-report"]
runs = out / "runs"


def finished():
    return sorted(p.parent.name for p in runs.glob("*/result.json")
                  if '"status": "completed"' in p.read_text())


p = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
t0 = time.monotonic()
while not finished() and p.poll() is None and time.monotonic() - t0 < 600:
    time.sleep(0.05)
time.sleep(0.7)  # into the second run (each takes seconds), past its start-up
p.send_signal(signal.SIGINT)
_, err1 = p.communicate()
done1 = finished()
problems = []
if p.returncode not in (130, -signal.SIGINT):
    problems.append(f"interrupted campaign exited with {p.returncode}, expected 130 or SIGINT")
if not done1 or len(done1) >= 5:
    problems.append(f"expected an interruption after 1-4 of 5 runs, found {len(done1)} finished")
digest = {n: hashlib.sha256((runs / n / "result.json").read_bytes()).hexdigest() for n in done1}

r = subprocess.run(cmd, stderr=subprocess.PIPE, text=True)
for n in done1:
    if f"{n} ... up to date" not in r.stderr:
        problems.append(f"{n} was recomputed on resume")
    if hashlib.sha256((runs / n / "result.json").read_bytes()).hexdigest() != digest[n]:
        problems.append(f"{n}/result.json changed on resume")
if len(finished()) != 5:
    problems.append(f"the resumed campaign finished {len(finished())} of 5 runs")
if r.returncode not in (0, 1):  # 1: a check fails; the resume itself must not fail
    problems.append(f"resumed campaign exited with {r.returncode}")
print(f"interrupted after {len(done1)} of 5 runs (exit {p.returncode}); resumed: "
      f"{len(finished())} of 5 finished, exit {r.returncode}")
for line in problems:
    print("FAIL:", line)
sys.exit(1 if problems else 0)
