"""The moving frame: receptances and fixed-point spectra of loads moving along the track.

Conventions (``docs/theory/moving_frame.rst`` derives every formula here):

* time dependence ``exp(+i w t)``; spatial transform ``F(k) = int f(x) exp(-i k x) dx``,
  inverse ``f(x) = 1/(2 pi) int F(k) exp(+i k x) dk``;
* a load ``P exp(i w t)`` at ``x = a + v t`` (``v > 0``: the train runs towards ``+x``; a
  larger ``a`` is further ahead) excites wavenumber ``kx`` at ``w_hat = w - kx v``;
* rail ``p`` at the moving coordinate ``x_hat = x - a - v t`` moves by
  ``exp(i w t) (1/2 pi) int H_ps(kx, w - kx v) exp(i kx x_hat) dkx`` per unit load on rail
  ``s`` (paper Eq. 5, same convention);
* the fixed-point spectrum is the forward time transform ``S(f) = int w(t) exp(-i 2 pi f t) dt``
  (two-sided, a density per Hz; ``w(t) = int S(f) exp(i 2 pi f t) df``), which for one moving
  load is ``S = (1/v) exp(i xi (x - a)) Hy(xi, y, 2 pi f) F(xi, 2 pi f)`` at
  ``xi = (w - 2 pi f) / v``: the prefactor is ``1/v`` (the paper's ``1/(2 pi v)`` belongs to its
  own time-transform convention).

The ground enters as an object with ``strip_flexibility(kx, w_hat)`` (an
:class:`~railvib.interface.InterfaceModel` or a tabulated ``StripTable``), ``strip_centres``
and, for ground spectra, ``receiver_transfer(kx, w_hat, y)``; or as a bare callable
``strip_flexibility(kx, w_hat)`` together with ``strip_centres``.

The ``kx`` rules and integrals these results are built on live in :mod:`railvib.kx_integrals`
(their names are importable from here as well).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .interface.base import InterfaceModel
from .kx_integrals import (MAX_PEAKS, Ground, KxQuadrature,  # noqa: F401 (re-exported)
                           StripFlexibility, _exponential_integral_4, _frequencies, _ground_nodes,
                           _line_evaluator, _strip_callable, _two_pass,
                           doppler_breakpoints, ground_wave_speeds, kx_quadrature,
                           moving_frame_extent, moving_quadrature, oscillatory_integrals)
from .validation import as_finite_array, check_nonnegative, check_positive

if TYPE_CHECKING:
    from .track.base import TrackModel


def _rail_on_line(track, ground, omega, speed, strip_centres, wave_speeds, quadrature,
                  options, body_ground=None):
    """Quadrature, ``w_hat`` and rail receptances on its nodes, shape (nw, nk, Nr, Nr)."""
    function, centres = _strip_callable(ground, strip_centres)
    if quadrature is None:
        options = dict(options)
        max_peaks = options.pop("max_peaks", MAX_PEAKS)
        return _two_pass(track, function, centres, ground, omega, speed, wave_speeds,
                         max_peaks, body_ground, options, samples=True)
    return (quadrature,) + _line_evaluator(track, function, centres, omega, speed,
                                           body_ground)(quadrature)


def _require_receiver_transfer(ground) -> None:
    if not isinstance(ground, InterfaceModel):
        raise ValueError("ground responses need an InterfaceModel, whose receiver_transfer(kx, "
                         f"w_hat, y) they use (got {type(ground).__name__}); pass the interface, "
                         "not a bare strip_flexibility callable")



def moving_receptance(track: TrackModel, ground: Ground, omega: ArrayLike, speed: float,
                      positions: ArrayLike = (0.0,), *, strip_centres: ArrayLike | None = None,
                      wave_speeds: Sequence[float] | None = None,
                      quadrature: KxQuadrature | None = None, chunk: int = 16,
                      body_ground: StripFlexibility | None = None,
                      **options) -> NDArray[np.complex128]:
    """Moving-frame receptance of the track between loads at the offsets ``positions``.

    ``Rr[w, l Nr + p, m Nr + s] = (1/2 pi) int H_ps(kx, w - kx v) exp(i kx (a_l - a_m)) dkx``:
    the displacement of rail ``p`` at load ``l`` per unit harmonic load ``exp(i w t)`` on
    rail ``s`` at load ``m``, all loads moving at ``v`` (paper Eq. 5 at the axle offsets).
    Not symmetric for ``v > 0``: ``Rr(a_l - a_m) != Rr(a_m - a_l)``. For the single-beam track
    (``Nr = 1``) it is per unit total load of the axle.

    Parameters
    ----------
    track : TrackModel
    ground : InterfaceModel-like or callable
        Provides ``strip_flexibility(kx, w_hat)`` of shape ``(..., Ns, Ns)`` [m^2/N].
    omega : array_like, shape (nw,)
        Load frequencies [rad/s] (any sign; ``Rr(-w) = conj Rr(w)``).
    speed : float
        Load speed [m/s] (>= 0).
    positions : array_like, shape (M,)
        Longitudinal coordinates ``a_l`` of the loads along the direction of travel [m]
        (``x = a_l + v t``: a larger ``a`` is further ahead).
    strip_centres : array_like, shape (Ns,), optional
        Strip positions [m]; default ``ground.strip_centres``.
    wave_speeds : sequence of float, optional
        Ground wave speeds for the quadrature breakpoints [m/s]; default from the ground.
    quadrature : KxQuadrature, optional
        A ready ``kx`` rule (``nodes`` of shape ``(nw, nk)``); default
        :func:`moving_quadrature`.
    chunk : int
        Frequencies solved together (memory ~ ``chunk * nk * Ns^2``).
    body_ground : callable, optional
        ``body_ground(kx, w_hat)``: the track's :meth:`~railvib.track.TrackModel.body_ground_stiffness`
        on this ground, e.g. tabulated (:class:`railvib.tables.BodyGroundTable`), for a
        separable track (``n_ground_dofs > 0``); the rails are then evaluated exactly with
        :meth:`~railvib.track.TrackModel.rail_on_ground` at every node instead of solving the
        whole track on the interpolated strip flexibility.
    **options
        Passed to :func:`kx_quadrature` (``panels``, ``nodes``, ``kx_max_factor``, ...).

    Returns
    -------
    ndarray of complex, shape (nw, M * Nr, M * Nr)
        [m/N].
    """
    omega = _frequencies(omega)
    speed = check_nonnegative("speed", speed)
    a = as_finite_array("positions", positions).reshape(-1)
    nr, m = track.n_rails, a.size
    # rounded so that offsets equal up to float round-off share one integral
    distances, pair = np.unique(np.round(a[:, None] - a[None, :], 9), return_inverse=True)
    pair = pair.reshape(m, m)
    out = np.empty((omega.size, m * nr, m * nr), dtype=complex)
    for start in range(0, omega.size, max(int(chunk), 1)):
        sl = slice(start, start + max(int(chunk), 1))
        q = None if quadrature is None else quadrature.select(sl)
        q, _, rail = _rail_on_line(track, ground, omega[sl], speed, strip_centres,
                                   wave_speeds, q, options, body_ground)
        per_distance = oscillatory_integrals(q, rail, distances) / (2.0 * np.pi)  # (nw,D,Nr,Nr)
        block = per_distance[:, pair]                                     # (nw, M, M, Nr, Nr)
        out[sl] = block.transpose(0, 1, 3, 2, 4).reshape(-1, m * nr, m * nr)
    return out


def moving_load_power(track: TrackModel, ground: Ground, omega: ArrayLike, speed: float, *,
                      strip_centres: ArrayLike | None = None,
                      wave_speeds: Sequence[float] | None = None,
                      quadrature: KxQuadrature | None = None, **options) -> NDArray[np.float64]:
    """Power balance of a moving harmonic load: ``W = -(1/2 pi) int w_hat Im H dkx``.

    A load vector ``P exp(i w t)`` (one entry per rail) moving at ``v`` feeds the mean power
    ``(1/2) P^H W P`` into the track and ground: the force times the material velocity
    ``d w / d t`` of the rail under it, whose ``kx`` component is ``i w_hat H``. ``W`` is
    positive semi-definite for any speed, also above the critical speed, where ``Im Rr`` is
    not of one sign.

    Parameters
    ----------
    track, ground, omega, speed, strip_centres, wave_speeds, quadrature, **options
        As for :func:`moving_receptance`.

    Returns
    -------
    ndarray of float, shape (nw, Nr, Nr)
        [m/(N s)] = [W/N^2].
    """
    omega = _frequencies(omega)
    speed = check_nonnegative("speed", speed)
    q, w_hat, rail = _rail_on_line(track, ground, omega, speed, strip_centres, wave_speeds,
                                   quadrature, options)
    integrand = (q.weights * w_hat)[..., None, None] * rail.imag
    return -integrand.sum(axis=1) / (2.0 * np.pi)


def moving_ground_response(track: TrackModel, ground: InterfaceModel, omega: ArrayLike,
                           speed: float, y: ArrayLike, x_hat: ArrayLike = (0.0,),
                           loads: ArrayLike | None = None, *, velocity: bool = False,
                           strip_centres: ArrayLike | None = None,
                           wave_speeds: Sequence[float] | None = None,
                           quadrature: KxQuadrature | None = None,
                           **options) -> NDArray[np.complex128]:
    """Ground displacement in the moving frame: paper Eq. 4 (with the strips) at ``(x_hat, y)``.

    ``u(x_hat, y) = (1/2 pi) int sum_s Hy(kx, w_hat, y) F_s(kx, w_hat) P_s exp(i kx x_hat) dkx``
    with ``w_hat = w - kx v``: the complex amplitude (time factor ``exp(i w t)``) of the
    displacement at the point that moves with the loads, ``x_hat`` ahead of them. With
    ``velocity=True`` the material velocity ``d w / d t`` of the ground there (the factor
    ``i w_hat`` inside the integral): at ``v = 0`` the classical transfer mobility.

    Parameters
    ----------
    track, ground, omega, speed, strip_centres, wave_speeds, quadrature, **options
        As for :func:`moving_receptance` (``ground`` also needs ``receiver_transfer``).
    y : array_like, shape (ny,)
        Lateral positions [m].
    x_hat : array_like, shape (nx,)
        Positions relative to the loads along the direction of travel [m].
    loads : array_like, shape (Nr,), optional
        Load amplitude on each rail [N]; default 1 N on each.
    velocity : bool
        Return the material velocity instead of the displacement.

    Returns
    -------
    ndarray of complex, shape (nw, nx, ny)
        [m] (or [m/s] with ``velocity``).
    """
    omega = _frequencies(omega)
    speed = check_nonnegative("speed", speed)
    function, centres = _strip_callable(ground, strip_centres)
    _require_receiver_transfer(ground)
    y = np.atleast_1d(as_finite_array("y", y))
    x_hat = np.atleast_1d(as_finite_array("x_hat", x_hat))
    loads = np.ones(track.n_rails) if loads is None else np.asarray(loads, complex).reshape(-1)
    if quadrature is None:
        quadrature = moving_quadrature(track, ground, omega, speed, strip_centres=centres,
                                       wave_speeds=wave_speeds, **options)
    kx = quadrature.nodes
    w_hat = omega[:, None] - kx * speed
    kx_ground, w_ground = _ground_nodes(quadrature, omega, speed)
    forces = track.solve(kx, w_hat, function(kx_ground, w_ground), centres).strip_forces @ loads
    transfer = (ground.receiver_transfer(kx_ground, w_ground, y)
                @ forces[..., None])[..., 0]                                        # (nw,nk,ny)
    if velocity:
        transfer = transfer * (1j * w_hat)[..., None]
    return oscillatory_integrals(quadrature, transfer, x_hat) / (2.0 * np.pi)


def fixed_point_spectrum(track: TrackModel, ground: InterfaceModel, frequency_hz: ArrayLike,
                         omega: ArrayLike, speed: float, y: ArrayLike,
                         loads: ArrayLike | None = None, positions: ArrayLike = (0.0,), *,
                         x: float = 0.0, strip_centres: ArrayLike | None = None
                         ) -> NDArray[np.complex128]:
    """Spectrum of the ground displacement at a fixed point due to moving harmonic loads.

    ``S(x, y, f; w) = (1/v) sum_l exp(i xi (x - a_l)) sum_s [Hy(xi, y, 2 pi f) F_s(xi, 2 pi f)]
    P_ls`` with ``xi = (w - 2 pi f) / v``: the two-sided forward transform
    ``int w(x, y, t) exp(-i 2 pi f t) dt`` of the displacement history at ``(x, y)`` [m/Hz per
    unit load amplitude, i.e. m s / N], where ``Hy`` is the ground's receiver transfer and
    ``F_s`` the track's strip forces per unit load on rail ``s``. ``|S|`` does not depend on
    ``x``. Moving constant loads: ``w = 0``. Paper Eqs 6-7 with our prefactor ``1/v``.

    Parameters
    ----------
    track : TrackModel
    ground : InterfaceModel-like
        Provides ``strip_flexibility``, ``receiver_transfer(kx, w_hat, y)`` and
        ``strip_centres``.
    frequency_hz : array_like
        Receiving frequency ``f`` [Hz].
    omega : array_like
        Load frequency [rad/s]; broadcast against ``frequency_hz``.
    speed : float
        Load speed [m/s] (> 0).
    y : array_like, shape (ny,)
        Lateral receiver positions [m] (the right rail is at ``+g/2``).
    loads : array_like, shape (M, Nr), optional
        Complex load amplitudes ``P_ls`` [N] of the loads at ``positions`` on each rail;
        default one unit load per rail at every position.
    positions : array_like, shape (M,)
        Load coordinates ``a_l`` along the direction of travel [m].
    x : float
        Receiver coordinate along the track [m].
    strip_centres : array_like, optional
        Default ``ground.strip_centres``.

    Returns
    -------
    ndarray of complex, shape broadcast(frequency_hz, omega).shape + (ny,)
        [m s / N] (times the unit of ``loads`` over 1 N).
    """
    speed = check_positive("speed", speed)
    f = as_finite_array("frequency_hz", frequency_hz)
    omega = as_finite_array("omega", omega)
    f, omega = np.broadcast_arrays(f, omega)
    y = np.atleast_1d(as_finite_array("y", y))
    a = as_finite_array("positions", positions).reshape(-1)
    nr = track.n_rails
    loads = np.ones((a.size, nr)) if loads is None else np.asarray(loads, dtype=complex)
    if loads.shape != (a.size, nr):
        raise ValueError(f"loads must have shape (M, Nr) = ({a.size}, {nr}) (got {loads.shape})")
    function, centres = _strip_callable(ground, strip_centres)
    _require_receiver_transfer(ground)
    w_hat = 2.0 * np.pi * f
    xi = (omega - w_hat) / speed
    forces = track.solve(xi, w_hat, function(xi, w_hat), centres).strip_forces   # (..., Ns, Nr)
    per_rail = ground.receiver_transfer(xi, w_hat, y) @ forces                   # (..., ny, Nr)
    phase = np.exp(1j * xi[..., None] * (x - a))                                  # (..., M)
    amplitude = np.einsum("...m,ms->...s", phase, loads)
    return np.einsum("...ys,...s->...y", per_rail, amplitude) / speed


def rail_loads(phase: float, n_rails: int) -> NDArray[np.complex128]:
    """Unit loads on both rails with the right rail leading the left by ``phase`` [rad].

    ``P_L = 1``, ``P_R = exp(i phase)`` (time dependence ``exp(i w t)``: a positive phase
    means the right-rail load reaches its peak earlier). For the combined beam
    (``n_rails = 1``) only ``phase = 0`` exists, a total load of 2 N.

    Returns
    -------
    ndarray of complex, shape (1, n_rails)
    """
    if n_rails == 1:
        if not np.isclose(np.exp(1j * phase), 1.0, rtol=0, atol=1e-12):
            raise ValueError(f"the single combined beam carries equal loads only: phase must "
                             f"be 0 (got {phase!r}); use a two-rail track")
        return np.array([[2.0 + 0j]])
    return np.array([[1.0 + 0j, np.exp(1j * phase)]])


