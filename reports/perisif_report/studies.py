"""The studies of where the methods work and fail (summary.json "studies", written by
`perisif campaign stability`): one table per study with its measured numbers, and one map per
method, a row of cells per study, green where the method works by the study's criterion and red
where it fails."""
from __future__ import annotations

import html
import math
import re

from . import plotting as P
from .accuracy import OFF_SCALE
from .build import FigureRecord
from .registry import Plot

WORKS, FAILS, UNKNOWN = "#4caf50", "#e53935", "#bdbdbd"


def collect(inputs) -> list[dict]:
    out = []
    for c in inputs.campaigns:
        for t in c.summary.get("studies", []) or []:
            if isinstance(t, dict) and t.get("rows"):
                out.append(t)
    return out


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if isinstance(v, (int, float)):
        a = abs(v)
        if a != 0 and (a < 1e-3 or a >= 1e5):
            return f"{v:.3e}"
        return f"{v:.4g}"
    return str(v)


def _methods(tables) -> list[str]:
    seen = []
    for t in tables:
        if t.get("method") not in seen:
            seen.append(t.get("method"))
    return seen


def draw_maps(ctx, tables) -> list:
    """One figure per method; returns the FigureRecords (also added to ctx.figures)."""
    records = []
    for method in _methods(tables):
        mine = [t for t in tables if t.get("method") == method]
        ncol = max(len(t["rows"]) for t in mine)
        fig, ax = P.figure(1, 1, w=max(6.0, 1.0 + 0.75 * ncol), h=0.9 + 0.75 * len(mine))
        a = ax[0][0]
        a.grid(False)
        for i, t in enumerate(mine):
            y = len(mine) - 1 - i
            for j, row in enumerate(t["rows"]):
                works = row.get("works")
                colour = WORKS if works is True else (FAILS if works is False else UNKNOWN)
                a.add_patch(P.plt.Rectangle((j, y), 0.94, 0.9, color=colour, alpha=0.85))
                a.text(j + 0.47, y + 0.45, str(row.get("parameter", "")), ha="center", va="center",
                       fontsize=8, color="white" if works is not None else "black")
        a.set_xlim(0, ncol)
        a.set_ylim(0, len(mine))
        a.set_yticks([len(mine) - 1 - i + 0.45 for i in range(len(mine))])
        a.set_yticklabels([f"{t.get('title', t.get('name'))}\n({t.get('parameter', '')})" for t in mine],
                          fontsize=7)
        a.set_xticks([])
        for s in a.spines.values():
            s.set_visible(False)
        a.set_title(f"Where the {method} works (green) and fails (red)", fontsize=9)
        fig.tight_layout()
        plot = Plot(fig=fig, title=f"Stability map: {method}",
                    caption="Each row is a study, each cell one value of its parameter; the colour is "
                            "the study's criterion (listed in its table) applied to the measured numbers.",
                    notes=[f"{t.get('title')}: works = {t.get('criterion')}" for t in mine])
        key = "studies/map_" + "".join(ch if ch.isalnum() else "_" for ch in str(method))
        rec = ctx.save_figure(plot, key, "stability_map", "From summary.json studies.", "campaign", "stability")
        if rec is not None:
            records.append(rec)
    return records


def _e(s) -> str:
    return html.escape(str(s), quote=True)


def tables_html(tables) -> str:
    if not tables:
        return ""
    h = ["<h2 id=studies>Studies: where the methods work and fail</h2>"]
    for t in tables:
        h.append(f"<h3>{_e(t.get('title', t.get('name')))}</h3><p class=small>method: {_e(t.get('method'))}; "
                 f"works = {_e(t.get('criterion'))}; case {_e(t.get('case', ''))}</p>")
        h.append("<table><tr><th>" + _e(t.get("parameter", "")) + "</th>"
                 + "".join(f"<th>{_e(c)}</th>" for c in t.get("columns", [])) + "<th>works</th><th>note</th></tr>")
        for r in t["rows"]:
            cls, word = ("pass", "works") if r.get("works") is True else ("fail", "fails")
            h.append(f"<tr><td>{_e(r.get('parameter'))}</td>"
                     + "".join(f"<td class=num>{_e(_cell(v))}</td>" for v in r.get("values", []))
                     + f"<td class={cls}>{word}</td><td class=small>{_e(r.get('note', ''))}</td></tr>")
        h.append("</table>")
    return "\n".join(h)


def tables_markdown(tables) -> list[str]:
    if not tables:
        return []
    L = ["## Studies: where the methods work and fail", ""]
    for t in tables:
        cols = t.get("columns", [])
        L += [f"### {t.get('title', t.get('name'))}", "",
              f"method: {t.get('method')}; works = {t.get('criterion')}", "",
              "| " + " | ".join([str(t.get("parameter", ""))] + [str(c) for c in cols] + ["works", "note"]) + " |",
              "|" + "---|" * (len(cols) + 3)]
        for r in t["rows"]:
            cells = [str(r.get("parameter"))] + [_cell(v) for v in r.get("values", [])]
            cells += ["works" if r.get("works") else "**fails**", str(r.get("note", "")).replace("|", "\\|")]
            L.append("| " + " | ".join(cells) + " |")
        L.append("")
    return L


# ---------------------------------------------------------------------------------------------
# Works/fails maps over two parameters: the Kalthoff–Winkler convergence as a (Δx, m) grid, the
# rate study as a (rate, Δx) grid, the contour size as a (2r/δ, Δx) grid. Each cell is one run or
# point, coloured by the study's verdict or by the measured error against the stated threshold.

ERROR_BANDS = ((0.01, WORKS, "≤ 1 %"), (0.05, "#ffb300", "1–5 %"), (float("inf"), FAILS, "> 5 %"))


def error_colour(e) -> str:
    """The colour of a cell with |relative error| e against the 1 % and 5 % thresholds."""
    if e is None or not math.isfinite(e):
        return UNKNOWN
    for limit, colour, _ in ERROR_BANDS:
        if abs(e) <= limit:
            return colour
    return FAILS


def _verdict_colour(works) -> str:
    return WORKS if works is True else (FAILS if works is False else UNKNOWN)


def _fmt(v, digits=3) -> str:
    return f"{v:.{digits}g}" if isinstance(v, (int, float)) and math.isfinite(v) else "—"


def draw_grid(a, cells, xs, ys, xlabel, ylabel):
    """cells: {(x, y): (colour, text)}; xs, ys: the axis values in order (categorical)."""
    a.grid(False)
    for (x, y), (colour, text) in cells.items():
        i, j = xs.index(x), ys.index(y)
        a.add_patch(P.plt.Rectangle((i, j), 0.95, 0.92, color=colour, alpha=0.9))
        a.text(i + 0.475, j + 0.46, text, ha="center", va="center", fontsize=6.5,
               color="white" if colour in (WORKS, FAILS) else "black")
    a.set_xlim(0, len(xs))
    a.set_ylim(0, len(ys))
    a.set_xticks([i + 0.475 for i in range(len(xs))])
    a.set_xticklabels([f"{x:g}" for x in xs], fontsize=7)
    a.set_yticks([j + 0.46 for j in range(len(ys))])
    a.set_yticklabels([f"{y:g}" for y in ys], fontsize=7)
    a.set_xlabel(xlabel)
    a.set_ylabel(ylabel)
    for s in a.spines.values():
        s.set_visible(False)


def _col(t, name):
    cols = t.get("columns", [])
    return cols.index(name) if name in cols else None


def _value(row, i):
    vals = row.get("values", [])
    v = vals[i] if i is not None and i < len(vals) else None
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def kw_grid(tables):
    """The kalthoff_convergence table as {model: {(dx mm, m): (works, row)}}."""
    out: dict = {}
    for t in tables:
        if t.get("name") != "kalthoff_convergence":
            continue
        for r in t["rows"]:
            parts = [p.strip() for p in str(r.get("parameter", "")).split(",")]
            if len(parts) != 3:
                continue
            try:
                dx, m = float(parts[1]), float(parts[2])
            except ValueError:
                continue
            out.setdefault(parts[0], {})[(dx, m)] = (r.get("works"), r, t)
    return out


def rate_grid(tables):
    """The rate_study_<model>_dx<dx>mm tables as {model: {(rate, dx m): (works, row)}}."""
    out: dict = {}
    for t in tables:
        name = str(t.get("name", ""))
        if not name.startswith("rate_study_"):
            continue
        try:
            model, dx = name[len("rate_study_"):].split("_dx")
            dx_m = float(dx.replace("mm", "")) / 1e3
        except ValueError:
            continue
        for r in t["rows"]:
            try:
                rate = float(r.get("parameter"))
            except (TypeError, ValueError):
                continue
            out.setdefault(model.upper(), {})[(rate, dx_m)] = (r.get("works"), r, t)
    return out


def kw_map(grid) -> Plot:
    models = [m for m in ("2D", "3D") if m in grid] + [m for m in grid if m not in ("2D", "3D")]
    fig, ax = P.figure(1, len(models), w=4.6 * len(models) + 0.6, h=3.8)
    criterion = ""
    for a, model in zip(ax[0], models):
        cells = {}
        for (dx, m), (works, row, t) in grid[model].items():
            criterion = t.get("criterion", "")
            ti, ang = _value(row, _col(t, "initiation (µs)")), _value(row, _col(t, "angle (°)"))
            kii = _value(row, _col(t, "K_II error, 2r = 15 mm (%)"))
            text = f"{_fmt(ti)} µs\n{_fmt(ang)}°" + (f"\nK_II {kii:.2g} %" if kii is not None else "")
            if row.get("note"):
                text += f"\n{row['note']}"
            cells[(dx, m)] = (_verdict_colour(works), text)
        xs = sorted({k[0] for k in cells}, reverse=True)
        ys = sorted({k[1] for k in cells})
        draw_grid(a, cells, xs, ys, "Δx (mm)", "m = δ/Δx")
        a.set_title(f"{model}", fontsize=8)
    fig.suptitle("Kalthoff–Winkler crack path: where PD works (green) and fails (red) over (Δx, m)", fontsize=9)
    fig.tight_layout()
    return Plot(fig, "Map: Kalthoff–Winkler convergence over (Δx, m)",
                "Each cell is one 16.5 m/s impact run at (Δx, m): its initiation time and crack angle (and the K_II(t) "
                "error of the 200 MPa run at the same Δx, 2r = 15 mm, where there is one). Green: works, red: fails, "
                f"by the study's criterion: {criterion}. Grey: no run.",
                notes=[f"works = {criterion}"])


def rate_map(grid) -> Plot:
    models = sorted(grid)
    fig, ax = P.figure(1, len(models), w=5.4 * len(models) + 0.6, h=3.4)
    criterion = ""
    for a, model in zip(ax[0], models):
        cells = {}
        for (rate, dx), (works, row, t) in grid[model].items():
            criterion = t.get("criterion", "")
            k = _value(row, _col(t, "K_Icr (MPa√m)"))
            ti = _value(row, _col(t, "t_i (ms)"))
            text = f"K {_fmt(k)}\nt_i {_fmt(ti)}" + (f"\n{row['note']}" if row.get("note") else "")
            cells[(rate, dx)] = (_verdict_colour(works), text)
        xs = sorted({k[0] for k in cells})
        ys = sorted({k[1] for k in cells}, reverse=True)
        draw_grid(a, cells, xs, ys, "P0/t0 (MPa/ms)", "Δx (m)")
        a.set_title("3D periodic slab" if model == "3D" else "2D plane strain" if model == "2D" else model, fontsize=8)
    fig.suptitle("Pressurized crack, loading rate: where PD works (green) and fails (red) over (rate, Δx)", fontsize=9)
    fig.tight_layout()
    return Plot(fig, "Map: loading-rate study over (rate, Δx)",
                "Each cell is one rate run: K_Icr (MPa√m) and the initiation time t_i (ms). Green: works, red: fails, "
                f"by the study's criterion: {criterion} (the paper has branching above 2.5 MPa/ms). Grey: no run.",
                notes=[f"works = {criterion}"])


def contour_variant(family: str) -> str:
    """The family's name without its contour part (", 2r = 15 mm", ", 2r/δ = 4"): the variant
    that a contour map holds fixed, so that two variants never share a cell."""
    return re.sub(r",\s*2r(/δ)?\s*=\s*[^,]*", "", family).strip()


def _contour_points(points):
    """(point, 2r/δ) for every PD point that names its contour and has an error."""
    for p in points:
        side = p.options.get("contour 2r")
        if p.method != "pd" or not side or p.dx is None or p.m is None or p.error is None:
            continue
        value, unit = side.split()
        metres = float(value) * {"mm": 1e-3, "m": 1.0, "µm": 1e-6}[unit]
        yield p, round(metres / (p.m * p.dx), 3)


def _grid_of(points, key, cell):
    out: dict = {}
    for p, ratio in _contour_points(points):
        out.setdefault(key(p), {})[(ratio, cell(p))] = p.error
    # A map needs more than one contour size and more than one value of the other parameter.
    return {k: c for k, c in out.items() if len({r for r, _ in c}) > 1 and len({y for _, y in c}) > 1}


def contour_grid(points):
    """{(quantity, variant, m): {(2r/δ, Δx mm): |error|}}: the contour sizes of each variant run at
    several Δx (variant: the family without its contour, contour_variant)."""
    return _grid_of(points, lambda p: (p.quantity, contour_variant(p.family), p.m), lambda p: p.dx * 1e3)


def contour_m_grid(points):
    """{(quantity, variant, Δx mm): {(2r/δ, m): |error|}}: the contour sizes of each variant run at
    several m = δ/Δx at one Δx."""
    return _grid_of(points, lambda p: (p.quantity, contour_variant(p.family), p.dx * 1e3), lambda p: p.m)


def _contour_panels(grid, ylabel, y_descending):
    keys = sorted(grid, key=str)
    ncols = min(len(keys), 3)
    nrows = -(-len(keys) // ncols)
    fig, ax = P.figure(nrows, ncols, w=5.2 * ncols + 0.6, h=3.3 * nrows + 0.4)
    for a in ax.flat[len(keys):]:
        a.set_visible(False)
    for a, key in zip(ax.flat, keys):
        quantity, variant, _ = key
        cells = {k: (error_colour(e), f"{abs(e) * 100:.2g} %" if abs(e) <= OFF_SCALE else f"> {OFF_SCALE * 100:g} %")
                 for k, e in grid[key].items()}
        xs = sorted({k[0] for k in cells})
        ys = sorted({k[1] for k in cells}, reverse=y_descending)
        draw_grid(a, cells, xs, ys, "2r/δ", ylabel)
        a.set_title(f"{quantity}\n{variant}", fontsize=7.5)
    return fig


CONTOUR_CAPTION = ("Each cell is one contour of one run (summary.json accuracy_cost, the points that name their "
                   "contour 2r): its |relative error| against the quantity's reference. Colour by the thresholds: "
                   "green ≤ 1 %, amber 1–5 %, red > 5 % ({bands}). δ = m Δx. One panel per quantity and variant "
                   "(the family without its contour); grey: no such contour.")


def _contour_plot(grid, ylabel, y_descending, over) -> Plot:
    fig = _contour_panels(grid, ylabel, y_descending)
    fig.suptitle(f"Contour size: the J-integral's |error| over {over}", fontsize=9)
    fig.tight_layout()
    bands = ", ".join(label for _, _, label in ERROR_BANDS)
    return Plot(fig, f"Map: contour size over {over}", CONTOUR_CAPTION.format(bands=bands),
                notes=["thresholds: 1 % and 5 % of the reference, as in the accuracy-against-cost table"])


def contour_map(grid) -> Plot:
    return _contour_plot(grid, "Δx (mm)", True, "(2r/δ, Δx)")


def contour_m_map(grid) -> Plot:
    return _contour_plot(grid, "m = δ/Δx", False, "(2r/δ, m)")


def in_grid_map(table) -> bool:
    """Whether a study's table is drawn in one of the two-parameter maps."""
    name = str(table.get("name", ""))
    return name == "kalthoff_convergence" or name.startswith("rate_study_")


def draw_grid_maps(ctx, tables) -> list:
    """The (Δx, m), (rate, Δx), (2r/δ, Δx) and (2r/δ, m) maps for what the inputs hold."""
    from .accuracy import points_of

    records = []
    points = points_of(ctx.inputs)
    jobs = [("kalthoff_winkler/map_dx_m", "kalthoff_winkler", kw_grid(tables), kw_map),
            ("pressurized_crack/map_rate_dx", "pressurized_crack", rate_grid(tables), rate_map),
            ("contour_size/map_contour_dx", "contour_size", contour_grid(points), contour_map),
            ("contour_size/map_contour_m", "contour_size", contour_m_grid(points), contour_m_map)]
    for key, case, grid, fn in jobs:
        if not grid:
            continue
        try:
            plot = fn(grid)
        except Exception as e:  # one broken map must not lose the report
            P.plt.close("all")
            ctx.errors.append(f"figure {key}: {type(e).__name__}: {e}")
            continue
        rec = ctx.save_figure(plot, key, key.split("/")[-1],
                              f"From summary.json; campaign commit {ctx.campaign_commits()}.", "campaign", case)
        if rec is not None:
            records.append(rec)
    return records
