"""The study report: report.md and a self-contained report.html built from one list of
blocks (headings, paragraphs, tables, figures)."""
