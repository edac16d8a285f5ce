"""Figure 9 against its committed baselines (CI resolution; full resolution in the slow suite)."""

import pytest

from .conftest import compare_with_baseline


@pytest.mark.figure
def test_figure_09_matches_baseline(resolution):
    # 0.01 dB and 1e-4 rad, as for Figure 7: far above rounding differences between BLAS
    # builds and the table interpolation's reproducibility (deterministic), far below any
    # change of physics or quadrature; the wheel curves are closed-form matrix solves.
    atol = {name: 0.01 for name in ("track_symmetric_db", "track_single_db", "wheel_10dof_db",
                                    "wheel_unsprung_db", "wheel_14dof_jw927_db",
                                    "wheel_14dof_jw600_db")}
    atol.update({name.replace("_db", "_phase_rad"): 1e-4 for name in list(atol)})
    atol["frequency_hz"] = 1e-12
    compare_with_baseline(9, resolution, atol=atol)
