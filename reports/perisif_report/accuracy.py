"""Accuracy against cost from summary.json "accuracy_cost" (verification/cases/campaign.cpp):
one point per run (PD) or mesh level (deal.II) of a headline quantity, with its relative error
against the quantity's reference, the reference's own error (its finest level against the one
before), the variant and the cost.

From these points, per quantity:
- the cheapest point (by wall time) of each method whose |error| is within 1 % and within 5 %;
- for each PD family with at least two points that have an error, the observed order of the
  error against wall time and against dx: the least-squares slope of ln|error| against ln(wall
  time), and of ln|error| against ln(dx).
"""
from __future__ import annotations

import html
import math
import unicodedata
from dataclasses import dataclass, field
from typing import Optional

THRESHOLDS = (0.01, 0.05)  # |relative error| within which a variant counts as accurate
# |error| above this (1000 %: a diverged or meaningless run) is drawn at it and marked off scale,
# so that one such point does not flatten the rest of a chart or crowd a map's cell.
OFF_SCALE = 10.0
MIN_ORDER_POINTS = 2  # points a family needs before an observed order is fitted (two: their slope)

# The cost axes of the charts: (key, axis label). "size" is particles for PD and dofs for
# deal.II; "work" is bonds × steps (PD only: a deal.II level has neither).
COST_AXES = (("wall", "wall time (s)"), ("size", "particles (PD) or dofs (deal.II)"), ("work", "bonds × steps (PD)"))


@dataclass
class CostPoint:
    """One entry of summary.json "accuracy_cost"."""

    quantity: str
    run: str
    family: str
    method: str  # "pd" | "fem"
    level: str
    error: Optional[float]  # relative error against the reference; None when not measured
    reference: Optional[float]
    reference_error: Optional[float]
    reference_source: str
    dimension: Optional[int]
    dx: Optional[float]
    m: Optional[float]
    options: dict
    particles: Optional[float]
    bonds: Optional[float]
    steps: Optional[float]
    dofs: Optional[float]
    threads: Optional[int]
    wall_time_s: Optional[float]
    is_reference: bool = False  # the deal.II level that is the reference itself (no error)

    def why_not_drawn(self) -> str:
        """'' when the point can be drawn on log axes, else the reason."""
        if self.is_reference:
            return "the reference itself"
        if self.error is None:
            return "no error"
        if self.error == 0:
            return "zero error"
        if self.wall_time_s is None or self.wall_time_s <= 0:
            return "no wall time"
        return ""

    @property
    def drawn(self) -> bool:
        return not self.why_not_drawn()


class AccuracyInputError(ValueError):
    pass


def _number(v, where: str, key: str, allow_null: bool = True) -> Optional[float]:
    if v is None and allow_null:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise AccuracyInputError(f"{where}.{key}: expected a finite number{' or null' if allow_null else ''}, got {v!r}")
    return float(v)


def parse_points(raw, source: str = "summary.json") -> list[CostPoint]:
    """summary["accuracy_cost"] as CostPoints; AccuracyInputError names the entry and key of
    anything malformed."""
    if raw is None:
        return []
    if not isinstance(raw, list):
        raise AccuracyInputError(f"{source}: accuracy_cost: expected a list of points, got {type(raw).__name__}")
    out = []
    for i, p in enumerate(raw):
        where = f"{source}: accuracy_cost[{i}]"
        if not isinstance(p, dict):
            raise AccuracyInputError(f"{where}: expected an object, got {type(p).__name__}")
        for key in ("quantity", "run", "family"):
            if not isinstance(p.get(key), str) or not p.get(key):
                raise AccuracyInputError(f"{where}.{key}: expected a non-empty string, got {p.get(key)!r}")
        method = p.get("method")
        if method not in ("pd", "fem"):
            raise AccuracyInputError(f"{where}.method: expected \"pd\" or \"fem\", got {method!r}")
        v = p.get("variant") or {}
        if not isinstance(v, dict):
            raise AccuracyInputError(f"{where}.variant: expected an object, got {type(v).__name__}")
        dim = _number(v.get("dimension"), where, "variant.dimension")
        dx = _number(v.get("dx"), where, "variant.dx")
        m = _number(v.get("m"), where, "variant.m")
        if method == "fem":  # the campaign writes dx = m = 0 for deal.II
            dx = dx or None
            m = m or None
        threads = _number(p.get("threads"), where, "threads")
        out.append(CostPoint(
            quantity=p["quantity"], run=p["run"], family=p["family"], method=method, level=str(p.get("level") or ""),
            error=_number(p.get("error"), where, "error"), reference=_number(p.get("reference"), where, "reference"),
            reference_error=_number(p.get("reference_error"), where, "reference_error"),
            reference_source=str(p.get("reference_source") or ""),
            dimension=int(dim) if dim is not None else None, dx=dx, m=m, options=dict(v.get("options") or {}),
            particles=_number(p.get("particles"), where, "particles"), bonds=_number(p.get("bonds"), where, "bonds"),
            steps=_number(p.get("steps"), where, "steps"), dofs=_number(p.get("dofs"), where, "dofs"),
            threads=int(threads) if threads is not None else None,
            wall_time_s=_number(p.get("wall_time_s"), where, "wall_time_s"),
            is_reference=_flag(p.get("is_reference"), where, "is_reference")))
    return out


def _flag(v, where: str, key: str) -> bool:
    if v is None:
        return False
    if not isinstance(v, bool):
        raise AccuracyInputError(f"{where}.{key}: expected true or false, got {v!r}")
    return v


def cost(p: CostPoint, axis: str) -> Optional[float]:
    """The point's cost on one of COST_AXES (None where it has none): wall time, particles or
    dofs, bonds × steps."""
    if axis == "wall":
        v = p.wall_time_s
    elif axis == "size":
        v = p.particles if p.method == "pd" else p.dofs
    elif axis == "work":
        v = p.bonds * p.steps if p.method == "pd" and p.bonds and p.steps else None
    else:
        raise ValueError(f"unknown cost axis {axis!r}")
    return v if v is not None and v > 0 else None


def pareto_front(points: list, axis: str) -> list:
    """The drawn points that no other point beats on both cost and |error|, in order of cost:
    the least error that each cost buys."""
    ps = sorted((p for p in points if p.drawn and cost(p, axis) is not None),
                key=lambda p: (cost(p, axis), abs(p.error)))
    out, best = [], math.inf
    for p in ps:
        if abs(p.error) < best:
            out.append(p)
            best = abs(p.error)
    return out


def slope_against(points: list, axis: str) -> Optional[float]:
    """Least-squares slope of ln|error| against ln(cost) over the drawn points with that cost
    (None under MIN_ORDER_POINTS points or when the costs do not vary)."""
    ps = [p for p in points if p.drawn and cost(p, axis) is not None]
    if len(ps) < MIN_ORDER_POINTS:
        return None
    return ls_slope([math.log(cost(p, axis)) for p in ps], [math.log(abs(p.error)) for p in ps])


def slug(text: str) -> str:
    """An ASCII file-name form of a quantity: letters and digits lower-cased, Greek and other
    letters by their Unicode name ("σ" → "sigma", "µ" → "mu"), everything else one "_"."""
    out = []
    for ch in unicodedata.normalize("NFKD", text):
        if ch.isascii():
            out.append(ch.lower() if ch.isalnum() else "_")
        elif unicodedata.category(ch).startswith("L"):
            name = unicodedata.name(ch, "")
            out.append(name.split()[-1].lower() if name else "_")
        elif unicodedata.category(ch).startswith("M"):
            continue  # a combining accent left by NFKD
        else:
            out.append("_")
    s = "_".join(part for part in "".join(out).split("_") if part)
    return s or "quantity"


@dataclass
class Quantity:
    name: str
    slug: str
    points: list  # CostPoint, in summary order


def by_quantity(points: list) -> list[Quantity]:
    """Points grouped by quantity, in order of first appearance; each quantity gets a distinct
    slug (a later quantity whose slug is taken gets "-2", "-3", ...)."""
    out: dict = {}
    used: set = set()
    for p in points:
        if p.quantity not in out:
            base = slug(p.quantity)
            s, i = base, 2
            while s in used:
                s, i = f"{base}-{i}", i + 1
            used.add(s)
            out[p.quantity] = Quantity(p.quantity, s, [])
        out[p.quantity].points.append(p)
    return list(out.values())


def points_of(inputs) -> list[CostPoint]:
    return [p for c in inputs.campaigns for p in getattr(c, "accuracy_cost", [])]


def ls_slope(xs, ys) -> Optional[float]:
    """Least-squares slope of ys against xs; None when the xs do not vary."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx <= 1e-24 * max(1.0, mx * mx):
        return None
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


@dataclass
class FamilyOrder:
    family: str
    points: list  # CostPoint with an error, in order of wall time
    vs_wall: Optional[float]  # d ln|error| / d ln(wall time)
    vs_dx: Optional[float]  # d ln|error| / d ln(dx)


@dataclass
class QuantitySummary:
    quantity: Quantity
    cheapest: dict  # {(method, threshold): CostPoint or None}
    orders: list  # FamilyOrder, PD families with >= MIN_ORDER_POINTS drawn points
    not_drawn: list  # (CostPoint, reason)
    reference_errors: list = field(default_factory=list)  # distinct reference_error values


def cheapest_within(points: list, method: str, threshold: float) -> Optional[CostPoint]:
    """The point of `method` with the least wall time among those with |error| <= threshold
    (points without an error or a wall time never qualify); ties go to the run name."""
    ok = [p for p in points if p.method == method and p.error is not None and abs(p.error) <= threshold
          and p.wall_time_s is not None]
    return min(ok, key=lambda p: (p.wall_time_s, p.run, p.level)) if ok else None


def family_orders(points: list) -> list[FamilyOrder]:
    fams: dict = {}
    for p in points:
        if p.method == "pd" and p.drawn:
            fams.setdefault(p.family, []).append(p)
    out = []
    for fam, ps in fams.items():
        if len(ps) < MIN_ORDER_POINTS:
            continue
        ps = sorted(ps, key=lambda p: p.wall_time_s)
        vs_wall = slope_against(ps, "wall")
        with_dx = [p for p in ps if p.dx is not None and p.dx > 0]
        vs_dx = (ls_slope([math.log(p.dx) for p in with_dx], [math.log(abs(p.error)) for p in with_dx])
                 if len(with_dx) >= MIN_ORDER_POINTS else None)
        out.append(FamilyOrder(fam, ps, vs_wall, vs_dx))
    return out


def summarise(points: list) -> list[QuantitySummary]:
    out = []
    for q in by_quantity(points):
        cheapest = {(meth, t): cheapest_within(q.points, meth, t) for meth in ("pd", "fem") for t in THRESHOLDS}
        refs = []
        for p in q.points:
            if p.reference_error is not None and p.reference_error not in refs:
                refs.append(p.reference_error)
        out.append(QuantitySummary(q, cheapest, family_orders(q.points),
                                   [(p, p.why_not_drawn()) for p in q.points if not p.drawn], refs))
    return out


# ---------------------------------------------------------------------------------------------
# Rendering (index.html and summary.md)


def _g(v, digits=4) -> str:
    if v is None:
        return "—"
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.{digits}g}"


def _pct(e) -> str:
    return "—" if e is None else f"{abs(e) * 100:.3g} %"


def _dx(p) -> str:
    from .inputs import fmt_length

    return fmt_length(p.dx) if p.dx is not None else "—"


def _order(v) -> str:
    return "—" if v is None else f"{v:.3f}"


PD_COLS = ["run", "family", "Δx", "m", "dim.", "particles", "wall time (s)", "threads", "|error|"]


def variant_text(p) -> str:
    """Δx, m, dimension and the options of a PD point, or the level of a deal.II one."""
    if p.method == "fem":
        return p.level or p.run
    parts = [f"Δx = {_dx(p)}", f"m = {_g(p.m)}"]
    if p.dimension:
        parts.append(f"{p.dimension}D")
    # The point's own options (the contour size, ...); the run's scene overrides (dotted keys) are
    # in summary.json.
    parts += [f"{k} = {v}" for k, v in sorted(p.options.items()) if "." not in k]
    return ", ".join(parts)
FEM_COLS = ["run", "family", "level", "dofs", "wall time (s)", "threads", "|error|"]


def pd_cells(p) -> list[str]:
    return [p.run, p.family, _dx(p), _g(p.m), _g(p.dimension), _g(p.particles), _g(p.wall_time_s), _g(p.threads),
            _pct(p.error)]


def fem_cells(p) -> list[str]:
    return [p.run, p.family, p.level or "—", _g(p.dofs), _g(p.wall_time_s), _g(p.threads), _pct(p.error)]


def _not_drawn_text(s: QuantitySummary) -> str:
    return ", ".join(f"{p.run}{' ' + p.level if p.level else ''} ({why})" for p, why in s.not_drawn)


ORDER_TEXT = ("Observed order: the least-squares slope of ln|error| against ln(wall time) and against ln(Δx) over "
              f"a PD family's points with an error (families with at least {MIN_ORDER_POINTS} such points). "
              "A negative slope against wall time is error falling as cost grows; a slope p against Δx is "
              "error ∝ Δx^p.")


def _e(s) -> str:
    return html.escape(str(s), quote=True)


def table_html(summaries: list, figures: dict) -> str:
    """figures: {quantity name: FigureRecord} for the link column."""
    if not summaries:
        return ""
    h = ["<h2 id=accuracy-cost>Accuracy against cost</h2>",
         "<p class=small>For each quantity of summary.json <code>accuracy_cost</code>, the cheapest variant (least "
         "wall time) of each method whose |relative error| against the quantity's reference is within 1 % and "
         "within 5 %; “none” where no point of that method meets the threshold. Points without an error never "
         "qualify.</p>",
         "<table><tr><th rowspan=2>quantity</th><th rowspan=2>|error| ≤</th>"
         f"<th colspan={len(PD_COLS)}>PD: cheapest within</th><th colspan={len(FEM_COLS)}>deal.II: cheapest within</th></tr><tr>"
         + "".join(f"<th>{_e(c)}</th>" for c in PD_COLS + FEM_COLS) + "</tr>"]
    for s in summaries:
        fig = figures.get(s.quantity.name)
        qcell = _e(s.quantity.name) + (f'<br><span class=small><a href="#{_e(fig.anchor)}">figure</a></span>' if fig else "")
        if s.not_drawn:
            qcell += f"<br><span class=small>not drawn: {_e(_not_drawn_text(s))}</span>"
        for i, t in enumerate(THRESHOLDS):
            row = [f"<tr>"]
            if i == 0:
                row.append(f"<td rowspan={len(THRESHOLDS)}>{qcell}</td>")
            row.append(f"<td class=num>{t * 100:g} %</td>")
            for meth, cells, cols in (("pd", pd_cells, PD_COLS), ("fem", fem_cells, FEM_COLS)):
                p = s.cheapest[(meth, t)]
                if p is None:
                    row.append(f"<td colspan={len(cols)} class=na>none</td>")
                else:
                    row += [f"<td{' class=num' if j > 1 else ''}>{_e(c)}</td>" for j, c in enumerate(cells(p))]
            h.append("".join(row) + "</tr>")
    h.append("</table>")
    orders = [(s, o) for s in summaries for o in s.orders]
    h.append(f"<h3>Observed order of the PD error</h3><p class=small>{_e(ORDER_TEXT)}</p>")
    if orders:
        h.append("<table><tr><th>quantity</th><th>family</th><th>points</th><th>Δx</th><th>wall time (s)</th>"
                 "<th>|error|</th><th>order against wall time</th><th>order against Δx</th></tr>")
        for s, o in orders:
            h.append(f"<tr><td>{_e(s.quantity.name)}</td><td>{_e(o.family)}</td><td class=num>{len(o.points)}</td>"
                     f"<td class='num list'>{_e(', '.join(_dx(p) for p in o.points))}</td>"
                     f"<td class='num list'>{_e(', '.join(_g(p.wall_time_s) for p in o.points))}</td>"
                     f"<td class='num list'>{_e(', '.join(_pct(p.error) for p in o.points))}</td>"
                     f"<td class=num>{_order(o.vs_wall)}</td><td class=num>{_order(o.vs_dx)}</td></tr>")
        h.append("</table>")
    else:
        h.append(f"<p>No PD family has {MIN_ORDER_POINTS} points with an error.</p>")
    return "\n".join(h)


def _md(s) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def table_markdown(summaries: list, figures: dict) -> list[str]:
    if not summaries:
        return []
    L = ["## Accuracy against cost", "",
         "For each quantity of summary.json `accuracy_cost`, the cheapest variant (least wall time) of each method "
         "whose |relative error| against the quantity's reference is within 1 % and within 5 %; \"none\" where no "
         "point of that method meets the threshold.", "",
         "| quantity | \\|error\\| ≤ | " + " | ".join(_md(f"PD {c}") for c in PD_COLS) + " | "
         + " | ".join(_md(f"deal.II {c}") for c in FEM_COLS) + " |",
         "|---|---:|" + "---|" * (len(PD_COLS) + len(FEM_COLS))]
    for s in summaries:
        for t in THRESHOLDS:
            cells = [s.quantity.name, f"{t * 100:g} %"]
            for meth, fn, cols in (("pd", pd_cells, PD_COLS), ("fem", fem_cells, FEM_COLS)):
                p = s.cheapest[(meth, t)]
                cells += fn(p) if p is not None else ["none"] + ["—"] * (len(cols) - 1)
            L.append("| " + " | ".join(_md(c) for c in cells) + " |")
    L.append("")
    for s in summaries:
        fig = figures.get(s.quantity.name)
        line = f"- {_md(s.quantity.name)}"
        if fig:
            line += f": [figure]({fig.files['png']})"
        if s.not_drawn:
            line += f"; not drawn: {_md(_not_drawn_text(s))}"
        L.append(line)
    L += ["", "### Observed order of the PD error", "", ORDER_TEXT, ""]
    orders = [(s, o) for s in summaries for o in s.orders]
    if orders:
        L += ["| quantity | family | points | Δx | wall time (s) | \\|error\\| | order against wall time | order against Δx |",
              "|---|---|---:|---:|---:|---:|---:|---:|"]
        for s, o in orders:
            L.append(f"| {_md(s.quantity.name)} | {_md(o.family)} | {len(o.points)} | "
                     f"{', '.join(_dx(p) for p in o.points)} | {', '.join(_g(p.wall_time_s) for p in o.points)} | "
                     f"{', '.join(_pct(p.error) for p in o.points)} | {_order(o.vs_wall)} | {_order(o.vs_dx)} |")
    else:
        L.append(f"No PD family has {MIN_ORDER_POINTS} points with an error.")
    L.append("")
    return L
