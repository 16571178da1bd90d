#!/usr/bin/python3
"""Prepare a packing, compute K and G by every method, and plot the group averages.

The exact linear response and quasi-static DEM (the two measurements), uniform strain, the
particle (1PF) and pair (PF) fluctuation theories and their one-shell extensions; then the
group averages over equally oriented contacts of the fluctuating relative displacements under
shear, normalised by eps0 lbar as in the paper (figure "Displ35"), one curve per method (the
DEM curve from the relaxed field of its shear path).

    PYTHONPATH=build/python /usr/bin/python3 examples/moduli_by_every_method.py -o moduli.png
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granmod  # noqa: E402

THEORIES = ["uniform", "1pf", "pf", "shell_1", "pair_shell_1"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=500)
    ap.add_argument("--target", type=float, default=4.5, help="target Gamma_lb")
    ap.add_argument("--kt-over-kn", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--bins", type=int, default=18)
    ap.add_argument("-o", "--output", default="moduli_by_every_method.png")
    args = ap.parse_args(argv)

    packing = granmod.prepare(particles=args.particles, target_coordination=args.target,
                              seed=args.seed)
    report = packing.preparation
    print(f"prepared {len(packing)} disks: Gamma_lb {report['coordination_load_bearing']:.4f}, "
          f"pressure {report['pressure']:.3g}, route {report['route']}")

    kt = args.kt_over_kn
    results = {"exact": granmod.moduli(packing, kt_over_kn=kt, method="static"),
               "dem": granmod.moduli(packing, kt_over_kn=kt, method="dem")}
    results.update(granmod.theory(packing, kt_over_kn=kt, methods=THEORIES, bins=args.bins))

    exact = results["exact"]
    print(f"{'method':>14} {'K/kn':>10} {'G/kn':>10} {'K/K_exact':>10} {'G/G_exact':>10}")
    for key, r in results.items():
        print(f"{key:>14} {r.K:10.5f} {r.G:10.5f} {r.K / exact.K:10.4f} {r.G / exact.G:10.4f}")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
    for key, r in results.items():
        g = granmod.group_averages(r, bins=args.bins)
        theta = np.degrees(g["centre"])
        scale = g["mean_length"]  # unit strain: eps0 = 1
        measured = key in ("exact", "dem")
        style = dict(marker={"exact": "o", "dem": "x"}.get(key, "."),
                     linewidth=2 if measured else 1, linestyle="-" if measured else "--")
        axes[0].plot(theta, g["shear_n"] / scale, label=key, **style)
        axes[1].plot(theta, g["shear_t"] / scale, label=key, **style)
    axes[0].set_ylabel(r"$\overline{\tilde\Delta}_n / (\epsilon_0 \bar l)$")
    axes[1].set_ylabel(r"$\overline{\tilde\Delta}_t / (\epsilon_0 \bar l)$")
    for ax in axes:
        ax.axhline(0, color="grey", linewidth=0.8)
        ax.set_xlabel(r"contact orientation $\theta$ (degrees)")
        ax.set_xlim(0, 180)
        ax.set_xticks(range(0, 181, 30))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Fluctuations under shear by method: N = {len(packing)}, "
                 f"$\\Gamma_{{lb}}$ = {report['coordination_load_bearing']:.3f}, "
                 f"$k_t/k_n$ = {kt:g}")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
