"""Shared figure style: the paper's symbols (Gamma = 3.5 square, 4 triangle, 5 circle) and line
styles (measured solid, uniform strain dotted, 1PF dashed, PF dash-dotted)."""

from dataclasses import dataclass, field

import matplotlib.pyplot as plt
from matplotlib.lines import Line2D

from ..errors import DataError

_MARKERS = {3.5: "s", 4.0: "^", 5.0: "o"}
_EXTRA_MARKERS = ["D", "v", "p", "h", "<", ">"]
LINESTYLES = {"exact": "-", "uniform": ":", "1pf": "--", "pf": "-."}
LABELS = {"exact": "exact (= DEM)", "dem": "DEM (validation)", "uniform": "uniform strain",
          "1pf": "1PF", "pf": "PF"}
COLORS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]


@dataclass
class Options:
    """Figure options (make_figures.py flags); defaults are the paper's cases."""

    theory_gamma: float = 3.5
    displ_gamma: float = 3.5
    displ_kt: float = 0.5
    shell_kt: float = 0.5
    dpi: int = 130
    extra: dict = field(default_factory=dict)
    # provenance written into every figure (PNG text chunks, SVG metadata); make_all fills
    # them from study.json
    source: str = ""
    description: str = ""


def marker(results, gamma):
    for g, m in _MARKERS.items():
        if abs(g - gamma) < 1e-9:
            return m
    i = results.gamma_index(gamma) or 0
    return _EXTRA_MARKERS[i % len(_EXTRA_MARKERS)]


def color(results, gamma):
    return COLORS[(results.gamma_index(gamma) or 0) % len(COLORS)]


def gamma_label(gamma):
    return f"Γ = {gamma:g}"


def require_gamma(results, gamma, figure):
    if results.gamma_index(gamma) is None:
        raise DataError("moduli.csv", f"figure {figure} needs gamma_target {gamma:g}",
                        "gamma_target")


def require_kt(results, kt, figure):
    if results.kt_index(kt) is None:
        raise DataError("moduli.csv", f"figure {figure} needs kt_over_kn {kt:g}", "kt_over_kn")


def require_curve(results, method, gamma, column, figure):
    kt, mean, se = results.curve(method, gamma, column)
    if kt.size == 0:
        raise DataError("moduli.csv", f"figure {figure} needs method '{method}' at gamma_target "
                        f"{gamma:g}", column)
    return kt, mean, se


def plot_curve(ax, kt, mean, se, **kw):
    """A curve with error bars (standard error over seeds) where any is non-zero."""
    if se.size and max(se) > 0:
        ax.errorbar(kt, mean, yerr=se, capsize=2, **kw)
    else:
        ax.plot(kt, mean, **kw)


def method_handles(methods):
    return [Line2D([], [], color="k", linestyle=LINESTYLES[m], label=LABELS[m]) for m in methods]


def gamma_handles(results):
    return [Line2D([], [], color=color(results, g), marker=marker(results, g), linestyle="",
                   markerfacecolor="none", label=gamma_label(g)) for g in results.gammas]


def save(fig, outdir, name, options):
    """Writes <name>.png and <name>.svg (reproducible SVG: fixed hash salt, no date), both with
    the provenance of `options` (Source: granmod version and git revision; Description: the
    study's command line)."""
    outdir.mkdir(parents=True, exist_ok=True)
    png, svg = outdir / f"{name}.png", outdir / f"{name}.svg"
    about = {k: v for k, v in (("Source", options.source),
                               ("Description", options.description)) if v}
    fig.savefig(png, dpi=options.dpi, metadata={"Software": None, **about})
    with plt.rc_context({"svg.hashsalt": "granmod"}):
        fig.savefig(svg, metadata={"Date": None, "Creator": None, **about})
    plt.close(fig)
    return [png, svg]
