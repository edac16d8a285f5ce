"""Hypothesis properties of the pass-by energy bookkeeping (Eq. 27, corrected)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from railvib.passby import dynamic_energy_density

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def _case(seed, nw=5, ny=3):
    rng = np.random.default_rng(seed)
    s_plus = rng.normal(size=(nw, ny, 2)) + 1j * rng.normal(size=(nw, ny, 2))
    s_minus = rng.normal(size=(nw, ny, 2)) + 1j * rng.normal(size=(nw, ny, 2))
    auto_l, auto_r = rng.uniform(0.1, 3.0, size=(2, nw))
    weights = rng.uniform(0.01, 1.0, size=nw)
    return rng, s_plus, s_minus, auto_l, auto_r, weights


def _pin(auto_l, auto_r, cross):
    pin = np.zeros(auto_l.shape + (2, 2), dtype=complex)
    pin[:, 0, 0], pin[:, 1, 1] = auto_l, auto_r
    pin[:, 0, 1], pin[:, 1, 0] = cross, np.conj(cross)
    return pin


@given(seeds)
def test_correlated_plus_anticorrelated_is_twice_uncorrelated(seed):
    """Issue 5: correlated + anticorrelated = 2 x uncorrelated at any receiver."""
    _, sp, sm, auto, _, w = _case(seed)
    energy = lambda cross: dynamic_energy_density(sp, sm, _pin(auto, auto, cross), w, 50.0)
    np.testing.assert_allclose(energy(auto + 0j) + energy(-auto + 0j), 2 * energy(0j * auto),
                               rtol=1e-12)


@given(seeds)
def test_fully_correlated_is_at_most_3_db_above_uncorrelated(seed):
    """|S_L + S_R|^2 <= 2 (|S_L|^2 + |S_R|^2): off the centreline full is at most +3 dB."""
    _, sp, sm, auto, _, w = _case(seed)
    full = dynamic_energy_density(sp, sm, _pin(auto, auto, auto + 0j), w, 50.0)
    none = dynamic_energy_density(sp, sm, _pin(auto, auto, 0j * auto), w, 50.0)
    assert np.all(full <= 2 * none * (1 + 1e-12))


@given(seeds, st.floats(min_value=0.0, max_value=1.0))
def test_linear_in_a_real_coherence_weighted_cross_spectrum(seed, gamma):
    """E|W|^2 is affine in gamma for P_LR = gamma sqrt(P_LL P_RR): interpolates the ends."""
    _, sp, sm, auto_l, auto_r, w = _case(seed)
    cross = np.sqrt(auto_l * auto_r) + 0j
    energy = lambda g: dynamic_energy_density(sp, sm, _pin(auto_l, auto_r, g * cross), w, 50.0)
    np.testing.assert_allclose(energy(gamma), (1 - gamma) * energy(0.0) + gamma * energy(1.0),
                               rtol=1e-10, atol=1e-14)


@given(seeds, st.floats(min_value=-np.pi, max_value=np.pi))
def test_negative_frequency_term_takes_the_conjugate_cross_spectrum(seed, phase):
    """For a real system ``S(f; -w) = conj(S(-f; w))``; at ``f = 0`` that is
    ``conj(S(0; w))`` and the two terms of Eq. 27 must contribute equally (the spectrum of a
    real signal is even in f). That holds with conj(Pin) in the -w term and fails with the
    printed Pin for a complex cross-spectrum."""
    _, sp, _, auto, _, w = _case(seed)
    pin = _pin(auto, auto, 0.7 * auto * np.exp(1j * phase))
    both = dynamic_energy_density(sp, np.conj(sp), pin, w, 50.0)
    plus_only = dynamic_energy_density(sp, 0 * sp, pin, w, 50.0)
    np.testing.assert_allclose(both, 2 * plus_only, rtol=1e-12)


@given(seeds, st.integers(min_value=1, max_value=8), st.floats(min_value=10.0, max_value=120.0),
       st.floats(min_value=0.5, max_value=200.0))
def test_wheelsets_delayed_copies_give_the_train_geometry_filter(seed, n_axles, speed, f_hz):
    """If every wheelset carried the same force, delayed by the time the train takes to bring
    it to the leading one's position (``P_l(w) = P(w) exp(i w a_l / v)``), the fixed-point
    spectrum is the single wheelset's times ``A(f) = sum_l exp(i 2 pi f a_l / v)``: the axle
    phase ``exp(-i xi a_l)`` with ``xi = (w - 2 pi f) / v`` and the force delay combine to a
    factor of the *receiving* frequency only. This is the train's geometry filter behind the
    band-to-band swings of pass-by spectra (wheelbase notches at ``v (2 n + 1) / (2 a)``)."""
    from railvib.passby import unit_unevenness_spectra

    rng = np.random.default_rng(seed)
    nw, ny, nr = 6, 2, 2
    omega = rng.uniform(1.0, 2000.0, nw)
    xi = (omega - 2 * np.pi * f_hz) / speed
    axles = -np.sort(rng.uniform(0.0, 100.0, n_axles))
    transfer = rng.normal(size=(nw, ny, nr)) + 1j * rng.normal(size=(nw, ny, nr))
    single = rng.normal(size=(nw, 1, 1, nr)) + 1j * rng.normal(size=(nw, 1, 1, nr))
    delayed = single * np.exp(1j * omega[:, None] * axles[None, :] / speed)[:, None, :, None]
    train = unit_unevenness_spectra(transfer, xi, axles, delayed, speed)
    one = unit_unevenness_spectra(transfer, xi, np.zeros(1), single, speed)
    geometry = np.sum(np.exp(1j * 2 * np.pi * f_hz * axles / speed))
    np.testing.assert_allclose(train, geometry * one, rtol=1e-9,
                               atol=1e-12 * np.abs(one).max() * n_axles)
