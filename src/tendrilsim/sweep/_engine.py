"""The sweep engine: batches of scenarios on a Dask cluster, chunks stored as they finish.

By default a local cluster of processes (one single-threaded worker per core) is started and
closed again; with ``scheduler="tcp://host:port"`` (or ``client=``) the same sweep runs on an
existing Dask cluster. The local workers fork from a fork server that is started first and
warms tendrilsim up while this process imports Dask and opens the store. Work goes out as
batches: a task is a contiguous range of scenario indices, sized so that there are about 8
tasks per worker thread (and at least 20 scenarios per task; the per-task overhead of Dask, a
few milliseconds, is then small against the task), the last ones smaller so that the workers
finish together, and a bounded number of tasks is in flight at any time (memory stays flat for
any sweep size). Each worker is warmed up once (tendrilsim imported, numba's kernels loaded)
before the first task. Results come back to this process, which writes each batch as one
Parquet chunk (:mod:`tendrilsim.sweep._store`); workers need no shared file system.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tendrilsim.errors import InputError
from tendrilsim.sweep._design import Design
from tendrilsim.sweep._run import Rows, cpu_seconds, run_batch, warm_up
from tendrilsim.sweep._spec import Sweep, check_size, load_sweep
from tendrilsim.sweep._store import SweepStore, manifest_for, read_sweep, schema_for

__all__ = ["EngineReport", "SweepError", "run_sweep"]

#: Dask settings of the local cluster. Its statistical profiler samples every worker thread
#: every 10 ms, and the event-loop tick (20 ms), system monitor (0.5 s) and memory monitor
#: (0.1 s) wake up often: each wake-up takes the GIL from the simulation. Measured on 2,000
#: case-1 scenarios: about 15 % of the workers' CPU for the profiler, 15-25 % of the workers' and
#: about half of this process's CPU for the rest. Nothing here reads them.
QUIET_WORKERS: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}

#: tasks per worker thread before the smaller last ones (:func:`_batches`): each task costs
#: about 6 ms in the worker's event loop and 7 ms in this process's (measured on 2 cores)
TASKS_PER_THREAD = 8
MAX_BATCH = 2000
#: fewer scenarios per task would spend more on the task and its chunk file than on the runs
MIN_BATCH = 20
INSTALL_HINT = "pip install 'tendrilsim[sweep]'"
#: what the ``sweep`` extra installs (and the engine imports)
ENGINE_MODULES = ("distributed", "pandas", "pyarrow")


class SweepError(RuntimeError):
    """The engine failed (a worker died, the cluster went away): finished chunks are kept."""


class EngineReport(dict[str, Any]):
    """Timings of the last :func:`run_sweep` (s): ``startup``, ``warm_up``, ``run``, ``tasks``,
    ``batch``, ``workers``, ``done_before`` (kept from an earlier run); ``cpu_workers`` and
    ``cpu_client``, the CPU time the run phase took in the workers and in this process."""


#: filled by every :func:`run_sweep` (the benchmark reads it)
last_report = EngineReport()


def require_engine() -> None:
    """Raise InputError naming the extra to install if dask, pandas or pyarrow is missing."""
    missing = []
    for mod in ENGINE_MODULES:
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        raise InputError(
            f"sweeps need {', '.join(missing)}, which is not installed; install it with: "
            f"{INSTALL_HINT}"
        )


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _start(workers: int | None, scheduler: str | None, client: Any) -> tuple[Any, Any, int]:
    """(client, cluster or None, worker threads)."""
    from distributed import Client, LocalCluster

    if client is not None:
        return client, None, max(1, sum(client.nthreads().values()))
    if scheduler is not None:
        try:
            c = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise InputError(
                f"--scheduler {scheduler}: cannot connect to a Dask scheduler there ({exc})"
            ) from None
        try:
            c.wait_for_workers(1, timeout=60)
        except TimeoutError:
            c.close()
            raise InputError(
                f"--scheduler {scheduler}: no worker joined the scheduler within 60 s; start "
                f"one with: dask worker {scheduler}"
            ) from None
        return c, None, max(1, sum(c.nthreads().values()))
    import dask

    n = workers or default_workers()
    method = start_fork_server()
    local = {"distributed.worker.multiprocessing-method": method, **QUIET_WORKERS}
    with dask.config.set(local):
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        )
    return Client(cluster), cluster, n


def start_fork_server() -> str:
    """Start the fork server local workers fork from, with tendrilsim warm (where there is one).

    The fork server imports :mod:`tendrilsim.sweep._preload` once, which runs a small scenario, so
    every worker forked from it starts with numba's kernels and the unit registry loaded: the
    start-up costs one warm-up in all instead of one per worker (half the CPU on two cores).
    It is started before anything else (:func:`run_sweep` and ``tendrilsim sweep`` call this
    first): its imports and warm-up (about 1.4 s on one core) then overlap this process's own
    (Dask, pandas, the sweep file, the store). Returns the multiprocessing method to use:
    ``"forkserver"``, or ``"spawn"`` without it. Does nothing if it is running already, or if
    the engine is not installed (:func:`require_engine` then says so).
    """
    import importlib.util
    import multiprocessing
    from multiprocessing import forkserver

    if "forkserver" not in multiprocessing.get_all_start_methods():  # pragma: no cover
        return "spawn"
    if any(importlib.util.find_spec(m) is None for m in ENGINE_MODULES):
        return "forkserver"
    # distributed sets its own preload list when it first starts a worker; the server is running
    # by then, with this one (without distributed imported here, which takes 0.5 s)
    forkserver.set_forkserver_preload(["distributed", "numpy", "tendrilsim.sweep._preload"])
    forkserver.ensure_running()
    return "forkserver"


def _close(client: Any, cluster: Any, own_client: bool, timeout: float = 10.0) -> None:
    try:
        if own_client:
            client.close(timeout=timeout)
        if cluster is not None:
            cluster.close(timeout=timeout)
    except Exception:  # pragma: no cover - closing after a failure is best effort
        pass


def _warm(client: Any, sweep: Sweep) -> dict[str, Any]:
    from tendrilsim import __version__

    try:
        info: dict[str, Any] = client.run(warm_up, sweep.prepared)
    except Exception as exc:
        raise InputError(
            f"the Dask workers cannot run tendrilsim ({type(exc).__name__}: {exc}); install "
            f"tendrilsim {__version__} on every worker ({INSTALL_HINT})"
        ) from None
    wrong = {w: i["version"] for w, i in info.items() if i["version"] != __version__}
    if wrong:
        w, v = next(iter(wrong.items()))
        raise InputError(
            f"worker {w} runs tendrilsim {v}, this process {__version__}: results would mix "
            "versions; install the same version on every worker"
        )
    return info


def _batches(
    ranges: list[tuple[int, int]], size: int, threads: int | None = None
) -> list[tuple[int, int]]:
    """Split the ranges into tasks of ``size`` scenarios.

    With ``threads``, the last tasks are smaller (guided): none is larger than the scenarios
    left after it shared by ``2 * threads``, nor smaller than :data:`MIN_BATCH`, so that the
    workers run out of work at about the same time instead of one waiting for the other's
    last large task (half a task on average).
    """
    left = sum(b - a for a, b in ranges)
    out = []
    for a, b in ranges:
        s = a
        while s < b:
            n = size if threads is None else max(MIN_BATCH, min(size, -(-left // (2 * threads))))
            n = min(n, b - s)
            out.append((s, s + n))
            s += n
            left -= n
    return out


def run_sweep(
    sweep: Sweep | str | Path,
    out: str | Path | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: Any = None,
    batch: int | None = None,
    yes: bool = False,
    progress: Callable[[int, int], None] | None = None,
    on_interrupt: Callable[[], None] | None = None,
) -> Any:
    """Run every scenario of a sweep on Dask; return the table (a :class:`pandas.DataFrame`).

    Parameters
    ----------
    sweep : Sweep or path
        A sweep file (see ``docs/sweeps.md``) or a :class:`Sweep` from :func:`load_sweep`.
    out : path, optional
        The sweep folder: Parquet chunks are stored there as they finish, and running the same
        sweep into the same folder again completes what is missing (after a crash, a
        ``kill -9`` or Ctrl-C). Without it, nothing is stored.
    workers : int, optional
        Worker processes of the local cluster (default: one per core).
    scheduler : str, optional
        Address of an existing Dask scheduler (``"tcp://host:port"``) instead of a local cluster.
    client : distributed.Client, optional
        An existing client to use (it is not closed).
    batch : int, optional
        Scenarios per task (default: about 8 tasks per worker thread, then smaller ones at the
        end; at least 20 and at most 2000 scenarios per task).
    yes : bool
        Allow more than a million scenarios.
    progress : callable, optional
        ``progress(done, total)`` after every stored batch (and once at the start).
    on_interrupt : callable, optional
        Called at once on Ctrl-C, before the cluster is closed (which takes seconds): where the
        command line answers the user.

    Returns
    -------
    pandas.DataFrame
        One row per scenario, sorted by ``scenario``: one column per axis (SI), ``outcome``,
        ``coils``, ``first_contact_arclength``, ``wrapped_length``, ``pull_distance``, ``error``,
        ``run_time``, ``scenario``.

    Raises
    ------
    InputError
        Invalid sweep, folder or options (before any work starts).
    SweepError
        The cluster failed during the run (chunks already stored are kept).
    KeyboardInterrupt
        On Ctrl-C, after the cluster is closed (chunks already stored are kept; a local
        cluster is given 2 s to close instead of 10).
    """
    if workers is not None and not (isinstance(workers, int) and 1 <= workers <= 1024):
        raise InputError(f"--workers: must be a whole number in 1..1024, got {workers!r}")
    if batch is not None and not (isinstance(batch, int) and 1 <= batch <= 1_000_000):
        raise InputError(f"--batch: must be a whole number in 1..1000000, got {batch!r}")
    if workers is not None and (scheduler is not None or client is not None):
        raise InputError("--workers is for the local cluster; an existing cluster has its own")
    sw = sweep if isinstance(sweep, Sweep) else load_sweep(sweep)
    check_size(sw, yes)
    if scheduler is None and client is None:
        start_fork_server()  # the workers' warm-up overlaps the rest of the preparations
    require_engine()
    import pyarrow as pa

    store = SweepStore.open(out, sw) if out is not None else None
    manifest = store.manifest if store is not None else manifest_for(sw)
    schema = schema_for(manifest)
    tables: list[Any] = []
    report = EngineReport()
    last_report.clear()
    try:
        todo = store.missing_ranges(sw.count) if store is not None else [(0, sw.count)]
        remaining = sum(b - a for a, b in todo)
        done = sw.count - remaining
        report["done_before"] = done
        if progress is not None:
            progress(done, sw.count)
        if remaining == 0:
            last_report.update(report)
            return read_sweep(store.root) if store is not None else None
        t0 = time.perf_counter()
        cl, cluster, threads = _start(workers, scheduler, client)
        stopped = False
        try:
            t1 = time.perf_counter()
            info = _warm(cl, sw)
            t2 = time.perf_counter()
            per = math.ceil(remaining / (threads * TASKS_PER_THREAD))
            size = batch or max(1, min(MAX_BATCH, max(MIN_BATCH, per)))
            ranges = _batches(todo, size, None if batch else threads)
            report.update(
                startup=t1 - t0, warm_up=t2 - t1, workers=len(info), threads=threads,
                batch=size, tasks=len(ranges),
                worker_warm_up=[i["seconds"] for i in info.values()],
            )  # fmt: skip
            c0 = cpu_seconds()
            _execute(cl, sw, ranges, threads, schema, store, tables, done, progress)
            report["run"] = time.perf_counter() - t2
            report["cpu_client"] = cpu_seconds() - c0
            try:
                after = cl.run(cpu_seconds)
                report["cpu_workers"] = sum(after[w] - info[w]["cpu"] for w in after if w in info)
            except Exception:  # pragma: no cover - a report, not a result
                pass
        except KeyboardInterrupt:
            stopped = True
            if on_interrupt is not None:
                on_interrupt()
            raise
        finally:
            _close(cl, cluster, own_client=client is None, timeout=2.0 if stopped else 10.0)
    finally:
        if store is not None:
            store.close()
        last_report.update(report)
    if store is not None:
        return read_sweep(store.root)
    table = pa.concat_tables(tables)
    return table.to_pandas().sort_values("scenario", kind="stable").reset_index(drop=True)


def _execute(
    cl: Any,
    sw: Sweep,
    ranges: list[tuple[int, int]],
    threads: int,
    schema: Any,
    store: SweepStore | None,
    tables: list[Any],
    done: int,
    progress: Callable[[int, int], None] | None,
) -> None:
    """Submit the ranges (a bounded window in flight) and store each result as it arrives."""
    import pyarrow as pa
    from distributed import as_completed

    from tendrilsim import __version__

    design = Design(sw)
    prepared = cl.scatter(sw.prepared, broadcast=True, hash=False)
    window = max(4, 4 * threads)
    pending = iter(ranges)
    meta: dict[Any, tuple[int, int, list[Any]]] = {}

    def submit() -> Any:
        try:
            a, b = next(pending)
        except StopIteration:
            return None
        rows = design.rows(a, b)
        fut = cl.submit(
            run_batch,
            prepared,
            Rows([(r.index, r.overrides) for r in rows]),
            __version__,
            pure=False,
        )
        meta[fut] = (a, b, rows)
        return fut

    first = [f for f in (submit() for _ in range(window)) if f is not None]
    queue = as_completed(first)
    try:
        for fut in queue:
            a, b, rows = meta.pop(fut)
            try:
                res = fut.result()
            except Exception as exc:
                raise SweepError(
                    f"scenarios {a}..{b - 1} failed on the cluster ({type(exc).__name__}: "
                    f"{exc}); the chunks already stored are kept, run again to continue"
                ) from exc
            if res["scenario"] != list(range(a, b)):  # pragma: no cover - a broken worker
                raise SweepError(f"scenarios {a}..{b - 1}: the worker returned other rows")
            cols: dict[str, list[Any]] = {a_.column: [] for a_ in sw.axes}
            for r in rows:
                for k, v in r.columns.items():
                    cols[k].append(v)
            # a missing value is a Parquet null (NaN in pandas), so that SQL readers skip it
            cols.update({k: [None if v != v else v for v in col] for k, col in res.items()})
            table = pa.Table.from_pydict(cols, schema=schema)
            if store is not None:
                store.write_chunk(a, b, table)
            else:
                tables.append(table)
            done += b - a
            if progress is not None:
                progress(done, sw.count)
            nxt = submit()
            if nxt is not None:
                queue.add(nxt)
    except BaseException:
        for f in list(meta):
            f.cancel()
        raise
