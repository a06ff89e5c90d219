"""Reading input files safely, and writing outputs atomically without harm.

Inputs must be regular files of bounded size (a FIFO, /dev/zero or a folder is refused
before anything is read). Outputs are written to a temporary file beside the target and
renamed onto it, so a reader never sees a partial file and a failed command leaves none.
An output is refused when it is one of the command's inputs, a hard link, or a symlink
owned by someone else; the inputs are those a command names and every file read in this
run (`note_read`: the URDF, its xacro includes and YAML files, meshes, trajectories, rotor
and SRDF files, configuration), compared by device and inode (so also through a symlink
or a hard link) and by resolved path; a symlink of the user's own is written through (its target is
replaced); a device or FIFO (/dev/stdout, /dev/null) is written directly. A new file gets
the permissions the umask gives; an existing file keeps its own.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TypeVar, overload

from robodyn.errors import InputError

_T = TypeVar("_T")


@overload
def path_text(value: os.PathLike[str]) -> str: ...
@overload
def path_text(value: _T) -> _T: ...
def path_text(value: object) -> object:
    """A path the API was given as an `os.PathLike` (a `pathlib.Path`) as its text, which
    every reader, message and JSON record takes; anything else as it is."""
    return os.fspath(value) if isinstance(value, os.PathLike) else value


_READ: dict[tuple[int, int], str] = {}  # (st_dev, st_ino) of each file read → its path
_READ_PATHS: set[str] = set()  # their resolved paths


def note_read(path: str | Path, info: os.stat_result | None = None) -> None:
    """Remember that this run read `path` (status `info`, else looked up): no output of
    the run may replace it. A file that cannot be looked up is not remembered."""
    try:
        info = info or os.stat(path)
        _READ_PATHS.add(os.path.realpath(path))
    except (OSError, ValueError):
        return
    _READ.setdefault((info.st_dev, info.st_ino), str(path))


def files_read() -> list[str]:
    """Every file this run read (see `note_read`), as first named."""
    return list(_READ.values())


def forget_reads() -> None:
    """Start a new run: no file counts as read (each command of the CLI; tests)."""
    _READ.clear()
    _READ_PATHS.clear()


def is_input(path: str | Path, inputs: Iterable[str | Path] = ()) -> str | None:
    """The input `path` is (one of `inputs` or a file read in this run), or None; by
    device and inode, else by resolved path."""
    try:
        info = os.stat(path)
    except (OSError, ValueError):
        return None
    for source in inputs:
        with contextlib.suppress(OSError, ValueError):
            if _same_file(info, os.stat(source)):
                return str(source)
    if (info.st_dev, info.st_ino) in _READ:
        return _READ[info.st_dev, info.st_ino]
    with contextlib.suppress(OSError, ValueError):
        if os.path.realpath(path) in _READ_PATHS:
            return str(path)
    return None


def read_input(path: str | Path, what: str, limit: int) -> bytes:
    """The bytes of an input file.

    Args:
        path: the file.
        what: what it is, for messages ("URDF", "trajectory", "rotor file").
        limit: the largest size accepted [bytes].

    Raises:
        InputError: no such file, a symlink loop, a folder, a FIFO or device, no
            permission, larger than `limit`.
    """
    info = input_status(path, what)
    if info.st_size > limit:
        raise InputError(f"{path}: the {what} has {info.st_size} bytes, more than the "
                         f"{limit} robodyn reads")
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what}: {exc.strerror}") from exc
    if len(data) > limit:
        raise InputError(f"{path}: the {what} has more than the {limit} bytes robodyn reads")
    return data


def input_status(path: str | Path, what: str) -> os.stat_result:
    """The status of an input that must be a regular file.

    Raises:
        InputError: it is missing, unreachable, or not a regular file.
    """
    try:
        info = os.stat(path)
    except OSError as exc:
        reason = "no such file" if isinstance(exc, FileNotFoundError) else exc.strerror
        raise InputError(f"{path}: cannot open the {what}: {reason}") from exc
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        noun = what if what.endswith("file") else f"{what} file"
        article = "an" if noun[:1].lower() in "aeiou" or noun.startswith("SRDF") else "a"
        raise InputError(f"{path}: the {what} is {kind}", f"give the path of {article} {noun}")
    note_read(path, info)
    return info


def refuse_loop(path: str | Path, what: str) -> None:
    """Refuse a path whose lookup goes round a symlink loop (ELOOP), which
    `Path.exists()` reports as missing.

    Raises:
        InputError: naming the path and the loop.
    """
    try:
        os.stat(path)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError(f"{path}: the {what} is a symlink loop",
                             "give the file the links should point to") from None
    except ValueError:
        pass  # a NUL in the path: the caller's open says so


def _same_file(a: os.stat_result, b: os.stat_result) -> bool:
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


def _is(path: str | Path, other: str | Path) -> bool:
    try:
        return os.path.samefile(path, other)
    except (OSError, ValueError):
        return False


def _target(path: Path, inputs: Iterable[str | Path], replacing: str | Path | None = None
            ) -> tuple[Path, os.stat_result | None]:
    """Where to write `path`, and the status of what is there now (None: nothing).
    `replacing`: the one input this write may replace (`fix --in-place`).

    Raises:
        InputError: the output is an input, a hard link, or someone else's symlink.
    """
    try:
        link = os.lstat(path)
    except FileNotFoundError:
        return path, None
    except OSError as exc:
        raise InputError(f"{path}: cannot write the output here: {exc.strerror}") from exc
    if stat.S_ISLNK(link.st_mode) and link.st_uid != os.getuid():
        raise InputError(f"{path}: the output is a symlink owned by someone else",
                         "write to a path of your own")
    try:
        info = os.stat(path)
    except OSError as exc:
        raise InputError(f"{path}: cannot write the output here: {exc.strerror}") from exc
    source = None if replacing is not None and _is(path, replacing) else is_input(path, inputs)
    if source is not None:
        raise InputError(f"{path}: the output is the input {source}; robodyn never "
                         "writes over its inputs", "give another output path")
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{path}: the output is a folder", "give a file name")
    if stat.S_ISREG(info.st_mode) and info.st_nlink > 1:
        raise InputError(f"{path}: the output has {info.st_nlink} hard links; replacing it "
                         "would break them", "give another output path")
    resolved = Path(os.path.realpath(path)) if stat.S_ISLNK(link.st_mode) else path
    return resolved, info


def check_output(path: str | Path, inputs: Iterable[str | Path] = ()) -> None:
    """Refuse an output before the work that fills it, by the rules `atomic_path` keeps.

    Raises:
        InputError: the target is refused, or its folder does not exist.
    """
    target, existing = _target(Path(path), inputs)
    folder = target.parent if str(target.parent) else Path(".")
    if existing is None and not folder.is_dir():
        raise InputError(f"{path}: cannot write here: the folder {folder} does not exist")


@contextlib.contextmanager
def atomic_path(path: str | Path, inputs: Iterable[str | Path] = (),
                replacing: str | Path | None = None) -> Iterator[str]:
    """Yield a path to write the output to; on success it becomes `path`, else vanishes.

    Devices and FIFOs are written directly (there is nothing to replace).

    Raises:
        InputError: the folder does not exist or cannot be written, or the target is
            refused (see the module's docstring).
    """
    target, existing = _target(Path(path), inputs, replacing)
    if existing is not None and not stat.S_ISREG(existing.st_mode):
        probe = _reader_held(path) if stat.S_ISFIFO(existing.st_mode) else None
        try:  # the probe keeps the reader from seeing an end until the output is written
            yield str(path)  # a device or FIFO, opened by the name given (/dev/stdout)
        finally:
            if probe is not None:
                os.close(probe)
        return
    folder = target.parent if str(target.parent) else Path(".")
    temporary = str(folder / f".{target.name}.{os.urandom(6).hex()}.tmp")
    try:  # created new (never an existing file or link), readable by the owner only
        os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as exc:
        raise InputError(f"{path}: cannot write here: {exc.strerror}") from exc
    try:
        yield temporary
        if existing is not None:
            os.chmod(temporary, stat.S_IMODE(existing.st_mode))
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def _reader_held(path: str | Path) -> int:
    """A descriptor writing to the FIFO `path`, open only if something reads it (opening
    it to write would otherwise wait for ever); the caller closes it.

    Raises:
        InputError: no process has the FIFO open for reading.
    """
    try:
        return os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        if exc.errno == errno.ENXIO:
            raise InputError(f"{path}: a FIFO that nothing reads (writing would wait for "
                             "ever)", "start its reader first, or give a file") from None
        raise InputError(f"{path}: cannot write: {exc.strerror}") from exc


def write_text(path: str | Path, text: str, inputs: Iterable[str | Path] = ()) -> None:
    """Write text to `path` atomically (UTF-8), never over one of `inputs`."""
    write_bytes(path, text.encode("utf-8"), inputs)


def write_bytes(path: str | Path, data: bytes, inputs: Iterable[str | Path] = (),
                replacing: str | Path | None = None) -> None:
    """Write bytes to `path` atomically, never over one of `inputs` or a file read in
    this run (but `replacing`, the one input it may replace)."""
    def write(temporary: str) -> None:
        with open(temporary, "wb") as handle:
            handle.write(data)
    write_with(path, write, inputs, replacing)


def write_with(path: str | Path, writer: Callable[[str], object],
               inputs: Iterable[str | Path] = (), replacing: str | Path | None = None) -> None:
    """Let `writer` fill a temporary path, then move it onto `path` atomically."""
    with atomic_path(path, inputs, replacing) as temporary:
        try:
            writer(temporary)
        except OSError as exc:
            raise InputError(f"{path}: cannot write: {exc.strerror}") from exc
