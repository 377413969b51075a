"""Command line: perisif_report.py --out REPORT_DIR RUN_DIR_OR_CAMPAIGN_DIR... [--check]

Exit status: 0 report written (and, with --check, every file it references exists); 1 --check
found a referenced file missing or a figure that could not be drawn; 2 bad arguments or an
input that is neither a run directory nor a campaign.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import time
from html.parser import HTMLParser
from urllib.parse import unquote, urlparse

from .inputs import InputError, gather

# The plotting side (matplotlib) is imported only once the inputs are known to be good.


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v:
                self.refs.append(v)


def local_targets(refs):
    out = []
    for r in refs:
        u = urlparse(r)
        if u.scheme or u.netloc or r.startswith("#") or not u.path:
            continue
        out.append(unquote(u.path))
    return out


def referenced_missing(out_dir: str) -> list[str]:
    """Every local file or folder index.html and summary.md point at that does not exist; and any
    external (network) resource, which a self-contained report must not need."""
    missing = []
    p = _Refs()
    with open(os.path.join(out_dir, "index.html"), encoding="utf-8") as f:
        p.feed(f.read())
    for r in p.refs:
        u = urlparse(r)
        if u.scheme in ("http", "https") or r.startswith("//"):
            missing.append(f"index.html refers to a network resource {r} (the report must be self-contained)")
    md_refs = []
    with open(os.path.join(out_dir, "summary.md"), encoding="utf-8") as f:
        md_refs = re.findall(r"\]\(([^)\s]+)\)", f.read())
    for src, refs in (("index.html", p.refs), ("summary.md", md_refs)):
        for t in sorted(set(local_targets(refs))):
            if not os.path.exists(os.path.join(out_dir, t)):
                missing.append(f"{src} refers to {t}, which does not exist")
    return missing


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="perisif_report.py",
        description="Write a self-contained HTML report (index.html, figures/*.png|svg) and summary.md "
                    "from PeriSIF run directories and campaign summaries.")
    ap.add_argument("inputs", nargs="*", metavar="RUN_DIR_OR_CAMPAIGN_DIR",
                    help="a run directory (result.json), a campaign directory (summary.json) or a summary.json")
    ap.add_argument("--out", help="report directory (created; existing figures are replaced)")
    ap.add_argument("--check", action="store_true",
                    help="after writing, exit 1 if any file the report refers to (figures, run directories, "
                         "the runs and figures named in summary.json) is missing or a figure failed")
    ap.add_argument("--figures", action="append", default=[], metavar="MODULE.py",
                    help="extra figure builders (a Python file using registry.run_figure/campaign_figure); "
                         "repeatable. Builders in perisif_report/figures/ are always loaded")
    ap.add_argument("--list-figures", action="store_true", help="print the registered figure builders and exit")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)

    from .registry import load_figure_module, registered

    for path in a.figures:
        try:
            load_figure_module(path)
        except Exception as e:  # a broken plug-in is bad input
            print(f"perisif_report.py: error: --figures {path}: {type(e).__name__}: {e}", file=sys.stderr)
            return 2
    if a.list_figures:
        for scope, items in registered().items():
            for key, case in items:
                print(f"{scope:9s} {case:24s} {key}")
        return 0
    if not a.out or not a.inputs:
        ap.print_usage(sys.stderr)
        print("perisif_report.py: error: --out and at least one input are required", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    try:
        inputs = gather(a.inputs)
    except InputError as e:
        print(f"perisif_report.py: error: {e}", file=sys.stderr)
        return 2
    from .build import Context
    from .render import build_model, write_html, write_markdown

    out = os.path.abspath(a.out)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    for f in os.listdir(os.path.join(out, "figures")):  # no stale figure of an earlier report survives
        if f.endswith((".png", ".svg")):
            os.remove(os.path.join(out, "figures", f))
    ctx = Context(inputs, out)
    ctx.build_all()
    from . import studies

    study_tables = studies.collect(inputs)
    # Maps over two parameters where the tables (or the accuracy points) allow them; a row of cells
    # per study for the others.
    study_maps = studies.draw_grid_maps(ctx, study_tables)
    study_maps += studies.draw_maps(ctx, [t for t in study_tables if not studies.in_grid_map(t)])
    from . import rate_study

    rate_study.draw(ctx, study_tables)  # the paper's Figs. 18-19 where the full campaign's tables are there
    model = build_model(inputs, ctx, out)
    model.studies, model.study_maps = study_tables, study_maps
    write_html(model)
    write_markdown(model)
    n_pass = sum(1 for c in model.checks if c.passed is True)
    if not a.quiet:
        print(f"perisif_report: {len(inputs.runs)} runs, {len(model.checks)} checks ({n_pass} pass), "
              f"{len(ctx.figures)} figures -> {os.path.join(out, 'index.html')} ({time.monotonic() - t0:.1f} s)")
    for e in ctx.errors:
        print(f"perisif_report: warning: {e}", file=sys.stderr)
    if a.check:
        problems = list(model.missing) + referenced_missing(out) + [f"figure failed: {e}" for e in ctx.errors]
        for p in problems:
            print(f"perisif_report: check: {p}", file=sys.stderr)
        if problems:
            return 1
        if not a.quiet:
            print("perisif_report: check: every referenced file exists")
    return 0
