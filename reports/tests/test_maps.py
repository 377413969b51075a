#!/usr/bin/python3
"""The works/fails maps over two parameters (reports/perisif_report/studies.py) on hand-made
tables and points (TEST DATA, not results): the Kalthoff–Winkler (Δx, m) grid, the rate study's
(rate, Δx) grid, the contour (2r/δ, Δx) and (2r/δ, m) grids, the colour of an error against 1 % and 5 %, and
the cells of the (Δx, m) map. test_report.py imports these tests, so ctest report.generator runs
them.

    /usr/bin/python3 reports/tests/test_maps.py
"""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from perisif_report import accuracy as A  # noqa: E402
from perisif_report import plotting as P  # noqa: E402
from perisif_report import studies as S  # noqa: E402

KW_TABLE = {
    "name": "kalthoff_convergence", "method": "PD crack path", "parameter": "model, dx (mm), m",
    "columns": ["δ (mm)", "initiation (µs)", "angle (°)", "speed / c_R", "branched", "K_II error, 2r = 15 mm (%)"],
    "criterion": "every path check of the case passes",
    "rows": [
        {"parameter": "3D, 0.5, 3", "values": [1.5, 23.7, 64.0, 0.59, 0.0, None], "works": True, "note": ""},
        {"parameter": "2D, 1, 3", "values": [3.0, 23.2, 50.4, 0.61, 1.0, 4.5], "works": False, "note": "second front"},
        {"parameter": "2D, 0.75, 4", "values": [3.0, 15.5, 63.9, 0.54, 1.0, None], "works": False, "note": ""},
        {"parameter": "2D, 0.5, 6", "values": [3.0, 15.8, 58.9, 0.51, 1.0, None], "works": True, "note": ""},
    ]}


def rate_table(model, dx_mm, rows):
    return {"name": f"rate_study_{model}_dx{dx_mm}mm", "method": "PD J-integral and tracker",
            "parameter": "P0/t0 (MPa/ms)", "criterion": "initiation found and a single front over the run",
            "columns": ["first bond (ms)", "t_i (ms)", "Δt_f (ms)", "K_Icr (MPa√m)", "mean K_Id (MPa√m)",
                        "speed (m/s)", "branch flag (ms)"],
            "rows": [{"parameter": r, "values": [1, 2, 1, k, 1, 800, None], "works": w, "note": ""} for r, k, w in rows]}


def point(quantity, dx, m, side, error, dim=2):
    return {"quantity": quantity, "run": f"r{dx}", "family": f"PD {dim}D, 2r = {side}", "method": "pd", "error": error,
            "reference": 1.0, "reference_error": None, "reference_source": "test",
            "variant": {"dimension": dim, "dx": dx, "m": m, "options": {"contour 2r": side, "jintegral.interval": "5"}},
            "particles": 100, "bonds": 1000, "steps": 10, "threads": 1, "wall_time_s": 1.0}


class Grids(unittest.TestCase):
    def test_kw_grid(self):
        g = S.kw_grid([KW_TABLE])
        self.assertEqual(sorted(g), ["2D", "3D"])
        self.assertEqual(sorted(g["2D"]), [(0.5, 6.0), (0.75, 4.0), (1.0, 3.0)])
        self.assertIs(g["2D"][(0.5, 6.0)][0], True)
        self.assertIs(g["2D"][(1.0, 3.0)][0], False)
        self.assertEqual(list(g["3D"]), [(0.5, 3.0)])

    def test_rate_grid(self):
        g = S.rate_grid([rate_table("3d", 100, [("0.1", 1.3, True), ("5", 1.4, False)]),
                         rate_table("2d", 50, [("0.1", 1.2, True)])])
        self.assertEqual(sorted(g), ["2D", "3D"])
        self.assertEqual(sorted(g["3D"]), [(0.1, 0.1), (5.0, 0.1)])
        self.assertIs(g["3D"][(5.0, 0.1)][0], False)
        self.assertEqual(list(g["2D"]), [(0.1, 0.05)])

    def test_contour_grid(self):
        pts = A.parse_points([point("K", 1e-3, 3.0, "7.5 mm", 0.04), point("K", 1e-3, 3.0, "15 mm", 0.045),
                              point("K", 5e-4, 3.0, "15 mm", 0.008),
                              # one contour only: no contour study, left out
                              point("Kc", 2e-3, 3.0, "40 mm", 0.04)])
        g = S.contour_grid(pts)
        self.assertEqual(list(g), [("K", "PD 2D", 3.0)])
        # 2r/δ = 7.5 / 3 and 15 / 3 at dx = 1 mm; 15 / 1.5 at 0.5 mm.
        self.assertEqual(g[("K", "PD 2D", 3.0)], {(2.5, 1.0): 0.04, (5.0, 1.0): 0.045, (10.0, 0.5): 0.008})
        self.assertEqual(S.contour_m_grid(pts), {})  # one m only

    def test_contour_grid_keeps_variants_apart(self):
        # The same (2r/δ, Δx) cell in two variants (say, linear kinematics) must not overwrite
        # each other: each variant is its own panel.
        lin = [dict(point("K", dx, 3.0, side, e), family=f"PD 2D, linear, 2r = {side}")
               for dx, side, e in ((1e-3, "7.5 mm", 0.03), (5e-4, "15 mm", 0.007))]
        pts = A.parse_points([point("K", 1e-3, 3.0, "7.5 mm", 0.04), point("K", 5e-4, 3.0, "15 mm", 0.008)] + lin)
        g = S.contour_grid(pts)
        self.assertEqual(sorted(g), [("K", "PD 2D", 3.0), ("K", "PD 2D, linear", 3.0)])
        self.assertEqual(g[("K", "PD 2D, linear", 3.0)], {(2.5, 1.0): 0.03, (10.0, 0.5): 0.007})

    def test_contour_m_grid(self):
        # A contour study over m at one Δx: 2r/δ = 2 and 4 at m = 2 and 3 (δ = 2, 3 mm).
        pts = A.parse_points([dict(point("K", 1e-3, m, f"{q * m:g} mm", e), family=f"PD 2D, Δx = 1 mm, 2r/δ = {q}")
                              for m, q, e in ((2.0, 2, 0.03), (2.0, 4, 0.01), (3.0, 2, 0.02), (3.0, 4, 0.005))])
        self.assertEqual(S.contour_variant("PD 2D, Δx = 1 mm, 2r/δ = 4"), "PD 2D, Δx = 1 mm")
        g = S.contour_m_grid(pts)
        self.assertEqual(list(g), [("K", "PD 2D, Δx = 1 mm", 1.0)])
        self.assertEqual(g[("K", "PD 2D, Δx = 1 mm", 1.0)],
                         {(2.0, 2.0): 0.03, (4.0, 2.0): 0.01, (2.0, 3.0): 0.02, (4.0, 3.0): 0.005})
        self.assertEqual(S.contour_grid(pts), {})  # one Δx only
        plot = S.contour_m_map(g)
        try:
            a = plot.fig.axes[0]
            self.assertEqual([t.get_text() for t in a.get_yticklabels()], ["2", "3"])
            self.assertIn("0.5 %", [t.get_text() for t in a.texts])
        finally:
            P.close(plot.fig)

    def test_error_colour(self):
        self.assertEqual(S.error_colour(0.008), S.WORKS)
        self.assertEqual(S.error_colour(-0.01), S.WORKS)
        self.assertEqual(S.error_colour(0.03), "#ffb300")
        self.assertEqual(S.error_colour(0.051), S.FAILS)
        self.assertEqual(S.error_colour(None), S.UNKNOWN)

    def test_kw_map_cells(self):
        plot = S.kw_map(S.kw_grid([KW_TABLE]))
        try:
            a2d, a3d = plot.fig.axes[:2]
            self.assertEqual([t.get_text() for t in a2d.get_xticklabels()], ["1", "0.75", "0.5"])  # Δx falling
            self.assertEqual([t.get_text() for t in a2d.get_yticklabels()], ["3", "4", "6"])
            colours = sorted(P.matplotlib.colors.to_hex(p.get_facecolor()) for p in a2d.patches)
            self.assertEqual(colours, sorted([S.FAILS, S.FAILS, S.WORKS]))
            texts = [t.get_text() for t in a2d.texts]
            self.assertIn("23.2 µs\n50.4°\nK_II 4.5 %\nsecond front", texts)
            self.assertIn("every path check of the case passes", plot.caption)
        finally:
            P.close(plot.fig)


if __name__ == "__main__":
    unittest.main()
