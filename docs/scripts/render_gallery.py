"""Render the images of the docs' figure gallery (docs/gallery.rst) with railvib's figure code.

Usage (from the repository root)::

    python docs/scripts/render_gallery.py [--resolution full|ci] [--only N ...] [--dpi 100]
                                          [--timeout SECONDS]

Each figure is computed by :mod:`railvib.figures` (the same code as ``railvib figures``), one
after the other, and drawn to ``docs/_static/gallery/figure_NN.png`` at a small resolution for
the web (``--dpi``, default 100). ``docs/_static/gallery/stamp.json`` records for every image
the resolution of its data, the railvib version, the git commit (and whether the tree had
uncommitted changes), the time taken and the figure's unevenness extrapolation note; the
gallery page prints these from the stamp. With ``--only`` the other figures' images and stamp
entries are kept. An image larger than ``MAX_PNG_BYTES`` is drawn again at a lower dpi (the
stamp records the dpi used). The Sphinx build never computes a figure: it shows the committed
images.

Each image is written through a temporary file, so a failed or interrupted figure leaves the
previous image and its stamp entry in place; the script goes on with the next figure and ends
with status 1, naming the figures that failed.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import json
import logging
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Sequence

REPO = Path(__file__).resolve().parents[2]
GALLERY = REPO / "docs" / "_static" / "gallery"
STAMP_NAME = "stamp.json"
DEFAULT_DPI = 100
#: An image above this size is drawn again 10 dpi smaller, down to MIN_DPI (the docs keep each
#: committed image under 300 KB; tests/unit/test_gallery.py checks it).
MAX_PNG_BYTES = 280_000
MIN_DPI = 60

log = logging.getLogger("render_gallery")


def git_commit(repo: Path = REPO) -> tuple[str, bool]:
    """The checked-out commit and whether tracked files have uncommitted changes."""
    def git(*args):
        return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True,
                              check=True).stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.CalledProcessError):
        return "unknown", False
    return commit, dirty


def png_name(number: int) -> str:
    return f"figure_{number:02d}.png"


def read_stamp(folder: Path) -> dict:
    """The stamp of ``folder`` (``{"figures": {}}`` if there is none)."""
    path = folder / STAMP_NAME
    if not path.is_file():
        return {"figures": {}}
    return json.loads(path.read_text())


def write_json(path: Path, payload: dict) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    with os.fdopen(fd, "w") as stream:
        json.dump(payload, stream, indent=2, sort_keys=True)
        stream.write("\n")
    os.chmod(tmp, 0o644)  # mkstemp's files are private; the stamp is committed with the docs
    os.replace(tmp, path)


class FigureTimeout(Exception):
    """A figure took longer than ``--timeout``."""


@contextlib.contextmanager
def time_limit(seconds: float | None):
    """Raise :class:`FigureTimeout` in the block after ``seconds`` (POSIX ``SIGALRM``; the
    computation is interrupted when control next returns to Python)."""
    if seconds is None or not hasattr(signal, "setitimer"):
        yield
        return

    def expire(signum, frame):
        raise FigureTimeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def render(number: int, resolution: str, folder: Path, dpi: int) -> dict:
    """Compute and draw one figure into ``folder``; returns its stamp entry."""
    from railvib.figures import FIGURES
    from railvib.figures.base import png_dpi

    figure = FIGURES[number]
    start = time.perf_counter()
    data = figure.compute(resolution)
    computed = time.perf_counter()
    target = folder / png_name(number)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=".png", dir=folder)
    os.close(fd)
    try:
        while True:
            with png_dpi(dpi):
                figure.plot(data, Path(tmp))
            size = os.path.getsize(tmp)
            if size <= MAX_PNG_BYTES or dpi <= MIN_DPI:
                break
            # Full-resolution curves compress less well: draw smaller rather than fail.
            log.warning("figure %d: %d KB at %d dpi (above %d KB); drawing at %d dpi", number,
                        size // 1000, dpi, MAX_PNG_BYTES // 1000, max(MIN_DPI, dpi - 10))
            dpi = max(MIN_DPI, dpi - 10)
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    metadata = data.metadata
    return {
        "png": target.name,
        "resolution": metadata.get("resolution", resolution),
        "railvib_version": metadata.get("railvib_version"),
        "dpi": dpi,
        "bytes": size,
        "compute_seconds": round(computed - start, 1),
        "plot_seconds": round(time.perf_counter() - computed, 1),
        "extrapolation": metadata.get("extrapolation"),
        "rendered_utc": datetime.datetime.now(datetime.timezone.utc).strftime(
            "%Y-%m-%dT%H:%M:%SZ"),
    }


def main(argv: Sequence[str] | None = None) -> int:
    from railvib.figures import FIGURES
    from railvib.figures.base import RESOLUTIONS

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--resolution", choices=RESOLUTIONS, default="full",
                        help="resolution of the figure data: 'full' (default, what "
                             "`railvib figures` draws) or the reduced 'ci' one of the "
                             "regression tests")
    parser.add_argument("--only", metavar="N", type=int, action="append",
                        help="render only figure N (repeatable; default: every figure)")
    parser.add_argument("--dpi", type=int, default=DEFAULT_DPI,
                        help=f"dots per inch of the PNGs (default {DEFAULT_DPI})")
    parser.add_argument("--output", type=Path, default=GALLERY,
                        help="folder of the images and stamp (default docs/_static/gallery)")
    parser.add_argument("--timeout", metavar="SECONDS", type=float, default=None,
                        help="give up a figure that takes longer (its previous image is kept) "
                             "and go on with the next; default: no limit")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    numbers = sorted(FIGURES) if args.only is None else sorted(set(args.only))
    unknown = [n for n in numbers if n not in FIGURES]
    if unknown:
        parser.error(f"no paper figure {unknown[0]} is reproduced; available: "
                     f"{', '.join(str(n) for n in sorted(FIGURES))}")
    if args.dpi <= 0:
        parser.error(f"--dpi must be > 0 (got {args.dpi})")
    if args.timeout is not None and not args.timeout > 0:
        parser.error(f"--timeout must be > 0 seconds (got {args.timeout})")

    args.output.mkdir(parents=True, exist_ok=True)
    stamp = read_stamp(args.output)
    commit, dirty = git_commit()
    failed = []
    for number in numbers:
        log.info("figure %d at the %s resolution ...", number, args.resolution)
        try:
            with time_limit(args.timeout):
                entry = render(number, args.resolution, args.output, args.dpi)
        except FigureTimeout:
            log.error("figure %d gave up after %g s; its previous image (if any) is kept",
                      number, args.timeout)
            failed.append(number)
            continue
        except Exception:  # one figure's failure must not lose the others
            log.exception("figure %d failed; its previous image (if any) is kept", number)
            failed.append(number)
            continue
        entry.update(git_commit=commit, git_dirty=dirty)
        stamp["figures"][str(number)] = entry
        # Written after every figure, so an interrupted run keeps what it has done.
        write_json(args.output / STAMP_NAME, stamp)
        log.info("figure %d: %.1f s compute, %.1f s plot, %d KB", number,
                 entry["compute_seconds"], entry["plot_seconds"], entry["bytes"] // 1000)
    if failed:
        log.error("figures that failed: %s", ", ".join(str(n) for n in failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
