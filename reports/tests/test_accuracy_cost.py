#!/usr/bin/python3
"""Accuracy against cost from summary.json "accuracy_cost" (reports/perisif_report/accuracy.py and
figures/accuracy.py) on a hand-made summary whose answers are worked out by hand below: the
cheapest variant within 1 % and 5 % per method, the observed orders (least-squares slopes), "none"
where nothing meets a threshold, points without an error listed as not drawn, and the figures.
Synthetic numbers: they test the arithmetic and the plumbing, not the solver.

    /usr/bin/python3 reports/tests/test_accuracy_cost.py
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

from perisif_report import accuracy as A  # noqa: E402
from perisif_report.cli import main as report_main  # noqa: E402

EDGE = "edge crack K_I/σ"
KW = "Kalthoff–Winkler K_II(t)"
PD2D = "PD 2D plane strain, m = 3"
SLAB = "PD 3D slab, m = 3"


def pd(quantity, run, family, dx, wall, error, particles, ref_err, dim=2):
    return {"quantity": quantity, "run": run, "family": family, "level": "", "method": "pd", "error": error,
            "reference": 0.5, "reference_error": ref_err, "reference_source": "deal.II, finest level",
            "variant": {"dimension": dim, "dx": dx, "m": 3.0, "options": {}}, "particles": particles,
            "bonds": 27 * particles, "steps": 20, "threads": 2, "wall_time_s": wall}


def fem(quantity, run, family, level, wall, error, dofs, ref_err):
    return {"quantity": quantity, "run": run, "family": family, "level": level, "method": "fem", "error": error,
            "reference": 0.5, "reference_error": ref_err, "reference_source": "deal.II, finest level",
            "variant": {"dimension": 2, "dx": 0.0, "m": 0.0, "options": {}}, "dofs": dofs, "threads": 2,
            "wall_time_s": wall}


# Edge crack, PD 2D: walls 1, 2, 8 s and dx 2, 1, 0.25 mm are 0, a, 3a and 0, -a, -3a in log
# (a = ln 2) from the first point; ln|error| (0.08, 0.04, 0.00125) is 0, -a, -6a. Least squares:
# x - mean = (-4, -1, 5) a/3, y - mean = (7, 4, -11) a/3, so the slope against wall time is
# (-28 - 4 - 55) / (16 + 1 + 25) = -87/42 = -29/14, and against dx +29/14. (The end points alone
# would give -2 and +2.)
ORDER_WALL, ORDER_DX = -29.0 / 14.0, 29.0 / 14.0
SUMMARY = {
    "campaign": "hand-made", "git_commit": "abc123", "threads": 2, "runs": [], "checks": [],
    "accuracy_cost": [
        pd(EDGE, "edge_dx2mm", PD2D, 2e-3, 1.0, 0.08, 10000, 4e-4),
        pd(EDGE, "edge_dx1mm", PD2D, 1e-3, 2.0, 0.04, 40000, 4e-4),
        pd(EDGE, "edge_dx0.25mm", PD2D, 2.5e-4, 8.0, 0.00125, 640000, 4e-4),
        # The 3D slab: cheaper than edge_dx1mm and within 5 % (|-4.5 %|), but not within 1 %.
        pd(EDGE, "edge_slab_dx2mm", SLAB, 2e-3, 1.5, -0.045, 30000, 4e-4, dim=3),
        pd(EDGE, "edge_slab_dx1mm", SLAB, 1e-3, 6.0, None, 120000, 4e-4, dim=3),
        fem(EDGE, "edge_fem", "deal.II Q2, tip-graded", "level 0", 0.4, 0.003, 10022, 4e-4),
        fem(EDGE, "edge_fem", "deal.II Q2, tip-graded", "level 1", 1.2, -0.0004, 40000, 4e-4),
        # Kalthoff-Winkler: no PD point within 5 % (7 %; the finer run has no error), deal.II
        # within 5 % but not 1 %.
        pd(KW, "kw_dx1mm", "PD 2D, m = 3", 1e-3, 3.0, 0.07, 10000, 2e-3),
        pd(KW, "kw_dx0.5mm", "PD 2D, m = 3", 5e-4, 10.0, None, 40000, 2e-3),
        fem(KW, "kw_fem", "deal.II Q2, uniform", "h1mm", 5.0, 0.03, 81002, 2e-3),
    ],
}


def md_rows(text, first_cell):
    """The cells of the Markdown table rows whose first cell is first_cell."""
    out = []
    for line in text.splitlines():
        if line.startswith("| "):
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            if cells[0] == first_cell:
                out.append(cells)
    return out


class Analysis(unittest.TestCase):
    def setUp(self):
        self.summaries = {s.quantity.name: s for s in A.summarise(A.parse_points(SUMMARY["accuracy_cost"]))}

    def test_cheapest_within_thresholds(self):
        e, k = self.summaries[EDGE], self.summaries[KW]
        self.assertEqual(e.cheapest[("pd", 0.01)].run, "edge_dx0.25mm")
        self.assertEqual(e.cheapest[("pd", 0.05)].run, "edge_slab_dx2mm")
        self.assertEqual(e.cheapest[("fem", 0.01)].level, "level 0")
        self.assertEqual(e.cheapest[("fem", 0.05)].level, "level 0")
        self.assertIsNone(k.cheapest[("pd", 0.01)])
        self.assertIsNone(k.cheapest[("pd", 0.05)])
        self.assertIsNone(k.cheapest[("fem", 0.01)])
        self.assertEqual(k.cheapest[("fem", 0.05)].run, "kw_fem")

    def test_observed_orders(self):
        e = self.summaries[EDGE]
        self.assertEqual([o.family for o in e.orders], [PD2D])  # the slab has one point with an error
        self.assertAlmostEqual(e.orders[0].vs_wall, ORDER_WALL, delta=1e-9)
        self.assertAlmostEqual(e.orders[0].vs_dx, ORDER_DX, delta=1e-9)
        self.assertEqual(self.summaries[KW].orders, [])

    def test_slope_of_a_power_law(self):
        xs = [math.log(x) for x in (1.0, 3.0, 7.0, 20.0)]
        self.assertAlmostEqual(A.ls_slope(xs, [0.5 - 1.5 * x for x in xs]), -1.5, delta=1e-12)
        self.assertIsNone(A.ls_slope([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]))

    def test_not_drawn(self):
        self.assertEqual([(p.run, why) for p, why in self.summaries[KW].not_drawn], [("kw_dx0.5mm", "no error")])
        self.assertEqual([p.run for p, _ in self.summaries[EDGE].not_drawn], ["edge_slab_dx1mm"])

    def test_slugs(self):
        self.assertEqual(A.slug(EDGE), "edge_crack_k_i_sigma")
        self.assertEqual(A.slug("Kalthoff–Winkler K_II(t), RMS 10–25 µs / peak"),
                         "kalthoff_winkler_k_ii_t_rms_10_25_mus_peak")
        qs = A.by_quantity(A.parse_points([pd("a b", "r", "f", 1e-3, 1, 0.1, 1, None),
                                           pd("a/b", "r", "f", 1e-3, 1, 0.1, 1, None)]))
        self.assertEqual([q.slug for q in qs], ["a_b", "a_b-2"])

    def test_figure_lines(self):
        from perisif_report import plotting as P
        from perisif_report.figures.accuracy import accuracy_vs_wall_time

        q = next(q for q in A.by_quantity(A.parse_points(SUMMARY["accuracy_cost"])) if q.name == EDGE)
        plot = accuracy_vs_wall_time(None, q.name, q.points)
        try:
            ax = plot.fig.axes[0]
            self.assertEqual(ax.get_title(), EDGE)
            self.assertEqual((ax.get_xscale(), ax.get_yscale()), ("log", "log"))
            lines = {l.get_gid() or l.get_label(): l for l in ax.get_lines()}
            pdl = lines[PD2D]
            # The legend gives each family's fitted slope against wall time (-29/14).
            self.assertEqual(pdl.get_label(), f"{PD2D} (slope {ORDER_WALL:.2f})")
            self.assertEqual(lines[SLAB].get_label(), SLAB)  # one point: no slope
            # The Pareto front: deal.II level 0 (0.4 s, 0.3 %) then level 1 (1.2 s, 0.04 %); no PD
            # point has less error for its cost.
            front = lines["Pareto front"]
            self.assertEqual(sorted(set(front.get_xdata())), [0.4, 1.2])
            self.assertEqual(sorted(set(front.get_ydata())), [0.0004, 0.003])
            # The band below the reference's own error.
            band = [p for p in ax.patches if p.get_gid() == "unresolved band"]
            self.assertEqual(len(band), 1)
            self.assertAlmostEqual(max(y for _, y in band[0].get_xy()), 4e-4, delta=1e-12)
            self.assertEqual(list(pdl.get_xdata()), [1.0, 2.0, 8.0])  # joined in order of cost
            self.assertEqual(list(pdl.get_ydata()), [0.08, 0.04, 0.00125])
            self.assertEqual(list(lines[SLAB].get_ydata()), [0.045])  # the point without an error is left out
            self.assertEqual(list(lines["deal.II Q2, tip-graded"].get_ydata()), [0.003, 0.0004])
            self.assertEqual(list(lines["1 %"].get_ydata()), [0.01, 0.01])
            self.assertEqual(list(lines["5 %"].get_ydata()), [0.05, 0.05])
            ref = lines["reference's own error 0.0004"]
            self.assertEqual(ref.get_linestyle(), "--")
            self.assertEqual(list(ref.get_ydata()), [4e-4, 4e-4])
            labels = [t.get_text() for t in ax.texts]
            for want in ("Δx=2 mm", "Δx=1 mm", "Δx=250 µm", "level 0", "level 1"):
                self.assertIn(want, labels)
            self.assertIn("Not drawn: edge_slab_dx1mm (no error)", plot.caption)
        finally:
            P.close(plot.fig)

    def test_off_scale_point_and_legend_below(self):
        # A diverged run (|error| 3e10) is drawn at 1000 % and labelled with its value, so that the
        # rest of the chart keeps its scale; the legend sits below the axes, over no point.
        from perisif_report import plotting as P
        from perisif_report.figures.accuracy import OFF_SCALE, accuracy_vs_wall_time

        raw = json.loads(json.dumps(SUMMARY["accuracy_cost"]))
        raw.append(pd(EDGE, "edge_diverged", "PD 2D plane strain, m = 1", 2e-3, 0.5, 3e10, 10000, 4e-4))
        q = next(q for q in A.by_quantity(A.parse_points(raw)) if q.name == EDGE)
        plot = accuracy_vs_wall_time(None, q.name, q.points)
        try:
            ax = plot.fig.axes[0]
            lines = {l.get_gid() or l.get_label(): l for l in ax.get_lines()}
            self.assertEqual(list(lines["PD 2D plane strain, m = 1"].get_ydata()), [OFF_SCALE])
            self.assertLessEqual(ax.get_ylim()[1], 2 * OFF_SCALE)
            self.assertIn("Δx=2 mm (off scale: 3e+12 %)", [t.get_text() for t in ax.texts])
            legend = ax.get_legend()
            plot.fig.canvas.draw()
            box = legend.get_window_extent()
            self.assertLess(box.y1, ax.get_window_extent().y0)  # wholly below the axes
        finally:
            P.close(plot.fig)

    def test_size_and_work_panels(self):
        from perisif_report import plotting as P
        from perisif_report.figures.accuracy import accuracy_vs_size

        q = next(q for q in A.by_quantity(A.parse_points(SUMMARY["accuracy_cost"])) if q.name == EDGE)
        plot = accuracy_vs_size(None, q.name, q.points)
        try:
            size, work = plot.fig.axes[:2]
            lines = {l.get_gid() or l.get_label(): l for l in size.get_lines()}
            self.assertEqual(list(lines[PD2D].get_xdata()), [10000, 40000, 640000])  # particles
            self.assertEqual(list(lines["deal.II Q2, tip-graded"].get_xdata()), [10022, 40000])  # dofs
            # d ln|error| / d ln(particles): particles 10 000 × (1, 4, 64), errors 0.08 / (1, 2, 64):
            # in log x = (0, 2, 6) a, y = (0, -1, -6) a; x - mean = (-8, -2, 10) a/3, y - mean =
            # (7, 4, -11) a/3; slope = (-56 - 8 - 110) / (64 + 4 + 100) = -174/168 = -29/28.
            self.assertEqual(lines[PD2D].get_label(), f"{PD2D} (slope {-29 / 28:.2f})")
            wl = {l.get_gid() or l.get_label(): l for l in work.get_lines()}
            self.assertEqual(list(wl[PD2D].get_xdata()), [27 * 20 * 10000, 27 * 20 * 40000, 27 * 20 * 640000])
            self.assertNotIn("deal.II Q2, tip-graded", wl)  # no bonds: not on the work axis
        finally:
            P.close(plot.fig)

    def test_cost_axes_and_front(self):
        pts = A.parse_points(SUMMARY["accuracy_cost"])
        fem0 = next(p for p in pts if p.level == "level 0")
        self.assertEqual((A.cost(fem0, "wall"), A.cost(fem0, "size"), A.cost(fem0, "work")), (0.4, 10022, None))
        edge = [p for p in pts if p.quantity == EDGE]
        self.assertEqual([(p.run, p.level) for p in A.pareto_front(edge, "wall")],
                         [("edge_fem", "level 0"), ("edge_fem", "level 1")])
        # By particles or dofs, PD at 10 000 particles (8 %) is beaten by level 0 (10 022 dofs, 0.3 %)
        # only at a larger size: the front starts with PD.
        self.assertEqual([(p.run, p.level) for p in A.pareto_front(edge, "size")],
                         [("edge_dx2mm", ""), ("edge_fem", "level 0"), ("edge_fem", "level 1")])

    def test_reference_point_is_not_drawn(self):
        raw = json.loads(json.dumps(SUMMARY["accuracy_cost"]))
        raw.append(dict(fem(EDGE, "edge_fem", "deal.II Q2, tip-graded", "level 2", 4.0, None, 160000, 4e-4),
                        is_reference=True))
        pts = A.parse_points(raw)
        self.assertEqual(pts[-1].why_not_drawn(), "the reference itself")
        raw[-1]["is_reference"] = "yes"
        with self.assertRaises(A.AccuracyInputError):
            A.parse_points(raw)


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        os.makedirs(os.path.join(cls.tmp, "campaign"))
        with open(os.path.join(cls.tmp, "campaign", "summary.json"), "w", encoding="utf-8") as f:
            json.dump(SUMMARY, f, ensure_ascii=False)
        cls.out = os.path.join(cls.tmp, "report")
        cls.rc = report_main([os.path.join(cls.tmp, "campaign"), "--out", cls.out, "--check", "--quiet"])
        with open(os.path.join(cls.out, "index.html"), encoding="utf-8") as f:
            cls.html = f.read()
        with open(os.path.join(cls.out, "summary.md"), encoding="utf-8") as f:
            cls.md = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_check_passes(self):
        self.assertEqual(self.rc, 0)

    def test_markdown_table(self):
        self.assertIn("## Accuracy against cost", self.md)
        # cells: quantity, threshold, 9 PD cells (run first), 7 deal.II cells (run, family, level, ...);
        # the order table's rows have 8 cells.
        edge = [r for r in md_rows(self.md, EDGE) if len(r) == 18]
        kw = [r for r in md_rows(self.md, KW) if len(r) == 18]
        self.assertEqual([(r[1], r[2], r[11], r[13]) for r in edge],
                         [("1 %", "edge_dx0.25mm", "edge_fem", "level 0"), ("5 %", "edge_slab_dx2mm", "edge_fem", "level 0")])
        self.assertEqual(edge[1][3:11], [SLAB, "2 mm", "3", "3", "30000", "1.5", "2", "4.5 %"])
        self.assertEqual([(r[1], r[2], r[11]) for r in kw], [("1 %", "none", "none"), ("5 %", "none", "kw_fem")])

    def test_order_table(self):
        rows = [r for r in md_rows(self.md, EDGE) if len(r) == 8 and r[1] == PD2D]
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0][2], "3")
        self.assertEqual(rows[0][6:], [f"{ORDER_WALL:.3f}", f"{ORDER_DX:.3f}"])
        self.assertFalse([r for r in md_rows(self.md, EDGE) if r[1] == SLAB])
        self.assertIn(f"<td class=num>{ORDER_WALL:.3f}</td><td class=num>{ORDER_DX:.3f}</td>", self.html)
        # The lists of Δx, wall times and errors wrap (a family of many points must not widen the
        # table past the page).
        self.assertIn("<td class='num list'>2 mm, 1 mm, 250 µm</td>", self.html)

    def test_html_table(self):
        sec = self.html.split("<h2 id=accuracy-cost>", 1)[1].split("<h2", 1)[0]
        self.assertIn("Accuracy against cost", sec)
        self.assertEqual(sec.count(">none</td>"), 3)  # KW: PD 1 %, PD 5 %, deal.II 1 %
        self.assertIn("not drawn: kw_dx0.5mm (no error)", sec)
        self.assertIn('href="#fig-edge_crack_k_i_sigma__accuracy_vs_wall_time"', sec)

    def test_figures(self):
        for stem in ("edge_crack_k_i_sigma", "kalthoff_winkler_k_ii_t"):
            for ext in ("png", "svg"):
                path = os.path.join(self.out, "figures", f"{stem}__accuracy_vs_wall_time.{ext}")
                self.assertTrue(os.path.getsize(path) > 1000, path)
            self.assertIn(f'id="fig-{stem}__accuracy_vs_wall_time"', self.html)
        self.assertIn("Not drawn: kw_dx0.5mm (no error)", self.html)
        self.assertIn("key `kalthoff_winkler_k_ii_t/accuracy_vs_wall_time`", self.md)

    def test_bad_point_is_an_input_error(self):
        bad = json.loads(json.dumps(SUMMARY))
        bad["accuracy_cost"][3]["method"] = "xfem"
        d = os.path.join(self.tmp, "bad")
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "summary.json"), "w", encoding="utf-8") as f:
            json.dump(bad, f)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            rc = report_main([d, "--out", os.path.join(self.tmp, "bad_report"), "--quiet"])
        self.assertEqual(rc, 2)
        self.assertIn("accuracy_cost[3].method", err.getvalue())
        self.assertIn("summary.json", err.getvalue())


if __name__ == "__main__":
    unittest.main()
