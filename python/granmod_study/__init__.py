"""granmod study: figures, claims checker and report built from the result tables of
`granmod study` (schema: docs/study-results.md). Uses only the standard library, numpy and
matplotlib (Debian packages; run with /usr/bin/python3)."""

SCHEMA_VERSION = 1
