"""Figure 12 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_12_matches_baseline(resolution):
    # 0.01 dB: far above rounding differences between BLAS builds (the chain is deterministic),
    # far below any change of the coupling, the vehicle or the band integration.
    compare_with_baseline(12, resolution, atol={"force_level_db": 0.01, "band_centre_hz": 1e-9})
