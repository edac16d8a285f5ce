"""Moving-frame receptances, power balance and fixed-point spectra (railvib.moving)."""

import numpy as np
import pytest

from railvib.conventions import hysteretic_factor
from railvib.freefield import free_field_mobility
from railvib.moving import (fixed_point_spectrum, kx_quadrature, moving_ground_response,
                            moving_load_power, moving_quadrature, moving_receptance,
                            oscillatory_integrals, rail_loads)
from railvib.presets import track as track_preset
from railvib.testing.track_contract import (MembraneStrips, WinklerStrips,
                                            beam_point_receptance,
                                            moving_constant_load_deflection,
                                            winkler_track_receptance)
from railvib.track import SingleBeamTrack, TwoRailTrack

TABLE_3 = track_preset("ballasted")
K_GROUND = 1e8          # N/m^3: a stiff-ish bed; the 3.2 m contact gives 3.2e8 N/m^2
WINKLER = WinklerStrips(K_GROUND, 3.2, 8)
#: Through the track resonances (sleeper on ballast ~ 40-70 Hz on this bed, rail on pad
#: above) where the moving-frame integrand has its sharpest, lightly damped peaks.
OMEGA = 2 * np.pi * np.array([0.5, 5.0, 30.0, 52.0, 60.0, 75.0, 90.0, 120.0, 200.0, 250.0])
SPEED = 250 / 3.6


def _at_rest_closed_form(track_params, omega):
    """Single-beam and two-rail (LL, LR) receptances at rest on the bed, from the closed form.

    The pointwise closed form at kx = 0 gives each mode's total dynamic foundation
    ``1/H(0) = k_eq(w) - m w^2``; the beam integral ``1/(8 EI beta^3)`` then gives R.
    """
    single, ll, lr = winkler_track_receptance(track_params, K_GROUND, 3.2, WINKLER.strip_centres,
                                              0.0, omega)
    anti = ll - lr                        # H_a(0), per unit load on one rail, antisymmetric mode
    ei = track_params.rail_bending_stiffness * hysteretic_factor(omega, track_params.rail_loss_factor)
    r_single = beam_point_receptance(2 * ei, 1.0 / single)
    r_anti = beam_point_receptance(ei, 1.0 / anti)
    return r_single, r_single + r_anti / 2, r_single - r_anti / 2


def test_receptance_at_rest_matches_beam_on_equivalent_foundation():
    """v = 0 on the spring bed: ``(1/2 pi) int dk / (EI k^4 + K(w)) = 1 / (8 EI beta^3)``.

    K(w) is the pad in series with the sleeper mass on the ballast column on the bed
    (consistent mass); both rails and the roll mode checked.
    """
    single, ll, lr = _at_rest_closed_form(TABLE_3, OMEGA)
    r1 = moving_receptance(SingleBeamTrack(TABLE_3), WINKLER, OMEGA, 0.0)[:, 0, 0]
    r2 = moving_receptance(TwoRailTrack(TABLE_3), WINKLER, OMEGA, 0.0)
    # Measured ~1e-10 at worst (near the lightly damped track waves above the sleeper
    # resonance); 1e-8 leaves room for platform round-off, not for a missed peak (the
    # one-pass rule without pole refinement misses by ~1e-1 at 60 Hz, see below).
    np.testing.assert_allclose(r1, single, rtol=1e-8)
    np.testing.assert_allclose(r2[:, 0, 0], ll, rtol=1e-8)
    np.testing.assert_allclose(r2[:, 0, 1], lr, rtol=1e-8)
    np.testing.assert_allclose(r2[:, 1, 1], ll, rtol=1e-8)


def test_pole_refinement_is_what_resolves_the_track_waves():
    """Without the second pass the sharp track-wave peak at 60 Hz is missed by percent."""
    single, _, _ = _at_rest_closed_form(TABLE_3, OMEGA[4:5])
    coarse = moving_receptance(SingleBeamTrack(TABLE_3), WINKLER, OMEGA[4:5], 0.0,
                               max_peaks=0)[0, 0, 0]
    assert abs(coarse / single[0] - 1) > 1e-2


@pytest.mark.parametrize("ratio", [0.0, 0.3, 0.6, 0.9, 0.97])
def test_moving_constant_load_matches_beam_on_winkler(ratio):
    """Zero sleeper and ballast masses, no damping, w = 0: the moving-load closed form.

    ``w(0) = 1 / (8 EI beta^3 sqrt(1 - (v/v_cr)^2))``, ``v_cr = (4 k EI / m^2)^(1/4)`` with
    ``k`` the pad, ballast and bed springs in series and ``m`` the rail mass.
    """
    p = track_preset("ballasted", sleeper_mass=0.0, ballast_mass=0.0, sleeper_roll_inertia=0.0,
                     rail_loss_factor=0.0, pad_loss_factor=0.0, ballast_loss_factor=0.0)
    k = 1.0 / (1 / (2 * p.pad_stiffness) + 1 / p.ballast_stiffness + 1 / (K_GROUND * 3.2))
    ei, m = 2 * p.rail_bending_stiffness, 2 * p.rail_mass
    v_cr = (4 * k * ei / m ** 2) ** 0.25
    speed = ratio * v_cr
    r = moving_receptance(SingleBeamTrack(p), WINKLER, [0.0], speed)[0, 0, 0]
    expected = moving_constant_load_deflection(ei, m, k, speed)
    # measured <= 2e-13; the integrand is smooth and real below v_cr
    assert r.real == pytest.approx(expected, rel=1e-9)
    assert abs(r.imag) <= 1e-12 * expected


def test_kx_integral_converges_in_grid_and_range():
    """Grid (panels, nodes) and range (tail start) refined: the moving receptance settles.

    On the membrane ground (a wave cut-on at 110 m/s, 250 km/h, i.e. close to the ground
    wave speed: the Doppler-shifted cut-on at kx = w / (v - c) is sharp) with axles up to
    40 m apart (oscillatory integrands, Filon panels). The reference has twice the nodes
    per panel, 1.5x the panels and twice the range; the default is within 2e-8 of it
    (measured 1.3e-9), while a crude rule is not (measured 9e-3).
    """
    ground = MembraneStrips()
    track = TwoRailTrack(TABLE_3)
    omega = 2 * np.pi * np.array([3.0, 30.0, 100.0, 250.0])
    offsets = [0.0, 2.7, 19.0, 40.0]
    reference = moving_receptance(track, ground, omega, SPEED, offsets, nodes=16, panels=12,
                                  tail_nodes=40, kx_max_factor=64)
    scale = np.abs(reference).max(axis=(1, 2), keepdims=True)
    default = moving_receptance(track, ground, omega, SPEED, offsets)
    # 2e-8: ten times the measured difference, which is the reference's own error level
    assert np.all(np.abs(default - reference) <= 2e-8 * scale)
    crude = moving_receptance(track, ground, omega, SPEED, offsets, nodes=4, panels=2,
                              kx_max_factor=4, max_peaks=0)
    assert np.abs(crude - reference).max() > 1e-3 * scale.max()


def test_two_rail_equal_loads_is_single_beam_in_the_moving_frame():
    ground = MembraneStrips()
    omega = 2 * np.pi * np.array([2.0, 40.0, 110.0])
    q = moving_quadrature(TwoRailTrack(TABLE_3), ground, omega, SPEED)
    two = moving_receptance(TwoRailTrack(TABLE_3), ground, omega, SPEED, [0.0, 2.7], quadrature=q)
    one = moving_receptance(SingleBeamTrack(TABLE_3), ground, omega, SPEED, [0.0, 2.7],
                            quadrature=q)
    symmetric = 0.5 * (two[:, 0::2, 0::2] + two[:, 0::2, 1::2])
    np.testing.assert_allclose(symmetric, one, rtol=1e-10, atol=1e-12 * np.abs(one).max())


def test_conjugate_in_frequency_and_layout():
    ground = MembraneStrips()
    omega = 2 * np.pi * np.array([7.0, 64.0])
    plus = moving_receptance(TwoRailTrack(TABLE_3), ground, omega, SPEED, [0.0, 2.7])
    minus = moving_receptance(TwoRailTrack(TABLE_3), ground, -omega, SPEED, [0.0, 2.7])
    np.testing.assert_allclose(minus, np.conj(plus), rtol=1e-9, atol=1e-9 * np.abs(plus).max())
    assert plus.shape == (2, 4, 4)
    # index l * Nr + p: the point receptance of axle 1 equals that of axle 0
    np.testing.assert_allclose(plus[:, 2:, 2:], plus[:, :2, :2], rtol=1e-12)
    # the left/right mirror holds in the moving frame
    np.testing.assert_allclose(plus[:, 1, 3], plus[:, 0, 2], rtol=1e-10)


def test_receptance_between_axles_is_not_reciprocal_when_moving():
    """Design notes: "the receptance between two axles is NOT symmetric in the moving frame".

    At rest the integrand is even in kx and R(+a) = R(-a); moving, the Doppler shift breaks
    it (here by tens of percent for axles 2.7 m apart).
    """
    ground = MembraneStrips()
    omega = 2 * np.pi * np.array([5.0, 40.0])
    at_rest = moving_receptance(SingleBeamTrack(TABLE_3), ground, omega, 0.0, [0.0, 2.7])
    np.testing.assert_allclose(at_rest[:, 0, 1], at_rest[:, 1, 0], rtol=1e-9)
    moving = moving_receptance(SingleBeamTrack(TABLE_3), ground, omega, SPEED, [0.0, 2.7])
    assert np.all(np.abs(moving[:, 0, 1] - moving[:, 1, 0]) > 0.05 * np.abs(moving[:, 0, 1]))


def test_power_balance_holds_above_critical_speed_where_im_r_does_not():
    """``-(1/2 pi) int w_hat Im H dkx >= 0`` for any speed; ``Im R <= 0`` fails supercritically.

    On a soft bed (1e5 N/m^3) the track's critical speed is ~41 m/s, below 250 km/h.
    """
    ground = WinklerStrips(1e5, 3.2, 8)
    omega = 2 * np.pi * np.array([0.2, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0])
    for track in (SingleBeamTrack(TABLE_3), TwoRailTrack(TABLE_3)):
        power = moving_load_power(track, ground, omega, SPEED)
        assert np.all(np.linalg.eigvalsh(power) >= 0)
    r = moving_receptance(SingleBeamTrack(TABLE_3), ground, omega, SPEED)[:, 0, 0]
    assert np.any(r.imag > 0), "expected Im R > 0 somewhere above the critical speed"
    # subcritical on the stiff bed: the power is also the classical -w Im R
    power = moving_load_power(SingleBeamTrack(TABLE_3), WINKLER, OMEGA, 0.0)[:, 0, 0]
    r0 = moving_receptance(SingleBeamTrack(TABLE_3), WINKLER, OMEGA, 0.0)[:, 0, 0]
    np.testing.assert_allclose(power, -OMEGA * r0.imag, rtol=1e-9)


def test_fixed_point_spectrum_is_the_time_transform_of_the_moving_field():
    """``w(t) = int S(f) exp(i 2 pi f t) df`` reproduces the moving-frame field at ``x``.

    The history at the fixed point ``(x, y)`` is ``exp(i w t) u(x_hat = x - a - v t, y)``
    with ``u`` from the moving-frame integral (Eq. 4). Integrating the spectrum over f on
    the nodes ``f = (w - kx v) / 2 pi`` of the same kx rule checks the prefactor 1/v, the
    sign of ``xi = (w - 2 pi f) / v`` and the phase ``exp(i xi (x - a))``.
    """
    ground = MembraneStrips()
    track = TwoRailTrack(TABLE_3)
    omega, a, x, y = 2 * np.pi * 20.0, 1.3, 0.7, np.array([-4.0, 0.5, 8.0])
    loads = np.array([1.0, 0.3j])
    q = moving_quadrature(track, ground, [omega], SPEED)
    kx, weights = q.nodes[0], q.weights[0]
    f = (omega - kx * SPEED) / (2 * np.pi)
    s = fixed_point_spectrum(track, ground, f, omega, SPEED, y, loads[None, :], [a], x=x)
    t = np.array([-0.05, -0.01, 0.0, 0.02, 0.06])
    # int S(f) exp(i 2 pi f t) df = exp(i w t) (v / 2 pi) int S(f(kx)) exp(-i kx v t) dkx;
    # the expected phase exp(i kx (x - a)) is moved from S into the Filon kernel, so both
    # sides use the same rule on the same smooth integrand (a wrong sign of the phase in S
    # would leave exp(2 i kx (x - a)) behind)
    x_hat = x - a - SPEED * t
    smooth = s * np.exp(-1j * kx * (x - a))[:, None] * SPEED / (2 * np.pi)
    from_spectrum = np.exp(1j * omega * t)[:, None] * oscillatory_integrals(
        q, smooth[None], x_hat)[0]
    field = moving_ground_response(track, ground, [omega], SPEED, y, x_hat, loads, quadrature=q)
    direct = np.exp(1j * omega * t)[:, None] * field[0]
    # the same rule on both sides: equal to rounding if (and only if) 1/v, the sign of xi and
    # the phase exp(i xi (x - a)) are right
    np.testing.assert_allclose(from_spectrum, direct, rtol=1e-10,
                               atol=1e-12 * np.abs(direct).max())
    assert np.abs(direct).min() > 1e-3 * np.abs(direct).max()   # a non-trivial field


def test_fixed_point_spectrum_magnitude_independent_of_x():
    """Paper, Section 3.1: "The magnitude of the resulting response spectrum due to harmonic
    excitation is independent of the value of x"."""
    ground = MembraneStrips()
    f = np.array([3.0, 20.0, 80.0])
    s0 = fixed_point_spectrum(TwoRailTrack(TABLE_3), ground, f, 2 * np.pi * 25.0, SPEED, [8.0])
    s1 = fixed_point_spectrum(TwoRailTrack(TABLE_3), ground, f, 2 * np.pi * 25.0, SPEED, [8.0],
                              x=13.0)
    np.testing.assert_allclose(np.abs(s1), np.abs(s0), rtol=1e-13)


def test_free_field_mobility_definition_and_symmetries():
    ground = MembraneStrips()
    f = np.array([4.0, 12.0, 50.0])
    two, one = TwoRailTrack(TABLE_3), SingleBeamTrack(TABLE_3)
    y = np.array([-8.0, 0.0, 8.0, 16.0])
    # the kx = 0 slice (the beside-the-load default is tested in tests/unit/test_freefield.py)
    kx0 = {"quantity": "kx0"}
    in_phase = free_field_mobility(two, ground, f, SPEED, y, 0.0, **kx0)
    # definition: i 2 pi f S(y, f; 2 pi f) for P_L = 1, P_R = exp(i phi) at a = 0, x = 0
    s = fixed_point_spectrum(two, ground, f, 2 * np.pi * f, SPEED, y, rail_loads(0.0, 2))
    np.testing.assert_allclose(in_phase, 2j * np.pi * f[:, None] * s, rtol=1e-14)
    # the combined beam carries the same 2 N
    np.testing.assert_allclose(free_field_mobility(one, ground, f, SPEED, y, **kx0), in_phase,
                               rtol=1e-10)
    with pytest.raises(ValueError, match="phase must be 0"):
        free_field_mobility(one, ground, f, SPEED, y, np.pi, **kx0)
    # antiphase loads leave the centreline at rest; mirror: Y(-y; phi) = exp(i phi) Y(y; -phi)
    anti = free_field_mobility(two, ground, f, SPEED, y, np.pi, **kx0)
    assert np.all(np.abs(anti[:, 1]) <= 1e-10 * np.abs(in_phase[:, 1]))
    quarter = free_field_mobility(two, ground, f, SPEED, [-8.0], np.pi / 2, **kx0)
    mirror = free_field_mobility(two, ground, f, SPEED, [8.0], -np.pi / 2, **kx0)
    np.testing.assert_allclose(quarter, 1j * mirror, rtol=1e-10)


def test_quadrature_rule_integrates_known_functions():
    """The rule integrates ``1 / (k^4 + c^4)`` (tails included) and oscillatory integrands."""
    q = kx_quadrature([10.0], 5.0, [[0.7, -2.0, 3.0]])
    c = 1.3
    exact = np.pi / (np.sqrt(2) * c ** 3)
    assert np.sum(q.weights * 1 / (q.nodes ** 4 + c ** 4)) == pytest.approx(exact, rel=1e-10)
    # Filon: int exp(i k d) / (k^2 + c^2)^2 dk = pi (1 + c |d|) exp(-c |d|) / (2 c^3), for d up
    # to 40 m (6 periods per unit of kx) on panels up to ~25 rad/m long
    q = kx_quadrature([10.0], 5.0, [[0.7, -2.0, 3.0, 10.0, -10.0, 40.0, -40.0]], kx_max=200.0)
    d = np.array([0.0, 2.7, -19.0, 40.0])
    # both kinds of panel: narrow ones (h |d| <= 1, the power series of j_n) and wide ones
    narrow = q.panel_half * np.abs(d).max() <= 1.0
    assert narrow.any() and (~narrow).any()
    values = (1 / (q.nodes ** 2 + c ** 2) ** 2)[..., None]
    got = oscillatory_integrals(q, values, d)[0, :, 0]
    expected = np.pi * (1 + c * np.abs(d)) * np.exp(-c * np.abs(d)) / (2 * c ** 3)
    # the mapped tails beyond 200 rad/m hold ~1e-7 of the d = 0 value and are not
    # oscillation-exact
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-7 * expected[0])


def test_bad_input():
    with pytest.raises(ValueError, match="speed"):
        moving_receptance(SingleBeamTrack(TABLE_3), WINKLER, OMEGA, -1.0)
    with pytest.raises(ValueError, match="strip_flexibility"):
        moving_receptance(SingleBeamTrack(TABLE_3), object(), OMEGA, 1.0)
    with pytest.raises(ValueError, match="panels"):
        kx_quadrature([1.0], 1.0, [[1.0]], panels=3)
    with pytest.raises(ValueError, match="omega"):
        moving_receptance(SingleBeamTrack(TABLE_3), WINKLER, [np.nan], 1.0)
    with pytest.raises(ValueError, match="receiver_transfer"):
        fixed_point_spectrum(SingleBeamTrack(TABLE_3), WINKLER.strip_flexibility, [1.0], 0.0,
                             1.0, [8.0], strip_centres=WINKLER.strip_centres)
    with pytest.raises(ValueError, match="strip_centres"):
        moving_receptance(SingleBeamTrack(TABLE_3), WINKLER.strip_flexibility, OMEGA, 1.0)
    with pytest.raises(ValueError, match="loads"):
        fixed_point_spectrum(TwoRailTrack(TABLE_3), WINKLER, [1.0], 0.0, 1.0, [8.0],
                             loads=np.ones((1, 1)))


@pytest.mark.parametrize("order", [4, 8, 16, 24])
def test_spherical_bessel_orders_match_scipy(order):
    from scipy.special import spherical_jn

    from railvib.filon import spherical_bessel_orders

    z = np.concatenate([np.linspace(0.0, 40.0, 4001), [1e-12, 1e-6, 300.0, 1e4]])
    expected = spherical_jn(np.arange(order), z[:, None])
    # series cancellation grows with the order: ~1e-13 at 8, ~5e-11 at 16 (see docstring)
    tolerance = {4: 1e-14, 8: 1e-13, 16: 1e-10, 24: 1e-15}[order]
    assert np.abs(spherical_bessel_orders(order, z) - expected).max() <= tolerance


def test_the_power_series_of_the_narrow_panels_matches_scipy():
    """``j_n(z) = sum_m A[n, m] z^m`` for ``z <= 1`` (the Filon rule's narrow panels)."""
    from scipy.special import spherical_jn

    from railvib.filon import series_matrix

    z = np.linspace(0.0, 1.0, 1001)
    series = series_matrix(8)
    got = (z[:, None] ** np.arange(series.shape[1])) @ series.T
    assert np.abs(got - spherical_jn(np.arange(8), z[:, None])).max() <= 5e-15


def test_exponential_integral_4_against_rotated_contour_quadrature():
    """``E_4(-i s) = int_1^inf t^-4 exp(i s t) dt`` (the tail factor), on both branches.

    Reference: the contour rotated to ``t = 1 + i sgn(s) u``, where the integrand decays like
    ``exp(-|s| u)`` and adaptive quadrature reaches ~1e-14.
    """
    from scipy.integrate import quad

    from railvib.moving import _exponential_integral_4

    assert _exponential_integral_4(np.array([0j]))[0] == pytest.approx(1 / 3, rel=1e-15)
    for s in (0.3, 2.0, 39.0, 41.0, 300.0, 1e4, -5.0):
        sign = np.sign(s)

        def integrand(u, part):
            value = np.exp(1j * s) * 1j * sign * (1 + 1j * sign * u) ** -4 * np.exp(-abs(s) * u)
            return value.real if part == 0 else value.imag

        ref = (quad(integrand, 0, np.inf, args=(0,), epsabs=0, epsrel=1e-13)[0]
               + 1j * quad(integrand, 0, np.inf, args=(1,), epsabs=0, epsrel=1e-13)[0])
        got = _exponential_integral_4(np.array([-1j * s]))[0]
        # measured <= 3e-12 (the recurrence just below |z| = 40, the series just above)
        assert abs(got - ref) <= 3e-11 * abs(ref)


def test_moving_frame_velocity_at_rest_is_i_omega_displacement():
    ground = MembraneStrips()
    omega = 2 * np.pi * np.array([4.0, 40.0])
    track = TwoRailTrack(TABLE_3)
    u = moving_ground_response(track, ground, omega, 0.0, [3.0, 8.0])
    v = moving_ground_response(track, ground, omega, 0.0, [3.0, 8.0], velocity=True)
    np.testing.assert_allclose(v, 1j * omega[:, None, None] * u, rtol=1e-12)


def test_ground_is_evaluated_within_the_stated_extent():
    """``moving_frame_extent`` bounds every (kx, w_hat) the integrals ask the ground for."""
    from railvib.moving import moving_frame_extent

    class Recording(MembraneStrips):
        seen_kx = seen_w = 0.0

        def strip_flexibility(self, kx, w_hat):
            Recording.seen_kx = max(Recording.seen_kx, float(np.abs(kx).max()))
            Recording.seen_w = max(Recording.seen_w, float(np.abs(w_hat).max()))
            return super().strip_flexibility(kx, w_hat)

    ground = Recording()
    omega = 2 * np.pi * np.array([3.0, 120.0])
    moving_receptance(TwoRailTrack(TABLE_3), ground, omega, SPEED, [0.0, 2.7])
    kx_max, w_max = moving_frame_extent(TwoRailTrack(TABLE_3), ground, omega, SPEED)
    assert 0 < Recording.seen_kx <= kx_max.max() * (1 + 1e-12)
    assert 0 < Recording.seen_w <= w_max.max() * (1 + 1e-12)


@pytest.mark.parametrize("separated", [False, True], ids=["whole-track", "body-ground"])
def test_each_point_of_the_two_pass_rule_is_evaluated_once_and_as_on_its_own(separated):
    """The rail receptances on the final rule equal a node-by-node evaluation, though the
    panels the first pass already sampled are copied, a zero-length panel (a missing pole,
    NaN) is evaluated at one node and a tail's ground once."""
    from railvib.kx_integrals import MAX_PEAKS, _ground_nodes, _panel_sources, _two_pass

    ground = MembraneStrips()
    track = TwoRailTrack(TABLE_3)
    centres = ground.strip_centres
    omega = 2 * np.pi * np.array([0.5, 3.0, 30.0, 60.0, 120.0, 250.0])
    asked = []

    def flexibility(kx, w_hat):
        asked.append(np.size(kx))
        return ground.strip_flexibility(kx, w_hat)

    def body_ground(kx, w_hat):
        asked.append(np.size(kx))
        return track.body_ground_stiffness(kx, w_hat, ground.strip_flexibility(kx, w_hat),
                                           centres)

    rule, w_hat, rail = _two_pass(track, flexibility, centres, ground, omega, SPEED, None,
                                  MAX_PEAKS, body_ground if separated else None, {},
                                  samples=True)
    kx_ground, w_ground = _ground_nodes(rule, omega, SPEED)
    flex = ground.strip_flexibility(kx_ground, w_ground)
    if separated:
        alone = track.rail_on_ground(rule.nodes, w_hat,
                                     track.body_ground_stiffness(kx_ground, w_ground, flex,
                                                                 centres), centres)
    else:
        alone = track.solve(rule.nodes, w_hat, flex, centres).rail
    # the same numbers up to the last bits a vectorised loop may round differently on a
    # subset of the points (measured: identical)
    np.testing.assert_allclose(rail, alone, rtol=1e-13, atol=0)
    np.testing.assert_array_equal(rule.nodes, moving_quadrature(track, ground, omega,
                                                                SPEED).nodes)
    # what made the test worth running: zero-length panels, and panels shared by both passes
    first = _two_pass(track, flexibility, centres, ground, omega, SPEED, None, 0, None, {},
                      samples=False)
    assert np.any(rule.panel_half == 0)
    _, earlier = _panel_sources(rule, first)
    assert 0.2 < np.mean(earlier >= 0) < 1
    del asked[-1]                       # the call that made ``first``
    # both rules in full would ask rule + first nodes (26 400 here); measured: 6 748 points
    assert sum(asked) < 0.8 * rule.nodes.size + first.nodes.size


def test_filon_rule_is_exact_for_a_polynomial_on_every_kind_of_panel():
    """Node values of one quintic ``g`` (zero on the tails): the Filon rule returns
    ``int_-K^K g(k) exp(i k d) dk`` to round-off, whichever way a (panel, offset) pair is
    integrated: the power series of ``j_n`` (narrow panels, ``h |d| <= 1``; wide panels below
    ``h |d| = 2``) or integration by parts (``h |d| >= 2``). Reference: QUADPACK's QAWO."""
    from scipy.integrate import quad

    from railvib.kx_integrals import _PARTS_FROM

    kmax = 60.0
    q = kx_quadrature([10.0], 5.0, [[0.7, -2.0, 3.0, 3.0001, 10.0, -10.0, np.nan]], kx_max=kmax)
    d = np.array([0.0, 0.05, -0.4, 2.7, -19.0, 40.0])
    t = q.panel_half[0][:, None] * np.abs(d[d != 0])
    narrow = q.panel_half[0] * np.abs(d).max() <= 1.0
    assert narrow.any() and (~narrow).any() and (q.panel_half == 0).any()
    assert np.any(~narrow[:, None] & (t < _PARTS_FROM)) and np.any(t >= _PARTS_FROM)
    coefficients = [0.3, -1.1, 0.7, 2.0, -0.4, 0.9]

    def g(k):
        return np.polynomial.polynomial.polyval(k / kmax, coefficients)

    inside = np.abs(q.nodes) <= kmax
    values = np.where(inside, g(q.nodes), 0.0)[..., None] * (1 - 0.5j)
    got = oscillatory_integrals(q, values, d)[0, :, 0]
    expected = []
    for offset in d:
        options = dict(limit=400) if offset == 0 else dict(weight="cos", wvar=offset,
                                                            limit=400)
        real = quad(g, -kmax, kmax, **options)[0]
        imag = 0.0 if offset == 0 else quad(g, -kmax, kmax, weight="sin", wvar=offset,
                                            limit=400)[0]
        expected.append((real + 1j * imag) * (1 - 0.5j))
    # the rule is exact for the quintic: round-off only (the parts sum's bound is 3e-14 of
    # a panel's coefficients; QAWO's own error is ~1e-14 here)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * abs(expected[0]))
