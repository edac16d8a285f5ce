"""Figure 7 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_07_matches_baseline(resolution):
    # 0.01 dB and 1e-4 rad: far above rounding differences between BLAS builds (the chain is
    # deterministic to ~1e-10 relative), far below any change of physics or quadrature.
    compare_with_baseline(7, resolution, atol={"mobility_db": 0.01, "mobility_phase_rad": 1e-4,
                                   "frequency_hz": 1e-12, "distance_m": 0, "phase_rad": 0})
