"""Shared test set-up: make ``tests/`` importable so test modules can ``from helpers import ...``
(pyproject's pytest settings are not ours to change), and the one CLI runner every CLI test
uses (``cli``), with Rich's width and colour pinned the way fastapi-cli's tests pin them, so
tables and help never wrap or colour differently on another terminal."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

_TESTS = str(Path(__file__).resolve().parent)
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)

from helpers import CLI_ENV  # noqa: E402
from typer import rich_utils  # noqa: E402  (after the path set-up, as the helpers are)
from typer.testing import CliRunner, Result  # noqa: E402

from paastar_cli.cli import app  # noqa: E402

CLI_WIDTH = 200


class Cli:
    """``cli(*args)`` runs ``paastar *args`` in-process (arguments may be paths or numbers) and
    returns Click's result; ``cli.expect(code, *args)`` also asserts the exit code, with the
    output in the failure message."""

    def __init__(self) -> None:
        self.runner = CliRunner()

    def __call__(self, *args: object, env: dict[str, str] | None = None, input: str | None = None) -> Result:
        return self.runner.invoke(app, [str(a) for a in args], env={**CLI_ENV, **(env or {})}, input=input)

    def expect(self, code: int, *args: object, **kw) -> Result:
        r = self(*args, **kw)
        assert r.exit_code == code, f"paastar {' '.join(map(str, args))}: exit {r.exit_code}, want {code}\n{r.output}"
        return r


@pytest.fixture
def cli(monkeypatch: pytest.MonkeyPatch) -> Iterator[Cli]:
    """The shared CLI runner, with Rich pinned (Typer's help and our tables)."""
    monkeypatch.setattr(rich_utils, "MAX_WIDTH", CLI_WIDTH)
    monkeypatch.setattr(rich_utils, "FORCE_TERMINAL", False)
    monkeypatch.setattr(rich_utils, "COLOR_SYSTEM", None)
    yield Cli()
