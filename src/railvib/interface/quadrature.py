"""Kernels of the strip interface: strip weights, the analytic tail and the ky quadrature grid.

The strip flexibility is the ky integral (see ``docs/theory/interface.rst``)

.. math::

    H(k_x, b, \\omega) = \\frac{1}{\\pi} \\int_0^\\infty G\\left(\\sqrt{k_x^2 + k_y^2}, \\omega\\right)
        \\frac{\\sin(k_y a)}{k_y a} \\cos(k_y b)\\, dk_y, \\qquad a = \\Delta / 2,

the displacement at lateral distance ``b`` from the centre of a strip of width ``Delta`` that
carries a unit force per unit length as the uniform traction ``1 / Delta``. The compliance is
split as ``G = A + B / sqrt(kr^2 + kappa^2) + R``: the first two terms are integrated in closed
form (:func:`asymptote_integral`), the remainder ``R``, which decays like ``kr**-3``, on a
panel grid of Gauss-Legendre nodes (:func:`ky_grid`) refined where the ground has its poles.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special

from ..filon import gauss_legendre, legendre_projector, spherical_bessel_orders, unit_phasor
from ..validation import check_integer, check_positive

if TYPE_CHECKING:
    from ..soil.base import SoilModel

__all__ = [
    "QuadratureSettings",
    "WaveScales",
    "PanelGrid",
    "strip_weights",
    "line_weights",
    "asymptote_integral",
    "ky_grid_floor",
    "panel_breakpoints",
    "ky_grid",
    "gauss_panels",
    "soil_wave_scales",
]


class WaveScales(NamedTuple):
    """What the quadrature needs to know about a ground to place its nodes.

    Attributes
    ----------
    slowest : float
        A lower bound of every wave speed of the ground (Rayleigh speed of the slowest
        material) [m/s]; the poles of ``G`` lie at ``kr <= |omega| / slowest``.
    fastest : float
        The fastest body-wave speed [m/s]; no feature lies below ``|omega| / fastest``.
    loss_factor : float
        The smallest loss factor of the ground [-]: poles have a relative half width
        ``loss_factor / 2`` in wavenumber.
    layer_wavenumber : float
        ``1 / (thinnest layer thickness)`` [rad/m] (0 without layers): the scale on which the
        static compliance changes from one material to the next.
    fastest_shear : float
        The fastest shear-wave speed [m/s] (0: unknown, ``fastest`` is used): Rayleigh poles lie
        between ``|omega| / fastest_shear`` and ``|omega| / slowest``; between
        ``|omega| / fastest`` and there only branch points.
    """

    slowest: float
    fastest: float
    loss_factor: float
    layer_wavenumber: float
    fastest_shear: float = 0.0


#: Loss factor below which the pole resolution is not allowed to go: an undamped ground has
#: its poles on the real axis, where a quadrature of the real line cannot converge.
MIN_RESOLVED_LOSS_FACTOR = 1e-3


def soil_wave_scales(soil: SoilModel) -> WaveScales:
    """Wave scales of a ground, read from its :attr:`~railvib.soil.SoilModel.materials`.

    A ground without materials whose compliance is the same at every probed ``(kr, omega)``
    (a spring bed) has nothing to resolve. Any other ground without materials gets
    conservative defaults: ``lowest_wave_speed()`` (or 30 m/s) as the slowest speed, 100 times
    it as the fastest, and a loss factor of 0.02 (pass ``wave_scales`` to do better).

    Parameters
    ----------
    soil : SoilModel

    Returns
    -------
    WaveScales
    """
    materials = soil.materials
    thicknesses = [float(m.thickness) for m in materials if m.thickness]
    lowest = soil.lowest_wave_speed()
    if materials:
        cs = [float(m.cs) for m in materials]
        cp = [float(m.cp) for m in materials]
        eta = [float(m.loss_factor) for m in materials]
        # The ground's own lowest surface-wave speed; else a bound: the Rayleigh speed
        # exceeds 0.69 cs for every Poisson's ratio in (-1, 0.5).
        slowest = 0.69 * min(cs) if lowest is None else float(lowest)
        layer_k = 1.0 / min(thicknesses) if thicknesses else 0.0
        return WaveScales(slowest, max(cp), max(min(eta), MIN_RESOLVED_LOSS_FACTOR), layer_k,
                          max(cs))
    if lowest is None and _is_flat(soil):
        # a spring bed: no poles and no wave speed; nothing to resolve
        return WaveScales(1e3, 2e3, 1.0, 0.0)
    slowest = 30.0 if lowest is None else float(lowest)
    return WaveScales(slowest, 100.0 * slowest, 0.02, 0.0)


def _is_flat(soil) -> bool:
    """Whether ``G`` is the same at a handful of ``(kr, omega)`` probes (a spring bed)."""
    kr = np.array([0.01, 0.3, 3.0, 30.0, 300.0])[:, None]
    omega = np.array([0.5, 20.0, 600.0])[None, :]
    try:
        g = np.asarray(soil.surface_compliance(kr, omega))
    except Exception:  # a probe failure only means "not known to be flat"
        return False
    return bool(np.all(np.isfinite(g)) and np.allclose(g, g.flat[0], rtol=1e-12, atol=0))


@dataclass(frozen=True)
class QuadratureSettings:
    """Resolution of the ky quadrature (all dimensionless; refine them to check convergence).

    Parameters
    ----------
    order : int
        Gauss-Legendre nodes per panel.
    pole_panels : float
        Panels per pole half width ``(eta / 2) k`` in the pole band
        ``|omega| / fastest <= kr <= 1.25 |omega| / slowest``.
    static_ratio : float
        Growth of the panel width relative to its position above the pole band
        (``h = static_ratio * k``), where ``G`` is quasi-static and smooth.
    oscillation_panels : float
        Panels per half period ``pi / (b_max + Delta / 2)`` of the strip and distance
        weights: bounds the panel widths of the Gauss rule (with ``filon``, only in the pole
        band).
    tail : float
        The grid ends at ``tail * max(layer wavenumber, 2 / Delta) + pole_tail * k_high``
        with ``k_high = 1.25 |omega| / slowest``; the remainder beyond decays like
        ``ky**-4``.
    pole_tail : float
        See ``tail``.
    filon : bool
        Above the pole band integrate the oscillation of the strip and distance weights
        exactly (a Filon rule, :func:`line_weights`), on panels sized by ``static_ratio``
        alone; ``False``: Gauss-Legendre panels no wider than the oscillation allows
        everywhere (the reference rule, several times more nodes for distant receivers).
    """

    order: int = 8
    pole_panels: float = 1.0
    static_ratio: float = 0.25
    oscillation_panels: float = 0.5
    tail: float = 8.0
    pole_tail: float = 4.0
    filon: bool = True

    def __post_init__(self):
        check_integer("QuadratureSettings.order", self.order, minimum=2)
        for name in ("pole_panels", "static_ratio", "oscillation_panels", "tail", "pole_tail"):
            check_positive(f"QuadratureSettings.{name}", getattr(self, name))
        if self.tail <= 1.0:
            raise ValueError(f"QuadratureSettings.tail must be > 1 (got {self.tail!r})")
        if self.filon not in (True, False):
            raise ValueError(f"QuadratureSettings.filon must be True or False (got "
                             f"{self.filon!r})")

    def refined(self, factor: float = 2.0) -> "QuadratureSettings":
        """The same settings with every resolution multiplied by ``factor`` (tail by sqrt)."""
        return QuadratureSettings(order=self.order, pole_panels=self.pole_panels * factor,
                                  static_ratio=self.static_ratio / factor,
                                  oscillation_panels=self.oscillation_panels * factor,
                                  tail=self.tail * np.sqrt(factor),
                                  pole_tail=self.pole_tail * np.sqrt(factor),
                                  filon=self.filon)


class PanelGrid(NamedTuple):
    """Quadrature / interpolation nodes on panels.

    Attributes
    ----------
    breakpoints : ndarray, shape (npanel + 1,)
        Panel edges [rad/m].
    nodes : ndarray, shape (npanel * order,)
        Gauss-Legendre nodes [rad/m].
    weights : ndarray, shape (npanel * order,)
        Quadrature weights [rad/m].
    oscillatory_from : float
        Panels starting at or above this wavenumber [rad/m] are wider than the oscillation
        of the weights allows the Gauss rule: :func:`line_weights` integrates them with the
        Filon rule (``inf``: none).
    """

    breakpoints: NDArray[np.float64]
    nodes: NDArray[np.float64]
    weights: NDArray[np.float64]
    oscillatory_from: float = np.inf


def strip_weights(ky: ArrayLike, half_width: float, separations: ArrayLike
                  ) -> NDArray[np.float64]:
    """Strip-load and distance weight ``sinc(ky a) cos(ky b)``.

    Parameters
    ----------
    ky : array_like, shape (nky,)
        Lateral wavenumbers [rad/m].
    half_width : float
        Half the strip width ``a = Delta / 2`` [m].
    separations : array_like, shape (nsep,)
        Lateral distances ``b`` from the strip centre [m].

    Returns
    -------
    ndarray, shape (nky, nsep)
        ``sin(ky a) / (ky a) * cos(ky b)`` [-] (1 at ``ky = 0``).
    """
    ky = np.asarray(ky, dtype=float)
    separations = np.asarray(separations, dtype=float)
    sinc = np.sinc(ky * half_width / np.pi)
    return sinc[:, None] * np.cos(ky[:, None] * separations[None, :])


def line_weights(grid: PanelGrid, half_width: float, separations: ArrayLike
                 ) -> NDArray[np.float64]:
    """Weights of the line integral ``(1/pi) int_0^end R(ky) sinc(ky a) cos(ky b) dky``.

    ``sum_j R(ky_j) W[j, s]`` approximates the integral for a smooth ``R`` given at the
    grid's nodes. On panels below ``grid.oscillatory_from`` ``W`` is the Gauss rule times
    :func:`strip_weights`. Above it (a panel ``ky = m + h x``, ``|x| <= 1``, no longer
    short against the period ``2 pi / (a + b)``) the oscillation is integrated exactly:
    ``sinc(ky a) cos(ky b) = [sin(ky (a + b)) + sin(ky (a - b))] / (2 a ky)``, the smooth
    ``R / ky`` is replaced by its interpolant through the Gauss nodes,
    ``sum_n c_n P_n(x)`` with ``c_n = (2n + 1)/2 sum_j w_j P_n(x_j) R_j / ky_j``, and
    ``int_-1^1 P_n(x) sin((m + h x) c) dx = Im[exp(i m c) 2 i^n j_n(h c)]``.

    Parameters
    ----------
    grid : PanelGrid
        Its nodes are Gauss-Legendre nodes of one order on every panel.
    half_width : float
        ``a = Delta / 2`` [m].
    separations : array_like, shape (nsep,)
        Distances ``b`` [m].

    Returns
    -------
    ndarray of float, shape (nky, nsep) [rad/m]
    """
    b = np.abs(np.asarray(separations, dtype=float).ravel())
    a = float(half_width)
    weights = strip_weights(grid.nodes, a, b) * grid.weights[:, None]
    edges = np.asarray(grid.breakpoints, dtype=float)
    panels = np.flatnonzero(edges[:-1] >= grid.oscillatory_from)
    if panels.size:
        weights.reshape(-1, grid.nodes.size // (edges.size - 1), b.size)[panels] = (
            _filon_panel_weights(grid, panels, a, b))
    # the inverse transform over ky >= 0 of an even function: (1/pi) int_0^inf
    return weights / np.pi


def _filon_panel_weights(grid, panels, a, b):
    """The Filon weights (without the ``1/pi``) of ``panels``, shape (np, Nj, nsep)."""
    edges = np.asarray(grid.breakpoints, dtype=float)
    order = grid.nodes.size // (edges.size - 1)
    n = np.arange(order)
    mid = 0.5 * (edges[panels] + edges[panels + 1])
    half = 0.5 * (edges[panels + 1] - edges[panels])
    c = np.concatenate([a + b, a - b])                                           # (2 nsep,)
    # j_n(h c) = sign(c)^n j_n(h |c|)
    bessel = spherical_bessel_orders(order, half[:, None] * np.abs(c))          # (np, 2nsep, N)
    bessel = bessel * np.where(c < 0, -1.0, 1.0)[None, :, None] ** n
    moments = np.imag(unit_phasor(mid[:, None] * c)[..., None] * 2.0 * (1j ** n) * bessel)
    moments = moments[:, :b.size] + moments[:, b.size:]                          # (np, nsep, N)
    nodes = grid.nodes.reshape(-1, order)[panels]                                # (np, Nj)
    weights = np.einsum("psn,nj->pjs", moments, legendre_projector(order))
    return weights * (half / (2.0 * a))[:, None, None] / nodes[..., None]


def _k0_integrals(c, q, cubic=False):
    """``S(c)`` and, with ``cubic``, ``T(c)`` (else ``None``) for broadcastable ``c`` and
    ``q``: both from the one special function ``int_0^x K0`` (``scipy.special.iti0k0``)."""
    c = np.asarray(c, dtype=float)
    x = q * np.abs(c)
    k0_integral = special.iti0k0(x)[1]
    sign = np.sign(c)
    s_value = sign * k0_integral / q
    if not cubic:
        return s_value, None
    k0 = special.k0(np.where(x > 0, x, 1.0))
    t_value = k0_integral / q**3 - np.where(x > 0, np.abs(c) * k0, 0.0) / q**2
    return s_value, sign * t_value


def _k0_integral(c, q):
    """``S(c) = int_0^inf sin(c t) / (t sqrt(q^2 + t^2)) dt = sign(c) int_0^|c| K0(q s) ds``."""
    return _k0_integrals(c, q)[0]


def _k0_integral_q3(c, q):
    """``T(c) = int_0^inf sin(c t) / (t (q^2 + t^2)^(3/2)) dt = -(1/q) dS/dq``.

    From ``S = I(q c) / q`` with ``I(x) = int_0^x K0``: ``T = I(q|c|)/q^3 - |c| K0(q|c|)/q^2``
    (times ``sign(c)``).
    """
    return _k0_integrals(c, q, cubic=True)[1]


def asymptote_integral(a_coef: complex, b_coef: complex, kappa: float, kx: ArrayLike,
                       half_width: float, separations: ArrayLike, d_coef: complex = 0.0
                       ) -> NDArray[np.complex128]:
    """Closed-form strip integral of ``A + B / sqrt(kx^2 + ky^2 + kappa^2)`` (and
    ``+ D / (kx^2 + ky^2 + kappa^2)^(3/2)``, which cancels the ``kr**-3`` term of ``G``).

    .. math::

        \\frac{1}{\\pi}\\int_0^\\infty \\left(A + \\frac{B}{\\sqrt{q^2 + k_y^2}}\\right)
        \\frac{\\sin(k_y a)}{k_y a}\\cos(k_y b)\\,dk_y
        = \\frac{A}{a}\\,\\chi(b) + \\frac{B}{2\\pi a}\\left[S(a + b) + S(a - b)\\right],

    with ``q^2 = kx^2 + kappa^2``, ``chi = 1/2, 1/4, 0`` for ``|b| <, =, > a`` and
    ``S(c) = sign(c) int_0^|c| K0(q s) ds`` (``scipy.special.iti0k0``); the ``D`` term adds
    ``D / (2 pi a) [T(a + b) + T(a - b)]`` with ``T = -(1/q) dS/dq``.

    Parameters
    ----------
    a_coef, b_coef : complex
        Asymptote coefficients ``A`` [m^3/N] and ``B`` [m^2/N].
    kappa : float
        Regularising wavenumber ``> 0`` unless every ``kx > 0`` [rad/m].
    kx : array_like, shape (nkx,)
        Longitudinal wavenumbers [rad/m].
    half_width : float
        ``a = Delta / 2`` [m].
    separations : array_like, shape (nsep,)
        Distances ``b`` [m].
    d_coef : complex
        Coefficient ``D`` [m^0/N] of the ``(q^2 + ky^2)^(-3/2)`` term (0: none; needs
        ``q > 0``).

    Returns
    -------
    ndarray of complex, shape (nkx, nsep) [m^2/N]
    """
    kx = np.abs(np.asarray(kx, dtype=float))
    b = np.abs(np.asarray(separations, dtype=float))
    a = float(half_width)
    inside = np.where(np.isclose(b, a, rtol=1e-12, atol=0.0), 0.25, np.where(b < a, 0.5, 0.0))
    q = np.sqrt(kx**2 + kappa**2)[:, None]
    # S and T are odd in c, and the arguments a +- b repeat (strips 2a apart give
    # |a - b_i| = |a + b_(i+1)|): the special functions once per distinct |c|
    c = np.concatenate([a + b, a - b])
    magnitude, where = np.unique(np.abs(c), return_inverse=True)
    s_magnitude, t_magnitude = _k0_integrals(magnitude[None, :], q, cubic=d_coef != 0)
    sign = np.sign(c)
    s_both = sign * s_magnitude[:, where]
    s_sum = s_both[:, :b.size] + s_both[:, b.size:]
    result = a_coef * inside[None, :] / a + b_coef * s_sum / (2.0 * np.pi * a)
    if d_coef != 0:
        t_both = sign * t_magnitude[:, where]
        result = result + d_coef * (t_both[:, :b.size] + t_both[:, b.size:]) / (2.0 * np.pi * a)
    return result


def gauss_panels(breakpoints: ArrayLike, order: int) -> PanelGrid:
    """Gauss-Legendre nodes and weights on consecutive panels.

    Parameters
    ----------
    breakpoints : array_like, shape (npanel + 1,)
        Increasing panel edges.
    order : int
        Nodes per panel.
    """
    breakpoints = np.asarray(breakpoints, dtype=float)
    t, w = gauss_legendre(order)
    left, width = breakpoints[:-1, None], np.diff(breakpoints)[:, None]
    nodes = left + 0.5 * width * (t[None, :] + 1.0)
    weights = 0.5 * width * w[None, :]
    return PanelGrid(breakpoints, nodes.ravel(), weights.ravel())


def panel_breakpoints(start: float, stop: float, *, k_low: float, k_high: float,
                      loss_factor: float, k_floor: float, h_cap: float,
                      settings: QuadratureSettings, cap_until: float = np.inf
                      ) -> NDArray[np.float64]:
    """Panel edges from ``start`` to ``stop`` with widths adapted to the ground's features.

    The width at position ``k`` is

    * ``(eta / 2) max(k, k_low) / pole_panels`` in the pole band ``k < k_high``
      (a pole at ``kp`` has half width ``(eta / 2) kp``; in ky at fixed kx a pole is never
      narrower than in kr, so the same rule serves both);
    * ``static_ratio * k`` above it (quasi-static, smooth on the scale of ``k`` itself);
    * never more than ``h_cap`` (oscillations of the weights) for panels starting below
      ``cap_until``, nor less than ``min(eta / 2 / pole_panels, static_ratio) * k_floor``.

    Parameters
    ----------
    start, stop : float
        Range [rad/m], ``0 <= start < stop``.
    k_low, k_high : float
        The pole band ``|omega| / fastest`` to ``1.25 |omega| / slowest`` [rad/m].
    loss_factor : float
        Smallest loss factor of the ground.
    k_floor : float
        Smallest wavenumber scale that must be resolved (``> 0``) [rad/m].
    h_cap : float
        Largest panel width [rad/m].
    settings : QuadratureSettings
    cap_until : float
        Panels starting at or above it ignore ``h_cap`` [rad/m].

    Returns
    -------
    ndarray, shape (npanel + 1,)
    """
    pole_rel = 0.5 * loss_factor / settings.pole_panels
    h_min = min(pole_rel, settings.static_ratio) * k_floor
    edges = [float(start)]
    k = float(start)
    # March panel by panel: a few hundred scalar steps, set-up cost only.
    while k < stop:
        if k < k_high:
            h = pole_rel * max(k, k_low)
        else:
            h = max(settings.static_ratio * k, pole_rel * k_high)
        if k < cap_until:
            h = min(h, h_cap)
        h = max(h, h_min)
        k = min(k + h, stop)
        if stop - k < 0.25 * h:  # avoid a sliver panel at the end
            k = stop
        edges.append(k)
    return np.asarray(edges)


#: The Filon rule of :func:`ky_grid` starts at this multiple of ``|omega| / c_slowest``.
_FILON_FROM = 2.0


def ky_grid_floor(omega: float, scales: WaveScales, *, half_width: float,
                  max_separation: float, kx_floor: float, settings: QuadratureSettings
                  ) -> float | None:
    """The wavenumber floor :func:`ky_grid` would use, or ``None`` where it cannot bind.

    Every panel width of the rule is at least ``m k_low`` with
    ``m = min(pole_rel, static_ratio)`` and ``k_low = |omega| / fastest``, while the floor
    width is ``m k_floor`` with ``k_floor <= k_low``: at ``omega > 0`` the floor only acts
    where it exceeds the oscillation cap ``h_cap``. Where it does not, the grid is the same
    for every ``kx_floor`` (callers use this to share one grid between calls).
    """
    omega = abs(float(omega))
    k_low = omega / scales.fastest
    reach = max(scales.layer_wavenumber, 1.0 / half_width)
    k_floor = min(x for x in (k_low, kx_floor, reach) if x > 0)
    h_cap = np.pi / (max_separation + half_width) / settings.oscillation_panels
    smallest = min(0.5 * scales.loss_factor / settings.pole_panels, settings.static_ratio)
    if k_low > 0 and smallest * k_floor <= h_cap:
        return None
    return float(k_floor)


def ky_grid(omega: float, scales: WaveScales, *, half_width: float, max_separation: float,
            kx_floor: float, settings: QuadratureSettings, stop: float | None = None
            ) -> tuple[PanelGrid, float]:
    """The ky quadrature grid at one frequency and the regularising wavenumber ``kappa``.

    Parameters
    ----------
    omega : float
        Angular frequency ``>= 0`` [rad/s].
    scales : WaveScales
    half_width : float
        ``Delta / 2`` [m].
    max_separation : float
        Largest distance ``b`` to the strip centre among the outputs [m].
    kx_floor : float
        Smallest positive ``|kx|`` evaluated [rad/m] (resolves the ``1 / kr`` cusp of the
        static compliance at small ``omega``).
    settings : QuadratureSettings
    stop : float, optional
        Override of the end of the grid [rad/m].

    Returns
    -------
    grid : PanelGrid
    kappa : float
        Regularising wavenumber of the subtracted asymptote [rad/m].
    """
    omega = abs(float(omega))
    k_low = omega / scales.fastest
    k_high = 1.25 * omega / scales.slowest
    kappa = max(k_high, scales.layer_wavenumber)
    reach = max(scales.layer_wavenumber, 1.0 / half_width)
    if stop is None:
        stop = settings.tail * reach + settings.pole_tail * k_high
    h_cap = np.pi / (max_separation + half_width) / settings.oscillation_panels
    k_floor = min(x for x in (k_low, kx_floor, reach) if x > 0)
    # from twice the slowest wave's wavenumber the Filon rule integrates the weights'
    # oscillation exactly: the remainder is smooth on the scale of ky there (and ky > 0
    # keeps R / ky smooth). Starting it at the pole band's edge 1.25 omega / c instead
    # left the slowest pole's tail on wide panels: 1e-3 instead of 8e-5 at 32 m, 250 Hz.
    oscillatory_from = (_FILON_FROM * omega / scales.slowest
                        if settings.filon and omega > 0 else np.inf)
    edges = panel_breakpoints(0.0, stop, k_low=k_low, k_high=k_high,
                              loss_factor=scales.loss_factor, k_floor=k_floor, h_cap=h_cap,
                              settings=settings, cap_until=oscillatory_from)
    return gauss_panels(edges, settings.order)._replace(
        oscillatory_from=oscillatory_from), kappa
