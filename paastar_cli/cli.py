"""The command line: the Typer app, ``--version``, and the commands registered on it.

Each command lives in ``paastar_cli/commands/`` and only parses options, calls the core and
picks a reporter. Domain exceptions (:class:`~paastar_cli.errors.PaastarError`) become a
one-line ``error: ...`` on stderr and exit code 2 in the commands, and only there.
"""

from __future__ import annotations

import importlib
from typing import Annotated, Any

import typer
import typer.main
from typer.core import TyperGroup

from . import __version__
from .exitcodes import EXIT_OK

# The commands, by name: (module, function). A command's module is imported only when that
# command runs or shows its help, so ``paastar --version`` and ``paastar check --help`` do
# not load the search, the pictures or the bench harness (start-up time, issue 13; the
# test is tests/test_startup.py). The order is the order ``paastar --help`` lists them in.
COMMANDS: dict[str, tuple[str, str]] = {
    "path": ("paastar_cli.commands.path", "path"),
    "check": ("paastar_cli.commands.check", "check"),
    "config": ("paastar_cli.commands.config", "config"),
    "diff": ("paastar_cli.commands.diff", "diff"),
    "fix": ("paastar_cli.commands.fix", "fix"),
    "bench": ("paastar_cli.commands.bench", "bench"),
}
_SETTINGS: dict[str, Any] = dict(
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain click errors: "Error: ..." lines, as linters print them
)


def command_function(name: str):
    """The function behind command ``name`` (importing its module)."""
    module, attr = COMMANDS[name]
    return getattr(importlib.import_module(module), attr)


class LazyGroup(TyperGroup):
    """The root group: lists every command, builds a command's click object on first use."""

    def list_commands(self, ctx) -> list[str]:
        return [*COMMANDS, *(n for n in super().list_commands(ctx) if n not in COMMANDS)]

    def get_help_option(self, ctx):
        # Not given, click's --help is None, which Typer 0.29 coerces through pydantic (an
        # import that alone costs more than the rest of `paastar check --help`); False is a
        # bool and passes straight through.
        option = super().get_help_option(ctx)
        if option is not None and option.default is None:
            option.default = False
        return option

    def get_command(self, ctx, cmd_name: str):
        if cmd_name in COMMANDS and cmd_name not in self.commands:
            one = typer.Typer(**_SETTINGS)
            one.command(cmd_name)(command_function(cmd_name))
            command = typer.main.get_command(one)
            command.name = cmd_name
            self.commands[cmd_name] = command
        return super().get_command(ctx, cmd_name)


app = typer.Typer(
    cls=LazyGroup,
    name="paastar",
    help="Physics-aware level validator for 2D platformers (Physics-Aware A*).",
    context_settings={"help_option_names": ["-h", "--help"]},
    no_args_is_help=True,
    **_SETTINGS,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"paastar {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _root(
    # A plain bool, not Optional[bool]: Typer coerces an Optional default through pydantic,
    # whose import alone costs more than the rest of `paastar check --help` (issue 13).
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Show the version and exit."),
    ] = False,
) -> None:
    """Physics-aware level validator for 2D platformers."""




def main() -> None:
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
