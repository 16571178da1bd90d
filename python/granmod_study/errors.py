"""The one error type of the study scripts: malformed or missing result data."""


class DataError(Exception):
    """Missing or malformed result data; the message names the file and, where known, the
    column and line, on one line."""

    def __init__(self, file, what, column=None, line=None):
        self.file = str(file)
        self.what = what
        self.column = column
        self.line = line
        where = []
        if column is not None:
            where.append(f"column {column}")
        if line is not None:
            where.append(f"line {line}")
        suffix = f" ({', '.join(where)})" if where else ""
        super().__init__(f"{self.file}: {what}{suffix}")
