"""Turning the command line's LEVEL arguments into level files, and running them in parallel.

An argument may be a file, a directory (every level file under it, recursively) or a glob
pattern (``levels/**/*.txt``, expanded here for shells and CI runners that pass it quoted).
Order is the order given, then sorted within each directory or pattern, duplicates once, so
output is deterministic. In a directory, PNG files that a Tiled map or tileset there uses as
its tileset image are not levels and are skipped, and so are Godot scenes without a tile map,
``.json`` files that are not Ogmo levels and LDtk's ``.ldtkl`` files (their project lists
them). An LDtk project stands for its levels, ``world.ldtk#Level_0`` each. A name that matches nothing is kept, so that loading it reports
"no such file" like any other bad input.
"""

from __future__ import annotations

import glob
import os
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import TypeVar


LEVEL_SUFFIXES = (".txt", ".png", ".tmx", ".tmj", ".ldtk", ".tscn", ".json")

T = TypeVar("T")
R = TypeVar("R")


_IMAGE_REF = re.compile(r"""(?:<image\b[^>]*\bsource|"image")\s*[=:]\s*["']([^"']+\.png)["']""", re.IGNORECASE)


def _tileset_images(folder: Path) -> set[Path]:
    """PNG files referenced as images by the Tiled files under ``folder``."""
    used: set[Path] = set()
    for p in folder.rglob("*"):
        if p.suffix.lower() in (".tsx", ".tmx", ".tmj", ".tsj", ".json") and p.is_file():
            try:
                text = p.read_text(encoding="utf-8", errors="replace")
            except OSError:
                continue
            for ref in _IMAGE_REF.findall(text):
                used.add((p.parent / ref).resolve())
    return used


def expand(args: Iterable[Path | str]) -> list[Path]:
    """Files to check, in a deterministic order.

    >>> expand(["no/such/level.txt"])
    [PosixPath('no/such/level.txt')]
    """
    from ..levels import is_level_file, world_members  # here, not at import: start-up (issue 13)

    out: list[Path] = []
    seen: set[str] = set()

    def add(p: Path) -> None:
        for name in world_members(p):
            key = os.path.normpath(name)
            if key not in seen:
                seen.add(key)
                out.append(Path(name))

    for arg in args:
        text = str(arg)
        path = Path(text)
        if path.is_dir():
            skip = _tileset_images(path)
            for p in sorted(path.rglob("*")):
                if (
                    p.is_file()
                    and p.suffix.lower() in LEVEL_SUFFIXES
                    and p.resolve() not in skip
                    and is_level_file(p)
                ):
                    add(p)
        elif not path.exists() and glob.has_magic(text):
            for m in sorted(glob.glob(text, recursive=True)):
                if Path(m).is_file():
                    add(Path(m))
        else:
            add(path)
    return out


def run_all(func: Callable[[T], R], items: Sequence[T], jobs: int) -> Iterator[R]:
    """``func`` over ``items`` in input order, in ``jobs`` worker processes (1: in this
    process). Results come back in input order whatever order the workers finish in."""
    if jobs <= 1 or len(items) <= 1:
        for item in items:
            yield func(item)
        return
    with ProcessPoolExecutor(max_workers=min(jobs, len(items))) as pool:
        yield from pool.map(func, items, chunksize=1)
