"""Campaign figures: accuracy against cost, for each case."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Optional

from .. import plotting as P
from ..inputs import fmt_length
from ..registry import Plot, campaign_figure
from ..render import rel_dev


@dataclass
class Point:
    name: str
    method: str
    m: Optional[float]
    dx: Optional[float]
    label: str
    wall: Optional[float]
    size: Optional[float]
    error: float
    how: str  # where the error comes from


def _derived_error(ctx, entry):
    """The worst relative deviation among the run's checks of kind "relative" (used when the
    summary gives no numeric error for the run)."""
    worst, names = None, []
    for c in ctx.inputs.campaigns:
        for ch in c.checks:
            if not ch.get("run_dir"):
                continue
            if os.path.realpath(os.path.join(c.path, str(ch["run_dir"]))) != os.path.realpath(entry.dir):
                continue
            if str(ch.get("tolerance_kind", "relative")).lower() != "relative":
                continue
            d = rel_dev(ch.get("value"), ch.get("reference"))
            if d is None:
                continue
            names.append(str(ch.get("name")))
            if worst is None or abs(d) > abs(worst):
                worst = d
    return worst, names


def _fem_levels(ctx, entry):
    """One point per mesh of a FEM run directory, its error against the run's finest mesh."""
    run = ctx.inputs.run_at(entry.dir)
    if run is None or not run.result:
        return []
    out = []
    if run.kind == "fem_static":
        lv = run.result.get("levels") or []
        if len(lv) < 2:
            return []
        ref = lv[-1].get("F")
        for l in lv[:-1]:
            d = rel_dev(l.get("F"), ref)
            if d is not None and d != 0:
                out.append(Point(entry.name, "fem", None, None, f"L{l.get('level')}", l.get("seconds"), l.get("n_dofs"),
                                 d, "F against the finest level"))
    elif run.kind == "fem_dynamic":
        conv = run.result.get("convergence") or []
        fin = (run.result.get("final") or {}).get("label")
        ref = next((c for c in conv if c.get("label") == fin), None)
        if ref is None or not ref.get("K_II"):
            return []
        for c in conv:
            if c is ref or (c.get("dt") != ref.get("dt") and c.get("h") == ref.get("h")):
                continue  # the reference itself, and its Δt/2 rerun (a time-step, not a mesh, error)
            d = rel_dev((c.get("K_II") or [None])[0], ref["K_II"][0])
            if d is not None and d != 0:
                out.append(Point(entry.name, "fem", None, None, str(c.get("label")), c.get("seconds"), c.get("n_dofs"),
                                 d, "K_II at the first report time against the finest mesh"))
    return out


def accuracy_points(ctx, entries):
    pts, notes = [], []
    for e in entries:
        if e.error is not None:
            pts.append(Point(e.name, e.method, e.m, e.dx, str(e.level) if e.level is not None else e.name,
                             e.wall_time_s, e.size, e.error, "summary.json"))
        elif e.method == "fem":
            lv = _fem_levels(ctx, e)
            pts += lv
            if lv:
                notes.append(f"deal.II {e.name}: {lv[0].how}")
        else:
            d, names = _derived_error(ctx, e)
            if d is not None:
                pts.append(Point(e.name, e.method, e.m, e.dx, e.name, e.wall_time_s, e.size, d, "checks"))
                notes.append(f"{e.name}: worst relative deviation of its checks ({'; '.join(names)})")
    return pts, notes


@campaign_figure("accuracy_cost", when=lambda case, entries: True, order=10)
def accuracy_cost(ctx, case, entries):
    pts, how = accuracy_points(ctx, entries)
    if not pts:
        return None
    fig, ax = P.figure(1, 2, w=10.5, h=4.2)
    a1, a2 = ax[0]
    ms = sorted({p.m for p in pts if p.method == "pd" and p.m is not None})
    mark = {m: P.MARKERS[i % len(P.MARKERS)] for i, m in enumerate(ms)}
    for a, attr, xlabel in ((a1, "wall", "wall time (s)"), (a2, "size", "size (particles or dofs)")):
        # PD: one series per m, joined in order of cost.
        for m in ms + [None]:
            series = sorted([p for p in pts if p.method == "pd" and p.m == m and getattr(p, attr)],
                            key=lambda p: getattr(p, attr))
            if not series:
                continue
            xs = [getattr(p, attr) for p in series]
            ys = [abs(p.error) for p in series]
            a.loglog(xs, ys, marker=mark.get(m, "o"), ls="-", lw=1, color="#1f77b4" if m is None else None,
                     label=f"PD m = {m:g}" if m is not None else "PD")
            for p, xv, yv in zip(series, xs, ys):
                if p.dx is not None:
                    a.annotate(f"Δx={fmt_length(p.dx)}", (xv, yv), textcoords="offset points", xytext=(4, 3), fontsize=6.5)
        fem = sorted([p for p in pts if p.method == "fem" and getattr(p, attr)], key=lambda p: getattr(p, attr))
        if fem:
            xs = [getattr(p, attr) for p in fem]
            ys = [abs(p.error) for p in fem]
            a.loglog(xs, ys, marker="D", ls="--", lw=1, color=P.FEM_COLOR, label="deal.II (by mesh level)")
            for p, xv, yv in zip(fem, xs, ys):
                a.annotate(p.label, (xv, yv), textcoords="offset points", xytext=(4, -9), fontsize=6.5)
        P.tidy_log(a)
        a.set_xlabel(xlabel)
        a.set_ylabel("|relative error| against the reference")
        a.legend(loc="best")
    a1.set_title("accuracy against wall time")
    a2.set_title("accuracy against size")
    fig.tight_layout()
    drawn = {p.name for p in pts}
    skipped = [e.name for e in entries if e.name not in drawn]
    threads = sorted({str(e.threads) for e in entries if e.threads is not None and e.name in drawn})
    refs = sorted({str(ch.get("reference_source")) for ch in ctx.checks_of_case(case) if ch.get("reference_source")})
    cap = (f"Relative error of each run of {case} against its reference, against wall time (left, threads: "
           f"{', '.join(threads) or '?'}) and size (right). PD markers by m, labels Δx; deal.II points labelled by "
           f"mesh level.")
    if how:
        cap += " Errors not given in summary.json runs[].error: " + "; ".join(how) + "."
    if skipped:
        cap += f" Runs without an error, not drawn: {', '.join(skipped)}."
    return Plot(fig, f"Accuracy against cost: {case}", cap, [f"reference: {r}" for r in refs])
