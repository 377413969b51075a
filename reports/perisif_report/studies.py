"""The studies of where the methods work and fail (summary.json "studies", written by
`perisif campaign stability`): one table per study with its measured numbers, and one map per
method, a row of cells per study, green where the method works by the study's criterion and red
where it fails."""
from __future__ import annotations

import html
import math

from . import plotting as P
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
        try:
            files = ctx._save(plot, key)
        except Exception as e:  # a broken map must not lose the report
            ctx.errors.append(f"figure {key}: saving failed: {type(e).__name__}: {e}")
            continue
        rec = FigureRecord(key=key, name="stability_map", title=plot.title, caption=plot.caption,
                           provenance="From summary.json studies.", files=files, scope="campaign",
                           case="stability", notes=list(plot.notes))
        ctx.figures.append(rec)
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
