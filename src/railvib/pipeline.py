"""The pass-by pipeline: from one soil, interface and track to pass-by spectra at any speed.

:class:`PassbyPipeline` holds everything of a pass-by that does not depend on the vehicle or
the unevenness, for one soil, interface and track (a :class:`railvib.system.System` owns one;
its :meth:`~railvib.system.System.with_models` variants share it):

* the **ground** the moving-frame kernels see: for the built-in strip interface a
  :class:`TabulatedGround` over a :class:`~railvib.interface.StripTable` whose box covers the
  fastest speed asked for so far (a table built for one speed serves every lower speed);
* the **speed-independent tables** of :mod:`railvib.tables` on that ground: the track body's
  ground stiffness (the rail receptances of a new speed then evaluate the rails exactly and
  only interpolate the smooth ground part) and the products of the ground transfers to the
  receivers per receiving frequency (the pass-by energies of a new speed only re-sample them);
* per speed, the **rail receptances** between the axles (a new speed's real cost) and, for
  grounds without a table, the **transfer bank** of the direct path.

The direct path (:meth:`PassbyPipeline.passby` with ``method="direct"``: the transfer bank of
:func:`railvib.passby.transfer_bank` and :func:`railvib.passby.passby_spectra`, the rail
receptances with the whole track solved on the interpolated strip flexibility) is kept as the
reference the tabulated path is tested against.

Everything computed is kept in memory and, when the pipeline has an ``identity`` (the model
sections of the scenario it was built from), in the disk cache (:mod:`railvib.cache`).
"""

from __future__ import annotations

import logging
from typing import Callable

import numpy as np

from .interface.base import DerivedInterface, InterfaceModel
from .passby import (BandQuadrature, Excitation, PassbyResult, TrainInput, passby_spectra,
                     passby_spectra_from_products, transfer_bank)
from .tables import BodyGroundTable, ReceiverEnergyTable

logger = logging.getLogger(__name__)

__all__ = ["PASSBY_RAIL_RULE", "PassbyPipeline", "TabulatedGround"]

#: The kx rule of the rail receptances between the axles of a pass-by: 6 panels of 6 Gauss
#: nodes per interval (the general default of :func:`railvib.moving.moving_receptance` is
#: 8 x 8, accurate to ~1e-7). Against a 16 x 10 rule the largest error of any entry is 2e-6
#: of the point receptance on the nominal soft-ground case and 1e-5 on the membrane test
#: ground (16 axles, 1-280 Hz): far below the 1e-4 that would move a contact force by 1e-3 dB
#: (tests/unit/test_system_passby_rule.py), at 1.8 times less work. Coarser rules (4 x 6)
#: miss that budget on the membrane ground's sharper cut-on. The frequencies are solved 32 at
#: a time (the numbers do not depend on it; 10 % less time than 16 at a time, measured on a
#: nominal new speed, from the per-call overheads of the rule and the table lookups).
PASSBY_RAIL_RULE = {"panels": 6, "nodes": 6, "chunk": 32}

#: Pass-by methods: the speed-independent tables where the ground has a table, the direct
#: path (reference), or the first where possible.
METHODS = ("auto", "tables", "direct")


class TabulatedGround(DerivedInterface):
    """The ground of a pass-by for the moving-frame kernels: a strip table with bounded tails.

    Inside its box the :class:`~railvib.interface.StripTable` interpolates. Moving-frame
    quadratures also reach far beyond any table (their tails are mapped to infinity, and the
    receiving-frequency lines of a pass-by run to ``|xi| ~ (w + 2 pi f) / v``); out there the
    rail receptance is ``1 / (EI kx^4)`` to a relative ``k_foundation / (EI kx^4)`` (below 1e-3
    at the table edge ``kx_max >= 40 rad/m``), and the ground transfer to a receiver a few
    metres away has decayed like ``exp(-|kx| y)``: the ground's exact value does not matter,
    only that it stays bounded and passive. Such points take the table's value at the nearest
    point of its box (same signs), which is both. The convergence of results with the box size
    is tested.

    Parameters
    ----------
    table : StripTable
    interface : InterfaceModel
        For the receiver transfer (computed directly: it depends on the receivers).
    """

    def __init__(self, table, interface) -> None:
        self.table = table
        self.interface = interface
        self.kx_max = float(table.grid.kx_max)
        self.omega_max = float(table.grid.omega_max)

    def _clamped(self, kx, w_hat):
        kx, w_hat = np.broadcast_arrays(np.asarray(kx, dtype=float),
                                        np.asarray(w_hat, dtype=float))
        return (np.sign(kx) * np.minimum(np.abs(kx), self.kx_max),
                np.sign(w_hat) * np.minimum(np.abs(w_hat), self.omega_max))

    def covers(self, kx_max: float, omega_max: float) -> bool:
        """Whether the table's box reaches ``|kx| <= kx_max``, ``|w_hat| <= omega_max``."""
        return self.kx_max >= kx_max and self.omega_max >= omega_max

    def strip_flexibility(self, kx, w_hat) -> np.ndarray:
        """``Hg`` [m^2/N], shape ``(..., Ns, Ns)``: the table, bounded beyond its box."""
        return self.table.strip_flexibility(*self._clamped(kx, w_hat))

    def receiver_transfer(self, kx, w_hat, y) -> np.ndarray:
        """Transfer from the strips to receivers at ``y`` [m^2/N] (direct quadrature)."""
        return self.interface.receiver_transfer(kx, w_hat, y)


class PassbyPipeline:
    """The pass-by chain of one soil, interface and track (see the module docstring).

    Parameters
    ----------
    soil : SoilModel
    interface : InterfaceModel
    track : TrackModel
    identity : dict, optional
        What identifies these models for the disk cache (the scenario's model sections and
        the model classes); ``None``: results are kept in memory only.
    """

    def __init__(self, soil, interface: InterfaceModel, track, *,
                 identity: dict | None = None) -> None:
        self.soil = soil
        self.interface = interface
        self.track = track
        self.identity = identity
        self._ground = None
        self._body_ground: BodyGroundTable | None = None
        self._memory: dict = {}

    # -- the ground -------------------------------------------------------------------------
    @property
    def slowest_wave_speed(self) -> float:
        """The ground's slowest wave speed [m/s] (sizes the excitation grid and the table)."""
        speeds = self.interface.wave_speeds()
        if speeds:
            return min(speeds)
        lowest = self.soil.lowest_wave_speed() if self.soil is not None else None
        return float(lowest) if lowest else 100.0

    def table_box(self, omega_excitation: float, speed: float) -> tuple[float, float]:
        """The strip table box ``(kx_max, w_hat_max)`` for excitations up to ``omega_excitation``
        [rad/s] at ``speed`` [m/s]: ``kx_max = max(40, 1.5 omega_exc / c_min)`` (where the
        ground still matters for the track) and the moving-frame frequencies reached there."""
        kx_max = max(40.0, 1.5 * float(omega_excitation) / self.slowest_wave_speed)
        return kx_max, float(omega_excitation) + float(speed) * kx_max

    def ground(self, omega_excitation: float, speed: float, progress=None):
        """The ground for excitations up to ``omega_excitation`` [rad/s] at ``speed`` [m/s].

        For an interface with a table (:meth:`~railvib.interface.InterfaceModel.tabulate`, e.g.
        the :class:`~railvib.interface.StripInterface`) a :class:`TabulatedGround` whose box
        covers :meth:`table_box` (the current one if it already does, so a table built for a
        faster speed serves every slower one); for other interfaces the interface itself.
        ``progress``: a tqdm-like wrapper shown while a table is built.
        """
        if self._ground is not None and not isinstance(self._ground, TabulatedGround):
            return self._ground                      # an interface, or a ground put in by hand
        kx_max, omega_max = self.table_box(omega_excitation, speed)
        if self._ground is None or not self._ground.covers(kx_max, omega_max):
            table = self.interface.tabulate(kx_max=kx_max, omega_max=omega_excitation,
                                            speed_max=speed, progress=progress)
            if table is None:                        # the interface serves as it is
                self._ground = self.interface
                return self._ground
            self._ground = TabulatedGround(table, self.interface)
            self._body_ground = None
        return self._ground

    def prepare(self, speeds, bands: BandQuadrature, points_per_octave: int = 48,
                progress=None) -> None:
        """Build the ground's table once, for the fastest of ``speeds`` [m/s].

        The table box (:meth:`table_box`) grows with the speed (the excitation grid reaches
        ``2 pi f_max (1 + v / c) 1.5``, the moving-frame lines ``w_hat = w + v kx``), so the
        fastest speed's table serves every slower one: a sweep calls this first and never
        builds a second table.
        """
        fastest = float(np.max(np.asarray(speeds, dtype=float)))
        excitation = Excitation.for_bands(bands, fastest, self.slowest_wave_speed,
                                          points_per_octave)
        self.ground(excitation.omega.max(), fastest, progress)

    def use_ground(self, ground) -> None:
        """Replace the ground the moving-frame kernels see (e.g. a cheap test ground).

        Such a ground is not a function of the scenario, so nothing computed on it goes to
        the disk cache.
        """
        self._ground = ground
        self._body_ground = None
        self._memory.clear()
        self.identity = None

    @property
    def tabulated(self) -> bool:
        """Whether the current ground is a strip table (the speed-independent tables need one)."""
        return isinstance(self._ground, TabulatedGround) and self._ground.interface is \
            self.interface

    # -- speed-independent tables ------------------------------------------------------------
    def body_ground(self) -> BodyGroundTable | None:
        """The track body's ground stiffness on the current strip table (None: not separable
        or no table)."""
        if not self.tabulated or self.track.n_ground_dofs <= 0:
            return None
        if self._body_ground is None or self._body_ground.table is not self._ground.table:
            table = self._ground.table
            n_independent = self.track.n_ground_dofs * (self.track.n_ground_dofs + 1) // 2
            values = self.stored(
                "body-ground", {}, lambda: BodyGroundTable.compute_nodes(self.track, table),
                shape=(table.grid.n_rows, table.grid.n_columns, n_independent))
            self._body_ground = BodyGroundTable(self.track, table, values)
        return self._body_ground

    def receiver_table(self, bands: BandQuadrature, receivers, progress=None
                       ) -> ReceiverEnergyTable:
        """The products of the ground transfers at the band quadrature's frequencies."""
        if not self.tabulated:
            raise ValueError("the receiver tables need a strip-table ground (the interface is "
                             f"{type(self.interface).__name__}); use method='direct'")
        receivers = np.atleast_1d(np.asarray(receivers, dtype=float))
        frequencies = bands.frequency_hz.ravel()
        grid = self._ground.table.grid

        def compute():
            table = ReceiverEnergyTable.build(self.track, self._ground, frequencies, receivers,
                                              grid, progress=progress)
            return table.to_arrays()

        content = {"frequencies": frequencies, "receivers": receivers}
        arrays = self.stored("receiver-table", content, compute,
                              names=ReceiverEnergyTable.ARRAY_NAMES)
        # the interpolants are built once per table, not once per speed
        return self.stored("receiver-table-object", content,
                            lambda: ReceiverEnergyTable.from_arrays(arrays, grid), memory=True)

    # -- per speed -----------------------------------------------------------------------------
    def rail_receptance(self, omega, speed: float, positions, *, method: str = "tables",
                        progress=None) -> np.ndarray:
        """Moving-frame rail receptances between the contacts, shape (nw, M Nr, M Nr) [m/N].

        At the excitation frequencies ``omega`` [rad/s] and ``speed`` [m/s] of the current
        ground (:meth:`ground`). With ``method="tables"`` and a separable track on a strip
        table, the rails are evaluated exactly at every node and the ground part comes from
        :meth:`body_ground`; otherwise the whole track is solved on the (interpolated) strip
        flexibility.
        """
        positions = np.asarray(positions, dtype=float)
        omega = np.asarray(omega, dtype=float)
        separated = method == "tables" and self.tabulated and self.track.n_ground_dofs > 0

        def compute():      # the body table only when the receptances are not stored yet
            body = self.body_ground() if separated else None
            return _blockwise_rail_receptance(self.track, self._ground, omega, speed,
                                              positions, body, progress)

        contacts = positions.size * self.track.n_rails
        return self.stored(
            "rail-receptance",
            {"speed": float(speed), "positions": positions, "omega": omega,
             "rule": PASSBY_RAIL_RULE, "separated": separated}, compute,
            shape=(omega.size, contacts, contacts))

    def transfer_bank(self, frequencies, excitation: Excitation, receivers, progress=None
                      ) -> np.ndarray:
        """The direct path's receiver transfers on every receiving-frequency line."""
        receivers = np.atleast_1d(np.asarray(receivers, dtype=float))
        return self.stored(
            "transfer-bank", {"speed": excitation.speed, "receivers": receivers,
                              "frequencies": frequencies, "omega": excitation.omega},
            lambda: transfer_bank(self.track, self._ground, frequencies, excitation.omega,
                                  excitation.speed, receivers, progress),
            shape=(len(frequencies), 2 * excitation.omega.size + 1, receivers.size,
                   self.track.n_rails))

    def passby(self, train, unevenness, *, speed: float, receivers, bands: BandQuadrature,
               points_per_octave: int = 48, method: str = "auto", progress=None,
               metadata: dict | None = None) -> PassbyResult:
        """Pass-by spectra and band levels of ``train`` on ``unevenness`` at ``speed``.

        Parameters
        ----------
        train : VehicleModel
            Usually a :class:`~railvib.vehicle.Train` (axle positions, static loads,
            receptances, contact springs).
        unevenness : UnevennessModel
        speed : float
            Train speed [m/s], already validated.
        receivers : ndarray, shape (ny,)
            Distances from the track centreline [m].
        bands : BandQuadrature
        points_per_octave : int
            Density of the excitation grid.
        method : {"auto", "tables", "direct"}
            ``"tables"``: the speed-independent tables (needs a strip-table ground);
            ``"direct"``: the transfer bank and the whole-track rail receptances (the
            reference); ``"auto"``: tables where possible.
        progress : callable, optional
            A tqdm-like wrapper ``progress(iterable, total=..., desc=...)``.
        metadata : dict, optional
            Stored in the result.
        """
        from .interaction import contact_forces, input_psd

        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)} (got {method!r})")
        excitation = Excitation.for_bands(bands, speed, self.slowest_wave_speed,
                                          points_per_octave)
        self.ground(excitation.omega.max(), speed, progress)
        if method == "auto":
            method = "tables" if self.tabulated else "direct"
        elif method == "tables" and not self.tabulated:
            raise ValueError("method='tables' needs a strip-table ground (the interface is "
                             f"{type(self.interface).__name__}); use method='direct'")
        n_rails = self.track.n_rails
        positions = np.asarray(train.axle_positions, dtype=float)
        rail = self.rail_receptance(excitation.omega, speed, positions, method=method,
                                    progress=progress)
        contact = contact_forces(train, self.track, self._ground, excitation.omega / (2 * np.pi),
                                 speed, rail_receptance=rail)
        shape = (positions.size, n_rails)
        loads = TrainInput(
            axle_positions=positions,
            static_loads=np.asarray(train.static_wheel_loads(), dtype=float).reshape(shape),
            forces=contact.forces.reshape(excitation.omega.size, len(contact.inputs), *shape),
            pin=input_psd(unevenness, excitation.wavenumber, n_rails),
            duration_s=train.length / speed)
        metadata = dict(metadata or {}, method=method)
        if method == "tables":
            table = self.receiver_table(bands, receivers, progress)
            return passby_spectra_from_products(table, excitation, loads, bands=bands,
                                                metadata=metadata)
        frequencies = bands.frequency_hz.ravel()
        bank = self.transfer_bank(frequencies, excitation, receivers, progress)
        return passby_spectra(bank, frequencies, excitation, loads, receivers, bands=bands,
                              metadata=metadata)

    # -- storage -------------------------------------------------------------------------------
    def stored(self, kind: str, content: dict, compute: Callable, names=None,
               memory: bool = False, shape=None):
        """``compute()`` kept in memory and, with an identity, on disk.

        For anything derived from this pipeline's soil, interface and track (and its current
        ground table), e.g. the transfer lines of a time history.

        ``content`` is what the result depends on besides the models and the ground's table
        grid, which the key adds; ``names``: the keys of a mapping of arrays that ``compute``
        returns (None: it returns one array); ``memory``: never on disk (any object);
        ``shape``: the shape of the complex array ``compute`` returns, where known in advance
        (the disk cache checks it).
        """
        from .cache import cache_key

        grid = self._ground.table.grid.to_dict() if isinstance(self._ground,
                                                               TabulatedGround) else None
        full = dict(content, models=self.identity, table=grid,
                    ground=None if self.identity is not None else id(self._ground))
        key = (kind, cache_key(kind, full))
        if key not in self._memory:
            self._memory[key] = (compute() if self.identity is None or memory
                                 else _disk_stored(kind, full, compute, names, shape))
        return self._memory[key]


def _disk_stored(kind: str, content: dict, compute: Callable, names=None, shape=None):
    """An array (``names`` None), or a mapping of the named arrays, through the disk cache
    (:func:`railvib.cache.default_cache`: verified on load, locked, atomic); ``shape``: the
    complex array's shape where the caller knows it (checked on load and after computing)."""
    from .cache import default_cache

    if names is None:
        expected = None if shape is None else {"value": (tuple(shape), np.dtype(complex))}
        return default_cache().get_or_compute(kind, content, lambda: {"value": compute()},
                                              expected=expected)["value"]
    arrays = default_cache().get_or_compute(kind, content, compute)
    missing = set(names) - set(arrays)
    if missing:
        raise RuntimeError(f"internal error: the {kind} entry lacks {sorted(missing)}")
    return arrays


def _blockwise_rail_receptance(track, ground, omega, speed, positions, body_ground=None,
                               progress=None) -> np.ndarray:
    """:func:`~railvib.interaction.rail_receptance_matrix` in blocks of frequencies spread
    over the worker processes (:func:`railvib.parallel.ordered_map`)."""
    from . import interaction
    from .parallel import ordered_map, worker_count

    # a few blocks per worker balance the load; each block is at least one of the kernel's
    # chunks of frequencies
    chunk = PASSBY_RAIL_RULE["chunk"]
    blocks = max(1, min(4 * worker_count(), int(np.ceil(omega.size / chunk))))
    edges = np.linspace(0, omega.size, blocks + 1).round().astype(int)

    def block(i):
        return interaction.rail_receptance_matrix(track, ground, omega[edges[i]:edges[i + 1]],
                                                  speed, positions, body_ground=body_ground,
                                                  **PASSBY_RAIL_RULE)

    results = ordered_map(block, blocks)
    if progress is not None:
        results = progress(results, total=blocks, desc="rail receptances")
    return np.concatenate(list(results), axis=0)
