"""Hostile Tiled maps (issue 17): bad object coordinates and tileset firstgids are one-line
LevelErrors; layer data is checked against its declared size before anything decodes it and
inflated with a cap; the files a map names must be regular files, and their content never
appears in a message."""

from __future__ import annotations

import base64
import copy
import gzip
import json
import os
import shutil
import time
import zlib
from pathlib import Path

import pytest

from paastar_cli.errors import LevelError
from paastar_cli.levels.tiled import MAX_REFERENCED_BYTES, load_tiled

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "tiled"
W, H = 30, 12  # the example map's size in tiles


@pytest.fixture
def example(tmp_path: Path) -> dict:
    shutil.copy(EXAMPLE / "tiles.tsx", tmp_path / "tiles.tsx")
    return json.loads((EXAMPLE / "level.tmj").read_text())


def write(tmp_path: Path, doc: dict, name: str = "map.tmj") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def error_of(path: Path) -> str:
    with pytest.raises(LevelError) as info:
        load_tiled(path)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith(str(path)), msg
    return msg


def test_the_example_still_loads(tmp_path: Path, example: dict) -> None:
    level = load_tiled(write(tmp_path, example))
    assert (level.width, level.height) == (W, H) and level.spawn and level.goal


@pytest.mark.parametrize(("value", "shown"), [(None, "null"), ("12", "'12'"), ([1], "a list"), ({"a": 1}, "an object"), (True, "true")])
@pytest.mark.parametrize("key", ["x", "y"])
def test_object_coordinates_that_are_not_numbers(tmp_path: Path, example: dict, key: str, value, shown: str) -> None:
    doc = copy.deepcopy(example)
    doc["layers"][2]["objects"][0][key] = value
    assert error_of(write(tmp_path, doc)).endswith(f"spawn object (id 1) has {key} {shown}, not a number")


def test_object_sizes_and_points_that_are_not_numbers(tmp_path: Path, example: dict) -> None:
    doc = copy.deepcopy(example)
    obj = doc["layers"][2]["objects"][0]
    obj.update(point=False, height=None)
    assert "has height null, not a number" in error_of(write(tmp_path, doc))
    obj.update(height=0, polygon=[{"x": None, "y": 1}])
    assert "has a point x null, not a number" in error_of(write(tmp_path, doc))


@pytest.mark.parametrize("firstgid", [None, "1", 1.5, 0, -3])
def test_tileset_firstgid_must_be_a_whole_number(tmp_path: Path, example: dict, firstgid) -> None:
    doc = copy.deepcopy(example)
    doc["tilesets"][0]["firstgid"] = firstgid
    msg = error_of(write(tmp_path, doc))
    assert f"has firstgid {firstgid!r}; Tiled's firstgid is a whole number >= 1" in msg


def encoded(data: bytes, compression: str) -> str:
    packed = {"zlib": zlib.compress, "gzip": gzip.compress, "": bytes}[compression](data)
    return base64.b64encode(packed).decode()


def with_data(example: dict, payload: str, compression: str) -> dict:
    doc = copy.deepcopy(example)
    doc["layers"][0].update(data=payload, encoding="base64", compression=compression)
    return doc


@pytest.mark.parametrize("compression", ["zlib", "gzip", ""])
def test_base64_layers_decode_to_their_declared_size(tmp_path: Path, example: dict, compression: str) -> None:
    gids = example["layers"][0]["data"]
    raw = b"".join(g.to_bytes(4, "little") for g in gids)
    good = with_data(example, encoded(raw, compression), compression)
    assert load_tiled(write(tmp_path, good)).tiles.shape == (H, W)
    short = with_data(example, encoded(raw[:-4], compression), compression)
    assert f"has {W * H - 1:,} tiles of data; {W} x {H} needs {W * H:,}" in error_of(write(tmp_path, short))


@pytest.mark.parametrize("suffix", [".tmj", ".tmx"])
@pytest.mark.parametrize("compression", ["zlib", "gzip"])
def test_a_decompression_bomb_is_refused_before_it_inflates(tmp_path: Path, example: dict, suffix: str, compression: str) -> None:
    # 40 MB of zeros (the was 400 MB: 53 s and 2.3 GB) for a 30 x 12 layer.
    payload = encoded(bytes(40_000_000), compression)
    if suffix == ".tmj":
        path = write(tmp_path, with_data(example, payload, compression))
    else:
        path = tmp_path / "map.tmx"
        path.write_text(
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<map version="1.10" orientation="orthogonal" width="{W}" height="{H}" tilewidth="16" '
            'tileheight="16" infinite="0">\n <tileset firstgid="1" source="tiles.tsx"/>\n'
            f' <layer id="1" name="collision" width="{W}" height="{H}"><data encoding="base64" '
            f'compression="{compression}">{payload}</data></layer>\n</map>\n'
        )
    start = time.perf_counter()
    msg = error_of(path)
    elapsed = time.perf_counter() - start
    assert f"its {compression} data inflates past the {W} x {H} tiles ({4 * W * H:,} bytes)" in msg
    assert elapsed < 30, elapsed  # generous on a busy machine; the point is it never inflates 40 MB


def test_corrupt_and_non_base64_data(tmp_path: Path, example: dict) -> None:
    assert "is not valid base64" in error_of(write(tmp_path, with_data(example, "***", "zlib")))
    bad = base64.b64encode(b"not zlib at all").decode()
    assert "its zlib data is corrupt" in error_of(write(tmp_path, with_data(example, bad, "zlib")))


def test_layer_sizes_must_be_whole_numbers(tmp_path: Path, example: dict) -> None:
    doc = copy.deepcopy(example)
    doc["layers"][0]["width"] = "wide"
    assert "layer 'collision' has size 'wide' x 12" in error_of(write(tmp_path, doc))


SECRET = "PAASTAR_SECRET_CONTENT_42"


@pytest.mark.parametrize("where", ["tileset", "template"])
def test_referenced_files_must_be_regular(tmp_path: Path, example: dict, where: str) -> None:
    def naming(ref: str) -> Path:
        doc = copy.deepcopy(example)
        if where == "tileset":
            doc["tilesets"][0]["source"] = ref
        else:
            doc["layers"][2]["objects"][0]["template"] = ref
        return write(tmp_path, doc, f"{where}-{abs(hash(ref))}.tmj")

    fifo = tmp_path / "fifo.tsx"
    os.mkfifo(fifo)  # opening it would block forever
    (tmp_path / "zero.tsx").symlink_to("/dev/zero")
    for ref in ("/proc/self/environ", "fifo.tsx", "zero.tsx", "/dev/null"):
        msg = error_of(naming(ref))
        assert f"{where} " in msg and "not a regular file" in msg, msg
    (tmp_path / "dir.tsx").mkdir()
    assert "is a directory" in error_of(naming("dir.tsx"))
    big = tmp_path / "big.tsx"
    with big.open("wb") as f:
        f.truncate(MAX_REFERENCED_BYTES + 1)  # sparse: costs no disk
    assert f"paastar reads at most {MAX_REFERENCED_BYTES:,} bytes" in error_of(naming("big.tsx"))


def test_a_referenced_files_content_never_appears_in_a_message(tmp_path: Path, example: dict) -> None:
    # A tileset whose attributes hold a 'secret': pytiled-parser's ValueError would quote it.
    (tmp_path / "secret.tsx").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<tileset version="1.10" name="t" tilewidth="{SECRET}" tileheight="16" tilecount="{SECRET}" columns="5"/>\n'
    )
    (tmp_path / "secret.json").write_text(f'{{"tilewidth": "{SECRET}", "oops": ')
    for ref in ("secret.tsx", "secret.json"):
        doc = copy.deepcopy(example)
        doc["tilesets"][0]["source"] = ref
        msg = error_of(write(tmp_path, doc))
        assert SECRET not in msg, msg
