# pre-commit hooks for level repositories: https://pre-commit.com
#
# `paastar-check`: `files` matches every level format paastar reads by a name of its own: text
# .txt, PNG .png, Tiled .tmx/.tmj and LDtk .ldtk/.ldtkl (a changed .ldtkl checks its level
# through its project). A .txt or .png that is not a level (a README.txt, a sprite sheet)
# would be checked as one, so:
#   * `exclude` leaves out the usual documentation and build .txt files
#     (README, LICENSE, CHANGELOG, requirements*.txt, CMakeLists.txt, ...);
#   * narrow `files:` in your .pre-commit-config.yaml to where the levels live, e.g.
#     `files: ^levels/.*\.(txt|png)$` (your `files:`/`exclude:` replace these).
# `paastar-check-godot` (.tscn) and `paastar-check-ogmo` (.json) are separate hooks because
# a Godot project's other scenes (the player, menus) and a repository's other JSON files are
# not levels: add them with `files:` narrowed to your levels, e.g. `files: ^levels/.*\.tscn$`.
# The hooks fail (exit 1) on the findings that `--fail-on` selects (default: goal, softlock)
# and (exit 2) on a file they cannot load; pass options with `args:`.
- id: paastar-check
  name: paastar check (platformer levels)
  description: Physics-aware level validation - unreachable goals, soft-locks, impossible jumps.
  entry: paastar check
  language: python
  files: (?i)\.(txt|png|tmx|tmj|ldtk|ldtkl)$
  exclude: (?i)(^|/)(readme|license|licence|copying|notice|authors|contributors|changelog|changes|history|todo|requirements[^/]*|constraints[^/]*|cmakelists|robots)\.txt$
  types: [file]
  pass_filenames: true
  require_serial: false
- id: paastar-check-godot
  name: paastar check (Godot 4 level scenes)
  description: Physics-aware validation of Godot 4 .tscn levels (narrow `files:` to your level scenes).
  entry: paastar check
  language: python
  files: (?i)\.tscn$
  types: [file]
  pass_filenames: true
  require_serial: false
- id: paastar-check-ogmo
  name: paastar check (Ogmo Editor 3 levels)
  description: Physics-aware validation of Ogmo Editor 3 .json levels (narrow `files:` to your levels).
  entry: paastar check
  language: python
  files: (?i)\.json$
  types: [file]
  pass_filenames: true
  require_serial: false
