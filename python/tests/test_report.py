"""End to end on a synthetic results directory: report.py makes every figure (PNG and SVG),
claims.json, report.md and a self-contained report.html that contain every figure and every
table."""

import contextlib
import io
import json
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import _paths  # noqa: F401

import synthetic
from granmod_study import claims as claims_mod
from granmod_study.figures import FIGURES

import report as report_script  # python/report.py

SMALL = dict(gammas=(3.5, 4.0, 5.0), kts=(0.1, 0.5, 1.0), seeds=(1, 2))


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = synthetic.write_results(Path(cls.tmp.name) / "res", **SMALL)
        with contextlib.redirect_stdout(io.StringIO()):
            cls.rc = report_script.main([str(cls.dir), "--dpi", "40"])
        cls.md = (cls.dir / "report.md").read_text(encoding="utf-8")
        cls.html = (cls.dir / "report.html").read_text(encoding="utf-8")
        cls.figures = sorted((cls.dir / "figures").iterdir())

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_status(self):
        self.assertEqual(self.rc, 0)

    def test_every_figure_written_as_png_and_svg(self):
        stems = {p.stem for p in self.figures}
        expected = {"bulk", "shear", "alpha_dem", "alpha_theory", "displ35", "beta_n",
                    "shell_convergence"}
        for tag in ("g3.5_s1", "g4_s1", "g5_s1"):
            expected |= {f"packing_{tag}", f"fluctuation_{tag}"}
        self.assertEqual(stems, expected)
        for stem in expected:
            png = self.dir / "figures" / f"{stem}.png"
            svg = self.dir / "figures" / f"{stem}.svg"
            self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", stem)
            self.assertIn("<svg", svg.read_text()[:2000], stem)
        self.assertEqual(len(self.figures), 2 * len(expected))
        self.assertEqual(set(FIGURES), {"bulk", "shear", "alpha_dem", "alpha_theory", "displ35",
                                        "beta_n", "packing", "fluctuation", "shell_convergence"})

    def test_every_figure_records_the_provenance(self):
        study = json.loads((self.dir / "study.json").read_text(encoding="utf-8"))
        source = f"granmod {study['granmod_version']} (git {study['git_revision']})"
        for png in self.dir.glob("figures/*.png"):
            data = png.read_bytes()
            self.assertIn(b"tEXtSource\x00" + source.encode(), data, png.name)
            self.assertIn(b"tEXtDescription\x00" + study["command"].encode(), data, png.name)
        for svg in self.dir.glob("figures/*.svg"):
            text = svg.read_text(encoding="utf-8")
            self.assertIn(f"<dc:source>{source}</dc:source>", text, svg.name)
            self.assertIn("<dc:description>", text, svg.name)

    def test_every_figure_file_in_both_reports(self):
        for f in self.figures:
            with self.subTest(figure=f.name):
                self.assertIn(f"figures/{f.name}", self.md)
                self.assertIn(f.name, self.html)
        pngs = [f for f in self.figures if f.suffix == ".png"]
        self.assertEqual(self.html.count('src="data:image/png;base64,'), len(pngs))

    def test_html_is_self_contained(self):
        self.assertNotRegex(self.html, r'(src|href)="(?!data:)')
        self.assertNotIn("<link", self.html)
        self.assertNotIn("<script", self.html)
        self.assertIn("<style>", self.html)

    def test_every_table_and_claim_in_both_reports(self):
        for text in (self.md, self.html):
            for name in ("packings.csv", "moduli.csv", "group_averages.csv",
                         "Branch statistics", "Timings by stage", "Configuration",
                         "Claims of the paper", "Provenance"):
                self.assertIn(name, text)
            for c in claims_mod.CLAIMS:
                self.assertIn(c.id, text)
            # Every stage with its time, every configuration leaf, the provenance.
            for stage in ("prepare", "exact", "theory", "dem", "tables"):
                self.assertRegex(text, rf">{stage}<|\| {stage} \|")
            for key in ("radius_cv", "preparation.friction", "dem.kt_over_kn", "granmod_version",
                        "git_revision", "synthetic"):
                self.assertIn(key, text)

    def test_every_moduli_row_in_the_markdown(self):
        moduli_rows = (self.dir / "moduli.csv").read_text().strip().splitlines()[1:]
        # Each data row appears as one table row whose first four cells are its key.
        for row in (moduli_rows[0], moduli_rows[-1]):
            g, s, kt, m = row.split(",")[:4]
            pattern = rf"\| {float(g):.6g} \| {s} \| {float(kt):.6g} \| {re.escape(m)} \|"
            self.assertRegex(self.md, pattern)
        n_md_rows = len(re.findall(r"^\| [0-9.]+ \| [0-9]+ \| [0-9.]+ \| [a-z0-9_]+ \| [-0-9]",
                                   self.md, re.M))
        self.assertEqual(n_md_rows, len(moduli_rows))

    def test_branch_statistics_against_the_paper(self):
        self.assertIn("mean l / mean d", self.md)
        self.assertIn("| 1.03 |", self.md)
        self.assertIn("| 1.15 |", self.md)

    def test_claims_json(self):
        data = json.loads((self.dir / "claims.json").read_text(encoding="utf-8"))
        self.assertEqual([c["id"] for c in data], [c.id for c in claims_mod.CLAIMS])
        for c in data:
            self.assertIn(c["status"], (claims_mod.REPRODUCED, claims_mod.NOT_REPRODUCED,
                                        claims_mod.NOT_EVALUABLE))
            self.assertTrue(c["evidence"])

    def test_claims_script(self):
        out = Path(self.tmp.name) / "c.json"
        p = subprocess.run([sys.executable, str(_paths.PYTHON / "claims.py"), str(self.dir),
                            "--json", str(out), "--strict", "-q"],
                           capture_output=True, text=True, timeout=60)
        self.assertIn(p.returncode, (0, 1), p.stderr)
        data = json.loads(out.read_text(encoding="utf-8"))
        failed = any(c["status"] == claims_mod.NOT_REPRODUCED for c in data)
        self.assertEqual(p.returncode, 1 if failed else 0)
        self.assertEqual(len(p.stdout.strip().splitlines()), len(claims_mod.CLAIMS))


if __name__ == "__main__":
    unittest.main()
