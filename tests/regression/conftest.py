"""Figure regressions: recompute a figure at its reduced CI resolution, compare to a baseline.

The baselines in ``baselines/`` were produced by railvib itself after the figure was checked
against the paper's description (see the gallery in the docs); they guard against unintended
changes, while the physics is proven by the unit, property and paper-statement tests.
Regenerate one on purpose with ``RAILVIB_UPDATE_BASELINES=1 pytest tests/regression -k N``.

Every figure is compared at the CI resolution (fast suite) and, marked ``slow``, at full
resolution against ``figure_NN_full.npz``: the data behind the docs' gallery and the
statement checks of ``tests/paper/test_figure_statements_on_baselines.py``
(``pytest -m slow tests/regression``; the disk cache makes a rerun cheap).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from railvib.figures import FIGURES, FigureData

BASELINES = Path(__file__).parent / "baselines"


@pytest.fixture(params=["ci", pytest.param("full", marks=pytest.mark.slow)])
def resolution(request) -> str:
    """The figure resolution a regression runs at (``full`` only in the slow suite)."""
    return request.param


def baseline_path(number: int, resolution: str) -> Path:
    return BASELINES / f"figure_{number:02d}_{resolution}.npz"


def compare_with_baseline(number: int, resolution: str = "ci", *,
                          atol: dict[str, float | None],
                          rtol: float = 0.0) -> None:
    data = FIGURES[number].compute(resolution)
    path = baseline_path(number, resolution)
    if os.environ.get("RAILVIB_UPDATE_BASELINES"):
        data.save(path)
        pytest.skip(f"baseline {path.name} rewritten")
    baseline = FigureData.load(path)
    assert set(baseline.arrays) == set(data.arrays)
    for name, expected in baseline.arrays.items():
        if name in atol and atol[name] is None:      # compared by a test of its own
            continue
        np.testing.assert_allclose(data.arrays[name], expected, rtol=rtol,
                                   atol=atol.get(name, 0.0), err_msg=f"figure {number}: {name}")
