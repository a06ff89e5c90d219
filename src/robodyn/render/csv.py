"""CSV output of a calculation: one row per joint, full precision, a unit per column.

The inputs it was computed for come first, as `# key: value` comment lines (pandas:
`read_csv(..., comment="#")`); the joints' own inputs (q, q̇, q̈ or τ) are columns.
"""

from __future__ import annotations

import csv
import io

from robodyn.render.layout import input_lines
from robodyn.results import Result

_STATE = ("q", "qd", "qdd", "tau")


def render_csv(result: Result) -> str:
    """Rows `joint, <column>…, <input>…, <column>_unit…, <input>_unit…`, SI, full precision."""
    buffer = io.StringIO()
    for line in input_lines(result.inputs) + [f"warning: {w}" for w in result.warnings]:
        buffer.write(f"# {line}\n")
    writer = csv.writer(buffer, lineterminator="\n")
    inputs = {key: result.inputs[key] for key in _STATE if key in result.inputs}
    units = result.inputs.get("units", {})
    columns = result.all_columns()
    keys = [c.key for c in result.columns] + [
        f"{g.key}_{c.key}" if g.nested else c.key for g in result.groups for c in g.columns
    ] + [f"input_{key}" for key in inputs]
    writer.writerow(["joint"] + keys + [f"{key}_unit" for key in keys])
    for row, name in enumerate(result.joints):
        values = [c.text[row] if c.text is not None else repr(float(c.values[row]))
                  for c in columns] + [repr(float(v[row])) for v in inputs.values()]
        unit_cells = [c.kinds[row].si for c in columns] + [units[key][row] for key in inputs]
        writer.writerow([name, *values, *unit_cells])
    return buffer.getvalue()
