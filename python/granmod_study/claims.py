"""The paper's claims (Agnolin & Kruyt; checklist /work/shared/reference/paper-claims.md), each
evaluated from the computed numbers of a results directory, never hard-coded.

Every claim has an id, its text (with the criterion used here), its source, and an evaluator
that returns the status `reproduced`, `not reproduced` or `not evaluable` (data missing) with the
evidence numbers. "Measured" is the exact linear response (the paper's DEM). Trends use the means
over seeds; bounds and identities are checked on every row."""

import math
from dataclasses import dataclass, field

import numpy as np

from .fits import decay_length, fourier_2theta, slope_through_origin
from .schema import MEASURED

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_EVALUABLE = "not evaluable"

THEORIES = ("1pf", "pf")
FLAT = 0.02  # kt/kn trends of an alpha smaller than this are "flat" and not compared
GENERALLY = 0.8  # "generally" claims: the share of cases that must agree
BOUND_TOL = 1e-9  # relative slack of the bounds (round-off)


class NotEvaluable(Exception):
    """The data needed by a claim is missing."""


@dataclass
class Outcome:
    status: str
    evidence: list = field(default_factory=list)


@dataclass
class Claim:
    id: str
    text: str
    source: str
    evaluate: object


def g(x):
    return "n/a" if x is None else f"{x:.4g}"


def _verdict(ok, evidence):
    return Outcome(REPRODUCED if ok else NOT_REPRODUCED, evidence)


def _need_methods(r, *methods):
    for m in methods:
        if not r.has(m):
            raise NotEvaluable(f"method '{m}' not in moduli.csv")


def _need_gammas(r, n=2):
    if len(r.gammas) < n:
        raise NotEvaluable(f"needs at least {n} values of gamma_target")


def _need_kts(r, n=2):
    if len(r.kts) < n:
        raise NotEvaluable(f"needs at least {n} values of kt_over_kn")


def _mean(r, method, gamma, kt, column, reference=None):
    v = r.mean(method, gamma, kt, column, reference)
    if v is None:
        raise NotEvaluable(f"no '{column}' of method '{method}' at gamma {gamma:g}, kt {kt:g}")
    return v


def _rows(r, method, column, reference=None):
    """Every (gamma, seed, kt, value[, reference value]) of `method` with the number present."""
    out = []
    for gamma in r.gammas:
        for s in r.seeds:
            for kt in r.kts:
                v = r.value(method, gamma, s, kt, column)
                if v is None:
                    continue
                if reference is None:
                    out.append((gamma, s, kt, v))
                else:
                    ref = r.value(reference, gamma, s, kt, column)
                    if ref is not None:
                        out.append((gamma, s, kt, v, ref))
    if not out:
        raise NotEvaluable(f"no '{column}' of method '{method}'")
    return out


def _case(gamma, s, kt):
    return f"Γ={gamma:g} seed {s} kt/kn={kt:g}"


# ---- bounds and identities -------------------------------------------------------------------
def _bound(r, method, upper=True):
    _need_methods(r, method, MEASURED)
    ev, ok = [], True
    for column in ("K", "G"):
        rows = _rows(r, method, column, reference=MEASURED)
        ratios = [v / ref for *_, v, ref in rows]
        bad = [x for x, q in zip(rows, ratios) if q < 1 - BOUND_TOL]
        ok = ok and not bad
        ev.append(f"{column}^{method}/{column}: min {g(min(ratios))}, max {g(max(ratios))} over "
                  f"{len(rows)} rows; {len(bad)} below 1")
        ev += [f"violated at {_case(*x[:3])}: {g(x[3])} < {g(x[4])}" for x in bad[:3]]
    return _verdict(ok, ev)


def uniform_upper_bound(r):
    return _bound(r, "uniform")


def pf1_upper_bound(r):
    return _bound(r, "1pf")


def k_uniform_kt_independent(r):
    _need_methods(r, "uniform")
    _need_kts(r)
    ev, worst = [], 0.0
    for gamma in r.gammas:
        for s in r.seeds:
            vals = [r.value("uniform", gamma, s, kt, "K") for kt in r.kts]
            vals = [v for v in vals if v is not None]
            if len(vals) >= 2:
                spread = (max(vals) - min(vals)) / abs(np.mean(vals))
                worst = max(worst, spread)
    ev.append(f"largest relative spread of K^eps over kt/kn at fixed packing: {g(worst)}")
    return _verdict(worst < 1e-9, ev)


def k_beta_identity(r):
    _need_methods(r, "uniform", MEASURED)
    worst, ev = 0.0, []
    for gamma, s, kt, k, ku in _rows(r, MEASURED, "K", reference="uniform"):
        beta = r.value(MEASURED, gamma, s, kt, "beta_n")
        worst = max(worst, abs(k - (1 + beta) * ku) / abs(k))
    ev.append(f"max |K - (1 + beta_n) K^eps| / K = {g(worst)} (tolerance 1e-6)")
    return _verdict(worst < 1e-6, ev)


def g_alpha_formula(r):
    _need_methods(r, "uniform_isotropic", MEASURED)
    worst, ev = 0.0, []
    for gamma, s, kt, gm, gu in _rows(r, MEASURED, "G", reference="uniform_isotropic"):
        an = r.value(MEASURED, gamma, s, kt, "alpha_n")
        at = r.value(MEASURED, gamma, s, kt, "alpha_t")
        pred = gu / (1 + kt) * ((1 + an) + (1 + at) * kt)
        worst = max(worst, abs(pred - gm) / gm)
    ev.append(f"max relative deviation of (n_S Γ l²/16)[(1+α_n)+(1+α_t)kt/kn] from G: "
              f"{g(worst)} (tolerance 0.05, the sample's anisotropy)")
    return _verdict(worst < 0.05, ev)


# ---- dependence of the moduli --------------------------------------------------------------
def _increasing(values):
    return all(b > a for a, b in zip(values, values[1:]))


def _decreasing(values):
    return all(b < a for a, b in zip(values, values[1:]))


def k_increases_with_kt(r):
    _need_kts(r)
    ok, ev = True, []
    for gamma in r.gammas:
        ks = [_mean(r, MEASURED, gamma, kt, "K") for kt in r.kts]
        inc = _increasing(ks)
        ok = ok and inc
        ev.append(f"Γ={gamma:g}: K = " + ", ".join(g(k) for k in ks)
                  + ("" if inc else " (not increasing)"))
    return _verdict(ok, ev)


def k_kt_dependence_strongest(r):
    _need_kts(r, 3)
    _need_gammas(r)
    ev, rel = [], []
    k_lo, k_hi = r.kts[0], r.kts[-1]
    for gamma in r.gammas:
        ks = [_mean(r, MEASURED, gamma, kt, "K") for kt in r.kts]
        rel.append(ks[-1] / ks[0] - 1)
        first = (ks[1] - ks[0]) / (r.kts[1] - r.kts[0])
        last = (ks[-1] - ks[-2]) / (r.kts[-1] - r.kts[-2])
        ev.append(f"Γ={gamma:g}: K({k_hi:g})/K({k_lo:g}) - 1 = {g(rel[-1])}, slope first "
                  f"interval {g(first)}, last {g(last)}")
        if not first > last:
            ev.append(f"Γ={gamma:g}: slope not largest at small kt/kn")
            return _verdict(False, ev)
    return _verdict(int(np.argmax(rel)) == 0, ev)


# ---- fluctuation coefficients --------------------------------------------------------------
def _all_negative(r, columns):
    ok, ev = True, []
    for column in columns:
        rows = _rows(r, MEASURED, column)
        vals = [v for *_, v in rows]
        bad = [x for x in rows if not x[3] < 0]
        ok = ok and not bad
        ev.append(f"{column}: max {g(max(vals))}, min {g(min(vals))} over {len(rows)} rows")
        ev += [f"{column} >= 0 at {_case(*x[:3])}: {g(x[3])}" for x in bad[:3]]
    return _verdict(ok, ev)


def beta_n_negative(r):
    return _all_negative(r, ["beta_n"])


def alpha_n_t_negative(r):
    return _all_negative(r, ["alpha_n", "alpha_t"])


def rotations_dominate(r):
    rows = _rows(r, MEASURED, "alpha_t_omega")
    ok, shares = True, []
    ev = []
    for gamma, s, kt, aw in rows:
        au = r.value(MEASURED, gamma, s, kt, "alpha_t_u")
        at = r.value(MEASURED, gamma, s, kt, "alpha_t")
        if au is None or at is None:
            raise NotEvaluable("alpha_t_u / alpha_t missing")
        shares.append(aw / at if at != 0 else math.inf)
        if not (aw < 0 and abs(aw) > abs(au)):
            ok = False
            ev.append(f"at {_case(gamma, s, kt)}: α_t^ω = {g(aw)}, α_t^u = {g(au)}")
    ev.insert(0, f"α_t^ω/α_t: min {g(min(shares))}, max {g(max(shares))} over {len(rows)} rows "
                 "(criterion: α_t^ω < 0 and |α_t^ω| > |α_t^u| on every row)")
    return _verdict(ok, ev[:6])


def _corner(r, gamma, kt):
    """The paper's exception region for alpha_t^u: the largest Gamma and kt/kn at or above the
    median of the grid."""
    return gamma == r.gammas[-1] and kt >= float(np.median(r.kts))


def alpha_t_u_positive(r):
    _need_gammas(r)
    ok, ev, n_pos, n = True, [], 0, 0
    for gamma in r.gammas:
        vals = [_mean(r, MEASURED, gamma, kt, "alpha_t_u") for kt in r.kts]
        ev.append(f"Γ={gamma:g}: α_t^u = " + ", ".join(g(v) for v in vals))
        for kt, v in zip(r.kts, vals):
            n += 1
            n_pos += v > 0
            if v <= 0 and not _corner(r, gamma, kt):
                ok = False
    ev.append(f"positive in {n_pos} of {n} (Γ, kt/kn) cells; exceptions allowed only at "
              f"Γ = {r.gammas[-1]:g}, kt/kn >= {float(np.median(r.kts)):g}")
    return _verdict(ok and n_pos > n / 2, ev)


def alpha_t_u_negative_corner(r):
    _need_gammas(r)
    _need_kts(r)
    gamma, kt = r.gammas[-1], r.kts[-1]
    v = _mean(r, MEASURED, gamma, kt, "alpha_t_u")
    return _verdict(v < 0, [f"α_t^u at Γ={gamma:g}, kt/kn={kt:g}: {g(v)}"])


def fluctuations_decrease_with_gamma(r):
    _need_gammas(r)
    ok, ev = True, []
    for column in ("beta_n", "alpha_n", "alpha_t", "alpha_t_omega"):
        bad = []
        for kt in r.kts:
            mags = [abs(_mean(r, MEASURED, gamma, kt, column)) for gamma in r.gammas]
            if not _decreasing(mags):
                bad.append(kt)
        ok = ok and not bad
        ev.append(f"|{column}| decreasing in Γ at {len(r.kts) - len(bad)} of {len(r.kts)} kt/kn"
                  + (f" (not at kt/kn = {', '.join(f'{k:g}' for k in bad)})" if bad else ""))
    return _verdict(ok, ev)


def shear_larger_than_isotropic(r):
    ok, ev, worst = True, [], math.inf
    for gamma in r.gammas:
        for kt in r.kts:
            an = abs(_mean(r, MEASURED, gamma, kt, "alpha_n"))
            bn = abs(_mean(r, MEASURED, gamma, kt, "beta_n"))
            worst = min(worst, an / bn if bn > 0 else math.inf)
            if not an > bn:
                ok = False
                ev.append(f"Γ={gamma:g} kt/kn={kt:g}: |α_n| = {g(an)} <= |β_n| = {g(bn)}")
    ev.insert(0, f"min |α_n|/|β_n| = {g(worst)}")
    return _verdict(ok, ev[:6])


# ---- group averages ------------------------------------------------------------------------
def _groups(r, load):
    keys = [k for k in r.group_keys(load) if k[3] == MEASURED]
    if not keys:
        raise NotEvaluable(f"no '{load}' group averages of method '{MEASURED}'")
    for gi, s, ki, m, _ in keys:
        grp = r.group(r.gammas[gi], s, r.kts[ki], m, load)
        keep = grp["count"] > 0
        yield r.gammas[gi], s, r.kts[ki], {c: v[keep] for c, v in grp.items()}


def isotropic_uniform_in_theta(r):
    worst, n = 0.0, 0
    for gamma, s, kt, grp in _groups(r, "isotropic"):
        c0, amp = fourier_2theta(grp["theta_center"], grp["dn"])
        worst = max(worst, amp / abs(c0) if c0 != 0 else math.inf)
        n += 1
    return _verdict(worst < 0.2, [f"largest 2θ amplitude of the bin averages of Δ̃_n relative "
                                  f"to their mean: {g(worst)} over {n} sets (criterion < 0.2)"])


def shear_proportional(r):
    worst = {"dn": 1.0, "dt": 1.0, "dt_u": 1.0, "dt_w": 1.0}
    n = 0
    for gamma, s, kt, grp in _groups(r, "shear"):
        n += 1
        th = grp["theta_center"]
        for c in worst:
            aff = np.cos(2 * th) if c == "dn" else -np.sin(2 * th)
            _, r2 = slope_through_origin(aff, grp[c])
            worst[c] = min(worst[c], r2)
    ev = [f"lowest R² of the fit through the origin against cos 2θ (normal) or -sin 2θ "
          f"(tangential) at the bin centres over {n} sets: "
          + ", ".join(f"{c} {g(v)}" for c, v in worst.items())
          + " (criterion: dn and dt >= 0.8)"]
    return _verdict(worst["dn"] >= 0.8 and worst["dt"] >= 0.8, ev)


# ---- uniform strain and theories against the measurement -----------------------------------
def uniform_ratio_grows(r):
    _need_gammas(r)
    ok, ev = True, []
    for column in ("K", "G"):
        bad = []
        for kt in r.kts:
            ratios = [_mean(r, "uniform", gamma, kt, column, MEASURED) for gamma in r.gammas]
            if not _decreasing(ratios):
                bad.append(kt)
        lo = [_mean(r, "uniform", gamma, r.kts[0], column, MEASURED) for gamma in r.gammas]
        ev.append(f"{column}^eps/{column} at kt/kn={r.kts[0]:g} over Γ: "
                  + ", ".join(g(v) for v in lo))
        ev.append(f"{column}: ratio decreasing with Γ at {len(r.kts) - len(bad)} of "
                  f"{len(r.kts)} kt/kn")
        ok = ok and not bad
    return _verdict(ok, ev)


def uniform_worse_for_g(r):
    gamma = r.gammas[0]
    ok, ev = True, []
    for kt in r.kts:
        rk = _mean(r, "uniform", gamma, kt, "K", MEASURED)
        rg = _mean(r, "uniform", gamma, kt, "G", MEASURED)
        ok = ok and rg > rk
        ev.append(f"Γ={gamma:g} kt/kn={kt:g}: K^eps/K = {g(rk)}, G^eps/G = {g(rg)}")
    return _verdict(ok, ev)


def _rel_error(r, method, gamma, kt, column):
    return abs(_mean(r, method, gamma, kt, column, MEASURED) - 1)


def theories_improve_g(r):
    ok, ev = True, []
    for method in THEORIES:
        worst = -math.inf
        for gamma in r.gammas:
            for kt in r.kts:
                e_th = _rel_error(r, method, gamma, kt, "G")
                e_u = _rel_error(r, "uniform", gamma, kt, "G")
                worst = max(worst, e_th / e_u if e_u > 0 else math.inf)
        ok = ok and worst < 1
        ev.append(f"{method}: max over (Γ, kt/kn) of |G^{method}/G - 1| / |G^eps/G - 1| = "
                  f"{g(worst)}")
    return _verdict(ok, ev)


def no_improvement_k_gamma5(r):
    gamma = 5.0
    if r.gamma_index(gamma) is None:
        raise NotEvaluable("needs gamma_target 5")
    errs = {m: float(np.mean([_rel_error(r, m, gamma, kt, "K") for kt in r.kts]))
            for m in ("uniform",) + THEORIES}
    ev = ["mean over kt/kn of |K^est/K - 1| at Γ=5: "
          + ", ".join(f"{m} {g(v)}" for m, v in errs.items())]
    return _verdict(max(errs["1pf"], errs["pf"]) >= errs["uniform"], ev)


def beta_n_prediction(r):
    worst, ev = 0.0, []
    for method in THEORIES:
        for gamma in r.gammas:
            for kt in r.kts:
                bt = _mean(r, method, gamma, kt, "beta_n")
                bm = _mean(r, MEASURED, gamma, kt, "beta_n")
                worst = max(worst, abs((1 + bt) / (1 + bm) - 1))
    ev.append(f"max |(1 + β_n^th)/(1 + β_n) - 1| over 1PF, PF, Γ, kt/kn: {g(worst)} "
              "(criterion < 0.15)")
    return _verdict(worst < 0.15, ev)


def theories_underestimate_relaxation(r):
    ok, ev = True, []
    for method in THEORIES:
        for column in ("alpha_n", "alpha_t"):
            bad = 0
            n = 0
            for gamma in r.gammas:
                for kt in r.kts:
                    th = abs(_mean(r, method, gamma, kt, column))
                    me = abs(_mean(r, MEASURED, gamma, kt, column))
                    n += 1
                    bad += not th < me
            ok = ok and bad == 0
            ev.append(f"{method} {column}: |α^th| < |α| in {n - bad} of {n} (Γ, kt/kn)")
    return _verdict(ok, ev)


def theories_overestimate_alpha_t_u(r):
    ok, ev = True, []
    for method in THEORIES:
        good = n = 0
        for gamma in r.gammas:
            for kt in r.kts:
                n += 1
                good += (_mean(r, method, gamma, kt, "alpha_t_u")
                         > _mean(r, MEASURED, gamma, kt, "alpha_t_u"))
        ok = ok and good >= GENERALLY * n
        ev.append(f"{method}: α_t^u,th > α_t^u in {good} of {n} (Γ, kt/kn) "
                  f"(criterion: at least {GENERALLY:.0%})")
    return _verdict(ok, ev)


def largest_discrepancy(r):
    _need_gammas(r)
    ok, ev = True, []
    for method in THEORIES:
        d = {}
        for column in ("beta_n", "alpha_n", "alpha_t"):
            d[column] = [float(np.mean([abs(_mean(r, method, gamma, kt, column)
                                            - _mean(r, MEASURED, gamma, kt, column))
                                        for kt in r.kts])) for gamma in r.gammas]
        at_low = int(np.argmax(d["alpha_t"])) == 0
        tangential = d["alpha_t"][0] > max(d["alpha_n"][0], d["beta_n"][0])
        ok = ok and at_low and tangential
        ev.append(f"{method}: mean |Δα_t| over kt/kn by Γ: "
                  + ", ".join(g(v) for v in d["alpha_t"])
                  + f"; at Γ={r.gammas[0]:g}: |Δα_n| {g(d['alpha_n'][0])}, "
                  f"|Δβ_n| {g(d['beta_n'][0])}")
    return _verdict(ok, ev)


def _trend(values):
    d = values[-1] - values[0]
    return 0 if abs(d) < FLAT else (1 if d > 0 else -1)


ALPHAS = ("alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega")


def theories_qualitative(r):
    _need_kts(r)
    _need_gammas(r)
    ok, ev, misses = True, [], []
    for method in THEORIES:
        agree = n = 0
        for column in ALPHAS:
            cases = [(f"kt/kn at Γ={gamma:g}", [(gamma, kt) for kt in r.kts])
                     for gamma in r.gammas]
            cases += [(f"Γ at kt/kn={kt:g}", [(gamma, kt) for gamma in r.gammas])
                      for kt in r.kts]
            for what, points in cases:
                me = _trend([_mean(r, MEASURED, gm, kt, column) for gm, kt in points])
                th = _trend([_mean(r, method, gm, kt, column) for gm, kt in points])
                if me != 0:
                    n += 1
                    agree += me == th
                    if me != th:
                        misses.append(f"{method} {column} vs {what}: measured {me:+d}, "
                                      f"theory {th:+d}")
        ok = ok and n > 0 and agree == n
        ev.append(f"{method}: the sign of the end-to-end change agrees in {agree} of {n} "
                  f"non-flat trends (|change| >= {FLAT}) in kt/kn and in Γ")
    return _verdict(ok, ev + misses[:6])


def theory_trend_unchanged(r):
    _need_kts(r)
    _need_gammas(r)
    ok, ev = True, []
    for method in THEORIES:
        for column in ALPHAS:
            signs = [_trend([_mean(r, method, gamma, kt, column) for kt in r.kts])
                     for gamma in r.gammas]
            nonflat = {s for s in signs if s != 0}
            same = len(nonflat) <= 1
            ok = ok and same
            if not same:
                ev.append(f"{method} {column}: kt/kn trend signs by Γ {signs}")
        ev.append(f"{method}: kt/kn trends of {', '.join(ALPHAS)} checked at {len(r.gammas)} Γ")
    return _verdict(ok, ev)


def g_deviation_low_gamma_kt(r):
    ok, ev = True, []
    for method in THEORIES:
        grid = np.array([[_rel_error(r, method, gamma, kt, "G") for kt in r.kts]
                         for gamma in r.gammas])
        i, j = np.unravel_index(int(np.argmax(grid)), grid.shape)
        ok = ok and i == 0 and j == 0
        ev.append(f"{method}: largest |G^{method}/G - 1| = {g(grid[i, j])} at Γ="
                  f"{r.gammas[i]:g}, kt/kn={r.kts[j]:g}; at Γ={r.gammas[-1]:g}, "
                  f"kt/kn={r.kts[-1]:g}: {g(grid[-1, -1])}")
    return _verdict(ok, ev)


def theories_capture_k_kt(r):
    _need_kts(r)
    ok, ev = True, []
    for method in THEORIES:
        inc = all(_increasing([_mean(r, method, gamma, kt, "K") for kt in r.kts])
                  for gamma in r.gammas)
        ok = ok and inc
        ev.append(f"{method}: K increasing with kt/kn at every Γ: {inc}")
    return _verdict(ok, ev)


# ---- geometry and pictures -----------------------------------------------------------------
def mean_rotation_zero(r):
    if not r.pictures:
        raise NotEvaluable("no pictures (fluctuation fields) in study.json")
    ok, ev = True, []
    for p in r.pictures:
        w = p.particles["w"][p.particles["rattler"] == 0]
        rms = float(np.sqrt(np.mean(w ** 2))) if w.size else 0.0
        mean = float(np.mean(w)) if w.size else 0.0
        good = rms == 0 or abs(mean) <= 0.05 * rms
        ok = ok and good
        ev.append(f"{p.tag} ({p.field.get('load', '?')}): mean ω̃ = {g(mean)}, rms {g(rms)}")
    return _verdict(ok, ev)


def branch_statistics(r):
    lm = r.packings["branch_mean_over_diameter"]
    l2 = r.packings["branch_sq_mean_over_diameter_sq"]
    ok = bool(np.all(np.abs(lm - 1.03) <= 0.01) and np.all(np.abs(l2 - 1.15) <= 0.03))
    return _verdict(ok, [f"mean l / mean d: {g(float(lm.min()))} .. {g(float(lm.max()))} "
                         "(paper about 1.03, criterion ± 0.01)",
                         f"mean l² / (mean d)²: {g(float(l2.min()))} .. {g(float(l2.max()))} "
                         "(paper about 1.15, criterion ± 0.03)"])


# ---- beyond the paper ----------------------------------------------------------------------
def dem_matches_exact(r):
    _need_methods(r, "dem")
    worst, n = 0.0, 0
    for column in ("K", "G"):
        for *_, v, ref in _rows(r, "dem", column, reference=MEASURED):
            worst = max(worst, abs(v / ref - 1))
            n += 1
    return _verdict(worst < 1e-2, [f"max |DEM/exact - 1| over {n} K and G values: {g(worst)} "
                                   "(criterion < 1e-2)"])


def shells_converge(r):
    orders = r.shell_orders(False) + r.shell_orders(True)
    if not orders:
        raise NotEvaluable("no shell_M / pair_shell_M rows in moduli.csv")
    from .figures.shells import shell_series  # numpy only at call time; avoids a cycle

    ok, ev, n = True, [], 0
    for gamma in r.gammas:
        for kt in r.kts:
            for pair in (False, True):
                series = shell_series(r, gamma, kt, pair)
                if series is None:
                    continue
                n += 1
                m, mean, _ = series
                err = np.abs(mean - 1)
                if not _decreasing(list(err)):
                    ok = False
                    ev.append(f"Γ={gamma:g} kt/kn={kt:g} {'pair' if pair else 'particle'}: "
                              "error not decreasing: " + ", ".join(g(e) for e in err))
                elif abs(kt - 0.5) < 1e-9:
                    fit = decay_length(m, err)
                    xi = "n/a" if fit is None else g(fit[0])
                    ev.append(f"Γ={gamma:g} kt/kn=0.5 {'pair' if pair else 'particle'}: "
                              f"|G(m)/G - 1| = " + ", ".join(g(e) for e in err)
                              + f", decay length ξ = {xi} shells")
    if n == 0:
        raise NotEvaluable("shell rows lack their 1pf/pf or exact counterparts")
    ev.insert(0, f"{n} shell series checked (m = 0 is 1PF / PF)")
    return _verdict(ok, ev[:12])


S41 = "paper, Section 4.1 (Moduli), figures Bulk and Shear"
S42 = "paper, Section 4.2 (Relative displacements), figure Displ35"
S43 = "paper, Section 4.3, figures alphaDEM and alphaTheory"
S5 = "paper, Section 5 (Discussion)"
S31 = "paper, Section 3.1 (Uniform strain)"
S32 = "paper, Section 3.2"
BEYOND = "beyond the paper (DESIGN.md)"

CLAIMS = [
    Claim("uniform_upper_bound", "K^ε and G^ε (uniform strain) are upper bounds: K ≤ K^ε and "
          "G ≤ G^ε on every row", S31, uniform_upper_bound),
    Claim("k_uniform_kt_independent", "K^ε does not depend on kt/kn", S41,
          k_uniform_kt_independent),
    Claim("k_increases_with_kt", "The measured K increases with kt/kn at every Γ", S41,
          k_increases_with_kt),
    Claim("k_kt_dependence_strongest", "The kt/kn dependence of K is strongest at the smallest "
          "Γ (relative increase over the kt/kn range) and at small kt/kn (slope of the first "
          "interval above that of the last)", S41, k_kt_dependence_strongest),
    Claim("beta_n_negative", "β_n < 0 on every row (the fluctuations relax isotropic "
          "compression)", S42, beta_n_negative),
    Claim("k_beta_identity", "K = (1 + β_n) K^ε (to 1e-6, per-contact β_n)", S42,
          k_beta_identity),
    Claim("g_alpha_formula", "G/kn = (n_S Γ/16) l² [(1 + α_n) + (1 + α_t) kt/kn] (within 5%, "
          "the sample's anisotropy)", S42, g_alpha_formula),
    Claim("isotropic_uniform_in_theta", "Under isotropic compression the group average of Δ̃_n "
          "is uniform in θ", S42, isotropic_uniform_in_theta),
    Claim("shear_proportional", "Under shear the group averages are proportional to the affine "
          "parts: Δ̃_n ∝ cos 2θ, Δ̃_t ∝ -sin 2θ, α independent of θ (R² ≥ 0.8)", S42,
          shear_proportional),
    Claim("alpha_n_t_negative", "α_n < 0 and α_t < 0 on every row: both components relax",
          S43, alpha_n_t_negative),
    Claim("rotations_dominate", "The tangential relaxation is almost exclusively due to "
          "rotations: α_t^ω < 0 and |α_t^ω| > |α_t^u|", S43, rotations_dominate),
    Claim("alpha_t_u_positive", "The tangential centre displacements stiffen (α_t^u > 0) except "
          "possibly at the largest Γ and large kt/kn", S5, alpha_t_u_positive),
    Claim("alpha_t_u_negative_corner", "α_t^u < 0 at the largest Γ and the largest kt/kn (the "
          "exception)", S5, alpha_t_u_negative_corner),
    Claim("fluctuations_decrease_with_gamma", "|β_n|, |α_n|, |α_t|, |α_t^ω| decrease with "
          "increasing Γ at every kt/kn", S43, fluctuations_decrease_with_gamma),
    Claim("shear_larger_than_isotropic", "Fluctuations are larger in shear than in isotropic "
          "compression: |α_n| > |β_n|", S43, shear_larger_than_isotropic),
    Claim("uniform_ratio_grows", "The uniform-strain ratios K^ε/K and G^ε/G grow as Γ "
          "decreases, at every kt/kn", S41, uniform_ratio_grows),
    Claim("uniform_worse_for_g", "Uniform strain errs more for G than for K at the smallest Γ "
          "(G^ε/G > K^ε/K at every kt/kn)", S5, uniform_worse_for_g),
    Claim("theories_improve_g", "1PF and PF improve G over uniform strain at every Γ and "
          "kt/kn", S41, theories_improve_g),
    Claim("no_improvement_k_gamma5", "Fluctuations do not guarantee improvement: at Γ = 5 the "
          "1PF or PF estimate of K is no better than uniform strain (mean relative error over "
          "kt/kn)", S41, no_improvement_k_gamma5),
    Claim("beta_n_prediction", "The 1PF and PF prediction of β_n is satisfactory: "
          "(1 + β_n) within 15%", S43, beta_n_prediction),
    Claim("pf1_upper_bound", "1PF gives upper bounds: K ≤ K^1PF and G ≤ G^1PF on every row",
          S32, pf1_upper_bound),
    Claim("theories_capture_k_kt", "The kt/kn dependence of K is captured once fluctuations "
          "are included: K^1PF and K^PF increase with kt/kn", S41, theories_capture_k_kt),
    Claim("theories_underestimate_relaxation", "1PF and PF underestimate the relaxation: "
          "|α_n^th| < |α_n| and |α_t^th| < |α_t|", S43, theories_underestimate_relaxation),
    Claim("theories_overestimate_alpha_t_u", "1PF and PF generally overestimate the stiffening "
          "α_t^u", S43, theories_overestimate_alpha_t_u),
    Claim("theories_qualitative", "The 1PF and PF α qualitatively follow the measured "
          "dependence on kt/kn and Γ (signs of the trends agree)", S43, theories_qualitative),
    Claim("theory_trend_unchanged", "The trend of the 1PF and PF α with kt/kn stays unchanged "
          "across Γ", S43, theory_trend_unchanged),
    Claim("largest_discrepancy", "The largest discrepancy of 1PF and PF is at the smallest Γ "
          "in shear, tangential (|Δα_t| largest at the smallest Γ and above |Δα_n|, |Δβ_n|)",
          S5, largest_discrepancy),
    Claim("g_deviation_low_gamma_kt", "G deviations of 1PF and PF from the measurement are "
          "largest at low Γ and low kt/kn", S41, g_deviation_low_gamma_kt),
    Claim("mean_rotation_zero", "The average particle rotation is about 0 (|mean ω̃| ≤ 5% of "
          "its rms)", S32, mean_rotation_zero),
    Claim("branch_statistics", "Branch statistics: mean l about 3% above the mean diameter, "
          "mean l² about 15% above its square", S31, branch_statistics),
    Claim("dem_matches_exact", "Quasi-static DEM reproduces the exact linear response", BEYOND,
          dem_matches_exact),
    Claim("shells_converge", "Shell fluctuation converges to the exact response as the shell "
          "count m grows (error decreasing in m)", BEYOND, shells_converge),
]


def evaluate(results, claims=CLAIMS):
    """Evaluates every claim; returns a list of dicts id, text, source, status, evidence."""
    out = []
    for c in claims:
        try:
            o = c.evaluate(results)
        except NotEvaluable as e:
            o = Outcome(NOT_EVALUABLE, [str(e)])
        out.append({"id": c.id, "text": c.text, "source": c.source, "status": o.status,
                    "evidence": list(o.evidence)})
    return out
