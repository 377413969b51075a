#!/usr/bin/python3
"""The pressurized crack's loading-rate figures (reports/perisif_report/rate_study.py: the paper's
Fig. 18 with its companion panels, Fig. 19a, Fig. 19b) and the side-by-side Table 2, from a
hand-made summary.json whose "studies" tables have the full campaign's names and columns
(verification/cases/pressurized_crack.cpp rate_table, verification/studies/tip_weakening.cpp,
stiff_material.cpp). TEST DATA: every number of the tables below is made up to test the plumbing;
none is a PeriSIF or paper result. A summary without these tables (a quick campaign) gives no
figure, no comparison table and no error.

    /usr/bin/python3 reports/tests/test_rate_study_figures.py
Also run by reports/tests/test_report.py (ctest report.generator).
"""
import contextlib
import io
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

from perisif_report import rate_study as RS  # noqa: E402
from perisif_report.cli import main as report_main  # noqa: E402

RATE_COLUMNS = ["first bond (ms)", "t_i (ms)", "Δt_f (ms)", "K_Icr (MPa√m)", "mean K_Id (MPa√m)",
                "speed (m/s)", "branch flag (ms)"]
METRIC_COLUMNS = RATE_COLUMNS[:-1]
FIGURES = ["pressurized_crack__rate_study_fig18", "tip_weakening__tip_weakening_fig19a",
           "stiff_material__stiff_material_fig19b"]


def row(parameter, values, works=True, note=""):
    return {"parameter": parameter, "values": values, "works": works, "note": note}


def table(name, parameter, columns, rows, case):
    return {"name": name, "title": f"{name} (TEST DATA)", "method": "PD J-integral and tracker",
            "parameter": parameter, "columns": columns, "rows": rows, "criterion": "initiation found",
            "case": case}


def rate_table(model, dx_mm, k_icr_at_1, speed_at_10, missing_at_10=False):
    """TEST DATA: three ramps (0.1, 1, 10 MPa/ms); K_Icr at 1 MPa/ms and the speed at 10 MPa/ms
    set per table so that a test can tell which table a cell came from."""
    rows = [row("0.1", [9.0, 9.5, 0.5, 1.2, 1.1, 300.0, None]),
            row("1", [1.9, 2.2, 0.3, k_icr_at_1, 1.3, 800.0, None])]
    if missing_at_10:  # a failed run: every value null
        rows.append(row("10", [None] * 7, works=False, note="run missing or failed"))
    else:
        rows.append(row("10", [0.6, 0.8, 0.2, 2.0, 1.4, speed_at_10, 1.5], works=False, note="branched"))
    return table(f"rate_study_{model}_dx{dx_mm:g}mm", "P0/t0 (MPa/ms)", RATE_COLUMNS, rows, "pressurized_crack")


def studies():
    out = [rate_table("3d", 200, 1.11, 901.0), rate_table("3d", 100, 1.22, 902.0),
           rate_table("2d", 100, 1.33, 903.0), rate_table("2d", 50, 1.44, 904.0, missing_at_10=True)]
    for model in ("3d", "2d"):
        for t0 in (10, 1):
            out.append(table(f"tip_weakening_{model}_t0_{t0}ms", "S0*/S0", METRIC_COLUMNS,
                             [row(q, [1.0, 1.5 + float(q) - 0.5 * (t0 == 1), 0.3,
                                          1.0 + float(q) + 0.1 * (model == "2d") + 0.2 * (t0 == 1), 1.0, 500.0])
                              for q in ("0.3", "0.5", "0.7", "1")], "tip_weakening"))
        out.append(table(f"stiff_material_{model}", "E, t0", METRIC_COLUMNS,
                         [row("30.2 GPa, 10 ms", [2.0, 2.3, 0.3, 1.3, 1.2, 800.0]),
                          row("302 GPa, 10 ms", [1.0, 1.2, 0.2, 1.1, 1.0, 900.0]),
                          row("30.2 GPa, 1 ms", [0.8, 1.0, 0.2, 1.6, 1.2, 950.0]),
                          # a NaN K_Icr must leave the point out, not break the figure
                          row("302 GPa, 1 ms", [0.5, None, None, None, 1.0, 990.0], works=False)],
                         "stiff_material"))
    return out


def summary(study_tables):
    return {"campaign": "hand-made (TEST DATA)", "git_commit": "abc123", "threads": 2, "runs": [], "checks": [],
            "studies": study_tables}


def md_rows(text, first_cell):
    out = []
    for line in text.splitlines():
        if line.startswith("| "):
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            if cells[0] == first_cell:
                out.append(cells)
    return out


def run_report(tmp, name, study_tables):
    d = os.path.join(tmp, name)
    os.makedirs(d)
    with open(os.path.join(d, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary(study_tables), f, ensure_ascii=False)
    out = os.path.join(tmp, name + "_report")
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = report_main([d, "--out", out, "--check", "--quiet"])
    with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
        page = f.read()
    with open(os.path.join(out, "summary.md"), encoding="utf-8") as f:
        md = f.read()
    return rc, out, page, md, err.getvalue()


class RateStudyFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.rc, cls.out, cls.html, cls.md, cls.err = run_report(cls.tmp, "full", studies())
        # A quick campaign: a study table of another kind only, and one with no studies at all.
        other = table("contour_size", "2r/δ", ["K (MPa√m)"], [row("1", [1.0])], "edge_crack")
        cls.quick = run_report(cls.tmp, "quick", [other])
        cls.none = run_report(cls.tmp, "none", [])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_report_checks_clean(self):
        # --check fails on a figure that could not be drawn
        self.assertEqual(self.rc, 0, self.err)
        self.assertNotIn("warning", self.err)

    def test_figures_exist(self):
        for stem in FIGURES:
            for ext in ("png", "svg"):
                f = os.path.join(self.out, "figures", f"{stem}.{ext}")
                self.assertTrue(os.path.exists(f), f)
                self.assertGreater(os.path.getsize(f), 1000, f)
            self.assertIn(f'id="fig-{stem}"', self.html)

    def test_captions_cite_tables_and_paper(self):
        for name in ("rate_study_3d_dx200mm", "rate_study_2d_dx50mm", "tip_weakening_2d_t0_1ms", "stiff_material_3d"):
            self.assertIn("From summary.json studies: ", self.html)
            self.assertIn(name, self.html)
        self.assertIn("paper Fig. 18, Table 2", self.html)
        self.assertIn("paper §4, Fig. 16 (t0 = 10 ms, 1 MPa/ms): K_Icr = 1.53 MPa√m", self.html)
        self.assertIn("Δt_f = 8 ms at 0.1 MPa/ms", self.html)
        self.assertIn("branching above 2.5 MPa/ms", self.html)

    def test_comparison_table_rows(self):
        self.assertIn("Table 2 side by side", self.html)
        self.assertIn("Table 2 side by side", self.md)
        # the comparison's own rows (the per-model study tables have rows of the same rates)
        md = self.md.split("### Table 2 side by side", 1)[1].split("\n\n#", 1)[0]
        head = md_rows(md, "P0/t0 (MPa/ms)")
        self.assertEqual(len(head), 1)
        self.assertIn("K_Icr (MPa√m) slab dx = 0.1 m", head[0])  # the slab's finest, not 0.2 m
        self.assertIn("K_Icr (MPa√m) 2D dx = 0.05 m", head[0])
        k = head[0].index("K_Icr (MPa√m) slab dx = 0.1 m")
        rows = {r: md_rows(md, r) for r in ("0.1", "1", "10")}
        for r, found in rows.items():
            self.assertEqual(len(found), 1, r)
        one = rows["1"][0]
        self.assertEqual(one[k:k + 3], ["1.22", "1.44", "1.53"])  # slab finest, 2D finest, paper Fig. 16
        self.assertEqual(rows["0.1"][0][k + 2], "—")  # the paper gives no K_Icr at 0.1 MPa/ms
        dtf = head[0].index("Δt_f (ms) paper")
        self.assertEqual([rows[r][0][dtf] for r in ("0.1", "1", "10")], ["8", "0.6", "0.2"])
        v = head[0].index("speed (m/s) slab dx = 0.1 m")
        self.assertEqual(rows["10"][0][v:v + 3], ["902", "—", "—"])  # 2D finest's run failed: no value
        b = head[0].index("branched slab dx = 0.1 m")
        self.assertEqual(rows["10"][0][b:b + 3], ["yes", "—", "yes"])  # the failed run: unknown
        self.assertEqual(rows["1"][0][b + 2], "no")
        # no other rate rows than the three of the tables
        self.assertEqual(sum(1 for line in md.splitlines() if line.startswith("| ")), 4)

    def test_no_tables_no_figure_no_error(self):
        for rc, out, page, md, err in (self.quick, self.none):
            self.assertEqual(rc, 0, err)
            for stem in FIGURES:
                self.assertFalse(os.path.exists(os.path.join(out, "figures", f"{stem}.png")), stem)
            self.assertNotIn("Table 2 side by side", page)
            self.assertNotIn("Table 2 side by side", md)
            self.assertNotIn("could not be drawn", page)


class RateStudyTables(unittest.TestCase):
    def test_series_and_finest(self):
        s = RS.rate_series(studies())
        self.assertEqual([(x.model, x.dx, x.finest) for x in s],
                         [("3d", 0.2, False), ("3d", 0.1, True), ("2d", 0.1, False), ("2d", 0.05, True)])
        self.assertEqual(s[1].x, [0.1, 1.0, 10.0])
        self.assertEqual(s[1].branched, [False, False, True])
        self.assertTrue(math.isnan(s[3].col("K_Icr (MPa√m)")[2]))

    def test_stiff_rows_by_material(self):
        s = RS.stiff_series(studies())
        self.assertEqual([(x.model, x.stiff, x.x) for x in s],
                         [("3d", False, [1.0, 10.0]), ("3d", True, [1.0, 10.0]),
                          ("2d", False, [1.0, 10.0]), ("2d", True, [1.0, 10.0])])
        self.assertEqual(s[1].col("K_Icr (MPa√m)")[0], 1.1)
        self.assertTrue(math.isnan(s[1].col("K_Icr (MPa√m)")[1]))

    def test_tip_weakening_series(self):
        s = RS.tip_series(studies())
        self.assertEqual([(x.model, x.t0_ms) for x in s], [("3d", 10.0), ("3d", 1.0), ("2d", 10.0), ("2d", 1.0)])
        self.assertEqual(s[0].x, [0.3, 0.5, 0.7, 1.0])

    def test_paper_values_from_the_text(self):
        self.assertEqual([(p.rate, p.value) for p in RS.paper_values("Δt_f (ms)")], [(0.1, 8.0), (1.0, 0.6), (10.0, 0.2)])
        self.assertEqual([(p.rate, p.value) for p in RS.paper_values("K_Icr (MPa√m)")], [(1.0, 1.53)])
        self.assertEqual([RS.paper_branched(r) for r in (1.0, 2.5, 5.0)], ["no", "onset", "yes"])

    def test_broken_table_is_an_error_not_a_crash(self):
        # a rate table whose rows are not lists of values: the figure is reported as failed,
        # the others still drawn
        bad = [table("rate_study_3d_dx100mm", "P0/t0 (MPa/ms)", RATE_COLUMNS, [{"parameter": "1", "values": 5}],
                     "pressurized_crack")]

        class Ctx:
            def __init__(self):
                self.errors, self.figures = [], []

        ctx = Ctx()
        self.assertEqual(RS.draw(ctx, bad), [])
        self.assertEqual(len(ctx.errors), 1)
        self.assertIn("rate_study_fig18", ctx.errors[0])


if __name__ == "__main__":
    unittest.main(verbosity=2)
