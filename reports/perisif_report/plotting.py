"""Matplotlib set-up and the small drawing helpers the figure builders share."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "figure.dpi": 100,
    "savefig.dpi": 130,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "svg.fonttype": "none",   # text stays text in the SVG; no embedded fonts needed
    "svg.hashsalt": "perisif",  # reproducible SVG ids
    "axes.prop_cycle": matplotlib.cycler(color=["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                                 "#8c564b", "#e377c2", "#17becf"]),
})

REF_COLOR = "#444444"
PAPER_COLOR = "#b8860b"
FEM_COLOR = "#000000"
MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*", "<", ">"]


def figure(nrows=1, ncols=1, w=6.4, h=4.0, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(w, h), squeeze=False, **kw)
    return fig, axes


def close(fig) -> None:
    plt.close(fig)


def time_scale(t_max: float):
    """(factor, unit) so that t * factor is a readable number."""
    t_max = abs(t_max) if t_max and math.isfinite(t_max) else 1.0
    if t_max < 1e-3:
        return 1e6, "µs"
    if t_max < 1.0:
        return 1e3, "ms"
    return 1.0, "s"


K_UNIT = "MPa√m"
K_FACTOR = 1e-6


def masked(y, valid=None):
    """y with NaN where `valid` (0/1 column) is 0."""
    y = np.asarray(y, dtype=float).copy()
    if valid is not None and len(valid) == len(y):
        y[np.asarray(valid) < 0.5] = np.nan
    return y


def ref_style(line):
    return dict(color=PAPER_COLOR if line.is_paper else REF_COLOR, linestyle=line.style, linewidth=1.1)


def draw_hlines(ax, lines, factor=1.0):
    drawn = []
    for l in lines:
        if l.kind != "hline":
            continue
        ax.axhline(l.value * factor, label=l.label, **ref_style(l))
        drawn.append(l)
    return drawn


def draw_vlines(ax, lines, factor=1.0, xlim=None):
    """Vertical reference lines inside xlim (a line far outside the data would only squash it)."""
    drawn = []
    for l in lines:
        if l.kind != "vline":
            continue
        x = l.value * factor
        if xlim is not None and not (xlim[0] <= x <= xlim[1] * 1.25):
            continue
        ax.axvline(x, label=l.label, **ref_style(l))
        drawn.append(l)
    return drawn


def ref_strings(lines) -> list[str]:
    out = []
    for l in lines:
        s = f"{l.label} — {l.source}"
        if l.is_paper:
            s += " (paper: a comparison, not a tolerance)"
        out.append(s)
    return out


def finite(a) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return a[np.isfinite(a)]


def tidy_log(ax) -> None:
    """Log axes spanning at least one decade (a narrower range fills the axis with overlapping
    minor labels; over one decade matplotlib labels a readable subset of them)."""
    for axis, get, set_ in ((ax.xaxis, ax.get_xlim, ax.set_xlim), (ax.yaxis, ax.get_ylim, ax.set_ylim)):
        if axis.get_scale() != "log":
            continue
        lo, hi = get()
        if lo > 0 and hi > 0 and hi / lo < 10:
            g = math.sqrt(10.5 / (hi / lo))
            set_(lo / g, hi * g)
            lo, hi = get()
        # Fewer than two labelled decades: label some minor ticks too (with two or more, the
        # minor labels only crowd them).
        if lo > 0 and math.floor(math.log10(hi)) - math.ceil(math.log10(lo)) + 1 < 2:
            from matplotlib.ticker import LogFormatterSciNotation

            axis.set_minor_formatter(LogFormatterSciNotation(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
