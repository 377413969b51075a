"""The paper's Kalthoff–Winkler figures from our runs (docs/cases.md §2):

- Fig. 8 (kw_damage_fig8): the damage of the 16.5 m/s impact runs at m = 3 for every Δx, side by
  side, one row per model (2D plane strain, the 3D slab's mid layer);
- Fig. 9 (kw_damage_fig9): the same for the m-convergence, one row per horizon δ with m = 3, 4, 6;
- Fig. 12 (kw_k_fig12): K_I(t) and K_II(t) of the stationary crack under the 200 MPa step for
  every Δx at m = 3, with deal.II's finest mesh;
- Fig. 13 (kw_k_fig13): K_I(t) and K_II(t) of the impact runs per m (one row per δ) up to each
  run's initiation, with deal.II's stationary crack under the same impact.

Each panel is one run; the caption names its scene, resolution, model and commit."""
from __future__ import annotations

import numpy as np

from .. import plotting as P
from ..inputs import fmt_length
from ..quantities import contour_sides, initiation_index
from ..registry import Plot, campaign_figure
from .damage import mid_layer
from .dynamic import fem_k_curves

DAMAGE_SHOWN = 0.3  # particles with at least this broken fraction of their bonds are drawn
K_CONTOUR = 15e-3  # the contour every Δx and m of the case has (2r = 15 mm, the paper's largest)


def _model(run) -> dict:
    return run.result.get("model") or {}


def _dim(run) -> int:
    return int(_model(run).get("dimension") or (run.scene.get("discretization") or {}).get("dimension") or 2)


def _dx(run) -> float:
    return float(_model(run).get("dx") or (run.scene.get("discretization") or {}).get("dx"))


def _m(run) -> float:
    return float(_model(run).get("m") or (run.scene.get("discretization") or {}).get("m"))


def _scene(run) -> str:
    return run.scene_name()


def _pd_runs(ctx, entries, scene_word):
    out = []
    for e in entries:
        if e.method != "pd":
            continue
        r = ctx.inputs.run_at(e.dir)
        if r is None or not r.result or r.kind != "pd" or scene_word not in _scene(r):
            continue
        out.append(r)
    return out


def _impact_runs(ctx, entries):
    return [r for r in _pd_runs(ctx, entries, "impact") if r.final_state is not None]


def _sif_runs(ctx, entries):
    return [r for r in _pd_runs(ctx, entries, "kalthoff") if "impact" not in _scene(r) and r.history is not None]


def _model_name(dim: int) -> str:
    return "3D periodic slab" if dim == 3 else "2D plane strain"


def _panel_line(r) -> str:
    return (f"{r.name}: scene {_scene(r)}, {_model_name(_dim(r))}, Δx = {fmt_length(_dx(r))}, m = {_m(r):g}, "
            f"δ = {fmt_length(_m(r) * _dx(r))}, commit {r.commit}")


def _damage_grid(rows, title):
    """rows: [(row label, [run])]; one damage panel per run."""
    ncol = max(len(rs) for _, rs in rows)
    fig, ax = P.figure(len(rows), ncol, w=2.6 * ncol + 0.8, h=2.7 * len(rows) + 0.5)
    sc = None
    for i, (label, rs) in enumerate(rows):
        for j in range(ncol):
            a = ax[i][j]
            if j >= len(rs):
                a.set_visible(False)
                continue
            r = rs[j]
            x, y, d, _ = mid_layer(r.final_state)
            dx = _dx(r)
            a.add_patch(P.plt.Rectangle((np.min(x) * 1e3, np.min(y) * 1e3), np.ptp(x) * 1e3, np.ptp(y) * 1e3,
                                        fill=False, lw=0.6, color="#555555"))
            keep = d >= DAMAGE_SHOWN
            sc = a.scatter(x[keep] * 1e3, y[keep] * 1e3, c=d[keep], s=0.8, marker="s", linewidths=0, cmap="inferno_r",
                           vmin=0, vmax=1, rasterized=True)
            for n in (r.scene.get("geometry") or {}).get("notch") or []:
                a.plot([n["start"][0] * 1e3, n["end"][0] * 1e3], [n["start"][1] * 1e3, n["end"][1] * 1e3],
                       color="#2ca02c", lw=1.2)
            a.set_aspect("equal")
            a.set_xlim(float(np.min(x) - dx) * 1e3, float(np.max(x) + dx) * 1e3)
            a.set_ylim(float(np.min(y) - dx) * 1e3, float(np.max(y) + dx) * 1e3)
            a.grid(False)
            a.tick_params(labelsize=6)
            a.set_title(f"Δx = {fmt_length(dx)}, m = {_m(r):g}", fontsize=7.5)
            if j == 0:
                a.set_ylabel(f"{label}\ny (mm)", fontsize=7.5)
            if i == len(rows) - 1:
                a.set_xlabel("x (mm)", fontsize=7)
    if sc is not None:
        fig.colorbar(sc, ax=[a for row in ax for a in row if a.get_visible()], shrink=0.7,
                     label="damage (broken fraction)")
    fig.suptitle(title, fontsize=9)
    return fig


def _damage_caption(rows, what):
    runs = [r for _, rs in rows for r in rs]
    return (f"{what} Damage at the end of each run (final_state.h5; the 3D slab's mid layer), particles with "
            f"damage ≥ {DAMAGE_SHOWN:g} drawn; green: the pre-notch. Panels, left to right and top to bottom: "
            + "; ".join(_panel_line(r) for r in runs) + ".")


def _m3(r):
    return abs(_m(r) - 3) < 1e-9


def _has_impacts(case, entries):
    return any(e.method == "pd" and "impact" in e.name for e in entries)


@campaign_figure("kw_damage_fig8", case="kalthoff_winkler", when=_has_impacts, order=20)
def kw_damage_fig8(ctx, case, entries):
    runs = [r for r in _impact_runs(ctx, entries) if _m3(r)]
    if not runs:
        return None
    rows = []
    for dim in (2, 3):
        rs = sorted([r for r in runs if _dim(r) == dim], key=_dx, reverse=True)
        if rs:
            rows.append((_model_name(dim), rs))
    fig = _damage_grid(rows, "Kalthoff–Winkler, 16.5 m/s: δ-convergence at m = 3 (paper Fig. 8)")
    return Plot(fig, "Paper Fig. 8: crack path against Δx (m = 3)",
                _damage_caption(rows, "The paper's Fig. 8 from our runs: the crack path of the 16.5 m/s impact as "
                                "Δx falls at m = 3."),
                ["paper Fig. 8: the crack at ≈ 68–70° from the notch, converging with δ (a comparison, not a "
                 "tolerance)"])


@campaign_figure("kw_damage_fig9", case="kalthoff_winkler", when=_has_impacts, order=21)
def kw_damage_fig9(ctx, case, entries):
    runs = [r for r in _impact_runs(ctx, entries) if _dim(r) == 2]
    by_delta: dict = {}
    for r in runs:
        by_delta.setdefault(round(_m(r) * _dx(r), 9), []).append(r)
    rows = [(f"δ = {fmt_length(delta)}", sorted(rs, key=_m)) for delta, rs in sorted(by_delta.items(), reverse=True)
            if len({_m(r) for r in rs}) > 1]
    if not rows:
        return None
    fig = _damage_grid(rows, "Kalthoff–Winkler, 16.5 m/s, 2D: m-convergence at fixed δ (paper Fig. 9)")
    return Plot(fig, "Paper Fig. 9: crack path against m at fixed δ",
                _damage_caption(rows, "The paper's Fig. 9 from our runs: the crack path at a fixed horizon δ as m = "
                                "δ/Δx grows."),
                ["paper Fig. 9: the crack path converges with m at fixed δ (a comparison, not a tolerance)"])


def _contour_index(run, side):
    sides = contour_sides(run)
    best = None
    for i, s in enumerate(sides):
        if s is not None and (best is None or abs(s - side) < abs(sides[best] - side)):
            best = i
    return best


def _k_panels(ax_row, runs, fem, stop_at_initiation):
    """K_I (left) and K_II (right) of each run on its contour nearest K_CONTOUR, with deal.II."""
    tf = 1e6
    for k, q in enumerate(("K_I", "K_II")):
        a = ax_row[k]
        for i, r in enumerate(runs):
            h = r.history
            c = _contour_index(r, K_CONTOUR)
            if c is None or not h.has(f"J/contour{c}/{q}"):
                continue
            t = h.get("time")
            y = P.masked(h.get(f"J/contour{c}/{q}"), h.get(f"J/contour{c}/valid"))
            if stop_at_initiation:
                i0 = initiation_index(r)
                if i0 is not None:
                    y = y.copy()
                    y[i0 + 1:] = np.nan
            a.plot(t * tf, y * P.K_FACTOR, lw=1.1, marker=P.MARKERS[i % len(P.MARKERS)], markevery=max(1, len(t) // 12),
                   ms=3, label=f"Δx = {fmt_length(_dx(r))}, m = {_m(r):g}")
        for label, ft, kI, kII, frun in fem:
            kk = kI if q == "K_I" else kII
            if kk is not None and len(kk) == len(ft):
                a.plot(ft * tf, kk * P.K_FACTOR, color=P.FEM_COLOR, lw=1.6, alpha=0.8, label=label)
        a.axhline(0, color="#888888", lw=0.6)
        a.set_ylabel(f"{q} ({P.K_UNIT})")
        a.set_xlabel("time (µs)")
        a.legend(loc="best", fontsize=6.5)


def _fem_of(ctx, runs):
    skipped = []
    fem = fem_k_curves(ctx, runs[0], skipped) if runs else []
    return fem, skipped


def _side_text(runs):
    sides = sorted({contour_sides(r)[_contour_index(r, K_CONTOUR)] for r in runs if _contour_index(r, K_CONTOUR) is not None})
    return ", ".join(fmt_length(s) for s in sides if s is not None)


def _has_sif(case, entries):
    return any(e.method == "pd" and "sif" in e.name for e in entries)


@campaign_figure("kw_k_fig12", case="kalthoff_winkler", when=_has_sif, order=22)
def kw_k_fig12(ctx, case, entries):
    runs = sorted([r for r in _sif_runs(ctx, entries) if _m3(r) and _dim(r) == 2], key=_dx, reverse=True)
    if not runs:
        return None
    fem, skipped = _fem_of(ctx, runs)
    fig, ax = P.figure(1, 2, w=11.5, h=4.2)
    _k_panels(ax[0], runs, fem, stop_at_initiation=False)
    fig.suptitle("Kalthoff–Winkler, 200 MPa step, stationary crack, 2D: K(t) against Δx at m = 3 (paper Fig. 12)",
                 fontsize=9)
    fig.tight_layout()
    cap = (f"The paper's Fig. 12 from our runs: K_I(t) (left) and K_II(t) (right) of the dynamic J-integral on the "
           f"contour 2r = {_side_text(runs)} for each Δx at m = 3; black: deal.II's finest mesh (ring mean). Runs: "
           + "; ".join(_panel_line(r) for r in runs) + ".")
    refs = [f"deal.II: {frun.name} (commit {frun.commit})" for *_, frun in fem]
    return Plot(fig, "Paper Fig. 12: K_I(t), K_II(t) against Δx", cap, refs, skipped)


@campaign_figure("kw_k_fig13", case="kalthoff_winkler", when=_has_impacts, order=23)
def kw_k_fig13(ctx, case, entries):
    runs = [r for r in _pd_runs(ctx, entries, "impact") if _dim(r) == 2 and r.history is not None]
    by_delta: dict = {}
    for r in runs:
        by_delta.setdefault(round(_m(r) * _dx(r), 9), []).append(r)
    rows = [(delta, sorted(rs, key=_m)) for delta, rs in sorted(by_delta.items(), reverse=True)
            if len({_m(r) for r in rs}) > 1]
    if not rows:
        return None
    fem, skipped = _fem_of(ctx, rows[0][1])
    fig, ax = P.figure(len(rows), 2, w=11.5, h=3.6 * len(rows) + 0.4)
    for i, (delta, rs) in enumerate(rows):
        _k_panels(ax[i], rs, fem, stop_at_initiation=True)
        ax[i][0].set_title(f"δ = {fmt_length(delta)}", fontsize=8)
    fig.suptitle("Kalthoff–Winkler, 16.5 m/s impact, 2D: K(t) against m at fixed δ, up to initiation (paper Fig. 13)",
                 fontsize=9)
    fig.tight_layout()
    cap = (f"The paper's Fig. 13 from our runs: K_I(t) (left) and K_II(t) (right) on the contour 2r = "
           f"{_side_text([r for _, rs in rows for r in rs])} for m = δ/Δx at fixed δ (one row per δ), each up to its "
           f"run's initiation; black: deal.II's stationary crack under the same impact (ring mean). Runs: "
           + "; ".join(_panel_line(r) for _, rs in rows for r in rs) + ".")
    refs = [f"deal.II: {frun.name} (commit {frun.commit})" for *_, frun in fem]
    return Plot(fig, "Paper Fig. 13: K_I(t), K_II(t) against m", cap, refs, skipped)
