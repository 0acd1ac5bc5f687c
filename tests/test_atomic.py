"""The one atomic writer: whole or not at all, in the destination's folder, a normal file mode."""

from __future__ import annotations

import os

import pytest

from paastar_cli import atomic
from paastar_cli.atomic import normal_file_mode, write_atomic, write_bytes_atomic
from paastar_cli.errors import UsageError


def test_writes_the_bytes_with_the_umask_mode_and_leaves_no_temp(tmp_path):
    out = tmp_path / "out.csv"
    old = os.umask(0o027)
    try:
        write_bytes_atomic(out, b"a,b\n1,2\n")
    finally:
        os.umask(old)
    assert out.read_bytes() == b"a,b\n1,2\n"
    assert os.listdir(tmp_path) == ["out.csv"]
    assert out.stat().st_mode & 0o777 == 0o640  # 0666 minus the umask, not mkstemp's 0600


def test_normal_file_mode_matches_a_plain_open(tmp_path):
    plain = tmp_path / "plain"
    plain.write_text("x")
    assert plain.stat().st_mode & 0o777 == normal_file_mode()


def test_replaces_an_existing_file(tmp_path):
    out = tmp_path / "out.bin"
    out.write_bytes(b"old content that is longer")
    write_bytes_atomic(str(out), b"new")
    assert out.read_bytes() == b"new"
    assert os.listdir(tmp_path) == ["out.bin"]


def test_temp_file_is_made_in_the_destination_folder(tmp_path):
    seen = []

    def writer(fh):
        seen.append(os.path.dirname(fh.name) if isinstance(fh.name, str) else None)
        seen.append(sorted(os.listdir(tmp_path)))
        fh.write(b"x")

    write_atomic(tmp_path / "f.txt", writer)
    # While writing, the temporary file sits beside the destination (same file system).
    assert len(seen[1]) == 1 and seen[1][0].startswith(".f.txt.")


def test_failure_leaves_the_old_file_and_no_temp(tmp_path):
    out = tmp_path / "out.bin"
    out.write_bytes(b"previous")

    def broken(fh):
        fh.write(b"partial")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_atomic(out, broken)
    assert out.read_bytes() == b"previous"
    assert os.listdir(tmp_path) == ["out.bin"]


def test_interrupt_also_cleans_up(tmp_path):
    def interrupted(fh):
        fh.write(b"partial")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_atomic(tmp_path / "new.bin", interrupted)
    assert os.listdir(tmp_path) == []


def test_missing_directory_is_one_line_usage_error(tmp_path):
    with pytest.raises(UsageError) as info:
        write_bytes_atomic(tmp_path / "missing" / "f.csv", b"x", what="the CSV")
    message = str(info.value)
    assert "\n" not in message and "cannot write the CSV" in message and "does not exist" in message
    assert os.listdir(tmp_path) == []


def test_destination_that_is_a_directory(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(UsageError, match="it is a directory"):
        write_bytes_atomic(tmp_path / "d", b"x")
    assert os.listdir(tmp_path / "d") == []


def test_unwritable_directory(tmp_path, monkeypatch):
    monkeypatch.setattr(atomic.os, "access", lambda *a, **k: False)
    with pytest.raises(UsageError, match="not writable"):
        write_bytes_atomic(tmp_path / "f", b"x")
    assert os.listdir(tmp_path) == []
