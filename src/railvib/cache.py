"""A disk cache of computed arrays, keyed by a hash of everything that determines them.

Pass-by computations split into parts that depend on few inputs: the ground transfers on the
receiving-frequency lines depend on the ground, the track, the speed, the receivers and the
frequency grids; the rail receptances between the axles on the ground, the track, the speed,
the axle positions and the excitation grid. A second run that changes only the vehicle
dynamics, the unevenness or the output (e.g. another figure on the same track) reads them
from disk instead of recomputing them.

The key is the SHA-256 of a JSON description of the inputs (model sections of the scenario,
the grids as exact floats, the railvib version, a format number and a fingerprint of
railvib's own source code), so a changed input, a new railvib version or an edited model in a
development checkout never reads a stale file. Files are written atomically (temporary file,
then rename), so an interrupted run leaves no half-written entry.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from functools import lru_cache
from pathlib import Path
from typing import Callable

import numpy as np

from ._files import write_atomically
from ._version import __version__

logger = logging.getLogger(__name__)

__all__ = ["cache_directory", "cache_key", "cached_array", "cache_entries", "clear_cache"]

#: Format version of the cached array files (part of every key).
CACHE_FORMAT = 1


def cache_directory() -> Path:
    """Where railvib caches tables and transfers.

    ``$RAILVIB_CACHE_DIR`` if set, else the platform's user cache folder
    (``platformdirs.user_cache_dir("railvib")``, e.g. ``~/.cache/railvib``).
    """
    configured = os.environ.get("RAILVIB_CACHE_DIR")
    if configured:
        return Path(configured)
    import platformdirs

    return Path(platformdirs.user_cache_dir("railvib"))


def caching_disabled() -> bool:
    """True when ``$RAILVIB_NO_CACHE`` is set to a non-empty value other than ``0``.

    Then nothing is read from or written to the disk cache: neither the arrays of
    :func:`cached_array` nor the strip tables.
    """
    return os.environ.get("RAILVIB_NO_CACHE", "") not in ("", "0")


def _jsonable(value):
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, (np.floating, float)):
        return float(value).hex()          # exact: grids differing in the last bit differ
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


#: Parts of the package that cannot change a cached array (presentation, command line,
#: parameter tables whose values enter the keys anyway); edits there keep the cache valid.
_NOT_FINGERPRINTED = ("figures", "testing", "presets", "scenarios", "cli.py", "mainjob.py",
                      "results.py", "__main__.py")


@lru_cache(maxsize=8)
def source_fingerprint(only: tuple[str, ...] | None = None) -> str:
    """SHA-256 of the railvib package's Python sources (read once per process).

    Part of every key: the cached arrays are results of this code, and a development
    checkout changes it without changing the version. The presentation and command-line
    modules (:data:`_NOT_FINGERPRINTED`) are left out; ``only`` restricts it to some top-level
    modules and subpackages (e.g. ``("soil", "interface")`` for the strip tables).
    """
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        relative = path.relative_to(root)
        if relative.parts[0] in _NOT_FINGERPRINTED:
            continue
        if only is not None and relative.parts[0] not in only:
            continue
        digest.update(relative.as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:24]


def cache_key(kind: str, content: dict) -> str:
    """Hash of ``content`` (plain data and arrays), ``kind``, the version, the format and the
    :func:`source_fingerprint`."""
    text = json.dumps({"kind": kind, "content": _jsonable(content), "version": __version__,
                       "format": CACHE_FORMAT, "source": source_fingerprint()},
                      sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def cached_array(kind: str, content: dict, compute: Callable[[], np.ndarray]) -> np.ndarray:
    """``compute()``, or its earlier result for the same ``kind`` and ``content`` from disk.

    Parameters
    ----------
    kind : str
        What is cached (part of the file name), e.g. ``"transfer-bank"``.
    content : dict
        Everything the result depends on (see :func:`cache_key`).
    compute : callable
        Returns the array when it is not cached.

    Returns
    -------
    ndarray
    """
    if caching_disabled():
        return compute()
    path = cache_directory() / f"{kind}-{cache_key(kind, content)}.npy"
    if path.exists():
        try:
            value = np.load(path, allow_pickle=False)
            logger.info("cache: loaded %s", path)
            return value
        except (OSError, ValueError) as exc:
            logger.warning("cache: ignoring unreadable file %s (%s)", path, exc)
    value = compute()
    try:
        write_atomically(path, lambda target: np.save(target, value, allow_pickle=False))
        logger.info("cache: saved %s (%.1f MB)", path, path.stat().st_size / 1e6)
    except OSError as exc:       # a read-only or full disk costs the cache, not the result
        logger.warning("cache: could not write %s (%s)", path, exc)
    return value


#: File name patterns of railvib's cache entries (strip tables and cached arrays).
_ENTRY_PATTERNS = ("strip-table-*.npz", "transfer-bank-*.npy", "rail-receptance-*.npy")


def cache_entries() -> list[Path]:
    """railvib's files in :func:`cache_directory` (other files there are left alone)."""
    folder = cache_directory()
    if not folder.is_dir():
        return []
    return sorted({path for pattern in _ENTRY_PATTERNS for path in folder.glob(pattern)})


def clear_cache() -> tuple[int, int]:
    """Delete railvib's cache entries; returns (files deleted, bytes freed)."""
    count = freed = 0
    for path in cache_entries():
        try:
            size = path.stat().st_size
            path.unlink()
        except FileNotFoundError:      # removed meanwhile by another process
            continue
        count, freed = count + 1, freed + size
    logger.info("cache: deleted %d files (%.1f MB) from %s", count, freed / 1e6,
                cache_directory())
    return count, freed
