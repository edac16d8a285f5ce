"""What a pass-by will cost and where its model holds, known before anything is allocated.

:func:`estimate_passby` sizes the three large pieces of a pass-by from the grids the
computation itself will use (the strip table's :class:`~railvib.interface.table.TableGrid`,
the excitation grid of :func:`railvib.passby.excitation_grid`, the ky quadrature grids of the
interface): the strip table, the transfer bank and the rail receptances, the working memory
of one worker, and the work in ground evaluations. :func:`check_passby` refuses, with one line
that names the parameter and the limit, what lies outside the model's range or this machine's
memory, and warns where the model is outside its validity. :func:`railvib.build` and
:func:`railvib.mainjob.prepare_passby` call it, so the command line and the Python API follow
one rule.

The model's range (refused):

* a ground loss factor below :data:`MIN_GROUND_LOSS_FACTOR` for a ground with wave poles: a
  pole of ``G`` has the relative half width ``eta / 2``, so every wavenumber grid needs
  ~``1 / eta^2`` nodes, and an undamped ground has its poles on the real axis, where the
  wavenumber integrals do not converge at all;
* strips narrower than :data:`MIN_STRIP_WIDTH_M` (ballast stones are 30-60 mm);
* receivers, speeds and band ranges outside the limits of :mod:`railvib.scenario`.

Validity (warned): a speed near the ground's critical speed, bands that reach the
sleeper-passing frequency (which a longitudinally invariant track cannot produce), receivers
under the track.
"""

from __future__ import annotations

import logging
import math
import os
import warnings
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import numpy as np

from .scenario import ScenarioError
from .validation import format_key

logger = logging.getLogger(__name__)

#: Smallest loss factor of a ground (with wave poles) that the pass-by model supports [-].
#: Soils have small-strain damping ratios of 0.5-10 % (``eta = 2 zeta``: 0.01-0.2); the
#: strip table at 0.01 already has ~100 times the nodes of the nominal 0.1.
MIN_GROUND_LOSS_FACTOR = 0.01

#: Narrowest strip of the strip interface [m]: the strips stand for the ballast's footprint,
#: and ballast stones are 30-60 mm (EN 13450); narrower strips resolve nothing of the contact
#: and cost ``~Ns^2``.
MIN_STRIP_WIDTH_M = 0.05

#: Memory of the Python process itself with numpy, scipy and matplotlib loaded [bytes].
BASE_MEMORY_BYTES = 200 * 2**20

#: Relative work above which a run is announced as long (the nominal case is 1; it takes
#: 20-35 s cold on 2 cores).
LONG_RUN_WORK = 20.0


class PassbyRangeWarning(UserWarning):
    """A pass-by outside the validity of the longitudinally invariant model, or a long one."""


@dataclass(frozen=True)
class PassbyEstimate:
    """Sizes and work of one pass-by (see :func:`estimate_passby`).

    Attributes
    ----------
    table_shape : tuple of int
        ``(rows, columns, strips)`` of the strip table (``(0, 0, 0)``: no table).
    excitation_frequencies, receiving_frequencies : int
        ``nw`` of the excitation grid, ``nf`` of the band quadrature.
    receivers, contacts : int
        ``ny``; wheel/rail contacts ``M Nr`` of the train.
    table_bytes, body_table_bytes, bank_bytes, rail_receptance_bytes : int
        Memory of the strip table and of a separable track's body-ground table on its grid
        (values and spline coefficients), of the receiver transfers and of the rail
        receptances.
    worker_bytes : int
        Working memory of one worker computing a strip-table row or a bank line.
    workers : int
    peak_bytes : int
        All of it at once, with the Python process itself.
    work : float
        Ground evaluations ``(kx, ky)`` of the strip table and the transfer bank.
    """

    table_shape: tuple[int, int, int]
    excitation_frequencies: int
    receiving_frequencies: int
    receivers: int
    contacts: int
    table_bytes: int
    body_table_bytes: int
    bank_bytes: int
    rail_receptance_bytes: int
    worker_bytes: int
    workers: int
    peak_bytes: int
    work: float

    def relative_work(self) -> float:
        """The work over the nominal case's (:func:`railvib.default_scenario`)."""
        return self.work / NOMINAL_WORK

    def describe(self) -> str:
        rows, columns, strips = self.table_shape
        table = (f"strip table {rows} x {columns} nodes x {strips} strips "
                 f"({_gib(self.table_bytes)})" if rows else "no strip table")
        return (f"{table}, receiver transfers {self.receiving_frequencies} x "
                f"{2 * self.excitation_frequencies + 1} lines x {self.receivers} receivers "
                f"({_gib(self.bank_bytes)}), rail receptances {self.excitation_frequencies} x "
                f"{self.contacts}^2 ({_gib(self.rail_receptance_bytes)}), "
                f"{self.workers} worker(s) of {_gib(self.worker_bytes)}; peak about "
                f"{_gib(self.peak_bytes)}; work {self.relative_work():.2g} x the nominal case")


def _gib(n_bytes: float) -> str:
    return f"{n_bytes / 2**30:.2f} GiB" if n_bytes >= 2**30 else f"{n_bytes / 2**20:.0f} MiB"


def _ky_nodes(interface, omega: float, max_separation: float) -> int:
    """Nodes of the interface's ky grid at ``omega`` [rad/s] for outputs up to
    ``max_separation`` [m] (:meth:`StripInterface.quadrature_grid
    <railvib.interface.StripInterface.quadrature_grid>`)."""
    return _ky_node_count(float(omega), interface.wave_scales, 0.5 * interface.strip_width,
                          float(max_separation), interface.quadrature)


@lru_cache(maxsize=4096)
def _ky_node_count(omega, scales, half_width, max_separation, settings) -> int:
    # the grid of StripInterface.quadrature_grid, remembered: systems of the same ground and
    # interface are built again and again (a sweep, the tests), each estimated at build
    from .interface.quadrature import ky_grid

    grid, _ = ky_grid(omega, scales, half_width=half_width, max_separation=max_separation,
                      kx_floor=np.inf, settings=settings)
    return grid.nodes.size


def _grids(system, bands=None, speed=None, nodes_per_band=None, points_per_octave=None):
    """The band quadrature and the excitation frequencies ``omega`` [rad/s] of a pass-by,
    with the defaults of :meth:`System.bands <railvib.system.System.bands>` and
    :meth:`Excitation.for_bands <railvib.passby.Excitation.for_bands>`."""
    from .passby import BandQuadrature, Excitation

    speed = system.speed if speed is None else float(speed)
    grids = {} if nodes_per_band is None else {"nodes_per_band": nodes_per_band}
    quadrature = system.bands(**grids) if bands is None else BandQuadrature(*bands, **grids)
    density = {} if points_per_octave is None else {"points_per_octave": points_per_octave}
    excitation = Excitation.for_bands(quadrature, speed, system.pipeline.slowest_wave_speed,
                                      **density)
    return quadrature, excitation.omega


def _table_grid(system, omega, speed):
    """The grid of the strip table the pass-by's pipeline builds for the excitations
    ``omega`` at ``speed`` (its box: :meth:`PassbyPipeline.table_box
    <railvib.pipeline.PassbyPipeline.table_box>`)."""
    from .interface.table import TableGrid

    kx_max, omega_max = system.pipeline.table_box(omega.max(), speed)
    return TableGrid.for_interface(system.interface, kx_max=kx_max, omega_max=omega_max)


def estimate_passby(system, *, bands: tuple[float, float] | None = None, receivers=None,
                    speed: float | None = None, nodes_per_band: int | None = None,
                    points_per_octave: int | None = None) -> PassbyEstimate:
    """Memory and work of :meth:`System.passby <railvib.system.System.passby>`.

    Parameters
    ----------
    system : railvib.system.System
        With a track, a train and an unevenness.
    bands, receivers, speed, nodes_per_band, points_per_octave
        As for ``System.passby`` (default: the scenario's and the method's).

    Returns
    -------
    PassbyEstimate
    """
    from .interface.strips import _BLOCK_PAIRS, StripInterface
    from .parallel import worker_count

    speed = system.speed if speed is None else float(speed)
    y = system.receivers if receivers is None else np.atleast_1d(np.asarray(receivers, float))
    quadrature, omega = _grids(system, bands, speed, nodes_per_band, points_per_octave)
    interface = system.interface
    n_rails = system.track.n_rails
    contacts = len(system.train.axle_positions) * n_rails
    nf, nw, ny = quadrature.frequency_hz.size, omega.size, y.size
    lines = 2 * nw + 1
    # the receiver transfers: the direct path's bank (nf lines of 2 nw + 1 wavenumbers), or the
    # tables' products T_p T_q* on at most as many wavenumbers a line
    bank_bytes = nf * lines * ny * n_rails ** 2 * 16
    rail_bytes = nw * contacts ** 2 * 16
    table_shape, table_bytes, body_bytes, worker_bytes, work = (0, 0, 0), 0, 0, 0, 0.0
    if isinstance(interface, StripInterface):
        grid = _table_grid(system, omega, speed)
        strips = interface.n_strips
        table_shape = (grid.n_rows, grid.n_columns, strips)
        # complex values and the real and imaginary spline coefficients: 32 bytes a node and
        # entry, for the strip table and a separable track's body-ground table on its grid
        body = system.track.n_ground_dofs
        table_bytes = grid.n_rows * grid.n_columns * strips * 32
        body_bytes = grid.n_rows * grid.n_columns * (body * (body + 1) // 2) * 32
        # work of the rows: the integral of (columns x ky nodes) over the row coordinate,
        # sampled at a few frequencies (the row map is analytic, so this is cheap)
        sample = np.geomspace(grid.omega_floor, grid.omega_max, 8)
        row_work = [grid.columns_needed(w) * _ky_nodes(interface, w, interface.width)
                    for w in sample]
        work += float(np.trapezoid(row_work, grid.row_coordinate(sample)))
        separation = float(np.max(np.abs(y))) + interface.width / 2
        f_lines = quadrature.frequency_hz.ravel()[
            np.unique(np.linspace(0, nf - 1, 4).round().astype(int))]
        ky_lines = [_ky_nodes(interface, 2 * np.pi * f, separation) for f in f_lines]
        work += float(np.mean(ky_lines)) * lines * nf
        separations = max(ny, 1) * strips
        # the ky weights (three arrays of n_ky x separations floats) and one block of
        # (kx, ky) pairs (kr, remainder and spline temporaries, ~48 bytes a pair)
        ky_most = max(*ky_lines, row_work[-1] // max(grid.columns_needed(sample[-1]), 1))
        worker_bytes = 3 * ky_most * separations * 8 + _BLOCK_PAIRS * 48
    workers = worker_count()
    peak = (BASE_MEMORY_BYTES + table_bytes + body_bytes + bank_bytes + rail_bytes
            + workers * worker_bytes)
    return PassbyEstimate(table_shape=table_shape, excitation_frequencies=nw,
                          receiving_frequencies=nf, receivers=ny, contacts=contacts,
                          table_bytes=table_bytes, body_table_bytes=body_bytes,
                          bank_bytes=bank_bytes,
                          rail_receptance_bytes=rail_bytes, worker_bytes=worker_bytes,
                          workers=workers, peak_bytes=peak, work=work)


#: The work of the nominal case (:func:`railvib.default_scenario`) in ground evaluations: the
#: unit of :meth:`PassbyEstimate.relative_work`. A constant, not computed here, because the
#: nominal system is assembled a layer above this module; ``tests/unit/test_estimate.py``
#: recomputes it from the default scenario (a change of the grids that moves it by more than
#: 1 % fails there, with the new value to write here).
NOMINAL_WORK = 2.6443e8


def available_memory_bytes() -> int | None:
    """Memory this machine can give a new computation now [bytes] (None: unknown).

    ``MemAvailable`` of ``/proc/meminfo`` (Linux: free memory plus what the page cache can
    give back), else the physical memory (``os.sysconf``).
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _loss_factor_keys(section: Any, path: tuple = ()) -> list[tuple[tuple, float]]:
    """Every ``loss_factor`` number in a scenario section, with its key path."""
    found = []
    if isinstance(section, Mapping):
        for key, value in section.items():
            if key == "loss_factor" and isinstance(value, (int, float)):
                found.append(((*path, key), float(value)))
            else:
                found += _loss_factor_keys(value, (*path, key))
    elif isinstance(section, (list, tuple)):
        for index, value in enumerate(section):
            found += _loss_factor_keys(value, (*path, index))
    return found


def check_model_range(system) -> None:
    """Refuse a system whose ground or interface lies outside the pass-by model's range.

    Raises
    ------
    ScenarioError
        Naming the key as the scenario writes it, the value and the limit.
    """
    from .interface.strips import StripInterface

    interface = system.interface
    if not isinstance(interface, StripInterface):
        return
    eta = interface.wave_scales.loss_factor          # the ground's smallest (floored at 1e-3)
    if eta < MIN_GROUND_LOSS_FACTOR:
        keys = _loss_factor_keys(system.scenario.section("ground"))
        path, value = min(keys, key=lambda item: item[1]) if keys else (("loss_factor",), eta)
        if value == 0:
            why = ("an undamped ground has its surface-wave poles on the real wavenumber axis, "
                   "where the wavenumber integrals do not converge")
        else:
            grid = _table_grid(system, _grids(system)[1], system.speed)
            why = (f"a pole of the ground has the relative width eta/2, which the wavenumber "
                   f"grids must resolve (here a strip table of {grid.n_rows} x "
                   f"{grid.n_columns} nodes, "
                   f"{_gib(grid.n_rows * grid.n_columns * interface.n_strips * 32)})")
        raise ScenarioError(
            f"[ground] {format_key(path)} = {value:g} is below {MIN_GROUND_LOSS_FACTOR:g}, the "
            f"smallest loss factor the pass-by model supports: {why}; soils have 0.02-0.2 "
            f"(damping ratio 1-10 %): use loss_factor >= {MIN_GROUND_LOSS_FACTOR:g}")
    strip_width = interface.width / interface.n_strips
    if strip_width < MIN_STRIP_WIDTH_M * (1 - 1e-12):
        most = int(math.floor(interface.width / MIN_STRIP_WIDTH_M * (1 + 1e-12)))
        raise ScenarioError(
            f"[interface] n_strips = {interface.n_strips} makes strips {strip_width * 1e3:.3g} mm "
            f"wide over width = {interface.width:g} m; the model supports strips of at least "
            f"{MIN_STRIP_WIDTH_M * 1e3:g} mm (ballast stones are 30-60 mm: narrower strips "
            f"resolve nothing of the contact and cost ~n_strips^2): use n_strips <= {most}")


def check_passby(system) -> PassbyEstimate:
    """Refuse a pass-by beyond this machine's memory; warn where the model is outside its
    validity or the run is long. Returns the estimate.

    The warnings are :class:`PassbyRangeWarning` s, also kept in ``system.validity_warnings``
    (they go into the result's metadata).

    Raises
    ------
    ScenarioError
        If the estimated peak memory exceeds what the machine has available; the message
        names the largest part and what drives it.
    """
    estimate = estimate_passby(system)
    if logger.isEnabledFor(logging.INFO):
        logger.info("pass-by estimate: %s", estimate.describe())
    available = available_memory_bytes()
    if available is not None and estimate.peak_bytes > available:
        rows, columns, strips = estimate.table_shape
        parts = {
            "the strip table": (estimate.table_bytes + estimate.body_table_bytes,
                                f"{rows} x {columns} nodes x {strips} strips: it grows with "
                                f"[interface] n_strips, with [run] f_max_hz and with 1/eta^2 "
                                f"of the ground's smallest loss factor"),
            "the receiver transfers": (estimate.bank_bytes,
                                  "it grows with the [run] band range and receivers_y_m"),
            "the workers": (estimate.workers * estimate.worker_bytes,
                            "their ky grids grow with the farthest of [run] receivers_y_m; "
                            "fewer workers (RAILVIB_WORKERS) need less"),
            "the rail receptances": (estimate.rail_receptance_bytes,
                                     "they grow with [vehicle] n_vehicles squared"),
        }
        name, (size, driver) = max(parts.items(), key=lambda item: item[1][0])
        raise ScenarioError(
            f"this pass-by needs about {_gib(estimate.peak_bytes)} of memory, more than the "
            f"{_gib(available)} available on this machine; most of it is {name} "
            f"({_gib(size)}, {driver})")
    for message in validity_warnings(system, estimate):
        _warn(system, message)
    return estimate


def _warn(system, message: str) -> None:
    if message not in system.validity_warnings:
        system.validity_warnings.append(message)
        warnings.warn(message, PassbyRangeWarning, stacklevel=4)


def validity_warnings(system, estimate: PassbyEstimate | None = None) -> list[str]:
    """Where the scenario's pass-by is outside the validity of the model, or long."""
    notes = []
    speed = system.speed
    f_max = system.scenario.run("f_max_hz")
    spacing = system.track.sleeper_spacing if system.track is not None else None
    if spacing:
        passing = speed / spacing
        upper_edge = f_max * 10 ** (1 / 20)
        if upper_edge >= passing:
            notes.append(
                f"the bands up to {f_max:g} Hz reach the sleeper-passing frequency "
                f"speed / sleeper_spacing = {passing:.0f} Hz, which the longitudinally "
                f"invariant track does not produce: the levels near and above it miss the "
                f"parametric excitation of the sleepers")
    half_width = system.interface.width / 2
    under = [y for y in system.receivers if abs(y) < half_width]
    if under:
        notes.append(
            f"receiver(s) at {', '.join(f'{y:g}' for y in under)} m lie under the track "
            f"(|y| < width / 2 = {half_width:g} m of the track/ground contact): the result "
            f"there is the ground surface under the ballast, not free-field vibration")
    if estimate is not None and estimate.relative_work() > LONG_RUN_WORK:
        notes.append(f"this pass-by is about {estimate.relative_work():.0f} times the work of "
                     f"the nominal case (20-35 s on 2 cores without a cached strip table): "
                     f"{estimate.describe()}")
    return notes
