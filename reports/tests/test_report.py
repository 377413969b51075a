#!/usr/bin/python3
"""Tests of the report generator (reports/perisif_report.py).

Run with Debian's interpreter, which sees python3-matplotlib/h5py/numpy:
    /usr/bin/python3 reports/tests/test_report.py
Registered in ctest (label unit). Builds synthetic run directories (tiny history.h5 /
final_state.h5 written with h5py, result.json, scene.resolved.toml) at the paths of the example
campaign reports/examples/campaign_quick/summary.json, runs the generator and checks the HTML,
the Markdown, the figure files and --check. The numbers are synthetic: they test plumbing only.
"""
import contextlib
import html
import io
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPORTS = os.path.dirname(HERE)
SCRIPT = os.path.join(REPORTS, "perisif_report.py")
FIXTURE = os.path.join(REPORTS, "examples", "campaign_quick", "summary.json")
sys.path.insert(0, REPORTS)

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from perisif_report import references as R  # noqa: E402
from perisif_report.cli import main as report_main  # noqa: E402

# The loading-rate figures (paper Figs. 18-19, Table 2) are tested in their own module; this runner
# (ctest report.generator) runs them too.
from test_rate_study_figures import RateStudyFigures, RateStudyTables  # noqa: E402,F401
from test_maps import Grids  # noqa: E402,F401

PROVENANCE = {"git_commit": "34a12625aa2e", "build_type": "Release", "compiler": "GNU 12.2.0",
              "hostname": "vm", "date_utc": "2026-12-14T13:44:17Z", "cpu_model": "test CPU", "threads": 2}

EDGE_SCENE = """
[scene]
name = "edge_crack"
[geometry]
size = [0.2, 0.2]
origin = [0.0, 0.0]
[[geometry.notch]]
name = "notch"
start = [0.0, 0.1]
end = [0.04, 0.1]
tips = "end"
[discretization]
dimension = 2
dx = {dx}
m = {m}
[material]
E = 30.2e9
nu = 0.25
rho = 2500
[[load]]
set = "top"
kind = "traction"
component = "y"
value = 1.0e6
[[load]]
set = "bottom"
kind = "traction"
component = "y"
value = -1.0e6
[solver]
mode = "quasi_static"
load_increment = 0.05
fire_tolerance = 1e-6
[jintegral]
enabled = true
contours = [0.02, 0.04, 0.06]
"""

KW_SCENE = """
[scene]
name = "kalthoff_winkler"
[geometry]
size = [0.1, 0.1]
origin = [0.0, 0.0]
[[geometry.notch]]
name = "notch"
start = [0.0, 0.025]
end = [0.05, 0.025]
tips = "end"
[discretization]
dimension = 2
dx = 0.001
m = 3
plane = "strain"
[material]
E = 190e9
nu = 0.3
rho = 8000
[[load]]
set = "impact"
kind = "traction"
component = "x"
value = 200e6
[solver]
mode = "dynamic"
end_time = 40e-6
[jintegral]
enabled = true
contours = [7.5e-3, 15e-3, 30e-3]
"""


def write_history(path, cols, units=None):
    """A perisif-style history.h5: /history with one 1-D float64 dataset per column."""
    with h5py.File(path, "w") as f:
        g = f.create_group("history")
        g.attrs["columns"] = np.array(list(cols), dtype=h5py.string_dtype())
        g.attrs["format"] = "perisif-history"
        for name, v in cols.items():
            d = g.create_dataset(name, data=np.asarray(v, dtype=np.float64))
            d.attrs["unit"] = (units or {}).get(name, "1")


def write_final_state(path, w, h, dx, crack=None):
    xs = (np.arange(int(round(w / dx))) + 0.5) * dx
    ys = (np.arange(int(round(h / dx))) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    x, y = X.ravel(), Y.ravel()
    dmg = np.zeros_like(x)
    if crack:
        (x0, y0), (x1, y1) = crack
        near = (np.abs(y - y0) < 1.5 * dx) & (x > x0) & (x < x1)
        dmg[near] = 0.6
    with h5py.File(path, "w") as f:
        for k, v in (("x", x), ("y", y), ("z", 0 * x), ("ux", 0 * x), ("uy", 0 * x), ("damage", dmg)):
            f.create_dataset(k, data=v)
        f.attrs["time"] = 1.0
        f.attrs["dx"] = dx


def make_pd_quasi_static(d, dx=0.0025, m=3, steps=12, F=1.39, status="completed", files=True, with_steps=True):
    os.makedirs(d)
    with open(os.path.join(d, "scene.resolved.toml"), "w") as f:
        f.write(EDGE_SCENE.format(dx=dx, m=m))
    n = steps + 1
    lf = np.arange(n) * 0.05 * 20  # sigma up to 12 MPa in 1 MPa steps
    root = math.sqrt(math.pi * 0.04)
    cols = {"step": np.arange(n), "time": np.zeros(n), "load_factor": lf,
            "energy/kinetic": np.zeros(n), "energy/strain": 1e-3 * lf**2, "energy/external_work": 1e-3 * lf**2,
            "energy/dissipated": np.zeros(n), "bonds_broken": np.where(np.arange(n) >= n - 2, 10.0, 0.0),
            "fire/iterations": np.r_[np.nan, 200 + 10 * np.arange(steps)],
            "fire/residual": np.r_[np.nan, np.full(steps, 5e-7)], "fire/converged": np.r_[np.nan, np.ones(steps)],
            "tip/x": np.full(n, 0.04), "tip/y": np.full(n, 0.1), "tip/found": np.ones(n),
            "tip/angle": np.zeros(n), "tip/speed": np.zeros(n), "tip/length": np.where(np.arange(n) == n - 1, dx, 0.0),
            "tip/branched": np.zeros(n)}
    for i, spread in enumerate((-0.01, 0.0, 0.008)):
        k = F * (1 + spread) * root * lf * 1e6
        cols.update({f"J/contour{i}/K_I": k, f"J/contour{i}/K_II": 0.01 * k, f"J/contour{i}/J1": k**2 / 3e10,
                     f"J/contour{i}/J2": 0 * k, f"J/contour{i}/G": k**2 / 3e10, f"J/contour{i}/area_term": 0 * k,
                     f"J/contour{i}/valid": np.r_[0.0, np.ones(steps)]})
    if files:
        write_history(os.path.join(d, "history.h5"), cols)
        write_final_state(os.path.join(d, "final_state.h5"), 0.2, 0.2, 0.01, crack=((0.0, 0.1), (0.04 + dx, 0.1)))
    load_steps = [{"load_factor": float(lf[i]), "fire_iterations": int(cols["fire/iterations"][i]),
                   "residual": 5e-7 if i != 4 else 3e-5, "converged": i != 4, "bonds_broken": 0}
                  for i in range(1, n)]
    result = {"scene": "edge_crack", "status": status, "provenance": PROVENANCE,
              "model": {"dimension": 2, "nx": int(0.2 / dx), "ny": int(0.2 / dx), "nz": 1, "dx": dx, "delta": m * dx,
                        "m": float(m), "particles": int(0.2 / dx) ** 2, "offsets": 28, "bonds": 1e5,
                        "body_size": [0.2, 0.2]},
              "time_step": {"dt": 1e-7, "dt_limit": 1.4e-7, "safety": 0.7, "lambda_max": 1e14, "power_iterations": 80},
              "steps": steps, "time": 0.0, "wall_time_s": 12.5, "loop_time_s": 12.0, "threads": 2,
              "particle_steps_per_s": 1e7, "bond_updates_per_s": 1e8, "peak_rss_bytes": 5e7,
              "energy": {"kinetic": 0.0, "strain": 0.1, "external_work": 0.1, "dissipated": 0.0},
              "bonds_broken": 10, "load_steps": load_steps if with_steps else [],
              "jintegral": {"tip": {"x": 0.04, "y": 0.1, "found": True}, "last": [
                  {"side": s, "K_I": 1.0, "K_II": 0.0, "J1": 1.0, "valid": True} for s in (0.02, 0.04, 0.06)]}}
    if status != "completed":
        result["failure"] = "NaN or Inf during FIRE at load step 12"
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(result, f)


def make_pd_dynamic(d):
    os.makedirs(d)
    with open(os.path.join(d, "scene.resolved.toml"), "w") as f:
        f.write(KW_SCENE)
    t = np.linspace(0, 40e-6, 41)
    on = np.clip((t - 8.8e-6) / 20e-6, 0, None)
    ext = np.clip(t - 23e-6, 0, None) * 1700
    cols = {"step": np.arange(41), "time": t, "load_factor": np.ones(41),
            "energy/kinetic": 1e3 * on, "energy/strain": 1e3 * on, "energy/external_work": 2e3 * on + 1,
            "energy/dissipated": np.ones(41), "bonds_broken": (ext > 0) * 100.0,
            "tip/x": 0.05 + ext * math.cos(math.radians(68)), "tip/y": 0.025 + ext * math.sin(math.radians(68)),
            "tip/found": np.ones(41), "tip/angle": np.full(41, math.radians(68)), "tip/speed": (ext > 0) * 1700.0,
            "tip/length": ext, "tip/branched": np.zeros(41)}
    for i in range(3):
        cols.update({f"J/contour{i}/K_I": -4e6 * on * (1 + 0.02 * i), f"J/contour{i}/K_II": -1.1e8 * on * (1 + 0.01 * i),
                     f"J/contour{i}/J1": 1e3 * on, f"J/contour{i}/J2": 0 * on, f"J/contour{i}/G": 1e3 * on,
                     f"J/contour{i}/area_term": 0 * on, f"J/contour{i}/valid": np.ones(41)})
    write_history(os.path.join(d, "history.h5"), cols)
    write_final_state(os.path.join(d, "final_state.h5"), 0.1, 0.1, 0.002, crack=((0.0, 0.025), (0.05, 0.025)))
    result = {"scene": "kalthoff_winkler", "status": "completed", "provenance": PROVENANCE,
              "model": {"dimension": 2, "nx": 100, "ny": 100, "nz": 1, "dx": 0.001, "delta": 0.003, "m": 3.0,
                        "particles": 9950, "offsets": 28, "bonds": 2.6e5, "body_size": [0.1, 0.1]},
              "time_step": {"dt": 1.6e-7, "dt_limit": 2.3e-7, "safety": 0.7, "lambda_max": 1e14, "power_iterations": 90},
              "steps": 241, "time": 40e-6, "wall_time_s": 1.7, "loop_time_s": 1.6, "threads": 2,
              "particle_steps_per_s": 1.4e6, "bond_updates_per_s": 4e7, "peak_rss_bytes": 4e7,
              "energy": {"kinetic": 1e3, "strain": 1e3, "external_work": 2001.0, "dissipated": 1.0},
              "bonds_broken": 100, "jintegral": {"tip": {"angle_deg": 68.0}, "last": []}}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(result, f)


def make_fem_static(d):
    os.makedirs(d)
    with open(os.path.join(d, "scene.toml"), "w") as f:
        f.write(EDGE_SCENE.format(dx=0.001, m=3))
    levels = []
    for lv, (dofs, F) in enumerate(((12034, 1.3930), (45890, 1.4009), (179202, 1.4012))):
        K = F * 1e6 * math.sqrt(math.pi * 0.04)
        levels.append({"level": lv, "n_cells": dofs // 9, "n_dofs": dofs, "h_min": 1e-5, "h_max": 0.01 / 2**lv,
                       "K_I": K, "K_II": 1.0, "F": F, "ring_spread": 1e-3 / 4**lv, "reaction": 2e5, "seconds": 0.4 * 4**lv,
                       "rings": [{"side": s, "K_I": K * (1 + 1e-4 * j), "K_II": 0.0, "J": 1.0, "K_from_J": K}
                                 for j, s in enumerate((0.02, 0.04, 0.06))]})
    fin = levels[-1]
    result = {"program": "perisif_fem_edge_crack", "status": "ok", "scene": "edge_crack", "git_commit": "34a12625aa2e",
              "build_type": "Release", "compiler": "GNU 12.2.0", "threads": 2, "finished_utc": "2026-12-14T13:50:00Z",
              "wall_time_s": 9.8, "case": "static_crack",
              "geometry": {"origin": [0, 0], "size": [0.2, 0.2], "crack_y": 0.1, "a": 0.04, "a_over_W": 0.2, "H_over_W": 1.0},
              "sigma": 1e6, "fem": {"degree": 2, "levels": [0, 1, 2]}, "levels": levels,
              "final": {"level": 2, "n_dofs": fin["n_dofs"], "F": fin["F"], "K_I": fin["K_I"],
                        "K_I_over_sigma": fin["K_I"] / 1e6, "F_change_from_previous_level": 2.1e-4,
                        "K_from_J_over_K_I": 1.0001},
              "analytical": {"tada_long_strip_F": 1.3667}}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(result, f)


def make_fem_dynamic(d):
    os.makedirs(d)
    with open(os.path.join(d, "scene.toml"), "w") as f:
        f.write(KW_SCENE)
    t = np.linspace(0, 30e-6, 31)
    on = np.clip((t - 8.8e-6) / 20e-6, 0, None)
    runs, conv = [], []
    for j, (label, h, dt) in enumerate((("h1", 1e-3, 4e-8), ("h0.5", 5e-4, 2e-8), ("h0.5_dt2", 5e-4, 1e-8))):
        conv.append({"label": label, "h": h, "dt": dt, "n_dofs": int(4e4 / h * 1e-3), "seconds": 9.1 * 4**j,
                     "K_I": [-3e6, -2e6], "K_II": [-1.0e8 * (1 + 0.02 / 4**j), -1.2e8]})
        runs.append({"label": label, "h": h, "dt": dt, "dt_stable": 2 * dt, "n_cells": 1000, "n_dofs": int(4e4 / h * 1e-3),
                     "n_steps": 1000, "seconds": 9.1, "energy_balance_error": 1e-5, "t": t.tolist(),
                     "K_I": [(-3e6 * on * (1 + 0.01 * r)).tolist() for r in range(3)],
                     "K_II": [(-1.0e8 * on * (1 + 0.005 * r)).tolist() for r in range(3)]})
    result = {"program": "perisif_fem_kalthoff", "status": "ok", "scene": "kalthoff_winkler", "git_commit": "34a12625aa2e",
              "build_type": "Release", "compiler": "GNU 12.2.0", "threads": 2, "wall_time_s": 80.0,
              "case": "elastodynamic_crack", "geometry": {"a": 0.05}, "fem": {"degree": 2, "dt_halving": True},
              "report_times": [20e-6, 25e-6], "runs": runs, "convergence": conv,
              "final": {"label": "h0.5", "K_II_change_from_previous_mesh": [0.01, 0.02], "K_II_change_with_dt_half": [1e-4, 2e-4]}}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(result, f)


def build_campaign(root):
    """The example campaign with synthetic run directories at its "dir" paths."""
    c = os.path.join(root, "campaign")
    os.makedirs(os.path.join(c, "runs"))
    shutil.copy(FIXTURE, os.path.join(c, "summary.json"))
    make_pd_quasi_static(os.path.join(c, "runs", "edge_crack_dx2.5_m3"))
    # Two runs with result.json and scene only (keeps the test fast; the report must cope).
    make_pd_quasi_static(os.path.join(c, "runs", "edge_crack_dx1.25_m3"), dx=0.00125, F=1.385, steps=6, files=False,
                         with_steps=False)
    make_pd_quasi_static(os.path.join(c, "runs", "edge_crack_dx2.5_m4"), m=4, steps=5, status="failed", files=False)
    make_fem_static(os.path.join(c, "runs", "fem_edge_crack"))
    make_pd_dynamic(os.path.join(c, "runs", "kalthoff_dx1_m3"))
    make_fem_dynamic(os.path.join(c, "runs", "fem_kalthoff"))
    return c


def run_report(args):
    """The generator in-process (fast); returns (exit status, stdout + stderr)."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = report_main(args)
    return rc, buf.getvalue()


class ReferenceValues(unittest.TestCase):
    """The numbers docs/scenes.md quotes, recomputed by the script's formulas."""

    def test_edge_crack_factors(self):
        self.assertAlmostEqual(R.tada_edge_crack_F(0.2), 1.3667, places=4)  # docs/scenes.md §1 (Tada)
        self.assertAlmostEqual(R.brown_srawley_F(0.2), 1.3707, places=4)  # docs/scenes.md §1
        # docs/scenes.md §1: 1.122 × the tangent factor is 17 % below Tada's F.
        self.assertAlmostEqual(1 - 1.122 * R.paper_tangent_F(0.2) / R.tada_edge_crack_F(0.2), 0.165, delta=0.01)

    def test_wave_speeds_and_pressure_factor(self):
        s = R.elastic_speeds(190e9, 0.3, 8000)
        self.assertAlmostEqual(s["c_d"], 5654.3, delta=0.1)  # docs/scenes.md §2
        self.assertAlmostEqual(s["c_R"], 2803, delta=1)  # docs/scenes.md §2
        self.assertAlmostEqual(R.centre_crack_partial_pressure_factor(1.5, 0.75), 0.7236, places=4)  # docs/scenes.md §3


class Generator(unittest.TestCase):
    def assertIn(self, member, container, msg=None):  # noqa: N802 (without printing the whole page)
        if member not in container:
            self.fail(msg or f"{member!r} not found in the report")

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="perisif_report_test_")
        cls.campaign = build_campaign(cls.tmp)
        cls.out = os.path.join(cls.tmp, "report")
        cls.rc, cls.log = run_report(["--out", cls.out, "--check", "--quiet", cls.campaign])
        with open(os.path.join(cls.out, "index.html"), encoding="utf-8") as f:
            cls.html = f.read()
        with open(os.path.join(cls.out, "summary.md"), encoding="utf-8") as f:
            cls.md = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_check_passes(self):
        self.assertEqual(self.rc, 0, self.log)
        self.assertNotIn("warning", self.log)

    def test_check_rows(self):
        with open(FIXTURE) as f:
            checks = json.load(f)["checks"]
        for ch in checks:
            self.assertTrue(f"<td>{html.escape(ch['name'], quote=True)}" in self.html, ch["name"])
            self.assertTrue(f"| {ch['name'].replace('|', chr(92) + '|')}" in self.md, ch["name"])
        self.assertEqual(self.html.count("<td class=pass>PASS</td>"), sum(c["verdict"] == "PASS" for c in checks))
        self.assertEqual(self.html.count("<td class=fail>FAIL</td>"), sum(c["verdict"] == "FAIL" for c in checks))
        self.assertEqual(self.html.count("<td class=na>INFO</td>"), sum(c["verdict"] == "INFO" for c in checks))
        self.assertIn("5 of 6 checks pass, 1 fail; 1 reported only (INFO)", self.html)
        # every check's id and kind, and an earlier definition beside its value
        for ch in checks:
            self.assertIn(f"<code>{html.escape(ch['id'], quote=True)}</code>", self.html)
        self.assertIn("earlier definition (min K_I of contour 0 before t_R", self.html)
        self.assertIn("reported (no verdict)", self.html)
        # tolerance kinds as the campaign runner writes them
        self.assertIn("± 3 % (relative)", self.html)
        self.assertIn("≤ 0.02 (upper bound)", self.html)
        self.assertIn("band [63, 72]", self.html)
        # a failed run's message (a string runs[].error) is shown, not taken as an accuracy
        self.assertIn("NaN or Inf during FIRE at load step 5", self.html)
        self.assertIn("EXAMPLE FIXTURE", self.html)
        self.assertIn("EXAMPLE FIXTURE", self.md)

    def test_study_tables_and_maps(self):
        # summary.json "studies": each table with its numbers and verdicts, and one map per method
        self.assertIn("Studies: where the methods work and fail", self.html)
        self.assertIn("K against the contour size 2r/δ (example)", self.html)
        self.assertIn("<td class=num>13.5</td>", self.html)
        self.assertEqual(self.html.count("<td class=fail>fails</td>"), 3)
        self.assertEqual(self.html.count("<td class=pass>works</td>"), 2)
        self.assertIn("| 1 | 13.5 | **fails** | inside the horizon |", self.md)
        for method in ("PD_J_integral", "deal_II_interaction_integral"):
            for ext in ("png", "svg"):
                f = os.path.join(self.out, "figures", f"studies__map_{method}.{ext}")
                self.assertTrue(os.path.exists(f), f)
        self.assertIn("Stability map: deal.II interaction integral", self.html)

    def test_provenance(self):
        for s in ("34a12625aa2e", "2026-12-14T14:00:00Z", "Intel(R) Xeon(R) Processor (vm)", "Release",
                  "GNU 12.2.0"):
            self.assertTrue(s in self.html, s)

    def test_figures_exist(self):
        keys = ["edge_crack/accuracy_cost", "kalthoff_winkler/accuracy_cost",
                "edge_crack_dx2.5_m3/k_vs_load", "edge_crack_dx2.5_m3/path_independence", "edge_crack_dx2.5_m3/fire",
                "edge_crack_dx2.5_m3/damage", "edge_crack_dx2.5_m3/energies",
                "kalthoff_dx1_m3/k_vs_time", "kalthoff_dx1_m3/crack_tip", "kalthoff_dx1_m3/damage",
                "fem_edge_crack/fem_convergence", "fem_kalthoff/fem_k_vs_time"]
        for k in keys:
            stem = k.replace("/", "__")
            for ext in ("png", "svg"):
                p = os.path.join(self.out, "figures", f"{stem}.{ext}")
                self.assertTrue(os.path.getsize(p) > 1000, p)
                self.assertIn(f"figures/{stem}.{ext}", self.html)
            self.assertIn(f'id="fig-{stem}"', self.html)

    def test_links(self):
        # the check's figure link goes to the figure's anchor, the run link to its directory
        self.assertIn('href="#fig-edge_crack_dx2.5_m3__k_vs_load"', self.html)  # "k_vs_load"
        self.assertIn('href="#fig-kalthoff_dx1_m3__k_vs_time"', self.html)  # "k_vs_time"
        self.assertIn('href="#fig-kalthoff_dx1_m3__damage"', self.html)  # "damage"
        self.assertIn('href="#fig-edge_crack__accuracy_cost"', self.html)
        self.assertIn('href="../campaign/runs/kalthoff_dx1_m3/"', self.html)

    def test_captions_and_references(self):
        self.assertIn("commit 34a12625aa2e", self.html)
        self.assertIn("Δx = 2.5 mm", self.html)
        self.assertIn("Tada long strip F = 1.3667", self.html)  # computed in the script
        self.assertIn("paper: 1.12 σ√(πa)", self.html)
        self.assertIn("deal.II F = 1.4012", self.html)  # from the FEM run directory
        self.assertIn("paper: 1725 m/s", self.html)
        self.assertIn("status FAILED", self.html)  # the failed run is shown as such
        # deal.II points of the accuracy chart come from the FEM run's levels
        self.assertIn("deal.II fem_edge_crack: F against the finest level", self.html)
        self.assertIn("deal.II fem_kalthoff: K_II at the first report time against the finest mesh", self.html)

    def test_self_contained(self):
        self.assertNotIn("http://", self.html.replace("http://www.w3.org", ""))
        self.assertNotIn("https://", self.html)
        self.assertNotIn("<script", self.html)


class CheckMode(unittest.TestCase):
    def test_missing_inputs_fail_check(self):
        with tempfile.TemporaryDirectory() as tmp:
            c = os.path.join(tmp, "c")
            os.makedirs(os.path.join(c, "runs"))
            make_fem_static(os.path.join(c, "runs", "fem"))  # one figure: keeps this test fast
            check = {"name": "ok", "case": "edge_crack", "value": 1, "reference": 1, "reference_source": "s",
                     "tolerance": 0.1, "tolerance_reason": "r", "pass": True, "figure": "fem_convergence",
                     "run_dir": "runs/fem"}
            summary = {"campaign": "quick", "git_commit": "abc", "date_utc": "x", "machine": "m", "threads": 1,
                       "wall_time_s": 1.0,
                       "checks": [check, dict(check, name="bad", figure="no_such_figure", run_dir="runs/gone")],
                       "runs": [{"name": "fem", "case": "edge_crack", "method": "fem", "dir": "runs/fem"}]}
            with open(os.path.join(c, "summary.json"), "w") as f:
                json.dump(summary, f)
            out = os.path.join(tmp, "r")
            rc, log = run_report(["--out", out, "--check", "--quiet", c])
            self.assertEqual(rc, 1, log)
            self.assertIn("no_such_figure", log)
            self.assertIn("runs/gone", log)
            self.assertTrue(os.path.exists(os.path.join(out, "index.html")))  # written all the same
            with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
                self.assertIn("<td>bad</td>", f.read())
            # a figure file lost after writing is caught as well
            from perisif_report.cli import referenced_missing

            self.assertTrue(all("runs/gone" in p for p in referenced_missing(out)))  # only the absent run so far
            os.remove(os.path.join(out, "figures", "fem__fem_convergence.svg"))
            self.assertTrue(any("fem__fem_convergence.svg" in p for p in referenced_missing(out)))
            # a single run directory (no campaign) is a valid input
            rc, log = run_report(["--out", os.path.join(tmp, "r2"), "--check", "--quiet", os.path.join(c, "runs", "fem")])
            self.assertEqual(rc, 0, log)

    def test_extra_figure_module(self):
        """A campaign adds a figure by key, for one case, without touching the core."""
        with tempfile.TemporaryDirectory() as tmp:
            make_fem_static(os.path.join(tmp, "fem_plugin"))
            plugin = os.path.join(tmp, "more_figures.py")
            with open(plugin, "w") as f:
                f.write("from perisif_report.registry import Plot, run_figure\n"
                        "from perisif_report import plotting as P\n"
                        "@run_figure('level_times', case='edge_crack', when=lambda r: r.name == 'fem_plugin')\n"
                        "def level_times(ctx, run):\n"
                        "    fig, ax = P.figure(w=3, h=2)\n"
                        "    ax[0][0].plot([l['seconds'] for l in run.result['levels']])\n"
                        "    return Plot(fig, 'Seconds per level', 'plug-in figure')\n")
            out = os.path.join(tmp, "r")
            rc, log = run_report(["--out", out, "--check", "--quiet", "--figures", plugin, os.path.join(tmp, "fem_plugin")])
            self.assertEqual(rc, 0, log)
            self.assertTrue(os.path.exists(os.path.join(out, "figures", "fem_plugin__level_times.svg")))
            with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
                text = f.read()
            self.assertIn("Seconds per level", text)
            self.assertIn("commit 34a12625aa2e", text)  # the core adds the provenance line

    def test_command_line(self):
        """The script itself, as ctest and users call it: bad input is exit status 2."""
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.run([sys.executable, SCRIPT, "--out", os.path.join(tmp, "r"), os.path.join(tmp, "nothing")],
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("no such file", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
