"""End to end: a tiny `granmod study` runs, its report holds every figure and table, and a
second run takes its packings from the cache.

Usage: test_study_end_to_end.py GRANMOD_BINARY
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = None

TINY = """
[packing]
particles = 300
gamma_targets = [3.5, 4.0, 5.0]
seeds = [1]
[moduli]
kt_over_kn = [0.05, 0.5, 1.0]
dem_kt_over_kn = []
[theory]
shells = [1, 2]
pair_shells = [1]
"""

FIGURES = ["bulk", "shear", "alpha_dem", "alpha_theory", "displ35", "beta_n", "shell_convergence"]
TABLES = ["packings.csv", "moduli.csv", "group_averages.csv"]


class StudyEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "results")
        cls.config = os.path.join(cls.tmp.name, "tiny.toml")
        with open(cls.config, "w") as f:
            f.write(TINY)
        cls.first = subprocess.run([BINARY, "study", "--config", cls.config, "-o", cls.out],
                                   capture_output=True, text=True, timeout=600)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_runs_and_reports_every_figure_and_table(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr[-3000:])
        for t in TABLES:
            self.assertTrue(os.path.exists(os.path.join(self.out, t)), t)
        md = open(os.path.join(self.out, "report.md")).read()
        html = open(os.path.join(self.out, "report.html")).read()
        for fig in FIGURES:
            for ext in ("png", "svg"):
                self.assertTrue(os.path.exists(os.path.join(self.out, "figures", f"{fig}.{ext}")),
                                f"{fig}.{ext}")
            self.assertIn(fig, md)
            self.assertIn(fig, html)
        for t in TABLES:
            self.assertIn(t.replace(".csv", ""), md)
        self.assertIn("data:image/png;base64", html)
        study = json.load(open(os.path.join(self.out, "study.json")))
        self.assertEqual(study["schema_version"], 1)
        self.assertIn(study["force_loops"], ("avx512", "avx2", "portable"))
        self.assertIn("configuration", study)
        self.assertTrue(any(s["name"].startswith("prepare") for s in study["stages"]))

    def test_second_run_uses_the_cache(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr[-3000:])
        second = subprocess.run([BINARY, "study", "--config", self.config, "-o", self.out,
                                 "--no-report", "-q"], capture_output=True, text=True,
                                timeout=600)
        self.assertEqual(second.returncode, 0, second.stderr[-3000:])
        self.assertIn("3 from the cache", second.stdout)
        study = json.load(open(os.path.join(self.out, "study.json")))
        self.assertTrue(all(p["cache_hit"] for p in study["packings"]))

    def test_bad_configuration_is_one_line_and_nonzero(self):
        bad = os.path.join(self.tmp.name, "bad.toml")
        with open(bad, "w") as f:
            f.write("[packing]\nparticels = 10\n")
        r = subprocess.run([BINARY, "study", "--config", bad, "-o",
                            os.path.join(self.tmp.name, "never")], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("bad.toml:2", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "never")))


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main(verbosity=2)
