"""``--format sarif``: SARIF 2.1.0, validated against the OASIS schema in ../shared/schemas."""

from __future__ import annotations

import importlib.util
import json
import shutil
from pathlib import Path
from urllib.parse import unquote

import jsonschema  # the test extra: validates --format sarif against the schema
import pytest

from paastar_cli import __version__
from paastar_cli.analysis.rules import RULES
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SCHEMA = ROOT.parent / "shared" / "schemas" / "sarif-schema-2.1.0.json"


def sarif(cli, *args) -> tuple[dict, int]:
    r = cli(*args, "--format", "sarif")
    return json.loads(r.stdout), r.exit_code


@pytest.fixture(scope="module")
def validator():
    if not SCHEMA.is_file():
        pytest.skip(f"{SCHEMA} is absent")
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    cls = jsonschema.validators.validator_for(schema)
    assert cls is jsonschema.Draft4Validator  # the OASIS schema is draft-04
    cls.check_schema(schema)
    # FormatChecker() knows every format; the draft-04 one lacks "uri-reference", which is
    # what artifactLocation.uri uses. It checks URIs when rfc3986-validator is installed.
    return cls(schema, format_checker=jsonschema.FormatChecker())


def assert_valid(validator, doc: dict) -> None:
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    assert not errors, "\n".join(f"{list(e.absolute_path)}: {e.message}" for e in errors[:10])


@pytest.fixture
def in_examples(monkeypatch):
    monkeypatch.chdir(EXAMPLES)


@pytest.fixture
def odd_dir(tmp_path, monkeypatch):
    shutil.copy(EXAMPLES / "unreachable_platform.txt", tmp_path / "world 1#2%.txt")
    shutil.copy(EXAMPLES / "softlock_pit.txt", tmp_path / "pit.txt")
    (tmp_path / "bad.txt").write_text("..S..\n##Z##\n")
    monkeypatch.chdir(tmp_path)
    return tmp_path


CHECK_RUNS = {
    "clean": ["clean.txt"],
    "findings": ["unreachable_platform.txt", "softlock_pit.txt", "too_high.png"],
    "all-pairs": ["detour.txt", "--all-pairs"],
}


@pytest.mark.parametrize("args", CHECK_RUNS.values(), ids=CHECK_RUNS.keys())
def test_check_output_is_valid_sarif(cli, validator, in_examples, args) -> None:
    doc, _ = sarif(cli, "check", *args)
    assert_valid(validator, doc)


def test_load_errors_and_odd_names_are_valid_sarif(cli, validator, odd_dir) -> None:
    doc, code = sarif(cli, "check", "world 1#2%.txt", "bad.txt", "missing.txt", "pit.txt")
    assert code == EXIT_ERROR
    assert_valid(validator, doc)


@pytest.mark.parametrize("level", ["too_high.txt", "detour.txt"])
def test_path_output_is_valid_sarif(cli, validator, in_examples, level) -> None:
    doc, _ = sarif(cli, "path", level)
    assert_valid(validator, doc)


def test_the_validator_really_checks_uris(cli, validator) -> None:
    assert importlib.util.find_spec("rfc3986_validator"), "the test extra installs rfc3986-validator"
    doc, _ = sarif(cli, "check", EXAMPLES / "softlock_pit.txt")
    doc["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] = "a b#c#d"
    assert list(validator.iter_errors(doc)), "an invalid uri-reference passed: format checking is off"


def test_driver_and_rules(cli, in_examples) -> None:
    doc, _ = sarif(cli, "check", "clean.txt")
    assert doc["version"] == "2.1.0"
    (run,) = doc["runs"]
    driver = run["tool"]["driver"]
    assert (driver["name"], driver["version"]) == ("paastar", __version__)
    assert [r["id"] for r in driver["rules"]] == list(RULES)
    for r in driver["rules"]:
        rule = RULES[r["id"]]
        assert r["name"] == rule.name
        assert r["shortDescription"]["text"] == rule.summary
        assert r["defaultConfiguration"]["level"] == rule.level


def test_clean_run_has_no_results_and_succeeds(cli, in_examples) -> None:
    doc, code = sarif(cli, "check", "clean.txt", "clean.png")
    (run,) = doc["runs"]
    assert code == EXIT_OK
    assert run["results"] == []
    assert run["invocations"] == [{"executionSuccessful": True, "exitCode": EXIT_OK}]


def test_results_match_findings_with_1_based_regions(cli, in_examples) -> None:
    files = ["unreachable_platform.txt", "softlock_pit.txt", "too_high.png"]
    doc, code = sarif(cli, "check", *files)
    assert code == EXIT_FAIL
    (run,) = doc["runs"]
    assert run["invocations"][0] == {"executionSuccessful": True, "exitCode": EXIT_FAIL}
    rules = run["tool"]["driver"]["rules"]
    expected = [(f["path"], x) for f in json.loads(cli("check", *files, "--format", "json").stdout)["files"]
                for x in f["findings"]]
    results = run["results"]
    assert len(results) == len(expected) and results
    for res, (path, f) in zip(results, expected):
        assert rules[res["ruleIndex"]]["id"] == res["ruleId"] == f["rule"]
        assert res["level"] == f["level"] == RULES[f["rule"]].level
        assert res["message"]["text"] == f["message"]
        (loc,) = res["locations"]
        phys = loc["physicalLocation"]
        assert phys["artifactLocation"]["uri"] == path
        assert phys["region"] == {"startLine": f["cell"][1] + 1, "startColumn": f["cell"][0] + 1}
    paa003 = next(r for r in results if r["ruleId"] == "PAA003")
    assert paa003["locations"][0]["physicalLocation"] == {
        "artifactLocation": {"uri": "unreachable_platform.txt"},
        "region": {"startLine": 3, "startColumn": 4},
    }
    assert {r["ruleId"] for r in results} >= {"PAA001", "PAA002", "PAA003", "PAA004"}


def test_load_errors_are_tool_execution_notifications(cli, odd_dir) -> None:
    doc, code = sarif(cli, "check", "world 1#2%.txt", "bad.txt", "missing.txt", "pit.txt")
    assert code == EXIT_ERROR
    (run,) = doc["runs"]
    (inv,) = run["invocations"]
    assert inv["executionSuccessful"] is False and inv["exitCode"] == EXIT_ERROR
    bad, missing = inv["toolExecutionNotifications"]
    assert bad["level"] == "error"
    assert bad["message"]["text"].startswith("bad.txt:2:3: unknown character 'Z'")
    assert bad["locations"][0]["physicalLocation"] == {
        "artifactLocation": {"uri": "bad.txt"}, "region": {"startLine": 2, "startColumn": 3},
    }
    assert missing["locations"][0]["physicalLocation"] == {"artifactLocation": {"uri": "missing.txt"}}
    # the files that loaded are still reported, in the order given
    uris = [r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] for r in run["results"]]
    assert uris[0] == "world%201%232%25.txt" and unquote(uris[0]) == "world 1#2%.txt"
    assert uris[-1] == "pit.txt"
    assert not any(r["ruleId"] is None for r in run["results"])


def test_absolute_paths_outside_the_working_directory_are_file_uris(cli, tmp_path, monkeypatch) -> None:
    level = tmp_path / "lv" / "my pit.txt"
    level.parent.mkdir()
    shutil.copy(EXAMPLES / "softlock_pit.txt", level)
    monkeypatch.chdir(EXAMPLES)
    doc, _ = sarif(cli, "check", level)
    uri = doc["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
    assert uri == level.as_uri() and uri.startswith("file:///") and "%20" in uri


def test_path_without_a_route_is_one_result_at_the_goal(cli, in_examples) -> None:
    doc, code = sarif(cli, "path", "too_high.txt")
    assert code == EXIT_FAIL
    (run,) = doc["runs"]
    assert run["invocations"][0]["exitCode"] == EXIT_FAIL
    (res,) = run["results"]
    rules = run["tool"]["driver"]["rules"]
    assert res["ruleId"] == "PAA001" and rules[res["ruleIndex"]]["id"] == "PAA001"
    assert res["level"] == "error"
    assert res["locations"][0]["physicalLocation"]["region"] == {"startLine": 3, "startColumn": 15}
    assert res["relatedLocations"][0]["physicalLocation"]["region"] == {"startLine": 8, "startColumn": 2}
    assert res["message"]["text"].startswith("not traversable")


def test_path_with_a_route_has_no_results(cli, in_examples) -> None:
    doc, code = sarif(cli, "path", "detour.txt")
    assert code == EXIT_OK
    assert doc["runs"][0]["results"] == []
    assert doc["runs"][0]["invocations"][0] == {"executionSuccessful": True, "exitCode": EXIT_OK}


def test_path_search_limit_uses_the_search_limit_rule(cli, in_examples) -> None:
    doc, code = sarif(cli, "path", "detour.txt", "--max-states", "3")
    assert code == EXIT_FAIL
    (res,) = doc["runs"][0]["results"]
    assert res["ruleId"] == "PAA005" and doc["runs"][0]["tool"]["driver"]["rules"][res["ruleIndex"]]["id"] == "PAA005"
