"""The exceptions paastar raises for bad input. Only ``cli.py`` turns them into exit codes.

Every message is one line and, where a position in a file applies, starts with
``file:line:col:`` so editors and CI can jump to it.
"""

from __future__ import annotations

import os
import traceback
from pathlib import Path


class PaastarError(Exception):
    """Base class: anything the user can fix (a bad file, a bad option)."""


class LevelError(PaastarError):
    """A level file that cannot be read or makes no sense."""


class ConfigError(PaastarError):
    """A configuration file that cannot be read, or a key or value in it that is wrong."""


class UsageError(PaastarError):
    """Options that contradict each other or the level (e.g. --from inside a wall)."""


def located(path: str, line: int | None = None, col: int | None = None) -> str:
    """``path:line:col`` prefix for messages; line and column are 1-based.

    >>> located("a.txt", 4, 17)
    'a.txt:4:17'
    >>> located("a.png")
    'a.png'
    """
    if line is None:
        return path
    if col is None:
        return f"{path}:{line}"
    return f"{path}:{line}:{col}"


DEBUG_ENV = "PAASTAR_DEBUG"  # set by --debug, so that --jobs workers see it too


def debug_enabled() -> bool:
    """Whether ``--debug`` was given (or ``PAASTAR_DEBUG=1`` is set): show tracebacks."""
    return os.environ.get(DEBUG_ENV, "") not in ("", "0")


def internal_error_line(exc: BaseException, context: str | None = None) -> str:
    """The one line for an exception that is a bug in paastar, not bad input: its type,
    where it was raised (the innermost frame in paastar's own code, else the innermost
    one), its message, and how to report it.

    >>> try:
    ...     {}["x"]
    ... except KeyError as e:
    ...     internal_error_line(e).split(" at ")[0]
    'internal error: KeyError'
    """
    frames = traceback.extract_tb(exc.__traceback__) if exc.__traceback__ else []
    package = Path(__file__).resolve().parent
    ours = [f for f in frames if _inside(f.filename, package)]
    frame = (ours or frames or [None])[-1]
    if frame is None:
        where = "unknown place"
    else:
        path = Path(frame.filename)
        if _inside(frame.filename, package):
            path = Path(package.name) / Path(frame.filename).resolve().relative_to(package)
        where = f"{path.as_posix()}:{frame.lineno}"
    text = " ".join(str(exc).split())
    if len(text) > 200:
        text = text[:197] + "..."
    during = f" ({context})" if context else ""
    return (
        f"internal error: {type(exc).__name__} at {where}: {text or 'no message'}{during}; this is a "
        "bug in paastar, please report it with the command and the input "
        "(--debug shows the traceback)"
    )


def _inside(filename: str, package: Path) -> bool:
    try:
        Path(filename).resolve().relative_to(package)
    except (ValueError, OSError):
        return False
    return True
