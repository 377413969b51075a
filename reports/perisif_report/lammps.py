"""LAMMPS graded by the suite: the cross-check folders of verification/lammps/crosscheck.sh.

A folder holds `lammps/` (the generated input, LAMMPS' log, generated.json, wall.json),
`lammps_post/` (LAMMPS' dumps through `perisif post`: a run directory), `perisif/` (perisif on
the same scene and Δt), optionally `fem/` (deal.II), `compare_u.json` (particle-by-particle
displacements, perisif_compare_fields) and `replay_lammps_volume.json` (perisif's integration
with LAMMPS' weighted volumes against every dump). The section appears for every run directory
given to the report whose result.json says "kind": "post" with a LAMMPS source; everything is
read from those folders, nothing from a campaign summary.
"""
from __future__ import annotations

import html
import json
import math
import os
from typing import Optional

import numpy as np

REPORT_TIMES = (10e-6, 15e-6, 20e-6, 25e-6)


def _json(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def _history(run_dir: str) -> dict:
    import h5py

    out = {}
    try:
        with h5py.File(os.path.join(run_dir, "history.h5"), "r") as f:
            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    out[name] = np.asarray(obj[()], dtype=float)
            f["history"].visititems(visit)
    except (OSError, KeyError):
        pass
    return out


def _at(t, y, when) -> float:
    """y(when) by linear interpolation between the evaluations; NaN outside them."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    if ok.sum() < 2 or when < t[ok][0] or when > t[ok][-1]:
        return math.nan
    return float(np.interp(when, t[ok], y[ok]))


def _pd_k(run_dir: str, quantity: str, quasi_static: bool) -> dict:
    """{side: [K at the report times]} (quasi-static: [K at the last load step])."""
    h = _history(run_dir)
    res = _json(os.path.join(run_dir, "result.json"))
    scene_sides = [c.get("side") for c in (res.get("jintegral") or {}).get("last", [])]
    out = {}
    for c, side in enumerate(scene_sides):
        k = h.get(f"J/contour{c}/{quantity}")
        valid = h.get(f"J/contour{c}/valid")
        if k is None or side is None:
            continue
        if valid is not None:
            k = np.where(valid > 0, k, np.nan)
        if quasi_static:
            out[float(side)] = [float(k[-1])]
        else:
            out[float(side)] = [_at(h["time"], k, t) for t in REPORT_TIMES]
    return out


def _fem_k(fem_dir: str, quantity: str, quasi_static: bool) -> dict:
    r = _json(os.path.join(fem_dir, "result.json"))
    if not r:
        return {}
    if quasi_static:
        lv = (r.get("levels") or [])
        if not lv:
            return {}
        return {"all": [float(lv[-1].get(quantity, math.nan))]}
    runs = r.get("runs") or []
    if not runs:
        return {}
    fin = runs[-1]
    sides = (r.get("fem") or {}).get("ring_sides") or []
    out = {}
    for ring, side in enumerate(sides):
        out[float(side)] = [_at(fin["t"], fin[quantity][ring], t) for t in REPORT_TIMES]
    return out


def crosscheck_numbers(folder: str) -> dict:
    """Every number of one cross-check folder (missing parts are left out)."""
    post = os.path.join(folder, "lammps_post")
    per = os.path.join(folder, "perisif")
    fem = os.path.join(folder, "fem")
    gen = _json(os.path.join(folder, "lammps", "generated.json"))
    rp = _json(os.path.join(post, "result.json"))
    rr = _json(os.path.join(per, "result.json"))
    rf = _json(os.path.join(fem, "result.json"))
    quasi_static = gen.get("mode") == "quasi_static"
    quantity = "K_I" if quasi_static else "K_II"
    log = (rp.get("source") or {}).get("log") or {}
    wall = _json(os.path.join(folder, "lammps", "wall.json"))
    ptime = _json(os.path.join(folder, "perisif_time.json"))
    share = None
    if ptime.get("real_s"):
        share = 100 * (ptime.get("user_s", 0) + ptime.get("sys_s", 0)) / (ptime["real_s"] * max(1, rr.get("threads") or 1))
    out = {
        "folder": folder,
        "scene": gen.get("scene") or rp.get("scene"),
        "mode": gen.get("mode"),
        "quantity": quantity,
        "times": list(REPORT_TIMES) if not quasi_static else None,
        "dx": (rp.get("model") or {}).get("dx"),
        "particles": gen.get("particles"),
        "bonds": gen.get("bonds"),
        "lammps_bonds": log.get("bonds"),
        "dt": gen.get("dt"),
        "steps": gen.get("steps"),
        "K": {
            "LAMMPS (perisif post)": _pd_k(post, quantity, quasi_static),
            "perisif": _pd_k(per, quantity, quasi_static),
        },
        "wall": {
            "lammps": {"version": log.get("version"), "loop_time_s": log.get("loop_time_s"),
                       "ranks": log.get("procs"), "wall_time_s": wall.get("wall_time_s"),
                       "particle_steps_per_s": log.get("particle_steps_per_s"),
                       "cpu_use_percent": log.get("cpu_use_percent")},
            "perisif": {"wall_time_s": rr.get("wall_time_s"), "loop_time_s": rr.get("loop_time_s"),
                        "threads": rr.get("threads"), "particle_steps_per_s": rr.get("particle_steps_per_s"),
                        "cpu_use_percent": share},
            "post": {"wall_time_s": rp.get("wall_time_s"), "threads": rp.get("threads")},
        },
        "cpu": (rr.get("provenance") or {}).get("cpu_model"),
        "compare_u": _json(os.path.join(folder, "compare_u.json")),
        "replay": _json(os.path.join(folder, "replay_lammps_volume.json")),
    }
    if rf:
        out["K"]["deal.II"] = _fem_k(fem, quantity, quasi_static)
        out["wall"]["deal.II"] = {"wall_time_s": (rf.get("provenance") or {}).get("wall_time_s")
                                  or rf.get("wall_time_s") or rf.get("wall_time_solve_s")}
    return out


def folders(inputs) -> list[str]:
    seen = []
    for r in inputs.runs:
        res = r.result or {}
        if res.get("kind") == "post" and str((res.get("source") or {}).get("code", "")).upper() == "LAMMPS":
            f = os.path.dirname(os.path.abspath(r.path))
            if f not in seen:
                seen.append(f)
    return seen


def _f(v, fmt="{:.4g}") -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    return fmt.format(v)


def _rows(n: dict) -> list[list[str]]:
    """The K table: one row per code and contour, K at the report times (MPa m^½)."""
    rows = []
    ref = n["K"].get("deal.II") or {}
    for code, by_side in n["K"].items():
        for side, ks in sorted(by_side.items(), key=lambda kv: str(kv[0])):
            fem = ref.get(side) or ref.get("all")
            cells = []
            for i, k in enumerate(ks):
                txt = _f(k / 1e6 if k is not None else None, "{:.3f}")
                if code != "deal.II" and fem and i < len(fem) and fem[i] and math.isfinite(fem[i]) and math.isfinite(k):
                    txt += f" ({100 * (abs(k) - abs(fem[i])) / abs(fem[i]):+.1f} %)"
                cells.append(txt)
            rows.append([code, _f(side * 1e3 if isinstance(side, float) else None, "{:g} mm") if side != "all" else "rings", *cells])
    return rows


def _summary_lines(n: dict) -> list[str]:
    L = []
    w = n["wall"]
    lm, pe = w.get("lammps", {}), w.get("perisif", {})
    L.append(f"{n.get('particles')} particles, {n.get('bonds')} bonds (LAMMPS formed {n.get('lammps_bonds')}), "
             f"Δt = {_f(n.get('dt'))} s, {n.get('steps')} steps, dx = {_f(n.get('dx'))} m.")
    L.append(f"Wall time: LAMMPS {_f(lm.get('wall_time_s'), '{:.1f}')} s ({lm.get('ranks')} MPI rank(s), loop "
             f"{_f(lm.get('loop_time_s'), '{:.1f}')} s, {_f(lm.get('particle_steps_per_s'), '{:.3g}')} particle-steps/s, "
             f"{_f(lm.get('cpu_use_percent'), '{:.0f}')} % CPU use; {lm.get('version') or '?'}); perisif "
             f"{_f(pe.get('wall_time_s'), '{:.1f}')} s ({pe.get('threads')} thread(s), "
             f"{_f(pe.get('particle_steps_per_s'), '{:.3g}')} particle-steps/s over its loop with J and output, "
             f"{_f(pe.get('cpu_use_percent'), '{:.0f}')} % CPU use); perisif post "
             f"{_f(w.get('post', {}).get('wall_time_s'), '{:.1f}')} s"
             + (f"; deal.II {_f(w['deal.II'].get('wall_time_s'), '{:.1f}')} s" if "deal.II" in w else "")
             + (f" (CPU: {n['cpu']})" if n.get("cpu") else "") + ".")
    c = n.get("compare_u") or {}
    if c:
        L.append(f"Displacements, LAMMPS against perisif at t = {_f(c.get('time'))} s: max |Δu| / max |u| = "
                 f"{_f(c.get('u_max_rel_difference'), '{:.3e}')}, velocities {_f(c.get('v_max_rel_difference'), '{:.3e}')}"
                 + (f"; out of plane max |u_z| = {_f(c.get('uz_max_a'), '{:.3g}')} m (LAMMPS), "
                    f"{_f(c.get('uz_max_b'), '{:.3g}')} m (perisif) against max |u| = {_f(c.get('u_max'), '{:.3g}')} m"
                    if c.get("uz_max_a") is not None else "") + ".")
    r = n.get("replay") or {}
    if r:
        L.append(f"With LAMMPS' weighted volumes in perisif (they differ from perisif's by up to "
                 f"{_f(r.get('weighted_volume_max_change'), '{:.3g}')} where bonds cross the periodic boundary): "
                 f"max |Δu| / max |u| = {_f(r.get('u_max_rel_difference'), '{:.2e}')}, velocities "
                 f"{_f(r.get('v_max_rel_difference'), '{:.2e}')} over {len(r.get('frames', []))} dumps — round-off.")
    return L


def _header(n: dict) -> list[str]:
    q = n["quantity"]
    if n.get("times"):
        return ["code", "contour"] + [f"{q} at {t * 1e6:g} µs" for t in n["times"]]
    return ["code", "contour", f"{q} (last load step)"]


EXPLANATION = ("LAMMPS' peri/lps (FixPeriNeigh::setup) forms the weighted volume m_i from the stored reference "
               "positions x0_i − x0_j without the periodic image, so a bond across the periodic z boundary counts "
               "about L_z − |ξ_z| instead of |ξ_z|: m is too large within δ of the boundary and the slab is not "
               "uniform through its thickness. Its force and dilatation loops take the image; every other term — "
               "bonds, 1/|ξ|, the partial-volume rule (to 3e-12), the traction as a body force on the face layer, "
               "velocity Verlet with the same Δt — is perisif's.")


def section_html(inputs) -> str:
    fs = folders(inputs)
    if not fs:
        return ""
    parts = ["<h2 id=lammps>LAMMPS graded by the suite</h2>",
             "<p>The scene written for LAMMPS by <code>perisif_lammps_input</code>, run by LAMMPS and by perisif on the "
             "same Δt; LAMMPS' dumps through <code>perisif post</code> (the same J-integral); deal.II is the reference. "
             "Parentheses: |K| against deal.II's |K| on the same ring.</p>",
             f"<p class=small>{html.escape(EXPLANATION)}</p>"]
    for f in fs:
        n = crosscheck_numbers(f)
        parts.append(f"<h3>{html.escape(str(n.get('scene')))} — {html.escape(os.path.basename(f))}</h3><table><tr>"
                     + "".join(f"<th>{html.escape(h)}</th>" for h in _header(n)) + "</tr>"
                     + "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in _rows(n))
                     + "</table>")
        parts.append("<ul>" + "".join(f"<li>{html.escape(s)}</li>" for s in _summary_lines(n)) + "</ul>")
    return "\n".join(parts)


def section_markdown(inputs) -> list[str]:
    fs = folders(inputs)
    if not fs:
        return []
    L = ["", "## LAMMPS graded by the suite", "",
         "The scene written for LAMMPS by `perisif_lammps_input`, run by LAMMPS and by perisif on the same Δt; "
         "LAMMPS' dumps through `perisif post` (the same J-integral); deal.II is the reference. Parentheses: |K| "
         "against deal.II's |K| on the same ring (MPa m^½).", "", EXPLANATION, ""]
    for f in fs:
        n = crosscheck_numbers(f)
        h = _header(n)
        L += [f"### {n.get('scene')} — {os.path.basename(f)}", "", "| " + " | ".join(h) + " |",
              "|" + "---|" * len(h)]
        L += ["| " + " | ".join(row) + " |" for row in _rows(n)]
        L += [""] + [f"- {s}" for s in _summary_lines(n)] + [""]
    return L
