"""The strip interface (direct ky quadrature): closed forms, identities, symmetry, convergence.

Paper, Section 3.3: "For N_s = 1 a homogeneous stress distribution ensues, with displacement
compatibility required along the centreline."
"""

import numpy as np
import pytest
from scipy import integrate, linalg, special

from railvib.interface import QuadratureSettings, StripInterface
from railvib.interface.quadrature import asymptote_integral, strip_weights
from railvib.interface.strips import toeplitz_symmetric
from railvib.soil import HomogeneousHalfSpace, Layer, LayeredHalfSpace
from railvib.testing.interface_contract import ConstantComplianceGround

K_GROUND = 2.5e7  # N/m^3


def soft_ground(loss_factor=0.1):
    """The paper's Ground 1 (Table 2), with an adjustable loss factor."""
    return LayeredHalfSpace(
        layers=[Layer(thickness=3.0, cp=240.0, cs=120.0, density=1800.0,
                      loss_factor=loss_factor)],
        halfspace=Layer(cp=700.0, cs=350.0, density=2000.0, loss_factor=loss_factor))


def reference_line_flexibility(soil, kx, omega, half_width, b, k_end=200.0, order=24,
                               quadpack=False):
    """Independent reference for one value: ``(G - B/kr) sinc cos`` integrated on short uniform
    pieces of [0, k_end] (geometric towards ky = 0) plus the exact strip integral of ``B / kr``
    (``kx > 0``).

    None of our panel rule, pole refinement or regularisation is used; the closed form of the
    ``B / kr`` part is checked on its own (:func:`test_k0_integral_closed_form`). The neglected
    remainder beyond ``k_end`` decays like ``ky**-4``. Each piece is integrated by adaptive
    QUADPACK (``quadpack=True``, slow: one soil call per point) or by a vectorised
    Gauss-Legendre rule of ``order`` nodes.
    """
    _, b_coef = (np.asarray(c).item() for c in soil.high_wavenumber_asymptote(omega))

    def remainder(t):
        kr = np.hypot(kx, t)
        return ((soil.surface_compliance(kr, omega) - b_coef / kr)
                * np.sinc(t * half_width / np.pi) * np.cos(t * b))

    edges = np.concatenate([[0.0], np.geomspace(1e-3 * kx, 2.0, 40),
                            np.arange(2.1, k_end + 0.01, 0.1)])
    if quadpack:
        total = 0j
        for lo, hi in zip(edges[:-1], edges[1:]):
            for part, unit in ((np.real, 1.0), (np.imag, 1j)):
                total += unit * integrate.quad(lambda t: part(remainder(t)), lo, hi,
                                               epsabs=0, epsrel=1e-12)[0]
    else:
        t, w = np.polynomial.legendre.leggauss(order)
        lo, width = edges[:-1, None], np.diff(edges)[:, None]
        total = np.sum(remainder(lo + 0.5 * width * (t + 1)) * 0.5 * width * w)
    closed = asymptote_integral(0.0, b_coef, 0.0, [kx], half_width, [b])[0, 0]
    return total / np.pi + closed


# -- closed forms -------------------------------------------------------------------------------

@pytest.mark.parametrize("n_strips", [1, 3, 8])
def test_spring_bed_flexibility_is_exact(n_strips):
    """On a spring bed ``G = 1/k`` the strip flexibility is exactly ``I / (k Delta)``."""
    iface = StripInterface(ConstantComplianceGround(K_GROUND), n_strips=n_strips, width=3.2)
    kx = np.array([0.0, 0.3, 4.0, 60.0])[:, None]
    omega = np.array([-300.0, 0.7, 2 * np.pi * 250])[None, :]
    omega = np.where(kx == 0, omega, omega)
    hg = iface.strip_flexibility(kx, omega)
    expected = np.eye(n_strips) / (K_GROUND * iface.strip_width)
    # only the closed-form part is non-zero (the remainder vanishes identically): round-off
    np.testing.assert_allclose(hg, np.broadcast_to(expected, hg.shape), rtol=1e-13,
                               atol=1e-15 * expected.max())


def test_spring_bed_receiver_transfer_is_exact():
    """Inside strip i the spring bed moves by 1/(k Delta), outside not at all, half at an edge."""
    iface = StripInterface(ConstantComplianceGround(K_GROUND), n_strips=4, width=3.2)
    # strips span [-1.6,-0.8], [-0.8,0], [0,0.8], [0.8,1.6]
    y = np.array([-1.5, -0.8, 0.1, 2.0, 16.0])
    transfer = iface.receiver_transfer(3.0, 2 * np.pi * 20, y)
    unit = 1.0 / (K_GROUND * iface.strip_width)
    expected = unit * np.array([[1, 0, 0, 0], [0.5, 0.5, 0, 0], [0, 0, 1, 0], [0, 0, 0, 0],
                                [0, 0, 0, 0]])
    np.testing.assert_allclose(transfer, expected, rtol=1e-13, atol=1e-14 * unit)


def test_k0_integral_closed_form():
    """``int_0^inf sin(ct)/(t sqrt(q^2+t^2)) dt = int_0^c K0(q s) ds`` (A&S 11.1.8 form)."""
    from railvib.interface.quadrature import _k0_integral
    for q, c in [(0.3, 0.7), (2.0, 1.9), (0.05, 40.0), (5.0, -0.3)]:
        integrand = (lambda t: 1.0 / (t * np.sqrt(q * q + t * t)))
        numeric = (integrate.quad(lambda t: np.sin(c * t) * integrand(t), 0, 1.0, limit=200)[0]
                   + integrate.quad(integrand, 1.0, np.inf, weight="sin", wvar=c)[0])
        x = q * abs(c)
        struve = np.sign(c) * np.pi * x / 2 * (special.k0(x) * special.modstruve(-1, x)
                                              + special.k1(x) * special.modstruve(0, x)) / q
        # QUADPACK reaches ~1e-10 on the Fourier tail; the Struve form is exact to round-off
        assert _k0_integral(c, q) == pytest.approx(numeric, rel=1e-8)
        assert _k0_integral(c, q) == pytest.approx(struve, rel=1e-10)


def test_cubic_tail_closed_form():
    """``int_0^inf sin(ct)/(t (q^2+t^2)^(3/2)) dt = I(qc)/q^3 - c K0(qc)/q^2`` vs QUADPACK."""
    from railvib.interface.quadrature import _k0_integral_q3
    for q, c in [(0.3, 0.7), (2.0, 1.9), (0.5, 12.0), (5.0, -0.3)]:
        integrand = (lambda t: 1.0 / (t * (q * q + t * t) ** 1.5))
        numeric = (integrate.quad(lambda t: np.sin(c * t) * integrand(t), 0, 1.0, limit=200)[0]
                   + integrate.quad(integrand, 1.0, np.inf, weight="sin", wvar=c)[0])
        # QUADPACK's Fourier tail reaches ~1e-10 here
        assert _k0_integral_q3(c, q) == pytest.approx(numeric, rel=1e-8)


def test_asymptote_integral_against_quadrature():
    """The closed-form strip integral of ``B / sqrt(kx^2 + ky^2 + kappa^2)`` vs QUADPACK."""
    a, kx, kappa = 0.2, 0.8, 1.5
    for b in (0.0, 0.2, 0.4, 3.0):
        value = asymptote_integral(0.0, 1.0, kappa, [kx], a, [b])[0, 0]
        # plain QUADPACK on [0, 400]; beyond, 1/sqrt(q^2+t^2) = 1/t to O(q^2/t^3), and
        # int_K^inf sin(ct)/t^2 dt = sin(cK)/K - c Ci(cK) exactly
        end = 400.0
        numeric = sum(integrate.quad(
            lambda t: np.sinc(t * a / np.pi) * np.cos(t * b) / np.hypot(np.hypot(kx, kappa), t),
            lo, lo + 0.5, epsabs=1e-14, epsrel=1e-12)[0] for lo in np.arange(0.0, end, 0.5))
        for c in (a + b, a - b):
            if c != 0:
                numeric += np.sign(c) * (np.sin(abs(c) * end) / end
                                         - abs(c) * special.sici(abs(c) * end)[1]) / (2 * a)
        assert value == pytest.approx(numeric / np.pi, rel=1e-8)


# -- identities ---------------------------------------------------------------------------------

def test_equal_strips_make_one_wide_strip_integrand():
    """Ns strips with traction 1/(2b) each reproduce one strip of width 2b, at integrand level:
    ``(1/Ns) sum_i sinc(ky Delta/2) cos(ky (y - y_i)) = sinc(ky b) cos(ky y)``."""
    width, ky, y = 3.2, np.linspace(0.0, 80.0, 2001), np.array([0.0, 0.35, 1.6, 8.0])
    wide = StripInterface(ConstantComplianceGround(), n_strips=1, width=width)
    for ns in (2, 5, 8):
        iface = StripInterface(ConstantComplianceGround(), n_strips=ns, width=width)
        parts = strip_weights(ky, iface.strip_width / 2, (y[:, None] - iface.strip_centres).ravel())
        summed = parts.reshape(ky.size, y.size, ns).sum(axis=-1) / ns
        whole = strip_weights(ky, wide.strip_width / 2, y)
        np.testing.assert_allclose(summed, whole, rtol=0, atol=1e-13)


def test_equal_strips_make_one_wide_strip_layered():
    """The same identity through the full quadrature on the soft layered ground."""
    soil = soft_ground()
    kx, omega = np.array([0.0, 0.8, 6.0]), 2 * np.pi * 30
    y = np.array([0.0, 1.0, 8.0])
    fine = QuadratureSettings().refined(2.0)
    split = StripInterface(soil, 8, 3.2, quadrature=fine).receiver_transfer(kx, omega, y)
    whole = StripInterface(soil, 1, 3.2, quadrature=fine).receiver_transfer(kx, omega, y)
    # two quadratures on different grids of the same integrals: their accuracy, ~1e-6 of the
    # largest value at each kx (far receivers at large kx are evanescent, ~1e-7 of it)
    scale = np.abs(whole).max(axis=(-2, -1), keepdims=True)[..., 0]
    assert np.all(np.abs(split.sum(axis=-1) / 8 - whole[..., 0]) <= 1e-5 * scale)


# -- symmetry ---------------------------------------------------------------------------------

def test_toeplitz_is_complex_symmetric():
    column = np.array([1 + 2j, 3 - 1j, 0.5 + 0.25j])
    np.testing.assert_array_equal(toeplitz_symmetric(column), linalg.toeplitz(column, column))
    assert not np.allclose(toeplitz_symmetric(column), linalg.toeplitz(column))


def test_complex_symmetric_not_hermitian_on_layered_ground():
    hg = StripInterface(soft_ground(), n_strips=8, width=3.2).strip_flexibility(
        np.array([0.2, 3.0]), 2 * np.pi * 20)
    np.testing.assert_array_equal(hg, np.swapaxes(hg, -1, -2))
    hermitian_gap = np.abs(hg - np.conj(np.swapaxes(hg, -1, -2))).max()
    assert hermitian_gap > 0.1 * np.abs(hg).max()


def test_collocation_of_wide_strips_is_not_passive():
    """A known limit of the paper's collocation (compatibility on the centre line only): the
    quadratic form ``F^H Im(Hg) F`` is the power only for the strip-averaged displacement. For a
    strip much wider than the Rayleigh wavelength on a lightly damped ground it is not passive;
    with Ns = 8 strips on the same ground and frequency it is."""
    soil = soft_ground(0.01)
    omega = 2 * np.pi * 123.0  # Rayleigh wavelength ~0.9 m, one strip of 3.2 m
    wide = StripInterface(soil, n_strips=1, width=3.2).strip_flexibility(2.5, omega)
    assert -wide[0, 0].imag < 0
    narrow = StripInterface(soil, n_strips=8, width=3.2).strip_flexibility(2.5, omega)
    dissipative = (narrow - narrow.conj().T) / 2j
    assert np.linalg.eigvalsh(dissipative).max() <= 1e-5 * np.abs(narrow).max()


# -- convergence and independent reference ------------------------------------------------------

CASES = [(5.0, 0.1), (30.0, 1.2), (30.0, 0.25), (120.0, 5.5), (250.0, 13.0)]


@pytest.mark.parametrize("frequency_hz,kx", CASES)
def test_against_independent_quadrature(frequency_hz, kx):
    """Our panel quadrature vs a plain composite rule on uniform pieces (no pole refinement,
    no regularised tail), itself converged (order 24 vs 12 agree to better than 1e-7)."""
    soil = soft_ground()
    iface = StripInterface(soil, n_strips=8, width=3.2)
    columns = iface.flexibility_columns(kx, 2 * np.pi * frequency_hz)
    for m in (0, 3, 7):
        args = (soil, kx, 2 * np.pi * frequency_hz, iface.strip_width / 2, m * iface.strip_width)
        reference = reference_line_flexibility(*args)
        assert abs(reference - reference_line_flexibility(*args, order=12)) < 1e-7 * abs(
            columns[0])
        # ours is set for ~1e-5 relative to the largest entry (the reference's truncation at
        # ky = 200 is ~1e-7)
        assert abs(columns[m] - reference) <= 2e-5 * abs(columns[0])


@pytest.mark.slow
@pytest.mark.parametrize("frequency_hz,kx", CASES[:3])
def test_against_quadpack(frequency_hz, kx):
    """The same with adaptive QUADPACK on every piece (minutes: one soil call per point)."""
    soil = soft_ground()
    iface = StripInterface(soil, n_strips=8, width=3.2)
    columns = iface.flexibility_columns(kx, 2 * np.pi * frequency_hz)
    for m in (0, 7):
        reference = reference_line_flexibility(soil, kx, 2 * np.pi * frequency_hz,
                                               iface.strip_width / 2, m * iface.strip_width,
                                               quadpack=True)
        assert abs(columns[m] - reference) <= 2e-5 * abs(columns[0])


@pytest.mark.parametrize("loss_factor", [0.1, 0.01])
def test_converges_with_the_ky_grid(loss_factor):
    """Refining every resolution parameter by 2 and 4 changes Hg by less than 1e-4 relative,
    also for a lightly damped ground with sharp Rayleigh poles, and the changes shrink."""
    soil = soft_ground(loss_factor)
    kx = np.array([0.0, 0.05, 0.5, 2.0, 4.5, 9.0, 14.0, 30.0])[:, None]
    omega = 2 * np.pi * np.array([1.0, 12.0, 60.0, 250.0])[None, :]
    base = QuadratureSettings()
    values = [StripInterface(soil, 8, 3.2, quadrature=base.refined(f)).flexibility_columns(
        kx, omega) for f in (1.0, 2.0, 4.0)]
    scale = np.abs(values[2][..., 0])[..., None]
    change_1 = (np.abs(values[0] - values[2]) / scale).max()
    change_2 = (np.abs(values[1] - values[2]) / scale).max()
    assert change_1 < 1e-4  # the default grid's accuracy: 0.001 dB
    assert change_2 < change_1


def test_receiver_transfer_far_field_converges():
    soil = soft_ground()
    y = np.array([8.0, 16.0, 32.0])
    kx, omega = np.array([0.0, 0.3, 2.0]), 2 * np.pi * 40
    values = [StripInterface(soil, 8, 3.2, quadrature=QuadratureSettings().refined(f))
              .receiver_transfer(kx, omega, y) for f in (1.0, 4.0)]
    scale = np.abs(values[1]).max(axis=-1, keepdims=True)
    # relative to each receiver's own (far-field, small) value: 2e-4 is 0.002 dB; the
    # oscillatory ky tail truncation dominates at 32 m
    assert (np.abs(values[0] - values[1]) / scale).max() < 2e-4


# -- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs,match", [
    ({"n_strips": 0}, "n_strips"), ({"n_strips": 2.5}, "n_strips"), ({"n_strips": True},
                                                                    "n_strips"),
    ({"width": 0.0}, "width"), ({"width": -3.2}, "width"), ({"width": np.nan}, "width"),
])
def test_invalid_parameters(kwargs, match):
    params = {"n_strips": 8, "width": 3.2, **kwargs}
    with pytest.raises(ValueError, match=match):
        StripInterface(ConstantComplianceGround(), **params)


def test_invalid_soil_and_inputs():
    with pytest.raises(ValueError, match="soil"):
        StripInterface("soft", 8, 3.2)
    iface = StripInterface(HomogeneousHalfSpace(cp=240.0, cs=120.0, density=1800.0,
                                                loss_factor=0.1), 2, 3.2)
    with pytest.raises(ValueError, match="kx = omega = 0"):
        iface.strip_flexibility(np.array([0.0, 1.0]), 0.0)
    with pytest.raises(ValueError, match="broadcast"):
        iface.strip_flexibility(np.zeros(3) + 1, np.ones(2))
    with pytest.raises(ValueError, match="y must be"):
        iface.receiver_transfer(1.0, 1.0, np.ones((2, 2)))


def test_kr_spline_agrees_with_exact_soil_calls():
    """The 1-D kr spline of G (used for large batches) vs calling the soil at every pair."""
    soil = soft_ground()
    kx = np.linspace(0.0, 40.0, 41)
    for frequency_hz in (0.3, 20.0, 250.0):
        omega = 2 * np.pi * frequency_hz
        exact = StripInterface(soil, 8, 3.2, interpolate_kr=False).flexibility_columns(kx, omega)
        spline = StripInterface(soil, 8, 3.2, interpolate_kr=True).flexibility_columns(kx, omega)
        # cubic spline on 16 points per pole half width: measured ~1e-7
        assert relative_to_diagonal(spline, exact) < 1e-6


def relative_to_diagonal(values, reference):
    return (np.abs(values - reference) / np.abs(reference[..., :1])).max()


# -- the Filon rule of the ky quadrature ----------------------------------------------------


def test_line_weights_integrate_the_oscillation_exactly():
    """A smooth R against sinc(ky a) cos(ky b) for distances up to 32 m: the Filon panels
    (wide against the period 2 pi / b) give the integral of an independent adaptive rule to
    1e-9 of the b = 0 value (measured 7e-11: the 8-node interpolant of R / ky on panels
    25 % wide; 40 panels instead of 16 give 1e-12)."""
    from scipy import integrate

    from railvib.interface.quadrature import QuadratureSettings, gauss_panels, line_weights

    def remainder(ky):
        return 1.0 / (1.0 + ky**2) ** 2 + 0.3 * np.exp(-0.2 * ky)

    a, end = 0.2, 40.0
    separations = np.array([0.0, 0.3, 2.8, 8.0, 16.0, 32.0])
    edges = np.concatenate([np.linspace(0.0, 1.0, 9), np.geomspace(1.25, end, 16)])
    grid = gauss_panels(edges, 8)._replace(oscillatory_from=1.0)
    weights = line_weights(grid, a, separations)
    got = remainder(grid.nodes) @ weights
    for value, b in zip(got, separations):
        pieces = np.linspace(0.0, end, 2001)
        expected = sum(integrate.quad(lambda k: remainder(k) * np.sinc(k * a / np.pi)
                                      * np.cos(k * b), lo, hi, epsabs=0, epsrel=1e-13)[0]
                       for lo, hi in zip(pieces[:-1], pieces[1:])) / np.pi
        assert abs(value - expected) <= 1e-9 * abs(got[0])
    # the same panels without the Filon rule cannot integrate the far distances
    gauss = remainder(grid.nodes) @ line_weights(grid._replace(oscillatory_from=np.inf), a,
                                                 separations)
    assert abs(gauss[-1] - got[-1]) > 1e-3 * abs(got[0])
    assert QuadratureSettings().filon


@pytest.mark.parametrize("frequency_hz", [12.0, 100.0, 250.0])
def test_the_filon_rule_matches_a_finer_gauss_rule_with_fewer_nodes(frequency_hz):
    """Receivers at 8, 16 and 32 m: the default (Filon) grid within 1e-4 of each receiver's
    largest value of the Gauss rule refined 4 times (measured 5e-10, 5e-6, 8e-5), with at
    least three times fewer nodes than the default Gauss rule."""
    soil = soft_ground()
    y = np.array([8.0, 16.0, 32.0])
    kx, omega = np.array([0.0, 0.05, 0.3, 1.0, 2.0, 5.0]), 2 * np.pi * frequency_hz
    filon = StripInterface(soil, 8, 3.2)
    gauss = StripInterface(soil, 8, 3.2, quadrature=QuadratureSettings(filon=False))
    reference = StripInterface(soil, 8, 3.2,
                               quadrature=QuadratureSettings(filon=False).refined(4.0))
    expected = reference.receiver_transfer(kx, omega, y)
    scale = np.abs(expected).max(axis=(0, 2), keepdims=True)
    assert (np.abs(filon.receiver_transfer(kx, omega, y) - expected) / scale).max() < 1e-4
    nodes = [i.quadrature_grid(omega, max_separation=33.6)[0].nodes.size
             for i in (filon, gauss)]
    assert 3 * nodes[0] <= nodes[1]
