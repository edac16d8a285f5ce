"""The free-field response beside moving loads: the quantity of the paper's Figure 7.

Two quantities (``docs/theory/moving_frame.rst`` derives both; :func:`free_field_mobility`):

``"beside-load"`` (default)
    The material velocity of the ground at ``(x_hat = 0, y)``, beside unit harmonic loads
    ``P_L = 1 N``, ``P_R = exp(i phi) N`` of frequency ``w`` moving at ``v``: paper Eq. 4 with
    the strips, ``Y = (1/2 pi) int i w_hat sum_s Hy(kx, w_hat, y) F_s(kx, w_hat) P_s dkx`` on
    the moving-frame line ``w_hat = w - kx v``, the complex amplitude of the vertical velocity
    (time factor ``exp(i w t)``) [(m/s)/N]: a transfer mobility. It is
    :func:`railvib.moving.moving_ground_response` with ``velocity=True`` at ``x_hat = 0``,
    computed here with a ``kx`` rule fitted to this integrand (:class:`FreeFieldRule`).
``"kx0"``
    The ``kx = 0`` slice ``i 2 pi f S(x = 0, y, f; w = 2 pi f)`` of the fixed-point spectrum
    [(m/s)/Hz per N = m/N]; ``v`` times it is the transfer mobility of a stationary harmonic
    line load [(m/s)/(N/m)], so it depends on the speed only through ``1 / v``.

Why a rule of its own. On a moving-frame line every ``kx`` node has its own frequency
``w_hat``, and the receiver transfer ``Hy`` of an interface is a ``ky`` integral per frequency:
the general moving-frame rule (thousands of nodes, made for the rail receptance) costs tens
of seconds per frequency through :meth:`StripInterface.receiver_transfer`, which sets up one
``ky`` grid per distinct frequency. Here

* the ``kx`` rule covers only where the integrand lives: inside the cone
  ``|kx| < |w_hat| / c`` of the slowest ground wave plus an evanescent margin
  ``exp(-decay)`` at the nearest receiver distance; its panels end at the Doppler-shifted
  cut-ons ``kx = w / (v + c)``, ``w / (v - c)`` of the ground's wave speeds and of eight
  speeds between its slowest and fastest (:func:`rule_wave_speeds`), and at ``kx = w / v``
  (``w_hat = 0``, where the hysteretic damping changes sign), and each panel carries at most
  ``phase_per_panel`` radians of the phase ``d sqrt(k_c^2 - kx^2)`` of the receiver transfer
  (``k_c = |w_hat| / c`` damped; ``d`` the largest receiver distance at which the wave has
  not decayed by ``exp(-decay)``); panels whose contribution is negligible are dropped from
  the outside in;
* all nodes of a batch share one ``ky`` grid (the interface's panel rule over the batch's
  frequency range) and one call of the soil, and the ``cos(ky d)`` of the receiver distance
  is integrated exactly on each ``ky`` panel (Filon-Gauss, so the far receivers need no
  finer ``ky`` panels than the ground itself).

The strip forces come from the track on the ground's strip flexibility (a tabulated ground
is fine). Tests: ``tests/unit/test_freefield.py`` (receiver transfer against the interface's,
the rule against a brute-force integral and against :func:`~railvib.moving.moving_ground_response`).
"""

from __future__ import annotations

import dataclasses
import functools
import logging
from dataclasses import dataclass

import numpy as np

from .filon import gauss_legendre, legendre_projector, spherical_bessel_orders
from .validation import as_finite_array, check_integer, check_nonnegative, check_positive

logger = logging.getLogger(__name__)

#: The free-field quantities of :func:`free_field_mobility`.
QUANTITIES = ("beside-load", "kx0")


@dataclass(frozen=True)
class FreeFieldRule:
    """Resolution of the ``kx`` rule of the beside-the-load response (see the module notes).

    Parameters
    ----------
    order : int
        Gauss-Legendre nodes per ``kx`` panel.
    phase_per_panel : float
        Largest phase [rad] of the receiver transfer's ``d sqrt(k_c^2 - kx^2)`` across one
        panel (8 Gauss nodes integrate ``exp(i t x)`` over a phase of 6 rad to ~1e-6).
    decay : float
        The range ends where the slowest wave has decayed by ``exp(-decay)`` at the nearest
        receiver distance (evanescent beyond its cone).
    drop_tolerance : float
        Panels are evaluated from the centre outwards; a side stops after two batches that
        add less than this fraction of the running sum of ``|contributions|`` (for the
        symmetric and the antisymmetric part of the loading separately).
    panels_per_batch : int
        Panels per side evaluated together (one ``ky`` grid and one soil call).
    ky_order : int
        Gauss nodes per panel of the receiver transfer's ``ky`` rule (the interface's panels;
        its own order is 8): with ``cos(ky d)`` integrated exactly the panels only have to
        resolve the ground's poles, which 6 nodes do to ~2e-6 of the largest transfer at
        100 Hz (tested), 5 to ~3e-5 (measured; the CI rule of Figure 7).
    """

    order: int = 8
    phase_per_panel: float = 6.0
    decay: float = 16.0
    drop_tolerance: float = 1e-6
    panels_per_batch: int = 4
    ky_order: int = 6

    def __post_init__(self):
        check_integer("FreeFieldRule.order", self.order, minimum=2)
        check_integer("FreeFieldRule.ky_order", self.ky_order, minimum=2)
        check_integer("FreeFieldRule.panels_per_batch", self.panels_per_batch, minimum=1)
        for name in ("phase_per_panel", "decay"):
            check_positive(f"FreeFieldRule.{name}", getattr(self, name))
        check_nonnegative("FreeFieldRule.drop_tolerance", self.drop_tolerance)

    def refined(self, factor: float = 2.0) -> "FreeFieldRule":
        """A finer rule: ``factor`` times less phase per panel, a wider range, no dropping."""
        return dataclasses.replace(self, phase_per_panel=self.phase_per_panel / factor,
                                   decay=self.decay * np.sqrt(factor), drop_tolerance=0.0,
                                   ky_order=self.ky_order + 2)


# -- the kx rule -------------------------------------------------------------------------------

def cone_range(omega: float, speed: float, wave_speed: float, decay_wavenumber: float):
    """The ``kx`` range outside which a wave of speed ``c`` decays faster than ``exp(-L)``.

    Roots of ``kx^2 - ((w - kx v) / c)^2 = lambda^2``, ``lambda = L / d`` (the evanescent
    decay ``exp(-sqrt(kx^2 - k_c^2) d)`` of the wave beyond its cone), for ``v < c``.

    Returns
    -------
    (float, float)
        Lower (negative) and upper bound [rad/m].
    """
    ratio = speed / wave_speed
    a = 1.0 - ratio * ratio
    b = 2.0 * omega * speed / wave_speed ** 2
    c = (omega / wave_speed) ** 2 + decay_wavenumber ** 2
    root = np.sqrt(b * b + 4.0 * a * c)
    return -(b + root) / (2.0 * a), (root - b) / (2.0 * a)


def transfer_phase_rate(kx, omega: float, speed: float, wave_speeds, loss_factor: float,
                        distances, decay: float):
    """How fast the receiver transfer varies along the line [rad per rad/m].

    A wave of speed ``c`` reaches the receiver at lateral distance ``d`` as
    ``exp(-i d gamma_c)``, ``gamma_c = sqrt(k_c^2 - kx^2)`` with ``k_c = |w - kx v| / c``
    damped by ``(1 - i eta / 2)``: it oscillates inside the cone and decays outside, and the
    damping keeps ``|d gamma_c / dkx|`` finite at the cone edge (about ``1 / sqrt(eta)``).
    The rate is ``max_c |d gamma_c / dkx| d_c`` with ``d_c`` the largest distance at which the
    wave has not yet decayed by ``exp(-decay)`` (``decay / |Im gamma_c|``, within the range
    of ``distances``): a wave that has died out need not be resolved.
    """
    kx = np.asarray(kx, dtype=float)
    d = np.abs(np.asarray(distances, dtype=float))
    w_hat = omega - kx * speed
    damped = 1.0 - 0.5j * loss_factor
    rate = np.zeros(kx.shape)
    for c in wave_speeds:
        k = np.abs(w_hat) / c * damped
        dk = -np.sign(w_hat) * speed / c * damped
        gamma = np.sqrt(k * k - kx * kx + 0j)
        with np.errstate(divide="ignore"):
            reach = np.clip(decay / np.abs(gamma.imag), d.min(), d.max())
        rate = np.maximum(rate, np.abs((k * dk - kx) / gamma) * reach)
    return rate


def line_panels(omega: float, speed: float, wave_speeds, loss_factor: float, distances,
                rule: FreeFieldRule) -> np.ndarray:
    """Panel edges [rad/m] of the ``kx`` rule of one load frequency, ascending.

    Parameters
    ----------
    omega : float
        Load frequency [rad/s] (> 0).
    speed : float
        Load speed [m/s], below every wave speed.
    wave_speeds : sequence of float
        The ground's wave speeds [m/s] (:func:`railvib.moving.ground_wave_speeds`).
    loss_factor : float
        The ground's smallest loss factor.
    distances : array_like
        Lateral distances from the strips to the receivers [m].
    rule : FreeFieldRule
    """
    c = np.asarray(wave_speeds, dtype=float)
    distances = np.abs(np.asarray(distances, dtype=float))
    lo, hi = cone_range(omega, speed, c.min(), rule.decay / distances.min())
    with np.errstate(divide="ignore"):
        breakpoints = np.concatenate([omega / (speed + c), omega / (speed - c),
                                      [omega / speed] if speed > 0 else []])
    breakpoints = breakpoints[(breakpoints > lo) & (breakpoints < hi)]
    ends = np.unique(np.concatenate([[lo, hi], breakpoints]))
    # the cumulative phase of each interval on a grid clustered at its ends (where the rate
    # peaks: the ends are cone edges); equal shares per panel
    t = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 257)))
    x = ends[:-1, None] + np.diff(ends)[:, None] * t
    rate = transfer_phase_rate(x, omega, speed, c, loss_factor, distances, rule.decay)
    phase = np.concatenate([np.zeros((x.shape[0], 1)), np.cumsum(
        0.5 * (rate[:, 1:] + rate[:, :-1]) * np.diff(x, axis=1), axis=1)], axis=1)
    edges = [ends[:1]]
    for xi, phi in zip(x, phase):
        n = max(1, int(np.ceil(phi[-1] / rule.phase_per_panel)))
        edges.append(np.interp(np.arange(1, n + 1) * phi[-1] / n, phi, xi))
    edges = np.concatenate(edges)
    edges[-1] = hi
    return edges


# -- the receiver transfer on many frequencies ------------------------------------------------

def filon_cosine_weights(edges, order: int, distances):
    """Nodes and weights of ``int_0^stop g(ky) cos(ky d) dky`` exact in ``cos`` on each panel.

    On the panel ``ky = m + h x`` the smooth ``g`` is replaced by its interpolant through the
    Gauss nodes, ``sum_n c_n P_n(x)``, and ``int_-1^1 P_n(x) cos(d m + d h x) dx =
    2 j_n(h d) cos(d m + n pi / 2)``; for ``d = 0`` this is the Gauss rule.

    Returns
    -------
    nodes : ndarray, shape (K,)
    weights : ndarray, shape (K, nd)
    """
    edges = np.asarray(edges, dtype=float)
    d = np.asarray(distances, dtype=float).reshape(-1)
    x, _ = gauss_legendre(order)
    n = np.arange(order)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    kernel = (2.0 * np.moveaxis(spherical_bessel_orders(order, half[:, None] * d), -1, 1)
              * np.cos(mid[:, None, None] * d + 0.5 * np.pi * n[None, :, None]))   # (P, N, nd)
    weights = half[:, None, None] * np.einsum("nj,pnd->pjd", legendre_projector(order), kernel)
    nodes = (mid[:, None] + half[:, None] * x).ravel()
    return nodes, weights.reshape(nodes.size, d.size)


def _quantised(value: float, up: bool) -> float:
    """``value`` rounded to the grid ``2^(m/8)`` (so batches share their ky grids)."""
    exponent = np.log2(value) * 8.0
    return float(2.0 ** ((np.ceil(exponent) if up else np.floor(exponent)) / 8.0))


@functools.lru_cache(maxsize=64)
def _ky_rule(k_low: float, k_high: float, stop: float, loss_factor: float, k_floor: float,
             settings, half_width: float, distances: tuple):
    """ky nodes and weights (Filon in ``cos(ky d)``, strip factor included) of one ky grid."""
    from .interface.quadrature import panel_breakpoints

    edges = panel_breakpoints(0.0, stop, k_low=k_low, k_high=k_high, loss_factor=loss_factor,
                              k_floor=k_floor, h_cap=np.inf, settings=settings)
    nodes, weights = filon_cosine_weights(edges, settings.order, distances)
    weights = weights * (np.sinc(nodes * half_width / np.pi) / np.pi)[:, None]
    return edges[-1], nodes, weights


def receiver_transfer_on_nodes(interface, kx, omega, y, *,
                               ky_order: int | None = None) -> np.ndarray:
    """The strip interface's receiver transfer at ``(kx_n, w_n)`` pairs with distinct ``w_n``.

    The integral of :meth:`railvib.interface.StripInterface.receiver_transfer` -- the
    asymptote ``A + B / q + D / q^3`` in closed form, the remainder on the interface's ``ky``
    panel rule -- with one ``ky`` grid for all the pairs (the interface's panel rule for the
    pairs' whole frequency range, its bounds rounded outwards to steps of ``2^(1/8)``) and
    one call of the soil, and with ``cos(ky d)`` integrated exactly on each panel instead of
    capping the panels at the period of the farthest receiver. Agrees with the interface's
    per-frequency path to ~1e-7 of the largest value (tested).

    Parameters
    ----------
    interface : StripInterface
    kx, omega : array_like, shape (n,)
        Wavenumbers [rad/m] and frequencies [rad/s] (any sign; ``(0, 0)`` is singular).
    y : array_like, shape (ny,)
        Receiver positions [m].
    ky_order : int, optional
        Gauss nodes per ``ky`` panel (default: the interface's ``quadrature.order``).

    Returns
    -------
    ndarray of complex, shape (n, ny, Ns) [m^2/N]
    """
    from .interface.quadrature import asymptote_integral

    soil = interface.soil
    kx = np.abs(np.asarray(kx, dtype=float).reshape(-1))
    omega = np.asarray(omega, dtype=float).reshape(-1)
    y = np.atleast_1d(np.asarray(y, dtype=float))
    centres = interface.strip_centres
    distances = np.abs(y[:, None] - centres[None, :]).ravel()
    scales, settings = interface.wave_scales, interface.quadrature
    if ky_order is not None and ky_order != settings.order:
        settings = dataclasses.replace(settings, order=ky_order)
    half = 0.5 * interface.strip_width
    w = np.abs(omega)
    reach = max(scales.layer_wavenumber, 1.0 / half)
    # Each pair's poles lie in |w|/c_fast .. 1.25 |w|/c_slow and where they all lie below
    # |kx| its ky integrand varies on the scale |kx| (ky_grid's kx_floor): one grid resolves
    # the union.
    floor = 1e-6 * reach
    k_low = _quantised(max(np.min(np.maximum(w / scales.fastest, kx)), floor), up=False)
    k_high = _quantised(max(1.25 * w.max() / scales.slowest, k_low), up=True)
    stop = settings.tail * reach + settings.pole_tail * k_high
    k_end, nodes, weights = _ky_rule(k_low, k_high, stop, scales.loss_factor,
                                     min(k_low, reach), settings, half, tuple(distances))
    kappa = np.maximum(1.25 * w / scales.slowest, scales.layer_wavenumber)
    a_coef, b_coef = (np.broadcast_to(np.asarray(c, dtype=complex), w.shape)
                      for c in soil.high_wavenumber_asymptote(omega))
    # D cancels the kr^-3 term of G - A - B/q (read from G at the end of the grid)
    k_end = np.hypot(k_end, kx)
    c_coef = (soil.surface_compliance(k_end, omega) - a_coef - b_coef / k_end) * k_end ** 3
    d_coef = np.where(kappa > 0, c_coef + 0.5 * b_coef * kappa ** 2, 0.0)
    result = (a_coef[:, None] * asymptote_integral(1.0, 0.0, kappa, kx, half, distances)
              + b_coef[:, None] * asymptote_integral(0.0, 1.0, kappa, kx, half, distances)
              + d_coef[:, None] * asymptote_integral(0.0, 0.0, kappa, kx, half, distances,
                                                     d_coef=1.0))
    kr = np.hypot(kx[:, None], nodes[None, :])
    q2 = kr * kr + (kappa * kappa)[:, None]
    remainder = (soil.surface_compliance(kr, omega[:, None]) - a_coef[:, None]
                 - (b_coef[:, None] + d_coef[:, None] / q2) / np.sqrt(q2))
    result = result + remainder @ weights
    return result.reshape(kx.size, y.size, centres.size)


# -- the beside-the-load response --------------------------------------------------------------

def _strip_interface(ground):
    """The :class:`StripInterface` behind ``ground`` (itself or what it derives from), or None."""
    from .interface.base import DerivedInterface
    from .interface.strips import StripInterface

    while isinstance(ground, DerivedInterface):
        ground = ground.interface
    return ground if isinstance(ground, StripInterface) else None


def rule_wave_speeds(ground) -> np.ndarray:
    """The wave speeds whose cones the ``kx`` rule resolves [m/s].

    The ground's material speeds (:func:`railvib.moving.ground_wave_speeds`) and eight
    speeds spaced logarithmically between the slowest and the fastest: a layered ground's
    modes have phase speeds between those, varying with frequency, and the cone edge of each
    is a feature of the integrand (with the material speeds alone the rule is off by 1.4e-3
    at 8 Hz on the soft ground; with these, by 3e-5 against a brute-force integral).
    """
    from .moving import ground_wave_speeds

    speeds = np.asarray(ground_wave_speeds(ground), dtype=float)
    if speeds.size == 0:
        raise ValueError(f"the beside-load response needs the wave speeds of the ground (got "
                         f"none from {type(ground).__name__})")
    return np.unique(np.concatenate([speeds, np.geomspace(speeds.min(), speeds.max(), 8)]))


#: The loss factor the rule assumes for a ground that is not a strip interface (the strip
#: interface's own default for grounds whose materials it cannot read): a smaller value only
#: makes the panels at the cone edges finer.
DEFAULT_LOSS_FACTOR = 0.02


def _loss_factor(ground) -> float:
    interface = _strip_interface(ground)
    return float(interface.wave_scales.loss_factor if interface is not None
                 else DEFAULT_LOSS_FACTOR)


def _loading_parts(values: np.ndarray) -> np.ndarray:
    """Per-rail values ``(..., Nr)`` as their symmetric and antisymmetric parts ``(..., 2)``."""
    if values.shape[-1] == 1:
        return values
    return np.stack([values[..., 0] + values[..., 1], values[..., 0] - values[..., 1]], axis=-1)


def beside_load_velocity(track, ground, frequency_hz, speed, y, *, strip_centres=None,
                         rule: FreeFieldRule | None = None) -> np.ndarray:
    """Ground velocity beside moving unit loads, per unit load on each rail (``"beside-load"``).

    ``V[f, j, s] = (1/2 pi) int i w_hat Hy(kx, w_hat, y_j) F_s(kx, w_hat) dkx`` with
    ``w_hat = 2 pi f - kx v``: the complex amplitude of the vertical velocity of the ground
    point at ``(x_hat = 0, y_j)`` (abreast of the loads, moving with them) per unit harmonic
    load on rail ``s`` [(m/s)/N]; for a single combined beam per unit total load.

    Parameters
    ----------
    track : TrackModel or sequence of TrackModel
        A sequence (on the same strips) is computed on the same nodes, sharing the ground's
        receiver transfer (which does not depend on the track), and returns one result per
        track.
    ground : InterfaceModel-like
        ``strip_flexibility(kx, w_hat)`` (a tabulated ground is fine) and, unless it is or
        derives from a :class:`~railvib.interface.StripInterface`, ``receiver_transfer``
        (then evaluated per node: correct, but slow).
    frequency_hz : array_like, shape (nf,)
        Load frequencies [Hz] (> 0).
    speed : float
        Load speed [m/s], >= 0 and below the ground's slowest wave speed.
    y : array_like, shape (ny,)
        Receiver positions [m] (positive on the right-rail side).
    strip_centres : array_like, optional
        Default ``ground.strip_centres``.
    rule : FreeFieldRule, optional

    Returns
    -------
    ndarray of complex, shape (nf, ny, Nr) [(m/s)/N]
        (``(n_tracks, nf, ny, Nr)`` for a sequence of tracks.)
    """
    tracks = list(track) if isinstance(track, (list, tuple)) else [track]
    problem = _LineProblem(tracks, ground, speed, y, strip_centres, rule)
    f = np.atleast_1d(as_finite_array("frequency_hz", frequency_hz))
    if f.ndim != 1 or np.any(f <= 0):
        raise ValueError(f"frequency_hz must be a 1-D array of frequencies > 0 [Hz] (got "
                         f"{f!r})")
    out = np.empty((len(tracks), f.size, problem.y.size, tracks[0].n_rails), dtype=complex)
    for i, omega in enumerate(2.0 * np.pi * f):
        out[:, i] = problem.integral(omega, problem.panels(omega))
    return out if isinstance(track, (list, tuple)) else out[0]


class _LineProblem:
    """What every frequency of a beside-the-load computation shares."""

    def __init__(self, tracks, ground, speed, y, strip_centres, rule):
        from .moving import _strip_callable

        self.tracks = tracks
        if len({t.n_rails for t in tracks}) != 1:
            raise ValueError("the tracks of one beside-the-load computation must have the "
                             "same number of rails")
        self.rule = FreeFieldRule() if rule is None else rule
        self.speed = check_nonnegative("speed", speed)
        self.y = np.atleast_1d(as_finite_array("y", y))
        self.strip_flexibility, self.centres = _strip_callable(ground, strip_centres)
        self.interface = _strip_interface(ground)
        if self.interface is None and not callable(getattr(ground, "receiver_transfer", None)):
            raise ValueError(f"ground must have a receiver_transfer(kx, w_hat, y) method (got "
                             f"{type(ground).__name__})")
        self.ground = ground
        self.wave_speeds = rule_wave_speeds(ground)
        if self.speed >= self.wave_speeds.min():
            raise ValueError(
                f"speed = {self.speed!r} m/s is not below the ground's slowest wave speed "
                f"{self.wave_speeds.min():.1f} m/s: the field beside the loads does not decay "
                "away from the track, so its kx integral has no finite range")
        self.loss_factor = _loss_factor(ground)
        self.distances = np.abs(self.y[:, None] - np.asarray(self.centres)[None, :])

    def panels(self, omega: float) -> np.ndarray:
        return line_panels(omega, self.speed, self.wave_speeds, self.loss_factor,
                           self.distances, self.rule)

    def _terms(self, omega, kx, weights):
        """Contributions of the nodes, shape (n_tracks, n, ny, Nr)."""
        w_hat = omega - kx * self.speed
        if self.interface is not None:
            transfer = receiver_transfer_on_nodes(self.interface, kx, w_hat, self.y,
                                                  ky_order=self.rule.ky_order)
        else:
            transfer = self.ground.receiver_transfer(kx, w_hat, self.y)
        flexibility = self.strip_flexibility(kx, w_hat)
        scale = (weights * 1j * w_hat / (2.0 * np.pi))[:, None, None]
        return np.stack([scale * (transfer @ track.solve(kx, w_hat, flexibility,
                                                         self.centres).strip_forces)
                         for track in self.tracks])

    def integral(self, omega: float, edges) -> np.ndarray:
        """The ``kx`` integral over the panels ``edges``, from ``kx = 0`` outwards.

        Each side (``kx > 0``, ``kx < 0``) is evaluated a batch of panels at a time and
        stops after two batches that add less than ``drop_tolerance`` of the running sum of
        ``|contributions|`` of the symmetric and of the antisymmetric loading part (of every
        track). Returns shape (n_tracks, ny, Nr).
        """
        rule = self.rule
        x, w = gauss_legendre(rule.order)
        edges = np.asarray(edges, dtype=float)
        evaluated = 0
        split = int(np.clip(np.searchsorted(edges, 0.0), 1, edges.size - 1)) - 1
        queues = [list(range(split, edges.size - 1)), list(range(split - 1, -1, -1))]
        quiet = [0, 0]
        total, magnitude = 0.0, 0.0
        while any(queues):
            for side, queue in enumerate(queues):
                if not queue:
                    continue
                panels = np.array(queue[:rule.panels_per_batch])
                del queue[:rule.panels_per_batch]
                evaluated += panels.size
                mid = 0.5 * (edges[panels + 1] + edges[panels])
                half = 0.5 * (edges[panels + 1] - edges[panels])
                terms = self._terms(omega, (mid[:, None] + half[:, None] * x).ravel(),
                                    (half[:, None] * w).ravel())
                total = total + terms.sum(axis=1)
                added = np.abs(_loading_parts(terms)).sum(axis=1)
                magnitude = magnitude + added
                quiet[side] = quiet[side] + 1 if np.all(
                    added <= rule.drop_tolerance * magnitude) else 0
                if quiet[side] >= 2:
                    queue.clear()
        logger.debug("beside-the-load kx rule at %.3g rad/s: %d of %d panels, %d nodes", omega,
                     evaluated, edges.size - 1, evaluated * rule.order)
        return total


def line_velocity(track, ground, omega: float, speed, y, edges, *, strip_centres=None,
                  rule: FreeFieldRule | None = None) -> np.ndarray:
    """The beside-the-load integral of one load frequency on given ``kx`` panels.

    For checking the rule of :func:`beside_load_velocity` against other panels (e.g. a
    brute-force uniform set with ``FreeFieldRule(drop_tolerance=0)``).

    Returns
    -------
    ndarray of complex, shape (ny, Nr) [(m/s)/N]
    """
    problem = _LineProblem([track], ground, speed, y, strip_centres, rule)
    return problem.integral(check_positive("omega", omega), edges)[0]


def free_field_response(track, ground, frequency_hz, speed, y, *,
                        quantity: str = "beside-load", strip_centres=None,
                        rule: FreeFieldRule | None = None) -> np.ndarray:
    """The free-field quantity of Figure 7 per unit load on each rail, shape (nf, ny, Nr).

    ``quantity="beside-load"``: :func:`beside_load_velocity` [(m/s)/N] (``track`` may be a
    sequence of tracks: then shape (n_tracks, nf, ny, Nr)).
    ``quantity="kx0"``: ``i 2 pi f S(x = 0, y, f; w = 2 pi f)``
    (:func:`railvib.moving.fixed_point_spectrum` per unit load on each rail) [m/N].
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {', '.join(map(repr, QUANTITIES))} (got "
                         f"{quantity!r})")
    if quantity == "beside-load":
        return beside_load_velocity(track, ground, frequency_hz, speed, y,
                                    strip_centres=strip_centres, rule=rule)
    from .moving import fixed_point_spectrum

    f = np.atleast_1d(as_finite_array("frequency_hz", frequency_hz))
    unit = np.eye(track.n_rails)
    return np.stack([2j * np.pi * f[:, None]
                     * fixed_point_spectrum(track, ground, f, 2.0 * np.pi * f, speed, y,
                                            unit[[s]], strip_centres=strip_centres)
                     for s in range(track.n_rails)], axis=-1)


def free_field_mobility(track, ground, frequency_hz, speed, y, phase: float = 0.0, *,
                        quantity: str = "beside-load", strip_centres=None,
                        rule: FreeFieldRule | None = None) -> np.ndarray:
    """Free-field response of the paper's Figure 7 to unit loads ``P_L = 1``, ``P_R = e^{i phi}``.

    See the module notes for the two quantities: ``"beside-load"`` (default), the ground
    velocity at ``(x_hat = 0, y)`` beside the moving loads [(m/s)/N], and ``"kx0"``, the
    ``kx = 0`` slice of the fixed-point velocity spectrum [m/N]. The right-rail load leads by
    ``phase`` (time factor ``exp(i w t)``); a single combined beam takes ``phase = 0`` only
    (a total load of 2 N).

    Parameters
    ----------
    track : TrackModel
    ground : InterfaceModel-like
    frequency_hz : array_like, shape (nf,)
        Load frequency [Hz] (> 0).
    speed : float
        [m/s] (``"kx0"``: > 0; ``"beside-load"``: below the ground's slowest wave speed).
    y : array_like, shape (ny,)
        Receiver offsets from the track centreline [m] (positive on the right-rail side).
    phase : float
        Relative phase ``phi`` of the right-rail load [rad] (0, pi, pi/2 in Figure 7).
    quantity : {"beside-load", "kx0"}

    Returns
    -------
    ndarray of complex, shape (nf, ny)
        [(m/s)/N] for ``"beside-load"``, [m/N] for ``"kx0"``.
    """
    from .moving import rail_loads

    loads = rail_loads(phase, track.n_rails)[0]
    return free_field_response(track, ground, frequency_hz, speed, y, quantity=quantity,
                               strip_centres=strip_centres, rule=rule) @ loads
