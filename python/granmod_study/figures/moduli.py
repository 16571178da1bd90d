"""The paper's figures "Bulk" and "Shear": K/kn and G/kn against kt/kn for each Gamma
(measured solid, uniform strain dotted, 1PF dashed, PF dash-dotted, DEM validation markers) and
a last panel with the ratios of the estimates to the measured modulus."""

import math

import matplotlib.pyplot as plt

from ..schema import MEASURED
from . import style

_ESTIMATES = ["uniform", "1pf", "pf"]


def _modulus_figure(results, outdir, options, column, name, symbol):
    n = len(results.gammas)
    ncols = 2
    nrows = math.ceil((n + 1) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(10, 3.6 * nrows), squeeze=False)
    axes = axes.ravel()
    for ax, gamma in zip(axes, results.gammas):
        mk, col = style.marker(results, gamma), style.color(results, gamma)
        for method in [MEASURED] + _ESTIMATES:
            kt, mean, se = style.require_curve(results, method, gamma, column, name)
            style.plot_curve(ax, kt, mean, se, linestyle=style.LINESTYLES[method], marker=mk,
                             color=col, markerfacecolor="none" if method != MEASURED else col,
                             markersize=5, label=style.LABELS[method])
        kt, mean, se = results.curve("dem", gamma, column)
        if kt.size:
            ax.errorbar(kt, mean, yerr=se, linestyle="", marker=mk, markersize=10,
                        markerfacecolor="none", color="k", label=style.LABELS["dem"])
        ax.set_title(f"{symbol}: {style.gamma_label(gamma)}")
        ax.set_xlabel("$k_t/k_n$")
        ax.set_ylabel(f"${symbol}/k_n$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    ax = axes[n]
    for gamma in results.gammas:
        mk, col = style.marker(results, gamma), style.color(results, gamma)
        for method in _ESTIMATES:
            kt, mean, se = results.curve(method, gamma, column, reference=MEASURED)
            style.plot_curve(ax, kt, mean, se, linestyle=style.LINESTYLES[method], marker=mk,
                             color=col, markerfacecolor="none", markersize=5)
    ax.axhline(1.0, color="grey", linewidth=0.8)
    ax.set_title(f"estimate performance: ${symbol}^{{est}}/{symbol}$")
    ax.set_xlabel("$k_t/k_n$")
    ax.set_ylabel(f"${symbol}^{{est}}/{symbol}$")
    ax.grid(alpha=0.3)
    ax.legend(handles=style.method_handles(_ESTIMATES) + style.gamma_handles(results),
              fontsize=7)
    for extra in axes[n + 1:]:
        extra.set_visible(False)
    fig.suptitle(f"{'Bulk' if symbol == 'K' else 'Shear'} modulus ${symbol}$"
                 f" ({len(results.seeds)} seed{'s' if len(results.seeds) > 1 else ''} per Γ)")
    fig.tight_layout()
    return style.save(fig, outdir, name, options)


def bulk(results, outdir, options):
    """The paper's figure "Bulk"."""
    return _modulus_figure(results, outdir, options, "K", "bulk", "K")


def shear(results, outdir, options):
    """The paper's figure "Shear"."""
    return _modulus_figure(results, outdir, options, "G", "shear", "G")
