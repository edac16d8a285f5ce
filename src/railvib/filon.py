"""Building blocks of the Filon-Gauss rules: oscillatory integrals exact in the oscillation.

On a panel ``k = m + h x``, ``|x| <= 1``, a smooth factor sampled at the Gauss-Legendre nodes
is replaced by its interpolant ``sum_n c_n P_n(x)`` (:func:`legendre_projector` gives the
``c_n``), and ``int_-1^1 P_n(x) exp(i t x) dx = 2 i^n j_n(t)`` integrates the oscillation
exactly (:func:`spherical_bessel_orders` gives the ``j_n``, :func:`series_matrix` their power
series for small ``t``); for large ``t`` the same integral is the finite sum of integration
by parts (:func:`legendre_end_derivatives`), and :func:`offset_phasors` gives the phasors
``exp(i m d)`` of many offsets cheaply. The rules of the rail receptances
(:func:`railvib.kx_integrals.oscillatory_integrals`), the ky quadrature of the strip interface
(:func:`railvib.interface.quadrature.line_weights`), the free field
(:func:`railvib.freefield.filon_cosine_weights`) and the pass-by bands
(:meth:`railvib.passby.BandQuadrature.oscillatory_band_integrals`) share them.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["gauss_legendre", "legendre_projector", "spherical_bessel_orders", "series_matrix",
           "legendre_end_derivatives", "unit_phasor", "offset_phasors"]


def unit_phasor(angle) -> np.ndarray:
    """``exp(i angle)`` for real ``angle``, from ``cos`` and ``sin`` written into the real and
    imaginary parts (the same numbers as ``np.exp(1j * angle)`` at 0.6 of its cost: numpy's
    complex ``exp`` has no vectorised loop)."""
    angle = np.asarray(angle, dtype=float)
    out = np.empty(angle.size, dtype=complex)
    parts = out.view(float).reshape(angle.size, 2)
    np.cos(angle.reshape(-1), out=parts[:, 0])
    np.sin(angle.reshape(-1), out=parts[:, 1])
    return out.reshape(angle.shape)


def offset_phasors(rates, offsets) -> np.ndarray:
    """``exp(i r d_u)`` for every rate ``r`` and the ascending offsets ``d_u``, shape
    ``(U,) + rates.shape``.

    Steps through the offsets, ``exp(i r d_u) = exp(i r d_(u-1)) exp(i r (d_u - d_(u-1)))``,
    with each distinct step's phasor computed once: the axle offsets of a train take a few
    distinct steps (4 in the nominal train's 31), so most phasors cost one complex product
    instead of a cosine and a sine. The products keep the direct values to ``~U eps`` (the
    argument ``r d`` itself carries ``eps r d``).
    """
    rates = np.asarray(rates, dtype=float)
    d = np.asarray(offsets, dtype=float).reshape(-1)
    out = np.empty((d.size,) + rates.shape, dtype=complex)
    if d.size == 0:
        return out
    steps, which = np.unique(np.diff(d), return_inverse=True)
    if steps.size > d.size // 2:              # no repeating steps: the direct way is cheaper
        return unit_phasor(d.reshape((-1,) + (1,) * rates.ndim) * rates)
    out[0] = unit_phasor(d[0] * rates)
    turns = unit_phasor(steps.reshape((-1,) + (1,) * rates.ndim) * rates)
    for u in range(1, d.size):
        np.multiply(out[u - 1], turns[which[u - 1]], out=out[u])
    return out


@lru_cache(maxsize=16)
def gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes ``x_j`` and weights ``w_j`` on ``[-1, 1]`` (read-only arrays)."""
    x, w = np.polynomial.legendre.leggauss(int(order))
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


@lru_cache(maxsize=16)
def legendre_projector(order: int) -> np.ndarray:
    """``L[n, j] = (n + 1/2) w_j P_n(x_j)``, shape (order, order): the Legendre coefficients
    ``c = L @ f`` of the interpolant through samples ``f_j`` at the Gauss nodes (exact for
    polynomials of degree < order; read-only)."""
    from scipy.special import eval_legendre

    x, w = gauss_legendre(order)
    n = np.arange(int(order))
    projector = (n + 0.5)[:, None] * eval_legendre(n[:, None], x[None, :]) * w
    projector.flags.writeable = False
    return projector


#: Node spacing of the tabulated spherical Bessel functions below the recurrence range.
_BESSEL_STEP = 1e-3

#: Points interpolated at once below the recurrence range (their coefficients fit in cache).
_BESSEL_BLOCK = 8192


@lru_cache(maxsize=8)
def _bessel_table(order: int) -> np.ndarray:
    """Cubic Hermite pieces of ``j_n``, ``n < order``, on ``[i h, (i + 1) h]`` up to
    ``order + 2``: ``j_n(z) = c0 + t (c1 + t (c2 + t c3))`` with ``t = z / h - i``; shape
    ``(pieces, 4, order)`` (one piece's 4 x order coefficients contiguous, so that a lookup
    gathers whole rows), from ``scipy``'s ``j_n`` and ``j_n'`` at the nodes."""
    from scipy.special import spherical_jn

    z = np.arange(int(np.ceil((order + 2) / _BESSEL_STEP)) + 2) * _BESSEL_STEP
    n = np.arange(order)
    value = spherical_jn(n, z[:, None])
    slope = spherical_jn(n, z[:, None], derivative=True) * _BESSEL_STEP
    v0, v1, s0, s1 = value[:-1], value[1:], slope[:-1], slope[1:]
    pieces = np.stack([v0, s0, 3 * (v1 - v0) - 2 * s0 - s1, 2 * (v0 - v1) + s0 + s1], axis=1)
    return np.ascontiguousarray(pieces)                                # (pieces, 4, order)


def spherical_bessel_orders(order: int, z) -> np.ndarray:
    """``j_n(z)`` for ``n = 0 .. order-1`` and ``z >= 0``, shape ``z.shape + (order,)``.

    Upward recurrence where ``z >= order + 2`` (stable for ``n < z``); below it cubic Hermite
    interpolation of ``j_n`` and ``j_n'`` tabulated once per order with ``scipy`` on a grid
    of step :data:`_BESSEL_STEP` (error ``~ h^4 max|j^(4)| / 384 < 1e-14``). Agrees with
    ``scipy.special.spherical_jn`` to ~1e-15 at a small fraction of its cost, which matters
    because the Filon rule of the rail receptances needs it for every panel and axle offset.
    """
    z = np.asarray(z, dtype=float)
    flat = z.reshape(-1)
    out = np.empty((flat.size, order))
    large = flat >= order + 2
    if np.any(large):
        zl = flat[large]
        recurrence = np.empty((order, zl.size))        # order-major: each order contiguous
        sin, cos = np.sin(zl), np.cos(zl)
        inverse = 1.0 / zl
        recurrence[0] = sin * inverse
        if order > 1:
            recurrence[1] = (recurrence[0] - cos) * inverse
        for n in range(1, order - 1):
            recurrence[n + 1] = (2 * n + 1) * inverse * recurrence[n] - recurrence[n - 1]
        out[large] = recurrence.T
    small = np.flatnonzero(~large)
    if small.size:
        pieces = _bessel_table(order)
        # in blocks that stay in the processor's cache (3 times faster than one pass)
        for start in range(0, small.size, _BESSEL_BLOCK):
            where = small[start:start + _BESSEL_BLOCK]
            position = flat[where] / _BESSEL_STEP
            index = np.minimum(position.astype(np.intp), pieces.shape[0] - 1)
            t = (position - index)[:, None]
            c = pieces[index]                                          # (m, 4, order)
            out[where] = ((c[:, 3] * t + c[:, 2]) * t + c[:, 1]) * t + c[:, 0]
    return out.reshape(z.shape + (order,))


#: Terms of the power series of ``j_n(z)`` for ``z <= 1`` (the next is below 3e-16 of the
#: first).
_SERIES_TERMS = 8


@lru_cache(maxsize=8)
def series_matrix(order: int, terms: int = _SERIES_TERMS) -> np.ndarray:
    """``A[n, n + 2k] = (-1)^k / (2^k k! (2n + 2k + 1)!!)``: ``j_n(z) = sum_m A[n, m] z^m``
    for ``n < order`` (``terms`` terms: the default for ``z <= 1``, 12 for ``z <= 2``, where
    the first term left out is below 1e-18), shape ``(order, order + 2 terms - 1)``."""
    out = np.zeros((order, order + 2 * terms - 1))
    for n in range(order):
        value = 1.0 / np.prod(np.arange(2 * n + 1, 0, -2, dtype=float))    # 1 / (2n+1)!!
        for k in range(terms):
            out[n, n + 2 * k] = value
            value *= -1.0 / (2 * (k + 1) * (2 * n + 2 * k + 3))
    out.flags.writeable = False
    return out


@lru_cache(maxsize=8)
def legendre_end_derivatives(order: int) -> np.ndarray:
    """``E[k, n] = P_n^(k)(1) = (n + k)! / (2^k k! (n - k)!)`` (0 for ``k > n``), shape
    ``(order, order)``; at ``x = -1`` the entries take the sign ``(-1)^(n + k)``.

    With them a panel's oscillatory integral is the finite sum of integration by parts,
    ``int_-1^1 p(x) exp(i t x) dx = sum_k (-1)^k [p^(k)(x) exp(i t x)]_-1^1 / (i t)^(k+1)``,
    exact for a polynomial ``p`` of degree < ``order`` (read-only).
    """
    from math import factorial

    out = np.zeros((order, order))
    for n in range(order):
        for k in range(n + 1):
            out[k, n] = factorial(n + k) / (2 ** k * factorial(k) * factorial(n - k))
    out.flags.writeable = False
    return out
