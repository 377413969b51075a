"""Reference values the report draws beside the results: analytical formulas and the paper's
numbers, each with its source (docs/scenes.md).

A *reference* decides nothing here: pass/fail comes from the campaign's summary.json checks. These
lines are plotted so that a reader sees the result against the FE solution, the handbook formulas
and what the paper reported.  Every entry names where it comes from.

Adding a case: write a function ``refs_<case>(run) -> CaseReferences`` and put it in CASES (or
call ``register_case``); figure builders ask ``for_case(case, run)`` and draw what they find.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Optional

MPA = 1e6
US = 1e-6


@dataclass
class Line:
    """A reference drawn in a figure.

    kind "slope": K = value * x (x the applied stress, K in Pa m^0.5), i.e. value = F sqrt(pi a).
    kind "hline"/"vline": a constant on the y / x axis (SI units of the quantity).
    kind "point": (x, value) marker.
    kind "ray": a straight crack direction from `origin`, `value` the angle in degrees.
    """

    label: str
    source: str
    kind: str
    value: float
    quantity: str  # which figure axis it belongs to: "K_I_vs_sigma", "K_I", "K_II", "time",
    #                "tip_speed", "crack_angle", "F"
    x: Optional[float] = None
    origin: Optional[tuple] = None
    style: str = "--"
    is_paper: bool = False  # the paper's number: a comparison, never a tolerance
    from_summary: bool = False  # passed in summary.json "reference_lines"


@dataclass
class CaseReferences:
    case: str
    lines: list = field(default_factory=list)
    notes: list = field(default_factory=list)  # assumptions stated with every figure of the case

    def of(self, quantity: str) -> list:
        return [l for l in self.lines if l.quantity == quantity]


# ---------------------------------------------------------------------------------------------
# Formulas


def tada_edge_crack_F(alpha: float) -> float:
    """Tada, Paris & Irwin, The Stress Analysis of Cracks Handbook (2000), single edge crack in a
    strip under remote tension, bending not constrained; 'better than 0.5 % for any a/b'.
    1.3667 at a/b = 0.2 (docs/scenes.md section 1). The C++ programs use mechanics::tada_edge_factor
    (mechanics/src/geometry_factors.cpp), the same expression."""
    x = math.pi * alpha / 2
    return math.sqrt(math.tan(x) / x) * (0.752 + 2.02 * alpha + 0.37 * (1 - math.sin(x)) ** 3) / math.cos(x)


def brown_srawley_F(alpha: float) -> float:
    """Brown & Srawley (ASTM STP 410, 1966) polynomial for the single edge notched strip in
    tension, valid for a/W <= 0.6; 1.3707 at a/W = 0.2 (docs/scenes.md section 1)."""
    return 1.12 - 0.231 * alpha + 10.55 * alpha**2 - 21.72 * alpha**3 + 30.39 * alpha**4


def paper_tangent_F(alpha: float) -> float:
    """The paper's second formula (section 3.1): K = sigma sqrt(pi a) sqrt((2W/(pi a)) tan(pi a/(2W)))
    (the finite-width tangent correction, exact for a periodic array of cracks, not this plate)."""
    x = math.pi * alpha / 2
    return math.sqrt(math.tan(x) / x)


def centre_crack_partial_pressure_factor(a: float, b: float) -> float:
    """K_I / p for a centre crack of half-length a with pressure p on |x| < b of both faces:
    K_I = 2 p sqrt(a/pi) arcsin(b/a) (Tada handbook, crack-face loading; docs/scenes.md section 3:
    0.7236 m^0.5 for a = 1.5 m, b = 0.75 m)."""
    return 2 * math.sqrt(a / math.pi) * math.asin(min(b / a, 1.0))


def elastic_speeds(E: float, nu: float, rho: float, plane_strain: bool = True) -> dict:
    """Dilatational, shear and Rayleigh wave speeds. c_R solves the Rayleigh equation
    (2 - k^2)^2 = 4 sqrt(1 - k^2) sqrt(1 - k^2 c_s^2/c_d^2), k = c/c_s, by bisection."""
    mu = E / (2 * (1 + nu))
    if plane_strain:
        lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    else:
        lam = E * nu / (1 - nu**2)
    c_d = math.sqrt((lam + 2 * mu) / rho)
    c_s = math.sqrt(mu / rho)
    r = (c_s / c_d) ** 2

    def f(k):
        return (2 - k * k) ** 2 - 4 * math.sqrt(1 - k * k) * math.sqrt(1 - k * k * r)

    lo, hi = 0.5, 0.999999
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return {"c_d": c_d, "c_s": c_s, "c_R": 0.5 * (lo + hi) * c_s}


# ---------------------------------------------------------------------------------------------
# Per case


def _notch(scene: dict) -> Optional[dict]:
    notches = (scene.get("geometry") or {}).get("notch") or []
    return notches[0] if notches else None


def _crack_length_and_width(scene: dict):
    n = _notch(scene)
    geo = scene.get("geometry") or {}
    if not n or "size" not in geo:
        return None, None
    a = math.dist(n["start"][:2], n["end"][:2])
    return a, float(geo["size"][0])


def refs_edge_crack(run) -> CaseReferences:
    """Quasi-static edge crack (docs/scenes.md section 1; paper section 3.1, Fig. 5)."""
    c = CaseReferences("edge_crack")
    a, W = _crack_length_and_width(run.scene) if run is not None else (None, None)
    if a is None:
        a, W = 0.04, 0.2  # docs/scenes.md section 1
    alpha = a / W
    root = math.sqrt(math.pi * a)
    tag = f"a = {a * 1e3:g} mm, W = {W * 1e3:g} mm"
    c.lines += [
        Line(f"Tada long strip F = {tada_edge_crack_F(alpha):.4f}",
             f"Tada, Paris & Irwin (2000), single edge crack in a long strip, {tag}",
             "slope", tada_edge_crack_F(alpha) * root, "K_I_vs_sigma", style="-."),
        Line("paper: 1.12 σ√(πa)", "paper section 3.1 (edge crack in a half-plane)",
             "slope", 1.12 * root, "K_I_vs_sigma", style=":", is_paper=True),
        Line(f"paper: σ√(πa)√((2W/πa)tan(πa/2W)), F = {paper_tangent_F(alpha):.4f}",
             f"paper section 3.1 (tangent width correction), {tag}",
             "slope", paper_tangent_F(alpha) * root, "K_I_vs_sigma", style=(0, (5, 2, 1, 2)), is_paper=True),
        Line("paper: K_I at initiation 1.2892 MPa√m", "paper section 3.1, Fig. 5",
             "hline", 1.2892 * MPA, "K_I", style=":", is_paper=True),
        Line("K_f = 1.26 MPa√m (input toughness)", "paper section 3.1; assumed Case 1 material",
             "hline", 1.26 * MPA, "K_I", style="--"),
        # The same factors as F values for the FE convergence figure.
        Line(f"Tada long strip {tada_edge_crack_F(alpha):.4f}", "Tada, Paris & Irwin (2000)",
             "hline", tada_edge_crack_F(alpha), "F", style="-."),
        Line(f"Brown–Srawley {brown_srawley_F(alpha):.4f}", "Brown & Srawley (1966)",
             "hline", brown_srawley_F(alpha), "F", style=":"),
        Line("paper: 1.12 (half-plane)", "paper section 3.1", "hline", 1.12, "F", style=":", is_paper=True),
        Line(f"paper: tangent {paper_tangent_F(alpha):.4f}", "paper section 3.1", "hline",
             paper_tangent_F(alpha), "F", style=(0, (5, 2, 1, 2)), is_paper=True),
    ]
    c.notes += [
        "The reference for this plate is the converged deal.II solution of the same scene; the "
        "handbook and paper formulas are for other geometries and are drawn as the paper did.",
        "Material: assumed 'Case 1' (E = 30.2 GPa, ν = 0.25, K_f = 1.26 MPa√m; the paper's Table 1 "
        "is missing from our copy). K/σ does not depend on it.",
    ]
    return c


def refs_edge_crack_long_strip(run) -> CaseReferences:
    """Long strip (H/W >= 6) check of the deal.II program against Tada (docs/scenes.md section 1)."""
    c = refs_edge_crack(run)
    c.case = "edge_crack_long_strip"
    c.lines = [l for l in c.lines if not l.is_paper and l.quantity in ("F", "K_I_vs_sigma")]
    c.notes = ["A long strip must reproduce Tada's F within 0.3 % (docs/scenes.md section 1)."]
    return c


def refs_kalthoff_winkler(run) -> CaseReferences:
    """Kalthoff–Winkler (docs/scenes.md section 2; paper section 3.2, Figs. 6–13)."""
    c = CaseReferences("kalthoff_winkler")
    mat = (run.scene.get("material") if run is not None else None) or {}
    E, nu, rho = float(mat.get("E", 190e9)), float(mat.get("nu", 0.3)), float(mat.get("rho", 8000.0))
    plane = ((run.scene.get("discretization") or {}).get("plane", "strain")) if run is not None else "strain"
    s = elastic_speeds(E, nu, rho, plane != "stress")
    a, _ = _crack_length_and_width(run.scene) if run is not None else (None, None)
    a = a if a is not None else 0.05
    c.lines += [
        Line(f"P front at tip a/c_d = {a / s['c_d'] / US:.2f} µs",
             f"c_d = {s['c_d']:.1f} m/s from E, ν, ρ (plane {plane}); docs/scenes.md section 2",
             "vline", a / s["c_d"], "time", style=":"),
        Line("Rayleigh wave along the notch face ≈ 17.8 µs", "docs/scenes.md section 2 (timeline at the tip)",
             "vline", 17.8 * US, "time", style=":"),
        Line("paper: wave at tip ≈ 7.5 µs", "paper section 3.2", "vline", 7.5 * US, "time",
             style="--", is_paper=True),
        Line("paper: initiation ≈ 23 µs", "paper section 3.2", "vline", 23 * US, "time",
             style="--", is_paper=True),
        Line(f"c_R = {s['c_R']:.0f} m/s", "Rayleigh equation for E, ν, ρ of the scene",
             "hline", s["c_R"], "tip_speed", style="-."),
        Line("paper: 1725 m/s (≈ 0.6 c_R)", "paper section 3.2", "hline", 1725.0, "tip_speed",
             style="--", is_paper=True),
        Line("XFEM 1800 m/s", "paper section 3.2 (quoted)", "hline", 1800.0, "tip_speed", style=":"),
        Line("DEM 1600 m/s", "paper section 3.2 (quoted)", "hline", 1600.0, "tip_speed", style=":"),
        Line("paper: 68°", "paper section 3.2", "ray", 68.0, "crack_angle", style="--", is_paper=True),
        Line("paper: 70° (experiment ≈ 70°)", "paper section 3.2; Kalthoff & Winkler experiment",
             "ray", 70.0, "crack_angle", style=":", is_paper=True),
    ]
    c.notes += [
        "The reference up to initiation is the converged deal.II elastodynamic run of the same "
        "half-geometry (stationary crack). Do not expect a K_II peak at 17.8 µs (docs/scenes.md section 2).",
        "The 200 MPa Heaviside traction is the SIF-study load; 16.5 m/s is the crack-path load. "
        "The sign of K_II depends on the crack axes.",
        f"Maraging steel 18Ni300: E = {E / 1e9:g} GPa, ν = {nu:g}, ρ = {rho:g} kg/m³; G_c is a scene parameter.",
    ]
    return c


def refs_pressurized_crack(run) -> CaseReferences:
    """Crack-face pressure and loading rate (docs/scenes.md section 3; paper section 4)."""
    c = CaseReferences("pressurized_crack")
    factor = centre_crack_partial_pressure_factor(1.5, 0.75)
    c.lines += [
        Line(f"static K_I = {factor:.4f} p m^½", "2p√(a/π) arcsin(b/a), a = 1.5 m, b = 0.75 m (docs/scenes.md §3)",
             "slope", factor, "K_I_vs_sigma", style="-."),
        Line("paper (t0 = 10 ms): K_Icr = 1.53 MPa√m", "paper section 4", "hline", 1.53 * MPA, "K_I",
             style="--", is_paper=True),
        Line("paper (t0 = 10 ms): running K_Id ≈ 1.35 MPa√m", "paper section 4", "hline", 1.35 * MPA,
             "K_I", style=":", is_paper=True),
        Line("paper: first bond breaks 2.0 ms", "paper section 4 (t0 = 10 ms)", "vline", 2.0e-3, "time",
             style=":", is_paper=True),
        Line("paper: initiation 2.3 ms", "paper section 4 (t0 = 10 ms)", "vline", 2.3e-3, "time",
             style="--", is_paper=True),
        Line("paper: v = 880 m/s", "paper section 4 (t0 = 10 ms)", "hline", 880.0, "tip_speed",
             style="--", is_paper=True),
        Line(f"static K_I = {factor:.4f} p(t) m^½", "2p√(a/π) arcsin(b/a), a = 1.5 m, b = 0.75 m (docs/scenes.md §3)",
             "static_pressure", factor, "K_I", style="-."),
    ]
    c.notes += ["Centre crack along x through the centre and the 0.5 tip weakening are assumptions "
                "(the paper's figure is missing; docs/scenes.md section 3)."]
    return c


CASES: dict[str, Callable] = {
    "edge_crack": refs_edge_crack,
    "edge_crack_long_strip": refs_edge_crack_long_strip,
    "kalthoff_winkler": refs_kalthoff_winkler,
    # The crack-path scene (16.5 m/s); in a campaign its runs belong to case kalthoff_winkler.
    "kalthoff_winkler_impact": refs_kalthoff_winkler,
    "pressurized_crack": refs_pressurized_crack,
}

# Other names for the same case (the campaign's case names are the keys of CASES).
ALIASES = {"kalthoff": "kalthoff_winkler", "crack_face_pressure": "pressurized_crack",
           "crack_pressure": "pressurized_crack"}


def register_case(name: str, fn: Callable) -> None:
    CASES[name] = fn


def canonical_case(case: Optional[str]) -> Optional[str]:
    if case is None:
        return None
    return ALIASES.get(case, case)


def for_case(case: Optional[str], run=None, extra: Optional[list] = None) -> CaseReferences:
    """References of `case` (empty for an unknown case) plus `extra` lines (from summary.json)."""
    fn = CASES.get(canonical_case(case) or "")
    refs = fn(run) if fn else CaseReferences(case or "")
    for e in extra or []:
        refs.lines.append(e)
    return refs


def lines_from_summary(entries: list, case: str) -> list:
    """Reference lines a campaign passes in summary.json under "reference_lines":
    [{"case", "quantity" ("K_I_vs_sigma" | "F" | "K_I" | "K_II" | "time" | "tip_speed"),
      "kind" ("slope" | "hline" | "vline", optional), "value", "label", "source"}].
    A "F" entry also gives the K_I-against-sigma slope F sqrt(pi a) (done by the builder)."""
    out = []
    for e in entries or []:
        if canonical_case(e.get("case")) != canonical_case(case):
            continue
        q = e.get("quantity", "K_I_vs_sigma")
        kind = e.get("kind") or ("slope" if q == "K_I_vs_sigma" else "hline")
        out.append(Line(str(e.get("label", q)), str(e.get("source", "summary.json")), kind,
                        float(e["value"]), q, style="-", is_paper=bool(e.get("paper", False)),
                        from_summary=True))
    return out
