"""Reading what the C++ programs wrote: run directories (perisif, perisif_fem_*) and campaign
summaries. Nothing here plots; everything here tolerates a missing or partial file and records
what was missing, so that the report says so instead of crashing."""
from __future__ import annotations

import json
import math
import os
import tomllib
from dataclasses import dataclass, field
from typing import Optional

import numpy as np


class InputError(Exception):
    """An argument that is neither a run directory nor a campaign."""


@dataclass
class History:
    """/history of a perisif history.h5: one 1-D array per column, with its unit."""

    columns: dict = field(default_factory=dict)  # name -> np.ndarray
    units: dict = field(default_factory=dict)
    order: list = field(default_factory=list)

    def has(self, name: str) -> bool:
        return name in self.columns and len(self.columns[name]) > 0

    def get(self, name: str) -> Optional[np.ndarray]:
        return self.columns.get(name)

    def contours(self) -> list[int]:
        out = set()
        for n in self.columns:
            if n.startswith("J/contour") and n.endswith("/K_I"):
                try:
                    out.add(int(n[len("J/contour"):].split("/")[0]))
                except ValueError:
                    pass
        return sorted(out)


@dataclass
class Run:
    """One run directory. kind: "pd" (perisif), "fem_static" (perisif_fem_edge_crack),
    "fem_dynamic" (perisif_fem_kalthoff) or "unknown"."""

    path: str
    key: str  # unique, file-name safe: figure keys are "<key>/<figure>"
    name: str  # as the campaign calls it (summary.json runs[].name), else the folder name
    case: Optional[str]
    kind: str = "unknown"
    result: dict = field(default_factory=dict)
    scene: dict = field(default_factory=dict)
    history: Optional[History] = None
    final_state: Optional[dict] = None
    fem_history: Optional[dict] = None
    problems: list = field(default_factory=list)  # what was missing or unreadable
    campaign: Optional["Campaign"] = None

    # -- convenience ---------------------------------------------------------------------------
    @property
    def method(self) -> str:
        return "fem" if self.kind.startswith("fem") else ("pd" if self.kind == "pd" else "?")

    @property
    def status(self) -> str:
        if not self.result:
            return "missing"
        return str(self.result.get("status", "?"))

    @property
    def ok(self) -> bool:
        return self.status in ("completed", "ok")

    @property
    def commit(self) -> str:
        r = self.result
        return str((r.get("provenance") or {}).get("git_commit") or r.get("git_commit") or "?")

    @property
    def quasi_static(self) -> bool:
        mode = (self.scene.get("solver") or {}).get("mode")
        if mode:
            return mode == "quasi_static"
        return bool(self.result.get("load_steps"))

    def resolution(self) -> str:
        """One line: what discretisation this run is."""
        r = self.result
        if self.kind == "pd":
            m = r.get("model") or (self.scene.get("discretization") or {})
            parts = []
            if m.get("dx") is not None:
                parts.append(f"Δx = {fmt_length(m['dx'])}")
            if m.get("m") is not None:
                parts.append(f"m = {m['m']:g}")
            if m.get("delta") is not None:
                parts.append(f"δ = {fmt_length(m['delta'])}")
            if m.get("particles") is not None:
                parts.append(f"{int(m['particles']):,} particles")
            if m.get("dimension") is not None:
                parts.append(f"{m['dimension']}D")
            return ", ".join(parts) or "resolution unknown"
        if self.kind == "fem_static":
            lv = r.get("levels") or []
            fem = r.get("fem") or {}
            if lv:
                return (f"deal.II Q{fem.get('degree', '?')}, levels {lv[0].get('level')}–{lv[-1].get('level')}, "
                        f"finest {int(lv[-1].get('n_dofs', 0)):,} dofs")
        if self.kind == "fem_dynamic":
            runs = r.get("runs") or []
            fem = r.get("fem") or {}
            if runs:
                hs = ", ".join(fmt_length(x["h"]) for x in runs if "h" in x)
                return f"deal.II Q{fem.get('degree', '?')}, h = {hs}, finest {int(runs[-1].get('n_dofs', 0)):,} dofs"
        return "resolution unknown"

    def scene_name(self) -> str:
        return str(self.result.get("scene") or (self.scene.get("scene") or {}).get("name") or self.case or "?")


@dataclass
class CampaignRun:
    """One entry of summary.json "runs" (a point of the accuracy-against-cost chart)."""

    name: str
    case: str
    method: str
    dir: str  # absolute
    dx: Optional[float]
    m: Optional[float]
    size: Optional[float]
    wall_time_s: Optional[float]
    threads: Optional[int]
    error: Optional[float]  # relative error against the reference (numeric "error" or "rel_error")
    level: Optional[object]
    raw: dict
    failure: str = ""  # a string "error" (what the campaign runner writes when the run failed)
    ok: Optional[bool] = None


@dataclass
class Campaign:
    path: str  # the campaign directory
    summary: dict
    checks: list
    entries: list  # CampaignRun
    example_fixture: bool = False
    accuracy_cost: list = field(default_factory=list)  # accuracy.CostPoint


# ---------------------------------------------------------------------------------------------


def fmt_length(x: float) -> str:
    x = float(x)
    if x == 0:
        return "0 m"
    ax = abs(x)
    if ax < 1e-3:
        return f"{x * 1e6:.4g} µm"
    if ax < 1:
        return f"{x * 1e3:.4g} mm"
    return f"{x:.4g} m"


def _read_json(path: str, problems: list) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        problems.append(f"missing {os.path.basename(path)}")
    except (OSError, ValueError) as e:
        problems.append(f"unreadable {os.path.basename(path)}: {e}")
    return {}


def _read_toml(path: str, problems: list) -> dict:
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        return {}
    except (OSError, tomllib.TOMLDecodeError) as e:
        problems.append(f"unreadable {os.path.basename(path)}: {e}")
        return {}


def read_history(path: str, problems: list) -> Optional[History]:
    import h5py

    if not os.path.exists(path):
        problems.append("missing history.h5")
        return None
    try:
        with h5py.File(path, "r") as f:
            if "history" not in f:
                problems.append("history.h5 has no /history group")
                return None
            g = f["history"]
            cols = [c.decode() if isinstance(c, bytes) else str(c) for c in g.attrs.get("columns", [])]
            h = History()
            names = cols
            if not names:  # fall back on walking the group
                names = []
                g.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
            for n in names:
                if n not in g:
                    problems.append(f"history.h5: column {n} listed but absent")
                    continue
                d = g[n]
                h.columns[n] = np.asarray(d[()], dtype=float).ravel()
                u = d.attrs.get("unit", "")
                h.units[n] = u.decode() if isinstance(u, bytes) else str(u)
                h.order.append(n)
            if not any(len(v) for v in h.columns.values()):
                problems.append("history.h5 has no rows")
                return None
            return h
    except OSError as e:
        problems.append(f"unreadable history.h5: {e}")
        return None


def read_final_state(path: str, problems: list) -> Optional[dict]:
    import h5py

    if not os.path.exists(path):
        problems.append("missing final_state.h5")
        return None
    try:
        with h5py.File(path, "r") as f:
            out = {k: np.asarray(f[k][()], dtype=float).ravel() for k in ("x", "y", "damage", "ux", "uy", "z")
                   if k in f}
            out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        if "x" not in out or "y" not in out or "damage" not in out:
            problems.append("final_state.h5 lacks x, y or damage")
            return None
        return out
    except OSError as e:
        problems.append(f"unreadable final_state.h5: {e}")
        return None


def read_fem_dynamic_history(path: str, problems: list) -> Optional[dict]:
    """history.h5 of perisif_fem_kalthoff: one group per run label with t, K_I[ring][sample],
    K_II, J, energies."""
    import h5py

    if not os.path.exists(path):
        return None
    try:
        out = {}
        with h5py.File(path, "r") as f:
            for label, g in f.items():
                if not isinstance(g, h5py.Group):
                    continue
                out[label] = {k: np.asarray(g[k][()], dtype=float) for k in g if isinstance(g[k], h5py.Dataset)}
                out[label]["attrs"] = dict(g.attrs)
        return out
    except OSError as e:
        problems.append(f"unreadable history.h5: {e}")
        return None


def classify(result: dict) -> str:
    prog = str(result.get("program", ""))
    if prog.startswith("perisif_fem") or result.get("case") in ("static_crack", "elastodynamic_crack"):
        if result.get("case") == "static_crack" or "levels" in result:
            return "fem_static"
        if result.get("case") == "elastodynamic_crack" or "convergence" in result:
            return "fem_dynamic"
        return "fem_static"
    if "model" in result or "time_step" in result or "provenance" in result:
        return "pd"
    return "unknown"


def load_run(path: str, key: str, name: Optional[str] = None, case: Optional[str] = None,
             campaign: Optional[Campaign] = None) -> Run:
    path = os.path.abspath(path)
    run = Run(path=path, key=key, name=name or os.path.basename(path.rstrip("/")), case=case, campaign=campaign)
    if not os.path.isdir(path):
        run.problems.append("run directory missing")
        return run
    run.result = _read_json(os.path.join(path, "result.json"), run.problems)
    run.kind = classify(run.result) if run.result else "unknown"
    scene_file = "scene.toml" if run.kind.startswith("fem") else "scene.resolved.toml"
    run.scene = _read_toml(os.path.join(path, scene_file), run.problems)
    if not run.scene:
        run.scene = _read_toml(os.path.join(path, "scene.resolved.toml" if scene_file == "scene.toml" else "scene.toml"),
                               run.problems)
    if run.case is None:
        run.case = run.result.get("scene") or (run.scene.get("scene") or {}).get("name")
    if run.kind == "pd":
        run.history = read_history(os.path.join(path, "history.h5"), run.problems)
        run.final_state = read_final_state(os.path.join(path, "final_state.h5"), run.problems)
    elif run.kind == "fem_dynamic":
        run.fem_history = read_fem_dynamic_history(os.path.join(path, "history.h5"), run.problems)
    return run


def _num(x) -> Optional[float]:
    try:
        v = float(x)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def load_campaign(path: str) -> Campaign:
    path = os.path.abspath(path)
    summary_file = path if path.endswith(".json") else os.path.join(path, "summary.json")
    cdir = os.path.dirname(summary_file)
    with open(summary_file, encoding="utf-8") as f:
        s = json.load(f)
    entries = []
    for r in s.get("runs", []):
        method = str(r.get("method", "pd"))
        err = r.get("error")
        rel = _num(r.get("rel_error")) if r.get("rel_error") is not None else (
            _num(err) if isinstance(err, (int, float)) and not isinstance(err, bool) else None)
        failure = err if isinstance(err, str) else ""
        dx, m = _num(r.get("dx")), _num(r.get("m"))
        if method == "fem":  # the runner writes dx = m = 0 for the FEM programs
            dx = dx or None
            m = m or None
        entries.append(CampaignRun(
            name=str(r.get("name", r.get("dir", "?"))), case=str(r.get("case", "?")),
            method=method, dir=os.path.normpath(os.path.join(cdir, str(r.get("dir", "")))),
            dx=dx, m=m, size=_num(r.get("size")),
            wall_time_s=_num(r.get("wall_time_s")), threads=r.get("threads"), error=rel,
            level=r.get("level", r.get("label")), raw=r, failure=failure,
            ok=r.get("ok") if isinstance(r.get("ok"), bool) else None))
    from .accuracy import parse_points

    return Campaign(path=cdir, summary=s, checks=list(s.get("checks", [])), entries=entries,
                    example_fixture=bool(s.get("example_fixture", False)),
                    accuracy_cost=parse_points(s.get("accuracy_cost"), summary_file))


@dataclass
class Inputs:
    campaigns: list = field(default_factory=list)
    runs: list = field(default_factory=list)  # Run, each directory once

    def run_at(self, path: str) -> Optional[Run]:
        p = os.path.realpath(path)
        for r in self.runs:
            if os.path.realpath(r.path) == p:
                return r
        return None

    def runs_of_case(self, case: Optional[str], kind_prefix: str = "") -> list:
        from .references import canonical_case

        return [r for r in self.runs if canonical_case(r.case) == canonical_case(case) and r.kind.startswith(kind_prefix)]


def _safe(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in s) or "run"


def gather(args: list[str]) -> Inputs:
    """Each argument: a campaign directory (summary.json), a summary.json, or a run directory."""
    inp = Inputs()
    used_keys: set = set()

    def add(path, name=None, case=None, campaign=None):
        if inp.run_at(path) is not None:
            return
        base = _safe(os.path.basename(os.path.normpath(path)))
        key, i = base, 2
        while key in used_keys:
            key, i = f"{base}-{i}", i + 1
        used_keys.add(key)
        inp.runs.append(load_run(path, key, name, case, campaign))

    for a in args:
        if (os.path.isfile(a) and a.endswith(".json") and os.path.basename(a) != "result.json") or \
                os.path.isfile(os.path.join(a, "summary.json")):
            try:
                c = load_campaign(a)
            except (OSError, ValueError) as e:
                raise InputError(f"{a}: cannot read the campaign summary: {e}")
            inp.campaigns.append(c)
            by_dir: dict = {}
            for e in c.entries:
                by_dir.setdefault(os.path.realpath(e.dir), []).append(e)
            for ch in c.checks:
                if ch.get("run_dir"):  # "" when the check belongs to no single run
                    d = os.path.normpath(os.path.join(c.path, ch["run_dir"]))
                    by_dir.setdefault(os.path.realpath(d), [])
            for d, es in by_dir.items():
                # Several entries may share one directory (a FEM run holds every mesh level).
                name = es[0].name if len(es) == 1 else os.path.basename(d)
                add(d if not es else es[0].dir, name, es[0].case if es else None, c)
        elif os.path.isdir(a):
            if not os.path.exists(os.path.join(a, "result.json")):
                raise InputError(f"{a}: neither a run directory (result.json) nor a campaign (summary.json)")
            add(a)
        elif os.path.exists(a):
            raise InputError(f"{a}: neither a run directory, a campaign directory nor a summary.json")
        else:
            raise InputError(f"{a}: no such file or directory")
    return inp
