"""The figure registry: builders keyed by case name, with generic builders for any run.

A builder is a function that draws one figure and returns a `Plot` (or None when the run lacks
the data). Two scopes:

    @run_figure("k_vs_load", when=lambda run: run.quasi_static)        # any case (generic)
    @run_figure("k_vs_load", case="edge_crack")                        # replaces the generic one
    @campaign_figure("accuracy_cost")                                  # once per case of a campaign
    @quantity_figure("accuracy_vs_wall_time")                          # once per summary accuracy_cost quantity

For a run, the builders are: every generic builder whose `when` accepts it, with a case-specific
builder of the same key replacing the generic one, plus the case's extra keys. A new campaign
adds figures by dropping a module into perisif_report/figures/ (they are all imported), without
changing the core. The core saves PNG + SVG, names the file after the figure key
("<run key>/<figure>", "<case>/<figure>" or "<quantity slug>/<figure>") and writes the caption's provenance line itself
(scene, resolution, commit), so that no figure can be shown without it.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field
from typing import Callable, Optional

from .references import canonical_case


@dataclass
class Plot:
    fig: object  # matplotlib Figure
    title: str
    caption: str  # what it shows (the core adds scene, resolution, commit)
    references: list = field(default_factory=list)  # "label — source" strings, paper values included
    notes: list = field(default_factory=list)


@dataclass
class Builder:
    key: str
    fn: Callable
    case: Optional[str]  # None: generic
    when: Optional[Callable]
    scope: str  # "run", "campaign" or "quantity"
    order: int


# checks[].figure (verification/cases/cases.cpp) uses the builders' names; matching is
# case-insensitive.
FIGURE_ALIASES: dict = {}


def figure_name(name: str) -> str:
    return FIGURE_ALIASES.get(name, name).lower()


_RUN: list[Builder] = []
_CAMPAIGN: list[Builder] = []
_QUANTITY: list[Builder] = []
_loaded = False


def run_figure(key: str, case: Optional[str] = None, when: Optional[Callable] = None, order: int = 50):
    def deco(fn):
        _RUN.append(Builder(key, fn, canonical_case(case), when, "run", order))
        return fn

    return deco


def campaign_figure(key: str, case: Optional[str] = None, when: Optional[Callable] = None, order: int = 50):
    """fn(ctx, case, campaign_runs) for each case of the inputs; campaign_runs: the summary.json
    run entries of that case (CampaignRun) across the campaigns given."""

    def deco(fn):
        _CAMPAIGN.append(Builder(key, fn, canonical_case(case), when, "campaign", order))
        return fn

    return deco


def quantity_figure(key: str, when: Optional[Callable] = None, order: int = 50):
    """fn(ctx, quantity, points) for each quantity of summary.json "accuracy_cost" (points: its
    accuracy.CostPoint entries across the campaigns given). The figure key is
    "<slug of the quantity>/<key>" (accuracy.slug)."""

    def deco(fn):
        _QUANTITY.append(Builder(key, fn, None, when, "quantity", order))
        return fn

    return deco


def load_builtin_figures() -> None:
    """Import every module of perisif_report.figures (each registers its builders)."""
    global _loaded
    if _loaded:
        return
    from . import figures

    for m in sorted(pkgutil.iter_modules(figures.__path__), key=lambda m: m.name):
        importlib.import_module(f"{figures.__name__}.{m.name}")
    _loaded = True


def load_figure_module(path: str) -> None:
    """Import a Python file that registers more builders (cli --figures)."""
    import importlib.util
    import os

    load_builtin_figures()
    name = "perisif_report_extra_" + "".join(c if c.isalnum() else "_" for c in os.path.abspath(path))
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load {path}")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)


def _select(builders: list, case: Optional[str], accept) -> list[Builder]:
    case = canonical_case(case)
    chosen: dict[str, Builder] = {}
    for b in builders:
        if b.case is None and accept(b):
            chosen.setdefault(b.key, b)
    for b in builders:  # case-specific ones replace generic ones of the same key
        if b.case is not None and b.case == case and accept(b):
            chosen[b.key] = b
    return sorted(chosen.values(), key=lambda b: (b.order, b.key))


def _accepts(b: Builder, *args) -> bool:
    """b.when(*args); a `when` that raises (odd input) means the figure does not apply — the
    builder itself would fail on the same data."""
    if b.when is None:
        return True
    try:
        return bool(b.when(*args))
    except Exception:
        return False


def builders_for_run(run) -> list[Builder]:
    load_builtin_figures()
    return _select(_RUN, run.case, lambda b: _accepts(b, run))


def builders_for_case(case: str, entries: list) -> list[Builder]:
    load_builtin_figures()
    return _select(_CAMPAIGN, case, lambda b: _accepts(b, case, entries))


def builders_for_quantity(quantity: str, points: list) -> list[Builder]:
    load_builtin_figures()
    return _select(_QUANTITY, None, lambda b: _accepts(b, quantity, points))


def registered() -> dict:
    """{scope: [(key, case or '*')]}: what the report can draw (for --list-figures)."""
    load_builtin_figures()
    return {"run": [(b.key, b.case or "*") for b in _RUN], "campaign": [(b.key, b.case or "*") for b in _CAMPAIGN],
            "quantity": [(b.key, "*") for b in _QUANTITY]}
