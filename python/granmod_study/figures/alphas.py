"""The paper's figures "alphaDEM" (alpha_n^sh, alpha_t, alpha_t^omega, alpha_t^u measured, for
each Gamma), "alphaTheory" (the same from measured, 1PF and PF at Gamma = 3.5) and beta_n
against kt/kn (Section 4.3). Per-contact slopes (DESIGN.md section 2)."""

import matplotlib.pyplot as plt

from ..schema import MEASURED
from . import style

ALPHAS = [("alpha_n", r"$\alpha_n^{sh}$"), ("alpha_t", r"$\alpha_t$"),
          ("alpha_t_omega", r"$\alpha_t^\omega$"), ("alpha_t_u", r"$\alpha_t^u$")]


def _axes_2x2(title):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.2))
    fig.suptitle(title)
    return fig, axes.ravel()


def _finish(ax, ylabel):
    ax.axhline(0.0, color="grey", linewidth=0.8)
    ax.set_xlabel("$k_t/k_n$")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)


def alpha_dem(results, outdir, options):
    """The paper's figure "alphaDEM"."""
    fig, axes = _axes_2x2("Fluctuation coefficients under shear (measured)")
    for ax, (column, label) in zip(axes, ALPHAS):
        for gamma in results.gammas:
            kt, mean, se = style.require_curve(results, MEASURED, gamma, column, "alpha_dem")
            style.plot_curve(ax, kt, mean, se, linestyle="-", marker=style.marker(results, gamma),
                             color=style.color(results, gamma), markerfacecolor="none",
                             label=style.gamma_label(gamma))
        _finish(ax, label)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return style.save(fig, outdir, "alpha_dem", options)


def alpha_theory(results, outdir, options):
    """The paper's figure "alphaTheory" at Gamma = options.theory_gamma (3.5)."""
    gamma = options.theory_gamma
    style.require_gamma(results, gamma, "alpha_theory")
    fig, axes = _axes_2x2("Fluctuation coefficients: measured, 1PF, PF "
                          f"({style.gamma_label(gamma)})")
    mk = style.marker(results, gamma)
    for ax, (column, label) in zip(axes, ALPHAS):
        for method in (MEASURED, "1pf", "pf"):
            kt, mean, se = style.require_curve(results, method, gamma, column, "alpha_theory")
            style.plot_curve(ax, kt, mean, se, linestyle=style.LINESTYLES[method], marker=mk,
                             color="k", markerfacecolor="none", label=style.LABELS[method])
        _finish(ax, label)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return style.save(fig, outdir, "alpha_theory", options)


def beta_n(results, outdir, options):
    """beta_n (isotropic load) against kt/kn: measured solid, 1PF dashed, PF dash-dotted."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for gamma in results.gammas:
        for method in (MEASURED, "1pf", "pf"):
            kt, mean, se = style.require_curve(results, method, gamma, "beta_n", "beta_n")
            style.plot_curve(ax, kt, mean, se, linestyle=style.LINESTYLES[method],
                             marker=style.marker(results, gamma),
                             color=style.color(results, gamma), markerfacecolor="none")
    _finish(ax, r"$\beta_n$")
    ax.set_title(r"Isotropic compression: $\beta_n$, $K = (1+\beta_n) K^\epsilon$")
    ax.legend(handles=style.method_handles([MEASURED, "1pf", "pf"]) + style.gamma_handles(results),
              fontsize=7)
    fig.tight_layout()
    return style.save(fig, outdir, "beta_n", options)
