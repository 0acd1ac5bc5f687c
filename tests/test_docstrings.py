"""Every public definition of the core has a docstring (issue 9, item 6).

The core is the pipeline and what it stands on: ``pipeline.py``, ``physics.py``, ``body.py``,
``goals.py``, ``atomic.py``, ``errors.py`` and the packages ``levels/``, ``search/``,
``analysis/``, ``sim/`` and ``config/``. Public means: a module-level function or class whose
name does not start with ``_``, and a method of a public class whose name does not start
with ``_`` (dunders such as ``__init__`` are documented by their class). Nested functions are
implementation details and are not checked. Properties count as methods.

A method that overrides a documented method of a base class defined in the core (a filter's
``check``, an engine's ``path``) inherits that docstring, as :func:`inspect.getdoc` does: the
contract is written once, on the base.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "paastar_cli"
CORE_FILES = ("pipeline.py", "physics.py", "body.py", "goals.py", "atomic.py", "errors.py")
CORE_PACKAGES = ("levels", "search", "analysis", "sim", "config")


def core_modules() -> list[Path]:
    files = [PACKAGE / name for name in CORE_FILES if (PACKAGE / name).exists()]
    for package in CORE_PACKAGES:
        files.extend(sorted((PACKAGE / package).rglob("*.py")))
    return files


FUNCTIONS = (ast.FunctionDef, ast.AsyncFunctionDef)


def _base_name(node: ast.expr) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return node.attr
    if isinstance(node, ast.Subscript):  # Generic[T], Protocol[T]
        return _base_name(node.value)
    return None


def classes(sources: list[str]) -> dict[str, ast.ClassDef]:
    """Every module-level class of ``sources`` by name (the core's class names are unique
    enough for inheritance: a clash only makes a check stricter or looser by one base)."""
    found: dict[str, ast.ClassDef] = {}
    for source in sources:
        for node in ast.parse(source).body:
            if isinstance(node, ast.ClassDef):
                found.setdefault(node.name, node)
    return found


def _inherited(cls: ast.ClassDef, method: str, known: dict[str, ast.ClassDef], seen: set[str]) -> bool:
    """Whether a base of ``cls`` (in ``known``) documents ``method``."""
    for base in cls.bases:
        name = _base_name(base)
        if name is None or name in seen or name not in known:
            continue
        seen.add(name)
        parent = known[name]
        for item in parent.body:
            if isinstance(item, FUNCTIONS) and item.name == method and ast.get_docstring(item):
                return True
        if _inherited(parent, method, known, seen):
            return True
    return False


def undocumented(source: str, known: dict[str, ast.ClassDef] | None = None) -> list[str]:
    """``line: name`` of every public definition in ``source`` without a docstring."""
    tree = ast.parse(source)
    known = {**classes([source]), **(known or {})}
    missing = []
    for node in tree.body:
        if not isinstance(node, (*FUNCTIONS, ast.ClassDef)) or node.name.startswith("_"):
            continue
        if ast.get_docstring(node) is None:
            missing.append(f"{node.lineno}: {node.name}")
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if (
                    isinstance(item, FUNCTIONS)
                    and not item.name.startswith("_")
                    and ast.get_docstring(item) is None
                    and not _inherited(node, item.name, known, {node.name})
                ):
                    missing.append(f"{item.lineno}: {node.name}.{item.name}")
    return missing


def test_the_walk_sees_the_core():
    modules = core_modules()
    names = {p.relative_to(PACKAGE).as_posix() for p in modules}
    # The walk must reach into every package, or the test below would pass on nothing.
    assert {"pipeline.py", "levels/model.py", "search/astar.py", "analysis/engines.py"} <= names
    assert {"sim/simulator.py", "config/schema.py", "search/filters/base.py"} <= names


def test_the_check_finds_missing_docstrings():
    source = '''
def public(): pass
def _private(): pass
class Shown:
    """Documented."""
    def method(self): pass
    def _helper(self): pass
    def __init__(self): pass
class Bare:
    def told(self):
        """Documented."""
class Child(Shown):
    """Documented."""
    def told(self): pass
class Grandchild(Bare):
    """Documented."""
    def told(self): pass
'''
    # Child.told overrides nothing documented (Shown has no ``told``); Grandchild's is Bare's.
    assert undocumented(source) == ["2: public", "6: Shown.method", "9: Bare", "14: Child.told"]


@pytest.fixture(scope="module")
def core_classes() -> dict[str, ast.ClassDef]:
    return classes([p.read_text(encoding="utf-8") for p in core_modules()])


@pytest.mark.parametrize("path", core_modules(), ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_public_definitions_have_docstrings(path, core_classes):
    missing = undocumented(path.read_text(encoding="utf-8"), core_classes)
    assert not missing, f"{path.relative_to(PACKAGE)}: no docstring on\n  " + "\n  ".join(missing)
