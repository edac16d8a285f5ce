"""Benchmarks of the whole chain: the nominal and the heaviest pass-by, Figure 7, receptances.

The cases are the paper's example scenarios (:func:`railvib.scenario.example_scenarios`):
``nominal`` is ``nominal-soft`` (single beam, Ns = 8, 10-DOF, four cars, receivers at 8 m and
16 m); ``heaviest`` is ``two-rail-partial-jw600-soft`` (two-rail track, Ns = 8, 14-DOF,
partially correlated unevenness; issue 5 section 4; J_w = 927 costs the same).

``cold``: a new system with an empty cache (the strip table is built); ``warm``: a new system
in the same ``RAILVIB_CACHE_DIR`` as an earlier run (a second run: whatever railvib caches on
disk is read back); ``table-warm``: a new system whose cache folder holds only the strip
table of the earlier run (so everything but the table is computed); ``hot``: the same system
again (its ground transfers and rail receptances are reused); ``new speed``: the same system
at another speed (only the rail receptances of that speed are computed; the speed-independent
tables are re-sampled), and a sweep of 100 speeds after the tables. Peak resident memory of the
process (since it started) and of the timed run alone (Linux) are recorded in ``extra_info``.

Run with ``python -m pytest benchmarks/bench_passby.py --benchmark-autosave``. With
``--benchmark-disable`` (CI) the problems shrink to a few bands so that they stay plain
checks, and the warm, table-warm and hot benchmarks share one cache folder (their untimed
first runs then build the strip table once, not once each).
"""

from __future__ import annotations

import resource
import shutil
import sys

import numpy as np
import pytest

import railvib
from railvib.figures import FIGURES

#: The benchmarked cases: example scenario of each.
SCENARIOS = {"nominal": "nominal-soft", "heaviest": "two-rail-partial-jw600-soft"}
CASES = pytest.mark.parametrize("case", list(SCENARIOS))


def _scenario(case: str):
    return railvib.load_scenario(SCENARIOS[case])


def _settings(benchmark) -> dict:
    if benchmark.disabled:
        return dict(bands=(4.0, 8.0), nodes_per_band=2, points_per_octave=8)
    return dict(bands=(1.0, 250.0), nodes_per_band=8, points_per_octave=48)


def _peak_memory_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _reset_peak_memory() -> bool:
    """Reset the process's peak resident memory (Linux ``/proc/self/clear_refs``)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        with open("/proc/self/clear_refs", "w") as handle:
            handle.write("5")
    except OSError:
        return False
    return True


def _peak_memory_since_reset_mib() -> float | None:
    try:
        with open("/proc/self/status") as handle:
            for line in handle:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def _timed(benchmark, function, *args, **kwargs):
    """``function(*args, **kwargs)`` timed once, with the memory peaks in ``extra_info``."""
    reset = _reset_peak_memory()
    result = benchmark.pedantic(function, args, kwargs, rounds=1, iterations=1)
    benchmark.extra_info["peak_memory_mib"] = _peak_memory_mib()
    if reset:
        benchmark.extra_info["peak_memory_this_run_mib"] = _peak_memory_since_reset_mib()
    # forked workers (railvib.parallel): the largest one so far, shared pages included
    benchmark.extra_info["peak_worker_memory_mib"] = (
        resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0)
    return result


@pytest.fixture(scope="module")
def shared_cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("shared-cache")


@pytest.fixture
def empty_cache(benchmark, tmp_path, shared_cache_dir, monkeypatch):
    """An empty cache folder; as plain checks (``--benchmark-disable``, nothing timed) the
    module's shared one, so that the cold path (the first test here builds everything from
    nothing) runs once instead of once per case."""
    folder = shared_cache_dir if benchmark.disabled else tmp_path / "cache"
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(folder))


@pytest.fixture
def warm_cache(shared_cache_dir, monkeypatch):
    """The module's shared cache folder (what an earlier run left there is reused)."""
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(shared_cache_dir))
    return shared_cache_dir


def _passby(case, settings):
    system = railvib.build(_scenario(case))
    return system, system.passby(**settings)


def test_heaviest_is_the_issue_case():
    """The heaviest scenario is what issue 5 names: two rails, Ns = 8, 14-DOF, partial."""
    scenario = _scenario("heaviest")
    assert scenario.model_name("track") == "two-rail"
    assert scenario.model_parameters("interface")["n_strips"] == 8
    assert scenario.model_name("vehicle") == "14-dof"
    assert scenario.model_parameters("unevenness")["correlation"] == "partial"
    nominal = _scenario("nominal")
    assert (nominal.model_name("track"), nominal.model_name("vehicle")) == ("single-beam",
                                                                             "10-dof")


@CASES
def test_passby_cold(benchmark, empty_cache, case):
    """Nominal and heaviest pass-by (4 cars, 2 receivers, 1-250 Hz), strip table built."""
    system, result = _timed(benchmark, _passby, case, _settings(benchmark))
    assert np.all(np.isfinite(result.level_total_db))


@CASES
def test_passby_warm(benchmark, warm_cache, case):
    """The same as a second run: a new system, the cache folder of an earlier run."""
    settings = _settings(benchmark)
    _passby(case, settings)
    system, result = _timed(benchmark, _passby, case, settings)
    assert np.all(np.isfinite(result.level_total_db))


@CASES
def test_passby_table_warm(benchmark, warm_cache, tmp_path, monkeypatch, case):
    """The same with only the strip table cached: the cost of everything but the table."""
    settings = _settings(benchmark)
    _passby(case, settings)
    tables = sorted(path for path in warm_cache.glob("strip-table-*") if path.is_dir())
    assert tables, "the first run left no strip table in the cache"
    only_tables = tmp_path / "tables-only"
    only_tables.mkdir()
    for table in tables:
        shutil.copytree(table, only_tables / table.name)      # an entry is a folder
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(only_tables))
    system, result = _timed(benchmark, _passby, case, settings)
    assert np.all(np.isfinite(result.level_total_db))


def test_passby_hot_other_vehicle(benchmark, warm_cache):
    """Unsprung instead of 10-DOF on a system that has computed the nominal pass-by."""
    settings = _settings(benchmark)
    system, _ = _passby("nominal", settings)
    other = system.with_models(vehicle={"model": "unsprung", "n_vehicles": 4})
    result = _timed(benchmark, other.passby, **settings)
    assert np.all(np.isfinite(result.level_dynamic_db))


@CASES
def test_passby_new_speed(benchmark, warm_cache, case):
    """Another speed on a system that has run the scenario's speed (issue 9: what a sweep
    pays per speed once the speed-independent tables exist)."""
    settings = _settings(benchmark)
    system, _ = _passby(case, settings)
    result = _timed(benchmark, system.passby, speed=52.7, **settings)
    assert result.metadata["method"] == "tables"
    assert np.all(np.isfinite(result.level_total_db))


def test_passby_100_speeds(benchmark, warm_cache):
    """100 speeds from 20 to 100 m/s on the nominal system after its tables (issue 9: "100
    speeds in under 2 minutes after the tables"); the table is built for the fastest first."""
    settings = _settings(benchmark)
    # as a plain check three speeds below the critical range (a table for 100 m/s is the
    # largest of the suite's and is the benchmark's business, not the check's)
    speeds = np.linspace(60.0, 20.0, 3) if benchmark.disabled else np.linspace(100.0, 20.0, 100)
    system = railvib.build(_scenario("nominal"))
    import warnings

    with warnings.catch_warnings():          # the fastest speeds are near critical
        warnings.simplefilter("ignore", railvib.system.CriticalSpeedWarning)
        system.prepare(speeds, bands=settings["bands"],
                       nodes_per_band=settings["nodes_per_band"],
                       points_per_octave=settings["points_per_octave"])
        system.passby(speed=float(speeds[0]), **settings)      # the speed-independent tables

        def sweep():
            return [system.passby(speed=float(v), **settings) for v in speeds[1:]]

        results = _timed(benchmark, sweep)
    benchmark.extra_info["speeds"] = int(speeds.size - 1)
    assert all(r.metadata["method"] == "tables" for r in results)


def test_figure_7_data(benchmark):
    """The four panels of Figure 7: the free field beside the moving loads, both grounds, both
    roll-term models, three phases, two receivers."""
    if benchmark.disabled:
        # as a plain check two frequencies of the same computation: the figure's CI data are
        # the regression's (computing them here too would only wait for its cache entry)
        from railvib.figures.fig07 import mobilities

        response = mobilities("ci", frequency_hz=[4.0, 12.0])
        assert response.shape[-1] == 2 and np.all(np.isfinite(response))
        assert np.all(np.abs(response) > 0)
        return
    data = benchmark.pedantic(FIGURES[7].compute, ("full",), rounds=1, iterations=1)
    assert np.all(np.isfinite(data.arrays["mobility_db"]))


@pytest.mark.parametrize("state", ["cold", "warm"])
def test_two_rail_receptance_100_frequencies_soft_ground(benchmark, tmp_path, monkeypatch,
                                                         shared_cache_dir, state):
    """Moving-frame point receptance, two-rail track, Ns = 8, soft ground, 100 frequencies."""
    # as plain checks the cold state shares the warm one's folder (one 250 Hz table, not two)
    folder = shared_cache_dir if state == "warm" or benchmark.disabled else tmp_path / "cache"
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(folder))
    n = 10 if benchmark.disabled else 100
    # as a plain check up to 8 Hz: the strip table of the pass-by checks above (bands up to
    # 8 Hz, the same ground and strips) serves it; the 250 Hz table is the benchmark's
    f = np.geomspace(1.0, 8.0 if benchmark.disabled else 250.0, n)
    scenario = _scenario("heaviest")
    if state == "warm":
        railvib.build(scenario).ensure_table(2 * np.pi * f.max(), 250 / 3.6)

    def run():
        return railvib.build(scenario).track_receptance(f)

    result = benchmark.pedantic(run, rounds=1, iterations=1)
    assert result.shape == (n, 2, 2)
