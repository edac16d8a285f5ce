"""``railvib run`` interrupted during a cold run (Ctrl-C, or killed), then run again: the
rerun's band table is byte-identical to an uninterrupted run's, and the cache is left clean.

The run is stopped when the first file of an entry of the given kind appears in the cache
folder: its lock file, i.e. while that entry is being computed (in railvib before the
verified cache, which has no lock files, when the entry had been written). The child makes
that entry's computation last 5 s longer (``_fault_process.SLOW_KIND``): the cheap pass-by's
stages take milliseconds, and on a busy machine the run could otherwise end before the
signal arrives (a test race seen as "exit status 0").
"""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

import pytest
from _fault_process import SLOW_KIND
from faultkit import child_command, child_env, railvib_run

CASES = [pytest.param(signal.SIGKILL, "strip-table", id="SIGKILL-strip-table"),
         pytest.param(signal.SIGINT, "receiver-table", id="SIGINT-receiver-table"),
         pytest.param(signal.SIGINT, "strip-table", id="SIGINT-strip-table",
                      marks=pytest.mark.slow),
         pytest.param(signal.SIGKILL, "receiver-table", id="SIGKILL-receiver-table",
                      marks=pytest.mark.slow),
         pytest.param(signal.SIGKILL, "rail-receptance", id="SIGKILL-rail-receptance",
                      marks=pytest.mark.slow),
         pytest.param(signal.SIGINT, "rail-receptance", id="SIGINT-rail-receptance",
                      marks=pytest.mark.slow)]


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except FileNotFoundError:
        return []
    return [int(child) for child in text.split()]


def _interrupt(scenario_file, cache: Path, workdir: Path, sig, kind: str):
    """Start ``railvib run``, send ``sig`` when the ``kind`` entry starts; its exit status, its
    stderr and that of its workers (a file: orphaned workers keep a pipe open).

    SIGKILL hits a run with two worker processes (they must not keep the entry's lock);
    SIGINT one without: Python loses a SIGINT that arrives while it runs its at-fork handlers
    ("Exception ignored in ... _releaseLock") and the run goes on, which the cheap scenario,
    forking a pool for every short stage, would hit often.
    """
    log = workdir / "interrupted.stderr"
    with log.open("w") as stderr:
        process = subprocess.Popen(
            child_command("cli", "run", scenario_file, "-o", workdir / "interrupted"),
            env=child_env(cache, RAILVIB_WORKERS="2" if sig == signal.SIGKILL else "1",
                          **{SLOW_KIND: kind}),
            cwd=workdir, stdout=subprocess.DEVNULL,
            stderr=stderr)
        deadline = time.monotonic() + 120
        while not any(cache.glob(f"{kind}-*")):
            if process.poll() is not None or time.monotonic() > deadline:
                process.kill()
                pytest.fail(f"the run ended before a {kind} entry began")
            time.sleep(0.002)
        workers = _children(process.pid)
        process.send_signal(sig)
        status = process.wait(timeout=60)
    for worker in workers:                 # orphaned workers of the killed run: let them go
        _wait_or_kill(worker)
    return status, log.read_text()


def _wait_or_kill(pid: int, seconds: float = 10.0) -> None:
    deadline = time.monotonic() + seconds
    while Path(f"/proc/{pid}").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    if Path(f"/proc/{pid}").exists():
        subprocess.run(["kill", "-9", str(pid)], check=False)


@pytest.mark.parametrize("sig,kind", CASES)
def test_a_rerun_after_an_interruption_gives_the_same_bands(scenario_file, cli_reference,
                                                            tmp_path, sig, kind):
    cache = tmp_path / "cache"
    status, stderr = _interrupt(scenario_file, cache, tmp_path, sig, kind)
    if sig == signal.SIGINT:
        assert status == 130 and "railvib: interrupted" in stderr, stderr
        assert "Traceback" not in stderr, stderr
    else:
        assert status == -signal.SIGKILL
    rerun = railvib_run(scenario_file, cache, tmp_path, "rerun")
    assert rerun.returncode == 0, rerun.stderr
    assert rerun.bands == cli_reference.bands
    folders = [p for p in cache.iterdir() if p.is_dir()]
    assert len(folders) == 4 and all((p / "manifest.json").exists() for p in folders)
    assert not list(cache.glob("*.lock")) and not list(cache.glob("*/.*"))
