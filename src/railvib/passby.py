"""Pass-by spectra at a fixed receiver: quasi-static and dynamic parts, one-third-octave bands.

Definitions (derived in ``docs/theory/passby.rst``):

* the displacement history ``w(t)`` at the fixed receiver ``(x = 0, y)`` has the two-sided
  transform ``W(f) = int w(t) exp(-i 2 pi f t) dt`` [m/Hz] (the convention of
  :func:`railvib.moving.fixed_point_spectrum`);
* a unit-amplitude harmonic of the unevenness of rail ``s``, ``Re{exp(i k x)}`` with ``k > 0``,
  met by the wheels at ``x = a_l + v t``, excites the frequency ``w = k v``; the spectrum of the
  response to ``exp(i k x)`` is ``S_s(f; w)`` and to ``exp(-i k x)`` is ``S_s(f; -w)``;
* for stationary random unevenness with the one-sided PSD matrix ``Pin(k)`` [m^2/(rad/m)],
  ``Pin[p, q] = E[r_p r_q*]``, the expected energy spectral density of the response is::

      E|W(f)|^2 = 1/2 int_0^inf [ S(f; kv)^T Pin(k) S(f; kv)^*
                                + S(f; -kv)^T conj(Pin(k)) S(f; -kv)^* ] dk

  (the ``-w`` term takes ``conj(Pin) = Pin^T``: the printed Eq. 27 is wrong for a complex
  cross-spectrum);
* the quasi-static part is the deterministic ``|W_qs(f)|^2`` of the moving static wheel loads;
* the one-sided power spectral density during the pass-by is ``G(f) = 2 E|W(f)|^2 / T`` for
  ``f > 0`` [m^2/Hz], with ``T = L / v`` the time the train (overall length ``L``) takes to
  pass the receiver; the velocity PSD is ``(2 pi f)^2 G(f)``;
* band values are integrals of ``G`` between the IEC 61260-1 base-10 band edges, levels in dB
  re 1e-9 m/s.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from .conventions import VELOCITY_REFERENCE_M_S, level_db, third_octave_bands
from .filon import gauss_legendre, legendre_projector, spherical_bessel_orders
from .validation import as_finite_array, check_integer, check_positive

logger = logging.getLogger(__name__)

#: Below this many (line, wavenumber) points a transfer bank is computed in this process.
_PARALLEL_MIN_POINTS = 20_000


class BandQuadrature:
    """Gauss-Legendre nodes in ``f`` inside every one-third-octave band, with a Filon rule.

    A pass-by spectrum carries the train's geometry: the forces of wheelsets ``l`` and ``m``
    reach the fixed receiver with the relative factor ``exp(i 2 pi f (a_l - a_m) / v)``, whose
    ripple (period ``v / (a_l - a_m)``, 0.7 Hz for the four-car train at 250 km/h) no
    affordable node count resolves in the upper bands. The energy is therefore split by pair
    offset, ``E(f) = sum_d exp(i 2 pi f d / v) E_d(f)`` with smooth ``E_d``
    (``docs/theory/passby.rst``), and :meth:`oscillatory_band_integrals` integrates each
    ``E_d`` times its exponential exactly over the band's interpolating polynomial (Filon:
    ``int_-1^1 P_n(x) exp(i t x) dx = 2 i^n j_n(t)``). :meth:`band_integrals` is the plain
    Gauss rule for smooth densities. The nodes of all bands together are the frequency grid
    of a pass-by computation.

    Parameters
    ----------
    f_min_hz, f_max_hz : float
        Nominal range of band centres [Hz].
    nodes_per_band : int
        Gauss-Legendre nodes per band (>= 1).
    """

    def __init__(self, f_min_hz: float = 1.0, f_max_hz: float = 250.0,
                 nodes_per_band: int = 8) -> None:
        self.nodes_per_band = check_integer("nodes_per_band", nodes_per_band, minimum=1)
        self.centres, self.lower, self.upper = third_octave_bands(f_min_hz, f_max_hz)
        t, w = gauss_legendre(self.nodes_per_band)
        #: Centre and half width of each band in ``f`` [Hz], shape (nb,).
        self.middle = 0.5 * (self.upper + self.lower)
        self.half_width = 0.5 * (self.upper - self.lower)
        #: Frequencies, shape (nb, nodes_per_band) [Hz].
        self.frequency_hz = self.middle[:, None] + self.half_width[:, None] * t[None, :]
        #: Weights with ``int_band g df ~ sum weights * g(frequency_hz)`` [Hz].
        self.weights = self.half_width[:, None] * w[None, :]
        # Legendre coefficients of the interpolating polynomial from the nodes' values
        self._projector = legendre_projector(self.nodes_per_band)

    @property
    def n_bands(self) -> int:
        return self.centres.size

    def band_integrals(self, density) -> np.ndarray:
        """Integrate a smooth density sampled on ``frequency_hz.ravel()`` over each band.

        Parameters
        ----------
        density : array_like, shape (nb * nodes_per_band, ...)

        Returns
        -------
        ndarray, shape (nb, ...)
        """
        density = np.asarray(density)
        shaped = density.reshape((self.n_bands, self.nodes_per_band) + density.shape[1:])
        weights = self.weights.reshape(self.weights.shape + (1,) * (density.ndim - 1))
        return np.sum(shaped * weights, axis=1)

    def oscillatory_band_integrals(self, components, delays_s) -> np.ndarray:
        """``int_band sum_d C_d(f) exp(i 2 pi f tau_d) df`` for smooth ``C_d``, exactly in the
        exponentials (Filon-Gauss on each band's nodes).

        Parameters
        ----------
        components : array_like, shape (nb * nodes_per_band, D, ...)
            ``C_d`` at the nodes.
        delays_s : array_like, shape (D,)
            ``tau_d`` [s] (any sign).

        Returns
        -------
        ndarray of complex, shape (nb, ...)
        """
        tau = np.asarray(delays_s, dtype=float).reshape(-1)
        values = np.asarray(components)
        n_nodes = self.nodes_per_band
        shaped = values.reshape((self.n_bands, n_nodes, tau.size, -1))
        coefficients = np.einsum("nj,bjdq->bndq", self._projector, shaped)
        order = np.arange(n_nodes)
        argument = 2.0 * np.pi * self.half_width[:, None] * np.abs(tau)[None, :]   # (nb, D)
        bessel = spherical_bessel_orders(n_nodes, argument)                        # (nb, D, N)
        signs = np.where(order % 2 == 1, np.sign(tau)[:, None], 1.0) * (1j ** order)  # (D, N)
        phase = np.exp(2j * np.pi * self.middle[:, None] * tau[None, :])           # (nb, D)
        kernel = 2.0 * self.half_width[:, None, None] * phase[..., None] * bessel * signs
        result = np.einsum("bdn,bndq->bq", kernel, coefficients)
        return result.reshape((self.n_bands,) + values.shape[2:])


class SampledBands(BandQuadrature):
    """Bands made of given frequencies with given weights: plain weighted sums, the pair
    exponentials sampled like everything else.

    For comparisons with a discrete spectrum, e.g. the bins ``f_j = j / T`` of a time history
    with rectangle weights ``1 / T``: ``int_band g df ~ sum_j weights_j g(f_j)`` for every
    integrand, ``exp(i 2 pi f tau_d)`` included (which is what a finite record sees).

    Parameters
    ----------
    frequency_hz, weights_hz : array_like, shape (nb, n)
        Nodes [Hz] and weights [Hz] of each band.
    lower_hz, upper_hz : array_like, shape (nb,)
        Band edges [Hz].
    """

    def __init__(self, frequency_hz, weights_hz, lower_hz, upper_hz) -> None:
        self.frequency_hz = np.atleast_2d(as_finite_array("frequency_hz", frequency_hz))
        self.weights = np.atleast_2d(as_finite_array("weights_hz", weights_hz))
        if self.weights.shape != self.frequency_hz.shape or self.frequency_hz.size == 0:
            raise ValueError(f"weights_hz must have the shape of frequency_hz "
                             f"{self.frequency_hz.shape} (got {self.weights.shape})")
        self.nodes_per_band = self.frequency_hz.shape[1]
        self.lower = np.atleast_1d(as_finite_array("lower_hz", lower_hz))
        self.upper = np.atleast_1d(as_finite_array("upper_hz", upper_hz))
        if not self.lower.shape == self.upper.shape == (self.frequency_hz.shape[0],):
            raise ValueError(f"lower_hz and upper_hz need one edge per band "
                             f"({self.frequency_hz.shape[0]}; got {self.lower.size} and "
                             f"{self.upper.size})")
        self.centres = np.sqrt(self.lower * self.upper)

    def oscillatory_band_integrals(self, components, delays_s) -> np.ndarray:
        tau = np.asarray(delays_s, dtype=float).reshape(-1)
        values = np.asarray(components)
        f = self.frequency_hz.ravel()
        exponentials = np.exp(2j * np.pi * f[:, None] * tau[None, :])
        exponentials = exponentials.reshape(exponentials.shape + (1,) * (values.ndim - 2))
        return self.band_integrals(np.sum(values * exponentials, axis=1))


def excitation_grid(f_min_hz: float, f_max_hz: float, speed: float, slowest_wave_speed: float,
                    points_per_octave: int = 48):
    """Excitation frequencies ``w = k v`` that feed receiving frequencies in a range.

    A receiving frequency ``f`` is fed by excitation frequencies ``w = 2 pi f + kx v`` where
    ``kx`` runs over the ground's wavenumbers at ``f``; propagating waves of speed ``c`` give
    ``w`` within ``2 pi f (1 +/- v / c)``. The grid spans that range for the slowest wave
    (with a margin for the evanescent near field) on a logarithmic grid, since the widths of
    the features scale with the frequency.

    Returns
    -------
    omega : ndarray, shape (nw,)
        Excitation frequencies [rad/s], increasing.
    weights : ndarray, shape (nw,)
        Trapezoidal weights for ``int dw`` on the grid [rad/s].
    """
    speed = check_positive("speed", speed)
    slowest = check_positive("slowest_wave_speed", slowest_wave_speed)
    mach = min(speed / slowest, 0.95)
    low = 2.0 * np.pi * f_min_hz * max(1.0 - mach, 0.05) / 1.5
    high = 2.0 * np.pi * f_max_hz * (1.0 + mach) * 1.5
    n = int(np.ceil(np.log2(high / low) * points_per_octave)) + 1
    omega = np.geomspace(low, high, n)
    weights = np.empty_like(omega)
    gaps = np.diff(omega)
    weights[0], weights[-1] = gaps[0] / 2, gaps[-1] / 2
    weights[1:-1] = (gaps[1:] + gaps[:-1]) / 2
    return omega, weights


def receiver_transfer_on_line(track, ground, frequency_hz, xi, y) -> np.ndarray:
    """Ground displacement at receivers per unit rail load on the line ``w_hat = 2 pi f``.

    Parameters
    ----------
    track : TrackModel
    ground : InterfaceModel-like
        ``strip_flexibility(kx, w_hat)``, ``receiver_transfer(kx, w_hat, y)``,
        ``strip_centres``.
    frequency_hz : float
        Receiving frequency ``f`` [Hz].
    xi : array_like, shape (nk,)
        Wavenumbers [rad/m].
    y : array_like, shape (ny,)
        Receiver offsets [m].

    Returns
    -------
    ndarray of complex, shape (nk, ny, Nr)
        ``T[k, j, p]`` [m^2/N]: displacement at ``y_j`` per unit load on rail ``p``, in the
        ``(kx, w_hat)`` domain.
    """
    w_hat = np.full_like(np.asarray(xi, dtype=float), 2.0 * np.pi * frequency_hz)
    hg = ground.strip_flexibility(xi, w_hat)
    forces = track.solve(xi, w_hat, hg, ground.strip_centres).strip_forces   # (nk, Ns, Nr)
    return ground.receiver_transfer(xi, w_hat, y) @ forces                   # (nk, ny, Nr)


def unit_unevenness_spectra(transfer, xi, axle_positions, forces, speed) -> np.ndarray:
    """Fixed-point spectra per unit unevenness amplitude on each input rail.

    ``S_s(f; w) = (1/v) sum_l sum_p exp(-i xi a_l) T_p(xi, f) P_lp(w; s)`` with
    ``xi = (w - 2 pi f) / v`` (receiver at ``x = 0``).

    Parameters
    ----------
    transfer : ndarray, shape (nw, ny, Nr)
        :func:`receiver_transfer_on_line` at ``xi``.
    xi : ndarray, shape (nw,)
    axle_positions : ndarray, shape (M,)
        ``a_l`` [m] (``x = a_l + v t``).
    forces : ndarray, shape (nw, n_inputs, M, Nr)
        Contact forces per unit unevenness amplitude on each input [N/m].
    speed : float

    Returns
    -------
    ndarray of complex, shape (nw, ny, n_inputs)
        [m/Hz per m of unevenness] = [s].
    """
    phase = np.exp(-1j * xi[:, None] * np.asarray(axle_positions)[None, :])    # (nw, M)
    return np.einsum("wyp,wm,wsmp->wys", transfer, phase, forces, optimize=True) / speed


def dynamic_energy_density(s_plus, s_minus, pin, omega_weights, speed) -> np.ndarray:
    """Expected energy spectral density ``E|W(f)|^2`` of the dynamic response [m^2/Hz^2].

    ``1/(2 v) sum_j [S+_j^T Pin_j S+_j^* + S-_j^T conj(Pin_j) S-_j^*] dw_j`` with
    ``k_j = w_j / v`` (so ``dk = dw / v``).

    Parameters
    ----------
    s_plus, s_minus : ndarray, shape (..., nw, ny, n_inputs)
        ``S(f; +w_j)`` and ``S(f; -w_j)`` per unit unevenness on each input.
    pin : ndarray, shape (nw, n_inputs, n_inputs)
        One-sided PSD matrix at ``k_j`` [m^2/(rad/m)].
    omega_weights : ndarray, shape (nw,)
        Quadrature weights of the ``w`` integral [rad/s].
    speed : float

    Returns
    -------
    ndarray of float, shape (..., ny)
    """
    plus = np.einsum("...wys,wsq,...wyq->...y", s_plus, pin * omega_weights[:, None, None],
                     np.conj(s_plus), optimize=True)
    minus = np.einsum("...wys,wsq,...wyq->...y", s_minus,
                      np.conj(pin) * omega_weights[:, None, None], np.conj(s_minus),
                      optimize=True)
    return 0.5 * (plus + minus).real / speed


@dataclass(frozen=True)
class PassbyResult:
    """Pass-by spectra at fixed receivers and their one-third-octave band levels.

    Attributes
    ----------
    receivers_y_m : ndarray, shape (ny,)
    band_centres_hz, band_lower_hz, band_upper_hz : ndarray, shape (nb,)
        Exact IEC 61260-1 base-10 band frequencies [Hz].
    frequency_hz : ndarray, shape (nf,)
        Frequencies at which the PSDs are sampled [Hz].
    displacement_psd_quasi_static, displacement_psd_dynamic : ndarray, shape (nf, ny)
        One-sided displacement PSDs during the pass-by [m^2/Hz] (energy over ``T``).
    velocity_band_quasi_static, velocity_band_dynamic : ndarray, shape (nb, ny)
        Band mean-square velocities [(m/s)^2].
    duration_s : float
        ``T = L / v``.
    speed_m_s : float
    metadata : dict
        Scenario (as a mapping) and railvib version that produced the result.
    """

    receivers_y_m: np.ndarray
    band_centres_hz: np.ndarray
    band_lower_hz: np.ndarray
    band_upper_hz: np.ndarray
    frequency_hz: np.ndarray
    displacement_psd_quasi_static: np.ndarray
    displacement_psd_dynamic: np.ndarray
    velocity_band_quasi_static: np.ndarray
    velocity_band_dynamic: np.ndarray
    duration_s: float
    speed_m_s: float
    metadata: dict = field(default_factory=dict)

    @property
    def velocity_band_total(self) -> np.ndarray:
        """Band mean-square velocity of the total response [(m/s)^2], shape (nb, ny)."""
        return self.velocity_band_quasi_static + self.velocity_band_dynamic

    @property
    def level_total_db(self) -> np.ndarray:
        """Total band velocity level [dB re 1e-9 m/s], shape (nb, ny)."""
        return level_db(self.velocity_band_total, VELOCITY_REFERENCE_M_S)

    @property
    def level_dynamic_db(self) -> np.ndarray:
        """Dynamic-part band velocity level [dB re 1e-9 m/s], shape (nb, ny)."""
        return level_db(self.velocity_band_dynamic, VELOCITY_REFERENCE_M_S)

    @property
    def level_quasi_static_db(self) -> np.ndarray:
        """Quasi-static-part band velocity level [dB re 1e-9 m/s], shape (nb, ny)."""
        return level_db(self.velocity_band_quasi_static, VELOCITY_REFERENCE_M_S)

    # labelled views (railvib.labelled)
    def to_xarray(self):
        """The result as a labelled :class:`xarray.Dataset`
        (:func:`railvib.labelled.result_to_xarray`)."""
        from .labelled import result_to_xarray

        return result_to_xarray(self)

    def to_dataframe(self):
        """The band values as a tidy :class:`pandas.DataFrame`, one row per receiver and band
        (:func:`railvib.labelled.result_to_dataframe`)."""
        from .labelled import result_to_dataframe

        return result_to_dataframe(self)

    def __repr__(self) -> str:
        from .labelled import result_repr

        return result_repr(self)

    def _repr_html_(self) -> str:
        from .labelled import result_repr_html

        return result_repr_html(self)


def line_wavenumbers(frequency_hz, omega, speed) -> np.ndarray:
    """The ``xi`` of the three families a receiving frequency needs, shape (2 nw + 1,).

    ``(w - 2 pi f)/v`` for the excitations ``+w``, ``(-w - 2 pi f)/v`` for ``-w``, and
    ``-2 pi f / v`` for the moving static loads, in that order.
    """
    return np.concatenate([(omega - 2 * np.pi * frequency_hz) / speed,
                           (-omega - 2 * np.pi * frequency_hz) / speed,
                           [-2 * np.pi * frequency_hz / speed]])


def transfer_bank(track, ground, frequencies, omega, speed, y, progress=None) -> np.ndarray:
    """Receiver transfers on every receiving-frequency line, for reuse across vehicles and inputs.

    Depends on the track, the ground, the speed, the receivers and the grids only, so one bank
    serves every vehicle model and unevenness input on the same track. The lines are
    independent and run on :func:`railvib.parallel.ordered_map`'s worker processes.

    Returns
    -------
    ndarray of complex, shape (nf, 2 nw + 1, ny, Nr)
        :func:`receiver_transfer_on_line` at :func:`line_wavenumbers` of each frequency.
    """
    from .parallel import ordered_map

    frequencies = np.asarray(frequencies, dtype=float)
    y = np.atleast_1d(np.asarray(y, dtype=float))
    bank = np.empty((frequencies.size, 2 * omega.size + 1, y.size, track.n_rails), dtype=complex)

    def line(i):
        return receiver_transfer_on_line(track, ground, frequencies[i],
                                         line_wavenumbers(frequencies[i], omega, speed), y)

    # forking workers costs ~0.1 s: worth it only for banks of more than a few lines' work
    small = frequencies.size * (2 * omega.size + 1) < _PARALLEL_MIN_POINTS
    lines = ordered_map(line, frequencies.size, workers=1 if small else None)
    if progress is not None:
        lines = progress(lines, total=frequencies.size, desc="ground transfer")
    for i, value in enumerate(lines):
        bank[i] = value
    return bank


@dataclass(frozen=True)
class Excitation:
    """The excitation-frequency grid of a pass-by at one speed (:func:`excitation_grid`).

    Attributes
    ----------
    omega : ndarray, shape (nw,)
        Excitation frequencies ``w = k v`` [rad/s], increasing.
    weights : ndarray, shape (nw,)
        Quadrature weights of ``int dw`` [rad/s].
    speed : float
        Train speed ``v`` [m/s].
    """

    omega: np.ndarray
    weights: np.ndarray
    speed: float

    @classmethod
    def for_bands(cls, bands: BandQuadrature, speed: float, slowest_wave_speed: float,
                  points_per_octave: int = 48) -> "Excitation":
        """The excitations that feed the band quadrature's receiving frequencies."""
        omega, weights = excitation_grid(bands.lower[0], bands.upper[-1], speed,
                                         slowest_wave_speed, points_per_octave)
        return cls(omega=omega, weights=weights, speed=float(speed))

    @property
    def wavenumber(self) -> np.ndarray:
        """Unevenness wavenumbers ``k = w / v`` [rad/m], shape (nw,)."""
        return self.omega / self.speed


@dataclass(frozen=True)
class TrainInput:
    """What a train puts on the rails during a pass-by, on an :class:`Excitation` grid.

    Attributes
    ----------
    axle_positions : ndarray, shape (M,)
        ``a_l`` [m] (``x = a_l + v t``).
    static_loads : ndarray, shape (M, Nr)
        Static wheel loads on each rail [N] (per axle for a combined beam).
    forces : ndarray of complex, shape (nw, n_inputs, M, Nr)
        Contact forces per unit unevenness amplitude on each input at ``omega`` (> 0; the
        negative frequencies follow by conjugation) [N/m].
    pin : ndarray of complex, shape (nw, n_inputs, n_inputs)
        One-sided unevenness PSD matrix at ``k = omega / v`` [m^2/(rad/m)].
    duration_s : float
        Pass-by duration ``T = L / v`` [s].
    """

    axle_positions: np.ndarray
    static_loads: np.ndarray
    forces: np.ndarray
    pin: np.ndarray
    duration_s: float


def passby_spectra(bank, frequencies, excitation: Excitation, train: TrainInput, y, *,
                   bands: BandQuadrature, metadata: dict | None = None) -> PassbyResult:
    """Pass-by spectra at receivers ``y`` from a transfer bank: the direct (reference) path.

    The bank's transfers are multiplied out into the products ``T_p T_q^*`` exactly at each
    line's wavenumbers (:func:`line_wavenumbers`), then as in
    :func:`passby_spectra_from_products`.

    Parameters
    ----------
    bank : ndarray, shape (nf, 2 nw + 1, ny, Nr)
        :func:`transfer_bank` for ``frequencies`` (``bands.frequency_hz.ravel()``) and the
        excitation grid.
    frequencies : ndarray, shape (nf,)
        Receiving frequencies [Hz].
    excitation : Excitation
    train : TrainInput
    y : array_like, shape (ny,)
    bands : BandQuadrature
    metadata : dict, optional
    """
    y = np.atleast_1d(as_finite_array("y", y))
    bank = np.asarray(bank)

    def products(i):
        line = bank[i]                                                  # (2 nw + 1, ny, Nr)
        return line[..., :, None] * np.conj(line[..., None, :])

    return _spectra(products, np.asarray(frequencies, dtype=float), y, excitation, train,
                    bands, metadata)


def passby_spectra_from_products(table, excitation: Excitation, train: TrainInput, *,
                                 bands: BandQuadrature, metadata: dict | None = None
                                 ) -> PassbyResult:
    """Pass-by spectra from the products ``M_pq = T_p T_q^*`` of the ground transfers.

    The expectation of :func:`dynamic_energy_density`, regrouped so that the ground enters
    only through the Hermitian products of its transfers and the train only through the
    cross-spectra of its wheel forces. With the force of wheelset ``l`` relative to the phase
    of its own unevenness, ``Ft_l(w) = exp(-i w a_l / v) F_l(w)``, the spectrum per unit
    unevenness is ``S_s = sum_l exp(i 2 pi f a_l / v) sum_p T_p Ft_lps / v``, so

    ``E|W(f)|^2 = sum_d exp(i 2 pi f d / v) E_d(f)``,
    ``E_d = 1/(2 v^3) sum_j dw_j sum_pq [M_pq(xi+) B^d_pq + M_pq(xi-) conj(B^d_pq)]``,
    ``B^d = sum over pairs with a_l - a_m = d of Ft_l Pin Ft_m^H``

    (the ``-w`` family takes ``conj(Pin)``, which makes its pair term ``conj(B^d)``); the
    quasi-static energy is ``sum_d exp(i 2 pi f d / v) sum_pq M_pq(xi_0) S^d_pq / v^2`` with
    ``S^d`` the pair sums of the static loads. The ``E_d`` are smooth in ``f``; the train's
    geometry is in the exponentials, which :meth:`BandQuadrature.oscillatory_band_integrals`
    integrates exactly. The products do not depend on the speed
    (:class:`railvib.tables.ReceiverEnergyTable`).

    Parameters
    ----------
    table : ReceiverEnergyTable
        Rows at ``bands.frequency_hz.ravel()``.
    excitation : Excitation
    train : TrainInput
    bands : BandQuadrature
    metadata : dict, optional
    """
    frequencies = np.asarray(table.frequency_hz, dtype=float)
    if frequencies.shape != (bands.frequency_hz.size,) or not np.allclose(
            frequencies, bands.frequency_hz.ravel(), rtol=1e-14, atol=0):
        raise ValueError("the receiver table's rows are not the band quadrature's frequencies")
    speed = excitation.speed

    def products(i):
        f = frequencies[i]
        return table.sample(i, line_wavenumbers(f, excitation.omega, speed))

    return _spectra(products, frequencies, table.receivers_y_m, excitation, train, bands,
                    metadata)


def _pair_offsets(axle_positions):
    """The distinct offsets ``d = a_l - a_m`` [m] and the pairs' one-hot map (M*M, D)."""
    a = np.asarray(axle_positions, dtype=float)
    # rounded so that offsets equal up to round-off share one exponential
    offsets, index = np.unique(np.round(a[:, None] - a[None, :], 9), return_inverse=True)
    one_hot = np.zeros((a.size * a.size, offsets.size))
    one_hot[np.arange(a.size * a.size), index.ravel()] = 1.0
    return offsets, one_hot


def _spectra(products, frequencies, y, excitation: Excitation, train: TrainInput,
             bands: BandQuadrature, metadata) -> PassbyResult:
    """The shared core of both paths: ``products(i)`` gives ``M`` on row ``i``'s
    :func:`line_wavenumbers`, shape (2 nw + 1, ny, Nr, Nr)."""
    speed = check_positive("speed", excitation.speed)
    omega, weights = excitation.omega, excitation.weights
    nw = omega.size
    a = np.asarray(train.axle_positions, dtype=float)
    offsets, one_hot = _pair_offsets(a)
    forces = np.asarray(train.forces) * np.exp(-1j * omega[:, None] * a / speed)[:, None, :,
                                                                                    None]
    n_rails = forces.shape[-1]
    pairs = np.einsum("wslp,wst,wtmq->wlmpq", forces, train.pin, np.conj(forces))
    cross = np.einsum("wkpq,kd->wdpq", pairs.reshape(nw, a.size * a.size, n_rails, n_rails),
                      one_hot)                                                # (nw, D, Nr, Nr)
    static = np.asarray(train.static_loads, dtype=float)
    static_cross = np.einsum("lp,mq,lmd->dpq", static, static,
                             one_hot.reshape(a.size, a.size, -1))             # (D, Nr, Nr)
    dyn = np.empty((frequencies.size, offsets.size, y.size), dtype=complex)
    qs = np.empty_like(dyn)
    # the sums over (w, p, q) as matrix products: (ny, K) @ (K, D), K = 2 nw Nr^2 (the +w and
    # -w lines side by side), once per receiving frequency
    pairs_k = np.concatenate([cross, np.conj(cross)]) * np.concatenate([weights, weights])[
        :, None, None, None]
    pairs_k = pairs_k.transpose(0, 2, 3, 1).reshape(-1, offsets.size)          # (K, D)
    static_k = static_cross.transpose(1, 2, 0).reshape(-1, offsets.size)       # (Nr^2, D)
    for i in range(frequencies.size):
        m = products(i)
        lines = np.moveaxis(m[:2 * nw], 1, 0).reshape(y.size, -1)               # (ny, K)
        dyn[i] = (lines @ pairs_k).T * (0.5 / speed ** 3)
        qs[i] = (m[2 * nw].reshape(y.size, -1) @ static_k).T / speed ** 2
    return passby_result(qs, dyn, offsets / speed, frequencies, y, bands, train.duration_s,
                         speed, metadata)


def passby_result(energy_qs, energy_dyn, delays_s, frequencies, y, bands: BandQuadrature,
                  duration_s: float, speed: float, metadata: dict | None = None
                  ) -> PassbyResult:
    """Band levels from the expected energy spectral densities split by pair delay.

    ``E|W(f)|^2 = Re sum_d exp(i 2 pi f tau_d) E_d(f)`` [m^2/Hz^2]; ``G(f) = 2 E|W(f)|^2 / T``
    (one-sided PSD during the pass-by, ``f > 0``) [m^2/Hz]; the velocity band mean squares
    integrate ``(2 pi f)^2 G`` over each band with
    :meth:`BandQuadrature.oscillatory_band_integrals` (the exponentials exactly).

    Parameters
    ----------
    energy_qs, energy_dyn : ndarray of complex, shape (nf, D, ny)
        The quasi-static and dynamic ``E_d`` at ``frequencies``.
    delays_s : ndarray, shape (D,)
        ``tau_d = d / v`` [s] of the axle-pair offsets ``d``.
    frequencies : ndarray, shape (nf,)
        ``bands.frequency_hz.ravel()`` [Hz].
    y : ndarray, shape (ny,)
    bands : BandQuadrature
    duration_s : float
        ``T`` [s].
    speed : float
    metadata : dict, optional
    """
    duration_s = check_positive("duration_s", duration_s)
    frequencies = np.asarray(frequencies, dtype=float)
    delays = np.asarray(delays_s, dtype=float)
    exponentials = np.exp(2j * np.pi * frequencies[:, None] * delays[None, :])[..., None]
    velocity = (2 * np.pi * frequencies[:, None, None]) ** 2 * 2.0 / duration_s
    psd, band, unresolved = [], [], {}
    for part, energy in (("quasi_static", np.asarray(energy_qs)),
                         ("dynamic", np.asarray(energy_dyn))):
        psd.append(2.0 * np.sum(exponentials * energy, axis=1).real / duration_s)
        value = bands.oscillatory_band_integrals(velocity * energy, delays).real
        # A band energy below the Filon rule's interpolation error of its components can come
        # out negative (seen: -7e-5 of the band's sum of |components| with 2 nodes a band,
        # in quasi-static bands far below the dynamic ones). There the plain Gauss rule of the
        # spectrum, non-negative at every node, is as good as any and cannot be negative.
        negative = value < 0
        if np.any(negative):
            sampled = bands.band_integrals((2 * np.pi * frequencies[:, None]) ** 2 * psd[-1])
            value = np.where(negative, np.maximum(sampled, 0.0), value)
            unresolved[part] = int(np.count_nonzero(negative))
        band.append(value)
    metadata = dict(metadata or {})
    if unresolved:
        logger.debug("band energies below the band rule's resolution (plain Gauss rule "
                     "used): %s", unresolved)
        metadata["bands_below_rule_resolution"] = unresolved
    return PassbyResult(
        receivers_y_m=np.asarray(y, dtype=float), band_centres_hz=bands.centres,
        band_lower_hz=bands.lower, band_upper_hz=bands.upper, frequency_hz=frequencies,
        displacement_psd_quasi_static=psd[0], displacement_psd_dynamic=psd[1],
        velocity_band_quasi_static=band[0], velocity_band_dynamic=band[1],
        duration_s=duration_s, speed_m_s=float(speed), metadata=metadata)
