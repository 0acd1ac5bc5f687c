"""``paastar fix``: write a repaired copy of a level (issue 16)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ..errors import PaastarError, UsageError
from ..exitcodes import EXIT_FAIL, EXIT_OK
from ..levels import split_level_name
from ..pipeline import CheckOptions, fix_file
from .check import check, fail_on_categories
from .common import MODEL_OPTIONS, echo_warnings, fail, options_of, shared_options


@options_of(check, MODEL_OPTIONS)
def fix(
    level_file: Annotated[Path, typer.Argument(metavar="LEVEL", help="A text, PNG, Tiled, Ogmo, LDtk or Godot 4 level (written back in its own format).", show_default=False)],
    write: Annotated[
        Path | None, typer.Option("--write", "-o", help="Write the repaired level here (never over LEVEL).")
    ] = None,
    in_place: Annotated[bool, typer.Option("--in-place", help="Overwrite LEVEL itself with the repaired level.")] = False,
    unreachable: Annotated[
        bool, typer.Option("--unreachable", help="Also repair every unreachable platform, not only what fails the run.")
    ] = False,
    fail_on: Annotated[
        list[str] | None,
        typer.Option("--fail-on", help="Findings to repair: goal, softlock, unreachable [default: the configuration's, else goal,softlock]."),
    ] = None,
    **model: Any,
) -> None:
    """Repair a level: apply, one finding after another, the first suggestion of `check
    --suggest` (the fewest tile edits that remove the finding and make no new one), and
    write the result to --write OUT (or over LEVEL with --in-place), whole or not at all.

    Exit code 0 when the written level passes, 1 when some finding is left (the edits that
    were found are still written), 2 for usage errors and bad input. Nothing is written when
    no edit was found.
    """
    from ..atomic import write_bytes_atomic

    try:
        if in_place and write is not None and write.resolve() not in (level_file.resolve(), split_level_name(level_file)[0].resolve()):
            raise UsageError("give --write OUT or --in-place, not both")
        if not in_place and write is None:
            raise UsageError("give --write OUT (or --in-place to overwrite LEVEL)")
        # ``world.ldtk#Level_0`` names a level inside a file: that file is what is written
        # over with --in-place, and what --write must not name.
        source_file = split_level_name(level_file)[0]
        out = source_file if in_place else write
        assert out is not None
        if not in_place and source_file.exists() and out.resolve() == source_file.resolve():
            raise UsageError(f"{out}: refusing to overwrite the input level (give --in-place to do that)")
        if not out.parent.is_dir():  # before the search, not after it
            raise UsageError(f"{out}: cannot write the repaired level: directory {out.parent} does not exist")
        # The model options are check's own (options_of): profile, physics, moves (ladders'
        # climb speed, drop-through, wrap, springs), legend, markers, settings files, arcs.
        cli = shared_options(model, fail_on=fail_on_categories(fail_on), spawn=model["spawn"], goal=model["goal"])
        options = CheckOptions(
            cli=cli, config=model["config"], no_config=model["no_config"], all_pairs=model["all_pairs"],
            trajectory=model["trajectory"], margin=model["margin"], suggest=True, suggest_unreachable=unreachable,
        )
        result, data = fix_file(level_file, options)
        echo_warnings(result.warnings)
        for message, sug in result.applied:
            typer.echo(f"{level_file}: {sug.describe()}  ({sug.cost} tile(s), fixes {', '.join(sug.fixes)}; "
                       f"{'verified' if sug.verified else 'not verified'} in the simulator) for: {message}")
        for message, why in result.unfixed:
            typer.echo(f"{level_file}: not repaired: {message}: {why}")
        if data is None:
            typer.echo(f"{level_file}: nothing to write" + (" (no edit found)" if result.unfixed else " (nothing to repair)"))
        else:
            write_bytes_atomic(out, data, what="the repaired level")
            left = "passes" if not result.failing else "still fails"
            typer.echo(f"wrote {out}: {len(result.edits)} tile edit(s); the repaired level {left}")
    except PaastarError as exc:
        raise fail(exc) from None
    raise typer.Exit(EXIT_FAIL if result.failing or result.unfixed else EXIT_OK)
