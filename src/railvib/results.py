"""Writing pass-by results: a labelled JSON data file, a CSV band table, a plot, the scenario.

Everything is written into a temporary folder next to the target, which is renamed into place
only when every file is complete, so a failed or interrupted run never leaves a half-written
result behind.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import shutil
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from .conventions import nominal_band_centre
from .passby import PassbyResult

logger = logging.getLogger(__name__)

RESULT_FILE = "passby.json"
BAND_TABLE = "bands.csv"
PLOT_FILE = "passby.png"
SCENARIO_FILE = "scenario.toml"


def band_table_rows(result: PassbyResult):
    """Rows ``(nominal centre, exact centre, receiver, total, dynamic, quasi-static)`` [Hz, m, dB]."""
    nominal = nominal_band_centre(result.band_centres_hz)
    total, dynamic, static = (result.level_total_db, result.level_dynamic_db,
                              result.level_quasi_static_db)
    for b in range(result.band_centres_hz.size):
        for j, y in enumerate(result.receivers_y_m):
            yield (nominal[b], result.band_centres_hz[b], y, total[b, j], dynamic[b, j],
                   static[b, j])


BAND_TABLE_HEADER = ("band_nominal_hz", "band_centre_hz", "receiver_y_m",
                     "velocity_total_db_re_1e-9_m_s", "velocity_dynamic_db_re_1e-9_m_s",
                     "velocity_quasi_static_db_re_1e-9_m_s")


def result_to_mapping(result: PassbyResult) -> dict:
    """A labelled, JSON-serialisable mapping of a pass-by result (units in the names)."""
    return {
        "description": "railvib pass-by prediction: one-third-octave band levels of the vertical "
                       "ground velocity at fixed receivers (IEC 61260-1 base-10 bands, dB re "
                       "1e-9 m/s) and the one-sided displacement PSDs during the pass-by "
                       "(energy divided by T = train length / speed)",
        "railvib_version": result.metadata.get("railvib_version"),
        "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "source": result.metadata.get("source"),
        "scenario": result.metadata.get("scenario"),
        "unevenness_extrapolation": result.metadata.get("unevenness_extrapolation"),
        "speed_m_s": result.speed_m_s,
        "duration_s": result.duration_s,
        "receivers_y_m": result.receivers_y_m.tolist(),
        "bands": {
            "nominal_centre_hz": np.asarray(nominal_band_centre(result.band_centres_hz)).tolist(),
            "centre_hz": result.band_centres_hz.tolist(),
            "lower_hz": result.band_lower_hz.tolist(),
            "upper_hz": result.band_upper_hz.tolist(),
            "velocity_total_db_re_1e-9_m_s": result.level_total_db.tolist(),
            "velocity_dynamic_db_re_1e-9_m_s": result.level_dynamic_db.tolist(),
            "velocity_quasi_static_db_re_1e-9_m_s": result.level_quasi_static_db.tolist(),
            "axes": ["band", "receiver"],
        },
        "spectra": {
            "frequency_hz": result.frequency_hz.tolist(),
            "displacement_psd_dynamic_m2_per_hz": result.displacement_psd_dynamic.tolist(),
            "displacement_psd_quasi_static_m2_per_hz":
                result.displacement_psd_quasi_static.tolist(),
            "axes": ["frequency", "receiver"],
        },
    }


def plot_band_levels(result: PassbyResult, target: Path, title: str = "") -> None:
    """Band levels (total and dynamic) per receiver against band centre frequency."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, y in enumerate(result.receivers_y_m):
        colour = colours[j % len(colours)]
        ax.semilogx(result.band_centres_hz, result.level_total_db[:, j], "-o", ms=3,
                    color=colour, label=f"total, {y:g} m")
        ax.semilogx(result.band_centres_hz, result.level_dynamic_db[:, j], "--", color=colour,
                    label=f"dynamic, {y:g} m")
    ax.set_xlabel("One-third-octave band centre frequency [Hz]")
    ax.set_ylabel("Vertical velocity level [dB re 1e-9 m/s]")
    ax.set_title(title or f"Train pass-by at {result.speed_m_s * 3.6:.0f} km/h")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(target, dpi=120)
    plt.close(fig)


def default_output_folder(base: str | os.PathLike = ".") -> Path:
    """A new folder name ``railvib-output-YYYYmmdd-HHMMSS`` (numbered if it exists)."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    candidate = Path(base) / f"railvib-output-{stamp}"
    n = 1
    while candidate.exists():
        n += 1
        candidate = Path(base) / f"railvib-output-{stamp}-{n}"
    return candidate


def check_output_folder(folder) -> None:
    """Raise ``ValueError`` if ``folder`` exists (results never overwrite a folder silently)."""
    folder = Path(folder)
    if folder.exists():
        raise ValueError(f"output folder {str(folder)!r} exists already; choose another one "
                         f"or allow overwriting")


def write_results(result: PassbyResult, folder: str | os.PathLike, *, scenario=None,
                  overwrite: bool = False) -> list[Path]:
    """Write ``passby.json``, ``bands.csv``, ``passby.png`` (and ``scenario.toml``) atomically.

    Parameters
    ----------
    result : PassbyResult
    folder : path-like
        The output folder; it must not exist unless ``overwrite``.
    scenario : Scenario, optional
        Written as ``scenario.toml`` for reproduction.
    """
    folder = Path(folder)
    if not overwrite:
        check_output_folder(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        with open(staging / RESULT_FILE, "w", encoding="utf-8") as handle:
            json.dump(result_to_mapping(result), handle, indent=1)
        with open(staging / BAND_TABLE, "w", encoding="utf-8", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(BAND_TABLE_HEADER)
            for row in band_table_rows(result):
                writer.writerow([f"{row[0]:g}", f"{row[1]:.4f}", f"{row[2]:g}",
                                 *(f"{v:.2f}" for v in row[3:])])
        plot_band_levels(result, staging / PLOT_FILE)
        if scenario is not None:
            scenario.save(staging / SCENARIO_FILE)
        os.chmod(staging, 0o755)
        if folder.exists():
            shutil.rmtree(folder)
        os.replace(staging, folder)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    logger.info("results written to %s", folder)
    return sorted(folder.iterdir())
