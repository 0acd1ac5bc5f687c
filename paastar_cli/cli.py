"""The command line: the Typer app, ``--version``, and the commands registered on it.

Each command lives in ``paastar_cli/commands/`` and only parses options, calls the core and
picks a reporter. Domain exceptions (:class:`~paastar_cli.errors.PaastarError`) become a
one-line ``error: ...`` on stderr and exit code 2 in the commands, and only there.

Whatever else escapes a command is handled here, once, by :class:`PaastarGroup` (the way
linters do: ruff and flake8 never show a user a traceback they did not ask for): a usage
error from Click is one ``error: ...`` line with the valid range and exit code 2; any other
exception is a bug and gives one ``internal error: ...`` line and exit code 3
(``EXIT_INTERNAL``), never 1, which CI would read as "the level has problems". ``--debug``
(anywhere on the command line) adds the traceback; Ctrl-C exits 130.
"""

from __future__ import annotations

import importlib
import os
import sys
import traceback
from typing import Annotated, Any

import typer
import typer.main
from typer.core import TyperGroup

from . import __version__, memory
from .errors import DEBUG_ENV, debug_enabled, internal_error_line
from .exitcodes import EXIT_ERROR, EXIT_INTERNAL, EXIT_OK

DEBUG_FLAG = "--debug"
MAX_MEMORY_FLAG = "--max-memory"
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it


def _usage_line(exc: Any) -> str:
    """Click's message as one ``error:`` line, with the valid range of a numeric option.

    Typer (0.29: its own copy of Click, pydantic coercion) keeps an option's ``min=``/``max=``
    on the parameter; Click's range types keep them on ``param.type``."""
    text = " ".join(exc.format_message().split()).rstrip(".").replace(": Input should", ": it should")
    param = getattr(exc, "param", None)
    bounds = [(getattr(o, "min", None), getattr(o, "max", None)) for o in (param, getattr(param, "type", None))]
    lo, hi = next(((a, b) for a, b in bounds if a is not None or b is not None), (None, None))
    if lo is not None and hi is not None:
        text += f" (valid: {lo} to {hi})"
    elif lo is not None:
        text += f" (valid: at least {lo})"
    elif hi is not None:
        text += f" (valid: at most {hi})"
    ctx = getattr(exc, "ctx", None)
    if ctx is not None:
        text += f"; see '{ctx.command_path} -h'"
    return f"error: {text[0].lower() + text[1:] if text else 'bad usage'}"


def _take_max_memory(argv: list[str], cut: int) -> tuple[list[str], str | None]:
    """``--max-memory SIZE`` / ``--max-memory=SIZE`` from anywhere before ``--``."""
    out: list[str] = []
    value: str | None = None
    i = 0
    while i < len(argv):
        a = argv[i]
        if i < cut and a == MAX_MEMORY_FLAG:
            if i + 1 >= len(argv):
                raise ValueError(f"{MAX_MEMORY_FLAG} needs a size such as 2G")
            value = argv[i + 1]
            i += 2
            continue
        if i < cut and a.startswith(MAX_MEMORY_FLAG + "="):
            value = a.split("=", 1)[1]
        else:
            out.append(a)
        i += 1
    return out, value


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


class PaastarGroup(LazyGroup):
    """The root command: runs Click in non-standalone mode so that every way out — a usage
    error, a bug, Ctrl-C — goes through one place and becomes one line and an exit code."""

    def main(self, args: Any = None, prog_name: Any = None, complete_var: Any = None,
             standalone_mode: bool = True, **extra: Any) -> Any:
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode, **extra)
        argv = list(sys.argv[1:] if args is None else args)
        cut = argv.index("--") if "--" in argv else len(argv)
        debug = DEBUG_FLAG in argv[:cut] or debug_enabled()
        argv = [a for i, a in enumerate(argv) if not (i < cut and a == DEBUG_FLAG)]
        try:
            argv, max_memory = _take_max_memory(argv, cut)
            budget = memory.parse_size(max_memory) if max_memory is not None else memory.budget()
        except ValueError as exc:
            typer.echo(f"error: {exc}", err=True)
            sys.exit(EXIT_ERROR)
        saved = {k: os.environ.get(k) for k in (DEBUG_ENV, memory.ENV)}
        if debug:
            os.environ[DEBUG_ENV] = "1"  # commands and --jobs workers show tracebacks too
        os.environ[memory.ENV] = str(budget)  # the pipeline's estimates, and --jobs workers
        try:
            with memory.AddressSpaceLimit(budget):
                code = self._run(argv, prog_name, complete_var, debug, **extra)
            sys.exit(code)
        finally:  # in-process callers (tests) get their environment back
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v

    def _run(self, argv: list[str], prog_name: Any, complete_var: Any, debug: bool, **extra: Any) -> int:
        """Run the command; every way out becomes an exit code (and at most one line)."""
        try:
            rv = super().main(argv, prog_name, complete_var, standalone_mode=False, **extra)
        except typer.TyperException as exc:  # Click's usage errors (Typer's copy of Click)
            if type(exc).__name__ == "NoArgsIsHelpError":  # bare `paastar`: the help
                exc.show()
                return EXIT_ERROR
            typer.echo(_usage_line(exc), err=True)
            return EXIT_ERROR
        except (typer.Abort, KeyboardInterrupt):
            typer.echo("error: interrupted", err=True)
            return EXIT_INTERRUPTED
        except MemoryError:  # past the address-space cap: a clean refusal, never the OOM killer
            typer.echo(
                f"error: out of memory within the --max-memory budget of "
                f"{memory.show_size(memory.budget())}; raise --max-memory, or lower --factor",
                err=True,
            )
            return EXIT_ERROR
        except Exception as exc:  # noqa: BLE001 - this is the one place for bugs
            if debug:
                traceback.print_exception(exc, file=sys.stderr)
            typer.echo(internal_error_line(exc), err=True)
            return EXIT_INTERNAL
        return rv if isinstance(rv, int) else EXIT_OK


app = typer.Typer(
    cls=PaastarGroup,
    name="paastar",
    help="Physics-aware level validator for 2D platformers (Physics-Aware A*).\n\n"
    "--max-memory SIZE (anywhere on the command line): memory budget per process beyond "
    "start-up, e.g. 2G or 1500M [default: half the machine's memory]. A level estimated over "
    "it is refused with the estimate; the address space is capped at it.",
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
    # Plain bools, not Optional[...] or str: Typer coerces those defaults through pydantic,
    # whose import alone costs more than the rest of `paastar check --help` (issue 13). That is
    # also why --max-memory is no Typer option: PaastarGroup takes it off the command line
    # before Click parses it, and the group's help text documents it.
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Show the version and exit."),
    ] = False,
    debug: Annotated[
        bool,
        typer.Option(
            DEBUG_FLAG,
            help="On an internal error (exit code 3), also show the traceback. Accepted "
            "anywhere on the command line.",
        ),
    ] = False,
) -> None:
    """Physics-aware level validator for 2D platformers."""


def main() -> None:
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
