#!/usr/bin/python3
"""The report as a person sees it: headless Chromium (Debian's `chromium`, installed by ci/setup)
opens index.html, takes a screenshot of the page, and reports every <img> that did not load or
decode; each figure PNG must decode and show more than a blank canvas. The report is built from
the example campaign of test_report.py plus the hand-made accuracy_cost of test_accuracy_cost.py
(synthetic numbers: they test the page, not the solver). Also checked: a figure with an empty
panel is refused by the core and listed as a figure that could not be drawn.

    /usr/bin/python3 reports/tests/test_browser.py
    /usr/bin/python3 reports/tests/test_browser.py --look REPORT_DIR [SCREENSHOT.png]

The second form runs the same checks on a report that exists (a campaign's) and exits 1 if any
fails.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))

import numpy as np  # noqa: E402
from matplotlib import image as mpimg  # noqa: E402

from test_accuracy_cost import SUMMARY as ACCURACY_SUMMARY  # noqa: E402
from test_report import build_campaign, run_report  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--allow-file-access-from-files",
         "--disable-dev-shm-usage", "--no-first-run", "--user-data-dir={profile}"]

# Appended to a copy of index.html (never to the report itself, which has no script): makes every
# image load eagerly, waits for each to load or fail, then writes what it found into the page,
# which --dump-dom prints.
PROBE = """<script>
(function () {
  const imgs = Array.from(document.images);
  imgs.forEach(i => { i.loading = "eager"; const s = i.getAttribute("src"); i.src = ""; i.setAttribute("src", s); });
  Promise.all(imgs.map(i => i.decode().then(() => null, () => i.getAttribute("src")))).then(failed => {
    const bad = failed.filter(x => x).concat(imgs.filter(i => i.naturalWidth === 0).map(i => i.getAttribute("src")));
    const out = {images: imgs.length,
                 broken: Array.from(new Set(bad)),
                 sizes: imgs.map(i => [i.getAttribute("src"), i.naturalWidth, i.naturalHeight]),
                 body: document.body.clientWidth,
                 tables: Array.from(document.querySelectorAll("table")).map(t => t.offsetWidth)};
    const pre = document.createElement("pre");
    pre.id = "probe-result";
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  });
})();
</script>"""


def chromium(args, profile, timeout=180):
    cmd = [CHROMIUM] + [f.format(profile=profile) for f in FLAGS] + args
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def probe(page_dir, profile):
    """The probe's JSON for index.html in page_dir (a copy with the probe appended)."""
    with open(os.path.join(page_dir, "index.html"), encoding="utf-8") as f:
        text = f.read()
    probe_page = os.path.join(page_dir, "probe.html")
    with open(probe_page, "w", encoding="utf-8") as f:
        f.write(text.replace("</body>", PROBE + "</body>"))
    r = chromium(["--window-size=1400,1000", "--virtual-time-budget=30000", "--dump-dom", "file://" + probe_page],
                 profile)
    m = re.search(r'<pre id="probe-result">(.*?)</pre>', r.stdout, re.S)
    if not m:
        raise AssertionError(f"no probe result from chromium (rc {r.returncode}): {r.stderr[-2000:]}")
    import html

    return json.loads(html.unescape(m.group(1)))


def not_blank(png_path):
    """Whether a PNG decodes and shows something: its pixels are not all one colour, and at least
    1 % of them differ from the most common (the background)."""
    a = mpimg.imread(png_path)
    rgb = np.round(a[..., :3] * 255).astype(int) if a.dtype != np.uint8 else a[..., :3].astype(int)
    flat = rgb.reshape(-1, 3)
    keys = flat[:, 0] * 65536 + flat[:, 1] * 256 + flat[:, 2]
    _, counts = np.unique(keys, return_counts=True)
    return len(counts) > 1 and 1 - counts.max() / keys.size > 0.01


class Browser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if CHROMIUM is None:
            raise AssertionError("chromium not found: ci/setup installs Debian's chromium")
        cls.tmp = tempfile.mkdtemp()
        camp = build_campaign(cls.tmp)
        acc = os.path.join(cls.tmp, "accuracy")
        os.makedirs(acc)
        with open(os.path.join(acc, "summary.json"), "w", encoding="utf-8") as f:
            json.dump(ACCURACY_SUMMARY, f, ensure_ascii=False)
        cls.out = os.path.join(cls.tmp, "report")
        cls.rc, cls.log = run_report([camp, acc, "--out", cls.out, "--check", "--quiet"])
        with open(os.path.join(cls.out, "index.html"), encoding="utf-8") as f:
            cls.html = f.read()
        cls.profile = os.path.join(cls.tmp, "profile")
        cls.page = os.path.join(cls.tmp, "page")
        shutil.copytree(cls.out, cls.page)
        cls.result = probe(cls.page, cls.profile)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_report_checks(self):
        self.assertEqual(self.rc, 0, self.log)

    def test_every_image_loads(self):
        srcs = re.findall(r'<img src="([^"]+)"', self.html)
        self.assertGreater(len(srcs), 10)
        self.assertEqual(self.result["images"], len(srcs))
        self.assertEqual(self.result["broken"], [])
        for src, w, h in self.result["sizes"]:
            self.assertGreater(w * h, 100 * 100, src)

    def test_tables_fit_the_page(self):
        # Every table is read without scrolling sideways at 1400 px: the notes under a value and
        # long names (check ids, run directories) wrap inside their cells.
        self.assertGreater(len(self.result["tables"]), 3)
        for w in self.result["tables"]:
            self.assertLessEqual(w, self.result["body"])

    def test_every_figure_shows_something(self):
        pngs = sorted(set(re.findall(r'href="(figures/[^"]+\.png)"', self.html)))
        self.assertTrue(any("accuracy_vs_wall_time" in p for p in pngs))
        self.assertTrue(any("accuracy_vs_size" in p for p in pngs))
        for p in pngs:
            self.assertTrue(not_blank(os.path.join(self.out, p)), p)

    def test_screenshot(self):
        shot = os.path.join(self.tmp, "screenshot.png")
        r = chromium(["--window-size=1400,4000", f"--screenshot={shot}", "--virtual-time-budget=20000",
                      "file://" + os.path.join(self.page, "index.html")], self.profile)
        self.assertTrue(os.path.exists(shot), r.stderr[-2000:])
        a = mpimg.imread(shot)
        self.assertEqual(a.shape[:2], (4000, 1400))
        self.assertTrue(not_blank(shot))
        keep = os.environ.get("PERISIF_SCREENSHOT")
        if keep:  # where a person wants to look at it
            shutil.copy(shot, keep)

    def test_a_broken_image_is_found(self):
        # The probe itself: a page whose figure file is gone must report it.
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(self.out, broken)
        first = re.findall(r'<img src="([^"]+)"', self.html)[0]
        os.remove(os.path.join(broken, first))
        res = probe(broken, self.profile)
        self.assertIn(first, res["broken"])


class EmptyAxes(unittest.TestCase):
    def test_empty_panel_is_refused(self):
        from perisif_report import plotting as P
        from perisif_report.build import empty_axes

        fig, ax = P.figure(1, 2)
        ax[0][0].plot([1, 2], [3, 4])
        ax[0][1].set_title("nothing here")
        self.assertEqual(empty_axes(fig), ["panel 2 (nothing here)"])
        ax[0][1].plot([1, 2], [float("nan")] * 2)
        self.assertEqual(empty_axes(fig), ["panel 2 (nothing here)"])  # NaN only: still empty
        ax[0][1].text(0.5, 0.5, "no finite values")
        self.assertEqual(empty_axes(fig), [])
        P.close(fig)


def look_at(report_dir, screenshot=None):
    """The same checks on a report that exists (a campaign's): every image loads, every table
    fits 1400 px, every figure PNG shows something; optionally a screenshot. Returns the problems
    found (empty: none)."""
    tmp = tempfile.mkdtemp()
    try:
        page = os.path.join(tmp, "page")
        shutil.copytree(report_dir, page)
        res = probe(page, os.path.join(tmp, "profile"))
        with open(os.path.join(report_dir, "index.html"), encoding="utf-8") as f:
            text = f.read()
        problems = [f"broken image {b}" for b in res["broken"]]
        problems += [f"a table {w} px wide on a {res['body']} px page" for w in res["tables"] if w > res["body"]]
        pngs = sorted(set(re.findall(r'href="(figures/[^"]+\.png)"', text)))
        problems += [f"blank figure {p}" for p in pngs if not not_blank(os.path.join(report_dir, p))]
        print(f"{report_dir}: {res['images']} images, {len(res['tables'])} tables, {len(pngs)} figure PNGs; "
              f"{len(problems)} problems")
        if screenshot:
            chromium(["--window-size=1400,4000", f"--screenshot={os.path.abspath(screenshot)}",
                      "--virtual-time-budget=20000", "file://" + os.path.join(page, "index.html")],
                     os.path.join(tmp, "profile"))
        return problems
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    # test_browser.py --look REPORT_DIR [SCREENSHOT.png]: the checks on an existing report.
    if len(sys.argv) >= 3 and sys.argv[1] == "--look":
        found = look_at(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
        for p in found:
            print("  " + p)
        sys.exit(1 if found else 0)
    unittest.main()
