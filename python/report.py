#!/usr/bin/python3
"""report.py RESULTS_DIR: makes the figures, evaluates the claims and writes RESULTS_DIR/
report.md and a self-contained RESULTS_DIR/report.html (inline CSS, figures embedded) with
every figure, every number, the claims and the provenance. Exit status 2 with a one-line
message on missing or malformed data (docs/study-results.md)."""

import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
os.environ.setdefault("MPLBACKEND", "Agg")

from granmod_study import cli  # noqa: E402


def main(argv=None):
    p = cli.parser(__doc__.splitlines()[0])
    cli.figure_arguments(p)
    args = p.parse_args(argv)
    from granmod_study import claims as claims_mod
    from granmod_study.figures.make import make_all
    from granmod_study.report import build, render
    from granmod_study.results import Results

    results = Results(args.results_dir)
    figures = make_all(results, None, cli.figure_options(args), skip=args.skip)
    evaluated = claims_mod.evaluate(results)
    d = results.directory
    cli.write_atomically(d / "claims.json", json.dumps(evaluated, indent=1, ensure_ascii=False)
                         + "\n")
    doc = build.build(results, evaluated, figures)
    cli.write_atomically(d / "report.md", render.to_markdown(doc, d))
    cli.write_atomically(d / "report.html", render.to_html(doc))
    print(d / "report.md")
    print(d / "report.html")
    return 0


if __name__ == "__main__":
    sys.exit(cli.run(main))
