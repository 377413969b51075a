#!/usr/bin/env python3
"""A local launcher for the campaign's --launcher test: appends its arguments to RECORD as one
JSON line, then becomes the run's command (exec), as srun would start it.

Usage: record_launch.py [--wait-for K] RECORD NAME RANKS THREADS DIR COMMAND...
--wait-for K: before starting the command, wait until RECORD holds K launches (at most 60 s,
then start anyway and say so in the record): with `--jobs K` the campaign has K launches out at
once and every launch goes on; with fewer at once the first one would wait out its limit.
"""
import json
import os
import sys
import time

args = sys.argv[1:]
wait_for = 0
if args[0] == "--wait-for":
    wait_for, args = int(args[1]), args[2:]
record, name, ranks, threads, run_dir, *command = args


def launches():
    with open(record) as f:
        return sum(1 for line in f if line.strip())


entry = {"name": name, "ranks": ranks, "threads": threads, "dir": run_dir, "command": command}
with open(record, "a") as f:
    f.write(json.dumps(entry) + "\n")
if wait_for:
    t0 = time.monotonic()
    while launches() < wait_for and time.monotonic() - t0 < 60:
        time.sleep(0.05)
    if launches() < wait_for:
        with open(record, "a") as f:
            f.write(json.dumps({"name": name, "waited_out": True}) + "\n")
os.execv(command[0], command)
