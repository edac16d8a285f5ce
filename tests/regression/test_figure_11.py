"""Figure 11 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_11_matches_baseline(resolution):
    # Closed-form ratios: 1e-10 relative is far above rounding, far below a change of the
    # coherence model; the phase is exactly 0 (in-phase nominal input), hence an absolute 1e-12.
    compare_with_baseline(11, resolution, atol={"phase_rad": 1e-12}, rtol=1e-10)
