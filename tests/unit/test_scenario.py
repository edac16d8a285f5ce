"""Scenario loading, validation and round trips."""

from __future__ import annotations

import types

import pytest

import railvib
from railvib import plugins
from railvib.scenario import ScenarioError, default_scenario, load_scenario


class _Toy:
    def __init__(self, *, stiffness: float, loss_factor: float = 0.0):
        if not stiffness > 0:
            raise ValueError(f"stiffness must be > 0 (got {stiffness!r})")
        self.stiffness = stiffness
        self.loss_factor = loss_factor


@railvib.hookimpl
def _register(registry):
    registry.register("soil", "toy-soil", _Toy, example={"stiffness": 1.0})


@pytest.fixture
def toy_registry(monkeypatch):
    """The built-in registry plus one toy soil model, installed process-wide for the test."""
    plugin = types.SimpleNamespace(register_models=_register)
    registry = plugins.build_registry(load_entrypoints=False, extra_plugins=(("toy", plugin),))
    monkeypatch.setattr(plugins, "_REGISTRY", registry)
    return registry


def _toy_mapping(**run):
    return {"ground": {"model": "toy-soil", "stiffness": 2.0}, "run": {"speed_m_s": 50.0, **run}}


def test_mapping_round_trip(toy_registry):
    scenario = load_scenario(_toy_mapping())
    again = load_scenario(scenario.to_dict())
    assert again.to_dict() == scenario.to_dict()
    assert scenario.model_name("ground") == "toy-soil"
    assert scenario.model_parameters("ground") == {"stiffness": 2.0}


def test_toml_round_trip(toy_registry, tmp_path):
    scenario = load_scenario(_toy_mapping(receivers_y_m=[4.0, 8.5]))
    path = scenario.save(tmp_path / "s.toml")
    loaded = load_scenario(path)
    assert loaded.to_dict() == scenario.to_dict()
    assert loaded.source == str(path)
    assert "railvib" in path.read_text().splitlines()[0]


def test_updated_is_one_line_and_validated(toy_registry):
    scenario = load_scenario(_toy_mapping())
    faster = scenario.updated({"run": {"speed_m_s": 80.0}})
    assert faster.run("speed_m_s") == 80.0
    assert scenario.run("speed_m_s") == 50.0  # the original is unchanged
    assert faster.section("ground") == scenario.section("ground")
    with pytest.raises(ScenarioError, match="speed_m_s"):
        scenario.updated({"run": {"speed_m_s": -1.0}})


@pytest.mark.parametrize(
    "mapping, words",
    [
        ({"grund": {}}, ["grund", "allowed sections"]),
        ({"ground": {"stiffness": 1.0}}, ["[ground]", "'model'"]),
        ({"ground": {"model": "toy-sol"}}, ["toy-sol", "toy-soil"]),
        ({"ground": {"model": "toy-soil", "stifness": 1.0}}, ["stifness", "stiffness"]),
        ({"ground": {"model": 3}}, ["model must be a string"]),
        ({"run": {"speed_m_s": "fast"}}, ["speed_m_s", "str"]),
        ({"run": {"speed": 3.0}}, ["speed", "speed_m_s"]),
        ({"run": {"receivers_y_m": []}}, ["receivers_y_m"]),
        ({"run": {"f_min_hz": 100.0, "f_max_hz": 10.0}}, ["empty", "f_min_hz"]),
        ({"run": {"speed_m_s": float("nan")}}, ["speed_m_s", "finite"]),
        ({"ground": 3}, ["[ground]", "table"]),
    ],
)
def test_malformed_mappings_name_the_key(toy_registry, mapping, words):
    with pytest.raises(ScenarioError) as info:
        load_scenario(mapping)
    for word in words:
        assert word in str(info.value)


def test_malformed_toml_names_the_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[run\nspeed_m_s = 3\n")
    with pytest.raises(ScenarioError, match="bad.toml.*not valid TOML"):
        load_scenario(path)


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(ScenarioError, match="cannot read scenario file"):
        load_scenario(tmp_path / "absent.toml")


def test_default_scenario_is_the_paper_nominal_case():
    scenario = default_scenario()
    assert scenario.run("speed_m_s") == pytest.approx(69.444, rel=1e-4)
    assert scenario.run("receivers_y_m") == [8.0, 16.0]
    assert load_scenario(scenario.to_dict()).to_dict() == scenario.to_dict()


def test_example_scenarios_load_and_build():
    """Every shipped example is a valid scenario whose models can all be built."""
    from railvib.scenario import example_scenarios

    examples = example_scenarios()
    assert {"nominal-soft", "nominal-stiff", "one-strip-soft", "unsprung-stiff", "slab-soft",
            "two-rail-partial-jw600-soft", "two-rail-none-jw927-stiff"} <= set(examples)
    for name in examples:
        system = railvib.build(name)
        assert system.track is not None and system.train is not None
        assert system.unevenness is not None


def test_nominal_example_is_the_default_scenario():
    assert load_scenario("nominal-soft").to_dict() == default_scenario().to_dict()


def test_an_unknown_example_name_lists_the_known_ones():
    with pytest.raises(ScenarioError, match="not an example scenario either.*nominal-soft"):
        load_scenario("nominal-mars")


def test_a_misspelt_track_parameter_names_the_nearest_and_the_allowed_ones():
    import railvib

    data = railvib.default_scenario().to_dict()
    data["track"]["rail_mas"] = 60.0
    with pytest.raises(ScenarioError, match=r"\[track\] unknown track parameter 'rail_mas' "
                                            r"\(did you mean 'rail_mass'\?\); allowed: .*pad"):
        railvib.build(data)
