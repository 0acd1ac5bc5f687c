"""The command line: the Typer app, ``--version``, and the commands registered on it.

Each command lives in ``paastar_cli/commands/`` and only parses options, calls the core and
picks a reporter. Domain exceptions (:class:`~paastar_cli.errors.PaastarError`) become a
one-line ``error: ...`` on stderr and exit code 2 in the commands, and only there.
"""

from __future__ import annotations

from typing import Annotated, Optional

import typer

from . import __version__
from .commands import bench as bench_cmd
from .commands import check as check_cmd
from .commands import config as config_cmd
from .commands import diff as diff_cmd
from .commands import fix as fix_cmd
from .commands import path as path_cmd
from .exitcodes import EXIT_OK


def _readable_help() -> None:
    """Help shows metavars a person reads (``LEVEL...``, ``X,Y``, ``TEXT``), not Python
    types (``<list[Path]>``, ``<str>``): an argument with a metavar shows only it, and a
    parameter without one shows click's type names."""
    import re

    from typer import core

    names = {"str": "TEXT", "int": "INTEGER", "float": "NUMBER", "Path": "PATH", "bool": "BOOLEAN"}
    plain = core._TyperParameter.display_type

    def display_type(self, ctx):
        label = plain(self, ctx).strip("<>")
        inner = re.fullmatch(r"list\[(.*)\]", label)
        label = inner.group(1) if inner else label
        return names.get(label, label.upper())

    def argument_type(self, ctx):
        return None if self.metavar is not None else display_type(self, ctx)

    def usage_name(self):  # click's convention: LEVEL... required, [LEVEL]... optional
        name = self.display_name_raw
        if self.nargs != 1 and not name.endswith("..."):
            name += "..."
        return name if self.required else f"[{name}]"

    core._TyperParameter.display_type = display_type  # type: ignore[method-assign]
    core.TyperArgument.display_type_rich = argument_type  # type: ignore[method-assign]
    core.TyperArgument._usage_display_name = usage_name  # type: ignore[method-assign]


_readable_help()

app = typer.Typer(
    name="paastar",
    help="Physics-aware level validator for 2D platformers (Physics-Aware A*).",
    context_settings={"help_option_names": ["-h", "--help"]},
    no_args_is_help=True,
    add_completion=True,  # --install-completion / --show-completion (bash, zsh, fish, PowerShell)
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain click errors: "Error: ..." lines, as linters print them
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"paastar {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _root(
    version: Annotated[
        Optional[bool],
        typer.Option("--version", callback=_version, is_eager=True, help="Show the version and exit."),
    ] = None,
) -> None:
    """Physics-aware level validator for 2D platformers."""


app.command("path")(path_cmd.path)
app.command("check")(check_cmd.check)
app.command("config")(config_cmd.config)
app.command("diff")(diff_cmd.diff)
app.command("fix")(fix_cmd.fix)
app.command("bench")(bench_cmd.bench)


def main() -> None:
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
