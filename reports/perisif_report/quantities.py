"""Derived quantities of a run that several figures need (from result.json and the resolved scene)."""
from __future__ import annotations

import math
from typing import Optional

import numpy as np


def contour_sides(run) -> list[Optional[float]]:
    """Side length (2r) of each J contour, in contour order."""
    last = ((run.result.get("jintegral") or {}).get("last")) or []
    sides = [c.get("side") for c in last]
    scene = (run.scene.get("jintegral") or {}).get("contours") or []
    n = max(len(sides), len(scene), len(run.history.contours()) if run.history else 0)
    out = []
    for i in range(n):
        if i < len(sides) and sides[i] is not None:
            out.append(float(sides[i]))
        elif i < len(scene):
            out.append(float(scene[i]))
        else:
            out.append(None)
    return out


def contour_label(run, i: int) -> str:
    sides = contour_sides(run)
    s = sides[i] if i < len(sides) else None
    return f"contour {i}: 2r = {s * 1e3:.4g} mm" if s is not None else f"contour {i}"


def sigma_nominal(run) -> Optional[float]:
    """The traction (or pressure) at load factor 1: max |value| over the scene's traction and
    pressure loads. None when the scene has none (then figures use the load factor)."""
    vals = [abs(float(l.get("value", 0))) for l in run.scene.get("load", []) or []
            if l.get("kind") in ("traction", "pressure") and l.get("value") is not None]
    vals = [v for v in vals if v > 0]
    return max(vals) if vals else None


def crack_length(run) -> Optional[float]:
    notches = (run.scene.get("geometry") or {}).get("notch") or []
    if notches:
        n = notches[0]
        length = math.dist(n["start"][:2], n["end"][:2])
        return 0.5 * length if n.get("tips") == "both" else length  # a centre crack: its half-length
    g = run.result.get("geometry") or {}
    return float(g["a"]) if "a" in g else None


def initial_tip(run) -> Optional[tuple]:
    notches = (run.scene.get("geometry") or {}).get("notch") or []
    if not notches:
        return None
    n = notches[0]
    tips = n.get("tips", "end")
    p = n["start"] if tips == "start" else n["end"]
    return float(p[0]), float(p[1])


def initiation_index(run) -> Optional[int]:
    """History row of crack initiation: the first row where the tip has advanced by Δx (the
    solver's own stop criterion), else the first row with a broken bond."""
    h = run.history
    if h is None:
        return None
    dx = float((run.result.get("model") or {}).get("dx") or (run.scene.get("discretization") or {}).get("dx") or 0)
    if h.has("tip/length") and dx > 0:
        idx = np.nonzero(np.nan_to_num(h.get("tip/length")) >= dx)[0]
        if len(idx):
            return int(idx[0])
    if h.has("bonds_broken"):
        idx = np.nonzero(np.nan_to_num(h.get("bonds_broken")) > 0)[0]
        if len(idx):
            return int(idx[0])
    return None


def pressure_loaded(run) -> bool:
    kinds = {l.get("kind") for l in run.scene.get("load", []) or []}
    return "pressure" in kinds and "traction" not in kinds


def fracture_enabled(run) -> bool:
    return bool((run.scene.get("fracture") or {}).get("enabled", True))


def load_axis(run):
    """(x values, label, factor-to-SI) of the quasi-static load axis: σ (or the crack-face
    pressure p) in MPa where the scene has one, else the load factor."""
    lf = run.history.get("load_factor")
    s = sigma_nominal(run)
    if s:
        return lf * s / 1e6, ("crack-face pressure p (MPa)" if pressure_loaded(run) else "applied stress σ (MPa)"), 1e6
    return lf, "load factor", 1.0


def _loads_signature(scene: dict) -> list:
    out = []
    for l in scene.get("load", []) or []:
        v = l.get("value")
        out.append((l.get("kind"), l.get("component"), round(float(v), 9) if v is not None else None,
                    l.get("profile", "step"), l.get("t0")))
    return sorted(out, key=str)


def _geometry_signature(scene: dict) -> tuple:
    g = scene.get("geometry") or {}
    notches = tuple((tuple(n.get("start", [])), tuple(n.get("end", []))) for n in g.get("notch", []) or [])
    return tuple(g.get("size", [])), tuple(g.get("origin", [0.0, 0.0])), notches


def same_problem(a, b, loads: bool = True) -> tuple:
    """(True, "") when runs a and b solve the same geometry (and loads), else (False, why).
    Used before drawing one run as the reference of another: a crack-path run (16.5 m/s) must
    not be compared with the 200 MPa SIF reference of the same case."""
    if not a.scene or not b.scene:
        return True, ""  # nothing to compare: trust the case name
    if _geometry_signature(a.scene) != _geometry_signature(b.scene):
        return False, "its geometry differs"
    if loads and _loads_signature(a.scene) != _loads_signature(b.scene):
        def show(s):
            return ", ".join(f"{k} {v:g}" if v is not None else str(k) for k, _, v, _, _ in s if k not in ("symmetry", "fixed"))
        return False, f"its loads differ ({show(_loads_signature(b.scene))} there, {show(_loads_signature(a.scene))} here)"
    return True, ""
