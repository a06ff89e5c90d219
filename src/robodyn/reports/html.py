"""A report as one self-contained HTML page: styles and SVG plots inline, no script.

Nothing is fetched (no link, image, font or script source); every piece of text is
escaped, names from the URDF included; every id inside a plot's SVG is prefixed, so
several plots (and several robots) live in one page. It reads on a laptop screen and
prints on A4 (`@page`, figures kept whole).
"""

from __future__ import annotations

import re
from html import escape as escape_markup

from robodyn.errors import inline
from robodyn.reports.blocks import (
    Block,
    Cell,
    Code,
    Document,
    Facts,
    Link,
    Paragraph,
    Plot,
    Section,
    Table,
)


def escape(text: str) -> str:
    """Text as HTML: markup escaped, and a name's controls, newlines and bidi marks
    escaped too (`errors.inline`), so a joint named "a\\nb" reads as one name."""
    return escape_markup(inline(text))

STYLE = """
:root{--error:#b00020;--warning:#8a5a00;--pass:#176b2c;--rule:#d0d0d0;--shade:#f4f4f2}
*{box-sizing:border-box}
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1d1d1d;
margin:0 auto;max-width:68rem;padding:1.2rem 1.5rem 3rem}
h1{font-size:1.55rem;margin:.2rem 0 0}h2{font-size:1.2rem;margin:2rem 0 .6rem;
border-bottom:1px solid var(--rule);padding-bottom:.2rem}
.subtitle{margin:.1rem 0 .8rem;color:#555;font-family:ui-monospace,monospace;font-size:.9rem;
overflow-wrap:anywhere}
.verdict{border:2px solid;border-left-width:.6rem;border-radius:.3rem;padding:.6rem 1rem;
margin:.6rem 0 1rem}
.verdict p{margin:0 0 .3rem;font-size:1.25rem;font-weight:700}
.verdict ul{margin:.2rem 0 .2rem 1.1rem;padding:0}.verdict li{margin:.15rem 0;
overflow-wrap:anywhere}
.verdict .numbers{color:#333;font-size:.92rem}
.verdict.errors{border-color:var(--error);background:#fdf0f2}
.verdict.errors p{color:var(--error)}
.verdict.warnings{border-color:#c98a00;background:#fff8e6}.verdict.warnings p{color:var(--warning)}
.verdict.pass{border-color:var(--pass);background:#eef8f0}.verdict.pass p{color:var(--pass)}
nav{font-size:.9rem;margin:.4rem 0}nav a{margin-right:1rem}
a{color:#1f5fa8}
.table{overflow-x:auto;margin:.6rem 0 1rem}
table{border-collapse:collapse;font-size:.84rem;width:100%}
caption{text-align:left;color:#555;font-size:.85rem;padding:.2rem 0}
th,td{border-bottom:1px solid var(--rule);padding:.25rem .45rem;text-align:left;
vertical-align:top;overflow-wrap:break-word}td.r{white-space:nowrap}
th{background:var(--shade);font-weight:600}td.r,th.r{text-align:right;
font-variant-numeric:tabular-nums}
tr.error td:first-child{border-left:.3rem solid var(--error)}
tr.warning td:first-child,tr.flagged td:first-child{border-left:.3rem solid #c98a00}
tr.pass td:last-child{color:var(--pass)}tr.error td:last-child{color:var(--error)}
p.note{background:var(--shade);padding:.4rem .7rem;border-radius:.2rem}
p.warning{color:var(--warning)}
dl.facts{display:grid;grid-template-columns:max-content 1fr;gap:.15rem 1rem;margin:.6rem 0;
font-size:.9rem}dl.facts dt{color:#555}dl.facts dd{margin:0;overflow-wrap:anywhere}
pre{background:var(--shade);padding:.5rem .7rem;overflow-x:auto;white-space:pre-wrap;
overflow-wrap:anywhere;font-size:.85rem}
figure.plot{margin:1rem 0 1.4rem;break-inside:avoid;page-break-inside:avoid}
figure.plot svg{display:block;max-width:100%;height:auto}
figcaption{font-size:.85rem;color:#444;margin-bottom:.3rem}
article+article{border-top:3px double var(--rule);margin-top:3rem}
@page{size:A4;margin:14mm 12mm}
@media print{body{font-size:10pt;max-width:none;padding:0}nav{display:none}
.table{overflow:visible}table{font-size:7.5pt}th,td{padding:.12rem .25rem}
td.r{white-space:normal}
h2{break-after:avoid}a{color:inherit;text-decoration:none}}
"""
_ID = re.compile(r'\bid="([^"]+)"')
_SIZE = re.compile(r'<svg ([^>]*?)width="([\d.]+)pt" height="([\d.]+)pt"')
PX_PER_PT = 1.7  # plots a little larger than print size: 8 pt text reads at 13.6 px
_REFERENCE = re.compile(r'(href="#|url\(#)([^")]+)')


def inline_svg(svg: str, prefix: str, label: str) -> str:
    """An SVG document as an element for an HTML page: XML prologue dropped, every id
    and reference to one prefixed, labelled for screen readers."""
    element = svg[svg.index("<svg"):]
    element = _SIZE.sub(lambda m: f'<svg {m.group(1)}width="{float(m.group(2)) * PX_PER_PT:.0f}" '
                        f'height="{float(m.group(3)) * PX_PER_PT:.0f}"', element, count=1)
    element = _ID.sub(lambda m: f'id="{prefix}{m.group(1)}"', element)
    element = _REFERENCE.sub(lambda m: f"{m.group(1)}{prefix}{m.group(2)}", element)
    return element.replace("<svg ", f'<svg role="img" aria-label="{escape(label)}" ', 1)


def _cell(cell: Cell) -> str:
    if isinstance(cell, Link):
        return f'<a href="{escape(cell.href)}">{escape(cell.text)}</a>'
    return escape(cell)


def _attribute(name: str, value: str) -> str:
    """' name="value"' (escaped), or '' for an empty value."""
    return f' {name}="{escape(value)}"' if value else ""


def _table(table: Table) -> str:
    align = table.align or "l" * len(table.header)
    right = [_attribute("class", "r" if a == "r" else "") for a in align]
    parts = ['<div class="table"><table>']
    if table.caption:
        parts.append(f"<caption>{escape(table.caption)}</caption>")
    parts.append("<thead><tr>" + "".join(
        f"<th{r}>{escape(h)}</th>" for h, r in zip(table.header, right, strict=True))
        + "</tr></thead><tbody>")
    classes = table.row_classes or [""] * len(table.rows)
    for row, kind in zip(table.rows, classes, strict=True):
        parts.append(f"<tr{_attribute('class', kind)}>" + "".join(
            f"<td{r}>{_cell(c)}</td>" for c, r in zip(row, right, strict=True)) + "</tr>")
    parts.append("</tbody></table></div>")
    return "".join(parts)


def _block(block: Block, prefix: str) -> str:
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Paragraph):
        return f"<p{_attribute('class', block.kind)}>{escape(block.text)}</p>"
    if isinstance(block, Facts):
        return '<dl class="facts">' + "".join(
            f"<dt>{escape(name)}</dt><dd>{escape(value)}</dd>" for name, value in block.items
        ) + "</dl>"
    if isinstance(block, Code):
        return f"<pre><code>{escape(block.text)}</code></pre>"
    assert isinstance(block, Plot)
    anchor = f"{prefix}plot-{block.key}"
    return (f'<figure class="plot" id="{escape(anchor)}"><figcaption><strong>'
            f"{escape(block.title)}.</strong> {escape(block.caption)}</figcaption>"
            f"{inline_svg(block.svg, anchor + '-', block.title)}</figure>")


def _section(section: Section, prefix: str) -> str:
    body = "\n".join(_block(block, prefix) for block in section.blocks)
    return (f'<section id="{escape(prefix + section.anchor)}"><h2>{escape(section.title)}'
            f"</h2>\n{body}\n</section>")


def article(document: Document, prefix: str = "") -> str:
    """One document as an <article>; `prefix` makes its ids unique in a page."""
    verdict = document.verdict
    numbers = "".join(f"<li>{escape(line)}</li>" for line in verdict.evidence)
    nav = " ".join(f'<a href="#{escape(prefix + s.anchor)}">{escape(s.title)}</a>'
                   for s in document.sections)
    return "\n".join([
        f'<article id="{escape(prefix or "report")}">',
        f"<header><h1>{escape(document.title)}</h1>",
        f'<p class="subtitle">{escape(document.subtitle)}</p>',
        f'<div class="verdict {escape(verdict.level)}" id="{escape(prefix)}verdict">'
        f"<p>{escape(verdict.headline)}</p><ul>"
        + "".join(f"<li>{escape(reason)}</li>" for reason in verdict.reasons) + "</ul>"
        + (f'<ul class="numbers">{numbers}</ul>' if numbers else "") + "</div>",
        f"<nav>{nav}</nav></header>",
        *(_section(section, prefix) for section in document.sections),
        "</article>"])


def render_html(documents: list[Document], prefixes: list[str] | None = None) -> str:
    """A page of one or more documents (an index and the reports it links to)."""
    prefixes = prefixes or [""] * len(documents)
    title = documents[0].title
    body = "\n".join(article(d, p) for d, p in zip(documents, prefixes, strict=True))
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{escape(title)}</title><style>{STYLE}</style></head>\n<body>\n"
            f"{body}\n</body></html>\n")
