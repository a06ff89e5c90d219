"""robodyn report, and check --format html|md: files, exit codes, determinism."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import ROOT

BAD = str(ROOT / "tests" / "data" / "bad_arm.urdf")
SWING = str(ROOT / "tests" / "data" / "swing.csv")


def run(*args: str):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def test_report_writes_a_page_and_says_its_verdict():
    """report -o FILE.html: the page, exit 0, one line on stderr with the verdict."""
    result = run("report", "ir6", "--payload", "5 kg", "-o", "ir6.html")
    assert result.exit_code == 0, result.output
    assert result.stdout == "" and "ir6.html: PASS: 0 errors, 0 warnings, 2 info" in \
        result.stderr
    html = Path("ir6.html").read_text()
    assert "robodyn report ir6 --output ir6.html --payload &#x27;5 kg&#x27;" in html
    assert 'class="verdict pass"' in html and "P003 payload-capacity" in html


def test_fail_on_sets_the_exit_code_of_a_report():
    """A report exits 0 by default, 1 with --fail-on error on a defective robot."""
    assert run("report", BAD, "-o", "bad.md").exit_code == 0
    assert run("report", BAD, "-o", "bad.md", "--fail-on", "error").exit_code == 1
    assert Path("bad-plots", "energy.svg").is_file() is False  # I003: not simulated
    assert Path("bad-plots", "spectrum.svg").is_file()


def test_trajectory_adds_its_section_and_plots():
    """--trajectory: the summary table and τ(t), q̇(t), power plots."""
    result = run("report", "pendulum", "--trajectory", SWING, "-o", "pendulum.md")
    assert result.exit_code == 0, result.output
    text = Path("pendulum.md").read_text()
    assert "## Trajectory: torque, speed and power against the limits" in text
    for key in ("tau", "qd", "power"):
        assert f"(pendulum-plots/trajectory-{key}.svg)" in text


@pytest.mark.fresh_plots
def test_same_inputs_same_bytes_and_a_timestamp_only_when_asked():
    """Two runs give identical files; --timestamp adds when it was made."""
    run("report", "scara", "-o", "a.html")
    first = Path("a.html").read_bytes()
    run("report", "scara", "-o", "a.html")
    assert Path("a.html").read_bytes() == first and b"<dt>made</dt>" not in first
    run("report", "scara", "-o", "a.html", "--timestamp")
    assert b"<dt>made</dt>" in Path("a.html").read_bytes()


@pytest.mark.parametrize("args, code, fragment", [
    (["report", "ir6"], 2, "Missing option '--output'"),
    (["report", "ir6", "-o", "ir6.pdf"], 2, "a report is FILE.html or FILE.md"),
    (["report", "ir6", "-o", "ir6.json"], 2, "writes html, md, not json"),
    (["report", "no_such_robot", "-o", "x.html"], 3, "no_such_robot"),
    (["report", "missing.urdf", "-o", "x.html"], 3, "missing.urdf: cannot open the URDF"),
    (["report", "ir6", "--payload-frame", "tool0", "-o", "x.html"], 2, "need --payload MASS"),
    (["report", "ir6", "--payload", "1 kg", "--payload-frame", "nowhere", "-o", "x.html"], 3,
     "nowhere"),
    (["report", "pendulum", "--trajectory", "missing.csv", "-o", "x.html"], 3, "missing.csv"),
])
def test_report_usage_and_input_errors(args, code, fragment):
    """Bad options exit 2, bad inputs 3 (one line), and no report is written."""
    result = run(*args)
    assert result.exit_code == code and fragment in result.stderr, result.output
    assert not list(Path.cwd().glob("x.*"))


def test_a_file_that_does_not_parse_is_reported(tmp_path):
    """A URDF that opens but is not XML: a report whose verdict is its S002 error."""
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='r'><link name='a'>")
    result = run("report", str(path), "-o", "broken.md", "--fail-on", "error")
    assert result.exit_code == 1
    text = Path("broken.md").read_text()
    assert "> **ERRORS: 1 error" in text and "S002 malformed-xml" in text
    assert "Not run: no model could be built" in text


def test_several_end_effectors_need_the_payload_frame(tmp_path):
    """A two-armed robot with --payload and no frame: exit 3 naming the end effectors."""
    text = (ROOT / "robots" / "two_link_arm.urdf").read_text()
    second = ('<link name="arm_b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" '
              'ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><joint name="b" '
              'type="revolute"><parent link="base"/><child link="arm_b"/><axis xyz="0 0 1"/>'
              '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint></robot>')
    path = tmp_path / "two_arms.urdf"
    path.write_text(text.replace("</robot>", second))
    result = run("report", str(path), "--payload", "1 kg", "-o", "x.html")
    assert result.exit_code == 3 and "end effectors" in result.stderr
    assert run("report", str(path), "--payload", "1 kg", "--payload-frame", "tip", "-o",
               "x.html").exit_code == 0


def test_check_html_for_several_robots_links_one_page_each(tmp_path):
    """check -o out/index.html over two robots: the index links two pages beside it."""
    out = tmp_path / "out"
    out.mkdir()
    result = run("check", "ir6", BAD, "-o", str(out / "index.html"))
    assert result.exit_code == 1
    assert sorted(p.name for p in out.iterdir()) == ["bad_arm.html", "index.html", "ir6.html"]
    index = (out / "index.html").read_text()
    assert 'href="ir6.html"' in index and 'href="bad_arm.html"' in index
    assert "ERRORS: 2 files, 1 error, 1 warning, 0 info" in index


def test_check_md_on_stdout_has_every_robot_without_plots():
    """check --format md to stdout: the index, then each robot's report, no images."""
    result = run("check", "ir6", BAD, "--format", "md")
    assert result.exit_code == 1
    text = result.stdout
    assert text.startswith("# robodyn check") and "## robodyn report: bad\\_arm" not in text
    assert "## robodyn report: bad_arm" in text and "## robodyn report: ir6" in text
    assert "![" not in text and "-o FILE.html or FILE.md" in text


def test_check_html_on_stdout_is_one_page_with_every_robot():
    """check --format html to stdout: one page, the index linking each robot's article."""
    result = run("check", "ir6", "scara", "--format", "html")
    assert result.exit_code == 0
    html = result.stdout
    assert html.count("<article") == 3 and 'href="#robot1"' in html
    assert 'id="robot2-plot-energy"' in html and html.count("<!DOCTYPE html>") == 1


def test_rotors_show_per_joint_and_enter_the_trajectory(tmp_path):
    """--rotors: the armature column has the reflected inertia J·G² = 0.5, and the
    trajectory's peak torque is the one computed with that rotor (not without it)."""
    import robodyn

    rotors = tmp_path / "rotors.toml"
    rotors.write_text("[pivot]\nrotor_inertia = 5e-5\ngear_ratio = 100\n")
    assert run("report", "pendulum", "--trajectory", SWING, "--rotors", str(rotors), "-o",
               "with.md").exit_code == 0
    text = Path("with.md").read_text()
    joint = next(line for line in text.splitlines() if line.startswith("| pivot | revolute"))
    assert joint.split(" | ")[9] == "0.5"
    summary = next(line for line in text.splitlines()
                   if line.startswith("| pivot |") and line.count("|") == 10)
    shown = float(summary.split(" | ")[1])
    loaded = robodyn.load("pendulum", rotors=str(rotors)).inverse_trajectory(SWING)
    bare = robodyn.load("pendulum").inverse_trajectory(SWING)
    assert shown == pytest.approx(loaded["peak_tau"][0], rel=1e-5)
    assert abs(shown - bare["peak_tau"][0]) > 0.1


def test_a_floating_base_check_as_report():
    """check --base floating --contact … -o FILE.md: the report has D012 and D013, says
    the base is floating, and nothing is welded."""
    feet = [arg for foot in ("FL_foot", "FR_foot", "HL_foot", "HR_foot")
            for arg in ("--contact", foot)]
    result = run("check", str(ROOT / "robots" / "quadruped.urdf"), "--base", "floating",
                 *feet, "-o", "quadruped.md")
    assert result.exit_code == 0, result.output
    text = Path("quadruped.md").read_text()
    assert "D012 floating-base" in text and "D013 stance-balance" in text
    assert "- **base**: floating" in text and "(13 moving, 0 welded to the world)" in text


def test_a_xacro_robot_is_reported_at_its_source_lines():
    """A .urdf.xacro with a planted defect: its finding points at the included file and
    line, and the report records the xacro arguments."""
    mesharm = ROOT / "tests" / "data" / "mesharm_description" / "urdf" / "mesharm.urdf.xacro"
    result = run("report", str(mesharm), "--xacro-arg", "defect:=com_off", "-o", "arm.md")
    assert result.exit_code == 0, result.output
    text = Path("arm.md").read_text()
    assert "parts.xacro:" in text and "- **xacro arguments**: defect:=com\\_off" not in text
    assert "- **xacro arguments**: defect:=com_off" in text
    assert "--xacro-arg defect:=com_off" in text


FEET = ("FL_foot", "FR_foot", "HL_foot", "HR_foot")


def test_report_judges_a_legged_robot_standing_and_its_run_on_its_feet(tmp_path):
    """report --base floating --contact …: the whole body and the stance are judged
    (D012, D013: the feet carry the weight), and a run's rows are balanced by the feet."""
    contacts = [arg for foot in FEET for arg in ("--contact", foot)]
    stance = "FL_knee=-1.2, FR_knee=-1.2, HL_knee=-1.2, HR_knee=-1.2"
    run_file = tmp_path / "stand.csv"
    simulated = run("simulate", "quadruped", "--base", "floating", "--base-pose",
                    "0 0 350 mm 0 0 0", "--q0", stance, *contacts, "--controller", "gravity",
                    "--duration", "0.05", "--no-friction", "-o", str(run_file))
    assert simulated.exit_code == 0, simulated.output
    page = tmp_path / "quadruped.md"
    result = run("report", "quadruped", "--base", "floating", *contacts, "--trajectory",
                 str(run_file), "--no-friction", "-o", str(page))
    assert result.exit_code == 0, result.output
    text = page.read_text()
    assert "D012 floating-base" in text and "D013 stance-balance" in text
    assert "the stance is held" in text
    assert "**contacts**: FL_foot, FR_foot, HL_foot, HR_foot" in text
    fixed = run("report", "quadruped", "--contact", "FL_foot", "-o", str(tmp_path / "f.md"))
    assert fixed.exit_code == 3 and "--base floating" in fixed.output


def test_report_reads_a_rosbag2_folder(tmp_path):
    """report --trajectory takes what inverse --trajectory takes: a rosbag2 folder too,
    and plots its efforts against the model."""
    import numpy as np

    from bag_support import write_joint_state_bag

    t = np.arange(0, 1, 0.01)
    q = 0.5 * np.sin(2 * t)
    folder = write_joint_state_bag(tmp_path / "run", "sqlite3", t, ["pivot"], q[:, None],
                                   effort=(3.0 * np.sin(t))[:, None])
    assert folder.is_dir()
    page = tmp_path / "p.md"
    result = run("report", "pendulum", "--trajectory", str(folder), "-o", str(page))
    assert result.exit_code == 0, result.output
    text = page.read_text()
    assert "Recorded run: measured torque against the model" in text
    assert (tmp_path / "p-plots" / "trajectory-measured.svg").exists()


def test_check_pages_never_replace_a_file_robodyn_did_not_write(tmp_path):
    """check -o DIR/index.html writes a page per robot beside the index: over its own
    pages again, but never over someone else's file of that name (the two quickest
    robots to report: what is tested is the writing)."""
    index = tmp_path / "index.html"
    robots = ("pendulum", "two_link_arm")
    assert run("check", *robots, "-o", str(index)).exit_code == 0
    first = (tmp_path / "pendulum.html").read_bytes()
    assert run("check", *robots, "-o", str(index)).exit_code == 0  # its own: fine
    assert (tmp_path / "pendulum.html").read_bytes() == first
    mine = tmp_path / "two_link_arm.html"
    mine.write_text("<html>my notes</html>")
    result = run("check", *robots, "-o", str(index))
    assert result.exit_code == 3
    assert "two_link_arm.html exists and is not a robodyn report" in result.stderr
    assert mine.read_text() == "<html>my notes</html>"


def test_a_page_over_someone_elses_file_is_refused_before_any_robot_is_checked(
        tmp_path, monkeypatch):
    """The refusal comes before the diagnostics run (it took a whole check before)."""
    import robodyn.cli.check as check_command

    def never(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise AssertionError("the robots were checked before the refusal")

    monkeypatch.setattr(check_command, "check_paths", never)
    (tmp_path / "two_link_arm.html").write_text("<html>my notes</html>")
    result = run("check", "pendulum", "two_link_arm", "-o", str(tmp_path / "index.html"))
    assert result.exit_code == 3
    assert "two_link_arm.html exists and is not a robodyn report" in result.stderr
    assert (tmp_path / "two_link_arm.html").read_text() == "<html>my notes</html>"
    assert not (tmp_path / "index.html").exists()


def test_a_report_never_prints_nan(tmp_path):
    """romeo_laas_small's M is singular, so ABA's zero-gravity acceleration is not finite:
    the report says so instead of printing nan."""
    import re

    from support import corpus_urdf

    page = tmp_path / "r.md"
    path = corpus_urdf("romeo_description/urdf/romeo_laas_small.urdf")
    run("report", str(path), "-o", str(page))
    text = page.read_text()
    assert "— (not finite)" in text
    assert not re.search(r"\bnan\b", text, re.I)


def test_a_bag_of_two_joint_state_topics_is_reported_by_topic(tmp_path):
    """A bag with a second JointState topic: without --topic the error's hint names
    --topic, which report takes; with it (and --time-source receive for stamps that
    jump back) the page has the run's section and records the topic."""
    from bag_support import Message, write_messages

    t = np.arange(100) * 0.01
    messages = []
    for k, s in enumerate(t):
        stamp = 1_700_000_000_000_000_000 + round(s * 1e9)
        jumped = stamp - (5_000_000_000 if k >= 50 else 0)  # a clock reset halfway
        messages += [Message(stamp + 1000, jumped, ["pivot"], [0.8 * np.sin(2 * s)]),
                     Message(stamp + 2000, jumped, ["pivot"], [0.1], topic="/other")]
    bag = str(write_messages(tmp_path / "two.mcap", "mcap-file", messages))
    out = str(tmp_path / "p.md")
    result = run("report", "pendulum", "--trajectory", bag, "-o", out)
    assert result.exit_code == 3 and "2 JointState topics" in result.output
    assert "--topic" in result.output and not Path(out).exists()
    result = run("report", "pendulum", "--trajectory", bag, "--topic", "/joint_states",
                 "-o", out)
    assert result.exit_code == 3 and "--time-source receive" in result.output
    result = run("report", "pendulum", "--trajectory", bag, "--topic", "/joint_states",
                 "--time-source", "receive", "-o", out)
    assert result.exit_code == 0, result.output
    text = Path(out).read_text()
    assert "## Trajectory: torque, speed and power against the limits" in text
    assert "/joint_states" in text and "receive" in text
