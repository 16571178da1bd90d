"""Makes every figure of a results directory (make_figures.py and report.py)."""

import dataclasses
from pathlib import Path

from . import FIGURES


def make_all(results, outdir=None, options=None, skip=()):
    """Runs every figure function except those in `skip`; returns {name: [paths]} in the
    report's order. Raises DataError (named file and column) when a figure lacks data."""
    from .style import Options

    options = options or Options()
    study = results.study
    options = dataclasses.replace(
        options,
        source=options.source or f"granmod {study['granmod_version']} "
                                 f"(git {study['git_revision']})",
        description=options.description or study["command"])
    outdir = Path(outdir) if outdir else results.directory / "figures"
    unknown = set(skip) - set(FIGURES)
    if unknown:
        raise ValueError(f"unknown figure(s): {', '.join(sorted(unknown))}")
    return {name: fn(results, outdir, options) for name, fn in FIGURES.items() if name not in skip}
