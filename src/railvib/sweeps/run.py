"""Running a sweep's points: in this process, on a local process pool, or on a dask cluster.

The unit of work is a group of points that share a system (:meth:`SweepPlan.groups`): one
task builds the group's :class:`~railvib.System`, has it tabulate the ground once for the
group's fastest speed (:meth:`~railvib.System.prepare` with every speed of the group), and
runs its points fastest first with :meth:`~railvib.System.with_models` and
:meth:`~railvib.System.passby`, which share the system's pipeline: its tables serve every
point. Since the tables are sized for the whole group's speeds, also when a resumed sweep
computes only some of its points, a point's numbers depend only on its group, never on where
or after what it ran. With fewer groups than local workers a group is split
(:func:`split_groups`): its first point builds the tables with every worker, then parts of
the rest run side by side on the pool and read the tables from the disk cache.

Each finished point travels back as a small payload (its band mean squares and what was
warned), through a queue, as soon as it is done: the caller stores it and shows progress per
point, and an interrupted sweep keeps every finished point.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import pickle
import queue as queue_module
import sys
import time
import traceback
import uuid
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator, Sequence

import numpy as np
from threadpoolctl import threadpool_limits

from ..cache import default_cache
from ..parallel import worker_count
from ..scenario import load_scenario
from ..system import build
from ..validation import check_integer
from .plan import critical_speed_messages, railvib_identity, recording_critical_speed

logger = logging.getLogger(__name__)

__all__ = ["GroupTask", "run_group", "execute", "split_groups"]

@dataclass(frozen=True)
class GroupTask:
    """A group's work (plain data: it travels to worker processes and dask workers).

    Attributes
    ----------
    speeds : tuple of float
        Every speed of the group [m/s], computed or not: its tables are sized for the fastest.
    points : tuple of (int, dict)
        Index and scenario mapping of each point still to compute, fastest first.
    """

    speeds: tuple
    points: tuple


#: Sections a point may change within its group (what with_models takes).
_POINT_SECTIONS = ("vehicle", "unevenness", "run")


def run_group(task: GroupTask, options: dict) -> Iterator[dict]:
    """Compute the points of one group on one system, fastest first.

    Parameters
    ----------
    task : GroupTask
    options : dict
        Keywords of :meth:`~railvib.System.passby` (the quadrature).

    Yields
    ------
    dict
        The payload of each point (see :func:`point_payload`), as it finishes.
    """
    system = None
    for index, data in task.points:
        start = time.perf_counter()
        with recording_critical_speed() as caught:
            scenario = load_scenario(data, source="sweep point")
            if system is None:
                system = build(scenario)
                system.prepare(task.speeds, **options)
            sections = {name: scenario.section(name) for name in _POINT_SECTIONS
                        if name in scenario.data}
            point_system = system.with_models(**sections)      # shares the pipeline
            if point_system.scenario.to_dict() != scenario.to_dict():
                raise RuntimeError(f"internal error: sweep point {index} is not in the group "
                                   f"of its system (please report this)")
            result = point_system.passby(speed=scenario.run("speed_m_s"), **options)
        yield point_payload(index, result, caught, time.perf_counter() - start)


def point_payload(index: int, result, caught=(), seconds: float = 0.0) -> dict:
    """What a sweep keeps of one point's pass-by: plain data (JSON- and pickle-friendly).

    ``velocity_band_quasi_static`` and ``velocity_band_dynamic`` [(m/s)^2] as nested lists
    ``[band][receiver]``; ``duration_s``, ``speed_m_s``, ``receivers_y_m``,
    ``band_centres_hz``; ``critical_speed`` (the CriticalSpeedWarning message, '' if none),
    the other ``warnings`` and the ``unevenness_extrapolation`` note; ``seconds`` taken and
    the railvib version and source fingerprint that computed it.
    """
    others = [f"{w.category.__name__}: {w.message}" for w in caught
              if str(w.message) not in critical_speed_messages(caught)]
    critical = critical_speed_messages(caught)
    return {
        "index": int(index),
        "velocity_band_quasi_static": np.asarray(result.velocity_band_quasi_static).tolist(),
        "velocity_band_dynamic": np.asarray(result.velocity_band_dynamic).tolist(),
        "duration_s": float(result.duration_s),
        "speed_m_s": float(result.speed_m_s),
        "receivers_y_m": np.asarray(result.receivers_y_m).tolist(),
        "band_centres_hz": np.asarray(result.band_centres_hz).tolist(),
        "critical_speed": critical[0] if critical else "",
        "warnings": list(dict.fromkeys(others)),
        "unevenness_extrapolation": result.metadata.get("unevenness_extrapolation") or "",
        "seconds": round(float(seconds), 3),
        **railvib_identity(),
    }


# --- in this process and on a local process pool ---------------------------------------------


def _local_workers(workers) -> int:
    return worker_count() if workers is None else check_integer("workers", workers, minimum=1)


def _fork_available() -> bool:
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def _in_process(tasks: Sequence[GroupTask], options: dict, workers: int) -> Iterator[dict]:
    previous = os.environ.get("RAILVIB_WORKERS")
    os.environ["RAILVIB_WORKERS"] = str(workers)     # a point's own pieces use the workers
    try:
        for task in tasks:
            yield from run_group(task, options)
    finally:
        if previous is None:
            os.environ.pop("RAILVIB_WORKERS", None)
        else:
            os.environ["RAILVIB_WORKERS"] = previous


def _pool_worker(tasks, results, options: dict, inner_workers: int) -> None:
    """A pool process: groups from ``tasks`` until ``None``; messages to ``results``."""
    # the pool's processes are the parallelism now; each point uses what is left, and BLAS
    # one thread: threads on top of the processes only fight for the same cores (measured,
    # two sweep processes on 2 cores with OpenBLAS's two threads each: a warm five-speed
    # sweep 19.6 s instead of 0.9 s, its points 6-10 s instead of 0.1-0.4 s)
    os.environ["RAILVIB_WORKERS"] = str(inner_workers)
    threadpool_limits(limits=1, user_api="blas")
    while (item := tasks.get()) is not None:
        number, task = item
        try:
            for payload in run_group(task, options):
                results.put(("point", payload))
        except BaseException as exc:       # reported to the parent, which stops the sweep
            results.put(("error", number, _portable(exc), traceback.format_exc()))
            return
        results.put(("done", number))


def _portable(exc: BaseException) -> BaseException:
    """The exception itself if it pickles, else a RuntimeError with its text."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:
        return RuntimeError(f"{type(exc).__name__}: {exc}")


def _on_pool(tasks: Sequence[GroupTask], options: dict, workers: int) -> Iterator[dict]:
    """Groups on ``min(workers, groups)`` forked processes, each point on ``workers // pool``.

    Written here rather than with :mod:`concurrent.futures` or :class:`multiprocessing.Pool`:
    a point may fork its own workers (:mod:`railvib.parallel`), which the daemonic processes
    of ``multiprocessing.Pool`` may not, and a failed or interrupted sweep must stop the
    other groups at once, which ``ProcessPoolExecutor`` cannot (it waits for running tasks).
    """
    size = min(workers, len(tasks))
    context = multiprocessing.get_context("fork")
    task_queue, results = context.Queue(), context.Queue()
    for number, task in enumerate(tasks):
        task_queue.put((number, task))
    for _ in range(size):
        task_queue.put(None)
    processes = [context.Process(target=_pool_worker, name=f"railvib-sweep-{i}",
                                 args=(task_queue, results, options, max(1, workers // size)))
                 for i in range(size)]
    logger.info("sweep: %d groups on %d processes", len(tasks), size)
    for process in processes:
        process.start()
    finished = 0
    try:
        while finished < len(tasks):
            try:
                message = results.get(timeout=0.5)
            except queue_module.Empty:
                dead = [p for p in processes if p.exitcode not in (None, 0)]
                if dead:
                    raise RuntimeError(f"a sweep worker process died (exit code "
                                       f"{dead[0].exitcode}); the points finished so far are "
                                       f"kept") from None
                continue
            if message[0] == "point":
                yield message[1]
            elif message[0] == "done":
                finished += 1
            else:
                _, number, exc, text = message
                logger.debug("sweep group %d failed in a worker:\n%s", number, text)
                raise exc
    finally:
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join()


def _drain(get: Callable[[float], dict], empty: type, futures) -> Iterator[dict]:
    """Yield a dask queue's payloads until every task is done and all its payloads are in.

    A task that failed raises its exception here (the points already yielded are kept by
    the caller).
    """
    received = 0
    while True:
        try:
            payload = get(0.2)
        except empty:
            if all(f.done() for f in futures):
                expected = sum(f.result() for f in futures)     # raises a task's exception
                if received >= expected:
                    return
            else:
                for future in futures:
                    if future.done() and future.status == "error":
                        future.result()                         # fail early on an error
            continue
        received += 1
        yield payload


# --- on a dask cluster -----------------------------------------------------------------------


class ClusterMismatchError(RuntimeError):
    """A dask worker runs another railvib than the client (version or source)."""


def _dask_group(task: GroupTask, options: dict, queue_name: str, environment: dict,
                identity: dict) -> int:
    """A group on a dask worker: its points go to the client through a dask Queue."""
    from distributed import Queue, get_worker

    mine = railvib_identity()
    if mine != identity:
        raise ClusterMismatchError(
            f"dask worker {get_worker().address} runs railvib {mine['railvib_version']} "
            f"(source {mine['source_fingerprint']}), the client railvib "
            f"{identity['railvib_version']} (source {identity['source_fingerprint']}): "
            f"install the same railvib on the cluster")
    # Set, not restored: threads of one worker share os.environ, and every sweep task sets
    # the same variables.
    os.environ.update(environment)
    results = Queue(queue_name)
    count = 0
    try:
        for payload in run_group(task, options):
            payload["worker"] = get_worker().address
            results.put(payload)
            count += 1
    finally:
        results.close()       # the client holds the queue until it has every payload
    return count


def _worker_environment() -> dict:
    """What a dask task sets on its worker: the client's cache folder (which must be shared
    for the tables to be shared), and one process per point (the cluster's workers are the
    parallelism; forking inside a dask worker would be unsafe)."""
    from ..cache import cache_directory

    environment = {"RAILVIB_CACHE_DIR": str(cache_directory()), "RAILVIB_WORKERS": "1"}
    if os.environ.get("RAILVIB_NO_CACHE"):
        environment["RAILVIB_NO_CACHE"] = os.environ["RAILVIB_NO_CACHE"]
    return environment


def _on_dask(tasks: Sequence[GroupTask], options: dict, client) -> Iterator[dict]:
    from distributed import Queue

    tag = uuid.uuid4().hex[:12]
    name = f"railvib-sweep-{tag}"
    results = Queue(name, client=client)
    environment, identity = _worker_environment(), railvib_identity()
    logger.info("sweep: %d groups as dask tasks on %s", len(tasks), client)
    futures = [client.submit(_dask_group, task, options, name, environment, identity,
                             key=f"railvib-sweep-{tag}-group-{i}", pure=False,
                             priority=len(task.points))
               for i, task in enumerate(tasks)]
    try:
        yield from _drain(lambda timeout: results.get(timeout=timeout), TimeoutError, futures)
    finally:
        client.cancel([f for f in futures if not f.done()])
        results.close()


# --- the dispatcher ---------------------------------------------------------------------------


def execute(tasks: Sequence[GroupTask], options: dict, *, client=None, workers=None
            ) -> Iterator[dict]:
    """Run groups of points and yield each point's payload as it finishes.

    Parameters
    ----------
    tasks : sequence of GroupTask
    options : dict
        :meth:`~railvib.System.passby` keywords.
    client : distributed.Client, optional
        Run every group as a task on this dask cluster.
    workers : int, optional
        Local processes (default :func:`railvib.parallel.worker_count`). One group, one
        worker or no ``fork``: everything runs in this process, where a point spreads its own
        pieces over the workers; otherwise the groups run on a pool of
        ``min(workers, groups)`` processes.
    """
    tasks = [task for task in tasks if task.points]
    if not tasks:
        return iter(())
    if client is not None:
        return _on_dask(tasks, options, client)
    count = _local_workers(workers)
    if count == 1 or not _fork_available():
        return _in_process(tasks, options, count)
    heads, tails = split_groups(tasks, count)
    if heads:
        return _heads_then_pool(heads, tails, options, count)
    if len(tasks) == 1:
        return _in_process(tasks, options, count)
    return _on_pool(tasks, options, count)


def split_groups(tasks: Sequence[GroupTask], workers: int
                 ) -> tuple[list[GroupTask], list[GroupTask]]:
    """Fewer groups than workers: each group's first point, then the rest in ``workers``
    interleaved parts per group.

    The first point (the fastest) builds the group's tables with every worker behind it;
    the parts then read them from the disk cache and run side by side. Each part keeps the
    whole group's ``speeds``, so that its tables, and its numbers, are the group's. Returns
    ``([], tasks)`` where splitting would not help: at least as many groups as workers, no
    group with more than one point, or no disk cache to share the tables through.

    Parameters
    ----------
    tasks : sequence of GroupTask
    workers : int

    Returns
    -------
    heads, tails : list of GroupTask
    """
    if (len(tasks) >= workers or all(len(task.points) < 2 for task in tasks)
            or not default_cache().enabled):
        return [], list(tasks)
    heads, tails = [], []
    for task in tasks:
        heads.append(GroupTask(task.speeds, task.points[:1]))
        rest = task.points[1:]
        # interleaved (points are fastest first): the parts get alike mixes of speeds
        tails += [GroupTask(task.speeds, rest[part::workers])
                  for part in range(min(workers, len(rest)))]
    return heads, tails


def _heads_then_pool(heads, tails, options, workers) -> Iterator[dict]:
    yield from _in_process(heads, options, workers)
    if len(tails) == 1:
        yield from _in_process(tails, options, workers)
    elif tails:
        yield from _on_pool(tails, options, workers)


def iterate_with_progress(items: Iterable, progress, total: int, desc: str) -> Iterable:
    """``progress(items, total=..., desc=...)`` if a progress wrapper is given."""
    return items if progress is None else progress(items, total=total, desc=desc)
