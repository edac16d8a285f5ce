"""Figure 10 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_10_matches_baseline(resolution):
    # Closed-form spectra evaluated pointwise: 1e-10 relative is far above rounding (~1e-15)
    # and far below any change of the nominal input or of the per-Hz conversion.
    compare_with_baseline(10, resolution, atol={}, rtol=1e-10)
