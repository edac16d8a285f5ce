"""Figure 15 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_15_matches_baseline(resolution):
    # 0.05 dB: the chain is deterministic to ~1e-8 relative on one machine; the table's
    # spline interpolation and BLAS differences between builds stay well below this, while a
    # change of physics, quadrature or grids moves band levels by more.
    compare_with_baseline(15, resolution, atol={name: 0.05 for name in (
        "level_total_db", "level_dynamic_db", "level_quasi_static_db",
        "force_difference_db", "ground_difference_db")} | {"band_centre_hz": 1e-9})
