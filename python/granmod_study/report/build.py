"""Builds the study report (issue 6, item 3): every figure, every number of the tables, the
paper's claims with their status, the branch statistics against the paper's values and the
provenance recorded in study.json."""

import json
import math

import numpy as np

from .. import schema
from ..claims import NOT_EVALUABLE, NOT_REPRODUCED, REPRODUCED
from .blocks import Document, Figure, Heading, Paragraph, Pre, Table

CAPTIONS = {
    "bulk": "The paper's figure Bulk: K/kn against kt/kn, measured (solid; large open markers "
            "DEM validation), uniform strain (dotted), 1PF (dashed), PF (dash-dotted); last "
            "panel: estimate / measured.",
    "shear": "The paper's figure Shear: G/kn, same symbols as Bulk.",
    "alpha_dem": "The paper's figure alphaDEM: alpha_n^sh, alpha_t, alpha_t^omega, alpha_t^u "
                 "(measured, per-contact slopes) against kt/kn.",
    "alpha_theory": "The paper's figure alphaTheory: the alphas from the measurement (solid), "
                    "1PF (dashed) and PF (dash-dotted).",
    "displ35": "The paper's figure Displ35: group averages of the fluctuating relative "
               "displacements against theta (shear), with the fitted cos 2theta and "
               "-sin 2theta curves.",
    "beta_n": "beta_n (isotropic compression) against kt/kn: measured, 1PF, PF.",
    "packing": "Beyond the paper: packing and force chains (line width proportional to |f_n|, "
               "periodic images inside the cell).",
    "fluctuation": "Beyond the paper: fluctuation field (arrows v, colour w).",
    "shell_convergence": "Beyond the paper: convergence of the shell-fluctuation estimates to "
                         "the exact G, with the fitted decay length.",
}

PAPER_BRANCH_MEAN = 1.03
PAPER_BRANCH_SQ = 1.15


def num(x, digits=6):
    """A table cell: `digits` significant digits, '' for NaN (not computed)."""
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return "" if math.isnan(x) else f"{float(x):.{digits}g}"
    return str(x)


def pm(stat):
    if stat is None:
        return ""
    mean, se = stat
    return num(mean, 5) if se == 0 else f"{num(mean, 5)} ± {num(se, 2)}"


def _flatten(obj, prefix=""):
    """Nested dicts/lists -> [(dotted key, value)]."""
    if isinstance(obj, dict):
        out = []
        for k, v in obj.items():
            out += _flatten(v, f"{prefix}.{k}" if prefix else str(k))
        return out
    if isinstance(obj, list) and any(isinstance(v, (dict, list)) for v in obj):
        out = []
        for i, v in enumerate(obj):
            out += _flatten(v, f"{prefix}[{i}]")
        return out
    return [(prefix, json.dumps(obj) if isinstance(obj, (list, bool)) or obj is None else obj)]


def _table_rows(table):
    cols = table.order + table.extra
    return cols, [[num(table[c][i]) for c in cols] for i in range(len(table))]


def _overview(doc, r, claims):
    st = r.study
    n = sorted({int(v) for v in r.packings["particles"]})
    doc.add(Paragraph(
        f"granmod {st['granmod_version']} (git {st['git_revision']}), command: "
        f"{st['command']}. Grid: Γ_lb targets {', '.join(f'{g:g}' for g in r.gammas)}; "
        f"kt/kn {', '.join(f'{k:g}' for k in r.kts)}; seeds {', '.join(map(str, r.seeds))}; "
        f"particles per packing {', '.join(map(str, n))}. Wall time of the computation "
        f"{st['total_seconds']:.1f} s (the figures and this report come after it; study.json "
        "records the final total). Moduli in units of kn; 'measured' is the exact linear "
        "response (the paper's DEM); ± is the standard error over seeds."))
    counts = {s: sum(c["status"] == s for c in claims)
              for s in (REPRODUCED, NOT_REPRODUCED, NOT_EVALUABLE)}
    doc.add(Paragraph(f"Claims of the paper: {counts[REPRODUCED]} reproduced, "
                      f"{counts[NOT_REPRODUCED]} not reproduced, {counts[NOT_EVALUABLE]} not "
                      f"evaluable, of {len(claims)}."))


def _claims(doc, claims):
    doc.add(Heading(2, "Claims of the paper"))
    doc.add(Paragraph("Each claim is evaluated from the computed numbers (criteria in the claim "
                      "text; python/granmod_study/claims.py)."))
    doc.add(Table(["id", "status", "claim", "source", "evidence"],
                  [[c["id"], c["status"], c["text"], c["source"], "\n".join(c["evidence"])]
                   for c in claims]))


def _figures(doc, r, figures):
    doc.add(Heading(2, "Figures"))
    for name, paths in figures.items():
        pngs = [p for p in paths if p.suffix == ".png"]
        for png in pngs:
            svg = png.with_suffix(".svg")
            tag = png.stem[len(name) + 1:] if png.stem != name else ""
            caption = CAPTIONS.get(name, name) + (f" Packing {tag}." if tag else "")
            doc.add(Figure(png.stem, png, svg, caption))


def _branch(doc, r):
    doc.add(Heading(2, "Branch statistics"))
    doc.add(Paragraph(f"The paper: mean l about {PAPER_BRANCH_MEAN} times the mean diameter, "
                      f"mean l² about {PAPER_BRANCH_SQ} times its square (Section 3.1)."))
    t = r.packings
    rows = []
    for i in range(len(t)):
        lm, l2 = t["branch_mean_over_diameter"][i], t["branch_sq_mean_over_diameter_sq"][i]
        rows.append([t["tag"][i], num(t["gamma_target"][i]), num(t["coordination_load_bearing"][i]),
                     num(lm), num(PAPER_BRANCH_MEAN), num(lm - PAPER_BRANCH_MEAN, 3), num(l2),
                     num(PAPER_BRANCH_SQ), num(l2 - PAPER_BRANCH_SQ, 3)])
    doc.add(Table(["packing", "Γ target", "Γ_lb", "mean l / mean d", "paper", "difference",
                   "mean l² / (mean d)²", "paper", "difference"], rows))


def _summaries(doc, r):
    doc.add(Heading(2, "Moduli (means over seeds)"))
    methods = [m for m in ["exact", "dem", "uniform", "uniform_isotropic", "1pf", "pf"]
               if r.has(m)]
    for column in ("K", "G"):
        rows = [[num(g), num(kt)] + [pm(r.stat(m, g, kt, column)) for m in methods]
                for g in r.gammas for kt in r.kts]
        doc.add(Table(["Γ", "kt/kn"] + [f"{column} {m}" for m in methods], rows,
                      caption=f"{column}/kn by method"))
    doc.add(Heading(2, "Fluctuation coefficients (means over seeds)"))
    for m in [x for x in ("exact", "dem", "1pf", "pf") if r.has(x)]:
        rows = [[num(g), num(kt)] + [pm(r.stat(m, g, kt, c)) for c in schema.COEFFICIENTS]
                for g in r.gammas for kt in r.kts]
        doc.add(Table(["Γ", "kt/kn"] + schema.COEFFICIENTS, rows,
                      caption=f"{m}: per-contact slopes"))


def _all_tables(doc, r):
    doc.add(Heading(2, "Every number of the tables"))
    doc.add(Paragraph("Six significant digits here; full precision in the CSV files. Empty "
                      "cells: not computed."))
    for t, name in ((r.packings, "packings.csv"), (r.moduli, "moduli.csv"),
                    (r.group_averages, "group_averages.csv")):
        cols, rows = _table_rows(t)
        doc.add(Table(cols, rows, caption=name, collapsed=len(rows) > 60))


def _provenance(doc, r):
    st = r.study
    doc.add(Heading(2, "Provenance"))
    doc.add(Table(["key", "value"], [
        ["granmod_version", st["granmod_version"]], ["git_revision", st["git_revision"]],
        ["command", st["command"]], ["schema_version", str(st["schema_version"])],
        ["gamma_targets", ", ".join(f"{g:g}" for g in r.gammas)],
        ["kt_over_kn", ", ".join(f"{k:g}" for k in r.kts)],
        ["seeds", ", ".join(map(str, r.seeds))]]))
    doc.add(Heading(3, "Configuration (every parameter, defaults included)"))
    doc.add(Table(["parameter", "value"], [[k, num(v)] for k, v in _flatten(st["configuration"])]))
    doc.add(Heading(3, "Timings by stage"))
    rows = [[s["name"], num(float(s["seconds"]), 4), str(s.get("detail", ""))]
            for s in st["stages"]]
    rows.append(["total", num(float(st["total_seconds"]), 4),
                 "up to the tables; the figures and this report follow"])
    doc.add(Table(["stage", "seconds", "detail"], rows))
    doc.add(Heading(3, "Packings (study.json)"))
    for p in st["packings"]:
        doc.add(Table(["key", "value"], [[k, num(v)] for k, v in _flatten(p)],
                      caption=f"packing {p.get('tag', '?')}"))
    if st["pictures"]:
        doc.add(Heading(3, "Pictures (study.json)"))
        doc.add(Pre(json.dumps(st["pictures"], indent=1)))


def build(results, claims, figures):
    """The report Document of `results` with evaluated `claims` and made `figures`."""
    doc = Document("granmod study: elastic moduli of 2D disk assemblies (Agnolin & Kruyt)")
    _overview(doc, results, claims)
    _claims(doc, claims)
    _figures(doc, results, figures)
    _branch(doc, results)
    _summaries(doc, results)
    _all_tables(doc, results)
    _provenance(doc, results)
    return doc
