"""Figure 7: free-field response to unit moving harmonic loads on both rails.

Definition (:func:`railvib.moving.free_field_mobility`): ``Y(y, f; phi) = i 2 pi f S``, the
velocity spectrum at the fixed point ``(0, y)`` at the receiving frequency equal to the load
frequency ``f``, for unit loads ``P_L = 1 N`` and ``P_R = exp(i phi) N`` (the right rail,
at ``y = +0.7175 m``, leads by ``phi``) moving at 250 km/h on the two-rail Table 3 track over
``Ns = 8`` strips; receivers on the right-rail side of the track. Unit m/N, shown in dB re
1 m/N.
"""

from __future__ import annotations

import numpy as np

from .base import (PaperFigure, Statement, close, metadata, new_axes_grid, plain_log_axis,
                   register)
from .common import GROUNDS, PAPER_SPEED_M_S, system_for

PHASES = {"0": 0.0, "pi": np.pi, "pi/2": np.pi / 2}
DISTANCES_M = (8.0, 16.0)
FREQUENCIES = {"ci": np.geomspace(2.0, 80.0, 12), "full": np.geomspace(1.0, 100.0, 121)}

_TESTS = "tests/paper/test_figure_07_statements.py::"

STATEMENTS = (
    Statement(
        "For the case of symmetrical inputs (in phase, phi = 0) and the softer soil a broad peak "
        "occurs in the transfer mobility at about 12 Hz. [...] For the stiffer ground this "
        "cut-on frequency is at about 35 Hz.",
        "differs",
        "Stiff ground: the in-phase peak lies within a third-octave of 35 Hz at both distances. "
        "Soft ground: our in-phase mobility peaks at about 17 Hz at 8 m and 16 Hz at 16 m, not "
        "within a third-octave of 12 Hz (the first higher Rayleigh mode does cut on near "
        "12 Hz); the paper does not define its plotted quantity.",
        (_TESTS + "test_stiff_ground_in_phase_peak_near_35_hz",
         _TESTS + "test_soft_ground_in_phase_peak_near_12_hz")),
    Statement(
        "For the case of out-of-phase loading, the vibration level is much reduced compared "
        "with in-phase loading. The difference between these two loading cases is similar for "
        "the two grounds and is greater at lower frequencies, gradually reducing above 40 Hz.",
        "agrees",
        "Below 8 Hz the out-of-phase level is more than 10 dB below the in-phase one on both "
        "grounds at both distances, the difference decreasing with frequency (tested below "
        "8 Hz; the part above 40 Hz is not tested).",
        (_TESTS + "test_antiphase_much_lower_at_low_frequency_difference_shrinking",)),
    Statement(
        "For the case of pi/2 phase difference in the loading, the response is about 3 dB lower "
        "than for the in-phase loading. This difference is found for all frequencies up to "
        "60 Hz, for both distances and both types of ground.",
        "differs",
        "Within 1 dB of -3 dB below 6 Hz for both grounds and distances; above ~10 Hz the "
        "antisymmetric part of the loading is no longer small at the receiver and its cross "
        "term with the symmetric part, whose sign depends on the side of the track, moves the "
        "pi/2 curve by up to about +-10 dB from -3 dB.",
        (_TESTS + "test_pi_over_2_about_3_db_below_in_phase_at_low_frequency",
         _TESTS + "test_pi_over_2_about_3_db_below_up_to_60_hz")),
    Statement(
        "the mobilities are equal at low frequencies, where the transmission is dominated by "
        "the underlying half-space [...] with the soft soil having higher mobility above 6 Hz",
        "agrees",
        "In phase: soft and stiff within 1 dB below 2 Hz, the soft ground more than 3 dB "
        "higher from 8 to 25 Hz, at both distances.",
        (_TESTS + "test_equal_at_low_frequency_soft_higher_above_6_hz",)),
)


def compute(resolution: str):
    from .base import FigureData

    f = FREQUENCIES[resolution]
    mobility = np.empty((len(GROUNDS), len(DISTANCES_M), len(PHASES), f.size), dtype=complex)
    scenarios = {}
    for g, ground in enumerate(GROUNDS):
        system = system_for(ground, track="two-rail")
        scenarios[ground] = system.scenario.to_dict()
        for p, phase in enumerate(PHASES.values()):
            mobility[g, :, p, :] = system.free_field_mobility(f, PAPER_SPEED_M_S, DISTANCES_M,
                                                              phase).T
    arrays = {
        "frequency_hz": f,
        "distance_m": np.array(DISTANCES_M),
        "phase_rad": np.array(list(PHASES.values())),
        "mobility_db": 20.0 * np.log10(np.abs(mobility)),
        "mobility_phase_rad": np.angle(mobility),
    }
    return FigureData(7, arrays, metadata(
        7, resolution, grounds=list(GROUNDS), phases=list(PHASES), speed_m_s=PAPER_SPEED_M_S,
        quantity="free-field transfer mobility Y = i 2 pi f S(y, f; w = 2 pi f)",
        unit="m/N (dB re 1 m/N)", axes="mobility_db[ground, distance, phase, frequency]",
        scenarios=scenarios))


def plot(data, target) -> None:
    a = data.arrays
    fig, axes = new_axes_grid(2, 2, figsize=(10, 7.5))
    styles = {"0": "-", "pi": "--", "pi/2": "-."}
    labels = {"0": r"$\phi = 0$", "pi": r"$\phi = \pi$", "pi/2": r"$\phi = \pi/2$"}
    for d, distance in enumerate(a["distance_m"]):
        for g, ground in enumerate(GROUNDS):
            ax = axes[d, g]
            for p, name in enumerate(PHASES):
                ax.semilogx(a["frequency_hz"], a["mobility_db"][g, d, p], styles[name],
                            color="k", label=labels[name])
            panel = "abcd"[2 * d + g]
            ax.set_title(f"({panel}) {distance:g} m, {ground} ground")
            ax.set_xlabel("Frequency [Hz]")
            plain_log_axis(ax)
            ax.set_ylabel("Mobility |Y| [dB re 1 m/N]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
    fig.suptitle("Figure 7: free-field response to unit loads on both rails moving at 250 km/h "
                 "(right rail leads by $\\phi$;\nY = velocity spectrum at the receiving "
                 "frequency equal to the load frequency; two-rail track, Ns = 8)", fontsize=10)
    close(fig, target)


FIGURE = register(PaperFigure(7, "Free-field mobility, unit loads on both rails", compute, plot,
                              STATEMENTS))
