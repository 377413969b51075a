"""Dynamic runs: K_I(t), K_II(t) per contour against the deal.II reference, the crack tip, and the
energies of any run."""
from __future__ import annotations

import numpy as np

from .. import plotting as P
from ..quantities import contour_label, fracture_enabled, initiation_index, load_axis, same_problem
from ..registry import Plot, run_figure


def _dynamic_j(run):
    return run.kind == "pd" and not run.quasi_static and run.history is not None and bool(run.history.contours())


def fem_k_curves(ctx, run, skipped=None):
    """(label, t, K_I, K_II, run) ring means of the finest mesh of each deal.II dynamic run of the
    case that solves the same geometry and loads (the others are named in `skipped`)."""
    out = []
    for fem in ctx.inputs.runs_of_case(run.case, "fem_dynamic"):
        same, why = same_problem(run, fem)
        if not same:
            if skipped is not None:
                skipped.append(f"deal.II run {fem.name} not drawn: {why}")
            continue
        runs = fem.result.get("runs") or []
        if not runs:
            continue
        final_label = (fem.result.get("final") or {}).get("label")
        ref = next((r for r in runs if r.get("label") == final_label), None)
        if ref is None:  # the finest mesh: the last one before a Δt/2 rerun
            ref = runs[-2] if len(runs) > 1 and (fem.result.get("fem") or {}).get("dt_halving") else runs[-1]
        t = np.asarray(ref.get("t", []), dtype=float)
        kI = np.mean(np.asarray(ref.get("K_I", []), dtype=float), axis=0) if ref.get("K_I") else None
        kII = np.mean(np.asarray(ref.get("K_II", []), dtype=float), axis=0) if ref.get("K_II") else None
        out.append((f"deal.II {ref.get('label', '')} (ring mean)", t, kI, kII, fem))
    return out


@run_figure("k_vs_time", when=_dynamic_j, order=10)
def k_vs_time(ctx, run):
    h = run.history
    t = h.get("time")
    tf, tu = P.time_scale(np.nanmax(t) if len(t) else 1.0)
    refs = ctx.refs(run)
    skipped = []
    fem = fem_k_curves(ctx, run, skipped)
    fig, ax = P.figure(2, 1, w=7.2, h=6.4, sharex=True)
    used = []
    for row, (q, name) in enumerate((("K_I", "K_I"), ("K_II", "K_II"))):
        a = ax[row][0]
        for i in h.contours():
            k = P.masked(h.get(f"J/contour{i}/{q}"), h.get(f"J/contour{i}/valid"))
            a.plot(t * tf, k * P.K_FACTOR, lw=1.2, label=contour_label(run, i))
        for label, ft, kI, kII, frun in fem:
            k = kI if q == "K_I" else kII
            if k is not None and len(k) == len(ft):
                a.plot(ft * tf, k * P.K_FACTOR, color=P.FEM_COLOR, lw=1.6, ls="-", alpha=0.8, label=label)
        used += P.draw_hlines(a, refs.of(q), P.K_FACTOR)
        if q == "K_I":
            for l in refs.of("K_I"):
                if l.kind == "static_pressure":
                    p = _pressure_history(run, t)
                    if p is not None:
                        a.plot(t * tf, l.value * p * P.K_FACTOR, label=l.label, **P.ref_style(l))
                        used.append(l)
        vl = P.draw_vlines(a, refs.of("time"), tf, xlim=(0, np.nanmax(t) * tf))
        a.axhline(0, color="#888888", lw=0.6)
        a.set_ylabel(f"{name} ({P.K_UNIT})")
        if row == 0:
            used += vl
            a.legend(loc="best", ncol=2)
        else:  # the time markers are named once, in the top panel
            hs, ls = a.get_legend_handles_labels()
            keep = [(hh, ll) for hh, ll in zip(hs, ls) if ll not in {v.label for v in vl}]
            a.legend([k[0] for k in keep], [k[1] for k in keep], loc="best", ncol=2)
    i0 = initiation_index(run)
    if i0 is not None:
        for a in (ax[0][0], ax[1][0]):
            a.axvline(t[i0] * tf, color="#999999", lw=0.8)
    ax[1][0].set_xlabel(f"time ({tu})")
    ax[0][0].set_title("mixed-mode stress intensity factors per contour")
    fig.tight_layout()
    cap = ("K_I(t) (top) and K_II(t) (bottom) from the dynamic J-integral for each contour (invalid "
           "evaluations left out)")
    if fem:
        cap += "; black: the deal.II elastodynamic reference of the same scene (stationary crack)"
    if i0 is not None:
        cap += f"; grey line: initiation in this run at t = {t[i0] * tf:.4g} {tu}"
    ref_lines = P.ref_strings(used)
    for _, _, _, _, frun in fem:
        ref_lines.append(f"deal.II: perisif_fem_kalthoff run {frun.name} (commit {frun.commit})")
    return Plot(fig, "K_I(t), K_II(t)", cap + ".", ref_lines, refs.notes + skipped)


def _pressure_history(run, t):
    """p(t) of a ramp_hold pressure load (for the static K_I = c p(t) line), None otherwise."""
    for l in run.scene.get("load", []) or []:
        if l.get("kind") != "pressure":
            continue
        p0 = float(l.get("value", 0))
        prof = l.get("profile", "step")
        t0 = float(l.get("t0", 0) or 0)
        if prof == "step":
            return np.full_like(t, p0)
        if prof in ("ramp", "ramp_hold") and t0 > 0:
            r = t / t0
            return p0 * (np.minimum(r, 1.0) if prof == "ramp_hold" else r)
    return None


def _has_tip(run):
    """A dynamic run whose crack may move (a stationary-crack SIF run has nothing to show)."""
    h = run.history
    if not (run.kind == "pd" and h is not None and h.has("tip/x") and not run.quasi_static):
        return False
    moved = h.has("tip/length") and np.nanmax(np.abs(h.get("tip/length"))) > 0
    return moved or fracture_enabled(run)


@run_figure("crack_tip", when=_has_tip, order=20)
def crack_tip(ctx, run):
    h = run.history
    t = h.get("time")
    tf, tu = P.time_scale(np.nanmax(t) if len(t) else 1.0)
    found = h.get("tip/found") if h.has("tip/found") else np.ones_like(t)
    refs = ctx.refs(run)
    fig, ax = P.figure(1, 2, w=10.5, h=4.0)
    a1, a2 = ax[0]
    x = P.masked(h.get("tip/x"), found)
    y = P.masked(h.get("tip/y"), found)
    a1.plot(t * tf, x * 1e3, label="tip x")
    a1.plot(t * tf, y * 1e3, label="tip y")
    if h.has("tip/length"):
        a1.plot(t * tf, h.get("tip/length") * 1e3, label="crack extension")
    if h.has("tip/branched") and np.nansum(h.get("tip/branched")) > 0:
        ib = int(np.nonzero(h.get("tip/branched") > 0.5)[0][0])
        a1.axvline(t[ib] * tf, color="#d62728", lw=0.8, ls="--", label="branching detected")
    used = P.draw_vlines(a1, refs.of("time"), tf, xlim=(0, np.nanmax(t) * tf))
    a1.set_xlabel(f"time ({tu})")
    a1.set_ylabel("mm")
    a1.legend(loc="best")
    a1.set_title("crack tip position")
    if h.has("tip/speed"):
        a2.plot(t * tf, P.masked(h.get("tip/speed"), found), label="tip speed")
    used += P.draw_hlines(a2, refs.of("tip_speed"))
    a2.set_xlabel(f"time ({tu})")
    a2.set_ylabel("m/s")
    a2.set_ylim(bottom=0)
    a2.legend(loc="best")
    a2.set_title("crack speed")
    fig.tight_layout()
    ang = (run.result.get("jintegral") or {}).get("tip", {}).get("angle_deg")
    cap = "Tracked crack tip against time: position, extension and speed."
    if ang is not None:
        cap += f" Final propagation angle {float(ang):.1f}°."
    return Plot(fig, "Crack tip", cap, P.ref_strings(used), refs.notes)


@run_figure("energies", when=lambda run: run.kind == "pd" and run.history is not None and run.history.has(
    "energy/kinetic"), order=30)
def energies(ctx, run):
    h = run.history
    if run.quasi_static:
        x, xlabel, _ = load_axis(run)
        xs = x
    else:
        t = h.get("time")
        tf, tu = P.time_scale(np.nanmax(t) if len(t) else 1.0)
        xs, xlabel = t * tf, f"time ({tu})"
    fig, axs = P.figure(w=6.4, h=4.0)
    ax = axs[0][0]
    for n, lab in (("energy/kinetic", "kinetic"), ("energy/strain", "strain"),
                   ("energy/external_work", "external work"), ("energy/dissipated", "dissipated (work − kinetic − strain)")):
        if h.has(n):
            ax.plot(xs, h.get(n), label=lab)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"energy ({h.units.get('energy/kinetic') or 'J'})")
    if h.has("bonds_broken") and np.nanmax(h.get("bonds_broken")) > 0:
        ax2 = ax.twinx()
        ax2.plot(xs, h.get("bonds_broken"), color="#7f7f7f", lw=0.9, ls="--", label="bonds broken")
        ax2.set_ylabel("bonds broken")
        ax2.grid(False)
        ax2.legend(loc="lower right")
    ax.legend(loc="upper left")
    ax.set_title("energies")
    fig.tight_layout()
    e = run.result.get("energy") or {}
    cap = "Kinetic and strain energy, external work and their difference (dissipated) over the run."
    if e.get("external_work"):
        bal = (e.get("kinetic", 0) + e.get("strain", 0) + e.get("dissipated", 0) - e["external_work"])
        cap += (f" At the end: dissipated {e.get('dissipated', 0):.4g} J = "
                f"{100 * e.get('dissipated', 0) / e['external_work']:.3g} % of the work")
        if abs(bal) > 1e-9 * abs(e["external_work"]):
            cap += f" (bookkeeping residual {bal:.3g} J)"
        cap += "."
    return Plot(fig, "Energies", cap)
