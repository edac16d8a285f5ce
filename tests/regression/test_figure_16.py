"""Figure 16 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_16_matches_baseline(resolution):
    # 0.01 dB: far above rounding differences between BLAS builds (deterministic chain), far
    # below any change of the two-rail coupling, the 14-DOF vehicle or the coherence model.
    compare_with_baseline(16, resolution,
                          atol={"level_difference_db": 0.01, "band_centre_hz": 1e-9})
