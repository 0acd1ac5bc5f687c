"""Finding a level's configuration (as yamllint's ``find_project_config_filepath``): from the
level's folder up to the root, the first folder with ``paastar.toml``, or a ``pyproject.toml``
with ``[tool.paastar]``; ``paastar.toml`` wins in one folder; only the nearest file counts.
:class:`Resolver` does it for many levels (cached per folder), or uses ``--config FILE``, or
none with ``--no-config``.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import UsageError
from .merge import CommandLine, Settings, profile_names, resolve
from .reader import ConfigFile, load_config
from .schema import CONFIG_FILE, PYPROJECT


def find_config(
    start: str | Path, cwd: Path | None = None, cache: dict[Path, ConfigFile | None] | None = None
) -> ConfigFile | None:
    """The nearest configuration for a level at ``start`` (a file or a folder): walking up
    from its folder, the first ``paastar.toml``, or ``pyproject.toml`` with
    ``[tool.paastar]``."""
    start = Path(os.path.abspath(start))
    folder = start if start.is_dir() else start.parent
    seen: list[Path] = []
    found: ConfigFile | None = None
    for d in (folder, *folder.parents):
        if cache is not None and d in cache:
            found = cache[d]
            break
        seen.append(d)
        if (d / CONFIG_FILE).is_file():
            found = load_config(d / CONFIG_FILE, cwd)
            break
        if (d / PYPROJECT).is_file():
            found = load_config(d / PYPROJECT, cwd)
            if found is not None:
                break
    if cache is not None:
        for d in seen:
            cache[d] = found
    return found


class Resolver:
    """Settings for many levels: finds (and caches) each level's configuration, or uses the
    one given by ``--config``, or none with ``--no-config``."""

    def __init__(
        self, config: str | Path | None = None, isolated: bool = False, cwd: Path | None = None
    ) -> None:
        if config is not None and isolated:
            raise UsageError("give --config FILE or --no-config, not both")
        self.cwd = cwd
        self.isolated = isolated
        self.explicit: ConfigFile | None = None
        if config is not None:
            path = Path(config)
            if not path.exists():
                raise UsageError(f"--config: {path}: no such file")
            found = load_config(path, cwd)
            if found is None:
                raise UsageError(f"--config: {path}: has no [tool.paastar] table")
            self.explicit = found
        self._cache: dict[Path, ConfigFile | None] = {}

    def config_for(self, level: str | Path) -> ConfigFile | None:
        """The configuration file for ``level`` (``--config``, the nearest one, or None with
        ``--no-config``)."""
        if self.isolated:
            return None
        if self.explicit is not None:
            return self.explicit
        return find_config(level, self.cwd, self._cache)

    def resolve(self, level: str | Path, cli: CommandLine | None = None) -> Settings:
        """The :class:`Settings` of ``level``: defaults, its configuration file and the command
        line merged."""
        return resolve(level, self.config_for(level), cli)

    def profiles(self, level: str | Path, cli: CommandLine | None = None) -> tuple[str, ...] | None:
        """The profiles ``check`` runs ``level`` under when there are several, else ``None``
        (:func:`~paastar_cli.config.merge.profile_names`)."""
        return profile_names(level, self.config_for(level), cli)
