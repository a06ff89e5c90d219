"""Hostile input: no code run, no data lost, no crash, no hang.

Each test is a class of attack found by fault injection: the caches that no longer
exist, outputs that would replace inputs or follow someone else's link, DTD defaults,
configuration planted above the repository, pipes and devices as inputs, escapes in
messages, signals.
"""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import ROOT, sample

POSE = "0, -90 deg, 90 deg, 0, 0, 0"
ROBODYN = [sys.executable, "-m", "robodyn"]


def invoke(*args: str):
    return CliRunner().invoke(cli, list(args))


def one_error(result) -> str:
    assert result.exit_code == 3, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), result.stderr
    return lines[0]


def tree(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file below a folder with its size and modification time."""
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file()}


# ------------------------------------------------------------------ no cache, no home

def test_no_cache_or_home_folder_is_ever_written(tmp_path):
    """A calculation, a pint unit and a check write nothing under HOME or XDG_CACHE_HOME."""
    home = tmp_path / "home"
    home.mkdir()
    env = {**os.environ, "HOME": str(home), "XDG_CACHE_HOME": str(home / ".cache"),
           "ROBODYN_CACHE_DIR": str(home / "robodyn")}
    for args in (["gravity", "ir6", "--q", POSE], ["inverse", "pendulum", "--q", "0",
                                                   "--qdd", "1", "--payload", "1 lb"],
                 ["check", "pendulum"]):
        subprocess.run([*ROBODYN, *args], env=env, cwd=tmp_path, check=True,
                       capture_output=True)
    assert list(home.rglob("*")) == []


def test_without_home_nothing_named_tilde_appears(tmp_path):
    """With HOME unset (containers without a passwd entry) no ./~ folder is created."""
    env = {k: v for k, v in os.environ.items() if k not in ("HOME", "XDG_CACHE_HOME")}
    subprocess.run([*ROBODYN, "gravity", "pendulum", "--q", "1", "--payload", "2 lb"],
                   env=env, cwd=tmp_path, check=True, capture_output=True)
    assert list(tmp_path.iterdir()) == []


def test_a_planted_pickle_in_the_old_cache_folder_is_never_loaded(tmp_path):
    """Nothing reads the cache folders of earlier versions: a pickle there stays inert."""
    import pickle

    cache = tmp_path / "cache"
    (cache / "pint").mkdir(parents=True)
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    for name in ("pint/registry.pickle", "descriptions.json"):
        (cache / name).write_bytes(pickle.dumps(Evil()))
    env = {**os.environ, "ROBODYN_CACHE_DIR": str(cache), "XDG_CACHE_HOME": str(tmp_path)}
    subprocess.run([*ROBODYN, "gravity", "pendulum", "--q", "30 deg", "--payload", "1 lb"],
                   env=env, cwd=tmp_path, check=True, capture_output=True)
    assert not marker.exists()


# ------------------------------------------------------------------ outputs never destroy

@pytest.mark.parametrize("args", [
    ["gravity", "{urdf}", "--q", "0", "-o", "{urdf}"],
    ["check", "{urdf}", "-o", "{urdf}"],
    ["inverse", "{urdf}", "--trajectory", "{csv}", "-o", "{csv}"],
    ["inverse", "{urdf}", "--trajectory", "{csv}", "-o", "t.csv", "--summary", "{urdf}"],
    ["inverse", "{urdf}", "--q", "0", "--rotors", "{toml}", "-o", "{toml}"],
])
def test_output_never_replaces_an_input(tmp_path, args):
    """-o naming the URDF, the trajectory or the rotor file is refused; inputs unchanged."""
    urdf = tmp_path / "p.urdf"
    urdf.write_text(sample("pendulum").read_text())
    csv = tmp_path / "swing.csv"
    csv.write_text("t,q_pivot\n0,0\n0.1,0.1\n0.2,0.2\n0.3,0.25\n")
    toml = tmp_path / "r.toml"
    toml.write_text("[pivot]\narmature = 0.01\n")
    before = tree(tmp_path)
    argv = [a.format(urdf=urdf, csv=csv, toml=toml) for a in args]
    result = invoke(*argv)
    assert "robodyn never writes over its inputs" in one_error(result)
    after = tree(tmp_path)
    assert {k: v for k, v in after.items() if k in before} == before


def test_output_through_a_hard_link_to_an_input_is_refused(tmp_path):
    """A hard link to the URDF as --output is the input itself: refused."""
    urdf = tmp_path / "p.urdf"
    urdf.write_text(sample("pendulum").read_text())
    os.link(urdf, tmp_path / "copy.json")
    assert "never writes over its inputs" in one_error(
        invoke("gravity", str(urdf), "--q", "0", "-o", str(tmp_path / "copy.json")))


def test_output_with_other_hard_links_is_refused(tmp_path):
    """Replacing a file that has other hard links would break them: refused, untouched."""
    target = tmp_path / "out.json"
    target.write_text("keep")
    os.link(target, tmp_path / "elsewhere.json")
    assert "hard links" in one_error(invoke("gravity", "pendulum", "--q", "0", "-o",
                                            str(target)))
    assert (tmp_path / "elsewhere.json").read_text() == "keep"


def test_own_symlink_is_written_through_not_replaced(tmp_path):
    """-o through a symlink of the user's own writes its target; the link stays a link."""
    real = tmp_path / "real.json"
    real.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    result = invoke("gravity", "pendulum", "--q", "0", "-o", str(link))
    assert result.exit_code == 0, result.stderr
    assert link.is_symlink() and json.loads(real.read_text())["command"] == "gravity"


@pytest.mark.skipif(os.getuid() != 0, reason="needs root to own a file as another user")
def test_someone_elses_symlink_is_refused(tmp_path):
    """A symlink planted by another user (a shared /tmp) is never followed."""
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    link = tmp_path / "out.json"
    link.symlink_to(victim)
    os.lchown(link, 65534, 65534)
    assert "symlink owned by someone else" in one_error(
        invoke("gravity", "pendulum", "--q", "0", "-o", str(link)))
    assert victim.read_text() == "precious"


def test_devices_are_written_directly(tmp_path):
    """-o /dev/stdout and /dev/null work: devices are written, never replaced."""
    result = subprocess.run([*ROBODYN, "gravity", "pendulum", "--q", "0", "--format", "json",
                             "-o", "/dev/stdout"], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0 and json.loads(result.stdout)["command"] == "gravity"
    assert invoke("gravity", "pendulum", "--q", "0", "-o", "/dev/null").exit_code == 0


def test_new_outputs_follow_the_umask_and_existing_ones_keep_their_mode(tmp_path):
    """A new file gets 0666 & ~umask; an existing 0664 file stays 0664 when replaced."""
    old = os.umask(0o022)
    try:
        fresh = tmp_path / "new.json"
        assert invoke("gravity", "pendulum", "--q", "0", "-o", str(fresh)).exit_code == 0
        assert stat.S_IMODE(fresh.stat().st_mode) == 0o644
        kept = tmp_path / "kept.json"
        kept.write_text("x")
        kept.chmod(0o664)
        assert invoke("gravity", "pendulum", "--q", "0", "-o", str(kept)).exit_code == 0
        assert stat.S_IMODE(kept.stat().st_mode) == 0o664
    finally:
        os.umask(old)


# ------------------------------------------------------------------ one meaning per file

def test_dtd_attribute_defaults_are_refused(tmp_path):
    """<!ATTLIST origin xyz CDATA "0 0 -0.5"> would make lxml and urdfdom disagree: refused."""
    urdf = tmp_path / "defaults.urdf"
    urdf.write_text('<?xml version="1.0"?>\n<!DOCTYPE robot [<!ATTLIST origin xyz CDATA '
                    '"0 0 -0.5">]>\n' + sample("pendulum").read_text().split("?>", 1)[1])
    assert "<!DOCTYPE" in one_error(invoke("gravity", str(urdf), "--q", "0"))


def test_axis_without_xyz_means_one_thing(tmp_path):
    """<axis/> is a zero axis to urdfdom: refused with its line rather than read as x."""
    urdf = tmp_path / "axis.urdf"
    text = sample("pendulum").read_text()
    start = text.index("<axis")
    end = text.index("/>", start) + 2
    urdf.write_text(text[:start] + "<axis/>" + text[end:])
    assert "<axis> without xyz is the zero vector" in one_error(
        invoke("gravity", str(urdf), "--q", "0"))


# ------------------------------------------------------------------ configuration

def _git_root_with_config_above(tmp_path):
    """/tmp/x/pyproject.toml (switching every rule off) above /tmp/x/repo/.git."""
    (tmp_path / "pyproject.toml").write_text('[tool.robodyn]\nignore = ["S", "I", "U", "G", '
                                             '"D", "P"]\n')
    repo = tmp_path / "repo"
    (repo / ".git").mkdir(parents=True)
    bad = repo / "bad.urdf"
    bad.write_text(sample("pendulum").read_text().replace('<mass value="1.0"/>',
                                                          '<mass value="-1.0"/>'))
    return repo, bad


def test_config_search_stops_at_the_repository_root(tmp_path, monkeypatch):
    """A pyproject.toml above the repository root cannot switch the rules off."""
    repo, bad = _git_root_with_config_above(tmp_path)
    monkeypatch.chdir(repo)
    result = invoke("check", str(bad), "--format", "json")
    data = json.loads(result.stdout)
    assert result.exit_code == 1 and data["summary"]["config"] is None


@pytest.mark.skipif(os.getuid() != 0, reason="needs root to own a folder as another user")
def test_config_in_a_folder_owned_by_someone_else_is_not_used(tmp_path, monkeypatch):
    """Anyone's pyproject.toml in a folder not owned by the user is ignored."""
    shared = tmp_path / "shared"
    shared.mkdir()
    (shared / "pyproject.toml").write_text('[tool.robodyn]\nfail-on = "never"\n')
    work = shared / "work"
    work.mkdir()
    os.chown(shared, 65534, 65534)
    os.chown(shared / "pyproject.toml", 65534, 65534)
    bad = work / "bad.urdf"
    bad.write_text(sample("pendulum").read_text().replace('<mass value="1.0"/>',
                                                          '<mass value="-1.0"/>'))
    monkeypatch.chdir(work)
    assert invoke("check", str(bad)).exit_code == 1


def test_the_config_file_used_is_named_in_the_output(tmp_path, monkeypatch):
    """When a [tool.robodyn] applies, text and JSON say which file it was."""
    (tmp_path / ".git").mkdir()
    (tmp_path / "pyproject.toml").write_text('[tool.robodyn]\nsamples = 4\n')
    monkeypatch.chdir(tmp_path)
    assert "pyproject.toml" in invoke("check", "pendulum").stdout
    data = json.loads(invoke("check", "pendulum", "--format", "json").stdout)
    assert data["summary"]["config"].endswith("pyproject.toml")


@pytest.mark.parametrize("table, fragment", [
    ("samples = 0", "samples = 0: expected from 1"),
    ("samples = -3", "samples = -3"),
    ("seed = -1", "seed = -1"),
    ("dt = nan", "expected a finite number"),
    ("duration = inf", "expected a finite number"),
    ("dt = 1e-300", "dt = 1e-300"),
    ("duration = 1e9", "duration = 1000000000.0"),
    ("samples = 100000000", "samples = 100000000"),
    ('integrator = "leapfrog"', "integrator = 'leapfrog'"),
    ("lock = [1, 2]", "expected a list of strings"),
    ("colour = 1", "unknown key 'colour'"),
    ("dt = 0.001\nduration = 3600", "at most 1000000 are simulated"),
])
def test_bad_config_values_are_input_errors(tmp_path, monkeypatch, table, fragment):
    """Config values get the command line's bounds: each bad one is exit 3, named."""
    (tmp_path / ".git").mkdir()
    (tmp_path / "pyproject.toml").write_text(f"[tool.robodyn]\n{table}\n")
    monkeypatch.chdir(tmp_path)
    assert fragment in one_error(invoke("check", "pendulum"))


@pytest.mark.parametrize("text, fragment", [
    ("tool = 3\n", "'tool' is not a table"),
    ("[tool\nrobodyn = 1\n", "not valid TOML"),
])
def test_broken_pyproject_is_said_not_ignored(tmp_path, monkeypatch, text, fragment):
    """An invalid pyproject.toml on the way is an error, not silently skipped."""
    (tmp_path / ".git").mkdir()
    (tmp_path / "pyproject.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    assert fragment in one_error(invoke("check", "pendulum"))


# ------------------------------------------------------------------ inputs that block

@pytest.mark.parametrize("option", ["--rotors", "--trajectory"])
def test_fifo_and_device_inputs_are_refused_without_blocking(tmp_path, option):
    """A FIFO or /dev/zero as an input is refused at once (no hang, no memory eaten)."""
    fifo = tmp_path / ("pipe.csv" if option == "--trajectory" else "pipe.toml")
    os.mkfifo(fifo)
    args = ["inverse", "pendulum", option, str(fifo)] + (["--q", "0"] if option == "--rotors"
                                                         else [])
    assert "not a regular file" in one_error(invoke(*args))
    assert "not a regular file" in one_error(invoke("inverse", "pendulum", "--q", "0",
                                                    "--rotors", "/dev/zero"))


def test_fifo_as_config_is_refused(tmp_path):
    """--config naming a FIFO is an input error, not a blocked read."""
    fifo = tmp_path / "pyproject.toml"
    os.mkfifo(fifo)
    assert "not a regular file" in one_error(invoke("check", "pendulum", "--config",
                                                    str(fifo)))


def test_twenty_thousand_suppression_comments_do_not_hang(tmp_path, monkeypatch):
    """Inline suppressions are linear: each of 20,000 comments is read once (counted, not
    timed), and the check of the file succeeds."""
    import robodyn.checks.runner as runner

    text = sample("pendulum").read_text()
    head, rest = text.split("<link", 1)
    comments = "<!-- robodyn: ignore U005 -->\n" * 20000
    urdf = tmp_path / "comments.urdf"
    urdf.write_text(head + comments + "<link" + rest)
    searched = []

    class Counting:
        """The suppression pattern, counting the comments it is asked about."""

        def search(self, text):
            searched.append(1)
            return pattern.search(text)
    pattern = runner._SUPPRESS
    monkeypatch.setattr(runner, "_SUPPRESS", Counting())
    runner._suppressions(urdf.read_text(), str(urdf))
    assert len(searched) == 20000
    monkeypatch.undo()
    assert invoke("check", str(urdf), "--samples", "2", "--duration", "0.01").exit_code == 0


# ------------------------------------------------------------------ values and messages

@pytest.mark.parametrize("args, fragment", [
    (["inverse", "pendulum", "--q", "0", "--rotors", "{gear}"], "gear_ratio"),
    (["check", "pendulum", "--payload", "-5 kg", "--select", "payload"], "negative"),
    (["inverse", "pendulum", "--q", "0", "--rotors", "{huge}"], "from 0 to 1e+12"),
])
def test_meaningless_values_are_refused(tmp_path, args, fragment):
    """gear_ratio = "100 deg", a negative payload, a 1e200 gear ratio: input errors."""
    gear = tmp_path / "gear.toml"
    gear.write_text('[pivot]\nrotor_inertia = 1e-4\ngear_ratio = "100 deg"\n')
    huge = tmp_path / "huge.toml"
    huge.write_text("[pivot]\nrotor_inertia = 1e-4\ngear_ratio = 1e200\n")
    argv = [a.format(gear=gear, huge=huge) for a in args]
    assert fragment in one_error(invoke(*argv))


@pytest.mark.parametrize("value", ["0\n0", "\x1b[31mred", "0\r1", "a\u2028b"])
def test_control_characters_in_input_are_escaped_in_the_one_error_line(value):
    """Newlines, carriage returns and escape sequences from the user are shown escaped."""
    line = one_error(invoke("gravity", "pendulum", "--q", value))
    assert "\x1b" not in line and "\r" not in line and "\u2028" not in line


def test_libxml2_messages_stay_on_one_line(tmp_path):
    """A multi-line parser message becomes part of one Error line."""
    urdf = tmp_path / "broken.urdf"
    urdf.write_text("<robot name='r'>\n<link name='a'>\n<joint>\n</robot>\n")
    assert "malformed XML" in one_error(invoke("gravity", str(urdf), "--q", "0"))


def test_json_is_always_valid_json(tmp_path):
    """JSON output never carries NaN or Infinity (invalid JSON): missing limits are null."""
    csv = tmp_path / "swing.csv"
    csv.write_text("t,q_pivot\n0,0\n0.1,0.1\n0.2,0.2\n0.3,0.25\n")
    urdf = tmp_path / "nolimit.urdf"
    urdf.write_text(sample("pendulum").read_text().replace('effort="10"', 'effort="0"'))
    out = invoke("inverse", str(urdf), "--trajectory", str(csv), "--format", "json").stdout
    json.loads(out, parse_constant=lambda name: pytest.fail(f"{name} in JSON"))


# ------------------------------------------------------------------ signals and pipes

def test_broken_pipe_exits_quietly(tmp_path):
    """`robodyn … | head -c1`: no traceback, no 'Exception ignored', exit 141."""
    command = (f"{sys.executable} -m robodyn check pendulum ir6 scara two_link_arm "
               f"--samples 2 | head -c 1 >/dev/null; echo ${{PIPESTATUS[0]}}")
    result = subprocess.run(["bash", "-c", command], capture_output=True, text=True,
                            cwd=tmp_path)
    assert result.stderr == "" and result.stdout.strip() in ("0", "141")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
@pytest.mark.parametrize("args", [["gravity", "pendulum", "--q", "1", "--format", "json"],
                                  ["joints", "ir6"], ["--help"], ["check", "--help"]])
def test_a_full_standard_output_is_one_error_line(tmp_path, args):
    """stdout on a full disk (/dev/full): one 'Error: standard output: …' line, exit 3,
    never 'Internal error' (exit 4) or click's traceback (--help)."""
    with open("/dev/full", "w") as full:
        result = subprocess.run([*ROBODYN, *args], stdout=full, stderr=subprocess.PIPE,
                                text=True, cwd=tmp_path)
    assert result.returncode == 3, result.stderr
    assert result.stderr == ("Error: standard output: cannot write: No space left on "
                             "device\n")


def test_ctrl_c_exits_130_and_writes_nothing(tmp_path):
    """SIGINT during a long check: exit 130 (not 1, the code of findings), no output file.
    The check is repeated until the signal comes, so however fast the machine (or slow
    this test's process), it is interrupted while checking."""
    started = ("import sys\nimport robodyn.checks.runner as runner\n"
               "original = runner.check_file_result\n"
               "def announced(*args):\n"
               "    print('checking', file=sys.stderr, flush=True)\n"
               "    while True:\n"
               "        original(*args)\n"
               "runner.check_file_result = announced\n"
               "from robodyn.cli import main\n"
               "sys.argv = ['robodyn', 'check', 'pendulum', '--samples', '100000',"
               " '-o', 'report.json']\nmain()")
    # as a terminal starts it: Ctrl-C's default action, though this test may itself run
    # in the background, where the shell ignores SIGINT for its children (Python then
    # keeps it ignored)
    process = subprocess.Popen([sys.executable, "-c", started], cwd=tmp_path,
                               stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        while process.stderr.readline().strip() not in ("checking", ""):  # no clock: the
            pass                                                # check itself says it began
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=60)
    finally:  # a signal lost would leave the repeating check running on
        process.kill()
        process.wait()
    assert process.returncode == 130, err
    assert "Traceback" not in err and list(tmp_path.iterdir()) == []


def test_tests_write_nothing_into_the_source_tree():
    """No log file (MuJoCo's MUJOCO_LOG.TXT) lands in the checkout's source tree."""
    root = ROOT
    assert not list((root / "src").rglob("MUJOCO_LOG.TXT"))
    assert not (root / "MUJOCO_LOG.TXT").exists()


# ------------------------------------------------------------------ former exit-4 classes

def _robot_with(tmp_path, old: str, new: str, name: str = "ir6") -> Path:
    text = sample(name).read_text()
    assert old in text
    urdf = tmp_path / "variant.urdf"
    urdf.write_text(text.replace(old, new, 1))
    return urdf


def test_subnormal_moments_give_findings_not_a_crash(tmp_path):
    """ixx = 1e-320 (subnormal): check reports, the calculations answer or refuse cleanly."""
    urdf = _robot_with(tmp_path, 'ixx="', 'ixx="1e-320" data-old="')
    result = invoke("check", str(urdf), "--samples", "2")
    assert result.exit_code in (0, 1) and "Traceback" not in result.stderr
    assert invoke("gravity", str(urdf), "--q", POSE).exit_code in (0, 3)


def test_cycle_plus_a_mimic_of_a_missing_joint(tmp_path):
    """A cycle and a mimic of a missing joint together: structure findings, no crash."""
    text = sample("two_link_arm").read_text()
    text = text.replace('<parent link="base"/>', '<parent link="link2"/>', 1)
    text = text.replace("</joint>", '<mimic joint="ghost"/></joint>', 1)
    urdf = tmp_path / "cycle.urdf"
    urdf.write_text(text)
    result = invoke("check", str(urdf), "--format", "json")
    rules = {f["rule"] for f in json.loads(result.stdout)["findings"]}
    assert result.exit_code == 1 and "S004" in rules


@pytest.mark.parametrize("content", [
    "t,q_pivot,q_pivot\n0,0,0\n1,1,1\n2,2,2\n",
    "t,q_pivot\n",
    "",
])
def test_odd_trajectories_are_input_errors(tmp_path, content):
    """A duplicated column, a header without rows, an empty file: exit 3, one line."""
    csv = tmp_path / "odd.csv"
    csv.write_text(content)
    one_error(invoke("inverse", "pendulum", "--trajectory", str(csv)))


def test_empty_parquet_column_is_an_input_error(tmp_path):
    """A Parquet column of nulls is not numbers: exit 3, not a crash."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = tmp_path / "nulls.parquet"
    pq.write_table(pa.table({"t": [0.0, 1.0, 2.0], "q_pivot": pa.array([None] * 3,
                                                                      type=pa.null())}), path)
    assert "not numbers" in one_error(invoke("inverse", "pendulum", "--trajectory",
                                             str(path)))


def test_parallel_first_runs_share_nothing(tmp_path):
    """Sixteen simultaneous runs on a new file all succeed: there is no cache to race on."""
    urdf = tmp_path / "fresh.urdf"
    urdf.write_text(sample("ir6").read_text())
    processes = [subprocess.Popen([*ROBODYN, "gravity", str(urdf), "--q", POSE, "--format",
                                   "json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  cwd=tmp_path) for _ in range(16)]
    outputs = [p.communicate(timeout=120) for p in processes]
    assert all(p.returncode == 0 for p in processes), [o[1] for o in outputs]
    assert len({json.dumps(json.loads(o[0])["tau"]) for o in outputs}) == 1


# ------------------------------------------------------------ names the system refuses

LONG = "a" * 300  # longer than a file name may be (255 bytes): the system refuses it


@pytest.mark.parametrize("args", [
    ["gravity", LONG, "--q", "0"],
    ["check", LONG],
    ["gravity", f"{LONG}/robot.urdf", "--q", "0"],
    ["gravity", "ir6", "--q", POSE, "-o", f"{LONG}.json"],
    ["gravity", "ir6", "--q", POSE, "--rotors", f"{LONG}.toml"],
    ["gravity", "ir6", "--state", f"{LONG}.yaml"],
    ["gravity", "ir6", "--q", POSE, "--package-path", f"p={LONG}"],
    ["inverse", "ir6", "--trajectory", f"{LONG}.csv"],
    ["check", "ir6", "--config", f"{LONG}.toml"],
    ["check", "ir6", "--base", "floating", "--srdf", f"{LONG}.srdf"],
], ids=lambda args: " ".join(a[:12] for a in args))
def test_a_name_too_long_for_a_file_is_a_one_line_input_error(args, tmp_path, monkeypatch):
    """ENAMETOOLONG is the user's path, not robodyn's bug: exit 3, one line, never
    'Internal error' (check too: such a path cannot exist, so it is no S001 finding)."""
    monkeypatch.chdir(tmp_path)
    assert "a" * 40 in one_error(invoke(*args))


def test_a_file_with_a_long_name_is_read(tmp_path, monkeypatch):
    """A 251-byte file name is allowed, though '<name>.urdf' as a bundled robot is not."""
    monkeypatch.chdir(tmp_path)
    name = "b" * 246 + ".urdf"
    (tmp_path / name).write_bytes(sample("pendulum").read_bytes())
    result = invoke("gravity", name, "--q", "0", "--format", "json")
    assert result.exit_code == 0 and json.loads(result.stdout)["robot"] == "pendulum"
    assert invoke("check", name).exit_code == 0
