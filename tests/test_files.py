"""robodyn.files: inputs read within their bounds and never written, outputs written
atomically (a temporary beside the target, moved on success, gone on failure)."""

from __future__ import annotations

import os
import stat

import pytest

from robodyn.errors import InputError
from robodyn.files import (
    atomic_path,
    check_output,
    files_read,
    forget_reads,
    input_status,
    is_input,
    read_input,
    refuse_loop,
    write_bytes,
    write_text,
)


@pytest.fixture(autouse=True)
def a_new_run():
    """Each test is a run of its own: no file counts as read before it."""
    forget_reads()
    yield
    forget_reads()


def test_an_input_is_read_within_its_limit_and_remembered(tmp_path):
    path = tmp_path / "robot.urdf"
    path.write_bytes(b"x" * 10)
    assert read_input(path, "URDF", 10) == b"x" * 10
    assert files_read() == [str(path)] and is_input(path) == str(path)
    with pytest.raises(InputError, match=r"robot.urdf: the URDF has 10 bytes, more than "
                                         r"the 9 robodyn reads"):
        read_input(path, "URDF", 9)


@pytest.mark.parametrize(("make", "words"), [
    (lambda p: None, "cannot open the URDF: no such file"),
    (lambda p: p.mkdir(), "the URDF is a folder"),
    (lambda p: os.mkfifo(p), "the URDF is not a regular file"),
])
def test_what_is_not_a_regular_file_is_refused_in_one_line(tmp_path, make, words):
    path = tmp_path / "robot.urdf"
    make(path)
    with pytest.raises(InputError) as caught:
        input_status(path, "URDF")
    assert words in caught.value.message and "\n" not in str(caught.value)


def test_a_symlink_loop_is_named(tmp_path):
    loop = tmp_path / "loop.urdf"
    loop.symlink_to(loop)
    with pytest.raises(InputError, match="the URDF is a symlink loop"):
        refuse_loop(loop, "URDF")
    refuse_loop(tmp_path / "missing.urdf", "URDF")  # missing: the caller's open says so


def test_an_output_is_written_whole_with_the_umask_or_the_old_mode(tmp_path):
    target = tmp_path / "tau.csv"
    write_text(target, "t,tau\n")
    assert target.read_text() == "t,tau\n"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
    target.chmod(0o640)
    write_bytes(target, b"new")
    assert target.read_bytes() == b"new" and stat.S_IMODE(target.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["tau.csv"]  # no temporary left


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "tau.csv"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(target) as temporary:
        with open(temporary, "w") as handle:
            handle.write("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == [
        "tau.csv"]


def test_an_input_is_never_written_over(tmp_path):
    """Neither one named as an input, nor a file the run read, nor one through a link."""
    source = tmp_path / "run.csv"
    source.write_text("t\n0\n")
    with pytest.raises(InputError):
        write_text(source, "tau", inputs=[source])
    read_input(source, "trajectory", 100)
    link = tmp_path / "link.csv"
    link.symlink_to(source)
    for target in (source, link):
        with pytest.raises(InputError):
            write_text(target, "tau")
        with pytest.raises(InputError):
            check_output(target)
    assert source.read_text() == "t\n0\n"


def test_an_output_in_a_missing_folder_is_refused_before_the_work(tmp_path):
    with pytest.raises(InputError, match=r"the folder .* does not exist"):
        check_output(tmp_path / "nowhere" / "tau.csv")
