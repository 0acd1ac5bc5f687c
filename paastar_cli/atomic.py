"""Outputs written whole or not at all: the one atomic writer of paastar.

Every file paastar writes (pictures, CSV, plots) goes through :func:`write_atomic`: the
content is written to a temporary file in the destination's own directory (so the final
rename never crosses a file system), flushed and fsynced, given the mode a plain ``open()``
would give (``0o666`` minus the umask; :func:`tempfile.mkstemp` makes files ``0600``), and
renamed over the destination with :func:`os.replace`. On any failure the temporary file is
removed and the destination is untouched: a reader sees the old file or the new one, never
half of one.

Problems the user can fix (a missing or unwritable directory, a destination that is a
directory) are raised as :class:`~paastar_cli.errors.UsageError`, one line naming the path,
so commands report them as ``error: ...`` with exit code 2.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

from .errors import UsageError

__all__ = ["normal_file_mode", "write_atomic", "write_bytes_atomic"]


def normal_file_mode() -> int:
    """The permission bits a new file made by ``open(path, "w")`` gets: ``0o666 & ~umask``."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _check_destination(path: Path, what: str) -> Path:
    directory = path.parent
    if not directory.is_dir():
        raise UsageError(f"{path}: cannot write {what}: directory {directory} does not exist")
    if path.is_dir():
        raise UsageError(f"{path}: cannot write {what}: it is a directory")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise UsageError(f"{path}: cannot write {what}: directory {directory} is not writable")
    return directory


def write_atomic(
    path: str | os.PathLike, write: Callable[[BinaryIO], None], *, what: str = "the file"
) -> None:
    """Create or replace ``path`` with what ``write(fh)`` writes to a binary file handle,
    whole or not at all. ``what`` names the output in error messages ("the image")."""
    path = Path(path)
    directory = _check_destination(path, what)
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    except PermissionError:
        raise UsageError(f"{path}: cannot write {what}: directory {directory} is not writable") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, normal_file_mode())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_bytes_atomic(path: str | os.PathLike, data: bytes, *, what: str = "the file") -> None:
    """:func:`write_atomic` for content already in memory."""
    write_atomic(path, lambda fh: fh.write(data), what=what)
