"""The paper's statements about the pass-by (Figures 13-15 and 17), each quoted.

These need the full band range at a resolution that resolves the train's geometry filter
(docs/theory/passby.rst), so they are slow (minutes; seconds with a warm disk cache): run
with ``pytest -m slow tests/paper``. The exact identities behind them (3 dB on the centreline, correlated + anticorrelated = 2 x uncorrelated, ...) are fast
unit and property tests (tests/unit/test_passby_*.py, tests/properties/).
Statements our model does not reproduce are ``xfail(strict=True)`` with our numbers.
"""

from __future__ import annotations

import numpy as np
import pytest

from railvib.figures import common

pytestmark = pytest.mark.slow

# The figures' full resolution: the pass-bys are those of the gallery's figures, so after
# `railvib figures` (or the slow full-resolution regressions) they come from the disk cache.
RESOLUTION = "full"


def _result(ground, **case):
    return common.passby_for(ground, RESOLUTION, **case)


def _band(result, low, high):
    return (result.band_centres_hz > low / 1.06) & (result.band_centres_hz < high * 1.06)


def test_dynamic_part_dominates_above_4_hz():
    """"it can be seen that the dynamic component dominates the response at frequencies above
    4 Hz." -- "dominates": the dynamic part carries more than half of the band's mean square
    (total - dynamic < 3.01 dB) in every band above 4 Hz, and more than 90 % from 8 Hz up."""
    for ground in ("soft", "stiff"):
        r = _result(ground)
        excess = r.level_total_db - r.level_dynamic_db
        assert np.all(excess[r.band_centres_hz > 4.5] < 10 * np.log10(2.0))
        assert np.all(excess[r.band_centres_hz > 7.5] < 10 * np.log10(1 / 0.9))


def test_quasi_static_matters_below_4_hz():
    """"Below 4 Hz, where the quasi-static response is significant" -- the quasi-static part
    is within 3 dB of the total in some band below 4 Hz at both distances."""
    for ground in ("soft", "stiff"):
        r = _result(ground)
        low = r.band_centres_hz < 4.0
        assert np.all(np.max(r.level_quasi_static_db[low] - r.level_total_db[low], axis=0) > -3)


def test_soft_above_stiff_from_6_hz_up_to_about_20_db_at_16_hz():
    """"Above 6 Hz the soft ground shows higher vibration levels (up to 20 dB at 16 Hz, close
    to the cut-on frequency of the soft ground, see Figure 7)." -- the soft ground is higher in
    the bands 8-31.5 Hz at both distances, and its largest excess in 6.3-40 Hz is 10-30 dB."""
    soft, stiff = _result("soft"), _result("stiff")
    difference = soft.level_total_db - stiff.level_total_db
    assert np.all(difference[_band(soft, 8.0, 31.5)] > 0)
    largest = difference[_band(soft, 6.3, 40.0)].max(axis=0)
    assert np.all((largest > 10.0) & (largest < 30.0))


def test_one_strip_underestimates_the_ground_vibration():
    """"for the soft ground, using a uniform track/ground loading distribution underestimates
    the predicted vibration level compared with the nominal case by up to about 3 dB at 40 Hz
    for a distance of 8 m" -- the largest underestimation at 8 m on the soft ground in
    20-80 Hz is 1.5-6 dB."""
    nominal, one = _result("soft"), _result("soft", n_strips=1)
    difference = one.level_total_db[:, 0] - nominal.level_total_db[:, 0]
    worst = -difference[_band(nominal, 20.0, 80.0)].min()
    assert 1.5 < worst < 6.0


def test_unsprung_only_differs_below_10_hz_by_up_to_about_8_db():
    """"the differences between the two models occur mainly in the frequency range below 10 Hz
    [...] For both cases Figure 15 show differences of up to around 8 dB." -- below 10 Hz the
    largest difference of the total level is 3-12 dB; above 20 Hz below 1 dB."""
    nominal, unsprung = _result("soft"), _result("soft", vehicle="unsprung")
    difference = unsprung.level_total_db - nominal.level_total_db
    low = nominal.band_centres_hz < 10.0
    assert 3.0 < np.abs(difference[low]).max() < 12.0
    assert np.all(np.abs(difference[nominal.band_centres_hz > 20.0]) < 1.0)


def _uncorrelated_difference(ground, roll_inertia=927.0):
    nominal = _result(ground)
    uncorrelated = _result(ground, track="two-rail", vehicle="14-dof", correlation="none",
                           roll_inertia=roll_inertia)
    return nominal, uncorrelated.level_total_db - nominal.level_total_db


def test_uncorrelated_3_db_below_in_the_low_dynamic_range():
    """"For the cases where uncorrelated excitation is assumed on the two rails, above 4 Hz
    [...] the response predicted in one-third octave bands is a constant value of 3 dB lower
    than the case of the symmetric (fully correlated) loading." -- within 0.5 dB of -3 dB in
    6.3-12.5 Hz for both J_w, grounds and distances (where the rotational modes are not yet
    excited, so the exact centreline argument applies nearly everywhere)."""
    for ground in ("soft", "stiff"):
        for roll_inertia in (927.0, 600.0):
            nominal, difference = _uncorrelated_difference(ground, roll_inertia)
            np.testing.assert_allclose(difference[_band(nominal, 6.3, 12.5)], -3.0, atol=0.5)


@pytest.mark.xfail(strict=True, reason=(
    "ours stays near -3 dB only up to 16 Hz on the soft ground (-0.8/-0.2 dB at 20 Hz at "
    "8/16 m, +0.8 to +2.8 dB from 25 to 63 Hz) and up to 31.5 Hz on the stiff ground "
    "(-0.3/-0.2 dB at 40 Hz) for J_w = 927: the sleeper and wheelset roll responses raise "
    "the antisymmetric part above ~20-40 Hz"))
def test_uncorrelated_about_3_db_below_up_to_63_hz():
    """"above 4 Hz and up to 63 Hz for the model with J_w = 927 kg m^2 [...] a constant value
    of 3 dB lower" -- within 1 dB of -3 dB in 5-50 Hz."""
    for ground in ("soft", "stiff"):
        nominal, difference = _uncorrelated_difference(ground)
        np.testing.assert_allclose(difference[_band(nominal, 5.0, 50.0)], -3.0, atol=1.0)


def test_non_symmetric_loading_increases_the_response_around_100_hz():
    """"At high frequency the response increases notably for all the non-symmetric loading
    cases." -- the uncorrelated J_w = 927 case exceeds the nominal one by more than 1 dB
    somewhere in 80-160 Hz on both grounds."""
    for ground in ("soft", "stiff"):
        nominal, difference = _uncorrelated_difference(ground)
        assert difference[_band(nominal, 80.0, 160.0)].max() > 1.0


def _partial_difference(ground):
    nominal = _result(ground)
    partial = _result(ground, track="two-rail", vehicle="14-dof", correlation="partial",
                      roll_inertia=927.0)
    return nominal, partial.level_total_db - nominal.level_total_db


def test_partially_correlated_close_to_full_below_20_hz():
    """"For the cases with correlated but not symmetric unevenness the predictions show that
    the response has similar levels with the fully correlated case for frequencies below
    20 Hz" -- within 1 dB in 1-16 Hz."""
    for ground in ("soft", "stiff"):
        nominal, difference = _partial_difference(ground)
        assert np.all(np.abs(difference[_band(nominal, 1.0, 16.0)]) < 1.0)


@pytest.mark.xfail(strict=True, reason=(
    "on the stiff ground ours falls to -1.8/-1.9 dB at 25-31.5 Hz as stated, but on the soft "
    "ground it rises instead (+0.8 to +2.8 dB from 25 to 63 Hz), the roll responses again; "
    "above ~28 Hz the substitute input is incoherent, so partial = uncorrelated there"))
def test_partially_correlated_tends_to_minus_3_db_above_20_hz():
    """"Above 20 Hz the vibration levels decrease and tend to the -3 dB value of the
    uncorrelated case." -- 1-4.5 dB below the nominal model in 25-40 Hz."""
    for ground in ("soft", "stiff"):
        nominal, difference = _partial_difference(ground)
        band = difference[_band(nominal, 25.0, 40.0)]
        assert np.all((band < -1.0) & (band > -4.5))
