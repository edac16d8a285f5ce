"""The reduced kx rule of the pass-by rail receptances (system.PASSBY_RAIL_RULE)."""

from __future__ import annotations

import numpy as np
import pytest

import railvib
from railvib.moving import moving_receptance
from railvib.system import PASSBY_RAIL_RULE
from railvib.testing.track_contract import MembraneStrips

FINE_RULE = {"panels": 16, "nodes": 10}


def _max_error(system, ground, omega):
    axles = np.asarray(system.train.axle_positions, dtype=float)
    fine = moving_receptance(system.track, ground, omega, system.speed, axles, **FINE_RULE)
    used = moving_receptance(system.track, ground, omega, system.speed, axles,
                             **PASSBY_RAIL_RULE)
    point = np.abs(fine[:, 0, 0])[:, None, None]
    return np.max(np.abs(used - fine) / point)


def test_reduced_rule_matches_a_fine_rule_on_a_ground_with_a_cut_on():
    """1e-4 of the point receptance moves a contact force by < 1e-3 dB: the rule's budget."""
    system = railvib.build(railvib.default_scenario().updated(
        {"vehicle": {"model": "10-dof", "n_vehicles": 2}}))
    omega = 2 * np.pi * np.geomspace(1.0, 280.0, 8)
    assert _max_error(system, MembraneStrips(wave_speed=110.0, loss_factor=0.1), omega) < 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("example", ["nominal-soft", "nominal-stiff", "two-rail-partial-jw927-soft"])
def test_reduced_rule_matches_a_fine_rule_on_the_paper_grounds(example):
    """The measurement behind PASSBY_RAIL_RULE's comment (1.5e-5 on the soft ground)."""
    system = railvib.build(example)
    omega = 2 * np.pi * np.geomspace(1.0, 280.0, 12)
    system.ensure_table(omega.max(), system.speed)
    assert _max_error(system, system.ground, omega) < 1e-4
