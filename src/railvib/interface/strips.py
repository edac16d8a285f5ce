"""The strip interface: the track/ground contact of width ``2b`` split into ``Ns`` equal strips.

The direct (reference) path: every requested ``(kx, omega)`` by ky quadrature of the soil's
surface compliance, with the high-wavenumber asymptote integrated in closed form. For many
``(kx, omega)`` pairs use :meth:`StripInterface.tabulate` (a :class:`~railvib.interface.StripTable`).
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Callable, NamedTuple

import numpy as np
from scipy.interpolate import CubicSpline

from ..soil.base import SoilModel
from ..validation import as_finite_array, check_integer, check_positive
from .base import EqualStripInterface, check_kx_omega, toeplitz_symmetric  # noqa: F401
from .quadrature import (PanelGrid, QuadratureSettings, WaveScales, asymptote_integral, ky_grid,
                         ky_grid_floor, line_weights, panel_breakpoints, soil_wave_scales)

if TYPE_CHECKING:
    from .table import StripTable

logger = logging.getLogger(__name__)

__all__ = ["StripInterface", "toeplitz_symmetric", "check_kx_omega", "radial_quadrature"]

#: Largest number of (kx, ky) pairs evaluated at once (bounds the memory of one block).
_BLOCK_PAIRS = 1 << 21

#: Points per panel of the 1-D ``kr`` grid on which ``G`` is splined (see ``interpolate_kr``).
_KR_POINTS_PER_PANEL = 16

#: Frequencies whose quadrature state a :class:`StripInterface` keeps (oldest dropped first).
_STATES_KEPT = 8


class _FrequencyState(NamedTuple):
    """The ``kx``-independent part of one frequency's ky quadrature."""

    grid: PanelGrid
    kappa: float
    a_coef: complex
    b_coef: complex
    d_coef: complex
    weights: np.ndarray
    remainder: Callable
    splines: dict


def radial_quadrature(function, kx, ky, weights) -> np.ndarray:
    """The ky quadrature of a function of ``kr = sqrt(kx^2 + ky^2)`` at every ``kx``.

    ``out[i, s] = sum_j function(sqrt(kx[i]^2 + ky[j]^2)) * weights[j, s]``.

    Parameters
    ----------
    function : callable
        ``function(kr)`` of a 2-D array ``kr`` [rad/m]: complex values of the same shape, or
        real ones of shape ``kr.shape + (2,)`` (the real and imaginary parts, e.g. a
        :class:`scipy.interpolate.CubicSpline` of both: a real spline of two columns
        evaluates in 80 % of the time of a complex one); evaluated in blocks of at most
        :data:`_BLOCK_PAIRS` values, one row per ``kx``.
    kx : ndarray, shape (nkx,)
        Longitudinal wavenumbers [rad/m].
    ky : ndarray, shape (nky,)
        Quadrature nodes [rad/m], increasing.
    weights : ndarray of float, shape (nky, nsep)
        Real quadrature weights times the strip and distance weights.

    Returns
    -------
    ndarray of complex, shape (nkx, nsep)

    Notes
    -----
    Rows run along ``ky``, so consecutive ``kr`` fall in the same or the next knot interval,
    where the interval search of scipy's :class:`~scipy.interpolate.PPoly` starts;
    ``sqrt(kx^2 + ky^2)`` instead of :func:`numpy.hypot` (which guards against an overflow
    no wavenumber reaches, at twice the cost); the real and imaginary parts are two real
    columns of one real matrix product (``weights`` cast to complex would cost four times
    the flops).
    """
    kx = np.asarray(kx, dtype=float)
    ky_squared = np.asarray(ky, dtype=float) ** 2
    weights_rows = np.ascontiguousarray(np.asarray(weights, dtype=float).T)   # (nsep, nky)
    out = np.empty((kx.size, weights_rows.shape[0]), dtype=complex)
    block = max(1, _BLOCK_PAIRS // max(ky_squared.size, 1))
    for start in range(0, kx.size, block):
        rows = kx[start:start + block]
        kr = np.sqrt(rows[:, None] ** 2 + ky_squared[None, :])
        values = function(kr)
        if np.iscomplexobj(values):
            values = np.ascontiguousarray(values).view(float)
        parts = np.asarray(values, dtype=float).reshape(rows.size, ky_squared.size, 2)
        out[start:start + block] = np.matmul(weights_rows, parts).view(complex)[..., 0]
    return out


class StripInterface(EqualStripInterface):
    """``Ns`` equal strips of uniform traction over the contact width (paper Section 3.3).

    Parameters
    ----------
    soil : SoilModel
        The ground; only ``surface_compliance`` and ``high_wavenumber_asymptote`` are used.
    n_strips : int
        Number of strips ``Ns >= 1``.
    width : float
        Contact width ``2b > 0`` [m].
    quadrature : QuadratureSettings, optional
        Resolution of the ky quadrature (defaults converge to ~1e-5 relative; see the tests).
    wave_scales : WaveScales, optional
        Wave speeds and damping that place the quadrature nodes; read from the soil's
        materials by default (:func:`~railvib.interface.quadrature.soil_wave_scales`).
    interpolate_kr : bool or None
        At one frequency ``G`` depends on ``kr`` only: evaluate it once on a fine 1-D ``kr``
        grid (the panel rule of the ky grid, 16 points per panel) and spline it to every
        ``(kx, ky)`` pair, instead of calling the soil for each pair (``False``). ``None``
        (default) does so when one frequency has more than ``kr_threshold`` pairs. The two
        agree to ~1e-8 (tested).
    kr_threshold : int
        See ``interpolate_kr``.

    Notes
    -----
    ``Hg[j, i]`` is the displacement on the centre line of strip ``j`` per unit force per unit
    length on strip ``i``:
    ``(1/pi) int_0^inf G(sqrt(kx^2 + ky^2), omega) sinc(ky Delta/2) cos(ky (y_j - y_i)) dky``.
    """

    name = "strips"

    def __init__(self, soil, n_strips: int = 8, width: float = 3.2, *,
                 quadrature: QuadratureSettings | None = None,
                 wave_scales: WaveScales | None = None, interpolate_kr: bool | None = None,
                 kr_threshold: int = 20_000):
        if not isinstance(soil, SoilModel):
            raise ValueError(f"StripInterface.soil must be a SoilModel (got "
                             f"{type(soil).__name__})")
        self._soil = soil
        self._n_strips = check_integer("StripInterface.n_strips", n_strips, minimum=1)
        self._width = check_positive("StripInterface.width", width)
        if quadrature is None:
            quadrature = QuadratureSettings()
        if not isinstance(quadrature, QuadratureSettings):
            raise ValueError("StripInterface.quadrature must be a QuadratureSettings "
                             f"(got {type(quadrature).__name__})")
        self.quadrature = quadrature
        self.wave_scales = soil_wave_scales(soil) if wave_scales is None else WaveScales(
            *wave_scales)
        if interpolate_kr not in (None, True, False):
            raise ValueError(f"StripInterface.interpolate_kr must be None, True or False (got "
                             f"{interpolate_kr!r})")
        self.interpolate_kr = interpolate_kr
        self.kr_threshold = check_integer("StripInterface.kr_threshold", kr_threshold,
                                          minimum=0)

    # -- parameters --------------------------------------------------------------------------
    @property
    def soil(self):
        """The ground model."""
        return self._soil

    @property
    def n_strips(self) -> int:
        return self._n_strips

    @property
    def width(self) -> float:
        return self._width

    def to_dict(self) -> dict:
        """Parameters identifying the interface (used in cache keys)."""
        q = self.quadrature
        return {"model": self.name, "n_strips": self.n_strips, "width": self.width,
                "quadrature": {"order": q.order, "pole_panels": q.pole_panels,
                               "static_ratio": q.static_ratio,
                               "oscillation_panels": q.oscillation_panels, "tail": q.tail,
                               "pole_tail": q.pole_tail, "filon": q.filon},
                "wave_scales": [float(v) for v in self.wave_scales]}

    def __repr__(self) -> str:
        return (f"StripInterface(soil={self.soil!r}, n_strips={self.n_strips}, "
                f"width={self.width!r})")

    def tabulate(self, *, kx_max: float, omega_max: float, speed_max: float = 0.0,
                 progress=None, **options) -> StripTable:
        """A :class:`~railvib.interface.StripTable` of this interface (cached on disk).

        See :meth:`StripTable.build <railvib.interface.StripTable.build>` for the options.
        """
        from .table import StripTable

        return StripTable.build(self, kx_max=kx_max, omega_max=omega_max,
                                speed_max=speed_max, progress=progress, **options)

    # -- results -----------------------------------------------------------------------------
    def receiver_transfer(self, kx, omega, y) -> np.ndarray:
        """Displacement at lateral positions ``y`` per unit force on each strip.

        Parameters
        ----------
        kx, omega : array_like
            As for :meth:`strip_flexibility`.
        y : array_like, shape (ny,) or scalar
            Lateral receiver positions [m] (``y = 0`` on the track centre line).

        Returns
        -------
        ndarray of complex, shape ``np.broadcast(kx, omega).shape + (ny, Ns)`` [m^2/N]
        """
        kx, omega = check_kx_omega(kx, omega)
        y = np.atleast_1d(as_finite_array("y", y))
        if y.ndim != 1:
            raise ValueError(f"y must be a scalar or a 1-D array (got shape {y.shape})")
        distances = y[:, None] - self.strip_centres[None, :]
        flat = self.line_flexibility(kx, omega, distances.ravel())
        return flat.reshape(kx.shape + distances.shape)

    def line_flexibility(self, kx, omega, separations) -> np.ndarray:
        """Displacement at lateral distances ``b`` [m] from the centre of one loaded strip,
        shape ``S + (nsep,)`` [m^2/N] (:meth:`EqualStripInterface.line_flexibility
        <railvib.interface.EqualStripInterface.line_flexibility>`), by direct ky quadrature,
        vectorised over ``kx`` at each frequency."""
        separations = np.abs(np.asarray(separations, dtype=float).ravel())
        shape = np.broadcast(kx, omega).shape
        kx_flat = np.abs(np.broadcast_to(kx, shape)).ravel()
        omega_flat = np.broadcast_to(omega, shape).ravel()
        out = np.empty((kx_flat.size, separations.size), dtype=complex)
        frequencies, inverse = np.unique(np.abs(omega_flat), return_inverse=True)
        for index, frequency in enumerate(frequencies):  # vectorised over kx at each frequency
            members = np.flatnonzero(inverse == index)
            out[members] = self._at_frequency(kx_flat[members], frequency, separations)
        negative = omega_flat < 0
        out[negative] = np.conj(out[negative])
        return out.reshape(shape + (separations.size,))

    def quadrature_grid(self, omega, *, max_separation=None, kx_floor=np.inf, stop=None):
        """The ky grid used at frequency ``|omega|`` and the regularising ``kappa``."""
        if max_separation is None:
            max_separation = self.width
        return ky_grid(omega, self.wave_scales, half_width=0.5 * self.strip_width,
                       max_separation=max_separation, kx_floor=kx_floor,
                       settings=self.quadrature, stop=stop)

    def _at_frequency(self, kx, omega, separations):
        """``(nkx, nsep)`` line flexibilities at one frequency ``omega >= 0``."""
        positive = kx[kx > 0]
        kx_floor = float(positive.min()) if positive.size else np.inf
        state = self._frequency_state(omega, separations, kx_floor)
        result = asymptote_integral(state.a_coef, state.b_coef, state.kappa, kx,
                                    0.5 * self.strip_width, separations, state.d_coef)
        nodes = state.grid.nodes
        interpolate = self.interpolate_kr
        if interpolate is None:
            interpolate = kx.size * nodes.size > self.kr_threshold
        remainder = (self._remainder_spline(state, omega, kx, kx_floor) if interpolate
                     else state.remainder)
        return result + radial_quadrature(remainder, kx, nodes, state.weights)

    def _frequency_state(self, omega, separations, kx_floor):
        """What one frequency's quadrature needs whatever its ``kx``: the ky grid, the
        asymptote and its weights (kept for the last few frequencies: a receiver-table row
        asks for the same frequency several times, a few ``kx`` each time)."""
        max_separation = float(separations.max(initial=0.0))
        half_width = 0.5 * self.strip_width
        # the grid depends on the smallest kx only where its panel floor binds (see
        # ky_grid_floor); elsewhere one state serves every call at this frequency
        floor = ky_grid_floor(omega, self.wave_scales, half_width=half_width,
                              max_separation=max_separation, kx_floor=kx_floor,
                              settings=self.quadrature)
        key = (float(omega), separations.tobytes(), floor, self.quadrature, self.wave_scales)
        cache = self.__dict__.setdefault("_states", {})
        state = cache.get(key)
        if state is not None:
            return state
        grid, kappa = self.quadrature_grid(omega, max_separation=max_separation,
                                           kx_floor=kx_floor)
        a_coef, b_coef = (np.asarray(c).item() for c in
                          self.soil.high_wavenumber_asymptote(omega))
        weights = line_weights(grid, half_width, separations)
        d_coef = self._cubic_coefficient(omega, a_coef, b_coef, kappa, grid)
        soil = self.soil

        def remainder(kr):
            q2 = kr**2 + kappa**2
            return (soil.surface_compliance(kr, omega) - a_coef - b_coef / np.sqrt(q2)
                    - d_coef / q2**1.5)

        state = _FrequencyState(grid, kappa, a_coef, b_coef, d_coef, weights, remainder, {})
        if len(cache) >= _STATES_KEPT:
            cache.pop(next(iter(cache)))
        cache[key] = state
        return state

    def __getstate__(self):
        state = self.__dict__.copy()
        state.pop("_states", None)     # a cache of closures and splines, rebuilt on demand
        return state

    def _cubic_coefficient(self, omega, a_coef, b_coef, kappa, grid):
        """``D`` such that ``G - A - B/q - D/q^3`` (``q^2 = kr^2 + kappa^2``) is ``O(kr**-5)``.

        ``G = A + B/kr + C/kr^3 + ...``; ``B/q = B/kr - B kappa^2/(2 kr^3) + ...``, so
        ``D = C + B kappa^2 / 2``, with ``C`` read from ``G`` at the end of the ky grid (where
        the next term is ``(k_poles / kr)^2`` smaller). Zero when ``kappa = 0``.
        """
        if kappa <= 0:
            return 0.0
        k_end = float(grid.breakpoints[-1])
        g_end = np.asarray(self.soil.surface_compliance(k_end, omega)).item()
        c_coef = (g_end - a_coef - b_coef / k_end) * k_end**3
        return c_coef + 0.5 * b_coef * kappa**2

    def _remainder_spline(self, state, omega, kx, kx_floor):
        """A cubic spline of the remainder ``G - asymptote`` over every ``kr`` the ky
        quadrature visits (its real and imaginary parts as two columns: values of shape
        ``kr.shape + (2,)``).

        The nodes follow the same panel rule as the ky grid (pole band, quasi-static growth)
        with :data:`_KR_POINTS_PER_PANEL` points per panel, so that every feature of ``G`` is
        sampled at least as finely as the quadrature integrates it. At ``omega > 0`` the
        spline spans ``kr`` from 0 to a length that doubles as needed (kept in the
        frequency's state: the calls of one receiver-table row share it, and a call's
        result does not depend on the calls before it); at ``omega = 0`` it starts at the
        smallest ``kx``, whose ``1 / kr`` cusp sets the panel floor.
        """
        scales, settings = self.wave_scales, self.quadrature
        k_low = omega / scales.fastest
        k_high = 1.25 * omega / scales.slowest
        k_end = float(state.grid.breakpoints[-1])
        stop = float(np.hypot(kx.max(), k_end))
        if k_low > 0:
            length = k_end * 2.0 ** max(0, int(np.ceil(np.log2(stop / k_end))))
            spline = state.splines.get(length)
            if spline is not None:
                return spline
            start, k_floor = 0.0, k_low
        else:
            start = float(kx.min())
            k_floor = min(x for x in (kx_floor, stop) if x > 0)
            length = stop
        edges = panel_breakpoints(start, length * (1 + 1e-12), k_low=k_low, k_high=k_high,
                                  loss_factor=scales.loss_factor, k_floor=k_floor,
                                  h_cap=np.inf, settings=settings)
        fractions = np.arange(_KR_POINTS_PER_PANEL) / _KR_POINTS_PER_PANEL
        nodes = np.append((edges[:-1, None] + np.diff(edges)[:, None] * fractions).ravel(),
                          edges[-1])
        values = state.remainder(nodes)
        spline = CubicSpline(nodes, np.stack([values.real, values.imag], axis=-1))
        if k_low > 0:
            state.splines[length] = spline
        return spline
