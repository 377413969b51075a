#!/usr/bin/python3
"""Include layers: every `#include "..."` of the C++ sources must point to the same layer or below.

Each source file and each include target is mapped to its folder (the top-level folder; for
solver/ and reference/ the subfolder; a file under a `tests/` folder to that folder's tests).
The script prints the folder graph (edges with include counts) and exits 1, listing each
include that points to a higher layer, or to another folder of the same layer that the table
does not allow.

Layers, highest first (a folder may include every layer below its own, and within its own
layer only the neighbours SIDEWAYS lists):

  5  program    solver/app: the `perisif` command line (main.cpp only)
  4  suite      verification (cases, studies, campaign), benchmarks, and the tests (*/tests);
                sideways: a test may include the suite it tests, a benchmark the tests' scenes
  3  run        solver/simulation: one scene's run, its output and `perisif post`;
                reference/fem: the deal.II references (they read scenes, write run directories);
                neither includes the other
  2  physics    the solver's libraries (jintegral, fracture, loads, integrate, lps, lattice,
                parallel: one library, perisif_core, whose folders include each other);
                reference/analytical: closed-form reference solutions. The solver's libraries
                and reference/analytical do not include each other.
  1  base       solver/scene: the scene format; solver/io: result files; mechanics: the shared
                closed-form formulas of elasticity and fracture mechanics; generated: the
                build's provenance header. scene and io may include mechanics and generated;
                mechanics includes nothing of the project.

Usage: include_layers.py [REPO]   (default: the repository holding this script)
"""
import os
import re
import sys
from collections import Counter

LAYERS = {
    "solver/app": 5,
    "verification": 4,
    "benchmarks": 4,
    "tests": 4,
    "solver/simulation": 3,
    "reference/fem": 3,
    "solver/jintegral": 2,
    "solver/fracture": 2,
    "solver/loads": 2,
    "solver/integrate": 2,
    "solver/lps": 2,
    "solver/lattice": 2,
    "solver/parallel": 2,
    "reference/analytical": 2,
    "solver/scene": 1,
    "solver/io": 1,
    "mechanics": 1,
    "generated": 1,
}
# Includes allowed within one layer: (including, included).
SOLVER_LIBRARIES = ["solver/jintegral", "solver/fracture", "solver/loads", "solver/integrate",
                    "solver/lps", "solver/lattice", "solver/parallel"]
SIDEWAYS = {(a, b) for a in SOLVER_LIBRARIES for b in SOLVER_LIBRARIES}
SIDEWAYS |= {("tests", "verification"), ("tests", "benchmarks"), ("benchmarks", "tests")}
SIDEWAYS |= {(a, b) for a in ("solver/scene", "solver/io") for b in ("mechanics", "generated")}

# Folders searched for an include target after the including file's own folder (the include
# directories the CMake targets export).
INCLUDE_ROOTS = ["solver", "reference", "mechanics/include", "reference/fem", "."]
SOURCE_DIRS = ["solver", "reference", "verification", "benchmarks", "mechanics"]
EXTENSIONS = (".cpp", ".hpp", ".h", ".cc", ".hh", ".inl")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SPLIT = {"solver", "reference"}  # top-level folders whose subfolders are their own nodes


def node_of(rel):
    """The folder node of a repository-relative path."""
    parts = rel.split("/")
    if parts[0] == "generated":
        return "generated"
    if "tests" in parts[:-1]:
        return "tests"
    if parts[0] == "mechanics":
        return "mechanics"
    if parts[0] in SPLIT and len(parts) > 2:
        return parts[0] + "/" + parts[1]
    return parts[0]


def label_of(rel):
    """The node name shown in the graph (tests keep the folder they belong to)."""
    parts = rel.split("/")
    if "tests" in parts[:-1]:
        return "/".join(parts[: parts.index("tests") + 1])
    return node_of(rel)


def resolve(repo, including, target):
    here = os.path.dirname(including)
    for root in [here] + INCLUDE_ROOTS:
        cand = os.path.normpath(os.path.join(root, target))
        if os.path.isfile(os.path.join(repo, cand)):
            return cand.replace(os.sep, "/")
    if target.startswith("perisif/build_info"):
        return "generated/" + target
    return None  # a system or third-party header written with quotes


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    edges = Counter()
    bad = []
    for top in SOURCE_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(repo, top)):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for name in sorted(filenames):
                if not name.endswith(EXTENSIONS):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), repo).replace(os.sep, "/")
                with open(os.path.join(repo, rel), encoding="utf-8", errors="replace") as fh:
                    for lineno, line in enumerate(fh, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        tgt = resolve(repo, rel, m.group(1))
                        if tgt is None:
                            continue
                        a, b = node_of(rel), node_of(tgt)
                        la, lb = label_of(rel), label_of(tgt)
                        if la != lb:
                            edges[(la, lb)] += 1
                        if a == b:
                            continue
                        if a not in LAYERS or b not in LAYERS:
                            bad.append(f"{rel}:{lineno}: {m.group(1)} ({a} -> {b}: folder not in the layer table)")
                        elif LAYERS[b] > LAYERS[a] or (LAYERS[b] == LAYERS[a] and (a, b) not in SIDEWAYS):
                            bad.append(f"{rel}:{lineno}: {m.group(1)} ({a}, layer {LAYERS[a]} -> {b}, layer {LAYERS[b]})")
    print("folder graph (including -> included: includes)")
    for (a, b), n in sorted(edges.items()):
        print(f"  {a} -> {b}: {n}")
    if bad:
        print(f"\n{len(bad)} include(s) against the layers:")
        for line in bad:
            print("  " + line)
        return 1
    print("\nevery include points to its own layer or below")
    return 0


if __name__ == "__main__":
    sys.exit(main())
