"""The pressurized crack's loading-rate study (paper §4, Figs. 18–19, Table 2) drawn from the
full campaign's summary.json "studies" tables:

    rate_study_{3d,2d}_dx<dx in mm>mm   one row per ramp, parameter P0/t0 (MPa/ms)
    tip_weakening_{3d,2d}_t0_<t0>ms     one row per S0*/S0
    stiff_material_{3d,2d}              rows "30.2 GPa, 10 ms", "302 GPa, 1 ms", …

(verification/cases/pressurized_crack.cpp rate_table, verification/studies/tip_weakening.cpp and
stiff_material.cpp with study_support.cpp kMetricColumns). Three figures — Fig. 18 with its
companion panels, Fig. 19a, Fig. 19b — and a side-by-side Table 2 (the slab's finest spacing,
2D's finest, the paper). A quick campaign has none of these tables: then nothing is drawn.

The paper's numbers are the ones its text gives (§4; the figures themselves are missing from our
copy, docs/scenes.md §3); each is listed with its source. The paper's peridynamic results are a
comparison, not a tolerance.
"""
from __future__ import annotations

import html
import math
import re
from dataclasses import dataclass, field
from typing import Optional

from . import plotting as P
from .build import FigureRecord
from .registry import Plot

# Column names of the C++ tables (rate_table and kMetricColumns).
FIRST_BOND, T_I, DT_F = "first bond (ms)", "t_i (ms)", "Δt_f (ms)"
K_ICR, K_ID, SPEED = "K_Icr (MPa√m)", "mean K_Id (MPa√m)", "speed (m/s)"
BRANCH = "branch flag (ms)"

RATE_NAME = re.compile(r"^rate_study_(3d|2d)_dx([0-9.]+)mm$")
TIP_NAME = re.compile(r"^tip_weakening_(3d|2d)_t0_([0-9.]+)ms$")
STIFF_NAME = re.compile(r"^stiff_material_(3d|2d)$")
STIFF_ROW = re.compile(r"^\s*([0-9.]+)\s*GPa,\s*([0-9.]+)\s*ms\s*$")

MODEL_NAME = {"3d": "3D slab", "2d": "2D plane strain"}
# P0 = 10 MPa (docs/scenes.md §3; pressurized_crack.cpp Pressurized::rate): P0/t0 in MPa/ms.
P0_MPA = 10.0
BASE_E_GPA = 30.2  # the assumed Case 1 material (docs/scenes.md §4); the stiff one is 302 GPa


# --- the paper's numbers ------------------------------------------------------------------
@dataclass(frozen=True)
class PaperValue:
    column: str
    rate: float  # MPa/ms
    value: float
    source: str


FIG16 = "paper §4, Fig. 16 (t0 = 10 ms, 1 MPa/ms)"
TABLE2 = "paper §4, text on Fig. 18 and Table 2"
PAPER_VALUES = [
    # pressurized_crack.cpp Pressurized::paper_* (the t0 = 10 ms run)
    PaperValue(FIRST_BOND, 1.0, 2.0, FIG16 + ": first bond breaks at 2.0 ms"),
    PaperValue(T_I, 1.0, 2.3, FIG16 + ": initiation at 2.3 ms"),
    PaperValue(K_ICR, 1.0, 1.53, FIG16 + ": K_Icr = 1.53 MPa√m"),
    PaperValue(K_ID, 1.0, 1.35, FIG16 + ": running K_Id ≈ 1.35 MPa√m"),
    PaperValue(SPEED, 1.0, 880.0, FIG16 + ": v_c = 880 m/s"),
    # the rate study's text
    PaperValue(DT_F, 0.1, 8.0, TABLE2 + ": Δt_f = 8 ms at 0.1 MPa/ms"),
    PaperValue(DT_F, 1.0, 0.6, TABLE2 + ": Δt_f = 0.6 ms at 1 MPa/ms"),
    PaperValue(DT_F, 10.0, 0.2, TABLE2 + ": Δt_f = 0.2 ms at 10 MPa/ms"),
    PaperValue(SPEED, 0.1, 360.0, TABLE2 + ": 360 m/s at 0.1 MPa/ms"),
]
PAPER_BRANCHING_RATE = 2.5  # MPa/ms, "branching for all loading rates above 2.5 MPa/ms"
PAPER_INSENSITIVE_RATE = 5.0  # MPa/ms, K_Icr insensitive while t_i is ≈ 1 ms or more
PAPER_ENERGY_ARRIVAL_MS = 0.7  # "t0 is approximately constant at 0.7 ms"
PAPER_SPEED_FRACTION = 0.55  # of c_R at 2.5 MPa/ms
PAPER_KF = 1.26  # MPa√m, the input toughness (paper §3.1; assumed for §4's material, docs/scenes.md §4)
PAPER_TIP_RATIO = 0.5  # S0*/S0 of the paper's t0 = 10 ms run


def paper_values(column: str) -> list[PaperValue]:
    return [p for p in PAPER_VALUES if p.column == column]


def rayleigh_speed() -> float:
    """c_R of the assumed Case 1 material (E = 30.2 GPa, ν = 0.25, ρ = 2500 kg/m³; docs/scenes.md §4)."""
    from .references import elastic_speeds

    return elastic_speeds(BASE_E_GPA * 1e9, 0.25, 2500.0)["c_R"]


# --- reading the tables -------------------------------------------------------------------
def _num(v) -> float:
    if isinstance(v, bool) or v is None:
        return math.nan
    try:
        x = float(v)
    except (TypeError, ValueError):
        return math.nan
    return x if math.isfinite(x) else math.nan


def _column(table: dict, name: str) -> list[float]:
    cols = list(table.get("columns") or [])
    rows = table.get("rows") or []
    if name not in cols:
        return [math.nan] * len(rows)
    i = cols.index(name)
    out = []
    for r in rows:
        vals = r.get("values") or []
        out.append(_num(vals[i]) if i < len(vals) else math.nan)
    return out


@dataclass
class Series:
    """One study table as numbers: x per row and each column."""
    name: str
    model: str  # "3d" | "2d"
    x: list
    cols: dict
    branched: list  # per row: True / False, None for a row without values
    dx: Optional[float] = None  # m (rate study)
    t0_ms: Optional[float] = None  # tip weakening
    stiff: Optional[bool] = None  # stiff material (one material per Series)
    finest: bool = False

    def col(self, name):
        return self.cols.get(name) or [math.nan] * len(self.x)


def _series(table: dict, model: str, x: list, **kw) -> Series:
    cols = {c: _column(table, c) for c in table.get("columns") or []}
    rows = table.get("rows") or []
    br = cols.get(BRANCH) or [math.nan] * len(rows)
    # None where the row has no value at all (a missing or failed run): not known to be single.
    branched = [None if not any(math.isfinite(v) for vs in cols.values() for v in [vs[i]])
                else ("branched" in str(r.get("note", ""))) or math.isfinite(b)
                for i, (r, b) in enumerate(zip(rows, br))]
    return Series(name=str(table.get("name")), model=model, x=x, cols=cols, branched=branched, **kw)


def _by_name(tables, pattern):
    for t in tables:
        m = pattern.match(str(t.get("name", "")))
        if m and t.get("rows"):
            yield t, m


def rate_series(tables) -> list[Series]:
    """The rate study, slab first, coarse to fine; the finest of each model flagged."""
    out = []
    for t, m in _by_name(tables, RATE_NAME):
        x = [_num(r.get("parameter")) for r in t["rows"]]
        out.append(_series(t, m.group(1), x, dx=float(m.group(2)) * 1e-3))
    out.sort(key=lambda s: (s.model != "3d", -s.dx))
    for model in ("3d", "2d"):
        mine = [s for s in out if s.model == model]
        if mine:
            min(mine, key=lambda s: s.dx).finest = True
    return out


def tip_series(tables) -> list[Series]:
    out = []
    for t, m in _by_name(tables, TIP_NAME):
        x = [_num(r.get("parameter")) for r in t["rows"]]
        out.append(_series(t, m.group(1), x, t0_ms=float(m.group(2))))
    out.sort(key=lambda s: (s.model != "3d", -s.t0_ms))
    return out


def stiff_series(tables) -> list[Series]:
    """One Series per model and material, x = P0/t0 (MPa/ms)."""
    out = []
    for t, m in _by_name(tables, STIFF_NAME):
        for stiff in (False, True):
            keep, x = [], []
            for i, r in enumerate(t["rows"]):
                mm = STIFF_ROW.match(str(r.get("parameter", "")))
                if not mm:
                    continue
                if (float(mm.group(1)) > BASE_E_GPA * 1.5) != stiff:
                    continue
                keep.append(i)
                x.append(P0_MPA / float(mm.group(2)))
            if not keep:
                continue
            sub = dict(t, rows=[t["rows"][i] for i in keep])
            out.append(_series(sub, m.group(1), x, stiff=stiff))
    out.sort(key=lambda s: (s.model != "3d", s.stiff))
    return out


# --- drawing ------------------------------------------------------------------------------
SLAB_COLOURS = ["#9ecae1", "#4292c6", "#08306b"]  # coarse to fine
TWO_D_COLOURS = ["#fcae91", "#ef3b2c", "#67000d"]


def _style(s: Series, i: int, n: int) -> dict:
    colours = SLAB_COLOURS if s.model == "3d" else TWO_D_COLOURS
    c = colours[min(len(colours) - 1, i + len(colours) - n)] if n <= len(colours) else colours[i % len(colours)]
    return dict(color=c, linestyle="-" if s.model == "3d" else "--", marker="o" if s.model == "3d" else "s",
                linewidth=2.0 if s.finest else 1.1, markersize=5.5 if s.finest else 3.5,
                markerfacecolor=c if s.finest else "white")


def _label(s: Series) -> str:
    return f"{MODEL_NAME[s.model]}, dx = {s.dx:g} m" + (" (finest)" if s.finest else "")


def _finite_xy(x, y):
    pts = [(a, b) for a, b in zip(x, y) if math.isfinite(a) and math.isfinite(b) and a > 0]
    return [a for a, _ in pts], [b for _, b in pts]


def _plot_series(ax, s: Series, y, style, label):
    xs, ys = _finite_xy(s.x, y)
    if not xs:
        return False
    ax.plot(xs, ys, label=label, **style)
    bx = [a for a, b, br in zip(s.x, y, s.branched) if br and math.isfinite(a) and math.isfinite(b) and a > 0]
    by = [b for a, b, br in zip(s.x, y, s.branched) if br and math.isfinite(a) and math.isfinite(b) and a > 0]
    if bx:
        ax.plot(bx, by, linestyle="none", marker="o", markersize=11, markerfacecolor="none",
                markeredgecolor="black", markeredgewidth=0.9)
    return True


def _paper_points(ax, column):
    pv = paper_values(column)
    if not pv:
        return False
    ax.plot([p.rate for p in pv], [p.value for p in pv], linestyle="none", marker="*", markersize=11,
            color=P.PAPER_COLOR, markeredgecolor="black", markeredgewidth=0.5, label="paper §4 (text)", zorder=5)
    return True


def _branching_band(ax):
    """Shade the rates above the paper's branching rate, inside the data's own x range."""
    lo, hi = ax.get_xlim()
    if hi > PAPER_BRANCHING_RATE:
        ax.axvspan(PAPER_BRANCHING_RATE, hi, color=P.PAPER_COLOR, alpha=0.08, lw=0)
        ax.set_xlim(lo, hi)


def _plain_log(ax, which="xy"):
    """Log axes labelled 0.1, 1, 10 (and 2, 5 between where the range is under two decades)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for name in which:
        axis = ax.xaxis if name == "x" else ax.yaxis
        if axis.get_scale() != "log":
            continue
        lo, hi = (ax.get_xlim() if name == "x" else ax.get_ylim())
        axis.set_major_formatter(fmt)
        axis.set_minor_locator(LogLocator(base=10, subs=(2.0, 5.0)))
        axis.set_minor_formatter(fmt if lo > 0 and hi / lo < 100 else NullFormatter())


def _no_data(ax):
    ax.text(0.5, 0.5, "no finite values", transform=ax.transAxes, ha="center", va="center", fontsize=8,
            color="#777777")


def fig18(series: list[Series]) -> Plot:
    """K_Icr, t_i, Δt_f, speed and mean K_Id against P0/t0, and K_Icr against t_i (Fig. 18's axes)."""
    fig, ax = P.figure(2, 3, w=13.0, h=7.6)
    panels = [(ax[0][0], K_ICR), (ax[0][1], T_I), (ax[0][2], DT_F), (ax[1][0], SPEED), (ax[1][1], K_ID)]
    counts = {m: sum(1 for s in series if s.model == m) for m in ("3d", "2d")}
    idx = {m: 0 for m in ("3d", "2d")}
    styles = []
    for s in series:
        styles.append(_style(s, idx[s.model], counts[s.model]))
        idx[s.model] += 1
    for a, column in panels:
        drawn = False
        for s, st in zip(series, styles):
            drawn |= _plot_series(a, s, s.col(column), st, _label(s))
        _paper_points(a, column)
        if not drawn:
            _no_data(a)
        a.set_xscale("log")
        _branching_band(a)
        a.set_xlabel("loading rate P0/t0 (MPa/ms)")
        a.set_ylabel(column)
    ax[0][0].axhline(PAPER_KF, color=P.REF_COLOR, linestyle=":", linewidth=1.0,
                     label=f"K_f = {PAPER_KF} MPa√m (input toughness)")
    ax[0][0].axvline(PAPER_INSENSITIVE_RATE, color=P.PAPER_COLOR, linestyle="-.", linewidth=0.9,
                     label="paper: K_Icr insensitive below ≈ 5 MPa/ms")
    ax[0][1].axhline(PAPER_ENERGY_ARRIVAL_MS, color=P.PAPER_COLOR, linestyle="-.", linewidth=0.9,
                     label="paper: energy arrival ≈ 0.7 ms")
    for a in (ax[0][1], ax[0][2]):
        a.set_yscale("log")
    c_r = rayleigh_speed()
    ax[1][0].plot([PAPER_BRANCHING_RATE], [PAPER_SPEED_FRACTION * c_r], linestyle="none", marker="*",
                  markersize=11, markerfacecolor="white", markeredgecolor=P.PAPER_COLOR,
                  label=f"paper: ≈ 0.55 c_R at 2.5 MPa/ms (c_R = {c_r:.0f} m/s assumed)")
    # Fig. 18's own axes: K_Icr against the time to fracture.
    a = ax[1][2]
    drawn = False
    for s, st in zip(series, styles):
        xs, ys = _finite_xy(s.col(T_I), s.col(K_ICR))
        if xs:
            a.plot(xs, ys, **st)
            drawn = True
    a.plot([paper_values(T_I)[0].value], [paper_values(K_ICR)[0].value], linestyle="none", marker="*", markersize=11, color=P.PAPER_COLOR,
           markeredgecolor="black", markeredgewidth=0.5)
    if not drawn:
        _no_data(a)
    a.set_xscale("log")
    a.set_xlabel(T_I + " (time to fracture)")
    a.set_ylabel(K_ICR)
    a.set_title("K_Icr against time to fracture (Fig. 18's axes)", fontsize=8)
    ax[0][0].set_title("Fig. 18: K_Icr against loading rate", fontsize=8)
    ax[1][0].set_title("crack speed (Table 2)", fontsize=8)
    ax[1][1].set_title("mean running K_Id (Table 2)", fontsize=8)
    for a in (ax[0][1], ax[0][2]):
        a.set_title(("initiation time" if a is ax[0][1] else "first bond to initiation") + " (Table 2)", fontsize=8)
    for a in [x for row in ax for x in row]:
        _plain_log(a)
    handles, labels = [], []
    for a in [x for row in ax for x in row]:
        for h, l in zip(*a.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h), labels.append(l)
    ring = P.plt.Line2D([], [], linestyle="none", marker="o", markersize=11, markerfacecolor="none",
                        markeredgecolor="black", label="branched (the run's table note)")
    band = P.plt.Rectangle((0, 0), 1, 1, color=P.PAPER_COLOR, alpha=0.15,
                           label="paper: branching above 2.5 MPa/ms")
    handles += [ring, band]
    labels += [ring.get_label(), band.get_label()]
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    names = ", ".join(s.name for s in series)
    return Plot(fig=fig, title="Loading rate: K_Icr, t_i, Δt_f, crack speed and mean K_Id (paper Fig. 18, Table 2)",
                caption=("The pressurized crack's ramp runs t0 = 100 … 1 ms (P0 = 10 MPa), one line per model "
                         "and spacing: 3D periodic slab solid, 2D plane strain dashed, the finest spacing of "
                         "each thick with filled markers; a black ring marks a run that branched. Study tables: "
                         f"{names}. Stars: the paper's values where its text gives them."),
                references=[p.source for p in PAPER_VALUES]
                + [f"paper §4, Table 2 text: branching above {PAPER_BRANCHING_RATE:g} MPa/ms (shaded)",
                   f"paper §4, Fig. 18 text: K_Icr insensitive up to ≈ {PAPER_INSENSITIVE_RATE:g} MPa/ms "
                   "(t_i ≈ 1 ms), rising markedly above",
                   f"paper §4: energy arrival at the tip ≈ {PAPER_ENERGY_ARRIVAL_MS:g} ms",
                   f"paper §4, Table 2 text: ≈ {PAPER_SPEED_FRACTION:g} c_R at 2.5 MPa/ms"
                   f" — c_R = {c_r:.0f} m/s of the assumed Case 1 material (docs/scenes.md §4)",
                   f"K_f = {PAPER_KF} MPa√m: the paper's input toughness (§3.1), assumed for §4's material "
                   "(docs/scenes.md §4)"],
                notes=["The paper's Table 2 and Figs. 18–19 are missing from our copy (docs/scenes.md §3): only "
                       "the numbers of its text are shown; the paper's values are its 3D-slab peridynamic "
                       "results, a comparison, not a tolerance.",
                       "A point is left out where the table has no finite value (no initiation, a missing run)."])


def fig19a(series: list[Series]) -> Plot:
    fig, ax = P.figure(1, 2, w=10.0, h=4.2)
    colours = {10.0: "#1f77b4", 1.0: "#d62728"}
    for a, column in ((ax[0][0], K_ICR), (ax[0][1], T_I)):
        drawn = False
        for s in series:
            c = colours.get(s.t0_ms, "#555555")
            st = dict(color=c, linestyle="-" if s.model == "3d" else "--", marker="o" if s.model == "3d" else "s",
                      linewidth=1.6 if s.model == "3d" else 1.1, markersize=4.5)
            drawn |= _plot_series(a, s, s.col(column), st,
                                  f"{MODEL_NAME[s.model]}, t0 = {s.t0_ms:g} ms ({P0_MPA / s.t0_ms:g} MPa/ms)")
        pv = [p for p in paper_values(column) if p.rate == 1.0]
        if pv:
            a.plot([PAPER_TIP_RATIO], [pv[0].value], linestyle="none", marker="*", markersize=11,
                   color=P.PAPER_COLOR, markeredgecolor="black", markeredgewidth=0.5,
                   label="paper §4, Fig. 16: S0*/S0 = 0.5, t0 = 10 ms")
        if not drawn:
            _no_data(a)
        a.set_xlabel("S0*/S0 (critical stretch at the tip / bulk)")
        a.set_ylabel(column)
    ax[0][0].legend(fontsize=7)
    ax[0][0].set_title("Fig. 19a: K_Icr against S0*/S0", fontsize=8)
    ax[0][1].set_title("initiation time against S0*/S0", fontsize=8)
    fig.tight_layout()
    names = ", ".join(s.name for s in series)
    return Plot(fig=fig, title="Tip weakening: K_Icr and t_i against S0*/S0 (paper Fig. 19a)",
                caption=("S0*/S0 = 0.3 … 1.0 at t0 = 10 and 1 ms (1 and 10 MPa/ms), 3D periodic slab solid, "
                         f"2D plane strain dashed; black rings: branched runs. Study tables: {names}. "
                         "The paper (§4, Fig. 19a) reports that lowering S0*/S0 lowers both K_Icr and t_i; its "
                         "only number here is the S0*/S0 = 0.5, t0 = 10 ms run of Fig. 16."),
                references=[FIG16 + ": K_Icr = 1.53 MPa√m, t_i = 2.3 ms at S0*/S0 = 0.5",
                            "paper §4, Fig. 19a text: a lower S0*/S0 lowers K_Icr and t_i (no numbers given)"],
                notes=["Fig. 19a itself is missing from our copy of the paper (docs/scenes.md §3)."])


def fig19b(series: list[Series]) -> Plot:
    fig, ax = P.figure(1, 2, w=10.0, h=4.2)
    for a, column in ((ax[0][0], K_ICR), (ax[0][1], T_I)):
        drawn = False
        for s in series:
            c = "#2ca02c" if s.stiff else "#9467bd"
            st = dict(color=c, linestyle="-" if s.model == "3d" else "--", marker="o" if s.model == "3d" else "s",
                      linewidth=1.6 if s.model == "3d" else 1.1, markersize=4.5)
            material = "302 GPa (stiff)" if s.stiff else f"{BASE_E_GPA:g} GPa (base)"
            drawn |= _plot_series(a, s, s.col(column), st, f"{MODEL_NAME[s.model]}, E = {material}")
        pv = [p for p in paper_values(column) if p.rate == 1.0]
        if pv:
            a.plot([1.0], [pv[0].value], linestyle="none", marker="*", markersize=11, color=P.PAPER_COLOR,
                   markeredgecolor="black", markeredgewidth=0.5, label="paper §4, Fig. 16 (base material)")
        if not drawn:
            _no_data(a)
        a.set_xscale("log")
        a.set_xlabel("loading rate P0/t0 (MPa/ms)")
        a.set_ylabel(column)
        _plain_log(a)
    ax[0][0].legend(fontsize=7)
    ax[0][0].set_title("Fig. 19b: K_Icr, base and stiff material", fontsize=8)
    ax[0][1].set_title("initiation time, base and stiff material", fontsize=8)
    fig.tight_layout()
    names = ", ".join(sorted({s.name for s in series}))
    return Plot(fig=fig, title="Stiff material: K_Icr and t_i for E = 30.2 and 302 GPa (paper Fig. 19b)",
                caption=("The base (30.2 GPa) and stiff (302 GPa) material at t0 = 10 and 1 ms, 3D periodic slab "
                         f"solid, 2D plane strain dashed; black rings: branched runs. Study tables: {names}. The "
                         "paper (§4, Fig. 19b): at low rates K_Icr is higher for the softer material, and the "
                         "characteristic time to fracture is shorter for the stiffer one."),
                references=[FIG16 + ": K_Icr = 1.53 MPa√m, t_i = 2.3 ms (base material)",
                            "paper §4, Fig. 19b text: softer material, higher K_Icr at low rates; stiffer, "
                            "shorter characteristic time (no numbers given)"],
                notes=["The stiff modulus is 302 GPa; the paper prints 30.2×10¹⁰ (docs/scenes.md §3).",
                       "Fig. 19b itself is missing from our copy of the paper (docs/scenes.md §3)."])


def draw(ctx, tables) -> list[FigureRecord]:
    """The three figures for the tables present (none for a quick campaign)."""
    records = []
    jobs = [("pressurized_crack/rate_study_fig18", "rate_study_fig18", "pressurized_crack", rate_series, fig18),
            ("tip_weakening/tip_weakening_fig19a", "tip_weakening_fig19a", "tip_weakening", tip_series, fig19a),
            ("stiff_material/stiff_material_fig19b", "stiff_material_fig19b", "stiff_material", stiff_series,
             fig19b)]
    for key, name, case, read, draw_fn in jobs:
        try:
            series = read(tables)
            if not series:
                continue
            plot = draw_fn(series)
        except Exception as e:  # one broken figure must not lose the report
            P.plt.close("all")
            ctx.errors.append(f"figure {key}: {type(e).__name__}: {e}")
            continue
        prov = (f"From summary.json studies: {', '.join(sorted({s.name for s in series}))}; "
                f"campaign commit {ctx.campaign_commits()}.")
        rec = ctx.save_figure(plot, key, name, prov, "campaign", case)
        if rec is not None:
            records.append(rec)
    return records


# --- Table 2 side by side -----------------------------------------------------------------
COMPARED = [(T_I, "t_i (ms)"), (DT_F, "Δt_f (ms)"), (K_ICR, "K_Icr (MPa√m)"), (K_ID, "mean K_Id (MPa√m)"),
            (SPEED, "speed (m/s)")]


@dataclass
class ComparisonRow:
    rate: float
    slab: dict = field(default_factory=dict)  # column -> value (NaN: not measured)
    two_d: dict = field(default_factory=dict)
    paper: dict = field(default_factory=dict)  # a number, NaN (not given) or the paper's words
    branched: tuple = (None, None, None)  # slab, 2D, paper: True / False / None (no row, not given)


@dataclass
class Comparison:
    slab: Optional[Series]
    two_d: Optional[Series]
    rows: list


def _row_of(s: Optional[Series], rate: float):
    if s is None:
        return None
    for i, x in enumerate(s.x):
        if math.isfinite(x) and abs(x - rate) <= 1e-9 * max(1.0, abs(rate)):
            return i
    return None


def paper_branched(rate: float) -> Optional[str]:
    """The paper's word on branching at a rate: "yes" above 2.5 MPa/ms, "at 2.5" (the speed
    reaches ≈ 0.55 c_R "at which point branching occurs"), "no" below."""
    if rate > PAPER_BRANCHING_RATE * (1 + 1e-9):
        return "yes"
    if abs(rate - PAPER_BRANCHING_RATE) <= 1e-9 * PAPER_BRANCHING_RATE:
        return "onset"
    return "no"


def comparison(tables) -> Optional[Comparison]:
    series = rate_series(tables)
    slab = next((s for s in series if s.model == "3d" and s.finest), None)
    two_d = next((s for s in series if s.model == "2d" and s.finest), None)
    if slab is None and two_d is None:
        return None
    rates = sorted({x for s in (slab, two_d) if s is not None for x in s.x if math.isfinite(x)})
    rows = []
    for r in rates:
        row = ComparisonRow(rate=r)
        br = []
        for s, target in ((slab, row.slab), (two_d, row.two_d)):
            i = _row_of(s, r)
            for col, _ in COMPARED:
                target[col] = s.col(col)[i] if i is not None else math.nan
            br.append(s.branched[i] if i is not None else None)
        for col, _ in COMPARED:
            pv = [p for p in paper_values(col) if abs(p.rate - r) <= 1e-9 * max(1.0, r)]
            row.paper[col] = pv[0].value if pv else math.nan
        if abs(r - PAPER_BRANCHING_RATE) <= 1e-9 * PAPER_BRANCHING_RATE:
            row.paper[SPEED] = f"≈ {PAPER_SPEED_FRACTION:g} c_R"  # the paper gives c_R's fraction only
        row.branched = (br[0], br[1], paper_branched(r))
        rows.append(row)
    return Comparison(slab=slab, two_d=two_d, rows=rows)


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.4g}"
    return str(v)


def _heads(c: Comparison):
    s = f"slab dx = {c.slab.dx:g} m" if c.slab else "slab (no table)"
    t = f"2D dx = {c.two_d.dx:g} m" if c.two_d else "2D (no table)"
    return s, t


COMPARISON_NOTE = ("Paper: the numbers its §4 text gives (Fig. 16 for 1 MPa/ms; the text on Fig. 18 and "
                   "Table 2 for Δt_f at 0.1, 1, 10 MPa/ms and the speed at 0.1 MPa/ms; branching above "
                   "2.5 MPa/ms); — where it gives none. Its Table 2 itself is missing from our copy (docs/scenes.md §3). "
                   "The paper's values are its 3D-slab peridynamic results: a comparison, not a tolerance.")


def comparison_html(tables) -> str:
    c = comparison(tables)
    if c is None:
        return ""
    s, t = _heads(c)
    e = lambda x: html.escape(str(x), quote=True)  # noqa: E731
    h = ["<h3 id=table2>Table 2 side by side: the slab's finest, 2D's finest and the paper</h3>",
         f"<p class=small>{e(COMPARISON_NOTE)} Tables: {e(c.slab.name if c.slab else '—')}, "
         f"{e(c.two_d.name if c.two_d else '—')}.</p>",
         "<table class=table2><tr><th rowspan=2>P0/t0 (MPa/ms)</th>"
         + "".join(f"<th colspan=3>{e(label)}</th>" for _, label in COMPARED + [(None, "branched")]) + "</tr><tr>"
         + "".join(f"<th>{e(s)}</th><th>{e(t)}</th><th>paper</th>" for _ in range(len(COMPARED) + 1)) + "</tr>"]
    for r in c.rows:
        cells = []
        for col, _ in COMPARED:
            cells += [r.slab[col], r.two_d[col], r.paper[col]]
        cells += list(r.branched)
        h.append(f"<tr><td>{e(_cell(r.rate))}</td>" + "".join(f"<td class=num>{e(_cell(v))}</td>" for v in cells)
                 + "</tr>")
    h.append("</table>")
    return "\n".join(h)


def comparison_markdown(tables) -> list[str]:
    c = comparison(tables)
    if c is None:
        return []
    s, t = _heads(c)
    heads = ["P0/t0 (MPa/ms)"]
    for _, label in COMPARED + [(None, "branched")]:
        heads += [f"{label} {s}", f"{label} {t}", f"{label} paper"]
    L = ["### Table 2 side by side: the slab's finest, 2D's finest and the paper", "", COMPARISON_NOTE, "",
         "| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    for r in c.rows:
        cells = [_cell(r.rate)]
        for col, _ in COMPARED:
            cells += [_cell(r.slab[col]), _cell(r.two_d[col]), _cell(r.paper[col])]
        cells += [_cell(b) for b in r.branched]
        L.append("| " + " | ".join(cells) + " |")
    L.append("")
    return L
