"""deal.II reference runs: the static convergence table (F against dofs) and the elastodynamic
K(t) per mesh (mesh and time-step convergence)."""
from __future__ import annotations

import numpy as np

from .. import plotting as P
from ..registry import Plot, run_figure


@run_figure("fem_convergence", when=lambda run: run.kind == "fem_static" and bool(run.result.get("levels")), order=10)
def fem_static_convergence(ctx, run):
    levels = run.result["levels"]
    dofs = np.array([float(l.get("n_dofs", np.nan)) for l in levels])
    F = np.array([float(l.get("F", np.nan)) for l in levels])
    spread = np.array([float(l.get("ring_spread", np.nan)) for l in levels])
    fig, ax = P.figure(1, 2, w=10.5, h=4.0)
    a1, a2 = ax[0]
    a1.semilogx(dofs, F, "o-", color=P.FEM_COLOR, label="deal.II F (ring mean)")
    for l in levels:
        for r in l.get("rings", []) or []:
            if r.get("K_I") is not None and run.result.get("sigma") and run.result.get("geometry", {}).get("a"):
                a = run.result["geometry"]["a"]
                a1.semilogx([l["n_dofs"]], [r["K_I"] / (run.result["sigma"] * np.sqrt(np.pi * a))], ".",
                            color="#888888", ms=4)
    for lv, d, f in zip(levels, dofs, F):
        a1.annotate(f"L{lv.get('level')}", (d, f), textcoords="offset points", xytext=(4, 4), fontsize=7)
    refs = ctx.refs(run)
    used = P.draw_hlines(a1, refs.of("F"))
    a1.set_xlabel("degrees of freedom")
    a1.set_ylabel("F = K_I / (σ √(πa))")
    a1.set_title("geometry factor against mesh (grey: single rings)")
    a1.legend(loc="best")
    a2.loglog(dofs, np.where(spread > 0, spread, np.nan), "s-", color=P.FEM_COLOR, label="ring spread of K_I")
    if len(F) > 1:
        change = np.abs(np.diff(F) / F[1:])
        a2.loglog(dofs[1:], np.where(change > 0, change, np.nan), "o--", color="#d62728",
                  label="|F change| from the previous level")
    P.tidy_log(a1)
    P.tidy_log(a2)
    a2.set_xlabel("degrees of freedom")
    a2.set_ylabel("relative")
    a2.legend(loc="best")
    a2.set_title("convergence")
    fig.tight_layout()
    fin = run.result.get("final") or {}
    geo = run.result.get("geometry") or {}
    cap = (f"deal.II static reference: F at each mesh level (a/W = {geo.get('a_over_W', float('nan')):.3g}, "
           f"H/W = {geo.get('H_over_W', float('nan')):.3g}); finest F = {fin.get('F', float('nan')):.5f}")
    if fin.get("F_change_from_previous_level") is not None:
        cap += f", change from the previous level {fin['F_change_from_previous_level'] * 100:.3g} %"
    if fin.get("K_from_J_over_K_I") is not None:
        cap += f"; K from J / K_I = {fin['K_from_J_over_K_I']:.5f}"
    return Plot(fig, "deal.II convergence (static)", cap + ".", P.ref_strings(used), refs.notes)


@run_figure("fem_k_vs_time", when=lambda run: run.kind == "fem_dynamic" and bool(run.result.get("runs")), order=10)
def fem_dynamic_k(ctx, run):
    runs = run.result["runs"]
    tmax = max((max(r.get("t") or [0]) for r in runs), default=1.0)
    tf, tu = P.time_scale(tmax)
    fig, ax = P.figure(2, 1, w=7.2, h=6.0, sharex=True)
    for q, a in (("K_I", ax[0][0]), ("K_II", ax[1][0])):
        for j, r in enumerate(runs):
            if not r.get(q):
                continue
            k = np.asarray(r[q], dtype=float)
            t = np.asarray(r["t"], dtype=float)
            a.plot(t * tf, k.mean(axis=0) * P.K_FACTOR, lw=1.3,
                   label=f"{r.get('label', j)}: h = {r.get('h', float('nan')) * 1e3:.3g} mm, "
                         f"Δt = {r.get('dt', float('nan')) * 1e9:.3g} ns, {int(r.get('n_dofs', 0)):,} dofs")
            if j == len(runs) - 1 and k.shape[0] > 1:
                a.fill_between(t * tf, k.min(axis=0) * P.K_FACTOR, k.max(axis=0) * P.K_FACTOR, alpha=0.15,
                               color=a.lines[-1].get_color(), label="ring range (last run)")
        for j, tr in enumerate(run.result.get("report_times") or []):
            a.axvline(tr * tf, color="#999999", lw=0.8, ls="-", label="report times" if j == 0 and q == "K_I" else None)
        a.axhline(0, color="#888888", lw=0.6)
        a.set_ylabel(f"{q} ({P.K_UNIT})")
    refs = ctx.refs(run)
    used = P.draw_vlines(ax[0][0], refs.of("time"), tf, xlim=(0, tmax * tf))
    for l in used:  # the same time markers below, named once above
        ax[1][0].axvline(l.value * tf, **P.ref_style(l))
    ax[0][0].legend(loc="best", ncol=2, fontsize=6.5)
    ax[1][0].legend(loc="best", fontsize=6.5)
    ax[1][0].set_xlabel(f"time ({tu})")
    ax[0][0].set_title("deal.II elastodynamic reference: ring-mean K per mesh")
    fig.tight_layout()
    fin = run.result.get("final") or {}
    cap = "K_I(t) and K_II(t), ring means, for every mesh and the Δt/2 rerun; grey lines: report times."
    if fin.get("K_II_change_from_previous_mesh"):
        cap += (" K_II change from the previous mesh at the report times: "
                + ", ".join(f"{100 * v:.3g} %" for v in fin["K_II_change_from_previous_mesh"]) + ".")
    if fin.get("K_II_change_with_dt_half"):
        cap += " With Δt/2: " + ", ".join(f"{100 * v:.3g} %" for v in fin["K_II_change_with_dt_half"]) + "."
    return Plot(fig, "deal.II K(t) convergence", cap, P.ref_strings(used), refs.notes)
