"""Reporting: `robodyn report` of a 7-DoF arm (panda) against check plus matplotlib.

The baseline is one process that runs robodyn's check with the same diagnostics (the
evidence a report shows: `collect=True`) and then draws the same three figures with
matplotlib directly (the mass matrix's spectrum over the sampled poses, the energy of
the drift run, each joint's holding torque over its range: constrained layout, SVG with
glyphs as paths, as the report draws them) into one HTML page. Both are fresh processes,
interleaved in this one invocation; goal: ≤ 2× the baseline, and ≤ 2 s on an idle
machine.

    python benchmarks/report.py [--repeats 3] [--robot panda_description/urdf/panda.urdf]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from _common import corpus_dir, interleaved, median, robodyn_executable

SCRIPT = """
import io
import sys
import numpy as np
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
import matplotlib
from matplotlib.figure import Figure

path, out = sys.argv[1], sys.argv[2]
evidence = check_file_result(path, CheckOptions(collect=True)).evidence
style = {"svg.fonttype": "path", "svg.hashsalt": "x", "font.size": 8.0, "figure.dpi": 72.0}
pages = []
with matplotlib.rc_context(style):
    spectrum = evidence["spectrum"]
    fig = Figure(figsize=(7, 2.6), layout="constrained")
    ax = fig.add_subplot()
    x = np.arange(1, len(spectrum) + 1)
    for column in spectrum.T:
        ax.scatter(x, column, s=9)
    ax.plot(x, spectrum[:, 0]); ax.plot(x, spectrum[:, -1]); ax.plot(x, spectrum[:, -1] / 1e6)
    ax.set_yscale("log"); ax.set(xlabel="pose", ylabel="eigenvalues", title="spectrum")
    ax.legend(["smallest", "largest", "limit"])
    pages.append(fig)
    run = evidence["simulation"]
    total = run.kinetic + run.potential
    fig = Figure(figsize=(7, 2.6), layout="constrained")
    left, right = fig.subplots(1, 2)
    left.plot(run.time, total); left.plot(run.time, run.kinetic); left.plot(run.time, run.potential)
    left.legend(["total", "kinetic", "potential"])
    right.semilogy(run.time, np.maximum(np.abs(total - total[0]) / run.peak_kinetic, 1e-16))
    right.axhline(1e-4, linestyle="--")
    pages.append(fig)
    holding = evidence["holding"]
    names, (low, high) = holding["names"], holding["bare"]
    rows = -(-len(names) // 3)
    fig = Figure(figsize=(7.1, 1.75 * rows + 0.5), layout="constrained")
    grid = fig.add_gridspec(rows, 3)
    for j, name in enumerate(names):
        ax = fig.add_subplot(grid[j // 3, j % 3])
        position = holding["positions"][j] * 180 / np.pi
        ax.fill_between(position, low[j], high[j], alpha=0.25, linewidth=0)
        ax.plot(position, low[j]); ax.plot(position, high[j])
        effort = holding["effort"][j]
        ax.axhline(effort, linestyle="--"); ax.axhline(-effort, linestyle="--")
        ax.set_title(name, loc="left"); ax.set_xlabel("position [deg]")
        ax.set_ylabel("torque [N·m]")
    fig.legend(["holding torque", "effort limit"], loc="outside lower center")
    pages.append(fig)
    svgs = []
    for fig in pages:
        buffer = io.StringIO()
        fig.savefig(buffer, format="svg", metadata={"Date": None})
        svgs.append(buffer.getvalue())
with open(out, "w") as file:
    file.write("<html><body>" + "".join(svgs) + "</body></html>")
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--robot", default="panda_description/urdf/panda.urdf",
                        help="a URDF under example-robot-data's robots/")
    args = parser.parse_args()
    urdf = corpus_dir() / args.robot
    print(f"load: {os.getloadavg()[0]:.1f} (1-minute average, {os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder, "by_hand.py")
        script.write_text(SCRIPT)
        commands = {
            "robodyn": [robodyn_executable(), "report", str(urdf), "-o",
                        str(Path(folder, "report.html"))],
            "by hand": [sys.executable, str(script), str(urdf), str(Path(folder, "hand.html"))],
        }
        runs = interleaved(commands, args.repeats)
    mine = median([r[0] for r in runs["robodyn"]])
    hand = median([r[0] for r in runs["by hand"]])
    print(f"report {urdf.stem}: robodyn {mine:.2f} s, check + matplotlib by hand {hand:.2f} s, "
          f"ratio {mine / hand:.2f}x (goal <= 2x; <= 2 s idle)")
    print(f"load after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
