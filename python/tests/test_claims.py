"""The claims checker on synthetic results: every claim reproduced on paper-shaped numbers,
and each claim not reproduced when the numbers it rests on are changed to contradict it."""

import copy
import math
import tempfile
import unittest

import _paths  # noqa: F401
import numpy as np

import synthetic
from granmod_study import claims
from granmod_study.results import Results


def _close(a, b):
    return abs(a - b) < 1e-9


def set_moduli(r, column, fn, method, gamma=None, kt=None, seed=None):
    """Applies fn to `column` of the moduli rows that match (in memory)."""
    t = r.moduli
    n = 0
    for i in range(len(t)):
        if t["method"][i] != method:
            continue
        if gamma is not None and not _close(t["gamma_target"][i], gamma):
            continue
        if kt is not None and not _close(t["kt_over_kn"][i], kt):
            continue
        if seed is not None and t["seed"][i] != seed:
            continue
        t[column][i] = fn(t[column][i])
        n += 1
    assert n, "mutation matched no row"


def status(r, claim_id):
    (c,) = [c for c in claims.CLAIMS if c.id == claim_id]
    return claims.evaluate(r, [c])[0]


def scale(f):
    return lambda v: v * f


def const(c):
    return lambda v: c


def _no_improvement(r):
    # PF no longer over-relaxes K at Gamma = 5: K_pf = K^eps (1 + 0.85 beta_exact).
    for i in range(len(r.moduli)):
        t = r.moduli
        if t["method"][i] == "pf" and _close(t["gamma_target"][i], 5.0):
            beta_pf = t["beta_n"][i]
            k_eps = t["K"][i] / (1 + beta_pf)
            t["K"][i] = k_eps * (1 + 0.85 * beta_pf / 2.2)


def _group(r, load, column, fn, gamma=3.5, kt=0.5):
    t = r.group_averages
    for i in range(len(t)):
        if (t["load"][i] == load and t["method"][i] == "exact"
                and _close(t["gamma_target"][i], gamma) and _close(t["kt_over_kn"][i], kt)):
            t[column][i] = fn(t[column][i], t["theta_center"][i])


def _shift_w(r):
    for p in r.pictures:
        p.particles["w"][p.particles["rattler"] == 0] += 1.0


# claim id -> a mutation of the results that contradicts it.
FALSIFY = {
    "uniform_upper_bound": lambda r: set_moduli(r, "K", const(0.1), "uniform", 4.0, 0.5, 1),
    "k_uniform_kt_independent": lambda r: set_moduli(r, "K", scale(1.01), "uniform", 4.0, 0.5),
    "k_increases_with_kt": lambda r: set_moduli(r, "K", const(0.4), "exact", 4.0, 0.5),
    "k_kt_dependence_strongest": lambda r: set_moduli(r, "K", scale(1.5), "exact", 5.0, 1.0),
    "beta_n_negative": lambda r: set_moduli(r, "beta_n", const(0.01), "exact", 4.0, 0.5, 1),
    "k_beta_identity": lambda r: set_moduli(r, "K", scale(1.001), "exact", 4.0, 0.5, 1),
    "g_alpha_formula": lambda r: set_moduli(r, "G", scale(1.2), "exact", 4.0, 0.5, 1),
    "isotropic_uniform_in_theta": lambda r: _group(
        r, "isotropic", "dn", lambda v, th: v + 0.1 * math.cos(2 * th)),
    "shear_proportional": lambda r: _group(r, "shear", "dn", lambda v, th: 0.3 * math.sin(2 * th)),
    "alpha_n_t_negative": lambda r: set_moduli(r, "alpha_t", const(0.05), "exact", 4.0, 0.5, 1),
    "rotations_dominate": lambda r: set_moduli(r, "alpha_t_omega", const(-0.01), "exact", 4.0,
                                               0.5, 1),
    "alpha_t_u_positive": lambda r: set_moduli(r, "alpha_t_u", const(-0.01), "exact", 3.5, 0.5),
    "alpha_t_u_negative_corner": lambda r: set_moduli(r, "alpha_t_u", const(0.01), "exact", 5.0,
                                                      1.0),
    "fluctuations_decrease_with_gamma": lambda r: set_moduli(r, "alpha_n", const(-0.9), "exact",
                                                             5.0, 0.5),
    "shear_larger_than_isotropic": lambda r: set_moduli(r, "beta_n", const(-0.8), "exact", 4.0,
                                                        0.5),
    "uniform_ratio_grows": lambda r: set_moduli(r, "G", scale(3.0), "uniform", 5.0, 0.5),
    "uniform_worse_for_g": lambda r: set_moduli(r, "K", scale(3.0), "uniform", 3.5, 0.5),
    "theories_improve_g": lambda r: set_moduli(r, "G", scale(3.0), "1pf", 4.0, 0.5),
    "no_improvement_k_gamma5": _no_improvement,
    "beta_n_prediction": lambda r: set_moduli(r, "beta_n", const(-0.9), "pf", 4.0, 0.5),
    "pf1_upper_bound": lambda r: set_moduli(r, "K", const(0.01), "1pf", 4.0, 0.5, 1),
    "theories_capture_k_kt": lambda r: set_moduli(r, "K", scale(0.9), "1pf", 4.0, 0.5),
    "theories_underestimate_relaxation": lambda r: set_moduli(r, "alpha_n", const(-2.0), "1pf",
                                                              4.0, 0.5),
    "theories_overestimate_alpha_t_u": lambda r: [
        set_moduli(r, "alpha_t_u", const(-1.0), "1pf", g) for g in (3.5, 4.0)],
    "theories_qualitative": lambda r: set_moduli(r, "alpha_n", const(-1.0), "1pf", 3.5, 1.0),
    "theory_trend_unchanged": lambda r: set_moduli(r, "alpha_n", const(-1.0), "1pf", 5.0, 1.0),
    "largest_discrepancy": lambda r: set_moduli(r, "alpha_n", lambda v: v - 1.0, "1pf", 3.5),
    "g_deviation_low_gamma_kt": lambda r: set_moduli(r, "G", scale(5.0), "1pf", 5.0, 1.0),
    "mean_rotation_zero": _shift_w,
    "branch_statistics": lambda r: r.packings["branch_mean_over_diameter"].__setitem__(0, 1.10),
    "dem_matches_exact": lambda r: set_moduli(r, "K", scale(1.05), "dem", 4.0, 0.5),
    "shells_converge": lambda r: set_moduli(r, "G", scale(1.5), "shell_3", 4.0, 0.5),
}


class ClaimsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.base = Results(synthetic.write_results(cls.tmp.name + "/full"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_claim_reproduced_on_paper_shaped_numbers(self):
        for c in claims.evaluate(self.base):
            with self.subTest(claim=c["id"]):
                self.assertEqual(c["status"], claims.REPRODUCED, c["evidence"])
                self.assertTrue(c["evidence"])

    def test_every_claim_has_a_falsifying_case(self):
        self.assertEqual(sorted(FALSIFY), sorted(c.id for c in claims.CLAIMS))
        self.assertEqual(len({c.id for c in claims.CLAIMS}), len(claims.CLAIMS))

    def test_each_claim_not_reproduced_when_contradicted(self):
        for claim_id, mutate in FALSIFY.items():
            with self.subTest(claim=claim_id):
                r = copy.deepcopy(self.base)
                mutate(r)
                c = status(r, claim_id)
                self.assertEqual(c["status"], claims.NOT_REPRODUCED, c["evidence"])

    def test_mutations_do_not_leak(self):
        r = copy.deepcopy(self.base)
        FALSIFY["beta_n_negative"](r)
        self.assertEqual(status(self.base, "beta_n_negative")["status"], claims.REPRODUCED)

    def test_not_evaluable_when_data_is_missing(self):
        d = self.tmp.name
        no_dem = Results(synthetic.write_results(
            d + "/no_dem", moduli_hook=lambda row: row["method"] not in ("dem",) and
            not row["method"].startswith(("shell", "pair_shell"))))
        for cid in ("dem_matches_exact", "shells_converge"):
            self.assertEqual(status(no_dem, cid)["status"], claims.NOT_EVALUABLE)
        self.assertIn("dem", status(no_dem, "dem_matches_exact")["evidence"][0])
        no5 = Results(synthetic.write_results(d + "/no5", gammas=(3.5, 4.0)))
        self.assertEqual(status(no5, "no_improvement_k_gamma5")["status"], claims.NOT_EVALUABLE)
        one_gamma = Results(synthetic.write_results(d + "/one", gammas=(3.5,), seeds=(1,)))
        for cid in ("fluctuations_decrease_with_gamma", "uniform_ratio_grows",
                    "theories_qualitative"):
            self.assertEqual(status(one_gamma, cid)["status"], claims.NOT_EVALUABLE, cid)
        # Everything else still evaluates without raising.
        statuses = {c["id"]: c["status"] for c in claims.evaluate(one_gamma)}
        self.assertEqual(len(statuses), len(claims.CLAIMS))

    def test_statuses_follow_the_numbers_not_the_ids(self):
        # The same falsification on a copy flips the status; undoing it restores it.
        r = copy.deepcopy(self.base)
        before = r.moduli["beta_n"].copy()
        FALSIFY["beta_n_negative"](r)
        self.assertEqual(status(r, "beta_n_negative")["status"], claims.NOT_REPRODUCED)
        r.moduli.columns["beta_n"] = before
        self.assertEqual(status(r, "beta_n_negative")["status"], claims.REPRODUCED)
        self.assertTrue(np.all(before[r.moduli["method"] == "exact"] < 0))


if __name__ == "__main__":
    unittest.main()
