"""The example script runs end to end (as a user runs it) and writes its figure."""

import os
import pathlib
import re
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "moduli_by_every_method.py"


def test_example_script(tmp_path):
    png = tmp_path / "every_method.png"
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--particles", "300", "--target", "4.6",
                           "-o", str(png)], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path, env=dict(os.environ, MPLBACKEND="Agg"))
    assert proc.returncode == 0, proc.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    rows = {m.group(1): (float(m.group(2)), float(m.group(3)))
            for m in re.finditer(r"^\s*(\S+)\s+([-\d.]+)\s+([-\d.]+)\s+[-\d.]+\s+[-\d.]+$",
                                 proc.stdout, re.M)}
    assert set(rows) == {"exact", "dem", "uniform", "1pf", "pf", "shell_1", "pair_shell_1"}
    # the two measurements agree; the theories bound the exact moduli from above
    assert abs(rows["dem"][0] / rows["exact"][0] - 1) < 2e-3
    assert rows["uniform"][0] >= rows["1pf"][0] >= rows["exact"][0]
