"""Missing or malformed result data fails loudly: a DataError (exit status 2 from the scripts)
naming the file and, where it applies, the column and line."""

import json
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import _paths  # noqa: F401

import synthetic
from granmod_study.errors import DataError
from granmod_study.figures.alphas import alpha_theory
from granmod_study.figures.displacements import displ35
from granmod_study.figures.shells import shell_convergence
from granmod_study.figures.style import Options
from granmod_study.results import Results

SMALL = dict(gammas=(3.5, 5.0), kts=(0.1, 0.5, 1.0), seeds=(1, 2))


def read_csv(path):
    lines = Path(path).read_text().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]


def write_csv(path, header, rows):
    Path(path).write_text("\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")


class MalformedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.pristine = synthetic.write_results(Path(cls.tmp.name) / "pristine", **SMALL)
        cls.count = 0

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def copy(self):
        type(self).count += 1
        d = Path(self.tmp.name) / f"case{self.count}"
        shutil.copytree(self.pristine, d)
        return d

    def edit(self, name, fn):
        d = self.copy()
        header, rows = read_csv(d / name)
        header, rows = fn(header, rows)
        write_csv(d / name, header, rows)
        return d

    def set_cell(self, name, column, value, row=3):
        def fn(header, rows):
            rows[row][header.index(column)] = value
            return header, rows
        return self.edit(name, fn)

    def assertFails(self, d, file, column=None, line=None, words=()):
        with self.assertRaises(DataError) as cm:
            Results(d)
        e = cm.exception
        self.assertEqual(e.file, file, str(e))
        if column is not None:
            self.assertEqual(e.column, column, str(e))
        if line is not None:
            self.assertEqual(e.line, line, str(e))
        for w in words:
            self.assertIn(w, str(e))
        self.assertNotIn("\n", str(e))
        return e

    def test_pristine_loads(self):
        r = Results(self.pristine)
        self.assertEqual(r.gammas, [3.5, 5.0])
        self.assertEqual(len(r.pictures), 2)

    def test_missing_directory_and_files(self):
        self.assertFails(Path(self.tmp.name) / "nowhere", str(Path(self.tmp.name) / "nowhere"))
        for name in ("study.json", "packings.csv", "moduli.csv", "group_averages.csv",
                     "particles_g3.5_s1.csv", "contacts_g5_s1.csv"):
            with self.subTest(file=name):
                d = self.copy()
                (d / name).unlink()
                self.assertFails(d, name, words=("missing file",))

    def test_study_json_problems(self):
        d = self.copy()
        (d / "study.json").write_text("{ not json")
        self.assertFails(d, "study.json", words=("invalid JSON",))
        for key in ("seeds", "configuration", "stages", "gamma_targets", "git_revision"):
            with self.subTest(key=key):
                d = self.copy()
                st = json.loads((d / "study.json").read_text())
                del st[key]
                (d / "study.json").write_text(json.dumps(st))
                self.assertFails(d, "study.json", words=(key,))
        d = self.copy()
        st = json.loads((d / "study.json").read_text())
        st["stages"][0]["seconds"] = "fast"
        (d / "study.json").write_text(json.dumps(st))
        self.assertFails(d, "study.json", words=("stages[0]",))

    def test_missing_column(self):
        for name, column in (("moduli.csv", "G"), ("packings.csv", "branch_mean_over_diameter"),
                             ("group_averages.csv", "dt_w"), ("particles_g5_s1.csv", "w"),
                             ("contacts_g3.5_s1.csv", "fn")):
            with self.subTest(file=name, column=column):
                def drop(header, rows, column=column):
                    i = header.index(column)
                    return header[:i] + header[i + 1:], [r[:i] + r[i + 1:] for r in rows]
                self.assertFails(self.edit(name, drop), name, column, words=("missing column",))

    def test_non_numeric_nan_inf_and_empty_cells(self):
        # Data row 3 is on line 5 (line 1 is the header).
        cases = [("abc", "non-numeric"), ("nan", "non-finite"), ("NaN", "non-finite"),
                 ("inf", "non-finite"), ("-inf", "non-finite"), ("", "empty cell")]
        for value, words in cases:
            with self.subTest(value=value):
                self.assertFails(self.set_cell("moduli.csv", "K", value), "moduli.csv", "K", 5,
                                 words=(words,))
        self.assertFails(self.set_cell("packings.csv", "seed", "1.5", row=0), "packings.csv",
                         "seed", 2)
        self.assertFails(self.set_cell("group_averages.csv", "dn", "nan"), "group_averages.csv",
                         "dn", 5)
        self.assertFails(self.set_cell("moduli.csv", "method", "one pf"), "moduli.csv", "method")

    def test_empty_table_and_ragged_lines(self):
        self.assertFails(self.edit("moduli.csv", lambda h, r: (h, [])), "moduli.csv",
                         words=("empty table",))
        d = self.copy()
        (d / "packings.csv").write_text("")
        self.assertFails(d, "packings.csv", words=("empty file",))

        def ragged(header, rows):
            rows[2] = rows[2][:-1]
            return header, rows
        self.assertFails(self.edit("moduli.csv", ragged), "moduli.csv", line=4)

    def test_duplicates_and_off_grid_values(self):
        self.assertFails(self.edit("moduli.csv", lambda h, r: (h, r + [r[0]])), "moduli.csv",
                         words=("duplicate",))
        self.assertFails(self.set_cell("moduli.csv", "gamma_target", "3.7"), "moduli.csv",
                         "gamma_target", words=("not in study.json",))
        self.assertFails(self.set_cell("moduli.csv", "seed", "9"), "moduli.csv", "seed")
        self.assertFails(self.set_cell("packings.csv", "tag", "g5_s1", row=0), "packings.csv",
                         "tag", words=("duplicate tag",))

    def test_missing_gamma_or_method(self):
        def no_gamma5(header, rows):
            i = header.index("gamma_target")
            return header, [r for r in rows if float(r[i]) != 5.0]
        self.assertFails(self.edit("packings.csv", no_gamma5), "packings.csv",
                         words=("gamma_target 5",))
        for method in ("exact", "uniform", "1pf", "pf"):
            with self.subTest(method=method):
                def drop(header, rows, method=method):
                    i, k = header.index("method"), header.index("kt_over_kn")
                    return header, [r for r in rows if not (r[i] == method and float(r[k]) == 0.5)]
                self.assertFails(self.edit("moduli.csv", drop), "moduli.csv", "method",
                                 words=(f"'{method}' missing", "kt_over_kn 0.5"))

    def test_group_average_consistency(self):
        self.assertFails(self.set_cell("group_averages.csv", "dt", "0.123456"),
                         "group_averages.csv", "dt", 5)
        self.assertFails(self.set_cell("group_averages.csv", "load", "twist"),
                         "group_averages.csv", "load")
        self.assertFails(self.set_cell("group_averages.csv", "count", "0"),
                         "group_averages.csv", "count")
        self.assertFails(self.set_cell("group_averages.csv", "theta_center", "3.5"),
                         "group_averages.csv", "theta_center")

    def test_picture_ids(self):
        self.assertFails(self.set_cell("contacts_g3.5_s1.csv", "q", "4000", row=0),
                         "contacts_g3.5_s1.csv", "q", 2)
        self.assertFails(self.set_cell("particles_g3.5_s1.csv", "radius", "-1", row=0),
                         "particles_g3.5_s1.csv", "radius")

    def test_figures_name_what_they_lack(self):
        out = Path(self.tmp.name) / "figs"
        no35 = Results(synthetic.write_results(Path(self.tmp.name) / "no35", gammas=(4.0, 5.0),
                                               kts=(0.1, 0.5), seeds=(1,)))
        for fn in (alpha_theory, displ35):
            with self.subTest(figure=fn.__name__):
                with self.assertRaises(DataError) as cm:
                    fn(no35, out, Options())
                self.assertIn("gamma_target 3.5", str(cm.exception))
        r = Results(self.pristine)
        with self.assertRaises(DataError) as cm:
            displ35(r, out, Options(displ_kt=0.3))
        self.assertIn("kt_over_kn 0.3", str(cm.exception))
        no_groups = Results(synthetic.write_results(
            Path(self.tmp.name) / "nogroups", **SMALL,
            group_hook=lambda row: not (row["load"] == "shear" and row["method"] == "exact")))
        with self.assertRaises(DataError) as cm:
            displ35(no_groups, out, Options())
        self.assertEqual(cm.exception.file, "group_averages.csv")
        no_shells = Results(synthetic.write_results(
            Path(self.tmp.name) / "noshells", **SMALL,
            moduli_hook=lambda row: "shell" not in row["method"]))
        with self.assertRaises(DataError) as cm:
            shell_convergence(no_shells, out, Options())
        self.assertIn("shell", str(cm.exception))

    def test_scripts_exit_2_with_one_line(self):
        d = self.set_cell("moduli.csv", "K", "nan")
        for script in ("make_figures.py", "claims.py"):
            with self.subTest(script=script):
                p = subprocess.run([sys.executable, str(_paths.PYTHON / script), str(d)],
                                   capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 2, p.stderr)
                lines = p.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertTrue(lines[0].startswith("error: moduli.csv: non-finite"), lines[0])
                self.assertIn("column K", lines[0])
                self.assertIn("line 5", lines[0])


if __name__ == "__main__":
    unittest.main()
