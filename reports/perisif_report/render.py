"""Writing index.html (self-contained: inline CSS, figures as files beside it, no script) and
summary.md."""
from __future__ import annotations

import html
import math
import os
from dataclasses import dataclass, field
from typing import Optional

from .inputs import fmt_length
from .references import canonical_case, for_case

CSS = """
body{font-family:-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;margin:1.5em auto;max-width:1200px;
     color:#222;line-height:1.4;padding:0 1em}
h1{font-size:1.5em;margin-bottom:.2em} h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
h3{margin-bottom:.3em} table{border-collapse:collapse;font-size:.88em;margin:.5em 0}
th,td{border:1px solid #ccc;padding:.25em .5em;vertical-align:top;text-align:left}
th{background:#f0f0f0} td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.num .small{white-space:normal} td.num.list{white-space:normal} td{overflow-wrap:anywhere}
td.pass{background:#d7f5d7;color:#125d12;font-weight:bold;text-align:center}
td.fail{background:#f9d2d2;color:#8b0000;font-weight:bold;text-align:center}
td.na{background:#eee;color:#555;text-align:center}
.banner{background:#fff3cd;border:2px solid #e0a800;padding:.6em 1em;font-weight:bold;margin:1em 0}
.bad{background:#f9d2d2;border:1px solid #d9534f;padding:.5em 1em;margin:.5em 0}
.verdict-pass{color:#125d12;font-weight:bold} .verdict-fail{color:#8b0000;font-weight:bold}
figure{margin:1.2em 0;padding:.6em;border:1px solid #ddd;background:#fafafa}
figure img{max-width:100%;height:auto;background:#fff}
figcaption{font-size:.9em} figcaption .prov{color:#555;font-style:italic}
figcaption ul{margin:.3em 0 .3em 1.2em;padding:0} .small{font-size:.85em;color:#555}
code{background:#f3f3f3;padding:0 .2em}
"""


def fmt_num(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return str(v)
        if v == 0:
            return "0"
        return f"{v:.5g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt_num(x) for x in v) + "]"
    return str(v)


def tolerance_text(tol, kind: Optional[str], ref, lo=None, hi=None) -> str:
    """The tolerance as the check applies it (checks[].tolerance_kind with tolerance_lo/hi, as the
    campaign writes it; `tolerance` alone in older summaries)."""
    kind = (kind or "").lower()
    if kind == "report":
        return "reported (no verdict)"
    if lo is not None or hi is not None:
        if kind == "relative":
            return f"± {float(lo) * 100:.3g} % (relative)"
        if kind == "band":
            return f"band [{fmt_num(lo)}, {fmt_num(hi)}]"
        if kind == "upper":
            return f"≤ {fmt_num(hi)} (upper bound)"
        if kind == "lower":
            return f"≥ {fmt_num(lo)} (lower bound)"
    if tol is None:
        return "—"
    try:
        t = float(tol)
    except (TypeError, ValueError):
        return fmt_num(tol)
    if kind == "relative":
        return f"± {t * 100:.3g} % (relative)"
    if kind == "absolute":
        return f"± {fmt_num(t)} (absolute)"
    if kind == "band":
        try:
            r = float(ref)
            return f"band [{fmt_num(r - t)}, {fmt_num(r + t)}]"
        except (TypeError, ValueError):
            return f"band ± {fmt_num(t)}"
    if kind == "upper":
        return f"≤ {fmt_num(t if ref is None else ref)} (upper bound)"
    if kind == "lower":
        return f"≥ {fmt_num(t if ref is None else ref)} (lower bound)"
    return fmt_num(t)


def deviation(value, ref, kind: Optional[str]) -> Optional[float]:
    """Relative deviation, for the checks where it means something (not bounds or bands)."""
    if (kind or "relative").lower() not in ("relative", "absolute"):
        return None
    return rel_dev(value, ref)


def rel_dev(value, ref) -> Optional[float]:
    try:
        v, r = float(value), float(ref)
    except (TypeError, ValueError):
        return None
    if r == 0 or not (math.isfinite(v) and math.isfinite(r)):
        return None
    return (v - r) / abs(r)


def _rel(path: str, out_dir: str) -> str:
    return os.path.relpath(path, out_dir).replace(os.sep, "/")


@dataclass
class CheckRow:
    name: str
    case: str
    value: object
    reference: object
    source: str
    tolerance: object
    reason: str
    passed: Optional[bool]
    deviation: Optional[float]
    figure: object  # FigureRecord or None
    figure_key: Optional[str]
    run_dir: Optional[str]  # absolute
    run: object
    unit: str = ""
    kind: str = ""  # the tolerance's kind
    note: str = ""
    id: str = ""
    check_kind: str = ""  # computed | paper | consistency | info
    verdict: str = ""  # PASS | FAIL | INFO
    tol_lo: object = None
    tol_hi: object = None
    resolution: str = ""
    alternatives: list = field(default_factory=list)


@dataclass
class Model:
    """Everything the two renderers show."""

    title: str
    out_dir: str
    inputs: object
    ctx: object
    checks: list = field(default_factory=list)
    missing: list = field(default_factory=list)  # referenced things that are absent (for --check)
    studies: list = field(default_factory=list)  # summary.json "studies" tables
    study_maps: list = field(default_factory=list)  # their FigureRecords, one per method
    accuracy: list = field(default_factory=list)  # accuracy.QuantitySummary, one per accuracy_cost quantity


def build_model(inputs, ctx, out_dir) -> Model:
    names = [c.summary.get("campaign", "?") for c in inputs.campaigns]
    title = "PeriSIF verification report" + (f" — campaign {', '.join(map(str, names))}" if names else "")
    m = Model(title=title, out_dir=out_dir, inputs=inputs, ctx=ctx)
    from .accuracy import points_of, summarise

    m.accuracy = summarise(points_of(inputs))
    for c in inputs.campaigns:
        for ch in c.checks:
            rd = os.path.normpath(os.path.join(c.path, str(ch["run_dir"]))) if ch.get("run_dir") else None
            run = inputs.run_at(rd) if rd else None
            fig = ctx.find_figure(ch.get("figure"), run, ch.get("case"))
            if ch.get("figure") and fig is None:
                m.missing.append(f"check {ch.get('name')}: figure '{ch.get('figure')}' was not produced")
            if rd and not os.path.isdir(rd):
                m.missing.append(f"check {ch.get('name')}: run directory {rd} missing")
            m.checks.append(CheckRow(
                name=str(ch.get("name", "?")), case=str(ch.get("case", "")), value=ch.get("value"),
                reference=ch.get("reference"), source=str(ch.get("reference_source", "")),
                tolerance=ch.get("tolerance"), reason=str(ch.get("tolerance_basis", ch.get("tolerance_reason", ""))),
                passed=ch.get("pass") if isinstance(ch.get("pass"), bool) else None,
                id=str(ch.get("id", "")), check_kind=str(ch.get("kind", "")),
                verdict=str(ch.get("verdict") or ("PASS" if ch.get("pass") is True else "FAIL" if ch.get("pass") is False else "")),
                tol_lo=ch.get("tolerance_lo"), tol_hi=ch.get("tolerance_hi"),
                resolution=str(ch.get("resolution", "") or ""), alternatives=list(ch.get("alternatives") or []),
                deviation=deviation(ch.get("value"), ch.get("reference"), ch.get("tolerance_kind")), figure=fig,
                figure_key=ch.get("figure") or None, run_dir=rd, run=run, unit=str(ch.get("unit", "")),
                kind=str(ch.get("tolerance_kind", "") or ""), note=str(ch.get("note", "") or "")))
    for c in inputs.campaigns:
        for e in c.entries:
            if not os.path.isdir(e.dir):
                m.missing.append(f"run {e.name}: directory {e.dir} missing")
    for r in inputs.runs:
        if not r.result:
            m.missing.append(f"run {r.name}: {'; '.join(r.problems) or 'no result.json'}")
    return m


def _verdict(checks):
    """Counted checks (INFO rows carry no verdict), passed, failed."""
    counted = [c for c in checks if c.verdict != "INFO"]
    npass = sum(1 for c in counted if c.passed is True)
    nfail = sum(1 for c in counted if c.passed is False)
    return len(counted), npass, nfail


KIND_TEXT = {
    "computed": "a computed reference of the same scene (deal.II, analytical, LEFM)",
    "paper": "the paper's own number or finding, at its own (often unstated) resolution: a comparison of models",
    "consistency": "the method against itself (path independence, convergence, model equivalence)",
    "info": "reported only: no honest way to fail, never counted as a pass",
}


# ---------------------------------------------------------------------------------------------
# Provenance


def provenance_rows(inputs) -> list[tuple[str, str]]:
    rows = []
    for c in inputs.campaigns:
        s = c.summary
        pre = f"campaign {s.get('campaign', '?')}: " if len(inputs.campaigns) > 1 else ""
        rows += [(pre + "campaign", str(s.get("campaign", "?"))), (pre + "git commit", str(s.get("git_commit", "?"))),
                 (pre + "date (UTC)", str(s.get("date_utc", "?"))), (pre + "machine", str(s.get("machine", "?"))),
                 (pre + "threads", str(s.get("threads", "?"))),
                 (pre + "campaign wall time", f"{fmt_num(s.get('wall_time_s'))} s"),
                 (pre + "summary", os.path.join(c.path, "summary.json"))]

    def uniq(vals):
        vals = sorted({str(v) for v in vals if v not in (None, "")})
        return ", ".join(vals) if vals else "?"

    pd = [r for r in inputs.runs if r.kind == "pd" and r.result]
    fem = [r for r in inputs.runs if r.kind.startswith("fem") and r.result]
    prov = [(r.result.get("provenance") or {}) for r in pd]
    rows += [("run commits", uniq([r.commit for r in inputs.runs if r.result])),
             ("build type", uniq([p.get("build_type") for p in prov] + [r.result.get("build_type") for r in fem])),
             ("compiler", uniq([p.get("compiler") for p in prov] + [r.result.get("compiler") for r in fem])),
             ("hosts", uniq([p.get("hostname") for p in prov])), ("CPU", uniq([p.get("cpu_model") for p in prov])),
             ("run threads", uniq([r.result.get("threads") for r in inputs.runs if r.result])),
             ("run dates (UTC)", uniq([p.get("date_utc") for p in prov] + [r.result.get("finished_utc") for r in fem]))]
    return rows


def commit_warnings(inputs) -> list[str]:
    out = []
    commits = {r.commit for r in inputs.runs if r.result}
    if len(commits) > 1:
        out.append(f"The runs come from {len(commits)} different commits ({', '.join(sorted(commits))}).")
    dirty = sorted({r.name for r in inputs.runs if r.result and r.commit.endswith("-dirty")})
    if dirty:
        out.append(f"Built from a working tree with uncommitted changes ('-dirty' commit): {', '.join(dirty)}.")
    for c in inputs.campaigns:
        cc = str(c.summary.get("git_commit", ""))
        other = sorted({r.commit for r in inputs.runs if r.campaign is c and r.result and cc
                        and not (r.commit.startswith(cc) or cc.startswith(r.commit))})
        if other:
            out.append(f"Campaign {c.summary.get('campaign')} says commit {cc}, but some of its runs say {', '.join(other)}.")
    return out


# ---------------------------------------------------------------------------------------------
# HTML


def _e(s) -> str:
    return html.escape(str(s), quote=True)


def _check_table_html(m: Model) -> str:
    if not m.checks:
        return "<p>No checks (no campaign summary given).</p>"
    h = ["<table><tr><th>check</th><th>case</th><th>kind</th><th>value</th><th>reference (source)</th>"
         "<th>rel. deviation</th><th>tolerance (basis)</th><th>result</th><th>figure</th><th>run</th></tr>"]
    for c in m.checks:
        if c.verdict == "INFO":
            cls, word = "na", "INFO"
        else:
            cls, word = ("pass", "PASS") if c.passed is True else (("fail", "FAIL") if c.passed is False else ("na", "n/a"))
        run_figs = [f for f in m.ctx.figures if c.run is not None and f.run is c.run]
        if c.figure:
            fig = f'<a href="#{_e(c.figure.anchor)}">{_e(c.figure.title)}</a>'
        elif c.figure_key:
            fig = f'<span class="verdict-fail">missing: {_e(c.figure_key)}</span>'
        elif run_figs:  # no figure named: point at the run's figures
            fig = f'<span class=small><a href="#{_e(run_figs[0].anchor)}">figures of the run</a></span>'
        else:
            fig = "—"
        if c.run_dir:
            rel = _rel(c.run_dir, m.out_dir)
            run = (f'<a href="{_e(rel)}/">{_e(os.path.basename(c.run_dir))}</a>'
                   + (f' (<a href="{_e(rel)}/result.json">result.json</a>)' if os.path.exists(os.path.join(c.run_dir, "result.json")) else ' <span class="verdict-fail">missing</span>'))
        else:
            run = "—"
        unit = f" {_e(c.unit)}" if c.unit else ""
        dev = f"{c.deviation * 100:+.3g} %" if c.deviation is not None else "—"
        note = f"<br><span class=small>{_e(c.note)}</span>" if c.note else ""
        cid = f"<br><span class=small><code>{_e(c.id)}</code></span>" if c.id else ""
        res = f"<br><span class=small>{_e(c.resolution)}</span>" if c.resolution else ""
        alts = "".join(f"<br><span class=small>earlier definition ({_e(a.get('definition', ''))}): "
                       f"{_e(fmt_num(a.get('value')))}</span>" for a in c.alternatives)
        h.append(f"<tr><td>{_e(c.name)}{cid}{note}</td><td>{_e(c.case)}</td>"
                 f"<td title=\"{_e(KIND_TEXT.get(c.check_kind, ''))}\">{_e(c.check_kind or '—')}</td>"
                 f"<td class=num>{_e(fmt_num(c.value))}{unit}{res}{alts}</td>"
                 f"<td><span class=num>{_e(fmt_num(c.reference))}{unit}</span><br><span class=small>{_e(c.source)}</span></td>"
                 f"<td class=num>{dev}</td>"
                 f"<td><span class=num>{_e(tolerance_text(c.tolerance, c.kind, c.reference, c.tol_lo, c.tol_hi))}</span><br>"
                 f"<span class=small>{_e(c.reason)}</span></td>"
                 f"<td class={cls}>{word}</td><td>{fig}</td><td>{run}</td></tr>")
    h.append("</table>")
    return "\n".join(h)


def _runs_table_html(m: Model) -> str:
    h = ["<table><tr><th>run</th><th>case</th><th>method</th><th>status</th><th>resolution</th>"
         "<th>wall time (s)</th><th>threads</th><th>throughput</th><th>commit</th><th>notes</th></tr>"]
    for r in m.inputs.runs:
        rel = _rel(r.path, m.out_dir)
        st = r.status
        cls = "pass" if r.ok else ("fail" if st in ("failed", "interrupted", "missing") else "na")
        thr = ""
        if r.result.get("particle_steps_per_s"):
            thr = f"{r.result['particle_steps_per_s']:.3g} particle-steps/s"
        notes = "; ".join(r.problems)
        if r.result.get("failure"):
            notes = (r.result["failure"] + ("; " + notes if notes else ""))
        h.append(f'<tr><td><a href="{_e(rel)}/">{_e(r.name)}</a></td><td>{_e(r.case)}</td><td>{_e(r.method)}</td>'
                 f"<td class={cls}>{_e(st)}</td><td>{_e(r.resolution())}</td>"
                 f"<td class=num>{_e(fmt_num(r.result.get('wall_time_s')))}</td><td class=num>{_e(fmt_num(r.result.get('threads')))}</td>"
                 f"<td class=num>{_e(thr)}</td><td>{_e(r.commit)}</td><td class=small>{_e(notes)}</td></tr>")
    h.append("</table>")
    return "\n".join(h)


def _entries_table_html(m: Model) -> str:
    rows = [e for c in m.inputs.campaigns for e in c.entries]
    if not rows:
        return ""
    h = ["<h3>Campaign runs (summary.json)</h3><table><tr><th>name</th><th>case</th><th>method</th><th>Δx</th>"
         "<th>m</th><th>level</th><th>size</th><th>wall time (s)</th><th>threads</th><th>rel. error</th>"
         "<th>failure</th></tr>"]
    for e in rows:
        bad = e.ok is False or bool(e.failure)
        h.append(f"<tr><td>{_e(e.name)}</td><td>{_e(e.case)}</td><td>{_e(e.method)}</td>"
                 f"<td class=num>{_e(fmt_length(e.dx) if e.dx is not None else '—')}</td><td class=num>{_e(fmt_num(e.m))}</td>"
                 f"<td>{_e(e.level if e.level is not None else '—')}</td><td class=num>{_e(fmt_num(e.size))}</td>"
                 f"<td class=num>{_e(fmt_num(e.wall_time_s))}</td><td class=num>{_e(fmt_num(e.threads))}</td>"
                 f"<td class=num>{_e(f'{e.error:+.3e}' if e.error is not None else '—')}</td>"
                 f"<td{' class=fail' if bad else ''}>{_e(e.failure or ('not ok' if e.ok is False else ''))}</td></tr>")
    h.append("</table>")
    return "\n".join(h)


def _figure_html(f) -> str:
    refs = "".join(f"<li>{_e(r)}</li>" for r in f.references)
    notes = "".join(f"<li>{_e(n)}</li>" for n in f.notes)
    return (f'<figure id="{_e(f.anchor)}"><a href="{_e(f.files["png"])}"><img src="{_e(f.files["svg"])}" '
            f'alt="{_e(f.title)}" loading="lazy"></a><figcaption><b>{_e(f.title)}.</b> {_e(f.caption)} '
            f'<span class=prov>{_e(f.provenance)}</span>'
            + (f"<br>References and paper values shown:<ul>{refs}</ul>" if refs else "")
            + (f"Notes and assumptions:<ul>{notes}</ul>" if notes else "")
            + f'<span class=small>key <code>{_e(f.key)}</code> — <a href="{_e(f.files["png"])}">PNG</a> · '
              f'<a href="{_e(f.files["svg"])}">SVG</a></span></figcaption></figure>')


def quantity_figures(m: Model) -> dict:
    """{quantity: its first FigureRecord} of the accuracy-against-cost figures."""
    out = {}
    for f in m.ctx.figures:
        if f.scope == "quantity":
            out.setdefault(f.quantity, f)
    return out


def figure_groups(m: Model):
    """[(heading, [FigureRecord])]: accuracy against cost per quantity, campaign figures per case,
    then each run's figures."""
    groups = []
    per_q: dict = {}
    for f in m.ctx.figures:
        if f.scope == "quantity":
            per_q.setdefault(f.quantity, []).append(f)
    for q, fs in per_q.items():
        groups.append((f"Accuracy against cost: {q}", fs))
    for f in m.ctx.figures:
        if f.scope == "campaign":
            groups.append((f"Case {f.case}: campaign", [f]))
    seen = {}
    for f in m.ctx.figures:
        if f.scope == "run":
            seen.setdefault(f.run.key, []).append(f)
    runs = sorted([r for r in m.inputs.runs if r.key in seen], key=lambda r: (str(canonical_case(r.case)), r.method != "pd", r.name))
    for r in runs:
        groups.append((f"Case {canonical_case(r.case)}: {r.name} ({r.method.upper()}, {r.resolution()})", seen[r.key]))
    return groups


def write_html(m: Model) -> str:
    n, npass, nfail = _verdict(m.checks)
    parts = [f"<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>{_e(m.title)}</title>"
             f"<meta name=viewport content='width=device-width, initial-scale=1'><style>{CSS}</style></head><body>",
             f"<h1>{_e(m.title)}</h1>"]
    if any(c.example_fixture for c in m.inputs.campaigns):
        parts.append('<div class=banner>EXAMPLE FIXTURE — the campaign summary given is a hand-written example '
                     'for testing the report generator. These numbers are NOT results of PeriSIF.</div>')
    if n:
        word = "verdict-pass" if nfail == 0 and npass == n else "verdict-fail"
        ninfo = sum(1 for c in m.checks if c.verdict == "INFO")
        parts.append(f'<p class={word}>{npass} of {n} checks pass, {nfail} fail'
                     + (f", {n - npass - nfail} without a verdict" if n - npass - nfail else "")
                     + (f"; {ninfo} reported only (INFO)" if ninfo else "") + ".</p>")
    if m.missing:
        parts.append("<div class=bad><b>Missing inputs:</b><ul>" + "".join(f"<li>{_e(x)}</li>" for x in m.missing) + "</ul></div>")
    parts.append("<h2 id=checks>Checks</h2>")
    parts.append(_check_table_html(m))
    parts.append("<p class=small>Each check names its kind: "
                 + "; ".join(f"<b>{_e(k)}</b>: {_e(v)}" for k, v in KIND_TEXT.items())
                 + ". A paper check is a comparison with the paper's peridynamic results at the paper's "
                 "resolution, shown beside the computed references, not a measure of the truth. Every "
                 "tolerance states its basis.</p>")
    if m.studies:
        from .studies import tables_html

        parts.append(tables_html(m.studies))
        from .rate_study import comparison_html

        parts.append(comparison_html(m.studies))
        if m.study_maps:
            parts.append("<p>Maps: " + ", ".join(f'<a href="#{_e(f.anchor)}">{_e(f.title)}</a>'
                                                 for f in m.study_maps) + "</p>")
    if m.accuracy:
        from .accuracy import table_html

        parts.append(table_html(m.accuracy, quantity_figures(m)))
    from .lammps import section_html

    parts.append(section_html(m.inputs))
    parts.append("<h2 id=provenance>Provenance</h2><table>"
                 + "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in provenance_rows(m.inputs)) + "</table>")
    for w in commit_warnings(m.inputs):
        parts.append(f"<div class=bad>{_e(w)}</div>")
    parts.append("<h2 id=runs>Runs</h2>" + _runs_table_html(m) + _entries_table_html(m))
    parts.append("<h2 id=figures>Figures</h2>")
    groups = figure_groups(m)
    if groups:
        parts.append("<ul>" + "".join(f'<li><a href="#{_e(fs[0].anchor)}">{_e(h)}</a>: '
                                      + ", ".join(f'<a href="#{_e(f.anchor)}">{_e(f.title)}</a>' for f in fs) + "</li>"
                                      for h, fs in groups) + "</ul>")
    for h, fs in groups:
        parts.append(f"<h3>{_e(h)}</h3>")
        parts += [_figure_html(f) for f in fs]
    if m.ctx.errors:
        parts.append("<h2>Figures that could not be drawn</h2><div class=bad><ul>"
                     + "".join(f"<li>{_e(x)}</li>" for x in m.ctx.errors) + "</ul></div>")
    problems = [(r.name, p) for r in m.inputs.runs for p in r.problems]
    if problems:
        parts.append("<h2>Input notes</h2><ul>" + "".join(f"<li>{_e(n)}: {_e(p)}</li>" for n, p in problems) + "</ul>")
    parts.append("<h2 id=assumptions>Assumptions</h2><ul>")
    for case in sorted({str(canonical_case(r.case)) for r in m.inputs.runs if r.case}):
        for note in for_case(case, next((r for r in m.inputs.runs if canonical_case(r.case) == case), None)).notes:
            parts.append(f"<li><b>{_e(case)}</b>: {_e(note)}</li>")
    parts.append("</ul><p class=small>Generated by reports/perisif_report.py from run directories and "
                 "campaign summaries only.</p></body></html>")
    text = "\n".join(parts)
    with open(os.path.join(m.out_dir, "index.html"), "w", encoding="utf-8") as f:
        f.write(text)
    return text


# ---------------------------------------------------------------------------------------------
# Markdown


def _md(s) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_markdown(m: Model) -> str:
    n, npass, nfail = _verdict(m.checks)
    L = [f"# {m.title}", ""]
    if any(c.example_fixture for c in m.inputs.campaigns):
        L += ["> **EXAMPLE FIXTURE** — hand-written summary for testing the report generator; these numbers "
              "are NOT results of PeriSIF.", ""]
    if n:
        L += [f"**{npass} of {n} checks pass, {nfail} fail.**", ""]
    if m.missing:
        L += ["**Missing inputs:**", ""] + [f"- {_md(x)}" for x in m.missing] + [""]
    L += ["## Checks", ""]
    if m.checks:
        L += ["| check | id | case | kind | value | reference | source | rel. dev. | tolerance | basis | result | figure | run |",
              "|---|---|---|---|---:|---:|---|---:|---:|---|:---:|---|---|"]
        for c in m.checks:
            word = "INFO" if c.verdict == "INFO" else ("PASS" if c.passed is True else ("**FAIL**" if c.passed is False else "n/a"))
            fig = f"[{_md(c.figure.title)}]({c.figure.files['png']})" if c.figure else (f"missing: {_md(c.figure_key)}" if c.figure_key else "—")
            run = f"[{_md(os.path.basename(c.run_dir))}]({_rel(c.run_dir, m.out_dir)}/)" if c.run_dir else "—"
            dev = f"{c.deviation * 100:+.3g} %" if c.deviation is not None else "—"
            name = c.name + (f" ({c.note})" if c.note else "")
            value = fmt_num(c.value) + "".join(f" (earlier definition: {fmt_num(a.get('value'))})" for a in c.alternatives)
            L.append(f"| {_md(name)} | {_md(c.id)} | {_md(c.case)} | {_md(c.check_kind)} | {_md(value)} | {_md(fmt_num(c.reference))} | "
                     f"{_md(c.source)} | {dev} | {_md(tolerance_text(c.tolerance, c.kind, c.reference, c.tol_lo, c.tol_hi))} | "
                     f"{_md(c.reason)} | {word} | {fig} | {run} |")
    else:
        L.append("No checks (no campaign summary given).")
    if m.studies:
        from .studies import tables_markdown

        L += [""] + tables_markdown(m.studies)
        from .rate_study import comparison_markdown

        L += comparison_markdown(m.studies)
    if m.accuracy:
        from .accuracy import table_markdown

        L += [""] + table_markdown(m.accuracy, quantity_figures(m))
    from .lammps import section_markdown

    L += section_markdown(m.inputs)
    L += ["", "## Provenance", "", "| | |", "|---|---|"]
    L += [f"| {_md(k)} | {_md(v)} |" for k, v in provenance_rows(m.inputs)]
    L += [""] + [f"> {_md(w)}" for w in commit_warnings(m.inputs)]
    L += ["", "## Runs", "", "| run | case | method | status | resolution | wall time (s) | commit |", "|---|---|---|---|---|---:|---|"]
    for r in m.inputs.runs:
        L.append(f"| [{_md(r.name)}]({_rel(r.path, m.out_dir)}/) | {_md(r.case)} | {r.method} | {_md(r.status)} | "
                 f"{_md(r.resolution())} | {_md(fmt_num(r.result.get('wall_time_s')))} | {_md(r.commit)} |")
    L += ["", "## Figures", ""]
    for h, fs in figure_groups(m):
        L += [f"### {_md(h)}", ""]
        for f in fs:
            L += [f"- **[{_md(f.title)}]({f.files['png']})** ([SVG]({f.files['svg']}), key `{f.key}`): {_md(f.caption)} "
                  f"*{_md(f.provenance)}*"]
            L += [f"  - {_md(r)}" for r in f.references]
        L.append("")
    if m.ctx.errors:
        L += ["## Figures that could not be drawn", ""] + [f"- {_md(x)}" for x in m.ctx.errors] + [""]
    text = "\n".join(L) + "\n"
    with open(os.path.join(m.out_dir, "summary.md"), "w", encoding="utf-8") as f:
        f.write(text)
    return text
