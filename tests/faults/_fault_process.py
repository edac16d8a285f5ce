"""A railvib process for the fault-injection tests (run as a script by them).

It registers the cheap spring-bed ground of :mod:`railvib.testing` (a strip table of a few
thousand nodes, built in well under a second) and then runs one of::

    python _fault_process.py cli ARGS...            # the railvib command line
    python _fault_process.py passby SCENARIO [SYNC] # a pass-by; band levels on stdout (JSON)
    python _fault_process.py entry FOLDER [SYNC]    # one slow generic cache entry
    python _fault_process.py hold FOLDER            # hold an entry's lock, with a forked child
    python _fault_process.py count FOLDER N         # N increments of a counter under a lock

``SYNC`` is a folder through which the test starts several processes at the same moment:
each creates ``ready-<pid>`` there and waits for a file ``go``. Log records go to stderr at
INFO, so the test can count what each process computed.
"""

from __future__ import annotations

import json
import logging
import os
import sys
import time
from pathlib import Path

#: Registry name of the test ground.
SOIL = "faults-spring-bed"

#: The scenario changes of the cheap pass-by (merged into railvib's default scenario).
SCENARIO = {"ground": {"model": SOIL, "k_ground": 5.0e7},
            "interface": {"model": "strips", "n_strips": 2, "width": 3.2},
            "vehicle": {"model": "10-dof", "n_vehicles": 1},
            "run": {"receivers_y_m": [0.4], "f_min_hz": 4.0, "f_max_hz": 8.0}}

#: Pass-by settings of the in-process runs (coarse: the tests check the cache, not levels).
SETTINGS = dict(nodes_per_band=2, points_per_octave=8)

#: Seconds the generic entry takes to compute (long enough for the second process to wait).
ENTRY_SECONDS = 1.5


def register_test_ground() -> None:
    from railvib.plugins import ModelEntry, get_registry
    from railvib.testing.interface_contract import ConstantComplianceGround

    registry = get_registry()
    if SOIL not in registry.names("soil"):
        registry.add(ModelEntry("soil", SOIL, lambda **params: ConstantComplianceGround(
            **params), "railvib fault tests"))


def _wait_for_go(sync: str | None) -> None:
    if sync is None:
        return
    folder = Path(sync)
    (folder / f"ready-{os.getpid()}").touch()
    deadline = time.monotonic() + 60
    while not (folder / "go").exists():
        if time.monotonic() > deadline:
            raise SystemExit("no go signal within 60 s")
        time.sleep(0.005)


#: Environment variable naming a cache kind whose computation the child makes last
#: :data:`SLOW_SECONDS` longer (so that a signal sent when the entry starts lands inside it,
#: whatever the load: the cheap pass-by's stages take milliseconds).
SLOW_KIND = "RAILVIB_FAULTS_SLOW_KIND"
SLOW_SECONDS = 5.0


def _slow_down(kind: str) -> None:
    from railvib.cache import Cache

    get_or_compute = Cache.get_or_compute

    def slowed(self, entry_kind, content, compute, **options):
        if entry_kind == kind:
            inner = compute

            def compute():
                time.sleep(SLOW_SECONDS)        # a signal interrupts the sleep at once
                return inner()
        return get_or_compute(self, entry_kind, content, compute, **options)

    Cache.get_or_compute = slowed


def main(argv: list[str]) -> int:
    mode, *rest = argv
    register_test_ground()
    if os.environ.get(SLOW_KIND):
        _slow_down(os.environ[SLOW_KIND])
    if mode == "cli":
        from railvib.cli import main as cli

        return cli(rest)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(process)d %(levelname)s %(name)s: %(message)s")
    if mode == "passby":
        import railvib

        system = railvib.build(rest[0])
        _wait_for_go(rest[1] if len(rest) > 1 else None)
        result = system.passby(**SETTINGS)
        print(json.dumps({"total": [v.hex() for v in result.level_total_db.ravel()],
                          "dynamic": [v.hex() for v in result.level_dynamic_db.ravel()]}))
        return 0
    if mode == "entry":
        import numpy as np

        from railvib.cache import Cache

        _wait_for_go(rest[1] if len(rest) > 1 else None)

        def compute():
            with open(Path(rest[0]) / "computations.log", "a") as log:
                log.write(f"{os.getpid()}\n")
            time.sleep(ENTRY_SECONDS)
            return {"value": np.arange(1000.0) ** 0.5}

        value = Cache(rest[0]).get_or_compute("probe", {"shared": True}, compute)["value"]
        print(json.dumps([v.hex() for v in value[:: 100]]))
        return 0
    if mode in ("hold", "count"):
        from railvib.cache import Cache

        store = Cache(rest[0])
        slot = store._slot("probe", "0" * 24)
        if mode == "hold":     # a run killed while computing, with a worker that outlives it
            store._lock(slot)
            worker = os.fork()
            if worker == 0:
                time.sleep(30)
                os._exit(0)
            print(json.dumps({"worker": worker}), flush=True)
            time.sleep(60)
            return 0
        counter = Path(rest[0]) / "counter"
        for _ in range(int(rest[1])):   # read, wait, write: lost updates if two hold it
            lock = store._lock(slot)
            value = int(counter.read_text() or "0") if counter.exists() else 0
            time.sleep(0.0005)
            counter.write_text(str(value + 1))
            store._release(lock, slot)
        return 0
    raise SystemExit(f"unknown mode {mode!r}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
