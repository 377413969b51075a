"""Accuracy against cost per headline quantity, from summary.json "accuracy_cost": |relative
error| against wall time (accuracy_vs_wall_time), and against particles or dofs and bonds × steps
(accuracy_vs_size). PD families and deal.II levels are joined in order of cost, each point
labelled, with the Pareto front, each family's fitted slope, the 1 % and 5 % lines, and the
reference's own error drawn as a band below which a PD error is not resolved."""
from __future__ import annotations

from .. import plotting as P
from ..accuracy import COST_AXES, OFF_SCALE, THRESHOLDS, cost, family_orders, pareto_front, slope_against
from ..inputs import fmt_length
from ..registry import Plot, quantity_figure

THRESHOLD_STYLE = {0.01: dict(color="#2ca02c", ls="-", lw=0.9), 0.05: dict(color="#ff7f0e", ls="-", lw=0.9)}
FEM_MARKERS = ["D", "s", "^", "v"]
AXIS_LABEL = dict(COST_AXES)


def _label(family, prefix):
    """The family's name, with the method in front unless the name already starts with it."""
    return family if family.lower().startswith(prefix.lower()) else f"{prefix} {family}"


def _families(points, method, axis):
    fams: dict = {}
    for p in points:
        if p.method == method and p.drawn and cost(p, axis) is not None:
            fams.setdefault(p.family, []).append(p)
    return {f: sorted(ps, key=lambda p: (cost(p, axis), p.run)) for f, ps in fams.items()}


def _point_label(p, mixed_m):
    if p.method == "fem":
        return p.level or p.run
    text = f"Δx={fmt_length(p.dx)}" if p.dx is not None else p.run
    if mixed_m and p.m is not None:
        text += f", m={p.m:g}"
    return text


def _reference_errors(points):
    out = []
    for p in points:
        if p.reference_error is not None and p.reference_error > 0 and p.reference_error not in out:
            out.append(p.reference_error)
    return out


def draw_panel(a, points, axis):
    """One log-log panel of |error| against the cost `axis`; returns {family label: slope}."""
    slopes = {}
    for method, prefix in (("pd", "PD"), ("fem", "deal.II")):
        for i, (fam, ps) in enumerate(_families(points, method, axis).items()):
            xs = [cost(p, axis) for p in ps]
            ys = [min(abs(p.error), OFF_SCALE) for p in ps]
            s = slope_against(ps, axis)
            label = _label(fam, prefix)
            slopes[label] = s
            legend = label + (f" (slope {s:.2f})" if s is not None else "")
            if method == "pd":
                a.loglog(xs, ys, marker=P.MARKERS[i % len(P.MARKERS)], ls="-", lw=1, label=legend, gid=label)
            else:
                a.loglog(xs, ys, marker=FEM_MARKERS[i % len(FEM_MARKERS)], ls="--", lw=1, color=P.FEM_COLOR,
                         label=legend, gid=label)
            mixed_m = len({p.m for p in ps}) > 1
            for p, x, y in zip(ps, xs, ys):
                text = _point_label(p, mixed_m)
                if abs(p.error) > OFF_SCALE:
                    text += f" (off scale: {abs(p.error) * 100:.2g} %)"
                a.annotate(text, (x, y), textcoords="offset points",
                           xytext=(4, 3) if method == "pd" else (4, -9), fontsize=6.5)
    front = pareto_front(points, axis)
    if len(front) > 1:
        a.step([cost(p, axis) for p in front], [min(abs(p.error), OFF_SCALE) for p in front], where="post", color="#999999",
               lw=4, alpha=0.35, zorder=0, label="Pareto front", gid="Pareto front")
    for t in THRESHOLDS:
        a.axhline(t, label=f"{t * 100:g} %", **THRESHOLD_STYLE[t])
    ref_errors = _reference_errors(points)
    ys = [min(abs(p.error), OFF_SCALE) for p in points if p.drawn] + list(THRESHOLDS) + ref_errors
    lo, hi = min(ys) / 3, max(ys) * 2
    for r in ref_errors:
        a.axhline(r, color=P.REF_COLOR, ls="--", lw=1.1, label=f"reference's own error {r:.2g}")
        a.axhspan(lo, r, color=P.REF_COLOR, alpha=0.12, lw=0, gid="unresolved band")
    for p in points:
        x = cost(p, axis)
        if p.is_reference and x is not None:
            a.axvline(x, color=P.FEM_COLOR, ls=":", lw=1.0, label=f"cost of the reference ({p.level or p.run})")
    a.set_ylim(lo, hi)
    P.tidy_log(a)
    a.set_xlabel(AXIS_LABEL[axis])
    a.set_ylabel("|relative error| against the reference")
    return slopes


def _sources(points):
    out = []
    for p in points:
        if p.reference_source and p.reference_source not in out:
            out.append(p.reference_source)
    return out


def _skipped(points):
    return [f"{p.run}{' ' + p.level if p.level else ''} ({p.why_not_drawn()})" for p in points if not p.drawn]


COMMON = ("Each family (one variant held, the resolution varied) is joined in order of cost and its points "
          "are labelled; the legend gives its fitted slope d ln|error| / d ln(cost) (least squares, two "
          "points or more). Grey steps: the Pareto front, the least error any variant reaches for the cost. "
          "Solid lines: 1 % and 5 %. Dashed line and shaded band: the reference's own error (its finest level "
          "against the one before), below which a PD error is not resolved. Dotted vertical: the cost of the "
          "reference itself. An |error| above 1000 % is drawn at 1000 % and labelled off scale.")


def _drawable(quantity, points):
    return any(p.drawn for p in points)


LEGEND_ROW_INCHES = 0.14


def _legend_rows(points, ncol):
    """The number of legend rows the families and the fixed lines need (an upper bound)."""
    families = {(p.method, p.family) for p in points if p.drawn}
    fixed = 2 + 1 + len(_reference_errors(points)) + sum(1 for p in points if p.is_reference)
    return -(-(len(families) + fixed) // ncol)


def _legend_below(fig, axes, ncol, fontsize):
    """Each panel's legend below it, so that it hides no point (a panel's slopes are its own).
    The figure's height was made for the rows (_legend_rows)."""
    for a in axes:
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=ncol, fontsize=fontsize,
                     frameon=False)
    fig.tight_layout()


@quantity_figure("accuracy_vs_wall_time", when=_drawable, order=10)
def accuracy_vs_wall_time(ctx, quantity, points):
    fig, ax = P.figure(1, 1, w=9.0, h=4.6 + _legend_rows(points, 2) * LEGEND_ROW_INCHES)
    a = ax[0][0]
    draw_panel(a, points, "wall")
    a.set_title(quantity, fontsize=9)
    _legend_below(fig, [a], 2, 6.5)
    threads = sorted({str(p.threads) for p in points if p.drawn and p.threads is not None})
    cap = (f"|Relative error| of {quantity} against its reference, against wall time (threads: "
           f"{', '.join(threads) or '?'}). " + COMMON)
    if not _reference_errors(points):
        cap += " The reference gives no error of its own (no band)."
    for o in family_orders(points):
        parts = []
        if o.vs_wall is not None:
            parts.append(f"{o.vs_wall:.3f} against wall time")
        if o.vs_dx is not None:
            parts.append(f"{o.vs_dx:.3f} against Δx")
        if parts:
            cap += f" Observed order of PD {o.family}: {', '.join(parts)}."
    if _skipped(points):
        cap += f" Not drawn: {', '.join(_skipped(points))}."
    return Plot(fig, quantity, cap, [f"reference: {s}" for s in _sources(points)])


def _has_size(quantity, points):
    return any(p.drawn and cost(p, "size") is not None for p in points)


@quantity_figure("accuracy_vs_size", when=_has_size, order=11)
def accuracy_vs_size(ctx, quantity, points):
    fig, ax = P.figure(1, 2, w=12.5, h=4.4 + _legend_rows(points, 2) * LEGEND_ROW_INCHES)
    notes = []
    for a, axis in zip(ax[0], ("size", "work")):
        if any(p.drawn and cost(p, axis) is not None for p in points):
            draw_panel(a, points, axis)
        else:
            a.text(0.5, 0.5, f"no point has {AXIS_LABEL[axis]}", transform=a.transAxes, ha="center", va="center",
                   fontsize=8, color="#777777")
            a.set_xlabel(AXIS_LABEL[axis])
            notes.append(f"no point has {AXIS_LABEL[axis]}")
    fig.suptitle(quantity, fontsize=9)
    _legend_below(fig, list(ax[0]), 2, 6)
    cap = (f"|Relative error| of {quantity} against its reference, against the problem size (left: particles "
           f"for PD, dofs for deal.II) and the PD work (right: bonds × time or load steps; deal.II levels have "
           f"no bonds and are left out there). " + COMMON)
    if _skipped(points):
        cap += f" Not drawn: {', '.join(_skipped(points))}."
    return Plot(fig, f"{quantity}: against size and work", cap, [f"reference: {s}" for s in _sources(points)], notes)
