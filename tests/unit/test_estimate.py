"""Bounds, work and memory estimates and validity warnings of a pass-by (railvib.estimate).

Each refusal here was a run that passed validation and then blew up (issue 11): a soil loss
factor of 0 asked numpy for 82.8 GiB after a 25-line traceback, 0.01 ran for minutes without
a word, ``--f-max 1e5``, ``n_strips = 1000`` and a receiver at 1e6 m ran for minutes (one
worker reached 5.8 GB), and ``receivers = []`` through the Python API computed for 4.5 s to
return an empty result.
"""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest

import railvib
import railvib.mainjob
from railvib import estimate
from railvib.estimate import PassbyRangeWarning, estimate_passby
from railvib.scenario import ScenarioError
from railvib.system import CriticalSpeedWarning


def _scenario(**sections):
    data = railvib.default_scenario().to_dict()
    for section, keys in sections.items():
        data[section].update(copy.deepcopy(keys))
    return data


def _ground(eta_layer=0.1, eta_halfspace=0.1):
    ground = railvib.default_scenario().section("ground")
    ground["layers"][0]["loss_factor"] = eta_layer
    ground["halfspace"]["loss_factor"] = eta_halfspace
    return ground


def _build(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PassbyRangeWarning)
        return railvib.build(data)


# --- the model's range ----------------------------------------------------------------------


@pytest.mark.parametrize("layer, halfspace, key", [
    (0.0, 0.1, "layers[0].loss_factor = 0 is below 0.01"),
    (0.1, 0.001, "halfspace.loss_factor = 0.001 is below 0.01"),
    (0.005, 0.1, "layers[0].loss_factor = 0.005 is below 0.01"),
])
def test_a_ground_loss_factor_below_the_model_range_is_refused_naming_the_key(layer, halfspace,
                                                                               key):
    with pytest.raises(ScenarioError) as info:
        railvib.build(_scenario(ground=_ground(layer, halfspace)))
    message = str(info.value)
    assert message.startswith(f"[ground] {key}, the smallest loss factor the pass-by model "
                              f"supports: ")
    assert message.endswith("use loss_factor >= 0.01") and "\n" not in message
    assert ("poles on the real wavenumber axis" in message) == (min(layer, halfspace) == 0)
    assert ("strip table of " in message) == (min(layer, halfspace) > 0)


def test_an_undamped_homogeneous_ground_names_its_key():
    ground = {"model": "homogeneous", "cp": 700.0, "cs": 350.0, "density": 2000.0,
              "loss_factor": 0.0}
    data = _scenario()
    data["ground"] = ground
    with pytest.raises(ScenarioError, match=r"^\[ground\] loss_factor = 0 is below 0.01"):
        railvib.build(data)


def test_the_smallest_supported_loss_factor_is_accepted_and_announced_as_long():
    with pytest.warns(PassbyRangeWarning, match=r"about \d+ times the work of the nominal"):
        system = railvib.build(_scenario(ground=_ground(0.01, 0.01)))
    assert any("times the work" in note for note in system.validity_warnings)


def test_strips_narrower_than_ballast_stones_are_refused():
    with pytest.raises(ScenarioError) as info:
        railvib.build(_scenario(interface={"n_strips": 1000}))
    assert str(info.value) == (
        "[interface] n_strips = 1000 makes strips 3.2 mm wide over width = 3.2 m; the model "
        "supports strips of at least 50 mm (ballast stones are 30-60 mm: narrower strips "
        "resolve nothing of the contact and cost ~n_strips^2): use n_strips <= 64")
    assert _build(_scenario(interface={"n_strips": 64})).interface.n_strips == 64


@pytest.mark.parametrize("run, message", [
    ({"f_max_hz": 1e5}, "[run] f_max_hz must be >= 0.1 and <= 1000 (got 100000.0; "),
    ({"f_min_hz": 0.01}, "[run] f_min_hz must be >= 0.1 and <= 1000 (got 0.01; "),
    ({"receivers_y_m": [8.0, 1e6]}, "[run] receivers_y_m must be distances of at most 1000 "
                                    "m from the track (got 1000000.0; "),
    ({"receivers_y_m": []}, "[run] receivers_y_m must be a non-empty list of distances "
                            "[m] (got []): the receiver distances from the track centreline"),
    ({"speed_m_s": 300.0}, "[run] speed_m_s must be <= 200 (got 300.0; "),
])
def test_run_settings_outside_the_model_range_are_refused_when_loaded(run, message):
    with pytest.raises(ScenarioError) as info:
        railvib.load_scenario(_scenario(run=run))
    assert str(info.value).startswith(message)


@pytest.mark.parametrize("receivers, message", [
    ([], "receivers must be a non-empty list of distances [m] (got [])"),
    ([8.0, np.nan], "receivers must be a list of finite numbers [m] (got nan in it)"),
    (1e6, "receivers must be distances of at most 1000 m from the track (got 1000000.0; "),
])
def test_the_python_api_follows_the_same_receiver_rule(receivers, message):
    system = _build(_scenario())
    with pytest.raises(ScenarioError) as info:
        system.passby(receivers=receivers)
    assert str(info.value).startswith(message)
    with pytest.raises(ScenarioError, match=r"^y must be a non-empty list"):
        system.free_field_mobility([10.0], y=[])


def test_a_speed_too_slow_for_the_excitation_grid_is_refused():
    """Found by the scenario properties: at 1 m/s on a 40 m/s ground a 31.5 Hz band came out
    at -2104 dB (the 48-per-octave excitation grid misses the Doppler band f (1 +/- v/c))."""
    with pytest.raises(ScenarioError) as info:
        railvib.build(_scenario(run={"speed_m_s": 2.0}))
    assert str(info.value).startswith(
        "[run] speed_m_s must be >= 0.04 x the ground's lowest wave speed 111.9 m/s = 4.48 m/s "
        "(got 2): below that the excitation grid of a pass-by does not resolve the Doppler band")
    system = _build(_scenario())
    with pytest.raises(ValueError, match=r"^speed must be >= 0.04 x the ground's lowest"):
        system.passby(speed=2.0)


@pytest.mark.parametrize("track, vehicle, wheels, rails", [
    ("two-rail", {"model": "10-dof"}, 1, 2),
    ("single-beam", {"model": "14-dof"}, 2, 1),
    ("single-beam", {"model": "unsprung", "wheels_per_axle": 2}, 2, 1),
])
def test_a_vehicle_whose_wheels_miss_the_rails_is_refused(track, vehicle, wheels, rails):
    """Found by the scenario properties: a 10-DOF vehicle on a two-rail track was built, and
    its pass-by failed after the rail receptances with "rail_receptance must have shape (nf,
    Nw, Nw) = (17, 4, 4) (got (17, 8, 8))"."""
    data = _scenario(track={"model": track}, run={"f_min_hz": 4.0, "f_max_hz": 8.0})
    data["vehicle"] = dict(vehicle, n_vehicles=1)
    system = _build(data)      # a base for with_models, as the figures use it
    for compute in (system.passby, lambda: system.contact_forces([10.0]),
                    lambda: railvib.mainjob.prepare_passby(data, write=False)):
        with pytest.raises(ScenarioError) as info:
            compute()
        assert str(info.value).startswith(
            f"[vehicle] model {vehicle['model']!r} has {wheels} wheel(s) per axle but the "
            f"[track] model {track!r} has {rails} rail(s)")


def test_wheels_that_miss_the_rails_are_named_before_the_memory(monkeypatch):
    """Found by the scenario properties on CI (n_strips = 59 and a 14-DOF vehicle on a single
    beam): "this pass-by needs about 22.12 GiB" came before the [vehicle] message; the
    memory of a pass-by that cannot run is not estimated."""
    monkeypatch.setattr(estimate, "available_memory_bytes", lambda: 300 * 2**20)
    data = _scenario(interface={"n_strips": 64})
    data["vehicle"] = {"model": "14-dof", "n_vehicles": 1}
    _build(data)                                   # a base for with_models, as before
    with pytest.raises(ScenarioError, match=r"^\[vehicle\] model '14-dof' has 2 wheel"):
        railvib.mainjob.prepare_passby(data, write=False)


# --- memory and work -----------------------------------------------------------------------


def test_the_estimate_sizes_the_table_the_pass_by_builds(monkeypatch):
    """The estimate asks the same grids as the pass-by: the strip table that the system's
    pipeline builds (its values stubbed) has the estimated shape and memory."""
    from railvib.interface.table import StripTable
    from railvib.passby import Excitation

    system = _build(_scenario(run={"f_min_hz": 4.0, "f_max_hz": 16.0}))
    predicted = estimate_passby(system)
    monkeypatch.setattr(StripTable, "_compute", staticmethod(
        lambda interface, grid, progress: np.ones((grid.n_rows, grid.n_columns,
                                                   interface.n_strips), dtype=complex)))
    monkeypatch.setenv("RAILVIB_NO_CACHE", "1")
    table = system.ground.table
    assert predicted.table_shape == (table.grid.n_rows, table.grid.n_columns, 8)
    assert predicted.table_bytes == table.nbytes
    excitation = Excitation.for_bands(system.bands(), system.speed,
                                      system.pipeline.slowest_wave_speed)
    assert predicted.excitation_frequencies == excitation.omega.size
    assert predicted.receiving_frequencies == system.bands().frequency_hz.size


def test_the_nominal_work_unit_is_the_default_scenario_s():
    """``estimate.NOMINAL_WORK`` (a constant, so that the estimate does not assemble a system)
    is the work of the default scenario within 1 %."""
    work = estimate_passby(railvib.build(railvib.default_scenario())).work
    assert work == pytest.approx(estimate.NOMINAL_WORK, rel=0.01), (
        f"set estimate.NOMINAL_WORK = {work:.5g}")
    assert estimate_passby(railvib.build(railvib.default_scenario())).relative_work() == (
        pytest.approx(1.0, rel=0.01))


def test_the_remembered_ky_grids_are_the_interface_s():
    interface = _build(_scenario()).interface
    for omega, separation in ((0.5, 3.2), (600.0, 3.2), (60.0, 17.6)):
        grid, _ = interface.quadrature_grid(omega, max_separation=separation)
        assert estimate._ky_nodes(interface, omega, separation) == grid.nodes.size


def test_a_pass_by_beyond_the_machine_memory_is_refused_naming_the_largest_part(monkeypatch):
    monkeypatch.setattr(estimate, "available_memory_bytes", lambda: 300 * 2**20)
    with pytest.raises(ScenarioError) as info:
        railvib.build(_scenario(interface={"n_strips": 64}))
    message = str(info.value)
    assert message.startswith("this pass-by needs about ")
    assert "more than the 300 MiB available on this machine; most of it is the strip table" \
        in message and "[interface] n_strips" in message


def test_available_memory_is_read_from_the_machine():
    available = estimate.available_memory_bytes()
    assert available is not None and available > 2**26


# --- validity warnings ------------------------------------------------------------------------


def test_bands_reaching_the_sleeper_passing_frequency_are_warned():
    """Design notes section 4: sleeper passing, 116 Hz at 250 km/h over 0.6 m sleepers, is
    not produced by the longitudinally invariant track."""
    with pytest.warns(PassbyRangeWarning, match="sleeper-passing frequency speed / "
                                                "sleeper_spacing = 116 Hz"):
        railvib.build(_scenario(run={"f_max_hz": 125.0}))
    with warnings.catch_warnings():
        warnings.simplefilter("error", PassbyRangeWarning)
        railvib.build(_scenario(run={"f_max_hz": 80.0}))           # below it: silent


def test_receivers_under_the_track_are_warned():
    with pytest.warns(PassbyRangeWarning, match=r"receiver\(s\) at 0, -1.5 m lie under the "
                                                r"track \(\|y\| < width / 2 = 1.6 m"):
        railvib.build(_scenario(run={"receivers_y_m": [0.0, -1.5, 8.0], "f_max_hz": 80.0}))


def test_the_critical_speed_warning_is_given_once_and_recorded():
    """Issue 11: printed 6 times (logged and warned by build, passby and contact_forces),
    and missing from the results."""
    from railvib.testing.track_contract import MembraneStrips

    with pytest.warns(Warning) as caught:
        system = railvib.build(_scenario(run={"speed_m_s": 100.0, "f_min_hz": 4.0,
                                              "f_max_hz": 8.0},
                                         vehicle={"n_vehicles": 1}))
        system.use_ground(MembraneStrips(wave_speed=110.0, loss_factor=0.1))   # cheap
        result = system.passby(nodes_per_band=2, points_per_octave=8)
    critical = [w for w in caught if issubclass(w.category, CriticalSpeedWarning)]
    assert len(critical) == 1
    assert result.metadata["warnings"] == [str(critical[0].message)]
