"""granmod: micromechanics of two-dimensional granular assemblies, from Python.

The same library as the `granmod` command line (packings, DEM preparation, exact and DEM
moduli, the homogenisation theories of Agnolin & Kruyt, the fluctuation analysis, VTK output),
with numpy arrays in and out. Every number comes from the C++ library; this module only adds
Pythonic names and defaults.

    import granmod
    packing = granmod.prepare(particles=500, target_coordination=4.5, seed=1)
    exact = granmod.moduli(packing, kt_over_kn=0.5)             # .K, .G, .voigt, .fluctuations
    dem = granmod.moduli(packing, kt_over_kn=0.5, method="dem")
    theories = granmod.theory(packing, kt_over_kn=0.5, methods=["uniform", "1pf", "pf"])
    packing.save("packing.data")

Conventions (docs/ARCHITECTURE.md): mean diameter 1, kn = 1 unless given, tension positive,
the Voigt stiffness in components (xx, yy, xy) with engineering shear. Errors raise
`InputError` (a ValueError: bad input) or `ComputeError` (a RuntimeError: no correct answer
possible) with the CLI's one-line messages. Long computations release the GIL.
"""

from __future__ import annotations

import re
import sys
import warnings
from typing import Any, Callable, Iterable, Optional, Union

import numpy as np

from . import _granmod
from ._granmod import (
    ComputeError,
    ContactNetwork,
    DemModuli,
    DumpFrames,
    FloppyNetworkError,
    InputError,
    LoadResponse,
    Packing,
    PredictedResponse,
    StaticModuli,
    TheoryResult,
    bin_slope,
    contacts,
    fluctuation_coefficients,
    generate,
    group_average,
    load,
    orientation_bin,
    orientation_density,
    ratio_histogram,
    read_dump_frames,
    remove_rattlers,
    write_cell_vtp,
    write_contacts_vtp,
    write_particles_vtp,
)

__version__: str = _granmod.__version__
git_revision: str = _granmod.git_revision

__all__ = [
    "ComputeError", "ContactNetwork", "DemModuli", "DumpFrames", "FloppyNetworkError",
    "InputError", "LoadResponse", "Packing", "PredictedResponse", "StaticModuli", "TheoryResult",
    "TheoryResults", "bin_slope", "contacts", "fluctuation_coefficients", "generate",
    "group_average", "group_averages", "load", "moduli", "orientation_bin",
    "orientation_density", "prepare", "ratio_histogram", "read_dump_frames", "remove_rattlers",
    "theory", "write_cell_vtp", "write_contacts_vtp", "write_particles_vtp", "write_vtk",
]

ProgressCallback = Callable[[dict], Any]
Moduli = Union[StaticModuli, DemModuli]


def _print_progress(p: dict) -> None:
    # The same line as `granmod prepare` shows on a terminal.
    sys.stderr.write(
        "[{trial:3d}] {stage:<28} phi {area_fraction:.5f}  Gamma_lb "
        "{coordination_load_bearing:.4f}  p {pressure:.3e}  residual {residual:.1e}  "
        "steps {steps} / {max_steps}\n".format(**p))
    sys.stderr.flush()


def prepare(particles: Optional[int] = None, target_coordination: float = 4.0, seed: int = 1,
            *, packing: Optional[Packing] = None, radius_cv: float = 0.25,
            tolerance: float = 0.02, route: str = "auto", friction: Optional[float] = None,
            kn: float = 1.0, kt_over_kn: float = 0.5,
            start_area_fraction: Optional[float] = None, force_tolerance: float = 5e-10,
            max_steps: int = 4_000_000, max_trials: int = 60, quiet: bool = True,
            progress: Optional[ProgressCallback] = None,
            progress_file: Optional[str] = None,
            allow_unreached: bool = False) -> Packing:
    """A static packing at the target load-bearing coordination number Gamma_lb.

    As `granmod prepare`: from a random gas of `particles` log-normal disks (`radius_cv`,
    `seed`), or from `packing` (any packing; its positions are the initial guess), by the
    paper's DEM routes (frictionless compression for targets >= 4, frictional below; `route`
    "auto", "frictionless" or "frictional"). The final state is relaxed to `force_tolerance`
    times the mean contact force.

    Progress: silent by default (`quiet=True`); `quiet=False` prints the CLI's progress line
    to stderr after each trial; `progress(dict)` is called after each trial instead (keys
    trial, stage, area_fraction, coordination_load_bearing, pressure, residual, steps,
    max_steps). Ctrl-C stops the run and raises KeyboardInterrupt.

    `progress_file` (as `granmod prepare --progress-file`): the preparation keeps its progress
    in this file after each trial; after Ctrl-C, a crash or an exhausted `max_steps`, the same
    call goes on from the last trial to the packing an uninterrupted call returns, bit for bit
    (the report then has `resumed` and `resumed_trials`). A file written with other parameters
    or from another gas raises InputError. It is removed when the preparation is over for good
    (the target reached, or an ending a rerun would repeat).

    The report (the `prepare` object of `granmod prepare --json`) is attached as
    `packing.preparation`. A target that cannot be reached raises ComputeError with the reason,
    unless `allow_unreached=True` (then the closest state is returned; see its report).
    """
    if (particles is None) == (packing is None):
        raise InputError("give either particles=N or packing=START (not both)")
    start = packing if packing is not None else generate(particles, radius_cv=radius_cv,
                                                         seed=seed)
    callback = progress if progress is not None else (None if quiet else _print_progress)
    result, report = _granmod.prepare_packing(
        start, target_coordination, tolerance=tolerance, route=route, friction=friction, kn=kn,
        kt_over_kn=kt_over_kn, start_area_fraction=start_area_fraction,
        force_tolerance=force_tolerance, max_steps=max_steps, max_trials=max_trials,
        progress=callback, progress_file=None if progress_file is None else str(progress_file))
    if not report["reached"] and not allow_unreached:
        raise ComputeError(report["message"])
    result.preparation = report
    return result


def moduli(packing: Packing, kt_over_kn: float = 0.5, method: str = "static",
           prestress: bool = False, *, kn: float = 1.0, solver: str = "cholmod",
           eps0: float = 1e-4, force_tolerance: float = 1e-9, bins: int = 18,
           relaxation: Optional[str] = None, damping: Optional[float] = None,
           progress: Optional[ProgressCallback] = None) -> Moduli:
    """Elastic moduli of `packing` with bonded contacts (kt = kt_over_kn * kn).

    method "static": the exact linear response (a StaticModuli, also with `.identities`).
    method "dem": quasi-static DEM with strain `eps0` on each loading path, relaxed to
    `force_tolerance` by FIRE (`relaxation="fire"`, the default) or, as in the paper, by damped
    dynamics (`relaxation="damped"`, drag `damping` sqrt(kn / mean mass), default 0.05); a
    DemModuli, also with `.steps`, `.residual`, `.converged`. `progress(dict)` is called at
    most 10 times a second and at the start and the end of every relaxation (keys path,
    path_index, paths, steps, residual, tolerance; silent without it); Ctrl-C or an exception
    in it stops the relaxation and is raised. Both carry
    their fluctuation field per unit strain: `.network` (the load-bearing contacts),
    `.isotropic` and `.shear` (per-contact and per-particle arrays), `.fluctuations`,
    `.histograms`, `.load_bearing`.
    `prestress=True` keeps the forces of the prepared state (incremental Cauchy stress); a
    RuntimeWarning says when those forces are not in equilibrium (a frictional preparation).
    `.K`, `.G`, `.G_avg`, `.voigt` (3x3) and `.to_dict()` match `granmod moduli --json`.
    """
    if method == "static":
        if relaxation is not None or damping is not None or progress is not None:
            raise InputError("relaxation, damping and progress apply to method 'dem'")
    if method == "dem":
        if damping is not None and relaxation != "damped":
            raise InputError("damping applies to relaxation 'damped'")
        result = _granmod.dem_moduli(packing, kt_over_kn, kn=kn, prestress=prestress, eps0=eps0,
                                     force_tolerance=force_tolerance, bins=bins,
                                     relaxation=relaxation or "fire",
                                     damping=0.05 if damping is None else damping,
                                     progress=progress)
    elif method == "static":
        result = _granmod.static_moduli(packing, kt_over_kn, kn=kn, prestress=prestress,
                                        solver=solver, eps0=eps0, bins=bins)
    else:
        raise InputError(f"method '{method}': expected static or dem")
    if prestress:
        _warn_unless_balanced(result.to_dict().get("prestress_imbalance", 0.0))
    return result


def _warn_unless_balanced(imbalance: float) -> None:
    """prestress=True takes the prepared state for a frictionless equilibrium of its overlap
    springs (docs/theory.md section 4), as `granmod moduli --prestress` warns on the CLI."""
    if imbalance > 1e-3:
        warnings.warn(f"prestress: the prepared normal forces are not in equilibrium (largest "
                      f"net force {imbalance:.2g} of the mean contact force; prepared with "
                      "friction?), so the prestressed moduli are not those of a static state",
                      RuntimeWarning, stacklevel=3)


_SHELLED = re.compile(r"^(shell|pair_shell)[_:](\d+)(?:-(\d+))?$")


def _parse_methods(methods: Union[str, Iterable[str]]) -> list[tuple[str, int]]:
    """Method names as the JSON keys them (uniform, 1pf, pf, shell_M, pair_shell_M, exact) or
    as the CLI's --methods (shell:M, shell:M1-M2, comma-separated)."""
    names = methods.split(",") if isinstance(methods, str) else list(methods)
    out: list[tuple[str, int]] = []
    for name in names:
        if not isinstance(name, str):
            raise InputError(f"methods: expected names, got {name!r}")
        name = name.strip()
        if not name:
            continue
        if name in ("uniform", "1pf", "pf", "exact"):
            out.append((name, 0))
            continue
        m = _SHELLED.match(name)
        if not m:
            raise InputError(f"methods: unknown method '{name}' (use uniform, 1pf, pf, "
                             "shell_M, pair_shell_M, exact)")
        lo = int(m.group(2))
        hi = int(m.group(3)) if m.group(3) else lo
        if hi < lo:
            raise InputError(f"methods: '{name}': expected M1-M2 with M1 <= M2")
        out.extend((m.group(1), k) for k in range(lo, hi + 1))
    if not out:
        raise InputError("methods: no method given")
    return out


class TheoryResults(dict):
    """{method key: TheoryResult}, in the order asked, keyed like `granmod theory --json`;
    `.info` is the packing's `info` object and `.to_dict()` the JSON's `theory` object."""

    info: dict

    def to_dict(self) -> dict:
        return {key: result.to_dict() for key, result in self.items()}


def theory(packing: Packing, kt_over_kn: float = 0.5,
           methods: Union[str, Iterable[str]] = ("uniform", "1pf", "pf"), *, kn: float = 1.0,
           bins: int = 18) -> TheoryResults:
    """The homogenisation predictions of the moduli, as `granmod theory`.

    methods: "uniform" (affine), "1pf" (particle fluctuation), "pf" (pair fluctuation),
    "shell_M" / "pair_shell_M" (M contact shells free, 1 <= M <= 20; the CLI's "shell:M" and
    "shell:M1-M2" work too) and "exact" (the exact response, for comparison). Returns a dict
    keyed like the JSON (uniform, 1pf, pf, shell_1, ...) of TheoryResult with `.K`, `.G`,
    `.G_avg`, `.voigt`, `.fluctuations` and the predicted per-contact responses.
    """
    results, info = _granmod.theory(packing, _parse_methods(methods), kt_over_kn, kn=kn,
                                    bins=bins)
    out = TheoryResults((r.key, r) for r in results)
    out.info = info
    return out


def group_averages(result: Union[StaticModuli, DemModuli, TheoryResult], bins: int = 18) -> dict:
    """Group averages over `bins` equal orientation bins of [0, pi) of a result's fluctuating
    relative displacements (the paper's overbars), for plotting against theta.

    Keys: centre, weight (contacts per bin), isotropic_n (d~_n under E = diag(1, 1)), shear_n,
    shear_t_u, shear_t_omega and shear_t (d~_t = d~_t^u + d~_t^omega under E = diag(1, -1)),
    and mean_length (the mean branch length lbar, to normalise by eps0 lbar as the paper does).
    """
    if not isinstance(result, (StaticModuli, DemModuli, TheoryResult)):
        raise InputError("group_averages: needs a result of granmod.moduli or granmod.theory")
    net = result.network
    iso, shear = result.isotropic, result.shear
    fields = {
        "isotropic_n": iso.fluct_n,
        "shear_n": shear.fluct_n,
        "shear_t_u": shear.fluct_t_u,
        "shear_t_omega": shear.fluct_t_omega,
        "shear_t": shear.fluct_t_u + shear.fluct_t_omega,
    }
    out: dict = {}
    for key, values in fields.items():
        g = group_average(net.theta, values, bins)
        out.setdefault("centre", g["centre"])
        out.setdefault("weight", g["weight"])
        out[key] = g["mean"]
    out["mean_length"] = float(np.mean(net.length)) if len(net) else 0.0
    return out


def write_vtk(prefix: str, packing: Packing, result: Optional[Moduli] = None,
              eps0: float = 1e-4, kn: float = 1.0) -> list[str]:
    """PREFIX_particles.vtp, PREFIX_contacts.vtp and PREFIX_cell.vtp (docs/formats.md).

    With a result of granmod.moduli (either method): the fields of `granmod moduli --vtk`
    scaled by eps0 (load_bearing, v_iso, w_iso, v_shear, w_shear per particle; force_iso,
    force_shear, fluct_n_shear, fluct_t_omega_shear per load-bearing contact). Without: every
    contact with
    its overlap-spring force fn = kn overlap (compression positive), overlap and theta.
    Returns the paths written.
    """
    paths = [f"{prefix}_particles.vtp", f"{prefix}_contacts.vtp", f"{prefix}_cell.vtp"]
    if result is None:
        net = contacts(packing)
        write_particles_vtp(paths[0], packing)
        write_contacts_vtp(paths[1], packing, net,
                           {"fn": net.normal_forces(kn), "overlap": net.overlap,
                            "theta": net.theta})
    else:
        if not isinstance(result, (StaticModuli, DemModuli)):
            raise InputError("write_vtk: the field needs a result of granmod.moduli")
        iso, shear = result.isotropic, result.shear
        write_particles_vtp(paths[0], packing, {
            "load_bearing": result.load_bearing.astype(np.int64),
            "v_iso": eps0 * np.column_stack([iso.vx, iso.vy]),
            "w_iso": eps0 * iso.w,
            "v_shear": eps0 * np.column_stack([shear.vx, shear.vy]),
            "w_shear": eps0 * shear.w,
        })
        write_contacts_vtp(paths[1], packing, result.network, {
            "force_iso": eps0 * np.column_stack([iso.fx, iso.fy]),
            "force_shear": eps0 * np.column_stack([shear.fx, shear.fy]),
            "fluct_n_shear": eps0 * shear.fluct_n,
            "fluct_t_omega_shear": eps0 * shear.fluct_t_omega,
        })
    write_cell_vtp(paths[2], packing)
    return paths
