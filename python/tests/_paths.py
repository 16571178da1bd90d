"""Puts python/ (the granmod_study package) and this folder on sys.path for the tests."""

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PYTHON = HERE.parent
for p in (str(PYTHON), str(HERE)):
    if p not in sys.path:
        sys.path.insert(0, p)
os.environ.setdefault("MPLBACKEND", "Agg")
