"""Writing files atomically: through a temporary file in the same folder, then renamed.

Every file railvib writes (result tables and plots, figure data, strip tables, cached arrays)
goes through :func:`write_atomically`, so an interrupted or failed write never leaves a
half-written file where a reader would take it for a whole one.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable


def write_atomically(path: str | os.PathLike, write: Callable[[Path], None]) -> Path:
    """Call ``write(temporary)`` and rename the temporary file to ``path``.

    The temporary file lies in ``path``'s folder (created if needed) and ends in the same
    suffix, so writers that add a missing suffix (``numpy.save``, ``numpy.savez``) write to
    it as given. It gets the usual permissions (``0o666`` less the umask; ``mkstemp`` would
    leave it private) and is removed if ``write`` fails.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix,
                                         dir=path.parent)
    os.close(handle)
    try:
        write(Path(temporary))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path
