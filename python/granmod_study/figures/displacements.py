"""The paper's figure "Displ35": group averages over equally oriented contacts of the
fluctuating relative displacements against theta, for shear at Gamma = 3.5 and kt/kn = 0.5
(normal: square, tangential from centre displacements: triangle, from rotations: x), with the
fitted alpha_n cos 2theta and -alpha_t^{u,omega} sin 2theta curves."""

import numpy as np
import matplotlib.pyplot as plt

from ..errors import DataError
from ..fits import slope_through_origin
from ..schema import MEASURED
from . import style

_SERIES = [("dn", "s", r"$\tilde\Delta_n$", r"\alpha_n", "cos"),
           ("dt_u", "^", r"$\tilde\Delta_t^u$", r"\alpha_t^u", "sin"),
           ("dt_w", "x", r"$\tilde\Delta_t^\omega$", r"\alpha_t^\omega", "sin")]


def shape(theta, kind):
    """The paper's affine shapes (eqn. DeltaE): cos 2theta (normal), -sin 2theta (tangential)."""
    return np.cos(2 * theta) if kind == "cos" else -np.sin(2 * theta)


def seed_averaged_bins(results, gamma, kt, method, load, figure):
    """Bin averages over the seeds: theta, and per column (mean, se) arrays; bins empty in any
    seed are dropped."""
    groups = [results.group(gamma, s, kt, method, load) for s in results.seeds]
    groups = [g for g in groups if g is not None]
    if not groups:
        raise DataError("group_averages.csv", f"figure {figure} needs method '{method}', load "
                        f"'{load}' at gamma_target {gamma:g}, kt_over_kn {kt:g}", "method")
    theta = groups[0]["theta_center"]
    for g in groups[1:]:
        if g["theta_center"].shape != theta.shape or not np.allclose(g["theta_center"], theta):
            raise DataError("group_averages.csv", "seeds use different bins", "theta_center")
    keep = np.all([g["count"] > 0 for g in groups], axis=0)
    out = {}
    for c in ("dn", "dt", "dt_u", "dt_w", "affine_n", "affine_t"):
        v = np.array([g[c][keep] for g in groups])
        se = v.std(axis=0, ddof=1) / np.sqrt(len(groups)) if len(groups) > 1 else 0 * v[0]
        out[c] = (v.mean(axis=0), se)
    return theta[keep], out


def displ35(results, outdir, options):
    """The paper's figure "Displ35" (shear, Gamma = options.displ_gamma, kt = options.displ_kt)."""
    gamma, kt = options.displ_gamma, options.displ_kt
    style.require_gamma(results, gamma, "displ35")
    style.require_kt(results, kt, "displ35")
    theta, bins = seed_averaged_bins(results, gamma, kt, MEASURED, "shear", "displ35")
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    fine = np.linspace(0, np.pi, 200)
    for (col, mk, label, sym, kind), colr in zip(_SERIES, style.COLORS):
        mean, se = bins[col]
        # The paper's fit: bin averages against eps_0 lbar cos 2theta (or -sin 2theta) at the
        # bin centres, as alpha_*_bins in moduli.csv.
        slope, r2 = slope_through_origin(shape(theta, kind), mean)
        ax.errorbar(np.degrees(theta), mean, yerr=se if np.any(se > 0) else None,
                    linestyle="", marker=mk, color=colr, markerfacecolor="none", capsize=2,
                    label=label)
        text = r"\cos 2\theta" if kind == "cos" else r"(-\sin 2\theta)"
        ax.plot(np.degrees(fine), slope * shape(fine, kind), color=colr, linewidth=1,
                label=f"${sym}\\,{text}$, ${sym} = {slope:.3f}$ ($R^2$ = {r2:.2f})")
    ax.axhline(0, color="grey", linewidth=0.8)
    ax.set_xlim(0, 180)
    ax.set_xticks(range(0, 181, 30))
    ax.set_xlabel(r"contact orientation $\theta$ (degrees)")
    ax.set_ylabel(r"$\overline{\tilde\Delta}(\theta) / (\epsilon_0 \bar l)$")
    ax.set_title(f"Relative displacements from the fluctuations, shear, "
                 f"{style.gamma_label(gamma)}, $k_t/k_n$ = {kt:g}")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return style.save(fig, outdir, "displ35", options)
