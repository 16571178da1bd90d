"""Strict reader for the study's CSV tables (docs/study-results.md, "CSV conventions")."""

import csv
import math
import re
from dataclasses import dataclass

import numpy as np

from .errors import DataError

_IDENTIFIER = re.compile(r"^[A-Za-z0-9_.+/-]+$")


@dataclass(frozen=True)
class Col:
    """A column of a table schema: kind is 'real', 'int' or 'str'; optional columns may hold
    empty cells ("not computed"), read as NaN."""

    name: str
    kind: str = "real"
    optional: bool = False


class Table:
    """A validated table: `columns` maps each name to a numpy array (float64, int64 or object
    for strings); `extra` lists columns present in the file but not in the schema (kept as
    strings)."""

    def __init__(self, name, columns, rows, order, extra, lines):
        self.name = name
        self.columns = columns
        self.rows = rows
        self.order = order
        self.extra = extra
        self.lines = lines  # the file line of each row, for messages

    def __getitem__(self, column):
        return self.columns[column]

    def __len__(self):
        return self.rows

    def select(self, mask):
        """A new table with the rows where `mask` is true."""
        cols = {k: v[mask] for k, v in self.columns.items()}
        return Table(self.name, cols, int(np.count_nonzero(mask)), self.order, self.extra,
                     self.lines[mask])


def _parse_real(text, file, column, line):
    try:
        value = float(text)
    except ValueError:
        raise DataError(file, f"non-numeric value '{text}'", column, line) from None
    if not math.isfinite(value):
        raise DataError(file, f"non-finite value '{text}'", column, line)
    return value


def _parse_int(text, file, column, line):
    try:
        return int(text)
    except ValueError:
        raise DataError(file, f"not an integer: '{text}'", column, line) from None


def read_table(path, schema, label=None):
    """Reads `path` against `schema` (a list of Col). Raises DataError on a missing file,
    missing column, ragged line, empty table, non-numeric or non-finite value, or an empty cell
    in a required column. `label` is the file name used in messages (default: the base name)."""
    label = label or path.name
    if not path.is_file():
        raise DataError(label, "missing file")
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        try:
            header = next(reader)
        except StopIteration:
            raise DataError(label, "empty file (no header line)") from None
        header = [h.strip() for h in header]
        if len(set(header)) != len(header):
            raise DataError(label, "duplicate column name in the header", line=1)
        index = {h: i for i, h in enumerate(header)}
        for col in schema:
            if col.name not in index:
                raise DataError(label, "missing column", col.name)
        raw = []
        for lineno, fields in enumerate(reader, start=2):
            if not fields or (len(fields) == 1 and not fields[0].strip()):
                continue
            if len(fields) != len(header):
                raise DataError(label, f"{len(fields)} fields, header has {len(header)}",
                                line=lineno)
            raw.append((lineno, [f.strip() for f in fields]))
    if not raw:
        raise DataError(label, "empty table (header only)")
    columns = {}
    for col in schema:
        i = index[col.name]
        values = []
        for lineno, fields in raw:
            text = fields[i]
            if text == "":
                if not col.optional:
                    raise DataError(label, "empty cell", col.name, lineno)
                values.append(math.nan if col.kind == "real" else None)
                continue
            if col.kind == "real":
                values.append(_parse_real(text, label, col.name, lineno))
            elif col.kind == "int":
                values.append(_parse_int(text, label, col.name, lineno))
            else:
                if not _IDENTIFIER.match(text):
                    raise DataError(label, f"not a bare identifier: '{text}'", col.name, lineno)
                values.append(text)
        if col.kind == "real":
            columns[col.name] = np.array(values, dtype=np.float64)
        elif col.kind == "int":
            if any(v is None for v in values):
                raise DataError(label, "empty cell", col.name)
            columns[col.name] = np.array(values, dtype=np.int64)
        else:
            columns[col.name] = np.array(values, dtype=object)
    known = {c.name for c in schema}
    extra = [h for h in header if h not in known]
    for h in extra:
        columns[h] = np.array([fields[index[h]] for _, fields in raw], dtype=object)
    lines = np.array([lineno for lineno, _ in raw], dtype=np.int64)
    return Table(label, columns, len(raw), [c.name for c in schema], extra, lines)
