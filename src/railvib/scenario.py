"""Scenarios: one TOML file (or plain mapping) describes a whole prediction.

A scenario has one section per model kind plus a ``[run]`` section::

    [ground]
    model = "layered"                      # a registered soil model
    halfspace = { cp = 700.0, cs = 350.0, density = 2000.0, loss_factor = 0.1 }
    [[ground.layers]]
    thickness = 3.0
    cp = 240.0
    ...

    [interface]
    model = "strips"
    n_strips = 8
    width = 3.2

    [run]
    speed_m_s = 69.44
    receivers_y_m = [8.0, 16.0]

Every key of a model section other than ``model`` is a keyword parameter of the registered
factory; an unknown key, a missing ``model``, an unknown model name or a value of the wrong
type is a :class:`ScenarioError` that names the section and key and says what is allowed.
A scenario round-trips through TOML and through :meth:`Scenario.to_dict`, so a changed copy
of the default is one line::

    railvib.load_scenario(railvib.default_scenario().updated({"run": {"speed_m_s": 50.0}}))
"""

from __future__ import annotations

import copy
import inspect
import math
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, Mapping

from ._version import __version__
from .plugins import KINDS, UnknownModelError, get_registry

#: Scenario section of each model kind (the soil kind is described in ``[ground]``).
MODEL_SECTIONS = {"ground": "soil", "interface": "interface", "track": "track",
                  "vehicle": "vehicle", "unevenness": "unevenness"}
assert set(MODEL_SECTIONS.values()) == set(KINDS)

#: Sections of a scenario: the models in chain order, then the run settings.
SECTIONS = tuple(MODEL_SECTIONS) + ("run",)

#: Parameters a model factory receives from the chain rather than from the scenario file.
INJECTED_PARAMETERS = {"interface": ("soil",)}

#: Keys of a model section that the system builder consumes itself (not factory parameters):
#: name -> (meaning, predicate).
BUILDER_KEYS = {
    "vehicle": {"n_vehicles": ("number of identical vehicles in the train, an integer >= 1",
                               lambda v: isinstance(v, int) and not isinstance(v, bool)
                               and v >= 1)},
}


class ScenarioError(ValueError):
    """A scenario is malformed; the message names the section, the key and what is allowed."""


@dataclass(frozen=True)
class RunKey:
    """One key of the ``[run]`` section."""

    kind: type | tuple
    description: str
    default: Any
    check: Any = None


def _positive(value) -> bool:
    return value > 0


def _finite_list(value) -> bool:
    return len(value) > 0 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                  and math.isfinite(v) for v in value)


#: The ``[run]`` section: name -> (type, meaning, default, predicate).
RUN_KEYS: dict[str, RunKey] = {
    "speed_m_s": RunKey(float, "train speed [m/s], > 0", 250.0 / 3.6, _positive),
    "receivers_y_m": RunKey(list, "receiver distances from the track centreline [m]",
                            [8.0, 16.0], _finite_list),
    "f_min_hz": RunKey(float, "lowest one-third-octave band centre [Hz], > 0", 1.0, _positive),
    "f_max_hz": RunKey(float, "highest one-third-octave band centre [Hz], > f_min_hz", 250.0,
                       _positive),
}


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: a plain nested mapping plus where it came from.

    Use :func:`load_scenario` or :func:`default_scenario` to make one.
    """

    data: Mapping[str, Any]
    source: str = "<mapping>"
    railvib_version: str = field(default=__version__)

    def to_dict(self) -> dict:
        """A deep copy of the scenario as plain dicts/lists/scalars (TOML-compatible)."""
        return copy.deepcopy(dict(self.data))

    def section(self, name: str) -> dict:
        """A copy of one section (``"ground"``, ..., ``"run"``)."""
        if name not in SECTIONS:
            raise ScenarioError(f"unknown scenario section [{name}]; sections: {', '.join(SECTIONS)}")
        return copy.deepcopy(dict(self.data.get(name, {})))

    def model_name(self, section: str) -> str | None:
        """The registered model name chosen in a model section (None if it is absent)."""
        return self.data.get(section, {}).get("model")

    def model_parameters(self, section: str) -> dict:
        """The factory parameters of a model section (everything but ``model``)."""
        params = self.section(section)
        params.pop("model", None)
        return params

    def run(self, key: str):
        """A ``[run]`` setting (its default when absent)."""
        if key not in RUN_KEYS:
            raise ScenarioError(f"unknown [run] key {key!r}; allowed: {', '.join(RUN_KEYS)}")
        return copy.deepcopy(self.data.get("run", {}).get(key, RUN_KEYS[key].default))

    def updated(self, changes: Mapping[str, Any]) -> "Scenario":
        """A validated copy with ``changes`` merged in section by section.

        Mappings merge recursively; any other value (including lists) replaces. Changing a
        section's ``model`` drops that section's old parameters, since they belong to the old
        model.
        """
        merged = self.to_dict()
        for key, value in changes.items():
            if (isinstance(value, Mapping) and key in MODEL_SECTIONS and "model" in value
                    and value["model"] != merged.get(key, {}).get("model")):
                merged[key] = copy.deepcopy(dict(value))
            else:
                merged[key] = _deep_merge(merged.get(key), value)
        return load_scenario(merged, source=f"{self.source} (updated)")

    def to_toml(self) -> str:
        """The scenario as TOML text (round-trips through :func:`load_scenario`)."""
        import tomli_w

        header = f"# railvib {self.railvib_version} scenario (from {self.source})\n"
        return header + tomli_w.dumps(self.to_dict())

    def save(self, path: str | PathLike) -> Path:
        """Write the scenario as a TOML file."""
        path = Path(path)
        path.write_text(self.to_toml(), encoding="utf-8")
        return path


def _deep_merge(base, change):
    if isinstance(base, Mapping) and isinstance(change, Mapping):
        out = dict(copy.deepcopy(base))
        for key, value in change.items():
            out[key] = _deep_merge(out.get(key), value)
        return out
    return copy.deepcopy(change)


def load_scenario(mapping_or_path, *, source: str | None = None) -> Scenario:
    """Load and validate a scenario from a TOML file path or a plain mapping.

    Parameters
    ----------
    mapping_or_path : str, path-like, Mapping or Scenario
        A TOML file, the name of an example scenario shipped with railvib (see
        :func:`example_scenarios`, e.g. ``"nominal-stiff"``), or a mapping of the same
        structure (e.g. ``scenario.to_dict()``).

    Raises
    ------
    ScenarioError
        For an unreadable or malformed file, an unknown section or key, a missing or unknown
        model name, or a value of the wrong type; the message names the offending key.
    """
    if isinstance(mapping_or_path, Scenario):
        return load_scenario(mapping_or_path.to_dict(), source=mapping_or_path.source)
    if isinstance(mapping_or_path, Mapping):
        data = copy.deepcopy(dict(mapping_or_path))
        source = source or "<mapping>"
    elif isinstance(mapping_or_path, (str, PathLike)):
        path = Path(mapping_or_path)
        if not path.exists() and isinstance(mapping_or_path, str) and mapping_or_path in \
                example_scenarios():
            path = example_scenarios()[mapping_or_path]
        source = source or str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            hint = ""
            if not path.exists() and path.suffix == "" and len(path.parts) == 1:
                hint = ("; it is not an example scenario either (known: "
                        f"{', '.join(sorted(example_scenarios()))})")
            raise ScenarioError(f"cannot read scenario file {str(path)!r}: {exc.strerror}"
                                f"{hint}") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioError(f"scenario file {str(path)!r} is not valid TOML: {exc}") from None
    else:
        raise ScenarioError(
            f"a scenario must be a TOML file path or a mapping (got {type(mapping_or_path).__name__})")
    _validate(data)
    return Scenario(data=data, source=source)


def _validate(data: Mapping[str, Any]) -> None:
    for section, content in data.items():
        if section not in SECTIONS:
            raise ScenarioError(
                f"unknown scenario section [{section}]; allowed sections: {', '.join(SECTIONS)}")
        if not isinstance(content, Mapping):
            raise ScenarioError(f"scenario section [{section}] must be a table of keys "
                                f"(got {type(content).__name__})")
    for section_name, kind in MODEL_SECTIONS.items():
        if section_name in data:
            _validate_model_section(section_name, kind, data[section_name])
    _validate_run(data.get("run", {}))


def _validate_model_section(section_name: str, kind: str, section: Mapping[str, Any]) -> None:
    registry = get_registry()
    name = section.get("model")
    if name is None:
        raise ScenarioError(f"scenario section [{section_name}] needs a 'model' key; known "
                            f"{kind} models: {', '.join(registry.names(kind)) or 'none'}")
    if not isinstance(name, str):
        raise ScenarioError(f"[{section_name}] model must be a string (got {name!r})")
    try:
        entry = registry.get(kind, name)
    except UnknownModelError as exc:
        raise ScenarioError(f"[{section_name}] model: {exc}") from None
    builder_keys = BUILDER_KEYS.get(section_name, {})
    for key, (meaning, predicate) in builder_keys.items():
        if key in section and not predicate(section[key]):
            raise ScenarioError(f"[{section_name}] {key} must be the {meaning} "
                                f"(got {section[key]!r})")
    allowed = _factory_parameters(entry.factory, exclude=INJECTED_PARAMETERS.get(kind, ()))
    if allowed is not None:
        allowed = allowed | set(builder_keys)
        for key in section:
            if key != "model" and key not in allowed:
                raise ScenarioError(
                    f"[{section_name}] unknown key {key!r} for {kind} model {name!r}; allowed "
                    f"keys: {', '.join(['model', *sorted(allowed)])}")


def _factory_parameters(factory, exclude=()) -> set[str] | None:
    """Keyword parameters a factory accepts, or None if it takes arbitrary ``**kwargs``."""
    try:
        signature = inspect.signature(factory)
    except (TypeError, ValueError):
        return None
    names = set()
    for parameter in signature.parameters.values():
        if parameter.kind is inspect.Parameter.VAR_KEYWORD:
            return None
        if parameter.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD,
                              inspect.Parameter.KEYWORD_ONLY):
            names.add(parameter.name)
    return names - set(exclude)


def _validate_run(run: Mapping[str, Any]) -> None:
    for key, value in run.items():
        if key not in RUN_KEYS:
            raise ScenarioError(f"[run] unknown key {key!r}; allowed keys: {', '.join(RUN_KEYS)}")
        spec = RUN_KEYS[key]
        ok_type = (isinstance(value, (int, float)) and not isinstance(value, bool)
                   if spec.kind is float else isinstance(value, spec.kind))
        if not ok_type:
            raise ScenarioError(f"[run] {key} must be {spec.description} "
                                f"(got {value!r} of type {type(value).__name__})")
        if spec.kind is float and not math.isfinite(value):
            raise ScenarioError(f"[run] {key} must be finite (got {value!r})")
        if spec.check is not None and not spec.check(value):
            raise ScenarioError(f"[run] {key} must be {spec.description} (got {value!r})")
    f_min = run.get("f_min_hz", RUN_KEYS["f_min_hz"].default)
    f_max = run.get("f_max_hz", RUN_KEYS["f_max_hz"].default)
    if not f_min < f_max:
        raise ScenarioError(f"[run] the frequency range is empty: f_min_hz = {f_min!r} must be "
                            f"< f_max_hz = {f_max!r}")


def default_scenario() -> Scenario:
    """The paper's nominal case (Section 4.2).

    Soft ground (Table 2), the Table 3 track as a single combined beam on ``Ns = 8`` strips
    over ``2b = 3.2 m``, the Table 4 four-car train with the 10-DOF vehicle, fully correlated
    unevenness (the nominal substitute for the paper's measured input), 250 km/h, receivers
    at 8 m and 16 m.
    """
    from .presets.track import TABLE_3

    data: dict[str, Any] = {
        "ground": {
            "model": "layered",
            "layers": [{"thickness": 3.0, "cp": 240.0, "cs": 120.0, "density": 1800.0,
                        "loss_factor": 0.1}],
            "halfspace": {"cp": 700.0, "cs": 350.0, "density": 2000.0, "loss_factor": 0.1},
        },
        "interface": {"model": "strips", "n_strips": 8, "width": 3.2},
        "track": {"model": "single-beam", **TABLE_3},
        "vehicle": {"model": "10-dof", "n_vehicles": 4},
        "unevenness": {"model": "nominal", "correlation": "full"},
        "run": {name: spec.default for name, spec in RUN_KEYS.items()},
    }
    return load_scenario(data, source="railvib.default_scenario()")


def example_scenarios() -> dict[str, Path]:
    """The example scenario files shipped with railvib (the paper's cases), by name.

    ``nominal-soft`` (the default scenario) and ``nominal-stiff``; ``one-strip-*`` (Ns = 1,
    Figure 14); ``unsprung-*`` (Figure 15); ``two-rail-{full,none,partial}-jw{927,600}-*``
    (two-rail track, 14-DOF vehicle, Figures 16-17); ``slab-soft`` (a slab track).
    """
    folder = Path(__file__).parent / "scenarios"
    return {path.stem: path for path in sorted(folder.glob("*.toml"))}
