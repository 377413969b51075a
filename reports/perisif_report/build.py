"""Running the figure builders: the context they see, saving PNG + SVG, and the caption's
provenance line (scene, resolution, commit) that every figure carries."""
from __future__ import annotations

import os
import traceback
from dataclasses import dataclass, field
from typing import Optional

from . import plotting as P
from .references import canonical_case, for_case, lines_from_summary
from .registry import builders_for_case, builders_for_quantity, builders_for_run, figure_name


@dataclass
class FigureRecord:
    key: str  # "<run key>/<name>", "<case>/<name>" or "<quantity slug>/<name>"
    name: str
    title: str
    caption: str  # what it shows
    provenance: str  # scene, resolution, commit
    files: dict  # {"png": rel path, "svg": rel path}
    scope: str  # "run" | "campaign" | "quantity"
    case: Optional[str]
    run: object = None
    quantity: Optional[str] = None  # scope "quantity": the accuracy_cost quantity
    references: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    @property
    def anchor(self) -> str:
        return "fig-" + file_stem(self.key)


def empty_axes(fig) -> list[str]:
    """The visible axes of a figure that show nothing: no line with a finite point, no marker or
    scatter collection, no patch, no image and no text (a panel that says why it has no data is
    not empty). A figure with one is not saved."""
    import numpy as np

    out = []
    for i, a in enumerate(fig.axes):
        if not a.get_visible():
            continue
        has = any(np.isfinite(np.asarray(l.get_xydata(), dtype=float)).all(axis=1).any() for l in a.get_lines()
                  if len(l.get_xydata()))
        has = has or any(len(getattr(c, "get_offsets", lambda: [])()) or len(c.get_paths()) for c in a.collections)
        has = has or bool(a.patches) or bool(a.images) or bool(a.texts)
        if not has:
            out.append(f"panel {i + 1} ({a.get_title() or a.get_ylabel() or 'untitled'})")
    return out


def file_stem(key: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in key.replace("/", "__"))


class Context:
    """What a builder may use: every input, the reference lines of a run's case (with those passed
    in summary.json), and the checks of a case."""

    def __init__(self, inputs, out_dir: str):
        self.inputs = inputs
        self.out_dir = out_dir
        self.figures: list[FigureRecord] = []
        self.errors: list[str] = []
        self._summary_lines = []
        for c in inputs.campaigns:
            self._summary_lines += list(c.summary.get("reference_lines", []) or [])
        self._refs = {}

    def refs(self, run):
        if run.key not in self._refs:
            self._refs[run.key] = for_case(run.case, run, lines_from_summary(self._summary_lines, run.case))
        return self._refs[run.key]

    def campaign_commits(self) -> str:
        """The commits of the campaigns given, for a figure's provenance."""
        return ", ".join(sorted({str(c.summary.get("git_commit", "?")) for c in self.inputs.campaigns}))

    def checks_of_case(self, case):
        return [ch for c in self.inputs.campaigns for ch in c.checks if canonical_case(ch.get("case")) == canonical_case(case)]

    # -----------------------------------------------------------------------------------------
    def _save(self, plot, key):
        empty = empty_axes(plot.fig)
        if empty:
            P.close(plot.fig)
            raise ValueError(f"empty axes: {', '.join(empty)}")
        os.makedirs(os.path.join(self.out_dir, "figures"), exist_ok=True)
        stem = file_stem(key)
        files = {}
        for ext in ("png", "svg"):
            rel = f"figures/{stem}.{ext}"
            plot.fig.savefig(os.path.join(self.out_dir, rel), format=ext, metadata={"Date": None} if ext == "svg" else None)
            files[ext] = rel
        P.close(plot.fig)
        return files

    def _run_builder(self, b, key, args, provenance, scope, case, run=None, quantity=None):
        try:
            plot = b.fn(self, *args)
        except Exception as e:  # one broken builder must not lose the rest of the report
            P.plt.close("all")
            tb = traceback.extract_tb(e.__traceback__)[-1]
            self.errors.append(f"figure {key}: {type(e).__name__}: {e} ({os.path.basename(tb.filename)}:{tb.lineno})")
            return
        if plot is None:
            return
        self.save_figure(plot, key, b.key, provenance, scope, case, run=run, quantity=quantity)

    def save_figure(self, plot, key, name, provenance, scope, case, run=None, quantity=None):
        """Writes the plot's files and records the figure; a figure that cannot be saved (an
        empty panel, a write error) is reported in the errors and returns None, so that it never
        loses the rest of the report."""
        try:
            files = self._save(plot, key)
        except Exception as e:
            P.plt.close("all")
            self.errors.append(f"figure {key}: saving failed: {type(e).__name__}: {e}")
            return None
        rec = FigureRecord(key=key, name=name, title=plot.title, caption=plot.caption, provenance=provenance,
                           files=files, scope=scope, case=case, run=run, references=list(plot.references),
                           notes=list(plot.notes), quantity=quantity)
        self.figures.append(rec)
        return rec

    def build_all(self):
        import warnings

        with warnings.catch_warnings():
            # All-NaN columns (an invalid contour, a failed run) are expected input: the figures
            # leave them out; numpy's warnings about them would only be noise.
            warnings.simplefilter("ignore", RuntimeWarning)
            return self._build_all()

    def _build_all(self):
        # Campaign figures, once per case (entries of every campaign given).
        by_case: dict = {}
        for c in self.inputs.campaigns:
            for e in c.entries:
                by_case.setdefault(canonical_case(e.case), []).append(e)
        for case, entries in sorted(by_case.items()):
            prov = f"Case {case}; {len(entries)} runs; campaign commit {self.campaign_commits()}."
            for b in builders_for_case(case, entries):
                self._run_builder(b, f"{case}/{b.key}", (case, entries), prov, "campaign", case)
        # Accuracy against cost, once per quantity of summary.json "accuracy_cost".
        from .accuracy import by_quantity, points_of

        for q in by_quantity(points_of(self.inputs)):
            prov = f"Quantity {q.name}; {len(q.points)} points; campaign commit {self.campaign_commits()}."
            for b in builders_for_quantity(q.name, q.points):
                self._run_builder(b, f"{q.slug}/{b.key}", (q.name, q.points), prov, "quantity", None, quantity=q.name)
        for run in self.inputs.runs:
            if not run.result:
                continue
            prov = f"Scene {run.scene_name()} (run {run.name}); {run.resolution()}; commit {run.commit}"
            if not run.ok:
                prov += f"; run status {run.status.upper()}"
            prov += "."
            for b in builders_for_run(run):
                self._run_builder(b, f"{run.key}/{b.key}", (run,), prov, "run", canonical_case(run.case), run)
        return self.figures

    def find_figure(self, key: Optional[str], run=None, case: Optional[str] = None) -> Optional[FigureRecord]:
        """A check's "figure": a full key ("<run key>/<name>", "<case>/<name>"), or a figure name
        (registry.FIGURE_ALIASES applied) of the check's run, else of its case's campaign figures."""
        if not key:
            return None
        for f in self.figures:
            if f.key == key or f.key.lower() == key.lower():
                return f
        name = figure_name(key)
        if run is not None:
            for f in self.figures:
                if f.run is run and f.name.lower() == name:
                    return f
        for f in self.figures:
            if f.scope == "campaign" and f.case == canonical_case(case) and f.name.lower() == name:
                return f
        return None
