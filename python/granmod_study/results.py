"""Loads and validates a results directory of `granmod study` (docs/study-results.md) and
gives the figures, claims and report seed-aggregated access to its numbers."""

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import schema
from .csvtable import read_table
from .errors import DataError

_TOL = 1e-9
_SHELL = re.compile(r"^(pair_)?shell_([0-9]+)$")


def mean_se(values):
    """Mean and standard error of the mean (0 for a single value) of a 1-D sequence."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        raise ValueError("mean_se of no values")
    se = float(np.std(v, ddof=1) / math.sqrt(v.size)) if v.size > 1 else 0.0
    return float(np.mean(v)), se


def _grid_index(value, grid):
    for i, g in enumerate(grid):
        if abs(value - g) <= _TOL * max(1.0, abs(g)):
            return i
    return None


def _real_list(study, key, file):
    values = study[key]
    if not values:
        raise DataError(file, f"'{key}' is empty")
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DataError(file, f"'{key}' holds a non-numeric or non-finite entry {v!r}")
        out.append(float(v))
    if len({round(v, 9) for v in out}) != len(out):
        raise DataError(file, f"'{key}' has duplicate entries")
    return out


def _cell(obj, file, what):
    try:
        h = np.array(obj, dtype=float)
    except (TypeError, ValueError):
        raise DataError(file, f"{what}: 'cell' is not a 2x2 matrix") from None
    if h.shape != (2, 2) or not np.all(np.isfinite(h)) or np.linalg.det(h) <= 0:
        raise DataError(file, f"{what}: 'cell' must be a finite 2x2 matrix with det > 0")
    return h


@dataclass
class Picture:
    """One packing drawn in the pictures: cell matrix h (columns = cell vectors), the
    particles and contacts tables and the fluctuation field's provenance."""

    tag: str
    gamma_target: float
    seed: int
    cell: np.ndarray
    field: dict
    particles: object
    contacts: object


def load_study_json(directory):
    path = Path(directory) / "study.json"
    if not path.is_file():
        raise DataError("study.json", "missing file")
    try:
        study = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise DataError("study.json", f"invalid JSON: {e.msg}", line=e.lineno) from None
    if not isinstance(study, dict):
        raise DataError("study.json", "top level is not an object")
    for key, types in schema.STUDY_KEYS.items():
        if key not in study:
            raise DataError("study.json", f"missing key '{key}'")
        if isinstance(study[key], bool) or not isinstance(study[key], types):
            raise DataError("study.json", f"key '{key}' has the wrong type")
    if study["schema_version"] != 1:
        raise DataError("study.json", f"schema_version {study['schema_version']} is not 1")
    for i, stage in enumerate(study["stages"]):
        if (not isinstance(stage, dict) or not isinstance(stage.get("name"), str)
                or isinstance(stage.get("seconds"), bool)
                or not isinstance(stage.get("seconds"), (int, float))
                or not math.isfinite(stage["seconds"]) or stage["seconds"] < 0):
            raise DataError("study.json", f"stages[{i}] needs a 'name' and finite 'seconds' >= 0")
    for i, p in enumerate(study["packings"]):
        for key in ("tag", "gamma_target", "seed", "packing_file", "cache_hit",
                    "prepare_seconds", "cell"):
            if not isinstance(p, dict) or key not in p:
                raise DataError("study.json", f"packings[{i}] lacks '{key}'")
        _cell(p["cell"], "study.json", f"packings[{i}]")
    return study


class Results:
    """A validated results directory. Raises DataError on the first problem found."""

    def __init__(self, directory):
        self.directory = Path(directory)
        if not self.directory.is_dir():
            raise DataError(str(directory), "results directory does not exist")
        self.study = load_study_json(self.directory)
        self.gammas = _real_list(self.study, "gamma_targets", "study.json")
        self.kts = _real_list(self.study, "kt_over_kn", "study.json")
        seeds = self.study["seeds"]
        if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
            raise DataError("study.json", "'seeds' must be a non-empty list of integers")
        if len(set(seeds)) != len(seeds):
            raise DataError("study.json", "'seeds' has duplicate entries")
        self.seeds = list(seeds)
        d = self.directory
        self.packings = read_table(d / "packings.csv", schema.PACKINGS)
        self.moduli = read_table(d / "moduli.csv", schema.MODULI)
        self.group_averages = read_table(d / "group_averages.csv", schema.GROUP_AVERAGES)
        self._index_packings()
        self._index_moduli()
        self._index_group_averages()
        self.pictures = [self._load_picture(i, p) for i, p in enumerate(self.study["pictures"])]

    # ---- validation and indexing -------------------------------------------------------
    def _grid(self, table, column, grid, name, row):
        i = _grid_index(float(table[column][row]), grid)
        if i is None:
            raise DataError(table.name, f"{column} {table[column][row]:g} is not in study.json "
                            f"'{name}'", column, int(table.lines[row]))
        return i

    def _seed(self, table, row):
        s = int(table["seed"][row])
        if s not in self.seeds:
            raise DataError(table.name, f"seed {s} is not in study.json 'seeds'", "seed",
                            int(table.lines[row]))
        return s

    def _index_packings(self):
        t = self.packings
        self._packing_row = {}
        tags = set()
        for r in range(len(t)):
            key = (self._grid(t, "gamma_target", self.gammas, "gamma_targets", r),
                   self._seed(t, r))
            if key in self._packing_row:
                raise DataError(t.name, "duplicate packing (gamma_target, seed)",
                                line=int(t.lines[r]))
            if t["tag"][r] in tags:
                raise DataError(t.name, f"duplicate tag '{t['tag'][r]}'", "tag", int(t.lines[r]))
            tags.add(t["tag"][r])
            self._packing_row[key] = r
        for gi, g in enumerate(self.gammas):
            for s in self.seeds:
                if (gi, s) not in self._packing_row:
                    raise DataError(t.name, f"no packing for gamma_target {g:g}, seed {s}")

    def _index_moduli(self):
        t = self.moduli
        self._mod = {}
        for r in range(len(t)):
            key = (self._grid(t, "gamma_target", self.gammas, "gamma_targets", r),
                   self._seed(t, r),
                   self._grid(t, "kt_over_kn", self.kts, "kt_over_kn", r),
                   t["method"][r])
            if key in self._mod:
                raise DataError(t.name, f"duplicate row for method '{key[3]}'",
                                line=int(t.lines[r]))
            self._mod[key] = r
        self.methods = sorted({k[3] for k in self._mod})
        for gi, g in enumerate(self.gammas):
            for s in self.seeds:
                for ki, kt in enumerate(self.kts):
                    for m in schema.REQUIRED_METHODS:
                        if (gi, s, ki, m) not in self._mod:
                            raise DataError(t.name, f"method '{m}' missing for gamma_target "
                                            f"{g:g}, seed {s}, kt_over_kn {kt:g}", "method")

    def _index_group_averages(self):
        t = self.group_averages
        self._groups = {}
        for r in range(len(t)):
            line = int(t.lines[r])
            load = t["load"][r]
            if load not in schema.LOADS:
                raise DataError(t.name, f"load '{load}' is not isotropic or shear", "load", line)
            key = (self._grid(t, "gamma_target", self.gammas, "gamma_targets", r),
                   self._seed(t, r),
                   self._grid(t, "kt_over_kn", self.kts, "kt_over_kn", r),
                   t["method"][r], load)
            count = int(t["count"][r])
            if count < 0:
                raise DataError(t.name, "negative count", "count", line)
            empty = [c for c in schema.DISPLACEMENTS if math.isnan(t[c][r])]
            if count == 0 and len(empty) != len(schema.DISPLACEMENTS):
                raise DataError(t.name, "a bin with count 0 must have empty displacement cells",
                                "count", line)
            if count > 0 and empty:
                raise DataError(t.name, "empty cell", empty[0], line)
            if count > 0:
                dt, du, dw = t["dt"][r], t["dt_u"][r], t["dt_w"][r]
                if abs(dt - (du + dw)) > 1e-8 * (abs(du) + abs(dw)) + 1e-12:
                    raise DataError(t.name, "dt differs from dt_u + dt_w", "dt", line)
            th = float(t["theta_center"][r])
            if not 0.0 <= th < math.pi:
                raise DataError(t.name, "theta_center outside [0, pi)", "theta_center", line)
            rows = self._groups.setdefault(key, {})
            b = int(t["bin"][r])
            if b in rows:
                raise DataError(t.name, f"duplicate bin {b}", "bin", line)
            rows[b] = r
        for key, rows in self._groups.items():
            if sorted(rows) != list(range(len(rows))):
                raise DataError(t.name, f"bins of method '{key[3]}', load '{key[4]}' are not "
                                f"0..{len(rows) - 1}", "bin")

    def _load_picture(self, i, p):
        what = f"pictures[{i}]"
        for key in ("tag", "gamma_target", "seed", "particles_file", "contacts_file", "cell",
                    "field"):
            if not isinstance(p, dict) or key not in p:
                raise DataError("study.json", f"{what} lacks '{key}'")
        cell = _cell(p["cell"], "study.json", what)
        parts = read_table(self.directory / p["particles_file"], schema.PARTICLES,
                           p["particles_file"])
        cons = read_table(self.directory / p["contacts_file"], schema.CONTACTS,
                          p["contacts_file"])
        n = len(parts)
        if not np.array_equal(np.sort(parts["id"]), np.arange(n)):
            raise DataError(parts.name, "ids are not 0..N-1", "id")
        if np.any(parts["radius"] <= 0):
            raise DataError(parts.name, "non-positive radius", "radius")
        for c in ("p", "q"):
            bad = np.nonzero((cons[c] < 0) | (cons[c] >= n))[0]
            if bad.size:
                raise DataError(cons.name, f"particle id outside 0..{n - 1}", c,
                                int(cons.lines[bad[0]]))
        return Picture(str(p["tag"]), float(p["gamma_target"]), int(p["seed"]), cell,
                       dict(p["field"]), parts, cons)

    # ---- access ------------------------------------------------------------------------
    def gamma_index(self, gamma):
        return _grid_index(float(gamma), self.gammas)

    def kt_index(self, kt):
        return _grid_index(float(kt), self.kts)

    def packing(self, gamma, seed, column):
        r = self._packing_row[(self.gamma_index(gamma), seed)]
        return self.packings[column][r]

    def value(self, method, gamma, seed, kt, column):
        """The number in moduli.csv, or None when the row is absent or the cell empty."""
        gi, ki = self.gamma_index(gamma), self.kt_index(kt)
        r = self._mod.get((gi, seed, ki, method))
        if r is None:
            return None
        v = float(self.moduli[column][r])
        return None if math.isnan(v) else v

    def has(self, method, gamma=None):
        gi = None if gamma is None else self.gamma_index(gamma)
        return any(k[3] == method and (gi is None or k[0] == gi) for k in self._mod)

    def seed_values(self, method, gamma, kt, column, reference=None):
        """Per-seed values (or, with `reference`, ratios to the reference method) over the
        seeds that have both rows."""
        out = []
        for s in self.seeds:
            v = self.value(method, gamma, s, kt, column)
            if v is None:
                continue
            if reference is not None:
                ref = self.value(reference, gamma, s, kt, column)
                if ref is None or ref == 0:
                    continue
                v = v / ref
            out.append(v)
        return out

    def stat(self, method, gamma, kt, column, reference=None):
        """(mean, se) over seeds, or None when no seed has the number."""
        v = self.seed_values(method, gamma, kt, column, reference)
        return mean_se(v) if v else None

    def mean(self, method, gamma, kt, column, reference=None):
        s = self.stat(method, gamma, kt, column, reference)
        return None if s is None else s[0]

    def curve(self, method, gamma, column, reference=None):
        """(kt, mean, se) arrays over the kt/kn grid points that have the number."""
        pts = []
        for kt in self.kts:
            s = self.stat(method, gamma, kt, column, reference)
            if s is not None:
                pts.append((kt, s[0], s[1]))
        a = np.array(pts, dtype=float).reshape(-1, 3)
        return a[:, 0], a[:, 1], a[:, 2]

    def group(self, gamma, seed, kt, method, load):
        """The bins of one group-average set as a dict column -> array (sorted by bin), or
        None when absent."""
        key = (self.gamma_index(gamma), seed, self.kt_index(kt), method, load)
        rows = self._groups.get(key)
        if rows is None:
            return None
        idx = np.array([rows[b] for b in sorted(rows)], dtype=np.int64)
        t = self.group_averages
        return {c: t[c][idx] for c in ["bin", "theta_center", "count"] + schema.DISPLACEMENTS}

    def group_keys(self, load=None):
        return [k for k in self._groups if load is None or k[4] == load]

    def shell_orders(self, pair):
        """Sorted shell orders m >= 1 present for particle (pair=False) or pair centres."""
        out = set()
        for m in self.methods:
            g = _SHELL.match(m)
            if g and bool(g.group(1)) == pair:
                out.add(int(g.group(2)))
        return sorted(out)


def load(directory):
    return Results(directory)
