"""The editor loaders (Godot, Ogmo, LDtk) read only regular files (issue 17): a resource or
project that is a FIFO would block forever, a device never end, a /proc entry leak."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from paastar_cli.errors import LevelError
from paastar_cli.levels import load_level

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("kind", ["fifo", "device", "proc"])
def test_a_godot_tileset_must_be_a_regular_file(tmp_path: Path, kind: str) -> None:
    project = tmp_path / "godot"
    shutil.copytree(EXAMPLES / "godot", project)
    tres = project / "tiles" / "tileset.tres"
    tres.unlink()
    if kind == "fifo":
        os.mkfifo(tres)
    else:
        # inside the project, but a link to a device or a /proc file
        tres.symlink_to("/dev/zero" if kind == "device" else "/proc/self/environ")
    with pytest.raises(LevelError) as info:
        load_level(project / "levels" / "level.tscn")
    msg = str(info.value)
    assert "not a regular file" in msg or "outside the project" in msg, msg
    assert "\n" not in msg


def test_an_ogmo_project_that_is_a_fifo_is_never_read(tmp_path: Path) -> None:
    folder = tmp_path / "ogmo"
    shutil.copytree(EXAMPLES / "ogmo", folder)
    (folder / "example.ogmo").unlink()
    os.mkfifo(folder / "example.ogmo")
    try:
        load_level(folder / "levels" / "level.json")
    except LevelError as exc:  # refused, or read without a project: never blocked
        assert "\n" not in str(exc)
