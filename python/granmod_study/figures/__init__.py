"""The study's figures (the paper's "Bulk", "Shear", "alphaDEM", "alphaTheory", "Displ35",
beta_n, and beyond the paper: packing pictures, fluctuation fields, shell convergence)."""

import matplotlib

matplotlib.use("Agg")

from .moduli import bulk, shear  # noqa: E402
from .alphas import alpha_dem, alpha_theory, beta_n  # noqa: E402
from .displacements import displ35  # noqa: E402
from .pictures import packing_pictures, fluctuation_pictures  # noqa: E402
from .shells import shell_convergence  # noqa: E402

# name -> function(results, outdir, options) -> list of written paths; in report order.
FIGURES = {
    "bulk": bulk,
    "shear": shear,
    "alpha_dem": alpha_dem,
    "alpha_theory": alpha_theory,
    "displ35": displ35,
    "beta_n": beta_n,
    "packing": packing_pictures,
    "fluctuation": fluctuation_pictures,
    "shell_convergence": shell_convergence,
}
