"""railvib.parallel: the worker processes give the serial results, in order."""

from __future__ import annotations

import os

import numpy as np
import pytest

from railvib import parallel
from railvib import passby as pb
from railvib.testing.track_contract import MembraneStrips


def test_results_come_back_in_order_from_the_workers():
    values = list(parallel.ordered_map(lambda i: (i, os.getpid()), 12, workers=2))
    assert [v[0] for v in values] == list(range(12))
    if parallel._fork_available():
        assert any(pid != os.getpid() for _, pid in values)    # really ran elsewhere


def test_one_worker_runs_in_this_process():
    values = list(parallel.ordered_map(lambda i: os.getpid(), 3, workers=1))
    assert values == [os.getpid()] * 3


def test_a_map_inside_a_worker_stays_serial():
    def outer(i):
        return [pid for pid in parallel.ordered_map(lambda j: os.getpid(), 2, workers=2)]
    for pids in parallel.ordered_map(outer, 2, workers=2):
        assert len(set(pids)) == 1


def test_an_error_in_a_worker_reaches_the_caller():
    def task(i):
        if i == 3:
            raise ValueError("piece 3 failed")
        return i
    with pytest.raises(ValueError, match="piece 3 failed"):
        list(parallel.ordered_map(task, 5, workers=2))


@pytest.mark.parametrize("value", ["0", "-2", "many"])
def test_a_bad_worker_setting_is_rejected(monkeypatch, value):
    monkeypatch.setenv("RAILVIB_WORKERS", value)
    with pytest.raises(ValueError, match="RAILVIB_WORKERS"):
        parallel.worker_count()


def test_the_worker_setting_is_read(monkeypatch):
    monkeypatch.setenv("RAILVIB_WORKERS", "3")
    assert parallel.worker_count() == 3


def test_transfer_bank_is_the_same_on_one_and_on_two_workers(monkeypatch):
    import railvib

    system = railvib.build()
    ground = MembraneStrips(wave_speed=110.0, loss_factor=0.1)
    omega, _ = pb.excitation_grid(4.0, 8.0, system.speed, 110.0, 8)
    frequencies = np.array([4.0, 5.5, 7.0])
    monkeypatch.setattr(pb, "_PARALLEL_MIN_POINTS", 0)     # parallel even for this small bank
    banks = []
    for workers in ("1", "2"):
        monkeypatch.setenv("RAILVIB_WORKERS", workers)
        banks.append(pb.transfer_bank(system.track, ground, frequencies, omega, system.speed,
                                      [0.0, 8.0]))
    np.testing.assert_array_equal(banks[0], banks[1])
