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

app = typer.Typer(
    name="paastar",
    help="Physics-aware level validator for 2D platformers (Physics-Aware A*).",
    context_settings={"help_option_names": ["-h", "--help"]},
    no_args_is_help=True,
    add_completion=False,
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
