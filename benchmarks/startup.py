"""One-off calculation start-up: `robodyn gravity` on panda against a bare Pinocchio script.

Fresh processes, interleaved, in this one invocation. The ratio is the median of the
per-round ratios (each round runs every command once, back to back, so a slow spell of
a shared machine affects both sides of a ratio alike); goal: within 1.15x. robodyn
keeps no cache, so a run on a file it has never seen (a new copy each time: what CI
always does) costs the same as any other; the script shows both. Both sides end as
Python programs do, with the interpreter's teardown (freeing Pinocchio's and numpy's
modules), which every Pinocchio program pays alike.

    python benchmarks/startup.py [--repeats 21] [--baseline OTHER/src]

--instructions counts instead the instructions each command executes, once, under
valgrind's cachegrind (~15 s a command), every side on one BLAS thread: a figure a busy
or uneven machine does not move.

--baseline adds a row for another version of robodyn (its src folder: `git archive REV
src | tar -x -C /tmp/old`, then /tmp/old/src) and one for this one started the same way,
in the same rounds: a change's effect, before against after.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from _common import corpus_dir, installed_environment, interleaved, median, robodyn_executable

Q = "0 -0.785 0 -2.356 0 1.571 0.785 0.02"
BARE = """
import sys
import numpy as np
import pinocchio as pin
model = pin.buildModelFromUrdf(sys.argv[1])
data = model.createData()
q = np.array([float(v) for v in sys.argv[2].split()])
print(pin.computeGeneralizedGravity(model, data, q))
"""


# The bare script as robodyn runs it: BLAS on one thread, and the two libraries every run
# of robodyn imports (its command line, its hardened XML parser).
FLOOR = "import os; os.environ['OPENBLAS_NUM_THREADS'] = '1'; import click, lxml.etree\n"

# What a gravity run leaves behind: robodyn's dataclasses (issue 20 asks for frozen
# dataclasses as its records and options), as (name, decorator arguments, fields).
RECORDS = """
import contextlib, dataclasses, json, os, sys
sys.argv = ['robodyn', 'gravity', *sys.argv[1:]]
from robodyn.cli import main
with open(os.devnull, 'w') as sink, contextlib.redirect_stdout(sink):
    try:
        main()
    except SystemExit:
        pass
found = []
for name, module in sorted(sys.modules.items()):
    if not name.startswith('robodyn'):
        continue
    for value in vars(module).values():
        if (isinstance(value, type) and value.__module__ == name
                and dataclasses.is_dataclass(value)):
            p = value.__dataclass_params__
            found.append([value.__qualname__,
                          {k: getattr(p, k) for k in ('init', 'repr', 'eq', 'order',
                                                      'unsafe_hash', 'frozen')},
                          [[f.name, f.default is not dataclasses.MISSING
                            or f.default_factory is not dataclasses.MISSING,
                            f.init, f.repr, f.compare] for f in dataclasses.fields(value)]])
print(json.dumps(found))
"""


def records_floor(urdf: str) -> tuple[str, int]:
    """The floor program plus look-alikes of the dataclasses a `robodyn gravity` run
    creates (same names, decorator arguments and fields, each with or without a default):
    what those records cost any program before it does anything, and how many there are."""
    found = json.loads(subprocess.run(
        [sys.executable, "-c", RECORDS, urdf, "--q", Q], check=True, capture_output=True,
        text=True).stdout)
    lines = ["from dataclasses import dataclass, field"]
    for name, params, fields in found:
        arguments = ", ".join(f"{k}={v}" for k, v in params.items())
        lines += [f"@dataclass({arguments})", f"class {name}:", "    'A record.'"]
        for field_name, default, init, show, compare in fields:
            given = "default=None, " if default else ""
            lines.append(f"    {field_name}: 'object' = field({given}init={init}, "
                         f"repr={show}, compare={compare})")
        if not fields:
            lines.append("    pass")
    return "\n".join(lines) + "\n", len(found)


def instructions(argv: list[str]) -> int:
    """The instructions a command executes (all its threads), counted by cachegrind, with
    BLAS on one thread."""
    if shutil.which("valgrind") is None:
        sys.exit("--instructions needs valgrind")
    with tempfile.TemporaryDirectory() as scratch:
        done = subprocess.run(
            ["valgrind", "--tool=cachegrind", "--cache-sim=no",
             f"--cachegrind-out-file={scratch}/out", *argv], capture_output=True, text=True,
            env={**installed_environment(), "OPENBLAS_NUM_THREADS": "1"})
    found = re.search(r"I\s+refs:\s+([\d,]+)", done.stderr)
    if done.returncode not in (0, 1) or found is None:
        sys.exit(f"cachegrind failed on {' '.join(argv)}: {done.stderr[-300:]}")
    return int(found.group(1).replace(",", ""))


def started_from(src: str, urdf: str) -> list[str]:
    """`robodyn gravity` (table) of the robodyn in the folder `src`, as its console script
    would start it."""
    code = (f"import sys; sys.path.insert(0, {src!r}); sys.argv[0] = 'robodyn'\n"
            "from robodyn.cli import main\nmain()")
    return [sys.executable, "-c", code, "gravity", urdf, "--q", Q]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--baseline", metavar="SRC", help="another robodyn's src folder")
    parser.add_argument("--instructions", action="store_true",
                        help="count instructions under cachegrind instead of timing")
    args = parser.parse_args()
    urdf = str(corpus_dir() / "panda_description" / "urdf" / "panda.urdf")
    robodyn = robodyn_executable()
    folder = Path(tempfile.mkdtemp(prefix="robodyn-bench-"))
    fresh = folder / "fresh.urdf"
    shutil.copy(urdf, fresh)
    # panda's finger mimic: the bare script takes the first 8 values of the 9 joints
    bare_q = "0 -0.785 0 -2.356 0 1.571 0.785 0.02 0.02"
    records, count = records_floor(urdf)
    commands = {
        "bare": [sys.executable, "-c", BARE, urdf, bare_q],
        "floor": [sys.executable, "-c", FLOOR + BARE, urdf, bare_q],
        "records": [sys.executable, "-c", FLOOR + records + BARE, urdf, bare_q],
        "table": [robodyn, "gravity", urdf, "--q", Q],
        "json": [robodyn, "gravity", urdf, "--q", Q, "--format", "json"],
        "fresh": [robodyn, "gravity", str(fresh), "--q", Q],
    }
    rows = [("floor", "bare + click, lxml, 1 thread"),
            ("records", f"floor + {count} records' classes"), ("table", "robodyn gravity (table)"),
            ("json", "robodyn gravity (json)"), ("fresh", "robodyn, a file never seen")]
    if args.baseline:
        here = str(Path(__file__).resolve().parents[1] / "src")
        commands["before"] = started_from(args.baseline, urdf)
        commands["after"] = started_from(here, urdf)
        rows += [("before", "baseline (--baseline), table"), ("after", "this tree, the same way")]
    if args.instructions:
        counted = {name: instructions(argv) for name, argv in commands.items()}
        shutil.rmtree(folder, ignore_errors=True)
        print(f"bare Pinocchio script, 1 thread {counted['bare'] / 1e6:8.1f} M instructions")
        for name, title in rows:
            print(f"{title:30s}  {counted[name] / 1e6:8.1f} M instructions   ratio "
                  f"{counted[name] / counted['bare']:.3f}x")
        return
    runs = interleaved(commands, args.repeats)
    shutil.rmtree(folder, ignore_errors=True)
    bare = [t for t, _ in runs["bare"]]
    print(f"bare Pinocchio script          median {median(bare) * 1e3:7.1f} ms   "
          f"fastest {min(bare) * 1e3:7.1f} ms")
    for name, title in rows:
        ours = [t for t, _ in runs[name]]
        paired = median([o / b for o, b in zip(ours, bare, strict=True)])
        print(f"{title:30s} median {median(ours) * 1e3:7.1f} ms   fastest "
              f"{min(ours) * 1e3:7.1f} ms   ratio {paired:.2f}x (medians "
              f"{median(ours) / median(bare):.2f}x, fastest {min(ours) / min(bare):.2f}x)")


if __name__ == "__main__":
    main()
