"""A whole train-track-ground system built from a scenario.

>>> import railvib
>>> system = railvib.build()                       # the paper's nominal case
>>> system.track_receptance([10.0, 100.0])          # moving-frame point receptance [m/N]

``build`` creates every model of the chain through the registry (so plugins work everywhere),
checks that the models fit together (e.g. the track's contact width equals the interface's,
a two-rail track needs at least two strips) and warns when the train speed approaches the
lowest wave speed of the ground.
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .pipeline import PASSBY_RAIL_RULE, PassbyPipeline, TabulatedGround  # noqa: F401

if TYPE_CHECKING:      # the model ABCs, for the annotations only
    from .interface.base import InterfaceModel
    from .soil.base import SoilModel
    from .track.base import TrackModel
    from .unevenness.base import UnevennessModel
    from .vehicle.base import VehicleModel
    from .vehicle.train import Train
from .plugins import get_registry
from .scenario import (MODEL_SECTIONS, Scenario, ScenarioError, check_receivers,
                       default_scenario, factory_keywords, load_scenario)
from .validation import ParameterError, check_frequency_array, check_positive

logger = logging.getLogger(__name__)

#: Fraction of the ground's lowest wave speed above which a speed is "near critical".
CRITICAL_SPEED_FRACTION = 0.7

#: Fraction of the ground's lowest wave speed below which a pass-by is refused. A receiving
#: frequency ``f`` is fed by the excitations within ``f (1 +/- v / c)`` (the Doppler band of
#: the ground's waves); the pass-by integrates over excitation frequencies on a logarithmic
#: grid of 48 per octave (steps of 1.4 %), and once ``2 v / c`` spans fewer than about 5 steps
#: the band levels stop converging: on the 110 m/s membrane test ground, 48 against 96 per
#: octave differ by 1.7 dB at v = 0.018 c and by < 0.1 dB at 0.045 c (and 0.04 c is 4.5 m/s on
#: the soft ground of Table 2, below any train's running speed).
MIN_SPEED_FRACTION = 0.04

class CriticalSpeedWarning(UserWarning):
    """The train speed is near or above the lowest wave speed of the ground."""


def check_speed(speed_m_s: float, soil, *, warned: list[str] | None = None) -> float:
    """Validate a train speed and warn if it is near or above the ground's critical speed.

    The critical speed of a track on a layered ground lies at or just below the lowest
    Rayleigh-wave speed of the ground (the track's own bending waves only lower it a little
    on soft ground); the warning is issued from ``CRITICAL_SPEED_FRACTION`` of that speed.
    ``warned``: the messages already given (a system's ``validity_warnings``); a message in
    it is not repeated, a new one is added.

    Raises
    ------
    railvib.validation.ParameterError
        For a speed that is not > 0, or below ``MIN_SPEED_FRACTION`` of the ground's lowest
        wave speed (where the pass-by's excitation grid no longer resolves the Doppler band).
    """
    speed = check_positive("speed", speed_m_s)
    lowest = soil.lowest_wave_speed()
    if lowest is not None and speed < MIN_SPEED_FRACTION * lowest:
        raise ParameterError(
            "speed", f"must be >= {MIN_SPEED_FRACTION:g} x the ground's lowest wave speed "
                     f"{lowest:.1f} m/s = {MIN_SPEED_FRACTION * lowest:.3g} m/s (got {speed:g}): "
                     f"below that the excitation grid of a pass-by does not resolve the "
                     f"Doppler band f (1 +/- v/c) of each receiving frequency, and the band "
                     f"levels do not converge")
    if lowest is not None and speed >= CRITICAL_SPEED_FRACTION * lowest:
        relation = "above" if speed >= lowest else "near"
        message = (f"train speed {speed:.1f} m/s ({speed * 3.6:.0f} km/h) is {relation} the "
                   f"lowest ground wave speed {lowest:.1f} m/s ({lowest * 3.6:.0f} km/h): the "
                   f"response is dominated by critical-speed effects and the quadrature needs "
                   f"care; results near or above the critical speed are less reliable")
        if warned is None or message not in warned:
            if warned is not None:
                warned.append(message)
            warnings.warn(message, CriticalSpeedWarning, stacklevel=3)
    return speed


@dataclass
class System:
    """The models of one scenario, wired together.

    The pass-by chain of the system's soil, interface and track (its ground table, the
    speed-independent tables, the per-speed rail receptances) lives in its
    :class:`~railvib.pipeline.PassbyPipeline`, which :meth:`with_models` variants share.

    Attributes
    ----------
    scenario : Scenario
        What the system was built from (with the railvib version).
    soil : SoilModel
    interface : InterfaceModel
    track : TrackModel or None
    vehicle : VehicleModel or None
    train : Train or None
        The train made of ``n_vehicles`` copies of the vehicle (``None`` without a vehicle).
    unevenness : UnevennessModel or None
        ``None`` where the scenario has no such section.
    pipeline : PassbyPipeline
    validity_warnings : list of str
        Where the scenario lies outside the model's validity (a near-critical speed, bands
        reaching the sleeper-passing frequency, ...), each warned once; pass-by results
        carry them in their metadata.
    """

    scenario: Scenario
    soil: SoilModel
    interface: InterfaceModel
    track: TrackModel | None = None
    vehicle: VehicleModel | None = None
    train: Train | None = None
    unevenness: UnevennessModel | None = None
    pipeline: PassbyPipeline | None = field(default=None, repr=False)
    validity_warnings: list = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        if self.pipeline is None:
            self.pipeline = PassbyPipeline(self.soil, self.interface, self.track)

    def __setattr__(self, name, value) -> None:
        super().__setattr__(name, value)
        pipeline = self.__dict__.get("pipeline")
        if name in ("soil", "interface", "track") and pipeline is not None and \
                getattr(pipeline, name) is not value:
            # a model swapped by hand is not what the scenario describes: a new pipeline,
            # computed afresh and kept in memory only
            super().__setattr__("pipeline", PassbyPipeline(self.soil, self.interface,
                                                           self.track))

    @property
    def speed(self) -> float:
        """The scenario's train speed [m/s]."""
        return float(self.scenario.run("speed_m_s"))

    @property
    def receivers(self) -> np.ndarray:
        """The scenario's receiver distances from the track centreline [m]."""
        return np.asarray(self.scenario.run("receivers_y_m"), dtype=float)

    def bands(self, nodes_per_band: int = 8):
        """The band quadrature of the scenario's ``f_min_hz`` to ``f_max_hz``."""
        from .passby import BandQuadrature

        return BandQuadrature(self.scenario.run("f_min_hz"), self.scenario.run("f_max_hz"),
                              nodes_per_band=nodes_per_band)

    @property
    def ground(self):
        """The ground as the moving-frame kernels see it (strip flexibility and transfer).

        For the built-in strip interface: a :class:`~railvib.pipeline.TabulatedGround` over a
        :class:`~railvib.interface.StripTable` that covers the scenario's frequency range at
        its speed (built on first use, cached on disk; the same table the pass-by uses); for
        other interfaces the interface.
        """
        from .passby import Excitation

        excitation = Excitation.for_bands(self.bands(), self.speed,
                                          self.pipeline.slowest_wave_speed)
        return self.pipeline.ground(excitation.omega.max(), self.speed)

    def ensure_table(self, omega_exc: float, speed: float, progress=None) -> None:
        """Make the ground serve excitations up to ``omega_exc`` [rad/s] at ``speed`` [m/s]
        (:meth:`railvib.pipeline.PassbyPipeline.ground`)."""
        self.pipeline.ground(omega_exc, speed, progress)

    def prepare(self, speeds, bands=None, *, nodes_per_band: int = 8,
                points_per_octave: int = 48, progress=None) -> None:
        """Build the ground's table for the fastest of ``speeds`` [m/s], so that pass-bys at
        all of them share it (:meth:`railvib.pipeline.PassbyPipeline.prepare`).

        ``bands`` as for :meth:`passby` (default: the scenario's range).
        """
        from .passby import BandQuadrature

        speeds = [check_speed(v, self.soil, warned=self.validity_warnings)
                  for v in np.atleast_1d(speeds)]
        if bands is None:
            bands = (self.scenario.run("f_min_hz"), self.scenario.run("f_max_hz"))
        if not isinstance(bands, BandQuadrature):
            bands = BandQuadrature(*bands, nodes_per_band=nodes_per_band)
        self.pipeline.prepare(speeds, bands, points_per_octave, progress)

    def use_ground(self, ground) -> None:
        """Let the moving-frame kernels see ``ground`` instead of the interface's table (e.g. a
        cheap test ground); see :meth:`railvib.pipeline.PassbyPipeline.use_ground`."""
        self.pipeline.use_ground(ground)

    def _require(self, *names: str) -> None:
        """The parts a result needs are there (and a train's wheels sit on the rails)."""
        missing = [n for n in names if getattr(self, n) is None]
        if missing:
            section = {"soil": "ground", "train": "vehicle"}.get(missing[0], missing[0])
            raise ScenarioError(f"the scenario has no [{section}] section, which this "
                                f"result needs")
        if {"track", "train"} <= set(names) and not self._wheels_on_rails():
            # checked before computing: the pipeline's rail receptances would otherwise be
            # computed first and then fail to fit the contact forces
            raise ScenarioError(
                f"[vehicle] model {self.scenario.model_name('vehicle')!r} has "
                f"{self.train.wheels_per_axle} wheel(s) per axle but the [track] model "
                f"{self.scenario.model_name('track')!r} has {self.track.n_rails} rail(s): use "
                f"a vehicle with 1 wheel per axle (10-dof, unsprung) on a single-beam track "
                f"and one with 2 (14-dof, unsprung with wheels_per_axle = 2) on a two-rail "
                f"track")

    def _wheels_on_rails(self) -> bool:
        """The train has one wheel per rail on each axle (else it is only a base for
        :meth:`with_models`: its pass-by and contact forces are refused)."""
        return self.train.wheels_per_axle == self.track.n_rails

    def _speed(self, speed) -> float:
        return check_speed(self.speed if speed is None else speed, self.soil,
                           warned=self.validity_warnings)

    def track_receptance(self, frequency_hz, speed=None, **options) -> np.ndarray:
        """Moving-frame point receptance of the track under one moving harmonic load.

        Parameters
        ----------
        frequency_hz : array_like, shape (nf,)
            Load frequency [Hz].
        speed : float, optional
            Load speed [m/s] (default: the scenario's).
        **options
            Passed to :func:`railvib.moving.moving_receptance` (quadrature settings).

        Returns
        -------
        ndarray of complex
            Single-beam track: shape (nf,), rail displacement per unit total load [m/N].
            Two-rail track: shape (nf, 2, 2), ``[f, p, s]`` = displacement of rail ``p``
            (left, right) per unit load on rail ``s`` at the load point [m/N].
        """
        from . import moving

        self._require("track")
        f = check_frequency_array("frequency_hz", np.atleast_1d(frequency_hz))
        speed = self._speed(speed)
        ground = self.pipeline.ground(2.0 * np.pi * f.max(), speed)
        receptance = moving.moving_receptance(self.track, ground, 2.0 * np.pi * f, speed,
                                              **options)
        return receptance[:, 0, 0] if self.track.n_rails == 1 else receptance

    def free_field_mobility(self, frequency_hz, speed=None, y=None, phase: float = 0.0, *,
                            quantity: str = "beside-load") -> np.ndarray:
        """The free-field response of the paper's Figure 7, shape (nf, ny).

        :func:`railvib.freefield.free_field_mobility`: ``quantity="beside-load"`` (default),
        the ground velocity at ``(x_hat = 0, y)`` beside unit loads ``P_L = 1``,
        ``P_R = exp(i phase)`` moving at ``speed`` [(m/s)/N]; ``"kx0"``, the ``kx = 0`` slice
        of the fixed-point velocity spectrum [m/N]. A single-beam track takes ``phase = 0``
        only (a total load of 2 N).
        """
        from .freefield import free_field_mobility

        self._require("track")
        f = check_frequency_array("frequency_hz", np.atleast_1d(frequency_hz), allow_zero=False)
        y = self.receivers if y is None else check_receivers("y", y)
        speed = self._speed(speed)
        # kx = 0 only: the interface's direct quadrature is exact and cheaper than a table
        ground = (self.pipeline.ground(2.0 * np.pi * f.max(), speed)
                  if quantity == "beside-load" else self.interface)
        return free_field_mobility(self.track, ground, f, speed, y, phase, quantity=quantity)

    def wheel_receptance(self, frequency_hz) -> np.ndarray:
        """Wheel receptance matrix of the scenario's train, shape (nf, Nw, Nw) [m/N]."""
        self._require("train")
        f = check_frequency_array("frequency_hz", np.atleast_1d(frequency_hz), allow_zero=False)
        return self.train.wheel_receptance(2.0 * np.pi * f)

    def contact_forces(self, frequency_hz, speed=None, **options):
        """Contact forces per wheel per unit unevenness on each rail (paper Eq. 16).

        Returns
        -------
        railvib.interaction.ContactForces
            ``forces[f, input, wheel]`` [N per m of unevenness]: inputs ``("combined",)`` for
            a single-beam track, ``("left", "right")`` for two rails; wheels in train order.
        """
        from .interaction import contact_forces

        self._require("track", "train")
        f = check_frequency_array("frequency_hz", np.atleast_1d(frequency_hz), allow_zero=False)
        speed = self._speed(speed)
        ground = self.pipeline.ground(2.0 * np.pi * f.max(), speed)
        return contact_forces(self.train, self.track, ground, f, speed, **options)

    def passby(self, receivers=None, bands=None, *, speed=None, nodes_per_band: int = 8,
               points_per_octave: int = 48, method: str = "auto", progress=None):
        """Pass-by spectra and one-third-octave band levels at fixed receivers.

        Parameters
        ----------
        receivers : array_like, shape (ny,), optional
            Distances from the track centreline [m] (positive on the right-rail side);
            default: the scenario's ``receivers_y_m``.
        bands : (float, float) or railvib.passby.BandQuadrature, optional
            Range of band centres [Hz] (default: the scenario's ``f_min_hz``, ``f_max_hz``).
        speed : float, optional
            Train speed [m/s] (default: the scenario's).
        nodes_per_band : int
            Frequencies per band for the band integrals.
        points_per_octave : int
            Density of the excitation-frequency grid of the dynamic part.
        method : {"auto", "tables", "direct"}
            How the ground enters (:meth:`railvib.pipeline.PassbyPipeline.passby`): the
            speed-independent tables (default where the ground has a strip table) or the
            direct path kept as their reference.
        progress : callable, optional
            A tqdm-like wrapper ``progress(iterable, total=..., desc=...)`` for long loops.

        Returns
        -------
        railvib.passby.PassbyResult
            With the scenario and railvib version in its ``metadata``.

        Notes
        -----
        Everything that does not depend on the vehicle, the unevenness or the speed is kept
        in the system's pipeline (and on disk), so a second call at another speed, or for a
        :meth:`with_models` variant with another vehicle or unevenness, only computes the
        rail receptances of its speed and re-samples the tables.
        """
        from .passby import BandQuadrature, Excitation
        from .unevenness import extrapolation_note

        self._require("track", "train", "unevenness")
        speed = self._speed(speed)
        y = self.receivers if receivers is None else check_receivers("receivers", receivers)
        if bands is None:
            bands = (self.scenario.run("f_min_hz"), self.scenario.run("f_max_hz"))
        if not isinstance(bands, BandQuadrature):
            bands = BandQuadrature(*bands, nodes_per_band=nodes_per_band)
        metadata = {"scenario": self.scenario.to_dict(), "source": self.scenario.source,
                    "railvib_version": self.scenario.railvib_version,
                    "warnings": list(self.validity_warnings)}
        excitation = Excitation.for_bands(bands, speed, self.pipeline.slowest_wave_speed,
                                          points_per_octave)
        note = extrapolation_note(self.unevenness, excitation.wavenumber, speed)
        if note:
            metadata["unevenness_extrapolation"] = note
        provenance = self.unevenness.provenance()
        if provenance is not None:
            metadata["unevenness_input"] = provenance
        return self.pipeline.passby(self.train, self.unevenness, speed=speed, receivers=y,
                                    bands=bands, points_per_octave=points_per_octave,
                                    method=method, progress=progress, metadata=metadata)

    def time_history(self, receivers=None, *, seed, sample_rate_hz=None, **options):
        """Receiver time histories of one pass-by (quasi-static, dynamic, total) as an
        ``xarray.Dataset``; see :func:`railvib.history.time_history` for the options."""
        from .history import time_history

        return time_history(self, receivers, seed=seed, sample_rate_hz=sample_rate_hz,
                            **options)

    def with_models(self, **sections) -> "System":
        """A system for a changed vehicle or unevenness that shares this one's pipeline.

        ``sections`` are scenario section changes, e.g. ``vehicle={"model": "unsprung"}``;
        only ``vehicle``, ``unevenness`` and ``run`` may change (the pipeline's tables and
        rail receptances stay valid for those).
        """
        bad = set(sections) - {"vehicle", "unevenness", "run"}
        if bad:
            raise ScenarioError(f"with_models changes only [vehicle], [unevenness] and [run] "
                                f"(got [{sorted(bad)[0]}]); build a new system for the others")
        other = build(self.scenario.updated(sections))
        other.soil, other.interface, other.track = self.soil, self.interface, self.track
        other.pipeline = self.pipeline
        return other


def _create(section: str, scenario: Scenario, built: dict):
    """Build a section's model from its keys and the chain models its factory receives.

    ``built`` holds the models of the earlier sections (see
    :data:`railvib.scenario.MODEL_SECTIONS`); a parameter error names the key as the scenario
    writes it (``[ground] layers[0].cs must be > 0``).
    """
    spec = MODEL_SECTIONS[section]
    name = scenario.model_name(section)
    params = scenario.model_parameters(section)
    for key in spec.builder_keys:
        params.pop(key, None)
    entry = get_registry().get(spec.kind, name)
    chain = {keyword: built[source] for keyword, source in spec.chain.items()}
    try:
        return entry.create(**chain, **params)
    except ParameterError as exc:
        keywords = factory_keywords(entry.factory, chain=spec.chain) or params
        if exc.path and exc.path[0] in keywords:
            raise ScenarioError(f"[{section}] {exc.key} {exc.requirement}") from None
        raise ScenarioError(f"[{section}] {exc}") from None
    except TypeError as exc:
        raise ScenarioError(f"[{section}] {name!r}: {exc}") from None
    except ValueError as exc:
        raise ScenarioError(f"[{section}] {exc}") from None


def build(scenario=None) -> System:
    """Build the system of a scenario.

    Parameters
    ----------
    scenario : Scenario, Mapping, str or path-like, optional
        Default: :func:`railvib.default_scenario`.

    Raises
    ------
    ScenarioError
        When a model cannot be built from its section (the message names the section and
        the key as the scenario writes them), the models do not fit together, or the
        scenario lies outside the model's range or its pass-by beyond this machine's memory
        (:mod:`railvib.estimate`). Where the model is outside its validity (a near-critical
        speed, ...) it warns, once, and keeps the warning in ``validity_warnings``.
    """
    from .estimate import check_model_range, check_passby

    system = assemble(default_scenario() if scenario is None else load_scenario(scenario))
    try:
        check_speed(system.speed, system.soil, warned=system.validity_warnings)
    except ParameterError as exc:
        raise ScenarioError(f"[run] speed_m_s {exc.requirement}") from None
    check_model_range(system)
    # (a train whose wheels miss the rails has no pass-by to estimate: it is refused, naming
    # [vehicle], when one is asked for)
    if system.track is not None and system.train is not None and \
            system.unevenness is not None and system._wheels_on_rails():
        check_passby(system)
    return system


def assemble(scenario: Scenario) -> System:
    """The models of a scenario wired into a :class:`System`, without :func:`build`'s checks
    of the speed, of the model's range and of the pass-by's memory."""
    for needed in ("ground", "interface"):
        if scenario.model_name(needed) is None:
            raise ScenarioError(f"a scenario needs a [{needed}] section")
    built = {}
    for section in MODEL_SECTIONS:
        if scenario.model_name(section) is not None:
            built[section] = _create(section, scenario, built)
    system = System(scenario=scenario, soil=built["ground"], interface=built["interface"],
                    track=built.get("track"), vehicle=built.get("vehicle"),
                    unevenness=built.get("unevenness"))
    if system.track is not None:
        _check_track_fits(system.track, system.interface)
    if system.vehicle is not None:
        from .vehicle.train import Train

        n_vehicles = scenario.section("vehicle").get(
            "n_vehicles", MODEL_SECTIONS["vehicle"].builder_keys["n_vehicles"].default)
        system.train = Train([system.vehicle] * int(n_vehicles))
    system.pipeline = PassbyPipeline(system.soil, system.interface, system.track,
                                     identity=_model_identity(scenario, system))
    return system


def _model_identity(scenario: Scenario, system: "System") -> dict:
    """What identifies a built system's soil, interface and track for the disk cache."""
    return {"sections": {section: {"model": scenario.model_name(section),
                                   "parameters": scenario.model_parameters(section)}
                         for section in ("ground", "interface", "track")},
            "classes": [f"{type(m).__module__}.{type(m).__qualname__}"
                        for m in (system.soil, system.interface, system.track)]}


def _check_track_fits(track, interface) -> None:
    width = track.contact_width
    if width is not None and not np.isclose(width, interface.width, rtol=1e-12):
        raise ScenarioError(
            f"[track] contact_width = {width!r} m differs from [interface] width = "
            f"{interface.width!r} m: they describe the same track/ground contact")
    if track.n_rails == 2 and interface.n_strips < 2:
        raise ScenarioError(
            "[interface] n_strips must be >= 2 for a two-rail track: with one strip the "
            "ballast gives the sleeper no roll restraint")
