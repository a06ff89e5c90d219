"""Reporting: `robodyn report` of a 7-DoF arm (panda) against check plus matplotlib.

The baseline is one process that runs robodyn's check with the same diagnostics (the
evidence a report shows: `collect=True`) and then draws the same three figures with
matplotlib directly (the mass matrix's spectrum over the sampled poses, the energy of
the drift run, each joint's holding torque over its range: constrained layout, SVG with
glyphs as paths, as the report draws them) into one HTML page. Both are fresh processes,
interleaved in this one invocation; goal: ≤ 2× the baseline, and ≤ 2 s on an idle
machine. Each process's CPU time (user + system, from `wait4`) is printed beside its
wall time: on a shared machine the CPU time is the steadier figure. `--against SRC`
also times robodyn from another source tree (e.g. an export of main's `src`), in the
same interleaving, for before/after figures.

    python benchmarks/report.py [--repeats 3] [--robot panda_description/urdf/panda.urdf]
                                [--against /tmp/main/src]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import corpus_dir, installed_environment, median, robodyn_executable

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


def timed(argv: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall-clock and CPU seconds (user + system) of one run, which must succeed."""
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               env=env)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) not in (0, 1):
        sys.exit(f"benchmark command failed: {' '.join(argv)}")
    return elapsed, usage.ru_utime + usage.ru_stime


def interleaved(commands: dict[str, tuple[list[str], dict[str, str]]],
                repeats: int) -> dict[str, list[tuple[float, float]]]:
    """(wall, CPU) of each command run `repeats` times, interleaved, after one
    unrecorded run of each (bytecode caches, page cache)."""
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for argv, env in commands.values():
        timed(argv, env)
    for _ in range(repeats):
        for name, (argv, env) in commands.items():
            runs[name].append(timed(argv, env))
    return runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--robot", default="panda_description/urdf/panda.urdf",
                        help="a URDF under example-robot-data's robots/")
    parser.add_argument("--against", metavar="SRC",
                        help="also time robodyn imported from this source folder")
    args = parser.parse_args()
    urdf = corpus_dir() / args.robot
    print(f"load: {os.getloadavg()[0]:.1f} (1-minute average, {os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder, "by_hand.py")
        script.write_text(SCRIPT)
        env = installed_environment()
        report = [robodyn_executable(), "report", str(urdf), "-o",
                  str(Path(folder, "report.html"))]
        commands = {
            "robodyn": (report, env),
            "by hand": ([sys.executable, str(script), str(urdf), str(Path(folder, "hand.html"))],
                        env),
        }
        if args.against:
            commands["against"] = (report, {**env, "PYTHONPATH": args.against})
        runs = interleaved(commands, args.repeats)
    wall = {name: median([r[0] for r in rows]) for name, rows in runs.items()}
    cpu = {name: median([r[1] for r in rows]) for name, rows in runs.items()}
    print(f"report {urdf.stem}: robodyn {wall['robodyn']:.2f} s (CPU {cpu['robodyn']:.2f} s), "
          f"check + matplotlib by hand {wall['by hand']:.2f} s (CPU {cpu['by hand']:.2f} s), "
          f"ratio {wall['robodyn'] / wall['by hand']:.2f}x, CPU "
          f"{cpu['robodyn'] / cpu['by hand']:.2f}x (goal <= 2x; <= 2 s idle)")
    if args.against:
        print(f"robodyn from {args.against}: {wall['against']:.2f} s (CPU "
              f"{cpu['against']:.2f} s); this one / that one: wall "
              f"{wall['robodyn'] / wall['against']:.2f}x, CPU "
              f"{cpu['robodyn'] / cpu['against']:.2f}x")
    print(f"load after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
