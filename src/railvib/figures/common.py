"""What several paper figures share: scenarios, systems, and the helpers of the unevenness
(10, 11) and contact-force (12, 16) figures."""

from __future__ import annotations

import contextlib
import functools
import warnings
from functools import lru_cache

import numpy as np

from ..scenario import default_scenario
from ..system import build
from .base import band_axis, metadata

#: The paper's train speed, 250 km/h [m/s].
PAPER_SPEED_M_S = 250.0 / 3.6

#: Table 2 grounds, in the order of the figure panels.
GROUNDS = ("soft", "stiff")


def scenario_for(ground: str = "soft", **sections):
    """The nominal scenario with the given Table 2 ground and section changes."""
    from ..soil.presets import table_2

    scenario = default_scenario()
    changes: dict = {}
    if ground == "stiff":
        changes["ground"] = table_2("stiff")
    elif ground != "soft":
        raise ValueError(f"ground must be 'soft' or 'stiff' (got {ground!r})")
    for name, value in sections.items():
        changes[name] = {"model": value} if isinstance(value, str) else value
    return scenario.updated(changes) if changes else scenario


@contextlib.contextmanager
def printed_roll_terms_expected():
    """Within the block, building a track with the printed roll terms does not warn: the
    figures show that variant on purpose (and say so in their captions)."""
    from ..track.models import PrintedRollTermsWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PrintedRollTermsWarning)
        yield


#: The roll terms of the two-rail figures: railvib's derived model and the paper's printed K4
#: (``roll_terms`` of the two-rail tracks), in the order the figures show them.
ROLL_TERMS = ("derived", "as-printed")


@lru_cache(maxsize=16)
def system_for(ground: str = "soft", track: str = "single-beam", n_strips: int = 8,
               roll_terms: str = "derived"):
    """A built system for a figure (cached: figures share grounds and tables).

    ``roll_terms`` other than ``"derived"`` is written into the track section (a two-rail
    track only), so the derived systems keep the scenario they always had.
    """
    from ..track.presets import TABLE_3

    track_section = {"model": track, **TABLE_3}
    if roll_terms != "derived":
        track_section["roll_terms"] = roll_terms
    sections = {"track": track_section,
                "interface": {"model": "strips", "n_strips": n_strips, "width": 3.2}}
    with printed_roll_terms_expected():
        return build(scenario_for(ground, **sections))


#: Pass-by settings per figure resolution: band range [Hz], nodes per band, excitation grid
#: density [points per octave]. "ci" is reduced and fixed (regression tests); "full" is the
#: paper's 1-250 Hz.
PASSBY_RESOLUTION = {
    "ci": dict(bands=(2.0, 63.0), nodes_per_band=2, points_per_octave=8),
    "full": dict(bands=(1.0, 250.0), nodes_per_band=8, points_per_octave=48),
}

RECEIVERS_M = (8.0, 16.0)


def vehicle_section(model: str = "10-dof", roll_inertia: float | None = None) -> dict:
    section = {"model": model, "n_vehicles": 4}
    if roll_inertia is not None:
        section["wheelset_roll_inertia"] = float(roll_inertia)
    return section


@lru_cache(maxsize=64)
def passby_for(ground: str, resolution: str, *, track: str = "single-beam", n_strips: int = 8,
               vehicle: str = "10-dof", correlation: str = "full",
               roll_inertia: float | None = None, roll_terms: str = "derived"):
    """A pass-by result of one paper case (cached; systems share their ground transfers)."""
    base = system_for(ground, track=track, n_strips=n_strips, roll_terms=roll_terms)
    with printed_roll_terms_expected():
        system = base.with_models(vehicle=vehicle_section(vehicle, roll_inertia),
                                  unevenness={"model": "nominal", "correlation": correlation})
    return system.passby(RECEIVERS_M, **PASSBY_RESOLUTION[resolution])


@lru_cache(maxsize=64)
def leading_axle_force_levels(ground: str, resolution: str, *, track: str = "single-beam",
                              n_strips: int = 8, vehicle: str = "10-dof",
                              correlation: str = "full", roll_inertia: float | None = None):
    """Band levels of the contact force of the leading axle [dB re 1 N], shape (nb,).

    The force per wheel averaged over the axle's wheels (power average of the two wheels'
    force spectra for a two-rail model; the combined wheel's half-axle force otherwise).
    """
    from ..interaction import band_frequencies, force_band_levels

    base = system_for(ground, track=track, n_strips=n_strips)
    system = base.with_models(vehicle=vehicle_section(vehicle, roll_inertia),
                              unevenness={"model": "nominal", "correlation": correlation})
    low, high = PASSBY_RESOLUTION[resolution]["bands"]
    rail = _train_rail_receptance(ground, resolution, track, n_strips,
                                  tuple(np.asarray(system.train.axle_positions, float).ravel()))
    contact = system.contact_forces(band_frequencies(low, high), rail_receptance=rail)
    levels = force_band_levels(contact, system.unevenness, low, high)
    wheels = system.track.n_rails
    mean_square = levels.mean_square[:, :wheels].mean(axis=1)
    return levels.centres, 10.0 * np.log10(mean_square)


@lru_cache(maxsize=64)
def _train_rail_receptance(ground: str, resolution: str, track: str, n_strips: int,
                           positions: tuple) -> np.ndarray:
    """The rail receptances between the contacts of :func:`leading_axle_force_levels`, shape
    (nf, Nw, Nw) [m/N] (read-only): they depend on the track, the ground, the speed and the
    axle positions only, so the vehicles of one system (Figure 14's and Figure 15's nominal
    and changed models) share one solve -- the one :meth:`railvib.System.contact_forces`
    would make for each."""
    from ..interaction import band_frequencies, rail_receptance_matrix

    system = system_for(ground, track=track, n_strips=n_strips)
    frequency_hz = band_frequencies(*PASSBY_RESOLUTION[resolution]["bands"])
    speed = system.speed
    omega = 2.0 * np.pi * frequency_hz
    rail = rail_receptance_matrix(system.track, system.pipeline.ground(omega.max(), speed),
                                  omega, speed, np.array(positions))
    rail.flags.writeable = False
    return rail


# -- the unevenness figures (10, 11) --------------------------------------------------------

#: The unevenness section of the scenarios of Figures 10 and 11.
UNEVENNESS_SECTION = {"model": "nominal", "correlation": "partial"}

#: Frequency range of the paper's results [Hz] and the matching wavenumbers at 250 km/h.
UNEVENNESS_FREQUENCY_RANGE_HZ = (1.0, 250.0)
UNEVENNESS_POINTS = {"ci": 61, "full": 401}


def nominal_unevenness():
    """The nominal unevenness model of Figures 10-11, built through the registry."""
    from ..plugins import get_registry

    section = dict(UNEVENNESS_SECTION)
    return get_registry().create("unevenness", section.pop("model"), **section)


def unevenness_wavenumbers(resolution: str) -> np.ndarray:
    """Wavenumbers [rad/m] of 1-250 Hz at 250 km/h, log-spaced."""
    k_low, k_high = (2.0 * np.pi * f / PAPER_SPEED_M_S for f in UNEVENNESS_FREQUENCY_RANGE_HZ)
    return np.geomspace(k_low, k_high, UNEVENNESS_POINTS[resolution])


def unevenness_metadata(number: int, resolution: str, model, k, **extra) -> dict:
    from ..unevenness import NOMINAL_DESCRIPTION, extrapolation_note

    low, high = model.measured_range()
    return metadata(
        number, resolution, speed_m_s=PAPER_SPEED_M_S, unevenness=NOMINAL_DESCRIPTION,
        extrapolation=extrapolation_note(model, k, PAPER_SPEED_M_S),
        measured_range_rad_per_m=[low, high],
        scenarios={"unevenness": dict(UNEVENNESS_SECTION),
                   "run": {"speed_m_s": PAPER_SPEED_M_S}},
        **extra)


def shade_extrapolated(ax, x, extrapolated) -> None:
    """Shade the runs of ``x`` where the input is extrapolated (one legend entry)."""
    label = "input extrapolated"
    edges = np.flatnonzero(np.diff(np.concatenate([[0], extrapolated.astype(int), [0]])))
    for start, stop in zip(edges[::2], edges[1::2]):
        ax.axvspan(x[start], x[stop - 1], color="0.85", label=label, zorder=0)
        label = None


def caption_note(data) -> str:
    """The line every unevenness-driven figure carries: which input, where extrapolated."""
    note = data.metadata.get("extrapolation") or "input nowhere extrapolated"
    return ("\nNominal input (the paper's Steventon data are not available): ORE B176 low on both "
            "rails, k$^{-3}$ below 1 m, coherence $1/(1 + (4\\,\\mathrm{m}/\\lambda)^8)$, "
            "in phase;\n" + note)


# -- the contact-force figures (12, 16) -------------------------------------------------------

#: Band centres of the contact-force figures (12, 16) [Hz] and intervals per band of the band
#: integrals.
BAND_RANGE_HZ = (1.0, 250.0)
POINTS_PER_BAND = {"ci": 2, "full": 6}


def cached_compute(function):
    """Memoise a figure's ``compute`` per resolution, with read-only arrays.

    The contact-force figures cost seconds to tens of seconds; their regression and
    statement tests read the same CI data, which a deterministic chain gives identically.
    """
    @functools.lru_cache(maxsize=None)
    def compute(resolution: str):
        data = function(resolution)
        for values in data.arrays.values():
            values.flags.writeable = False
        return data

    return functools.wraps(function)(compute)


def band_grid(resolution: str) -> np.ndarray:
    """Excitation frequencies [Hz] with nodes on every band edge."""
    from ..interaction import band_frequencies

    return band_frequencies(*BAND_RANGE_HZ, points_per_band=POINTS_PER_BAND[resolution])


def force_bands(system, frequency_hz, *, rail_receptance=None, band_range=BAND_RANGE_HZ):
    """One-third-octave contact-force levels per wheel of a system's train and unevenness
    (the bands of ``band_range``, nominal centres [Hz])."""
    from ..interaction import force_band_levels

    contact = system.contact_forces(frequency_hz, PAPER_SPEED_M_S,
                                    rail_receptance=rail_receptance)
    return force_band_levels(contact, system.unevenness, *band_range)


def input_caption(data, correlation: str = "fully correlated") -> str:
    """Names the unevenness substitute and where it is extrapolated (from the metadata)."""
    note = data.metadata.get("extrapolation") or "input nowhere extrapolated"
    return (f"{correlation} nominal unevenness (substitute for the paper's Steventon data: ORE "
            f"B176 low, k$^{{-3}}$ below 1 m);\n{note}")


def unevenness_note(system, frequency_hz):
    """The extrapolation note of a system's unevenness over the figure's frequencies."""
    from ..unevenness import extrapolation_note

    k = 2.0 * np.pi * np.asarray(frequency_hz) / PAPER_SPEED_M_S
    return extrapolation_note(system.unevenness, k, PAPER_SPEED_M_S)


def band_frequency_axis(ax, centres) -> None:
    """Log band-centre axis with its label and grid (the force figures 12 and 16)."""
    ax.set_xscale("log")
    band_axis(ax, centres)
    ax.set_xlabel("One-third octave band centre frequency [Hz]")
    ax.grid(True, which="major", alpha=0.3)
