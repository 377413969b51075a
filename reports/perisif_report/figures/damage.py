"""Damage map of the final state (final_state.h5), with the tracked tip path and the paper's crack
directions where the case has them."""
from __future__ import annotations

import math

import numpy as np

from .. import plotting as P
from ..quantities import fracture_enabled, initial_tip
from ..registry import Plot, run_figure


def _has_damage(run):
    if run.kind != "pd" or run.final_state is None:
        return False
    return fracture_enabled(run) or float(np.nanmax(run.final_state["damage"], initial=0.0)) > 0


def mid_layer(fs):
    """(x, y, damage, note) of a final state: every particle in 2D; in a 3D slab the particle
    layer nearest the mid-plane (layers would hide each other)."""
    x, y, d = fs["x"], fs["y"], fs["damage"]
    z = fs.get("z")
    if z is not None and len(z) == len(x) and len(np.unique(np.round(z, 12))) > 1:
        zs = np.unique(np.round(z, 12))
        zm = zs[np.argmin(np.abs(zs - np.median(zs)))]
        keep = np.abs(z - zm) < 1e-9 + 1e-6 * (zs.max() - zs.min())
        return x[keep], y[keep], d[keep], f" Layer z = {zm * 1e3:.4g} mm of {len(zs)} (3D)."
    return x, y, d, ""


@run_figure("damage", when=_has_damage, order=25)
def damage_map(ctx, run):
    fs = run.final_state
    x, y, d, layer_note = mid_layer(fs)
    dx = float(fs["attrs"].get("dx") or (run.result.get("model") or {}).get("dx") or 0)
    size = (run.result.get("model") or {}).get("body_size") or [np.ptp(x) + dx, np.ptp(y) + dx]
    w, hgt = float(size[0]), float(size[1] if len(size) > 1 else size[0])
    aspect = hgt / w if w > 0 else 1.0
    fig, axs = P.figure(w=6.6, h=max(2.6, min(8.0, 5.6 * aspect + 0.6)))
    ax = axs[0][0]
    # One marker per particle, about the lattice spacing on the page.
    fig_w_pt = 5.2 * 72
    s = max(0.05, (fig_w_pt * dx / w) ** 2) if dx > 0 and w > 0 else 1.0
    order = np.argsort(d)  # damaged particles drawn last, on top
    sc = ax.scatter(x[order] * 1e3, y[order] * 1e3, c=d[order], s=s, marker="s", linewidths=0, cmap="inferno_r",
                    vmin=0.0, vmax=max(0.5, float(np.nanmax(d)) if len(d) else 1.0), rasterized=True)
    cb = fig.colorbar(sc, ax=ax, shrink=0.85)
    cb.set_label("damage (broken fraction of the bonds)")
    used = []
    h = run.history
    if h is not None and h.has("tip/x") and h.has("tip/found"):
        f = h.get("tip/found") > 0.5
        if f.any():
            tx, ty = h.get("tip/x")[f] * 1e3, h.get("tip/y")[f] * 1e3
            ax.plot(tx, ty, color="#1f77b4", lw=1.0, label="tracked tip path")
            ax.plot(tx[-1:], ty[-1:], "o", color="#1f77b4", ms=4, mfc="none")
    for n in (run.scene.get("geometry") or {}).get("notch") or []:  # pre-notches (cut bonds carry no damage)
        ax.plot([n["start"][0] * 1e3, n["end"][0] * 1e3], [n["start"][1] * 1e3, n["end"][1] * 1e3], color="#2ca02c",
                lw=1.6, label="pre-notch" if n.get("name", "notch") == "notch" else f"pre-notch {n['name']}")
    tip = initial_tip(run)
    rays = ctx.refs(run).of("crack_angle")
    if tip is not None and rays:
        L = 0.6 * min(w, hgt)
        for l in rays:
            th = math.radians(l.value)
            ax.plot([tip[0] * 1e3, (tip[0] + L * math.cos(th)) * 1e3], [tip[1] * 1e3, (tip[1] + L * math.sin(th)) * 1e3],
                    label=l.label, **P.ref_style(l))
            used.append(l)
    ax.set_aspect("equal")
    ax.set_xlim(float(np.nanmin(x) - dx) * 1e3, float(np.nanmax(x) + dx) * 1e3)
    ax.set_ylim(float(np.nanmin(y) - dx) * 1e3, float(np.nanmax(y) + dx) * 1e3)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.grid(False)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best")
    t = fs["attrs"].get("time")
    if run.quasi_static:
        ls = run.result.get("load_steps") or []
        ax.set_title("damage at the end of the run" + (f" (load factor {ls[-1].get('load_factor', 0):.4g})" if ls else ""))
    else:
        ax.set_title("damage at the end of the run" + (f" (t = {float(t):.4g} s)" if t is not None else ""))
    fig.tight_layout()
    n_dam = int((d > 0).sum())
    cap = (f"Damage of the {len(d):,} existing particles at the end of the run (final_state.h5), "
           f"{n_dam:,} with at least one broken bond; {int(run.result.get('bonds_broken', 0) or 0):,} bonds "
           f"broken. Equal aspect.")
    cap += layer_note
    ang = ((run.result.get("jintegral") or {}).get("tip") or {}).get("angle_deg")
    if ang is not None:
        cap += f" Final tip direction {float(ang):.1f}°."
    return Plot(fig, "Damage map", cap, P.ref_strings(used), ctx.refs(run).notes if rays else [])
