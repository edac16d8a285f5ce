"""Benchmarks of studies (railvib.sweep): a speed sweep of the nominal case, cold and warm.

``speeds``: the nominal case (``nominal-soft``, 1-250 Hz, receivers at 8 m and 16 m, the full
quadrature) at :data:`SPEEDS` in one group, in this process, from an empty cache: the fastest
point builds the ground's tables, the others only what depends on their speed. Recorded in
``extra_info``: the points, the groups, each point's time (``point_seconds``, fastest first),
``first_point_s`` (the cold point, tables included) and ``new_speed_mean_s`` (the mean of the
others), and their ratio ``new_speed_over_cold`` (measured in the same run, so comparable
across machines; 0.10-0.15 at 089cdde: the pooled points run two at a time with one worker
each, so this is not the new-speed ratio of one system, ``bench_passby.py``'s
``test_passby_new_speed``, 0.08-0.09). ``speeds-warm``: the same sweep again in
the cache folder of the first (what a rerun with another output folder costs).

Run with ``python -m pytest benchmarks/bench_sweep.py --benchmark-autosave``; with
``--benchmark-disable`` (CI) the sweep shrinks to two speeds at 4-16 Hz with a coarse
quadrature and stays a plain check, in the test suite's cache folder.
"""

from __future__ import annotations

import numpy as np
import pytest

import railvib

#: The benchmarked speeds [m/s] (below 70 % of the soft ground's lowest wave speed, 78 m/s,
#: so that no point is near the critical speed).
SPEEDS = (40.0, 50.0, 60.0, 250 / 3.6, 75.0)


def _problem(benchmark):
    base = railvib.load_scenario("nominal-soft")
    if benchmark.disabled:
        return (base.updated({"run": {"f_min_hz": 4.0, "f_max_hz": 16.0}}),
                {"run.speed_m_s": [50.0, 250 / 3.6]},
                dict(nodes_per_band=2, points_per_octave=8))
    return base, {"run.speed_m_s": list(SPEEDS)}, {}


@pytest.fixture(scope="module")
def sweep_cache(tmp_path_factory, request):
    """An empty cache folder; as a plain check (CI) the suite's, whose strip table the other
    tests share (the check is the sweep, not the table)."""
    if request.config.getoption("benchmark_disable"):
        from railvib.cache import cache_directory

        return cache_directory()
    return tmp_path_factory.mktemp("sweep-cache")


def _timed_sweep(benchmark, base, axes, options, store):
    """The sweep, timed once (default workers: :func:`railvib.parallel.worker_count`); each
    point's own time is read from its file in the store."""
    import json

    from railvib.sweeps import plan_sweep, run_sweep
    from railvib.sweeps.store import POINTS_FOLDER

    plan = plan_sweep(base, axes, **options)
    dataset = benchmark.pedantic(run_sweep, (plan,), dict(store=store), rounds=1,
                                 iterations=1)
    order = [p.index for group in plan.groups() for p in group]       # as computed
    payloads = {int(path.stem.split("-")[1]): json.loads(path.read_text())
                for path in (store / POINTS_FOLDER).glob("*.json")}
    seconds = [payloads[i]["seconds"] for i in order]
    benchmark.extra_info.update(points=len(plan.points), groups=len(plan.groups()),
                                point_seconds=seconds)
    if len(seconds) > 1:
        cold, rest = seconds[0], float(np.mean(seconds[1:]))
        benchmark.extra_info.update(first_point_s=cold, new_speed_mean_s=rest,
                                    new_speed_over_cold=rest / cold)
    return dataset


def test_sweep_speeds_cold(benchmark, sweep_cache, monkeypatch, tmp_path):
    """The nominal case at five speeds, one group, from an empty cache."""
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(sweep_cache))
    base, axes, options = _problem(benchmark)
    dataset = _timed_sweep(benchmark, base, axes, options, tmp_path / "store")
    assert np.all(np.isfinite(dataset["level_total_db"]))


def test_sweep_speeds_warm(benchmark, sweep_cache, monkeypatch, tmp_path):
    """The same sweep again in the cache folder of the cold one (runs after it)."""
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(sweep_cache))
    base, axes, options = _problem(benchmark)
    railvib.sweep(base, axes, **options)          # (fills the cache if run alone)
    dataset = _timed_sweep(benchmark, base, axes, options, tmp_path / "store")
    assert np.all(np.isfinite(dataset["level_total_db"]))


def test_sweep_100_speeds_after_the_tables(benchmark, sweep_cache, tmp_path, monkeypatch):
    """The nominal case at 100 speeds from 100 to 20 m/s with ``railvib.sweep`` once the
    speed-independent tables exist (issue 9: "100 speeds in under 2 minutes after the
    tables"): an untimed sweep at 100 m/s builds them, then the timed one runs its fastest
    point here and the other 99 on the local process pool (railvib.sweeps.run.split_groups).
    ``extra_info``: ``speeds`` and ``seconds_per_speed``."""
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(sweep_cache if benchmark.disabled
                                                else tmp_path / "cache"))
    base = railvib.load_scenario("nominal-soft")
    options = {}
    speeds = np.linspace(100.0, 20.0, 100)
    if benchmark.disabled:
        # as a plain check three speeds of the other sweeps' table (4-16 Hz, coarse, up to
        # 250 km/h): the split and its reuse of the cache
        base, _, options = _problem(benchmark)
        speeds = np.array([250 / 3.6, 60.0, 50.0])
    import warnings

    with warnings.catch_warnings():          # the fastest speeds are near critical
        warnings.simplefilter("ignore", railvib.CriticalSpeedWarning)
        railvib.sweep(base, {"run.speed_m_s": [float(speeds[0])]}, **options)
        dataset = benchmark.pedantic(
            railvib.sweep, (base, {"run.speed_m_s": [float(v) for v in speeds]}),
            dict(options, store=tmp_path / "store"), rounds=1, iterations=1)
    benchmark.extra_info.update(speeds=int(speeds.size))
    if not benchmark.disabled:
        import resource

        benchmark.extra_info["seconds_per_speed"] = benchmark.stats.stats.mean / speeds.size
        # peak resident memory of this process and of the largest forked sweep process
        benchmark.extra_info["peak_memory_mib"] = (
            resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
        benchmark.extra_info["peak_worker_memory_mib"] = (
            resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0)
    assert np.all(np.isfinite(dataset["level_total_db"]))
