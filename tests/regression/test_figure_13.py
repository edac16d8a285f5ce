"""Figure 13 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import numpy as np
import pytest

from railvib.figures import FIGURES, FigureData

from .conftest import baseline_path, compare_with_baseline


@pytest.mark.figure
def test_figure_13_matches_baseline(resolution):
    # 0.05 dB: the chain is deterministic to ~1e-8 relative on one machine; the table's
    # spline interpolation and BLAS differences between builds stay well below this, while a
    # change of physics, quadrature or grids moves band levels by more. The quasi-static part
    # is compared separately below (where it matters).
    compare_with_baseline(13, resolution,
                          atol={"level_total_db": 0.05, "level_dynamic_db": 0.05,
                                "level_quasi_static_db": None, "band_centre_hz": 1e-9,
                                "receiver_y_m": 0})


@pytest.mark.figure
def test_figure_13_quasi_static_part_where_it_contributes(resolution):
    """The quasi-static part falls like exp(-2 pi f y / v) with frequency: 60 dB and more below
    the total it is quadrature noise of a negligible quantity, so it is compared only within
    40 dB of the total level."""
    data = FIGURES[13].compute(resolution)
    baseline = FigureData.load(baseline_path(13, resolution))
    expected = baseline.arrays["level_quasi_static_db"]
    relevant = baseline.arrays["level_total_db"] - expected < 40.0
    assert relevant.sum() >= 8
    np.testing.assert_allclose(data.arrays["level_quasi_static_db"][relevant],
                               expected[relevant], atol=0.05)
