#!/usr/bin/python3
"""The numbers of one cross-check folder (verification/lammps/crosscheck.sh): K at the report
times from LAMMPS (through perisif post), perisif and deal.II, wall times, the displacement
comparison and the replay with LAMMPS' weighted volumes. Writes FOLDER/crosscheck.json and
FOLDER/crosscheck.md and prints the Markdown. The numbers are the report's own
(reports/perisif_report/lammps.py), so the report and this summary cannot disagree.

    /usr/bin/python3 verification/lammps/crosscheck_summary.py FOLDER
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reports"))
from perisif_report import lammps  # noqa: E402


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__, file=sys.stderr)
        return 2
    folder = os.path.abspath(argv[1])
    n = lammps.crosscheck_numbers(folder)
    with open(os.path.join(folder, "crosscheck.json"), "w", encoding="utf-8") as f:
        json.dump(n, f, indent=2, default=lambda x: None)
    h = lammps._header(n)
    lines = [f"# {n.get('scene')} — {folder}", "", "| " + " | ".join(h) + " |", "|" + "---|" * len(h)]
    lines += ["| " + " | ".join(r) + " |" for r in lammps._rows(n)]
    lines += [""] + [f"- {s}" for s in lammps._summary_lines(n)]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(folder, "crosscheck.md"), "w", encoding="utf-8") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
