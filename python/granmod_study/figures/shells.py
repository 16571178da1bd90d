"""Beyond the paper: convergence of the shell-fluctuation estimates (m neighbour shells
fluctuate, m = 0 is 1PF / PF) to the exact response: G(m)/G_exact against m and the relative
error on a log axis with the fitted decay length xi, err(m) ~ A exp(-m / xi)."""

import numpy as np
import matplotlib.pyplot as plt

from ..errors import DataError
from ..fits import decay_length
from ..schema import MEASURED
from . import style

CENTRES = (("particle", False, "1pf", "-"), ("pair", True, "pf", "--"))


def shell_series(results, gamma, kt, pair, column="G"):
    """(m, ratio mean, ratio se) of shell(m)/exact for m = 0 (1PF or PF) and every shell order
    present; None where the study has no shell rows for this centre."""
    orders = results.shell_orders(pair)
    if not orders:
        return None
    base = "pf" if pair else "1pf"
    names = [base] + [f"{'pair_' if pair else ''}shell_{m}" for m in orders]
    ms, means, ses = [], [], []
    for m, name in zip([0] + orders, names):
        s = results.stat(name, gamma, kt, column, reference=MEASURED)
        if s is not None:
            ms.append(m)
            means.append(s[0])
            ses.append(s[1])
    if len(ms) < 2:
        return None
    return np.array(ms, float), np.array(means), np.array(ses)


def shell_convergence(results, outdir, options):
    """Shell convergence of G at kt/kn = options.shell_kt, both centres, every Gamma."""
    kt = options.shell_kt
    style.require_kt(results, kt, "shell_convergence")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    drawn = 0
    for gamma in results.gammas:
        mk, col = style.marker(results, gamma), style.color(results, gamma)
        for centre, pair, _, ls in CENTRES:
            series = shell_series(results, gamma, kt, pair)
            if series is None:
                continue
            m, mean, se = series
            drawn += 1
            style.plot_curve(ax1, m, mean, se, linestyle=ls, marker=mk, color=col,
                             markerfacecolor="none",
                             label=f"{style.gamma_label(gamma)}, {centre}")
            err = np.abs(mean - 1.0)
            fit = decay_length(m, err)
            label = f"{style.gamma_label(gamma)}, {centre}"
            if fit is not None:
                xi, amp = fit
                label += f": ξ = {xi:.2f} shells"
                if np.isfinite(xi):
                    fine = np.linspace(0, m.max(), 50)
                    ax2.plot(fine, amp * np.exp(-fine / xi), color=col, linestyle=ls,
                             linewidth=0.8)
            ax2.plot(m, np.where(err > 0, err, np.nan), linestyle="", marker=mk, color=col,
                     markerfacecolor="none", label=label)
    if drawn == 0:
        raise DataError("moduli.csv", f"figure shell_convergence needs shell_M or pair_shell_M "
                        f"rows at kt_over_kn {kt:g}", "method")
    ax1.axhline(1.0, color="grey", linewidth=0.8)
    ax1.set_xlabel("shells m (m = 0: 1PF / PF)")
    ax1.set_ylabel(r"$G(m) / G_{exact}$")
    ax1.legend(fontsize=7)
    ax1.grid(alpha=0.3)
    ax2.set_yscale("log")
    ax2.set_xlabel("shells m")
    ax2.set_ylabel(r"$|G(m)/G_{exact} - 1|$")
    ax2.legend(fontsize=7)
    ax2.grid(alpha=0.3, which="both")
    fig.suptitle(f"Shell fluctuation: convergence to the exact response ($k_t/k_n$ = {kt:g})")
    fig.tight_layout()
    return style.save(fig, outdir, "shell_convergence", options)
