"""The ``kx`` integrals of the moving frame: quadrature rules, Filon integrals, breakpoints.

A moving-frame result is an integral over the wavenumber ``kx`` of the track (and ground)
response on the line ``w_hat = w - kx v`` (``docs/theory/moving_frame.rst``). This module
holds the machinery of those integrals, shared by every result of :mod:`railvib.moving`:

* :class:`KxQuadrature` and :func:`kx_quadrature`: composite Gauss-Legendre rules over the
  whole real line, with mapped tails;
* :func:`oscillatory_integrals`: ``int f(kx) exp(i kx d) dkx`` for many offsets ``d`` with the
  oscillation integrated exactly (Filon-Gauss: the power series of ``j_n`` or integration
  by parts on each panel, ``E_4`` on the tails);
* the breakpoints of a rule (:func:`doppler_breakpoints` of the ground's wave speeds, the
  track's characteristic wavenumbers, the located poles) and :func:`moving_quadrature`, the
  two-pass rule of a track on a ground; :func:`moving_frame_extent`, the ``(kx, w_hat)`` box
  it evaluates the ground on.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Callable, NamedTuple, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .filon import (gauss_legendre, legendre_end_derivatives, legendre_projector,
                    offset_phasors, series_matrix)
from .interface.base import InterfaceModel
from .validation import as_finite_array, check_nonnegative, check_positive

if TYPE_CHECKING:
    from .track.base import TrackModel

logger = logging.getLogger(__name__)

#: A bare strip flexibility ``Hg(kx, w_hat)``, shape ``(..., Ns, Ns)`` [m^2/N].
StripFlexibility = Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.complex128]]

#: What the moving-frame kernels take as the ground: an interface, or a bare strip
#: flexibility together with ``strip_centres``.
Ground = Union[InterfaceModel, StripFlexibility]

__all__ = ["KxQuadrature", "kx_quadrature", "doppler_breakpoints", "oscillatory_integrals",
           "ground_wave_speeds", "moving_frame_extent", "moving_quadrature"]

#: Poles of the rail receptance the second pass of :func:`moving_quadrature` resolves.
MAX_PEAKS = 6


class KxQuadrature(NamedTuple):
    """Nodes and weights of the ``kx`` integral per frequency.

    Attributes
    ----------
    nodes : ndarray, shape (nw, nk)
        Wavenumbers [rad/m], covering the whole real line: ``tail_nodes`` mapped nodes of the
        left tail, then ``order`` Gauss nodes per panel, then the right tail.
    weights : ndarray, shape (nw, nk)
        Quadrature weights [rad/m]: ``int f dkx ~ sum weights * f(nodes)``.
    kx_max : ndarray, shape (nw,)
        Where the mapped tails start [rad/m].
    panel_mid, panel_half : ndarray, shape (nw, npanel)
        Centre and half-length of each Gauss panel [rad/m] (for :func:`oscillatory_integrals`).
    order : int
        Gauss nodes per panel.
    tail_nodes : int
        Nodes per tail.
    """

    nodes: NDArray[np.float64]
    weights: NDArray[np.float64]
    kx_max: NDArray[np.float64]
    panel_mid: NDArray[np.float64]
    panel_half: NDArray[np.float64]
    order: int
    tail_nodes: int

    def select(self, rows: slice | ArrayLike) -> KxQuadrature:
        """The rule for a subset (slice or index array) of the frequencies."""
        return self._replace(nodes=self.nodes[rows], weights=self.weights[rows],
                             kx_max=self.kx_max[rows], panel_mid=self.panel_mid[rows],
                             panel_half=self.panel_half[rows])


def _graded_fractions(panels: int, grading: float) -> np.ndarray:
    """Panel edges on ``[0, 1]``, geometrically refined towards both ends."""
    half = panels // 2
    h = 0.5 * (grading ** np.arange(half + 1) - 1.0) / (grading ** half - 1.0)
    return np.concatenate([h, 1.0 - h[-2::-1]])


def doppler_breakpoints(omega: ArrayLike, speed: float, wave_speeds: ArrayLike
                        ) -> NDArray[np.float64]:
    """Wavenumbers where a wave of speed ``c`` meets the moving-frame line ``w_hat = w - kx v``.

    ``|w - kx v| = c |kx|`` at ``kx = w / (v + c)`` and ``kx = w / (v - c)``; the ground's
    strip flexibility changes fastest there (its Rayleigh and body-wave cut-ons).

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Load frequency [rad/s].
    speed : float
        Load speed [m/s] (>= 0).
    wave_speeds : sequence of float
        Wave speeds ``c > 0`` [m/s].

    Returns
    -------
    ndarray, shape (nw, 2 * len(wave_speeds))
        Signed wavenumbers [rad/m]; NaN for ``v = c``.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    c = np.asarray(wave_speeds, dtype=float).reshape(-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        k1 = omega[:, None] / (speed + c)
        k2 = np.where(c == speed, np.nan, omega[:, None] / (speed - c))
    return np.concatenate([k1, k2], axis=-1)


def kx_quadrature(omega: ArrayLike, speed: float, breakpoints: ArrayLike | None = None, *,
                  kx_max: ArrayLike | None = None, kx_max_factor: float = 8.0,
                  panels: int = 8, nodes: int = 8, tail_nodes: int = 12,
                  grading: float = 2.0) -> KxQuadrature:
    """Composite Gauss-Legendre rule for ``int f(kx) dkx`` over the real line, per frequency.

    The breakpoints (with ``0``, the ``w_hat = 0`` crossing ``kx = w / v`` where the hysteretic
    damping changes sign, and ``+/- kx_max``) split ``[-kx_max, kx_max]`` into intervals; each
    interval gets ``panels`` panels refined geometrically towards both of its ends (where the
    integrand has its peaks, kinks and cut-ons) with ``nodes`` Gauss points each. The tails
    ``|kx| > kx_max`` are mapped to ``t = kx_max / |kx|`` in ``(0, 1]``, where a rail
    integrand ``~ 1 / (EI kx^4)`` becomes ``~ t^2``, smooth: no truncation of the range.

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Load frequency [rad/s].
    speed : float
        Load speed [m/s] (>= 0).
    breakpoints : array_like, shape (nw, nb) or (nb,), optional
        Characteristic wavenumbers [rad/m] (signed; NaN entries ignored).
    kx_max : float or array_like of shape (nw,), optional
        Start of the mapped tails [rad/m]; default ``kx_max_factor`` times the largest
        breakpoint magnitude of each frequency.
    kx_max_factor : float
        See ``kx_max``.
    panels : int
        Panels per interval (even, >= 2).
    nodes, tail_nodes : int
        Gauss points per panel and per tail.
    grading : float
        Ratio of neighbouring panel lengths towards the interval ends (> 1).

    Returns
    -------
    KxQuadrature
        ``nodes`` and ``weights`` of shape ``(nw, nk)``; ``nk`` is the same for every
        frequency; ``kx_max`` of shape ``(nw,)``.
    """
    omega = np.atleast_1d(as_finite_array("omega", omega))
    speed = check_nonnegative("speed", speed)
    if panels < 2 or panels % 2:
        raise ValueError(f"panels must be an even integer >= 2 (got {panels!r})")
    check_positive("grading - 1", grading - 1.0)
    nw = omega.size
    bp = np.zeros((nw, 0)) if breakpoints is None else np.asarray(breakpoints, dtype=float)
    bp = np.broadcast_to(bp, (nw, bp.shape[-1])) if bp.ndim <= 2 else bp
    extra = [np.zeros((nw, 1))]
    if speed > 0:
        with np.errstate(over="ignore"):    # a vanishing speed puts it at infinity: dropped
            crossing = omega / speed
        extra.append(np.where(np.isfinite(crossing), crossing, np.nan)[:, None])
    bp = np.concatenate([bp] + extra, axis=-1)
    finite = np.where(np.isfinite(bp), bp, 0.0)
    if kx_max is None:
        scale = np.abs(finite).max(axis=-1)
        if np.any(scale <= 0):
            raise ValueError("kx_quadrature needs a positive breakpoint or kx_max at every "
                             "frequency (got none at omega = "
                             f"{omega[scale <= 0][0]!r})")
        kmax = kx_max_factor * scale
    else:
        kmax = np.broadcast_to(np.asarray(kx_max, dtype=float), (nw,))
        if not np.all(np.isfinite(kmax) & (kmax > 0)):
            raise ValueError(f"kx_max must be finite and > 0 (got {kx_max!r})")
    finite = np.clip(finite, -kmax[:, None], kmax[:, None])
    edges = np.sort(np.concatenate([finite, -kmax[:, None], kmax[:, None]], axis=-1), axis=-1)
    lo, hi = edges[:, :-1], edges[:, 1:]
    fractions = _graded_fractions(panels, grading)
    panel_edges = lo[..., None] + (hi - lo)[..., None] * fractions
    a, b = panel_edges[..., :-1], panel_edges[..., 1:]
    x, w = gauss_legendre(nodes)
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    k_in = (mid[..., None] + half[..., None] * x).reshape(nw, -1)
    w_in = (half[..., None] * w).reshape(nw, -1)
    t, wt = gauss_legendre(tail_nodes)
    t, wt = 0.5 * (t + 1.0), 0.5 * wt
    k_tail = kmax[:, None] / t
    w_tail = wt * kmax[:, None] / t ** 2
    return KxQuadrature(nodes=np.concatenate([-k_tail, k_in, k_tail], axis=-1),
                        weights=np.concatenate([w_tail, w_in, w_tail], axis=-1),
                        kx_max=kmax.copy(), panel_mid=mid.reshape(nw, -1),
                        panel_half=half.reshape(nw, -1), order=int(nodes),
                        tail_nodes=int(tail_nodes))


def _small_matmul(values, matrix):
    """``out[r, m, q] = sum_k values[r, k, q] matrix[k, m]`` for complex ``values`` and a small
    real ``matrix``: one complex matrix product (an einsum of mixed types loops without BLAS,
    8-12 times slower here)."""
    rows, inner, trailing = values.shape
    flat = np.ascontiguousarray(values.transpose(0, 2, 1)).reshape(rows * trailing, inner)
    product = flat @ np.asarray(matrix, dtype=complex)
    return product.reshape(rows, trailing, -1).transpose(0, 2, 1)


#: From this ``t = h |d|`` on, a panel's oscillatory integral is the finite sum of
#: integration by parts (round-off ``~ eps sum_k |p^(k)(+-1)| / t^(k+1)``: below 3e-14 of the
#: panel's coefficients); below it the power series of ``j_n`` (12 terms).
_PARTS_FROM = 2.0


def oscillatory_integrals(quadrature: KxQuadrature, values: ArrayLike, distances: ArrayLike
                          ) -> NDArray[np.complex128]:
    """``int f(kx) exp(i kx d) dkx`` for many offsets ``d``, the oscillation integrated exactly.

    Filon-Gauss rule: on each panel ``kx = m + h x`` the smooth ``f`` is replaced by its
    interpolant through the Gauss nodes, ``p(x) = sum_n c_n P_n(x)`` with
    ``c_n = (2n+1)/2 sum_j w_j P_n(x_j) f_j``, and the product with ``exp(i kx d)`` is
    integrated exactly: panel integral ``= h exp(i m d) int_-1^1 p(x) exp(i t x) dx`` with
    ``t = h d``. Where ``|t| >= 2`` the integral is the finite sum of integration by parts,
    ``sum_k (-1)^k [p^(k)(x) exp(i t x)]_-1^1 / (i t)^(k+1)`` (the derivatives at the panel
    ends, :func:`railvib.filon.legendre_end_derivatives`); below, ``2 sum_n i^n j_n(t) c_n``
    with the power series of ``j_n`` (:func:`railvib.filon.series_matrix`). A panel may then
    be long compared with the period ``2 pi / d`` (axles tens of metres apart) as long as it
    resolves ``f``; for ``d = 0`` the rule is the Gauss rule. Zero-length panels (a
    breakpoint that fell on another) are left out. The tails (``|kx| > kx_max``) are
    integrated on their mapped nodes for ``d = 0`` and carried to ``d != 0`` with the exact
    oscillation factor of a ``kx^-4`` tail, ``3 E_4(-i kx_max d)``: a rail receptance is
    ``1 / (EI kx^4)`` there to ~``(beta / kx_max)^4``.

    Parameters
    ----------
    quadrature : KxQuadrature
    values : array_like, shape (nw, nk, ...)
        ``f`` on the nodes.
    distances : array_like, shape (D,)
        Offsets ``d`` [m].

    Returns
    -------
    ndarray of complex, shape (nw, D, ...)
    """
    q = quadrature
    f = np.asarray(values)
    d = np.asarray(distances, dtype=float).reshape(-1)
    nw, nk = q.nodes.shape
    nt, order = q.tail_nodes, q.order
    trailing = f.shape[2:]
    f = f.reshape(nw, nk, -1)
    n = np.arange(order)
    panels = f[:, nt:nk - nt].reshape(nw, -1, order, f.shape[-1])              # (nw, np, Nj, Q)
    # the panels of each row that have a length, in order; shorter rows padded with
    # zero-length panels (which contribute nothing)
    keep = q.panel_half > 0
    width = max(1, int(keep.sum(axis=1).max()))
    kept = np.argsort(~keep, axis=1, kind="stable")[:, :width]
    mid = np.take_along_axis(q.panel_mid, kept, axis=1)
    half = np.where(np.take_along_axis(keep, kept, axis=1),
                    np.take_along_axis(q.panel_half, kept, axis=1), 0.0)
    panels = np.take_along_axis(panels, kept[..., None, None], axis=1)
    coefficients = np.matmul(legendre_projector(order), panels)   # (nw, np, N, Q); BLAS
    # the sign of d enters through the parity of n and the phase: with t = h |d| the panel
    # integral is exp(i m |d|) G+(|d|) at +|d| and exp(-i m |d|) G-(|d|) at -|d|, where
    # G+- = G_even +- G_odd, G_even/odd = 2 h sum over even/odd n of i^n j_n(t) c_n.
    magnitudes, which = np.unique(np.abs(d), return_inverse=True)
    negative = d < 0
    weighted = (coefficients * (2.0 * half)[..., None, None]
                * (1j ** n)[:, None])                                           # (nw,np,N,Q)
    result = np.empty((nw, d.size, f.shape[-1]), dtype=complex)
    step = max(1, int(5e5 // max(1, width * magnitudes.size * order)))
    reach = max(float(magnitudes[-1]), 1e-300)
    # most panels are narrow (fitted to the poles): t <= 1 for every offset there, where the
    # power series of j_n turns the sum over n into a polynomial in |d| / max |d|
    narrow = half * reach <= 1.0                                                    # (nw, np)
    series, long_series = series_matrix(order), series_matrix(order, 12)
    powers = (magnitudes / reach)[:, None] ** np.arange(long_series.shape[1])      # (U, M)
    # integration by parts: rows R_k = p^(k)(1), L_k = p^(k)(-1), (-1)^k R_k, (-1)^k L_k
    ends = legendre_end_derivatives(order)                                          # (K, N)
    sign_k, sign_n = (-1.0) ** n[:, None], (-1.0) ** n[None, :]
    end_matrix = np.concatenate([ends, ends * sign_k * sign_n, ends * sign_k,
                                 ends * sign_n])                                    # (4K, N)
    with np.errstate(divide="ignore"):
        inverse = np.where(magnitudes > 0, 1.0 / magnitudes, 0.0)
    inverse_powers = inverse[None, :] ** (n[:, None] + 1.0)               # |d|^-(k+1), (K, U)

    def by_series(weights, ratio, matrix):
        """G_even, G_odd of panels with ``h max|d| = ratio`` from their weighted c_n."""
        m = matrix.shape[1]
        scale = np.ones((ratio.size, m))                              # (h max|d|)^m, m >= 0
        scale[:, 1:] = np.cumprod(np.repeat(ratio[:, None], m - 1, axis=1), axis=1)
        beta = _small_matmul(weights, matrix) * scale[..., None]              # (r, M, Q)
        return [_small_matmul(beta[:, parity::2], powers[:, parity:m:2].T)
                for parity in (0, 1)]

    for start in range(0, nw, step):     # frequency chunks bound the memory
        rows = slice(start, start + step)
        chunk, where = weighted[rows], narrow[rows]
        plus_part, minus_part = (np.empty(chunk.shape[:2] + (magnitudes.size, chunk.shape[-1]),
                                          complex) for _ in range(2))
        if np.any(where):
            even, odd = by_series(chunk[where], half[rows][where] * reach, series)
            plus_part[where], minus_part[where] = even + odd, even - odd
        wide = ~where
        if np.any(wide):
            h = half[rows][wide]                                                    # (r,)
            r, parts = h.size, end_matrix.shape[0] // order
            derivatives = _small_matmul(coefficients[rows][wide], end_matrix.T)  # (r, 4K, Q)
            # h (i h)^-(k+1) = (-i)^(k+1) h^-k
            factor = (-1j) ** (n + 1) * h[:, None] ** (-n.astype(float))           # (r, K)
            scaled = derivatives.reshape(r, parts, order, -1) * factor[:, None, :, None]
            sums = _small_matmul(scaled.reshape(r * parts, order, -1), inverse_powers)
            right, left, right_alt, left_alt = np.moveaxis(
                sums.reshape(r, parts, magnitudes.size, -1), 1, 0)              # (r, U, Q)
            t = h[:, None] * magnitudes                                             # (r, U)
            turn = offset_phasors(h, magnitudes).T[..., None]
            back = np.conj(turn)
            plus_wide = turn * right_alt - back * left_alt
            minus_wide = turn * left - back * right
            small = t < _PARTS_FROM
            if np.any(small):
                even, odd = by_series(chunk[wide], h * reach, long_series)
                plus_wide = np.where(small[..., None], even + odd, plus_wide)
                minus_wide = np.where(small[..., None], even - odd, minus_wide)
            plus_part[wide], minus_part[wide] = plus_wide, minus_wide
        phase = offset_phasors(mid[rows], magnitudes)                              # (U,c,np)
        if plus_part.shape[-1] > 1:        # the layout of the parts: 4x faster for 2 rails
            phase = np.ascontiguousarray(np.moveaxis(phase, 0, -1))
            plus = np.einsum("wpu,wpuq->wuq", phase, plus_part)
            minus = np.einsum("wpu,wpuq->wuq", np.conj(phase), minus_part)
        else:
            plus = np.einsum("uwp,wpuq->wuq", phase, plus_part)
            minus = np.einsum("uwp,wpuq->wuq", np.conj(phase), minus_part)
        result[rows] = np.where(negative[None, :, None], minus[:, which], plus[:, which])
    # Tails: ~ kx^-4 beyond kx_max (beam bending dominates the rail receptance there), so
    # int_K^inf f exp(+-i k d) dk = T0 * 3 E_4(-+i K d), T0 = int_K^inf f dk from the mapped
    # Gauss nodes (E_4(0) = 1/3).
    shape_factor = 3.0 * _exponential_integral_4(-1j * q.kx_max[:, None] * d)         # (nw, D)
    for tail, factor in ((slice(0, nt), np.conj(shape_factor)), (slice(nk - nt, nk),
                                                                 shape_factor)):
        plain = np.einsum("wt,wtq->wq", q.weights[:, tail], f[:, tail])             # (nw, Q)
        result += factor[..., None] * plain[:, None, :]
    return result.reshape((nw, d.size) + trailing)


def _exponential_integral_4(z) -> np.ndarray:
    """``E_4(z) = int_1^inf exp(-z t) t^-4 dt`` for ``Re z >= 0`` (here ``z = -i K d``).

    Upward recurrence ``E_{n+1} = (exp(-z) - z E_n) / n`` from ``scipy.special.exp1`` for
    ``|z| <= 40``; the asymptotic series ``exp(-z)/z sum_k (-1)^k (4)_k / z^k`` (24 terms,
    error ~ 24!/40^24 ~ 1e-15) beyond, where the recurrence would cancel.
    """
    from scipy.special import exp1

    z = np.asarray(z, dtype=complex)
    out = np.empty_like(z)
    small = np.abs(z) <= 40.0
    zs = z[small]
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where(zs == 0, np.inf, exp1(np.where(zs == 0, 1.0, zs)))
        decay = np.exp(-zs)
        for n in (1, 2, 3):
            e = np.where(zs == 0, 1.0 / n, (decay - zs * e) / n)
    out[small] = e
    zl = z[~small]
    term = np.ones_like(zl)
    total = term.copy()
    for k in range(1, 24):
        term = -term * (4 + k - 1) / zl
        total += term
    out[~small] = np.exp(-zl) / zl * total
    return out


def ground_wave_speeds(ground: Ground) -> tuple[float, ...]:
    """Wave speeds of a ground for the quadrature breakpoints [m/s], ascending (empty if
    unknown): :meth:`railvib.interface.InterfaceModel.wave_speeds`, none for a bare
    ``strip_flexibility`` callable."""
    if not isinstance(ground, InterfaceModel):
        return ()
    return tuple(sorted(float(c) for c in ground.wave_speeds()))


def _strip_callable(ground, strip_centres):
    if isinstance(ground, InterfaceModel):
        function = ground.strip_flexibility
        centres = ground.strip_centres if strip_centres is None else strip_centres
    elif callable(ground):
        function = ground
        centres = strip_centres
    else:
        raise ValueError("ground must be an InterfaceModel or a strip_flexibility(kx, w_hat) "
                         f"callable (got {type(ground).__name__})")
    if centres is None:
        raise ValueError("strip_centres must be given with a bare strip_flexibility callable")
    return function, np.asarray(centres, dtype=float)


def _pole_breakpoints(nodes, response, max_peaks: int) -> np.ndarray:
    """Breakpoints around the sharpest peaks of a sampled receptance, shape (nw, 5 max_peaks).

    Near an isolated pole ``k_p`` of the response ``H ~ A / (k - k_p)``, so ``1/H`` is linear
    in ``k``: one secant step from the largest sample of each local maximum gives ``k_p``;
    the breakpoints ``Re k_p``, ``Re k_p +/- |Im k_p|`` and ``Re k_p +/- 6 |Im k_p|`` then
    resolve a peak however narrow (a lightly damped track wave above the track resonance is
    a few 1e-3 rad/m wide). Missing peaks are NaN.
    """
    order = np.argsort(nodes, axis=-1)
    k = np.take_along_axis(nodes, order, axis=-1)
    h = np.take_along_axis(response, order, axis=-1)
    mag = np.abs(h)
    interior = (mag[:, 1:-1] > mag[:, :-2]) & (mag[:, 1:-1] >= mag[:, 2:])
    score = np.where(interior, mag[:, 1:-1], -np.inf)
    top = np.argsort(score, axis=-1)[:, ::-1][:, :max_peaks]          # (nw, P)
    valid = np.take_along_axis(score, top, axis=-1) > -np.inf
    i = top + 1
    k0, kl, kr = (np.take_along_axis(k, j, axis=-1) for j in (i, i - 1, i + 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        g0, gl, gr = (1.0 / np.take_along_axis(h, j, axis=-1) for j in (i, i - 1, i + 1))
        slope = (gr - gl) / (kr - kl)
        pole = k0 - g0 / slope
    ok = valid & np.isfinite(pole) & (pole.real > kl) & (pole.real < kr)
    centre = np.where(ok, pole.real, np.where(valid, k0, np.nan))
    width = np.where(ok, np.abs(pole.imag), 0.5 * (kr - kl))
    offsets = np.array([0.0, -1.0, 1.0, -6.0, 6.0])
    return (centre[..., None] + width[..., None] * offsets).reshape(nodes.shape[0], -1)


def _first_pass_breakpoints(track, ground, omega, speed, wave_speeds, options):
    """Breakpoint arrays of the first pass and the options with ``kx_max`` resolved."""
    features = np.asarray(track.characteristic_wavenumbers(omega, speed), float)
    parts = [features.reshape(omega.size, -1)]
    parts = [part for part in parts if part.size and np.isfinite(part).any()]
    options = dict(options)
    if parts and "kx_max" not in options:
        # The tails start far out (32 x the track's own wavenumber, not the much larger,
        # Doppler-shifted ground wavenumbers of high frequencies), where the rail receptance
        # is ~1e-5 of its peak and ~ 1 / (EI kx^4) to ~1e-6 whatever the ground does.
        scale = np.nanmax(np.abs(parts[0]), axis=-1)
        factor = options.pop("kx_max_factor", 32.0)
        options["kx_max"] = factor * scale
        # and where the integrand decays as kx^-4 the intervals double in length (2, 4, 8, 16
        # x the scale), so that every panel spans a bounded ratio of kx
        octaves = scale[:, None] * 2.0 ** np.arange(1, int(np.log2(factor)))
        parts.append(np.concatenate([octaves, -octaves], axis=-1))
    speeds = ground_wave_speeds(ground) if wave_speeds is None else tuple(wave_speeds)
    if speeds:
        parts.append(doppler_breakpoints(omega, speed, speeds))
    return parts, options


def _ground_nodes(q: KxQuadrature, omega, speed):
    """Where the ground is evaluated: the nodes, with the tails frozen at ``+/- kx_max``.

    Beyond ``kx_max`` the rail receptance is ``1 / (EI kx^4)`` to ~1e-6 and the ground's
    share of it far smaller, so the strip matrix (and receiver transfer) of the tail start is
    used for the whole tail: a table of the ground then never has to cover the tails'
    unbounded ``kx`` and ``w_hat = w - kx v``.
    """
    kx = np.clip(q.nodes, -q.kx_max[:, None], q.kx_max[:, None])
    return kx, omega[:, None] - kx * speed


def _line_evaluator(track, function, centres, omega, speed, body_ground=None):
    """``evaluate(rule, previous=None) -> (w_hat, rail)``: the rail receptances (nw, nk, Nr,
    Nr) on the nodes of a rule (see :func:`_sample_rail`)."""
    def evaluate(q, previous=None):
        return _sample_rail(track, function, centres, omega, speed, body_ground, q, previous)
    return evaluate


def _panel_sources(q: KxQuadrature, previous: KxQuadrature | None):
    """Where each node's value comes from, as flat indices (row-major over (nw, nk)).

    Returns ``own`` (the node itself, or the first node of its zero-length panel: all its nodes
    are the same point) and ``earlier`` (the node of ``previous`` at the same point, -1 if
    none). A panel of ``q`` equals a panel of ``previous`` when its centre and half-length
    are equal to the last bit: :func:`kx_quadrature` computes a panel's nodes from those two
    alone, so the nodes are then the same numbers.
    """
    nw, nk = q.nodes.shape
    nt, order = q.tail_nodes, q.order
    own = np.arange(nw * nk).reshape(nw, nk)
    panel_nodes = own[:, nt:nk - nt].reshape(nw, -1, order)
    degenerate = q.panel_half == 0.0
    panel_nodes[degenerate] = panel_nodes[degenerate][:, :1]
    earlier = np.full((nw, nk), -1)
    if previous is None:
        return own, earlier
    pw, pk = previous.nodes.shape
    left, right, previous_right = slice(0, nt), slice(nk - nt, nk), slice(pk - nt, pk)
    same_tails = (nt > 0 and previous.tail_nodes == nt and pw == nw
                  and np.array_equal(previous.nodes[:, left], q.nodes[:, left])
                  and np.array_equal(previous.nodes[:, previous_right], q.nodes[:, right]))
    previous_flat = np.arange(pw * pk).reshape(pw, pk)
    if same_tails:
        earlier[:, left], earlier[:, right] = (previous_flat[:, left],
                                               previous_flat[:, previous_right])
    if previous.order != order or pw != nw:
        return own, earlier
    previous_panels = previous_flat[:, nt:pk - nt].reshape(pw, -1, order)
    ours = earlier[:, nt:nk - nt].reshape(nw, -1, order)
    for row in range(nw):     # panels are in ascending order of centre in both rules
        mids = previous.panel_mid[row]
        at = np.minimum(np.searchsorted(mids, q.panel_mid[row]), mids.size - 1)
        match = (mids[at] == q.panel_mid[row]) & (previous.panel_half[row][at]
                                                    == q.panel_half[row])
        ours[row, match] = previous_panels[row, at[match]]
    return own, earlier


def _sample_rail(track, function, centres, omega, speed, body_ground, q: KxQuadrature,
                 previous=None):
    """``w_hat`` and the rail receptances (nw, nk, Nr, Nr) on the nodes of ``q``.

    Each distinct point is evaluated once: the nodes of a zero-length panel (a breakpoint that
    was missing, NaN, or fell on another) share one value, the tails share the ground at
    ``+/- kx_max`` (:func:`_ground_nodes`), and with ``previous`` = ``(rule, rail)`` of an
    earlier rule at the same frequencies (the first pass of :func:`moving_quadrature`) the
    panels both rules have are copied, not evaluated again. The values are those of a
    node-by-node evaluation: every node is computed from its own ``(kx, w_hat)`` alone.
    """
    nw, nk = q.nodes.shape
    nt = q.tail_nodes
    w_hat = omega[:, None] - q.nodes * speed
    own, earlier = _panel_sources(q, None if previous is None else previous[0])
    own, earlier = own.ravel(), earlier.ravel()
    evaluate = (own == np.arange(own.size)) & (earlier < 0)
    kx_ground, w_ground = (part.ravel() for part in _ground_nodes(q, omega, speed))
    # the ground of a tail is the ground at its start: once per tail
    ground_own = own.reshape(nw, nk).copy()
    if nt > 0:
        ground_own[:, 1:nt] = ground_own[:, :1]
        ground_own[:, nk - nt + 1:] = ground_own[:, nk - nt:nk - nt + 1]
    ground_own = ground_own.ravel()
    marked = np.zeros(own.size, dtype=bool)
    marked[ground_own[evaluate]] = True
    wanted = np.flatnonzero(marked)
    where = np.empty(own.size, dtype=int)
    where[wanted] = np.arange(wanted.size)
    kx_nodes, w_nodes = q.nodes.ravel()[evaluate], w_hat.ravel()[evaluate]
    ground_values = (body_ground if body_ground is not None else function)(
        kx_ground[wanted], w_ground[wanted])[where[ground_own[evaluate]]]
    if body_ground is not None:
        computed = track.rail_on_ground(kx_nodes, w_nodes, ground_values, centres)
    else:
        computed = track.solve(kx_nodes, w_nodes, ground_values, centres).rail
    rail = np.empty((own.size,) + computed.shape[1:], dtype=complex)
    rail[evaluate] = computed
    copied = earlier >= 0
    if np.any(copied):
        rail[copied] = previous[1].reshape((-1,) + computed.shape[1:])[earlier[copied]]
    shared = ~evaluate & ~copied
    rail[shared] = rail[own[shared]]
    return w_hat, rail.reshape((nw, nk) + computed.shape[1:])


def moving_frame_extent(track: TrackModel, ground: Ground, omega: ArrayLike, speed: float, *,
                        wave_speeds: Sequence[float] | None = None, **options
                        ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The ``(kx, w_hat)`` range on which the moving-frame integrals evaluate the ground.

    For sizing a tabulated ground (``StripTable``) before the integrals run: the ground is
    evaluated for ``|kx| <= kx_max`` only (the tails reuse the value at ``kx_max``).

    Parameters
    ----------
    track, ground, omega, speed, wave_speeds, **options
        As for :func:`moving_receptance`.

    Returns
    -------
    kx_max : ndarray, shape (nw,)
        Largest ``|kx|`` [rad/m] per frequency.
    w_hat_max : ndarray, shape (nw,)
        Largest ``|w_hat| = |w| + kx_max v`` [rad/s] per frequency.
    """
    omega = _frequencies(omega)
    speed = check_nonnegative("speed", speed)
    options.pop("max_peaks", None)
    parts, options = _first_pass_breakpoints(track, ground, omega, speed, wave_speeds, options)
    q = kx_quadrature(omega, speed, np.concatenate(parts, axis=-1) if parts else None,
                      **options)
    return q.kx_max, np.abs(omega) + q.kx_max * speed


def moving_quadrature(track: TrackModel, ground: Ground, omega: ArrayLike, speed: float, *,
                      strip_centres: ArrayLike | None = None,
                      wave_speeds: Sequence[float] | None = None, max_peaks: int = MAX_PEAKS,
                      body_ground: StripFlexibility | None = None, **options) -> KxQuadrature:
    """The ``kx`` rule for moving-frame integrals of ``track`` on ``ground``, in two passes.

    First pass: breakpoints at the track's :meth:`characteristic_wavenumbers` (if it has
    them) and at the :func:`doppler_breakpoints` of the ground's wave speeds (``wave_speeds``,
    default from :func:`ground_wave_speeds`). Second pass (``max_peaks > 0``): the rail
    receptance is sampled on the first rule and breakpoints are added around its
    ``max_peaks`` sharpest poles (:func:`_pole_breakpoints`), with the same tails.

    Parameters
    ----------
    track, ground, omega, speed, strip_centres, wave_speeds, body_ground
        As for :func:`moving_receptance`.
    max_peaks : int
        Number of poles to resolve in the second pass (0: one pass only).
    **options
        Passed to :func:`kx_quadrature`.

    Returns
    -------
    KxQuadrature
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    function, centres = _strip_callable(ground, strip_centres)
    return _two_pass(track, function, centres, ground, omega, speed, wave_speeds, max_peaks,
                     body_ground, options, samples=False)


def _two_pass(track, function, centres, ground, omega, speed, wave_speeds, max_peaks,
              body_ground, options, *, samples: bool):
    """:func:`moving_quadrature`'s rule and, with ``samples``, ``(rule, w_hat, rail)``: the
    rail receptances on the final rule, whose panels the first pass already has are copied
    from it (every interval without a located pole)."""
    evaluate = _line_evaluator(track, function, centres, omega, speed, body_ground)
    parts, options = _first_pass_breakpoints(track, ground, omega, speed, wave_speeds, options)
    first = kx_quadrature(omega, speed, np.concatenate(parts, axis=-1) if parts else None,
                          **options)
    if max_peaks <= 0:
        return (first,) + evaluate(first) if samples else first
    _, rail = evaluate(first)
    poles = _pole_breakpoints(first.nodes, np.trace(rail, axis1=-2, axis2=-1), max_peaks)
    options = dict(options, kx_max=first.kx_max)
    rule = kx_quadrature(omega, speed, np.concatenate(parts + [poles], axis=-1), **options)
    logger.debug("moving-frame kx rule: %d frequencies, %d + %d nodes each (survey + final)",
                 omega.size, first.nodes.shape[1], rule.nodes.shape[1])
    return (rule,) + evaluate(rule, (first, rail)) if samples else rule


def _frequencies(omega):
    omega = np.atleast_1d(as_finite_array("omega", omega))
    if omega.ndim != 1:
        raise ValueError(f"omega must be a 1-D array of frequencies [rad/s] (got shape "
                         f"{omega.shape})")
    return omega
