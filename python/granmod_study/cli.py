"""Shared command-line plumbing of make_figures.py, claims.py and report.py: one-line errors
and exit status 2 on missing or malformed data."""

import argparse
import os
import sys
from pathlib import Path

from .errors import DataError


def write_atomically(path, text):
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def figure_arguments(parser):
    from .figures import FIGURES

    parser.add_argument("--theory-gamma", type=float, default=3.5,
                        help="Gamma of alphaTheory (default 3.5, the paper's)")
    parser.add_argument("--displ-gamma", type=float, default=3.5,
                        help="Gamma of Displ35 (default 3.5)")
    parser.add_argument("--displ-kt", type=float, default=0.5,
                        help="kt/kn of Displ35 (default 0.5)")
    parser.add_argument("--shell-kt", type=float, default=0.5,
                        help="kt/kn of the shell convergence (default 0.5)")
    parser.add_argument("--dpi", type=int, default=130, help="PNG resolution (default 130)")
    parser.add_argument("--skip", action="append", default=[], choices=sorted(FIGURES),
                        help="leave out a figure (repeatable)")


def figure_options(args):
    from .figures.style import Options

    return Options(theory_gamma=args.theory_gamma, displ_gamma=args.displ_gamma,
                   displ_kt=args.displ_kt, shell_kt=args.shell_kt, dpi=args.dpi)


def parser(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("results_dir", type=Path, help="the output directory of granmod study")
    return p


def run(main, argv=None):
    """Calls main(argv); a DataError becomes 'error: <file>: <what> (column, line)' on stderr
    and exit status 2."""
    try:
        return main(argv)
    except DataError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
