"""railvib.sweep: the Dataset, its numbers against single pass-bys, local processes, resuming.

Two kinds of test:

* control flow (layout, store, resume, interruption, the critical-speed warning) with a stand-in
  for the group computation (``railvib.sweeps.run.run_group``) that makes a synthetic result per
  point from its scenario, so they cost milliseconds;
* real pass-bys on the cheap membrane test ground (railvib.testing.track_contract.MembraneStrips:
  no strip table, ~1 s per new speed at 4-16 Hz with a coarse quadrature), which check that a
  sweep point is exactly the pass-by of its scenario and that the numbers do not depend on the
  process a point ran in.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import railvib
from railvib.plugins import ModelEntry, get_registry
from railvib.sweeps import SweepError, plan_sweep, run
from railvib.sweeps.store import MANIFEST, POINTS_FOLDER
from railvib.testing.track_contract import MembraneStrips
from sweep_stand_in import install_stand_in, synthetic_result

QUADRATURE = dict(nodes_per_band=2, points_per_octave=8)
#: Results computed twice by the same code from the same inputs agree to round-off; 1e-9 dB
#: is what the issue asks of "where a point ran".
SAME_DB = 1e-9


def small_base(**run_changes):
    return railvib.default_scenario().updated(
        {"run": dict({"f_min_hz": 4.0, "f_max_hz": 16.0, "receivers_y_m": [8.0, 16.0]},
                     **run_changes)})


@pytest.fixture
def computed(monkeypatch):
    """The indexes of the points the stand-in computed, in order (in-process sweeps only)."""
    return install_stand_in(monkeypatch)


def test_the_dataset_is_labelled_with_axes_receivers_bands_and_units(computed):
    axes = {"run.speed_m_s": [40.0, 60.0, 50.0], "unevenness.correlation": ["full", "none"]}
    ds = railvib.sweep(small_base(), axes, workers=1, **QUADRATURE)
    assert ds["level_total_db"].dims == ("speed_m_s", "correlation", "receiver", "band")
    assert ds.sizes == {"speed_m_s": 3, "correlation": 2, "receiver": 2, "band": 7}
    np.testing.assert_array_equal(ds["speed_m_s"], [40.0, 60.0, 50.0])   # as given
    assert list(ds["correlation"].values) == ["full", "none"]
    np.testing.assert_array_equal(ds["receiver"], [8.0, 16.0])
    np.testing.assert_array_equal(ds["band"], [4, 5, 6.3, 8, 10, 12.5, 16])
    np.testing.assert_allclose(ds["band_centre_hz"], 10 ** (np.arange(6, 13) / 10), rtol=1e-12)
    assert ds["speed_m_s"].attrs == {"scenario_key": "run.speed_m_s", "units": "m/s",
                                     "long_name": "swept scenario key run.speed_m_s"}
    assert ds["level_total_db"].attrs["units"] == "dB re 1e-9 m/s"
    assert ds["velocity_band_dynamic"].attrs["units"] == "(m/s)^2"
    assert ds["receiver"].attrs["units"] == "m" and ds["band"].attrs["units"] == "Hz"
    # every point where it belongs, as the single result of its scenario gives it
    for speed in (40.0, 60.0, 50.0):
        for correlation in ("full", "none"):
            scenario = small_base(speed_m_s=speed).updated(
                {"unevenness": {"correlation": correlation}})
            expected = synthetic_result(scenario)
            got = ds.sel(speed_m_s=speed, correlation=correlation)
            np.testing.assert_array_equal(got["velocity_band_dynamic"].values,
                                          expected.velocity_band_dynamic.T)
            np.testing.assert_array_equal(got["level_total_db"].values,
                                          expected.level_total_db.T)
            assert float(got["duration_s"]) == expected.duration_s
    assert ds.attrs["railvib_version"] == railvib.__version__
    assert ds.attrs["sweep_fingerprint"] == plan_sweep(small_base(), axes,
                                                       **QUADRATURE).fingerprint
    assert railvib.load_scenario(__import__("tomllib").loads(ds.attrs["base_scenario"])
                                 ).to_dict() == small_base().to_dict()
    assert json.loads(ds.attrs["sweep_axes"])[1] == ["unevenness.correlation", ["full", "none"]]
    # one group (only speed and unevenness change), fastest first
    assert computed == [2, 3, 4, 5, 0, 1]


def test_the_dataset_round_trips_through_netcdf_and_a_tidy_table(computed, tmp_path):
    import xarray as xr

    from railvib.labelled import dataset_to_dataframe

    ds = railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0],
                                      "track.pad_stiffness": [5e8, 1e9]}, mode="zip",
                       workers=1)
    assert ds["level_total_db"].dims == ("speed_m_s", "receiver", "band")
    np.testing.assert_array_equal(ds["pad_stiffness"], [5e8, 1e9])
    assert ds["pad_stiffness"].dims == ("speed_m_s",)
    path = tmp_path / "sweep.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    xr.testing.assert_identical(xr.load_dataset(path, engine="h5netcdf"), ds)
    table = dataset_to_dataframe(ds)
    assert len(table) == 2 * 2 * 7
    assert {"speed_m_s", "pad_stiffness", "receiver_y_m", "band_nominal_hz",
            "level_total_db"} <= set(table.columns)


def test_points_near_the_critical_speed_warn_once_and_are_recorded(computed):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 100.0, 120.0]}, workers=1)
    critical = [w for w in caught if issubclass(w.category, railvib.CriticalSpeedWarning)]
    assert len(critical) == 1
    assert "2 of 3 sweep points" in str(critical[0].message)
    np.testing.assert_array_equal(ds["critical_speed"], [False, True, True])
    assert "100, 120 m/s" in ds.attrs["critical_speed_warning"]


# --- the store: resuming, refusing ---------------------------------------------------------------


AXES = {"run.speed_m_s": [40.0, 60.0], "track.pad_stiffness": [5e8, 1e9],
        "unevenness.correlation": ["full", "none"]}


def test_a_resumed_sweep_computes_only_the_points_it_lacks(computed, tmp_path):
    store = tmp_path / "store"
    first = railvib.sweep(small_base(), AXES, store=store, workers=1)
    assert len(computed) == 8 and len(list((store / POINTS_FOLDER).glob("*.json"))) == 8
    computed.clear()
    again = railvib.sweep(small_base(), AXES, store=store, workers=1)
    assert computed == []                               # everything was stored
    assert again.identical(first)
    # lose three points: 60 m/s, pad 5e8, "none" (index 5) and both 40 m/s points with pad
    # 1e9 (2 and 3), as if the first run had been interrupted
    for index in (5, 2, 3):
        (store / POINTS_FOLDER / f"point-{index:06d}.json").unlink()
    computed.clear()
    resumed = railvib.sweep(small_base(), AXES, store=store, workers=1)
    assert sorted(computed) == [2, 3, 5]
    assert resumed.identical(first)


def test_a_group_is_tabulated_once_for_all_its_speeds_even_when_resumed(monkeypatch,
                                                                          tmp_path):
    """System.prepare gets every speed of the group (so the tables are sized for its fastest,
    computed or not), once per group; all points of a group share its pipeline."""
    from railvib.system import System

    prepared, pipelines = [], []

    def prepare(self, speeds, bands=None, **options):
        prepared.append(sorted(speeds))

    def passby(self, *, speed, **options):
        pipelines.append((self.scenario.model_parameters("track")["pad_stiffness"],
                          id(self.pipeline)))
        return synthetic_result(self.scenario)

    monkeypatch.setattr(System, "prepare", prepare)
    monkeypatch.setattr(System, "passby", passby)
    store = tmp_path / "store"
    railvib.sweep(small_base(), AXES, workers=1, store=store)
    assert prepared == [[40.0, 60.0], [40.0, 60.0]]
    assert len(set(pipelines)) == 2 and len(pipelines) == 8      # one pipeline per group
    for index in (2, 3):                 # only 40 m/s points of the pad-1e9 group are lost
        (store / POINTS_FOLDER / f"point-{index:06d}.json").unlink()
    prepared.clear()
    railvib.sweep(small_base(), AXES, workers=1, store=store)
    assert prepared == [[40.0, 60.0]]


def test_an_interrupted_sweep_keeps_its_finished_points(monkeypatch, tmp_path):
    store = tmp_path / "store"
    done = []

    def failing_group(task, options):
        for index, data in task.points:
            if len(done) == 3:
                raise KeyboardInterrupt
            done.append(index)
            yield run.point_payload(index, synthetic_result(railvib.load_scenario(data)))

    monkeypatch.setattr(run, "run_group", failing_group)
    with pytest.raises(KeyboardInterrupt):
        railvib.sweep(small_base(), AXES, store=store, workers=1)
    kept = sorted(int(p.stem.split("-")[1]) for p in (store / POINTS_FOLDER).glob("*.json"))
    assert kept == sorted(done)


def test_a_store_refuses_another_sweep_another_version_and_a_foreign_folder(computed,
                                                                             tmp_path):
    store = tmp_path / "store"
    railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store, workers=1)
    with pytest.raises(SweepError, match="holds the points of another sweep"):
        railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 61.0]}, store=store, workers=1)
    with pytest.raises(SweepError, match="holds the points of another sweep"):
        railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store, workers=1,
                      points_per_octave=24)
    manifest = json.loads((store / MANIFEST).read_text())
    (store / MANIFEST).write_text(json.dumps(dict(manifest, railvib_version="0.0.1")))
    with pytest.raises(SweepError, match=r"computed by railvib 0.0.1, this is railvib "):
        railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store, workers=1)
    (store / MANIFEST).write_text(json.dumps(dict(manifest, source_fingerprint="abc")))
    with pytest.raises(SweepError, match="computed by other railvib source code"):
        railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store, workers=1)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(SweepError, match="is not empty and holds no railvib sweep"):
        railvib.sweep(small_base(), {"run.speed_m_s": [40.0]}, store=foreign, workers=1)
    assert sorted(p.name for p in foreign.iterdir()) == [".sweep.lock", "notes.txt"]


def test_a_second_sweep_on_a_held_store_is_refused(computed, tmp_path):
    from filelock import FileLock

    store = tmp_path / "store"
    store.mkdir()
    with FileLock(str(store / ".sweep.lock")):
        with pytest.raises(SweepError, match="another railvib sweep is writing to"):
            railvib.sweep(small_base(), {"run.speed_m_s": [40.0]}, store=store, workers=1)


def test_a_damaged_point_file_is_computed_again(computed, tmp_path, caplog):
    store = tmp_path / "store"
    first = railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store,
                          workers=1)
    (store / POINTS_FOLDER / "point-000000.json").write_text('{"index": 0, "velocity')
    computed.clear()
    again = railvib.sweep(small_base(), {"run.speed_m_s": [40.0, 60.0]}, store=store,
                          workers=1)
    assert computed == [0]
    assert "ignoring the unreadable or foreign point file" in caplog.text
    assert again.identical(first)


# --- real pass-bys on the membrane test ground -------------------------------------------------


@pytest.fixture(scope="module")
def membrane_base():
    """The nominal chain on the membrane test ground (registered for this module only)."""
    registry = get_registry()
    registry.add(ModelEntry("interface", "membrane-sweep-test",
                            lambda soil, **params: MembraneStrips(**params), "tests"))
    yield small_base(receivers_y_m=[8.0]).updated(
        {"interface": {"model": "membrane-sweep-test", "wave_speed": 110.0,
                       "loss_factor": 0.1},
         "vehicle": {"model": "10-dof", "n_vehicles": 2}})
    del registry._entries["interface"]["membrane-sweep-test"]


@pytest.fixture
def no_disk_cache(monkeypatch):
    """Every number computed afresh (nothing read from an earlier run's cache)."""
    monkeypatch.setenv("RAILVIB_NO_CACHE", "1")


def test_every_point_is_the_pass_by_of_its_scenario(membrane_base, no_disk_cache, caplog):
    """The fastest point of a group is exactly the pass-by of its scenario; a slower one too
    today, and within the 0.05 dB that issue 9 allows tables built for a faster speed."""
    axes = {"run.speed_m_s": [50.0, 80.0], "unevenness.correlation": ["full", "none"]}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = railvib.sweep(membrane_base, axes, workers=1, **QUADRATURE)
    # 80 m/s is near the soft ground's lowest wave speed: one warning, no log line per point
    assert len([w for w in caught if issubclass(w.category, railvib.CriticalSpeedWarning)]) == 1
    assert not [r for r in caplog.records if r.funcName == "check_speed"]
    np.testing.assert_array_equal(ds["critical_speed"], [[False, False], [True, True]])
    for point in plan_sweep(membrane_base, axes).points:
        if point.values[1] != "full":       # the other input shares everything but the PSD
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", railvib.CriticalSpeedWarning)
            single = railvib.build(point.scenario).passby(**QUADRATURE)
        got = ds.isel(speed_m_s=point.position[0], correlation=point.position[1])
        tolerance = SAME_DB if point.speed == 80.0 else 0.05
        for name in ("level_total_db", "level_dynamic_db", "level_quasi_static_db"):
            np.testing.assert_allclose(got[name].values, getattr(single, name).T, rtol=0,
                                       atol=tolerance)


def test_the_numbers_do_not_depend_on_the_process_a_point_ran_in(membrane_base, no_disk_cache):
    """Two groups (two pad stiffnesses) on two local processes, and in this process."""
    axes = {"track.pad_stiffness": [5e8, 1e9], "unevenness.correlation": ["full", "none"]}
    pooled = railvib.sweep(membrane_base, axes, workers=2, **QUADRATURE)
    here = railvib.sweep(membrane_base, axes, workers=1, **QUADRATURE)
    assert not np.allclose(here["level_dynamic_db"].sel(pad_stiffness=5e8),
                           here["level_dynamic_db"].sel(pad_stiffness=1e9), atol=0.01)
    np.testing.assert_allclose(pooled["level_total_db"], here["level_total_db"], rtol=0,
                               atol=SAME_DB)
    np.testing.assert_allclose(pooled["level_dynamic_db"], here["level_dynamic_db"], rtol=0,
                               atol=SAME_DB)


def test_one_group_is_split_over_the_workers_with_the_same_numbers(membrane_base, tmp_path,
                                                                    monkeypatch):
    """One group of four speeds on two local processes: the fastest point here (it builds
    the tables), the other three in two interleaved parts on the pool, reading the tables
    from the disk cache; every number as in one process."""
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(tmp_path / "cache"))
    axes = {"run.speed_m_s": [40.0, 50.0, 60.0, 70.0]}
    pooled_tasks = []
    on_pool = run._on_pool

    def recording_pool(tasks, options, workers):
        pooled_tasks.extend(tasks)
        return on_pool(tasks, options, workers)

    monkeypatch.setattr(run, "_on_pool", recording_pool)
    pooled = railvib.sweep(membrane_base, axes, workers=2, **QUADRATURE)
    assert [[index for index, _ in task.points] for task in pooled_tasks] == [[2, 0], [1]]
    assert all(task.speeds == (70.0, 60.0, 50.0, 40.0) for task in pooled_tasks)
    monkeypatch.setenv("RAILVIB_CACHE_DIR", str(tmp_path / "other-cache"))
    here = railvib.sweep(membrane_base, axes, workers=1, **QUADRATURE)
    for name in ("level_total_db", "level_dynamic_db", "level_quasi_static_db"):
        np.testing.assert_allclose(pooled[name], here[name], rtol=0, atol=SAME_DB)


def test_groups_are_split_only_where_workers_would_idle(monkeypatch):
    task = run.GroupTask(speeds=(3.0, 2.0, 1.0), points=((0, {}), (1, {}), (2, {})))
    other = run.GroupTask(speeds=(5.0,), points=((3, {}),))
    heads, tails = run.split_groups([task], 2)
    assert [h.points for h in heads] == [((0, {}),)]
    assert [t.points for t in tails] == [((1, {}),), ((2, {}),)]
    assert all(t.speeds == task.speeds for t in heads + tails)
    assert run.split_groups([task, other], 2) == ([], [task, other])     # one group a worker
    assert run.split_groups([other], 2) == ([], [other])                 # nothing to split
    monkeypatch.setenv("RAILVIB_NO_CACHE", "1")                          # no cache to share
    assert run.split_groups([task], 2) == ([], [task])


def test_a_failing_group_stops_a_pooled_sweep_with_its_error(membrane_base, monkeypatch):
    def broken_group(task, options):
        raise ValueError(f"group of point {task.points[0][0]} broke")
        yield

    monkeypatch.setattr(run, "run_group", broken_group)
    with pytest.raises(ValueError, match="group of point . broke"):
        railvib.sweep(membrane_base, {"track.pad_stiffness": [5e8, 1e9]}, workers=2)


def test_a_pooled_group_runs_with_one_blas_thread(membrane_base, monkeypatch):
    """The sweep's processes are the parallelism: BLAS threads on top of them only fight for
    the cores (a warm five-speed sweep took 20 times longer with OpenBLAS's default)."""
    from threadpoolctl import threadpool_info

    def reporting_group(task, options):
        threads = sorted({pool["num_threads"] for pool in threadpool_info()
                          if pool["user_api"] == "blas"})
        raise ValueError(f"BLAS threads in the sweep process: {threads}")
        yield

    monkeypatch.setattr(run, "run_group", reporting_group)
    with pytest.raises(ValueError, match=r"BLAS threads in the sweep process: \[1\]"):
        railvib.sweep(membrane_base, {"track.pad_stiffness": [5e8, 1e9]}, workers=2)


def test_the_store_compares_the_physics_sources_not_the_sweeps_own(package_copy):
    """Editing the sweep's own modules keeps stored points valid; editing a model does not
    (on a copy of the package, as tests/unit/test_cache.py checks the cache's fingerprint)."""
    from railvib import cache
    from railvib.sweeps import plan

    def fingerprint():
        cache.source_fingerprint.cache_clear()
        return plan.physics_fingerprint()

    def edit(path):
        path.write_text(path.read_text() + "\n# an edit\n")

    original = fingerprint()
    edit(package_copy / "sweeps" / "cli.py")
    edit(package_copy / "labelled.py")
    assert fingerprint() == original
    edit(package_copy / "pipeline.py")
    assert fingerprint() != original
