#!/usr/bin/python3
"""The report's section "LAMMPS graded by the suite" (reports/perisif_report/lammps.py) on a
synthetic cross-check folder laid out as verification/lammps/crosscheck.sh writes it: K_II at the
report times interpolated from each code's history, deal.II's rings matched by side, the wall
times and the displacement numbers read back, the section in the HTML and Markdown only when a
LAMMPS post-processing run is given. Synthetic numbers: plumbing only.

    /usr/bin/python3 reports/tests/test_lammps_section.py
"""
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPORTS = os.path.dirname(HERE)
sys.path.insert(0, REPORTS)

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from perisif_report import lammps  # noqa: E402
from perisif_report.cli import main as report_main  # noqa: E402

SCENE = """
[scene]
name = "kalthoff_winkler"
[discretization]
dimension = 3
dx = 0.001
m = 3
[solver]
mode = "dynamic"
"""


def pd_run(path, k_of_t, kind=None, extra=None):
    """A run directory whose K_II(t) on contours 7.5 and 15 mm is k_of_t(t) and 2 k_of_t(t)."""
    os.makedirs(path)
    t = np.linspace(0.0, 26e-6, 27)
    with h5py.File(os.path.join(path, "history.h5"), "w") as f:
        g = f.create_group("history")
        g["time"] = t
        for c, scale in enumerate((1.0, 2.0)):
            g[f"J/contour{c}/K_II"] = scale * k_of_t(t)
            g[f"J/contour{c}/K_I"] = 0 * t
            g[f"J/contour{c}/valid"] = np.ones_like(t)
    res = {"scene": "kalthoff_winkler", "status": "completed", "model": {"dx": 1e-3, "dimension": 3},
           "wall_time_s": 12.5, "threads": 1, "particle_steps_per_s": 1e6,
           "provenance": {"git_commit": "abc", "cpu_model": "test CPU"},
           "jintegral": {"last": [{"side": 7.5e-3}, {"side": 15e-3}]}}
    if kind:
        res["kind"] = kind
    res.update(extra or {})
    with open(os.path.join(path, "result.json"), "w") as f:
        json.dump(res, f)
    with open(os.path.join(path, "scene.resolved.toml"), "w") as f:
        f.write(SCENE)


class LammpsSection(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.folder = os.path.join(self.tmp, "kw-dx1e-3")
        os.makedirs(os.path.join(self.folder, "lammps"))
        with open(os.path.join(self.folder, "lammps", "generated.json"), "w") as f:
            json.dump({"scene": "kalthoff_winkler", "mode": "dynamic", "particles": 70000, "bonds": 8296400,
                       "dt": 2.27e-7, "steps": 115, "dump_interval": 5}, f)
        with open(os.path.join(self.folder, "lammps", "wall.json"), "w") as f:
            json.dump({"wall_time_s": 388.0, "np": 1}, f)
        # LAMMPS: K_II = -1e12 t; perisif: -0.9e12 t.
        pd_run(os.path.join(self.folder, "lammps_post"), lambda t: -1e12 * t, kind="post",
               extra={"source": {"format": "lammps_dump", "code": "LAMMPS",
                                 "log": {"version": "LAMMPS (29 Sep 2021 - Update 2)", "loop_time_s": 379.6,
                                         "procs": 1, "bonds": 8296400, "particle_steps_per_s": 2.1e4}}})
        pd_run(os.path.join(self.folder, "perisif"), lambda t: -0.9e12 * t)
        os.makedirs(os.path.join(self.folder, "fem"))
        tf = np.linspace(0, 30e-6, 301)
        with open(os.path.join(self.folder, "fem", "result.json"), "w") as f:
            json.dump({"program": "perisif_fem_kalthoff", "case": "elastodynamic_crack", "convergence": [],
                       "fem": {"ring_sides": [7.5e-3, 15e-3]}, "wall_time_s": 60.0,
                       "runs": [{"label": "h=1mm", "t": list(tf), "K_II": [list(-1.1e12 * tf), list(-2.2e12 * tf)]},
                                {"label": "h=0.5mm", "t": list(tf), "K_II": [list(-0.8e12 * tf), list(-1.6e12 * tf)]}]}, f)
        with open(os.path.join(self.folder, "compare_u.json"), "w") as f:
            json.dump({"time": 2.04e-5, "u_max_rel_difference": 0.128, "v_max_rel_difference": 0.69}, f)
        with open(os.path.join(self.folder, "replay_lammps_volume.json"), "w") as f:
            json.dump({"u_max_rel_difference": 1.4e-11, "v_max_rel_difference": 2.7e-10,
                       "weighted_volume_max_change": 0.676, "frames": [{}] * 24}, f)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_numbers(self):
        n = lammps.crosscheck_numbers(self.folder)
        k = n["K"]
        for i, t in enumerate(lammps.REPORT_TIMES):
            self.assertAlmostEqual(k["LAMMPS (perisif post)"][7.5e-3][i], -1e12 * t, delta=1e-3)
            self.assertAlmostEqual(k["perisif"][15e-3][i], -1.8e12 * t, delta=1e-3)
            # deal.II: the finest run (the last), ring matched by side.
            self.assertAlmostEqual(k["deal.II"][15e-3][i], -1.6e12 * t, delta=1e-3)
        self.assertEqual(n["wall"]["lammps"]["loop_time_s"], 379.6)
        self.assertEqual(n["wall"]["perisif"]["wall_time_s"], 12.5)
        rows = lammps._rows(n)
        # |K| against deal.II: LAMMPS 1.0 vs 0.8 → +25 %.
        self.assertIn("(+25.0 %)", rows[0][2])

    def test_section_only_with_a_lammps_post_run(self):
        out = os.path.join(self.tmp, "report")
        rc = report_main([os.path.join(self.folder, "lammps_post"), os.path.join(self.folder, "perisif"),
                          "--out", out, "--quiet"])
        self.assertEqual(rc, 0)
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            text = f.read()
        self.assertIn("LAMMPS graded by the suite", text)
        self.assertIn("1.40e-11", text)
        with open(os.path.join(out, "summary.md"), encoding="utf-8") as f:
            self.assertIn("## LAMMPS graded by the suite", f.read())
        out2 = os.path.join(self.tmp, "report2")
        self.assertEqual(report_main([os.path.join(self.folder, "perisif"), "--out", out2, "--quiet"]), 0)
        with open(os.path.join(out2, "index.html"), encoding="utf-8") as f:
            self.assertNotIn("LAMMPS graded by the suite", f.read())


if __name__ == "__main__":
    unittest.main()
