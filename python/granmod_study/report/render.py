"""Markdown and self-contained HTML (inline CSS, images as base64 data URIs, no external
resources) renderings of a report Document."""

import base64
import html
import re

from .blocks import Figure, Heading, Paragraph, Pre, Table

CSS = """
body { font-family: sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.4; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: right; vertical-align: top; }
th { background: #eee; }
td.text { text-align: left; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
.reproduced { color: #176917; font-weight: bold; }
.not-reproduced { color: #b00020; font-weight: bold; }
.not-evaluable { color: #8a6d00; font-weight: bold; }
details { margin: 0.8em 0; }
"""

STATUS_CLASS = {"reproduced": "reproduced", "not reproduced": "not-reproduced",
                "not evaluable": "not-evaluable"}


def _md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", "<br>")


def to_markdown(doc, relative_to):
    """Markdown text; figures are linked relative to `relative_to` (the results directory)."""
    out = [f"# {doc.title}", ""]
    for b in doc.blocks:
        if isinstance(b, Heading):
            out += ["#" * b.level + " " + b.text, ""]
        elif isinstance(b, Paragraph):
            out += [b.text, ""]
        elif isinstance(b, Pre):
            out += ["```", b.text, "```", ""]
        elif isinstance(b, Figure):
            png = b.png.relative_to(relative_to).as_posix()
            svg = b.svg.relative_to(relative_to).as_posix()
            out += [f"![{b.name}]({png})", "", f"*{b.caption}* (PNG: [{png}]({png}), "
                    f"SVG: [{svg}]({svg}))", ""]
        elif isinstance(b, Table):
            lines = ["| " + " | ".join(_md_cell(h) for h in b.header) + " |",
                     "|" + "|".join("---" for _ in b.header) + "|"]
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            if b.collapsed:
                out += [f"<details><summary>{b.caption} ({len(b.rows)} rows)</summary>", ""]
                out += lines + ["", "</details>", ""]
            else:
                if b.caption:
                    out += [f"*{b.caption}*", ""]
                out += lines + [""]
    return "\n".join(out)


_NUMBER = re.compile(r"^[-+]?[0-9.]+(e[-+]?[0-9]+)?( ± [0-9.]+(e[-+]?[0-9]+)?)?$")


def _is_number(text):
    """Numbers and 'mean ± se' cells are right-aligned."""
    return bool(_NUMBER.match(str(text)))


def _html_cell(text, tag="td"):
    t = str(text)
    cls = STATUS_CLASS.get(t)
    attrs = f' class="{cls}"' if cls else ("" if _is_number(t) else ' class="text"')
    return f"<{tag}{attrs}>" + html.escape(t).replace("\n", "<br>") + f"</{tag}>"


def to_html(doc):
    """A self-contained HTML page: inline CSS, PNG figures as data URIs."""
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           f"<title>{html.escape(doc.title)}</title>", f"<style>{CSS}</style></head><body>",
           f"<h1>{html.escape(doc.title)}</h1>"]
    for b in doc.blocks:
        if isinstance(b, Heading):
            out.append(f"<h{b.level}>{html.escape(b.text)}</h{b.level}>")
        elif isinstance(b, Paragraph):
            out.append(f"<p>{html.escape(b.text)}</p>")
        elif isinstance(b, Pre):
            out.append(f"<pre>{html.escape(b.text)}</pre>")
        elif isinstance(b, Figure):
            data = base64.b64encode(b.png.read_bytes()).decode("ascii")
            out.append(f'<figure id="fig-{html.escape(b.name)}"><img alt="{html.escape(b.name)}" '
                       f'src="data:image/png;base64,{data}"><figcaption>'
                       f"{html.escape(b.caption)} (files: <code>{html.escape(b.png.name)}</code>, "
                       f"<code>{html.escape(b.svg.name)}</code>)</figcaption></figure>")
        elif isinstance(b, Table):
            rows = ["<tr>" + "".join(_html_cell(h, "th") for h in b.header) + "</tr>"]
            rows += ["<tr>" + "".join(_html_cell(c) for c in row) + "</tr>" for row in b.rows]
            table = "<table>" + "".join(rows) + "</table>"
            if b.collapsed:
                out.append(f"<details><summary>{html.escape(b.caption)} ({len(b.rows)} rows)"
                           f"</summary>{table}</details>")
            else:
                if b.caption:
                    out.append(f"<p><em>{html.escape(b.caption)}</em></p>")
                out.append(table)
    out.append("</body></html>")
    return "\n".join(out)
