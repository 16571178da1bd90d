"""A synthetic results directory shaped like the paper's numbers (docs/study-results.md).

The model: K^eps = 0.145 Gamma, fluctuation magnitudes scaled by f(Gamma) = exp(-0.92
(Gamma - 3.5)) (decreasing with Gamma), K = (1 + beta_n) K^eps and
G = (K^eps / 2) [(1 + alpha_n) + (1 + alpha_t) kt/kn]; 1PF and PF relax less than the
measurement, PF over-relaxes K at Gamma = 5. With no hooks every paper claim holds; the hooks
`moduli_hook(row)`, `group_hook(row)`, `packing_hook(row)`, `particle_hook(rows)` change rows
before they are written (a row hook returning False drops the row), to make one claim false or
one file malformed."""

import json
import math
from pathlib import Path

import numpy as np

GAMMAS = (3.5, 4.0, 5.0)
KTS = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0)
DEM_KTS = (0.1, 0.5, 1.0)
BINS = 18


def _f(gamma):
    return math.exp(-0.92 * (gamma - 3.5))


def coefficients(gamma, kt, method):
    """beta_n, alpha_n, alpha_t_u, alpha_t_omega of the synthetic model."""
    f = _f(gamma)
    beta = -0.35 * f * (1 - 0.6 * math.sqrt(kt))
    an = -0.6 * f * (1 - 0.3 * math.sqrt(kt))
    aw = -0.7 * f * (1 - 0.45 * math.sqrt(kt))
    au = 0.15 * f - 0.06 * kt * (1 - f)
    if method == "1pf":
        beta, an, aw, au = 0.85 * beta, 0.65 * an, 0.7 * aw, au + 0.04
    elif method == "pf":
        beta_factor = 0.8 + 1.4 * max(0.0, gamma - 4.5) / 0.5
        beta, an, aw, au = beta_factor * beta, 0.7 * an, 0.75 * aw, au + 0.035
    elif method in ("uniform", "uniform_isotropic"):
        beta = an = aw = au = 0.0
    return beta, an, au, aw


def _moduli_row(gamma, seed, kt, method, k_eps, rng):
    beta, an, au, aw = coefficients(gamma, kt, method)
    at = au + aw
    k = (1 + beta) * k_eps
    g = 0.5 * k_eps * ((1 + an) + (1 + at) * kt) * (1 + 0.002 * rng.standard_normal())
    if method == "uniform":
        g = 0.5 * k_eps * (1 + kt)
    if method == "uniform_isotropic":
        k, g = k_eps * 1.003, 0.5 * k_eps * (1 + kt) * 1.003
    g_avg = g * (1 + 0.001 * rng.standard_normal())
    c33 = 2 * g_avg - g
    row = {"gamma_target": gamma, "seed": seed, "kt_over_kn": kt, "method": method,
           "K": k, "G": g, "G_avg": g_avg, "C11": k + g, "C22": k + g, "C12": k - g, "C33": c33,
           "beta_n": beta, "alpha_n": an, "alpha_t": at, "alpha_t_u": au, "alpha_t_omega": aw}
    for c in ("beta_n", "alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega"):
        row[c + "_bins"] = row[c] * 1.01
    return row


def _shell_rows(base, exact, seed, pair):
    rows = []
    xi = 1.0 if pair else 1.3
    for m in (1, 2, 3):
        r = dict(base)
        r["method"] = f"{'pair_' if pair else ''}shell_{m}"
        decay = math.exp(-m / xi)
        for c in ("K", "G", "G_avg", "C11", "C22", "C12", "C33", "beta_n", "alpha_n",
                  "alpha_t", "alpha_t_u", "alpha_t_omega") + tuple(
                      x + "_bins" for x in ("beta_n", "alpha_n", "alpha_t", "alpha_t_u",
                                            "alpha_t_omega")):
            r[c] = exact[c] + (base[c] - exact[c]) * decay
        rows.append(r)
    return rows


def _group_rows(gamma, seed, kt, method, coefs, rng):
    beta, an, au, aw = coefs
    rows = []
    for load in ("isotropic", "shear"):
        for b in range(BINS):
            th = (b + 0.5) * math.pi / BINS
            if load == "shear":
                aff_n, aff_t = math.cos(2 * th), -math.sin(2 * th)
                dn = an * 1.01 * aff_n
                du, dw = au * 1.01 * aff_t, aw * 1.01 * aff_t
            else:
                aff_n, aff_t = 1.0, 0.0
                dn, du, dw = beta * 1.01, 0.0, 0.0
            noise = 0.004 * rng.standard_normal(3)
            dn, du, dw = dn + noise[0], du + noise[1], dw + noise[2]
            rows.append({"gamma_target": gamma, "seed": seed, "kt_over_kn": kt,
                         "method": method, "load": load, "bin": b, "theta_center": th,
                         "count": 200 + int(rng.integers(0, 20)), "dn": dn, "dt": du + dw,
                         "dt_u": du, "dt_w": dw, "affine_n": aff_n, "affine_t": aff_t})
    return rows


def _picture(tag, gamma, seed, rng):
    """A small random tilted-cell packing with contacts crossing the boundary."""
    h = np.array([[8.0, 1.5], [0.0, 7.0]])
    n = 40
    s = rng.random((n, 2))
    x = s @ h.T
    radius = 0.5 * np.exp(0.2 * rng.standard_normal(n))
    hinv = np.linalg.inv(h)
    contacts = []
    for p in range(n):
        for q in range(p + 1, n):
            ds = hinv @ (x[q] - x[p])
            ds -= np.round(ds)
            d = h @ ds
            if np.hypot(*d) < radius[p] + radius[q] + 0.4:
                contacts.append({"p": p, "q": q, "x_p": x[p, 0], "y_p": x[p, 1],
                                 "lx": d[0], "ly": d[1], "fn": float(rng.random()),
                                 "ft": 0.0})
    rattler = np.arange(n) % 13 == 0
    v = rng.standard_normal((n, 3))
    v[rattler] = 0.0
    v[~rattler] -= v[~rattler].mean(axis=0)
    particles = [{"id": i, "x": x[i, 0], "y": x[i, 1], "radius": radius[i],
                  "rattler": int(rattler[i]), "vx": v[i, 0], "vy": v[i, 1], "w": v[i, 2]}
                 for i in range(n)]
    entry = {"tag": tag, "gamma_target": gamma, "seed": seed,
             "particles_file": f"particles_{tag}.csv", "contacts_file": f"contacts_{tag}.csv",
             "cell": h.tolist(), "field": {"method": "exact", "load": "shear", "kt_over_kn": 0.5}}
    return entry, particles, contacts


def _write_csv(path, rows):
    cols = list(rows[0].keys())
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join(_fmt(r[c]) for c in cols) + "\n")


def _fmt(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def write_results(directory, gammas=GAMMAS, kts=KTS, seeds=(1, 2), moduli_hook=None,
                  group_hook=None, packing_hook=None, particle_hook=None, study_hook=None):
    """Writes a complete synthetic results directory; returns its Path."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(12345)
    packings, moduli, groups, pictures, meta = [], [], [], [], []
    for gamma in gammas:
        for si, seed in enumerate(seeds):
            tag = f"g{gamma:g}_s{seed}"
            k_scale = 0.145 * gamma * (1 + 0.005 * rng.standard_normal())
            packings.append({
                "tag": tag, "gamma_target": gamma, "seed": seed, "particles": 40,
                "contacts": 90, "load_bearing_contacts": 85, "rattlers": 3,
                "coordination_all": gamma - 0.2, "coordination_load_bearing": gamma + 0.004,
                "area_fraction": 0.84, "pressure": 1e-4, "mean_diameter": 1.0,
                "number_density_load_bearing": 1.1,
                "branch_mean_over_diameter": 1.03 + 0.002 * rng.standard_normal(),
                "branch_sq_mean_over_diameter_sq": 1.15 + 0.004 * rng.standard_normal(),
                "fabric_anisotropy": 0.01, "packing_file": f"packings/{tag}.gmp"})
            meta.append({"tag": tag, "gamma_target": gamma, "seed": seed,
                         "packing_file": f"packings/{tag}.gmp", "cache_hit": False,
                         "prepare_seconds": 1.5, "cell": [[8.0, 1.5], [0.0, 7.0]],
                         "coordination_load_bearing": gamma + 0.004})
            for kt in kts:
                rows = {m: _moduli_row(gamma, seed, kt, m, k_scale, rng)
                        for m in ("exact", "uniform", "uniform_isotropic", "1pf", "pf")}
                moduli.extend(rows.values())
                moduli.extend(_shell_rows(rows["1pf"], rows["exact"], seed, False))
                moduli.extend(_shell_rows(rows["pf"], rows["exact"], seed, True))
                if any(abs(kt - x) < 1e-12 for x in DEM_KTS):
                    dem = dict(rows["exact"])
                    dem["method"] = "dem"
                    for c in ("K", "G"):
                        dem[c] *= 1 + 2e-4
                    for c in ("G_avg", "C11", "C22", "C12", "C33"):
                        dem[c] = math.nan
                    moduli.append(dem)
                for m in ("exact", "1pf", "pf"):
                    groups.extend(_group_rows(gamma, seed, kt, m,
                                              coefficients(gamma, kt, m), rng))
            if si == 0:
                entry, parts, cons = _picture(tag, gamma, seed, rng)
                if particle_hook:
                    particle_hook(parts)
                _write_csv(d / entry["particles_file"], parts)
                _write_csv(d / entry["contacts_file"], cons)
                pictures.append(entry)
    for rows, hook in ((moduli, moduli_hook), (groups, group_hook), (packings, packing_hook)):
        if hook:
            rows[:] = [r for r in rows if hook(r) is not False]
    _write_csv(d / "packings.csv", packings)
    _write_csv(d / "moduli.csv", moduli)
    _write_csv(d / "group_averages.csv", groups)
    study = {
        "schema_version": 1, "granmod_version": "0.1.0", "git_revision": "synthetic",
        "command": "granmod study --config tiny.toml -o out",
        "configuration": {"particles": 40, "radius_cv": 0.25, "bins": BINS,
                          "preparation": {"friction": 0.0, "pressure": 1e-4},
                          "dem": {"kt_over_kn": list(DEM_KTS)}},
        "gamma_targets": list(gammas), "kt_over_kn": list(kts), "seeds": list(seeds),
        "stages": [{"name": "prepare", "seconds": 3.0, "detail": "6 packings"},
                   {"name": "exact", "seconds": 0.4}, {"name": "theory", "seconds": 0.3},
                   {"name": "dem", "seconds": 5.0}, {"name": "tables", "seconds": 0.1}],
        "total_seconds": 8.8, "packings": meta, "pictures": pictures,
    }
    if study_hook:
        study_hook(study)
    (d / "study.json").write_text(json.dumps(study, indent=2), encoding="utf-8")
    return d
