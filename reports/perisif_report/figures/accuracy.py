"""Accuracy against cost per headline quantity, from summary.json "accuracy_cost": |relative
error| against wall time, PD families and deal.II levels, with the 1 % and 5 % lines and the
reference's own error."""
from __future__ import annotations

from .. import plotting as P
from ..accuracy import THRESHOLDS, family_orders
from ..inputs import fmt_length
from ..registry import Plot, quantity_figure

THRESHOLD_STYLE = {0.01: dict(color="#2ca02c", ls="-", lw=0.9), 0.05: dict(color="#ff7f0e", ls="-", lw=0.9)}


def _label(family, prefix):
    """The family's name, with the method in front unless the name already starts with it."""
    return family if family.lower().startswith(prefix.lower()) else f"{prefix} {family}"


def _families(points, method):
    fams: dict = {}
    for p in points:
        if p.method == method and p.drawn:
            fams.setdefault(p.family, []).append(p)
    return {f: sorted(ps, key=lambda p: (p.wall_time_s, p.run)) for f, ps in fams.items()}


@quantity_figure("accuracy_vs_wall_time", when=lambda quantity, points: any(p.drawn for p in points), order=10)
def accuracy_vs_wall_time(ctx, quantity, points):
    fig, ax = P.figure(1, 1, w=7.6, h=4.8)
    a = ax[0][0]
    for i, (fam, ps) in enumerate(_families(points, "pd").items()):
        xs = [p.wall_time_s for p in ps]
        ys = [abs(p.error) for p in ps]
        a.loglog(xs, ys, marker=P.MARKERS[i % len(P.MARKERS)], ls="-", lw=1, label=_label(fam, "PD"))
        for p, x, y in zip(ps, xs, ys):
            if p.dx is not None:
                a.annotate(f"Δx={fmt_length(p.dx)}", (x, y), textcoords="offset points", xytext=(4, 3), fontsize=6.5)
    fem_markers = ["D", "s", "^", "v"]
    for i, (fam, ps) in enumerate(_families(points, "fem").items()):
        xs = [p.wall_time_s for p in ps]
        ys = [abs(p.error) for p in ps]
        a.loglog(xs, ys, marker=fem_markers[i % len(fem_markers)], ls="--", lw=1, color=P.FEM_COLOR,
                 label=_label(fam, "deal.II"))
        for p, x, y in zip(ps, xs, ys):
            a.annotate(p.level or p.run, (x, y), textcoords="offset points", xytext=(4, -9), fontsize=6.5)
    for t in THRESHOLDS:
        a.axhline(t, label=f"{t * 100:g} %", **THRESHOLD_STYLE[t])
    ref_errors = []
    for p in points:
        if p.reference_error is not None and p.reference_error > 0 and p.reference_error not in ref_errors:
            ref_errors.append(p.reference_error)
    for r in ref_errors:
        a.axhline(r, color=P.REF_COLOR, ls="--", lw=1.1, label=f"reference's own error {r:.2g}")
    # Room above the 5 % line and below the lowest point or line, so that none sits on the frame.
    ys = [abs(p.error) for p in points if p.drawn] + list(THRESHOLDS) + ref_errors
    a.set_ylim(min(ys) / 2, max(ys) * 2)
    P.tidy_log(a)
    a.set_xlabel("wall time (s)")
    a.set_ylabel("|relative error| against the reference")
    a.set_title(quantity, fontsize=9)
    a.legend(loc="best")
    fig.tight_layout()

    sources = []
    for p in points:
        if p.reference_source and p.reference_source not in sources:
            sources.append(p.reference_source)
    threads = sorted({str(p.threads) for p in points if p.drawn and p.threads is not None})
    cap = (f"|Relative error| of {quantity} against its reference, against wall time (threads: "
           f"{', '.join(threads) or '?'}). Each PD family is joined in order of wall time, its points labelled "
           f"with Δx; deal.II points are labelled by mesh level. Solid lines: 1 % and 5 %. Dashed: the "
           f"reference's own error (its finest level against the one before), below which a PD error is not "
           f"resolved.")
    if not ref_errors:
        cap += " The reference gives no error of its own (none drawn)."
    orders = family_orders(points)
    for o in orders:
        parts = []
        if o.vs_wall is not None:
            parts.append(f"{o.vs_wall:.3f} against wall time")
        if o.vs_dx is not None:
            parts.append(f"{o.vs_dx:.3f} against Δx")
        if parts:
            cap += f" Observed order of PD {o.family}: {', '.join(parts)}."
    skipped = [f"{p.run}{' ' + p.level if p.level else ''} ({p.why_not_drawn()})" for p in points if not p.drawn]
    if skipped:
        cap += f" Not drawn: {', '.join(skipped)}."
    return Plot(fig, quantity, cap, [f"reference: {s}" for s in sources])
