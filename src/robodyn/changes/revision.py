"""`REV:path` arguments: a robot file as it was at a git revision, with its package.

The file's folder (its package's folder when one holds a package.xml within 5 levels
above it, as `description.packages` looks), with every other package of the repository
when they fit the bounds, is copied out of git's object store into a
private temporary folder, blob by blob (`git ls-tree` and `git cat-file --batch`:
plumbing that runs no filter, textconv, hook, pager or fsmonitor), so xacro includes and
meshes resolve at that revision (the caller puts the copy first on the package path, so
a sibling package's are the revision's too). Nothing there is ever run: it is read as any robot
folder is, xacro through its sandbox. git itself runs with an argument list, a timeout,
an environment of its own (no system or global config, no lazy fetch, no prompt) and
the options that turn off what a hostile repository config could start (docs/security.md).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path, PurePosixPath
from typing import NamedTuple

from robodyn.errors import InputError

TIMEOUT = 20.0  # [s] for one git command
MAX_FILES = 20_000  # files materialised for one revision
MAX_BYTES = 256 * 2**20  # their total size [bytes]
PACKAGE_LEVELS = 5  # folders above the file searched for package.xml
#: Turned off for every git command: what a repository's own config could make git run.
SAFE_CONFIG = ("core.fsmonitor=false", "core.hooksPath=/dev/null", "core.pager=cat",
               "protocol.allow=never", "core.sshCommand=false", "credential.helper=",
               "core.askPass=false", "diff.external=", "core.untrackedCache=false")
_SPEC = re.compile(r"^([^:\s][^:]*):(.+)$")
MISSING = -1  # the size `_tree` gives a blob the repository lacks
MISSING_HINT = ("fetch the object (git show REV:FILE fetches it in a partial clone), or check "
                "out the revision and compare the files; robodyn never fetches")


class Materialised(NamedTuple):
    """A `REV:path` written out.

    Attributes:
        path: the robot file's local copy.
        top: the repository's top folder (the tree's files stand where they are in it).
        missing: files of the copied folder whose blobs the repository lacks (a partial
            clone's, a mirror's large files; no lazy fetch is done), repository-relative:
            they are absent from the copy.
    """

    path: Path
    top: Path
    missing: tuple[str, ...] = ()


def split_spec(text: str) -> tuple[str, str] | None:
    """(revision, path) of a `REV:path` argument, or None for a file or robot name (an
    existing file named with a colon stays a file)."""
    match = _SPEC.match(text)
    if match is None or os.path.lexists(text) or (len(match.group(1)) == 1 and os.name == "nt"):
        return None
    return match.group(1), match.group(2)


def git_environment(home: str) -> dict[str, str]:
    """The environment of every git command: PATH and nothing of the user's git setup."""
    return {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": home, "LC_ALL": "C",
            "GIT_CONFIG_NOSYSTEM": "1", "GIT_CONFIG_GLOBAL": os.devnull,
            "GIT_NO_LAZY_FETCH": "1", "GIT_TERMINAL_PROMPT": "0", "GIT_OPTIONAL_LOCKS": "0",
            "GIT_NO_REPLACE_OBJECTS": "1", "GIT_PAGER": "cat", "GIT_ASKPASS": "false",
            "GIT_ATTR_NOSYSTEM": "1"}


def run_git(repo: Path, arguments: list[str], home: str, what: str,
            data: bytes | None = None) -> bytes:
    """git's stdout for `git -C repo <safe config> arguments`.

    Raises:
        InputError: git missing, failing (its first line of stderr), or too slow.
    """
    git = shutil.which("git")
    if git is None:
        raise InputError(f"{what}: reading a revision needs git, which is not installed")
    command = [git, "--no-pager", "-C", str(repo)]
    for setting in SAFE_CONFIG:
        command += ["-c", setting]
    try:
        done = subprocess.run(command + arguments, input=data, capture_output=True,
                              timeout=TIMEOUT, env=git_environment(home), check=False)
    except subprocess.TimeoutExpired:
        raise InputError(f"{what}: git took more than {TIMEOUT:g} s") from None
    if done.returncode != 0:
        words = done.stderr.decode("utf-8", "replace").strip().splitlines()
        if not words:  # a quiet query (`rev-parse --quiet`): `what` says it all
            raise InputError(what)
        raise InputError(f"{what}: {words[0].removeprefix('fatal: ')}")
    return done.stdout


def materialise(spec: str, folder: Path) -> Materialised:
    """Write the file a `REV:path` names, with its package's files at that revision,
    under `folder / "tree"`; the local path of the robot file, the repository's top
    folder (the tree's files stand where they are in it) and the files left out because
    git lacks their blobs.

    `path` is relative to the working folder (or absolute); the repository is the one
    holding that folder.

    Raises:
        InputError: not a repository, a revision or path that does not exist there,
            the robot file's own blob missing, or more than MAX_FILES / MAX_BYTES to copy.
    """
    parts = split_spec(spec)
    if parts is None:
        raise InputError(f"{spec}: expected REV:path")
    revision, path = parts
    home = str(folder / "home")
    os.makedirs(home, exist_ok=True)
    target = Path(os.path.abspath(path))
    start = next((p for p in [target.parent, *target.parents] if p.is_dir()), Path("/"))
    top = Path(run_git(start, ["rev-parse", "--show-toplevel"], home, spec)
               .decode("utf-8", "surrogateescape").strip())
    relative = _inside(target, top, spec)
    commit = run_git(top, ["rev-parse", "--verify", "--quiet", "--end-of-options",
                           f"{revision}^{{commit}}"], home,
                     f"{spec}: no revision '{revision}' in {top}").decode().strip()
    listing = _tree(top, commit, home, spec)
    if str(relative) not in listing:
        raise InputError(f"{spec}: no file '{relative}' at revision '{revision}' ({commit[:12]})",
                         f"git -C {top} ls-tree {revision} lists the files there")
    if listing[str(relative)][1] == MISSING:
        raise InputError(f"{spec}: {missing_object(str(relative), revision)}",
                         MISSING_HINT)
    wanted = _wanted(relative, listing)
    missing = tuple(sorted(name for name, (_, size) in wanted.items() if size == MISSING))
    _copy(top, {n: e for n, e in wanted.items() if e[1] != MISSING}, folder / "tree", home,
          spec)
    return Materialised(folder / "tree" / relative, top, missing)


def missing_object(name: str, revision: str) -> str:
    """Why a file of a revision cannot be read: its blob is not in the repository."""
    return (f"git has no object for {name} at revision '{revision}': the repository lacks "
            "it (a partial or incomplete clone)")


def _inside(target: Path, top: Path, spec: str) -> PurePosixPath:
    """`target` relative to the repository's top folder (symlinks of either resolved)."""
    for inside, root in ((target, top), (target.parent.resolve() / target.name, top.resolve())):
        try:
            return PurePosixPath(inside.relative_to(root).as_posix())
        except ValueError:
            continue
    raise InputError(f"{spec}: the path is not inside the repository {top}")


def _tree(top: Path, commit: str, home: str, spec: str) -> dict[str, tuple[str, int]]:
    """Every regular file of the commit: path → (blob id, size); the size is MISSING
    for a blob the repository lacks (ls-tree -l prints "BAD" or "-" for it)."""
    out = run_git(top, ["ls-tree", "-r", "-l", "-z", "--full-tree", commit], home, spec)
    files: dict[str, tuple[str, int]] = {}
    for entry in out.split(b"\0"):
        if not entry:
            continue
        meta, _, name = entry.partition(b"\t")
        mode, kind, blob, size = meta.split()
        if kind == b"blob" and mode in (b"100644", b"100755"):  # no symlink, no submodule
            files[name.decode("utf-8", "surrogateescape")] = (
                blob.decode(), int(size) if size.isdigit() else MISSING)
    return files


def _wanted(relative: PurePosixPath, listing: dict[str, tuple[str, int]]
            ) -> dict[str, tuple[str, int]]:
    """The files to copy: the robot's package (`_scope`) and every other package of the
    repository (a folder with a package.xml), so that `$(find sibling)` and
    `package://sibling/…` read the revision too (talos_robot keeps its inertias in
    talos_description_inertial beside talos_description); the robot's package alone when
    the repository's packages together pass MAX_FILES or MAX_BYTES."""
    scope = _scope(relative, listing)
    folders = [scope] + [PurePosixPath(name).parent for name in listing
                         if PurePosixPath(name).name == "package.xml"]
    if PurePosixPath(".") in folders:
        return listing
    every = {name: entry for name, entry in listing.items()
             if any(PurePosixPath(name).is_relative_to(f) for f in folders)}
    if len(every) <= MAX_FILES and sum(max(size, 0) for _, size in every.values()) <= MAX_BYTES:
        return every
    return {name: entry for name, entry in listing.items()
            if PurePosixPath(name).is_relative_to(scope)}


def _scope(relative: PurePosixPath, listing: dict[str, tuple[str, int]]) -> PurePosixPath:
    """The folder to copy: the package's (nearest package.xml above the file), else the
    file's own."""
    folder = relative.parent
    for _ in range(PACKAGE_LEVELS):
        if str(folder / "package.xml") in listing or (
                folder == PurePosixPath(".") and "package.xml" in listing):
            return folder
        if folder == PurePosixPath("."):
            break
        folder = folder.parent
    return relative.parent


def _copy(top: Path, wanted: dict[str, tuple[str, int]], root: Path, home: str,
          spec: str) -> None:
    """Write the blobs under `root` (one `git cat-file --batch`), bounded in count and
    size; names that would leave `root` are skipped."""
    if len(wanted) > MAX_FILES or sum(max(size, 0) for _, size in wanted.values()) > MAX_BYTES:
        raise InputError(f"{spec}: the robot's folder at that revision holds more than "
                         f"{MAX_FILES} files or {MAX_BYTES >> 20} MiB",
                         "check out the revision and diff the files")
    names = sorted(wanted)
    out = run_git(top, ["cat-file", "--batch"], home, spec,
                  data="".join(wanted[n][0] + "\n" for n in names).encode())
    position = 0
    for name in names:
        header_end = out.index(b"\n", position)
        _blob, kind, size = out[position:header_end].split()
        body = out[header_end + 1:header_end + 1 + int(size)]
        position = header_end + 1 + int(size) + 1
        local = root.joinpath(*PurePosixPath(name).parts)
        if ".." in PurePosixPath(name).parts or kind != b"blob":
            continue
        local.parent.mkdir(parents=True, exist_ok=True)
        local.write_bytes(body)
