"""Running per-file work on a Dask cluster (``paastar check --scheduler ADDRESS``).

Each file is one task on a ``dask.distributed`` cluster; :func:`run_on_cluster` yields the
results in the order the items were given, whatever order the workers finish in, so the
output is the same as ``--jobs 1``. The work function itself decides what a bad file gives
(``check`` returns it as that file's error, so a file that fails to load stays a per-file
error and never fails the task).

* ``ADDRESS`` is a running scheduler (``tcp://host:8786``, from ``dask scheduler``), or
  ``local``: a :class:`~distributed.LocalCluster` of one single-threaded worker process per
  core of this machine, listening on 127.0.0.1 only and without a dashboard.
* A worker that dies mid-run: the scheduler reschedules its tasks on the others; a task that
  has killed ``allowed-failures`` workers comes back as ``KilledWorker`` and is submitted
  again, up to ``retries`` times, under a new key. Results are keyed by position, so none is
  lost or reported twice.
* Workers run the tasks in their own working directory and import ``paastar_cli`` there
  (and the scheduler unpickles the task graph, so it needs paastar too): start ``dask
  scheduler`` and ``dask worker`` with the same paastar installed, the workers where the
  same level paths resolve (a shared filesystem, the same checkout). A task the cluster
  cannot run is a :class:`ClusterError` (one ``error:`` line, exit 2), not a traceback.

``dask[distributed]`` is an optional dependency (the ``dask`` extra: ``pip install '.[dask]'``
in a checkout); without it
:func:`run_on_cluster` raises a :class:`~paastar_cli.errors.UsageError` saying so.
"""

from __future__ import annotations

import logging
import os
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TypeVar

from .errors import UsageError

T = TypeVar("T")
R = TypeVar("R")

LOCAL = "local"
DEFAULT_RETRIES = 3  # resubmissions of a task whose workers kept dying
CONNECT_TIMEOUT = "10s"


class ClusterError(UsageError):
    """The cluster could not run the work (not a problem of one level file)."""


def _name(item: Any) -> str:
    return str(getattr(item, "path", item))


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise UsageError(
            "--scheduler needs Dask: install paastar's 'dask' extra (pip install '.[dask]' in a "
            "checkout) or dask[distributed]"
        ) from None
    return distributed


def local_workers() -> int:
    """Worker processes of ``--scheduler local``: one per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


@contextmanager
def client_for(
    scheduler: str, n_workers: int | None = None, timeout: str = CONNECT_TIMEOUT
) -> Iterator[Any]:
    """A ``distributed.Client`` connected to ``scheduler`` (an address, or ``local``: a
    loopback :class:`~distributed.LocalCluster` of ``n_workers`` processes, default
    :func:`local_workers`), closed on exit (the local cluster too). A scheduler that does
    not answer within ``timeout`` is a :class:`~paastar_cli.errors.UsageError`."""
    distributed = _import_distributed()
    if scheduler == LOCAL:
        cluster = distributed.LocalCluster(
            n_workers=n_workers or local_workers(),
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            scheduler_port=0,
            dashboard_address=None,
            # No dashboard; the scheduler's small HTTP endpoint (health checks) on a free
            # loopback port rather than 8787, which another cluster may hold.
            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            silence_logs=logging.ERROR,
        )
        try:
            with distributed.Client(cluster) as client:
                yield client
        finally:
            cluster.close()
        return
    try:
        client = distributed.Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        raise UsageError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
    with client:
        yield client


def run_on_cluster(
    func: Callable[[T], R],
    items: Sequence[T],
    scheduler: str | Any,
    progress: Callable[[int, int], None] | None = None,
    retries: int = DEFAULT_RETRIES,
    n_workers: int | None = None,
) -> Iterator[R]:
    """``func`` over ``items`` as tasks on a Dask cluster, yielded in input order.

    ``scheduler``: an address, ``"local"``, or an existing ``distributed.Client``.
    ``progress(done, total)`` is called as tasks finish on the cluster (in any order).
    An exception raised by ``func`` is raised here, as with ``--jobs``."""
    if not isinstance(scheduler, str):
        yield from _run(scheduler, func, items, progress, retries)
        return
    with client_for(scheduler, n_workers) as client:
        yield from _run(client, func, items, progress, retries)


def _run(client, func, items, progress, retries) -> Iterator:
    distributed = _import_distributed()
    from distributed.scheduler import KilledWorker

    total = len(items)
    run_id = uuid.uuid4().hex[:12]
    attempts = [0] * total

    def submit(i: int):
        # pure=False and a unique key: equal items are still two tasks, two results.
        return client.submit(func, items[i], key=f"paastar-{run_id}-{i}-{attempts[i]}", pure=False)

    futures = {submit(i): i for i in range(total)}
    pending = distributed.as_completed(list(futures))
    results: dict[int, Any] = {}
    next_out = 0
    done = 0
    for fut in pending:
        i = futures.pop(fut)
        try:
            value = fut.result()
        except KilledWorker:
            if attempts[i] >= retries:
                raise ClusterError(
                    f"{_name(items[i])}: the task killed {retries + 1} rounds of workers; giving up"
                ) from None
            attempts[i] += 1
            again = submit(i)
            futures[again] = i
            pending.add(again)
            continue
        except Exception as exc:  # noqa: BLE001 - any failure of the cluster is one clear line
            # Not bad input (the work function returns that as the file's result): the
            # cluster could not run the task, most often because the scheduler or a worker
            # lacks paastar or runs another version of it.
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            raise ClusterError(
                f"{_name(items[i])}: the cluster could not run the task: "
                f"{type(exc).__name__}: {first} (do the scheduler and every worker have this "
                "paastar installed?)"
            ) from None
        finally:
            fut.release()
        results[i] = value
        done += 1
        if progress is not None:
            progress(done, total)
        while next_out in results:
            yield results.pop(next_out)
            next_out += 1


__all__ = ["LOCAL", "ClusterError", "client_for", "local_workers", "run_on_cluster"]
