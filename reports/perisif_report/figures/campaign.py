"""Campaign figures: accuracy against cost, for each case."""
from __future__ import annotations


from .. import plotting as P
from ..inputs import fmt_length
from ..registry import Plot, campaign_figure


def _with_error(entries):
    return [e for e in entries if e.error is not None]


@campaign_figure("accuracy_cost", when=lambda case, entries: len(_with_error(entries)) > 0, order=10)
def accuracy_cost(ctx, case, entries):
    pts = _with_error(entries)
    fig, ax = P.figure(1, 2, w=10.5, h=4.2)
    a1, a2 = ax[0]
    ms = sorted({e.m for e in pts if e.method == "pd" and e.m is not None})
    mark = {m: P.MARKERS[i % len(P.MARKERS)] for i, m in enumerate(ms)}
    for a, attr, xlabel in ((a1, "wall_time_s", "wall time (s)"), (a2, "size", "size (particles or dofs)")):
        # PD: one series per m, joined in order of cost.
        for m in ms + [None]:
            series = sorted([e for e in pts if e.method == "pd" and e.m == m and getattr(e, attr)],
                            key=lambda e: getattr(e, attr))
            if not series:
                continue
            xs = [getattr(e, attr) for e in series]
            ys = [abs(e.error) for e in series]
            a.loglog(xs, ys, marker=mark.get(m, "o"), ls="-", lw=1, color="#1f77b4" if m is None else None,
                     label=f"PD m = {m:g}" if m is not None else "PD")
            for e, xv, yv in zip(series, xs, ys):
                if e.dx is not None:
                    a.annotate(f"Δx={fmt_length(e.dx)}", (xv, yv), textcoords="offset points", xytext=(4, 3), fontsize=6.5)
        fem = sorted([e for e in pts if e.method == "fem" and getattr(e, attr)], key=lambda e: getattr(e, attr))
        if fem:
            xs = [getattr(e, attr) for e in fem]
            ys = [abs(e.error) for e in fem]
            a.loglog(xs, ys, marker="D", ls="--", lw=1, color=P.FEM_COLOR, label="deal.II (by mesh level)")
            for e, xv, yv in zip(fem, xs, ys):
                lab = e.level if e.level is not None else e.name
                a.annotate(f"{lab}", (xv, yv), textcoords="offset points", xytext=(4, -9), fontsize=6.5)
        P.tidy_log(a)
        a.set_xlabel(xlabel)
        a.set_ylabel("|relative error| against the reference")
        a.legend(loc="best")
    skipped = [e.name for e in entries if e.error is None]
    a1.set_title("accuracy against wall time")
    a2.set_title("accuracy against size")
    fig.tight_layout()
    threads = sorted({str(e.threads) for e in pts if e.threads is not None})
    refs = sorted({str(ch.get("reference_source")) for ch in ctx.checks_of_case(case) if ch.get("reference_source")})
    cap = (f"Relative error of each run of {case} against its reference (summary.json runs[].error), "
           f"against wall time (left, threads: {', '.join(threads) or '?'}) and size (right). PD markers by m, "
           f"labels Δx; deal.II points labelled by mesh level.")
    if skipped:
        cap += f" Runs without an error value, not drawn: {', '.join(skipped)}."
    return Plot(fig, f"Accuracy against cost: {case}", cap, [f"reference: {r}" for r in refs])
