"""The strip flexibility tabulated on the ``(kx, w_hat)`` quadrant, with a disk cache.

The strip flexibility depends on ``(kx, w_hat)`` only (not on speed, track, vehicle or
unevenness), is even in ``kx`` and conjugate in ``w_hat``. :class:`StripTable` computes the
first Toeplitz columns once on a grid of the quadrant ``kx >= 0, w_hat >= 0`` and evaluates
anywhere by symmetry and cubic interpolation.

The grid (see ``docs/theory/interface.rst``) is uniform in the coordinates

* ``r = ln((w + w0) / w0) / row_step`` -- rows logarithmic in frequency above ``w0``;
* ``s = F(asinh(p / p_low))`` with the scaled slowness ``p = kx / (w + w0)`` -- columns
  logarithmic in ``p`` with the fine step ``pole_step`` over the band of the ground's poles
  (``p_low = 0.5 / c_fastest`` to ``p_high = 1.3 / c_slowest``), growing smoothly to the
  coarse ``static_step`` in the quasi-static region beyond.

A pole of ``G`` at the wave speed ``c`` sits at ``p = 1 / c``: on a fixed column for all
``w >> w0``, so the rows only have to follow dispersion, and at every frequency the columns
resolve its relative width ``eta / 2``. Points the grid does not represent well -- the corner
``w_hat < 2 w0`` with ``kx`` in the low-frequency pole band, ``w_hat = 0`` exactly (the
elastic value), and points outside the tabulated range -- are computed by the direct path.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np
from scipy import ndimage

from ..cache import cache_directory, cache_key, default_cache
from ..parallel import ordered_map
from ..validation import check_positive
from .base import DerivedInterface, EqualStripInterface, check_kx_omega, toeplitz_symmetric

logger = logging.getLogger(__name__)

__all__ = ["TableGrid", "StripTable", "cache_directory"]

#: Format version of the tabulated columns (part of the cache key).
TABLE_FORMAT = 1

#: The cache kind of the strip tables.
TABLE_KIND = "strip-table"

#: The modules a table's values come from (their source is part of the cache key).
TABLE_SOURCES = ("soil", "interface", "conventions.py", "validation.py", "parallel.py",
                 "filon.py")

#: ``w = 0+`` is evaluated at this fraction of ``w0`` (the damped static limit).
_ZERO_PLUS = 1e-6


def _log_cosh_2(z):
    """``ln(2 cosh z)`` without overflow."""
    z = np.abs(z)
    return z + np.log1p(np.exp(-2.0 * z))


def _softplus(z):
    return np.logaddexp(0.0, z)


#: Width of the smooth change from one column step to the next, in ``asinh(p / p_low)``.
_BLEND = 0.15


@dataclass(frozen=True)
class TableGrid:
    """The ``(kx, w_hat)`` grid of a :class:`StripTable`.

    Parameters
    ----------
    kx_max : float
        Largest ``|kx|`` tabulated [rad/m].
    omega_max : float
        Largest ``|w_hat|`` tabulated [rad/s].
    omega_floor : float
        ``w0`` [rad/s]: rows are logarithmic above it; below ``2 w0`` the low-frequency pole
        band is left to the direct path.
    slowness_low : float
        ``p_low`` [s/m], below all features (``0.5 / c_fastest``).
    slowness_mid, slowness_high : float
        The band of the Rayleigh poles [s/m] (``0.75 / cs_max`` to ``1.5 / c_slowest``).
    pole_step : float
        Column step in ``asinh(p / p_low)`` in the pole band (a relative step in ``p``).
    branch_step : float
        Column step between ``p_low`` and the pole band (body-wave branch points).
    static_step : float
        Column step below ``p_low`` and far above the pole band.
    row_step : float
        Row step in ``ln(w + w0)``.
    row_linear_step : float
        Upper bound of the row step in ``w`` itself [rad/s]: the phase ``w b / c`` of the
        Rayleigh wave between the farthest strips grows linearly in ``w``.
    """

    kx_max: float
    omega_max: float
    omega_floor: float
    slowness_low: float
    slowness_mid: float
    slowness_high: float
    pole_step: float
    branch_step: float
    static_step: float
    row_step: float
    row_linear_step: float

    def __post_init__(self):
        for name in ("kx_max", "omega_max", "omega_floor", "slowness_low", "slowness_mid",
                     "slowness_high", "pole_step", "branch_step", "static_step", "row_step",
                     "row_linear_step"):
            check_positive(f"TableGrid.{name}", getattr(self, name))
        if not self.slowness_low < self.slowness_mid < self.slowness_high:
            raise ValueError("TableGrid slowness bounds must satisfy slowness_low < "
                             f"slowness_mid < slowness_high (got {self.slowness_low!r}, "
                             f"{self.slowness_mid!r}, {self.slowness_high!r})")
        if self.omega_max <= 2.0 * self.omega_floor:
            raise ValueError(f"TableGrid.omega_max must be > 2 omega_floor = "
                             f"{2 * self.omega_floor!r} (got {self.omega_max!r})")

    @classmethod
    def for_interface(cls, interface: EqualStripInterface, *, kx_max, omega_max,
                      omega_floor=2 * np.pi * 0.02, nodes_per_width=5.0, rows_per_width=1.5,
                      rows_per_radian=1.0, static_step=0.1) -> "TableGrid":
        """A grid adapted to the interface's ground.

        Parameters
        ----------
        interface : EqualStripInterface
        kx_max, omega_max, omega_floor : float
            See the class; ``omega_max`` is the largest ``|w_hat|``, i.e.
            ``omega_excitation_max + speed_max * kx_max`` for moving-frame lines.
        nodes_per_width : float
            Columns per pole half width ``eta / 2`` (``pole_step = eta / 2 / nodes_per_width``).
        rows_per_width : float
            Rows per ``eta / 2`` in ``ln w``.
        rows_per_radian : float
            Rows per radian of the phase ``w (2b - Delta) / c_slowest``.
        static_step : float
            Column step in ``ln p`` outside the pole and branch bands.
        """
        scales = interface.wave_scales
        half_width = 0.5 * scales.loss_factor
        pole_step = half_width / check_positive("nodes_per_width", nodes_per_width)
        shear = scales.fastest_shear if scales.fastest_shear > 0 else scales.fastest
        span = max(interface.width - interface.strip_width, interface.strip_width)
        return cls(kx_max=float(kx_max), omega_max=float(omega_max),
                   omega_floor=float(omega_floor), slowness_low=0.5 / scales.fastest,
                   slowness_mid=max(0.75 / shear, 0.6 / scales.fastest),
                   slowness_high=1.5 / scales.slowest, pole_step=pole_step,
                   branch_step=2.0 * pole_step, static_step=float(static_step),
                   row_step=half_width / check_positive("rows_per_width", rows_per_width),
                   row_linear_step=scales.slowest / span / check_positive(
                       "rows_per_radian", rows_per_radian))

    # -- coordinates -------------------------------------------------------------------------
    def _column_coordinate_of_x(self, x):
        """``F(x)``: integral of the column density (steps blended by softplus functions)."""
        x_a = np.arcsinh(1.0)
        x_b = np.arcsinh(self.slowness_mid / self.slowness_low)
        x_c = np.arcsinh(self.slowness_high / self.slowness_low)
        d_s, d_m, d_p = 1 / self.static_step, 1 / self.branch_step, 1 / self.pole_step
        # both boxes end at x_c: its softplus once (the hot path of every table lookup)
        ramp = {edge: _softplus((x - edge) / _BLEND) for edge in (x_a, x_b, x_c)}

        def box(lo, hi):
            return _BLEND * (ramp[lo] - ramp[hi] - _softplus(-lo / _BLEND)
                             + _softplus(-hi / _BLEND))

        return d_s * x + (d_m - d_s) * box(x_a, x_c) + (d_p - d_m) * box(x_b, x_c)

    def column_coordinate(self, kx, omega):
        """Fractional column index of ``(|kx|, |w|)``."""
        p = np.abs(kx) / (np.abs(omega) + self.omega_floor)
        return self._column_coordinate_of_x(np.arcsinh(p / self.slowness_low))

    def row_coordinate(self, omega):
        """Fractional row index of ``|w|``."""
        omega = np.abs(omega)
        return np.log1p(omega / self.omega_floor) / self.row_step + omega / self.row_linear_step

    @property
    def n_rows(self) -> int:
        """Rows from ``w = 0+`` to two rows beyond ``omega_max``."""
        return int(np.ceil(self.row_coordinate(self.omega_max))) + 3

    @property
    def row_frequencies(self) -> np.ndarray:
        """``w_r`` of the rows [rad/s] (row 0 is ``w = 0+``), by inverting the row map
        (computed once per grid: every receiver-table row and body-table row asks)."""
        return _row_frequencies(self).copy()

    def _reach(self):
        return self.kx_max * np.exp(3 * self.row_step + 3 * self.static_step)

    @property
    def n_columns(self) -> int:
        """Columns needed by the lowest row (the widest range of scaled slowness)."""
        return int(np.ceil(self.column_coordinate(self._reach(), 0.0))) + 3

    def column_slowness(self) -> np.ndarray:
        """Scaled slowness ``p_i`` of the columns [s/m], by inverting the column map
        (computed once per grid)."""
        return _column_slowness(self).copy()

    def columns_needed(self, row_frequency) -> int:
        """Columns of one row that valid queries can reach (the rest is padding)."""
        return min(self.n_columns,
                   int(np.ceil(self.column_coordinate(self._reach(), row_frequency))) + 3)

    def contains(self, kx, omega):
        """Mask of ``(kx, w)`` the table interpolates (the rest goes to the direct path)."""
        kx, omega = np.abs(kx), np.abs(omega)
        inside = (kx <= self.kx_max) & (omega <= self.omega_max) & (omega > 0)
        corner = (omega < 2 * self.omega_floor) & (
            kx < 1.5 * self.slowness_high * (omega + self.omega_floor))
        return inside & ~corner

    def to_dict(self) -> dict:
        return {name: float(value) for name, value in asdict(self).items()}


@lru_cache(maxsize=16)
def _row_frequencies(grid: TableGrid) -> np.ndarray:
    top = grid.omega_max * 1.5 + 10 * grid.omega_floor
    omega = np.concatenate([[0.0], np.geomspace(1e-6 * grid.omega_floor, top, 400_000)])
    return np.interp(np.arange(grid.n_rows), grid.row_coordinate(omega), omega)


@lru_cache(maxsize=16)
def _column_slowness(grid: TableGrid) -> np.ndarray:
    # the inverse of the column map on 400 001 points costs ~40 ms: once per grid, not per row
    x_top = np.arcsinh(grid.kx_max * 10.0 / grid.omega_floor / grid.slowness_low)
    x = np.linspace(0.0, x_top, 400_001)
    x_nodes = np.interp(np.arange(grid.n_columns), grid._column_coordinate_of_x(x), x)
    return grid.slowness_low * np.sinh(x_nodes)


class StripTable(DerivedInterface):
    """Tabulated strip flexibility of an :class:`~railvib.interface.base.EqualStripInterface`
    (the built-in :class:`~railvib.interface.StripInterface`); same contract, faster.

    Build with :meth:`build` (or :meth:`StripInterface.tabulate
    <railvib.interface.StripInterface.tabulate>`). ``strip_flexibility`` and
    ``flexibility_columns`` interpolate; ``receiver_transfer`` is delegated to the interface's
    direct path (distant receivers oscillate in ``kx`` like ``exp(i ky y)``, and pass-by
    spectra evaluate it on lines of constant ``w_hat``, which the direct path does in one
    batch).

    Parameters
    ----------
    interface : EqualStripInterface
    grid : TableGrid
    columns : ndarray of complex, shape (n_rows, n_columns, Ns)
        First Toeplitz columns at the grid nodes [m^2/N].
    """

    def __init__(self, interface: EqualStripInterface, grid: TableGrid, columns: np.ndarray):
        columns = np.asarray(columns, dtype=complex)
        expected = (grid.n_rows, grid.n_columns, interface.n_strips)
        if columns.shape != expected:
            raise ValueError(f"StripTable.columns must have shape {expected} (got "
                             f"{columns.shape})")
        self.interface = interface
        self.grid = grid
        self.columns = columns
        # cubic B-spline coefficients (real and imaginary parts), prefiltered once
        self._coefficients = [
            np.stack([ndimage.spline_filter(part(columns[..., m]), order=3, mode="nearest")
                      for m in range(interface.n_strips)], axis=-1)
            for part in (np.real, np.imag)]

    @property
    def nbytes(self) -> int:
        """Memory held by the table (values and spline coefficients) [bytes]."""
        return self.columns.nbytes + sum(c.nbytes for c in self._coefficients)

    def __repr__(self) -> str:
        return (f"StripTable({self.interface!r}, {self.grid.n_rows} x {self.grid.n_columns} "
                f"nodes, kx_max={self.grid.kx_max:g}, omega_max={self.grid.omega_max:g})")

    def strip_flexibility(self, kx, omega) -> np.ndarray:
        """Strip flexibility ``Hg(kx, w_hat)``, shape ``(..., Ns, Ns)`` [m^2/N]; any real input."""
        return toeplitz_symmetric(self.flexibility_columns(kx, omega))

    def flexibility_columns(self, kx, omega) -> np.ndarray:
        """First Toeplitz columns, shape ``(..., Ns)`` [m^2/N], by interpolation."""
        kx, omega = check_kx_omega(kx, omega)
        shape = kx.shape
        kx, omega = kx.ravel(), omega.ravel()
        out = np.empty((kx.size, self.n_strips), dtype=complex)
        inside = self.grid.contains(kx, omega)
        if np.any(inside):
            out[inside] = self._interpolate(kx[inside], omega[inside])
        outside = ~inside
        if np.any(outside):
            beyond = (np.abs(kx) > self.grid.kx_max) | (np.abs(omega) > self.grid.omega_max)
            if np.any(beyond):
                logger.warning("StripTable: %d of %d points lie outside the table (|kx| <= "
                               "%g rad/m, |w_hat| <= %g rad/s); computing them directly",
                               int(beyond.sum()), kx.size, self.grid.kx_max,
                               self.grid.omega_max)
            out[outside] = self.interface.flexibility_columns(kx[outside], omega[outside])
        return out.reshape(shape + (self.n_strips,))

    def receiver_transfer(self, kx, omega, y) -> np.ndarray:
        """Delegated to the interface's ``receiver_transfer`` (direct path)."""
        return self.interface.receiver_transfer(kx, omega, y)

    def _interpolate(self, kx, omega):
        coordinates = np.stack([self.grid.row_coordinate(omega),
                                self.grid.column_coordinate(kx, omega)])
        result = np.empty((kx.size, self.n_strips), dtype=complex)
        for m in range(self.n_strips):
            real, imag = (ndimage.map_coordinates(c[..., m], coordinates, order=3,
                                                  mode="nearest", prefilter=False)
                          for c in self._coefficients)
            result[:, m] = real + 1j * imag
        return np.where(omega[:, None] < 0, np.conj(result), result)

    # -- building and caching ----------------------------------------------------------------
    @classmethod
    def build(cls, interface: EqualStripInterface, *, kx_max, omega_max, speed_max=0.0,
              grid: TableGrid | None = None, cache: bool = True, progress=False,
              **grid_options) -> "StripTable":
        """Tabulate the strip flexibility of ``interface`` (or load it from the cache).

        Parameters
        ----------
        interface : EqualStripInterface
        kx_max : float
            Largest ``|kx|`` needed [rad/m].
        omega_max : float
            Largest excitation frequency [rad/s]; the table reaches
            ``|w_hat| <= omega_max + speed_max * kx_max``.
        speed_max : float
            Largest speed of the moving-frame lines [m/s].
        grid : TableGrid, optional
            An explicit grid (then ``kx_max``, ``omega_max``, ``speed_max`` only document it,
            and only a table of exactly this grid is loaded from the cache).
        cache : bool
            Load from / save to :func:`railvib.cache.default_cache` (key:
            :meth:`cache_key`); off when ``RAILVIB_NO_CACHE`` is set, and for a soil without
            a :meth:`~railvib.soil.SoilModel.to_dict` identity. Without an explicit
            ``grid``, a cached table of the same ground, interface and grid resolution whose
            box is at least as large serves as well (:meth:`railvib.cache.Cache.lookup`): a
            table built for a faster train serves every slower one.
        progress : bool or callable
            ``True``: a tqdm progress bar over the rows; a callable: a tqdm-like wrapper
            ``progress(iterable, total=..., desc=...)`` (as the command line passes).
        **grid_options
            Passed to :meth:`TableGrid.for_interface`.
        """
        if not isinstance(interface, EqualStripInterface):
            raise ValueError(f"StripTable.build needs an EqualStripInterface such as a "
                             f"StripInterface (got {type(interface).__name__})")
        kx_max = check_positive("kx_max", kx_max)
        omega_max = check_positive("omega_max", omega_max)
        if not speed_max >= 0 or not np.isfinite(speed_max):
            raise ValueError(f"speed_max must be >= 0 and finite (got {speed_max!r})")
        explicit_grid = grid is not None
        if grid is None:
            grid = TableGrid.for_interface(interface, kx_max=kx_max,
                                           omega_max=omega_max + speed_max * kx_max,
                                           **grid_options)
        store = default_cache()
        if cache and store.enabled and interface.soil.to_dict() is None:
            logger.info("StripTable: %s has no to_dict() identity (SoilModel.to_dict): the "
                        "table is kept in memory only", type(interface.soil).__name__)
            cache = False
        if not cache or not store.enabled:
            return cls(interface, grid, cls._timed_compute(interface, grid, progress))
        content, family = cls._cache_content(interface, grid)
        requested = grid.to_dict()
        covers = {  # the same grid first (the result of a cold run), then any larger box
            "exact": lambda meta: meta["grid"] == requested,
            "larger": lambda meta: (meta["grid"]["kx_max"] >= grid.kx_max
                                    and meta["grid"]["omega_max"] >= grid.omega_max)}
        for which in ("exact",) if explicit_grid else ("exact", "larger"):
            found = store.lookup(
                TABLE_KIND, family, covers[which], sources=TABLE_SOURCES,
                expected=lambda meta: cls._expected(interface, TableGrid(**meta["grid"])))
            if found is not None:
                arrays, meta = found
                stored = TableGrid(**meta["grid"])
                logger.info("StripTable: loaded %d x %d nodes (kx_max %g rad/m, omega_max "
                            "%g rad/s) from the cache", stored.n_rows, stored.n_columns,
                            stored.kx_max, stored.omega_max)
                return cls(interface, stored, arrays["columns"])
        computed = []

        def compute():
            computed.append(True)
            return {"columns": cls._timed_compute(interface, grid, progress)}

        arrays = store.get_or_compute(TABLE_KIND, content, compute, family=family,
                                      sources=TABLE_SOURCES, meta={"grid": grid.to_dict()},
                                      expected=cls._expected(interface, grid))
        if not computed:    # another process computed it meanwhile
            logger.info("StripTable: loaded %d x %d nodes from the cache", grid.n_rows,
                        grid.n_columns)
        return cls(interface, grid, arrays["columns"])

    @staticmethod
    def _expected(interface, grid):
        return {"columns": ((grid.n_rows, grid.n_columns, interface.n_strips),
                            np.dtype(complex))}

    @classmethod
    def _timed_compute(cls, interface, grid, progress):
        started = time.perf_counter()
        columns = cls._compute(interface, grid, progress)
        logger.info("StripTable: built %d x %d nodes for Ns = %d in %.1f s", grid.n_rows,
                    grid.n_columns, interface.n_strips, time.perf_counter() - started)
        return columns

    @staticmethod
    def _compute(interface, grid, progress):
        slowness = grid.column_slowness()
        rows = grid.row_frequencies
        columns = np.empty((grid.n_rows, grid.n_columns, interface.n_strips), dtype=complex)

        def row(r):   # one frequency per row; all its kx nodes in one batch
            omega = rows[r] if r > 0 else _ZERO_PLUS * grid.omega_floor
            needed = grid.columns_needed(rows[r])
            kx = slowness[:needed] * (rows[r] + grid.omega_floor)
            return interface.line_flexibility(kx, np.full(needed, omega),
                                              interface.separations)

        iterator = ordered_map(row, grid.n_rows)
        if callable(progress):
            iterator = progress(iterator, total=grid.n_rows, desc="strip table")
        elif progress:
            from tqdm.auto import tqdm

            iterator = tqdm(iterator, total=grid.n_rows, desc="strip table", unit="row")
        for r, values in enumerate(iterator):
            needed = values.shape[0]
            columns[r, :needed] = values
            columns[r, needed:] = values[needed - 1]  # padding, never reached by queries
        return columns

    @staticmethod
    def _cache_content(interface: EqualStripInterface, grid: TableGrid) -> tuple[dict, dict]:
        """What a table depends on, and its family: the same without the box (``kx_max``,
        ``omega_max``), whose larger tables share the row and column nodes of smaller ones."""
        soil = interface.soil
        soil_id = soil.to_dict()
        if soil_id is None:
            raise ValueError(f"a strip table of {type(soil).__name__} has no cache key: the soil "
                             "has no to_dict() identity (SoilModel.to_dict)")
        family = {"soil": soil_id, "soil_type": type(soil).__qualname__,
                  "interface": interface.to_dict(), "table_format": TABLE_FORMAT,
                  "grid": {name: value for name, value in grid.to_dict().items()
                           if name not in ("kx_max", "omega_max")}}
        return dict(family, grid=grid.to_dict()), family

    @classmethod
    def cache_key(cls, interface: EqualStripInterface, grid: TableGrid) -> str:
        """Hash of the soil, the interface, the grid, the railvib version and the source of
        the modules the table is computed with (:data:`TABLE_SOURCES`)."""
        return cache_key(TABLE_KIND, cls._cache_content(interface, grid)[0],
                         sources=TABLE_SOURCES)
