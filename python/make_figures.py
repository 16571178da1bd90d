#!/usr/bin/python3
"""make_figures.py RESULTS_DIR: the study's figures (the paper's Bulk, Shear, alphaDEM,
alphaTheory, Displ35, beta_n, and the packing, fluctuation and shell-convergence pictures) as
RESULTS_DIR/figures/<name>.png and .svg. Exit status 2 with a one-line message on missing or
malformed data (docs/study-results.md)."""

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
os.environ.setdefault("MPLBACKEND", "Agg")

from granmod_study import cli  # noqa: E402


def main(argv=None):
    p = cli.parser(__doc__.splitlines()[0])
    cli.figure_arguments(p)
    p.add_argument("-o", "--output", type=Path,
                   help="figure directory (default RESULTS_DIR/figures)")
    args = p.parse_args(argv)
    from granmod_study.figures.make import make_all
    from granmod_study.results import Results

    results = Results(args.results_dir)
    made = make_all(results, args.output, cli.figure_options(args), skip=args.skip)
    for paths in made.values():
        for path in paths:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(cli.run(main))
