"""Column schemas of the study's tables (docs/study-results.md)."""

from .csvtable import Col

PACKINGS = [
    Col("tag", "str"), Col("gamma_target"), Col("seed", "int"), Col("particles", "int"),
    Col("contacts", "int"), Col("load_bearing_contacts", "int"), Col("rattlers", "int"),
    Col("coordination_all"), Col("coordination_load_bearing"), Col("area_fraction"),
    Col("pressure"), Col("mean_diameter"), Col("number_density_load_bearing"),
    Col("branch_mean_over_diameter"), Col("branch_sq_mean_over_diameter_sq"),
    Col("fabric_anisotropy"), Col("packing_file", "str"),
]

COEFFICIENTS = ["beta_n", "alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega"]
BIN_COEFFICIENTS = [c + "_bins" for c in COEFFICIENTS]

MODULI = (
    [Col("gamma_target"), Col("seed", "int"), Col("kt_over_kn"), Col("method", "str"),
     Col("K"), Col("G"), Col("G_avg", optional=True)]
    + [Col(c, optional=True) for c in ("C11", "C22", "C12", "C33")]
    # Empty for methods that give the moduli only (the quasi-static DEM validation rows).
    + [Col(c, optional=True) for c in COEFFICIENTS]
    + [Col(c, optional=True) for c in BIN_COEFFICIENTS]
)

DISPLACEMENTS = ["dn", "dt", "dt_u", "dt_w", "affine_n", "affine_t"]

GROUP_AVERAGES = (
    [Col("gamma_target"), Col("seed", "int"), Col("kt_over_kn"), Col("method", "str"),
     Col("load", "str"), Col("bin", "int"), Col("theta_center"), Col("count", "int")]
    + [Col(c, optional=True) for c in DISPLACEMENTS]
)

PARTICLES = [Col("id", "int"), Col("x"), Col("y"), Col("radius"), Col("rattler", "int"),
             Col("vx"), Col("vy"), Col("w")]

CONTACTS = [Col("p", "int"), Col("q", "int"), Col("x_p"), Col("y_p"), Col("lx"), Col("ly"),
            Col("fn"), Col("ft")]

# Methods every (packing, kt/kn) must have: the measured modulus and the paper's three theories.
REQUIRED_METHODS = ["exact", "uniform", "1pf", "pf"]
MEASURED = "exact"
LOADS = ("isotropic", "shear")

# study.json: key -> accepted Python types.
STUDY_KEYS = {
    "schema_version": (int,),
    "granmod_version": (str,),
    "git_revision": (str,),
    "command": (str,),
    "configuration": (dict,),
    "gamma_targets": (list,),
    "kt_over_kn": (list,),
    "seeds": (list,),
    "stages": (list,),
    "total_seconds": (int, float),
    "packings": (list,),
    "pictures": (list,),
}
