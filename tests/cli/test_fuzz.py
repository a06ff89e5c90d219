"""Fuzzing the whole command line: mutated URDFs and random arguments.

Hypothesis mutates the sample robots' XML (elements dropped, duplicated and invented,
attributes emptied or given hostile values, references broken, joints retyped) and runs
`check`, `gravity` and `inverse` on each mutant; it also composes random command lines.
Every run must keep the contract: an allowed exit code, at most one `Error:` line and
never a traceback on exit 3, finite JSON on exit 0, no hang, and no file touched but the
output. ROBODYN_FUZZ_EXAMPLES scales the number of examples (CI runs the default, fixed
examples); ROBODYN_FUZZ_RANDOM=1 draws new ones each run, for hunting locally.
"""

from __future__ import annotations

import json
import math
import os
import signal
from contextlib import contextmanager
from pathlib import Path

from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robodyn.cli import cli

from support import sample

SCALE = int(os.environ.get("ROBODYN_FUZZ_EXAMPLES", "1"))
ROBOTS = {name: sample(name).read_text() for name in ("pendulum", "two_link_arm", "ir6",
                                                       "scara")}
HOSTILE = ["", " ", "abc", "nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "0", "-0", "-1",
           "1 2", "1 2 3 4", "0 0 0", "1e12", "1e13", "NaN NaN NaN", "1_0", "0x10", "١",
           "\u202e1", "1 ", " 1", "a" * 5000, "${x}", "&amp;", "1e-300 1e300 0",
           "package://x/y.stl", "../../../etc/passwd", "revolute", "fixed", "floating",
           "continuous", "prismatic", "planar", "base_link", "tool0", "pivot"]
TAGS = ["link", "joint", "inertial", "mass", "inertia", "origin", "axis", "limit", "mimic",
        "dynamics", "visual", "collision", "geometry", "box", "mesh", "parent", "child",
        "material", "safety_controller", "calibration", "transmission", "gazebo"]
ATTRIBUTES = ["name", "type", "link", "value", "xyz", "rpy", "ixx", "ixy", "iyy", "izz",
              "lower", "upper", "effort", "velocity", "joint", "multiplier", "offset",
              "damping", "friction", "size", "filename", "scale", "radius", "length"]
SETTINGS = settings(max_examples=300 * SCALE, deadline=None,
                    derandomize="ROBODYN_FUZZ_RANDOM" not in os.environ,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture,
                                           HealthCheck.data_too_large])


@contextmanager
def hang_guard(seconds: int = 60):
    """Fail (rather than hang) when a run takes longer than any input justifies."""
    def alarm(signum, frame):  # type: ignore[no-untyped-def]
        raise AssertionError(f"a run took more than {seconds} s: a hang")
    previous = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _finite(value) -> bool:
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    return not isinstance(value, float) or math.isfinite(value)


def _files(folder: Path) -> dict[str, tuple[int, int]]:
    return {p.name: (p.stat().st_size, p.stat().st_mtime_ns) for p in folder.iterdir()}


def assert_contract(result, allowed: set[int], output: Path | None = None) -> None:
    """The exit-code contract, one-line errors, finite JSON."""
    assert result.exit_code in allowed, (result.exit_code, result.stderr[-800:])
    assert "Traceback" not in result.stderr and "Internal error" not in result.stderr
    if result.exit_code == 3:
        errors = [line for line in result.stderr.splitlines() if line.startswith("Error: ")]
        assert len(errors) == 1, result.stderr
        assert all(line.startswith(("warning: ", "Error: "))
                   for line in result.stderr.splitlines() if line), result.stderr
        assert output is None or not output.exists()
    if result.exit_code == 0 and output is not None and output.suffix == ".json":
        assert _finite(json.loads(output.read_text()))


@st.composite
def mutant(draw) -> str:
    """A sample robot's URDF with one to four random structural mutations."""
    from lxml import etree

    root = etree.fromstring(ROBOTS[draw(st.sampled_from(sorted(ROBOTS)))].encode())
    for _ in range(draw(st.integers(1, 4))):
        elements = list(root.iter())
        element = elements[draw(st.integers(0, len(elements) - 1))]
        action = draw(st.sampled_from(["drop", "duplicate", "attribute", "remove_attribute",
                                       "insert", "retag"]))
        parent = element.getparent()
        if action == "drop" and parent is not None:
            parent.remove(element)
        elif action == "duplicate" and parent is not None:
            parent.append(etree.fromstring(etree.tostring(element)))
        elif action == "attribute":
            element.set(draw(st.sampled_from(ATTRIBUTES)),
                        draw(st.sampled_from(HOSTILE) | st.text(max_size=12).filter(
                            lambda t: all(ord(c) >= 32 and ord(c) not in (0xFFFE, 0xFFFF)
                                          and not 0xD800 <= ord(c) <= 0xDFFF for c in t))))
        elif action == "remove_attribute" and element.attrib:
            del element.attrib[draw(st.sampled_from(sorted(element.attrib)))]
        elif action == "insert":
            child = etree.SubElement(element, draw(st.sampled_from(TAGS)))
            child.set(draw(st.sampled_from(ATTRIBUTES)), draw(st.sampled_from(HOSTILE)))
        elif action == "retag" and parent is not None:
            element.tag = draw(st.sampled_from(TAGS))
    return etree.tostring(root, encoding="unicode")


def _a_joint(text: str) -> str:
    """A `--q` naming one joint of the mutant, if it still has one."""
    from lxml import etree

    for joint in etree.fromstring(text.encode()).iterfind("joint"):
        if joint.get("type") in ("revolute", "continuous", "prismatic") and joint.get("name"):
            return f"{joint.get('name')}=0.1"
    return "0"


@SETTINGS
@given(text=mutant())
def test_mutated_urdfs_keep_the_contract(tmp_path_factory, text):
    """check, gravity and inverse on a mutant: allowed exit codes, one-line errors, no hang."""
    folder = tmp_path_factory.mktemp("mutant")
    urdf = folder / "robot.urdf"
    urdf.write_text(text)
    q = _a_joint(text)
    runs = [
        (["check", str(urdf), "--samples", "2", "--duration", "0.02", "--format", "json"],
         {0, 1}),
        (["gravity", str(urdf), "--q", q, "--format", "json"], {0, 3}),
        (["inverse", str(urdf), "--q", q, "--qd", q, "--terms", "--format", "json"], {0, 3}),
    ]
    for args, allowed in runs:
        before = _files(folder)
        output = folder / "out.json"
        with hang_guard():
            result = CliRunner().invoke(cli, [*args, "-o", str(output)])
        assert_contract(result, allowed | {3}, output)
        after = _files(folder)
        after.pop("out.json", None)
        assert after == before  # the input untouched, nothing else written
        output.unlink(missing_ok=True)


COMMANDS = ["inverse", "forward", "gravity", "wrench", "joints", "check"]
OPTIONS = ["--q", "--qd", "--qdd", "--tau", "--gravity", "--payload", "--payload-frame",
           "--payload-com", "--payload-inertia", "--frame", "--force", "--moment",
           "--reference", "--format", "--terms", "--matrices", "--no-friction", "--samples",
           "--seed", "--dt", "--duration", "--integrator", "--select", "--ignore",
           "--fail-on", "--lock", "--mass-matrix", "--bias", "--gravity-torque"]
TYPED = ["30 deg", "0, -90 deg, 90 deg, 0, 0, 0", "1 kg", "-5 kg", "0 0 -9.81", "0 0 1e308",
         "elbow=1", "wrist_9=1", "1 1 1 1 1 1", "json", "csv", "md", "table", "world", "local",
         "4 1; 1 2", "1 2; 3", "-1", "2", "100000000", "rk4", "leapfrog", "inertia", "X999",
         "error", "pi/0", "3 N m", "5 lbf", "2 parsecs", "[0, 1]", "q=", "=1"]
VALUES = st.sampled_from([*HOSTILE, *TYPED])
FLAGS = {"--terms", "--matrices", "--no-friction"}


@SETTINGS
@given(command=st.sampled_from(COMMANDS),
       robot=st.sampled_from(["ir6", "pendulum", "scara", "two_link_arm", "nonexistent",
                              "robots", ""]),
       options=st.lists(st.tuples(st.sampled_from(OPTIONS), VALUES), max_size=6))
def test_random_command_lines_keep_the_contract(tmp_path_factory, command, robot, options):
    """Any combination of options and values: exit 0–3, one-line errors, nothing left over."""
    folder = tmp_path_factory.mktemp("argv")
    argv = [command, robot]
    for option, value in options:
        argv += [option] if option in FLAGS else [option, value]
    output = folder / "out.json"
    with hang_guard():
        result = CliRunner().invoke(cli, [*argv, "-o", str(output)])
    assert_contract(result, {0, 1, 2, 3}, output)
    assert {p.name for p in folder.iterdir()} <= {"out.json"}
