"""Quasi-static runs: K_I against load per contour (with reference lines), FIRE per load step,
and (edge crack) the path independence of K_I/σ."""
from __future__ import annotations

import math

import numpy as np

from .. import plotting as P
from ..quantities import (contour_label, crack_length, initiation_index, load_axis, pressure_loaded, same_problem,
                          sigma_nominal)
from ..registry import Plot, run_figure


def _has_j(run):
    return run.kind == "pd" and run.quasi_static and run.history is not None and bool(run.history.contours())


def _fem_slopes(ctx, run):
    """K_I/σ of the deal.II runs of this case (finest level), as reference Lines."""
    from ..references import Line

    out = []
    for fem in ctx.inputs.runs_of_case(run.case, "fem_static"):
        # K/σ does not depend on σ: the geometry must match, the load magnitude need not.
        if not same_problem(run, fem, loads=False)[0]:
            continue
        fin = fem.result.get("final") or {}
        if fin.get("K_I_over_sigma") is None:
            continue
        out.append(Line(f"deal.II F = {fin.get('F', float('nan')):.4f} (level {fin.get('level')}, "
                        f"{int(fin.get('n_dofs', 0)):,} dofs)",
                        f"perisif_fem_edge_crack run {fem.name} (commit {fem.commit})",
                        "slope", float(fin["K_I_over_sigma"]), "K_I_vs_sigma", style="-"))
    return out


def _summary_slopes(ctx, run, a):
    """summary.json reference_lines given as F become slopes F sqrt(pi a)."""
    from ..references import Line

    out = []
    for l in ctx.refs(run).of("F"):
        if l.from_summary:
            out.append(Line(l.label, l.source, "slope", l.value * math.sqrt(math.pi * a), "K_I_vs_sigma", style="-"))
    return out


def slope_lines(ctx, run):
    a = crack_length(run)
    lines = list(ctx.refs(run).of("K_I_vs_sigma")) + _fem_slopes(ctx, run)
    if a:
        lines += _summary_slopes(ctx, run, a)
    return [l for l in lines if l.kind == "slope"]


@run_figure("k_vs_load", when=_has_j, order=10)
def k_vs_load(ctx, run):
    h = run.history
    x, xlabel, _ = load_axis(run)
    sigma = sigma_nominal(run)
    a = crack_length(run)
    # Right panel: the geometry factor F = K_I/(σ√(πa)) for a remote traction, K_I/p for a
    # crack-face pressure (F would mean nothing there).
    use_F = bool(sigma and a and not pressure_loaded(run))
    norm = math.sqrt(math.pi * a) if use_F else 1.0
    refs = ctx.refs(run)
    fig, ax = P.figure(1, 2, w=10.5, h=4.2)
    axk, axf = ax[0]
    for i in h.contours():
        k = P.masked(h.get(f"J/contour{i}/K_I"), h.get(f"J/contour{i}/valid"))
        axk.plot(x, k * P.K_FACTOR, marker=P.MARKERS[i % len(P.MARKERS)], ms=3, lw=1.2, label=contour_label(run, i))
        if sigma:
            with np.errstate(divide="ignore", invalid="ignore"):
                F = k / (x * 1e6 * norm)
            axf.plot(x, F, marker=P.MARKERS[i % len(P.MARKERS)], ms=3, lw=1.2, label=contour_label(run, i))
    used = []
    xmax = float(np.nanmax(x)) if len(x) else 1.0
    if sigma:
        xs = np.array([0.0, xmax])
        for l in slope_lines(ctx, run):
            axk.plot(xs, l.value * xs, label=l.label, **P.ref_style(l))  # K/σ in m^0.5, σ in MPa -> MPa√m
            used.append(l)
            axf.axhline(l.value / norm, label=l.label, **P.ref_style(l))
    used += P.draw_hlines(axk, refs.of("K_I"), P.K_FACTOR)
    i0 = initiation_index(run)
    note = []
    if i0 is not None:
        for axx in (axk, axf):
            axx.axvline(x[i0], color="#999999", lw=0.8, ls="-")
        ks = [h.get(f"J/contour{i}/K_I")[i0] * P.K_FACTOR for i in h.contours()]
        note.append(f"first sign of initiation at {xlabel.split(' (')[0]} = {x[i0]:.4g} "
                    f"(grey line; K_I per contour there: {', '.join(f'{k:.4g}' for k in ks)} {P.K_UNIT})")
    axk.set_xlabel(xlabel)
    axk.set_ylabel(f"K_I ({P.K_UNIT})")
    axk.set_xlim(left=0)
    axk.set_ylim(bottom=min(0.0, axk.get_ylim()[0]))
    axk.legend(loc="upper left")
    axk.set_title("K_I against load, per contour")
    if sigma:
        axf.set_xlabel(xlabel)
        if use_F:
            axf.set_ylabel("F = K_I / (σ √(πa))")
            axf.set_title(f"geometry factor (a = {a * 1e3:.4g} mm)")
        else:
            axf.set_ylabel("K_I / p (m^½)" if pressure_loaded(run) else "K_I / σ (m^½)")
            axf.set_title("K_I per unit load")
        fin = P.finite(np.concatenate([axf.lines[j].get_ydata() for j in range(len(h.contours()))]))
        if len(fin):
            lo, hi = np.percentile(fin, [5, 95])
            refv = [l.value / norm for l in used if l.kind == "slope"]
            lo, hi = min([lo] + refv), max([hi] + refv)
            pad = 0.15 * (hi - lo + 1e-9)
            axf.set_ylim(lo - pad, hi + pad)
        axf.legend(loc="best")
    else:
        axf.set_visible(False)
    fig.tight_layout()
    if use_F:
        cap = ("K_I from the J-integral for each contour at every converged load step (invalid contour "
               "evaluations left out), against the applied stress; right: the same as the geometry factor "
               "F. Straight lines: references K = F σ √(πa).")
    else:
        cap = ("K_I from the J-integral for each contour at every converged load step (invalid contour "
               "evaluations left out), against the load; right: K_I per unit load. Straight lines: references.")
    return Plot(fig, "K_I against load", cap + (" " + " ".join(note) if note else ""), P.ref_strings(used),
                refs.notes)


def _fire_table(run):
    ls = run.result.get("load_steps") or []
    if ls:
        return (np.array([float(s.get("load_factor", np.nan)) for s in ls]),
                np.array([float(s.get("fire_iterations", np.nan)) for s in ls]),
                np.array([float(s.get("residual", np.nan)) for s in ls]),
                np.array([bool(s.get("converged", False)) for s in ls]),
                "result.json load_steps")
    h = run.history
    if h is not None and h.has("fire/iterations"):
        it = h.get("fire/iterations")
        keep = np.isfinite(it) & (h.get("load_factor") > 0)
        conv = h.get("fire/converged") if h.has("fire/converged") else np.ones_like(it)
        return (h.get("load_factor")[keep], it[keep], h.get("fire/residual")[keep], conv[keep] > 0.5,
                "history.h5 fire/*")
    return None


@run_figure("fire", when=lambda run: run.kind == "pd" and run.quasi_static, order=40)
def fire(ctx, run):
    t = _fire_table(run)
    if t is None or len(t[0]) == 0:
        return None
    lf, it, res, conv, src = t
    steps = np.arange(1, len(lf) + 1)
    fig, ax = P.figure(2, 1, w=6.4, h=4.6, sharex=True)
    a1, a2 = ax[0][0], ax[1][0]
    a1.bar(steps, it, color=np.where(conv, "#1f77b4", "#d62728"), width=0.8)
    a1.set_ylabel("FIRE iterations")
    a1.set_title("FIRE per load step (red: not converged)")
    a2.semilogy(steps, np.where(res > 0, res, np.nan), marker="o", ms=3, lw=1)
    if (~conv).any():
        a2.semilogy(steps[~conv], np.where(res[~conv] > 0, res[~conv], np.nan), "x", color="#d62728", ms=7,
                    label="not converged")
        a2.legend()
    tol = (run.scene.get("solver") or {}).get("fire_tolerance")
    if tol:
        a2.axhline(float(tol), color=P.REF_COLOR, ls="--", lw=1, label=f"tolerance {float(tol):g}")
        a2.legend()
    P.tidy_log(a2)
    a2.set_ylabel("residual")
    a2.set_xlabel("load step")
    fig.tight_layout()
    n_bad = int((~conv).sum())
    cap = (f"FIRE iterations and final residual for each of the {len(lf)} load steps (from {src}); "
           f"{n_bad} step(s) not converged; {int(np.nansum(it)):,} iterations in all.")
    return Plot(fig, "FIRE iterations and residual", cap)


@run_figure("path_independence", case="edge_crack", when=_has_j, order=15)
def path_independence(ctx, run):
    """K_I/σ per contour side at the last load step before initiation (paper Fig. 5a)."""
    from ..quantities import contour_sides

    h = run.history
    sigma, a = sigma_nominal(run), crack_length(run)
    if not sigma or not a:
        return None
    lf = h.get("load_factor")
    i0 = initiation_index(run)
    rows = np.nonzero(lf > 0)[0]
    if i0 is not None:
        rows = rows[rows < i0]
    if len(rows) == 0:
        return None
    r = int(rows[-1])
    sides, vals = [], []
    for i, s in zip(h.contours(), contour_sides(run)):
        valid = h.get(f"J/contour{i}/valid")
        if s is None or (valid is not None and valid[r] < 0.5):
            continue
        sides.append(s * 1e3)
        vals.append(h.get(f"J/contour{i}/K_I")[r] / (lf[r] * sigma))
    if not vals:
        return None
    fig, axs = P.figure(w=6.0, h=3.8)
    ax = axs[0][0]
    ax.plot(sides, vals, "o-", label=f"PD, σ = {lf[r] * sigma / 1e6:.4g} MPa")
    used = []
    for l in slope_lines(ctx, run):
        ax.axhline(l.value, label=l.label, **P.ref_style(l))
        used.append(l)
    ax.set_xlabel("contour side 2r (mm)")
    ax.set_ylabel("K_I / σ (m^½)")
    ax.legend(loc="best")
    ax.set_title("path independence of K_I (paper Fig. 5a)")
    fig.tight_layout()
    spread = (max(vals) - min(vals)) / abs(np.mean(vals)) if vals else float("nan")
    cap = (f"K_I/σ for each contour at the last load step before initiation (step {r}); spread over "
           f"the contours {spread * 100:.2f} %.")
    return Plot(fig, "Path independence", cap, P.ref_strings(used), ctx.refs(run).notes)
