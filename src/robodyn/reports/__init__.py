"""Reports: a robot's findings, measured numbers, model and plots as HTML or Markdown.

`document` builds a `blocks.Document` from a `record.RobotReport`, one module per
section (`verdict`, `model`, `diagnostics`, `holding`, `trajectory`, `measured`,
`targets`); `html` and `markdown` write it; `pages` writes the files (a page, its
plots, an index).
"""

from robodyn.reports.pages import check_pages, format_of, write_report

__all__ = ["check_pages", "format_of", "write_report"]
