"""Output paths checked before a run starts, so that a long computation is never lost to a path
that cannot be written, and nothing is silently replaced.

The rule (docs/cli.md): an output path must be a new file, or with ``force`` an existing regular
file; never a directory, a symbolic link, a device or other special file, nor any of the run's
input files; its folder must exist or be creatable and writable. Files are written under a
temporary name beside the target and renamed over it only when complete.
"""

from __future__ import annotations

import os
import secrets
import stat
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path


class OutputPathError(ValueError):
    """An output path that cannot or must not be written; the message says why and what to do."""


def check_output_path(path: Path | str, *, force: bool = False, inputs: Iterable[Path | str] = (), option: str = "-o") -> Path:
    """Checks that ``path`` may be written (see the module's rule); returns it. Creates its folder."""
    path = Path(path)
    info = _examined(path, option, "file")
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            raise OutputPathError(f"{option} {path}: is a directory; name a file in it, e.g. {path / 'run.h5'}")
        if not stat.S_ISREG(info.st_mode):
            raise OutputPathError(f"{option} {path}: is not a regular file (a device, pipe or socket); name a file")
        for source in inputs:
            try:
                if os.path.samefile(path, source):
                    raise OutputPathError(f"{option} {path}: is the input file {source}; results would replace it")
            except OSError:
                continue
        if not force:
            raise OutputPathError(f"{option} {path}: exists; pass --force to replace it, or choose another path")
    _writable_folder(path, option)
    return path


def check_store_path(path: Path | str, *, option: str = "-o") -> Path:
    """Checks that a study's store (a Zarr folder, resumed when it exists) may be written at
    ``path``, with the same rule as a file for everything but the folder itself: not a link,
    not a file, device or pipe; its parent creatable and writable. Returns it."""
    path = Path(path)
    info = _examined(path, option, "store")
    if info is not None and not stat.S_ISDIR(info.st_mode):
        raise OutputPathError(f"{option} {path}: is not a folder; a study's store is a folder (Zarr): name a new path")
    _writable_folder(path, option)
    return path


def _examined(path: Path, option: str, what: str) -> os.stat_result | None:
    """What stands at ``path`` (None: nothing), never followed through a link: a name that cannot
    be one, a path that cannot be examined, and a symbolic link are refused."""
    if not str(path) or "\0" in str(path):
        raise OutputPathError(f"{option} {str(path)!r}: not a {what} name")
    try:
        info = path.lstat()
    except FileNotFoundError:
        return None
    except OSError as err:
        raise OutputPathError(f"{option} {path}: cannot be examined ({err.strerror})") from None
    if stat.S_ISLNK(info.st_mode):
        raise OutputPathError(f"{option} {path}: is a symbolic link; name the {what} it points to, or another path")
    return info


def _writable_folder(path: Path, option: str) -> None:
    """Creates the folder ``path`` goes in and proves a file can be created there."""
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputPathError(f"{option} {path}: its folder {folder} cannot be created ({err.strerror})") from None
    if not folder.is_dir():
        raise OutputPathError(f"{option} {path}: {folder} is not a folder")
    try:
        # Proof by doing: a file can be created beside the target (what the final rename needs).
        with tempfile.NamedTemporaryFile(dir=folder, prefix=f".{path.name}.", suffix=".check"):
            pass
    except OSError as err:
        raise OutputPathError(f"{option} {path}: its folder {folder} is not writable ({err.strerror})") from None


def new_file_beside(path: Path, suffix: str) -> Path:
    """A new, empty, hidden file beside ``path`` with a name no other file has, created with the
    permissions the umask gives every file (not ``tempfile``'s owner-only 0600)."""
    for _ in range(100):
        scratch = path.with_name(f".{path.name}.{secrets.token_hex(6)}{suffix}")
        try:
            with open(scratch, "xb"):
                return scratch
        except FileExistsError:
            continue
    raise OSError(f"no free scratch name beside {path}")


@contextmanager
def replaced_when_complete(path: Path | str) -> Iterator[Path]:
    """Yields a temporary path beside ``path`` (same suffix) to write to; it is renamed over
    ``path`` when the block ends, and removed if the block fails: a half-written file never
    stands under the requested name."""
    path = Path(path)
    partial = path.with_name(f"{path.name}.partial{path.suffix}")
    try:
        yield partial
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    partial.replace(path)
