"""The names the configuration and the command line accept, without loading levels (the
help text of ``--legend`` and ``--profile`` needs them at start-up)."""

from __future__ import annotations

from .. import presets

DEFAULT_PROFILE = "default"  # the name of the [physics] table as a profile
DEFAULT_LEGEND_NAME = "default"  # the built-in default legend, as a legend name


def legend_names() -> list[str]:
    """The legend names ``legend =`` and ``--legend`` take: ``default`` and the presets."""
    return [DEFAULT_LEGEND_NAME, *presets.LEGENDS]


def profile_names() -> list[str]:
    """The built-in profile names ``--profile`` takes (besides a configuration's own)."""
    return list(presets.PROFILES)
