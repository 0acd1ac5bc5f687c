"""``--scheduler``: each file a task on a real Dask ``LocalCluster`` of worker processes on
127.0.0.1 (no mocks). Results, findings and their order equal a run in this process (``--jobs
1``) on the examples, a bad file and part of the VGLC corpus; a bad file stays that file's
error; a worker killed mid-run loses and duplicates nothing. Skipped without Dask
(``pip install '.[test]'`` installs it)."""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed", reason="dask[distributed] not installed (pip install '.[dask]')")

from paastar_cli.cluster import client_for, run_on_cluster
from paastar_cli.commands.check import _check_one, _Job
from paastar_cli.commands.common import command_line
from paastar_cli.pipeline import CheckOptions
from paastar_cli.reporting.json_format import check_file_dict

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.txt"))
SMB = ROOT.parent / "shared" / "corpus" / "vglc" / "smb" / "levels"


def _jobs(files, **cli) -> list[_Job]:
    options = CheckOptions(cli=command_line(**cli), max_states=100_000)
    return [_Job(f, options, None) for f in files]


def _comparable(outcome) -> dict:
    """An outcome as the JSON reporter writes it, without the timings."""
    if outcome.report is None:
        return {"path": outcome.path, "error": outcome.error}
    d = check_file_dict(outcome.report, timings=False)
    return {"path": outcome.path, "warnings": outcome.warnings, "report": d}


@pytest.fixture(scope="module")
def client():
    with client_for("local", n_workers=2) as c:
        yield c


def _bad_files(tmp: Path) -> list[Path]:
    bad = tmp / "bad.txt"
    bad.write_text("S..Q\n####\n")
    return [bad, tmp / "missing.txt"]


def test_examples_and_bad_files_as_in_one_process(client, tmp_path):
    files = [*EXAMPLES[:2], *_bad_files(tmp_path), *EXAMPLES[2:]]
    jobs = _jobs(files)
    serial = [_comparable(_check_one(j)) for j in jobs]
    seen: list[tuple[int, int]] = []
    got = [
        _comparable(o)
        for o in run_on_cluster(_check_one, jobs, client, progress=lambda d, t: seen.append((d, t)))
    ]
    assert got == serial
    errors = [o for o in got if "error" in o]
    assert [Path(o["path"]).name for o in errors] == ["bad.txt", "missing.txt"]
    assert sum(1 for o in got if "report" in o and o["report"]["findings"]) >= 2
    # Progress follows the cluster: once per finished task, up to the total.
    assert seen == [(i, len(jobs)) for i in range(1, len(jobs) + 1)]


@pytest.mark.skipif(not SMB.is_dir(), reason=f"no VGLC corpus at {SMB}")
def test_corpus_levels_as_in_one_process(client):
    files = sorted(SMB.glob("*.txt"))[:2]  # 1-1 and 1-2: about 1 s each
    jobs = _jobs(files, profile="smb-small-mario", legend="vglc-smb")
    serial = [_comparable(_check_one(j)) for j in jobs]
    assert all("report" in o for o in serial)
    assert [_comparable(o) for o in run_on_cluster(_check_one, jobs, client)] == serial


def test_a_worker_killed_mid_run_loses_and_repeats_nothing(client):
    jobs = _jobs(EXAMPLES * 4)  # the same file several times: still one result each
    serial = [_comparable(_check_one(j)) for j in jobs[: len(EXAMPLES)]] * 4
    pids = client.run(os.getpid)  # worker address -> pid
    assert len(pids) == 2
    killed: list[int] = []

    def kill_one_busy_worker() -> None:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(pids[busy[0]])
                return
            time.sleep(0.01)

    done: list[int] = []
    killer = threading.Thread(target=kill_one_busy_worker)
    killer.start()
    got = [_comparable(o) for o in run_on_cluster(_check_one, jobs, client, progress=lambda d, t: done.append(d))]
    killer.join()
    assert killed, "no worker was busy to kill"
    assert got == serial
    assert done == list(range(1, len(jobs) + 1))  # each task counted once
    # The nanny restarted the killed worker: the cluster still has two, one of them new.
    deadline = time.monotonic() + 30
    while len(client.scheduler_info()["workers"]) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    after = client.run(os.getpid)
    assert killed[0] not in after.values()


def test_a_scheduler_that_is_not_there_is_a_usage_error():
    from paastar_cli.errors import UsageError

    with pytest.raises(UsageError, match="cannot connect"), client_for("tcp://127.0.0.1:9", timeout="1s"):
        pass


def test_check_scheduler_local_prints_what_jobs_1_prints(tmp_path, cli):
    bad = tmp_path / "bad.txt"
    bad.write_text("S..Q\n####\n")
    files = [*EXAMPLES, bad, *sorted((ROOT / "examples").glob("*.png"))[:2]]
    one = cli("check", *files, "--format", "json", "--jobs", "1", "--no-timings")
    dask = cli("check", *files, "--format", "json", "--scheduler", "local", "--no-timings")
    assert one.exit_code == dask.exit_code == 2, dask.output  # the bad file's error
    assert dask.stdout == one.stdout  # byte for byte
    assert dask.stderr.count("error: ") == one.stderr.count("error: ") == 1
    both = cli("check", *EXAMPLES, "--jobs", "2", "--scheduler", "local")
    assert both.exit_code == 2 and "--jobs or --scheduler" in both.stderr


def test_a_task_the_cluster_cannot_run_is_one_clear_error(client):
    from paastar_cli.cluster import ClusterError

    # int("x") raises on the worker: not a level's bad input, so the run stops with a message.
    with pytest.raises(ClusterError, match=r"x: the cluster could not run the task: ValueError"):
        list(run_on_cluster(int, ["1", "x"], client))


def test_scheduler_from_the_configuration(tmp_path, cli):
    from paastar_cli.commands.check import run_scheduler

    level = tmp_path / "levels" / "a.txt"
    level.parent.mkdir()
    level.write_text((ROOT / "examples" / "clean.txt").read_text())
    (tmp_path / "paastar.toml").write_text('scheduler = "tcp://10.0.0.1:8786"\n')
    assert run_scheduler(None, None, False, [level]) == "tcp://10.0.0.1:8786"
    assert run_scheduler("local", None, False, [level]) == "local"  # the flag wins
    assert run_scheduler(None, None, True, [level]) is None  # --no-config
    other = tmp_path / "other.toml"
    other.write_text('scheduler = "local"\n')
    assert run_scheduler(None, other, False, [level]) == "local"  # --config FILE
    # --jobs on the command line beats the configuration's scheduler (an address that does not
    # answer would fail the run): the run is the pool's.
    (tmp_path / "paastar.toml").write_text('scheduler = "tcp://127.0.0.1:9"\n')
    r = cli.expect(0, "check", level, "--jobs", "2", "--format", "json")
    assert json.loads(r.stdout)["summary"]["errors"] == 0
    (tmp_path / "paastar.toml").write_text("scheduler = 3\n")
    r = cli.expect(2, "check", level)
    assert 'scheduler: must be a Dask scheduler address or "local"' in r.stderr
