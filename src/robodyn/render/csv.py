"""CSV output of a calculation: one row per joint, full precision, a unit per column."""

from __future__ import annotations

import csv
import io

from robodyn.results import Result


def render_csv(result: Result) -> str:
    """Rows `joint, <column>…, <column>_unit…`; values are SI with full precision."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["joint"] + [c.key for c in result.columns]
                    + [f"{c.key}_unit" for c in result.columns])
    for row, name in enumerate(result.joints):
        writer.writerow([name] + [repr(float(c.values[row])) for c in result.columns]
                        + [c.kinds[row].si for c in result.columns])
    return buffer.getvalue()
