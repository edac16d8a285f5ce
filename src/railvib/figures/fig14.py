"""Figures 14 and 15: level differences of a changed model relative to the nominal one.

Figure 14: one strip (``Ns = 1``, uniform traction across the track width) instead of eight;
Figure 15: the unsprung wheelset masses only instead of the 10-DOF vehicle. Panel (a): the
contact force of the leading axle (per wheel); panel (b): the total ground vibration level at
8 m and 16 m, both relative to the nominal model of Figures 12 and 13 (single beam, Ns = 8,
10-DOF, fully correlated substitute unevenness, 250 km/h).
"""

from __future__ import annotations

import numpy as np

from .base import (FigureData, PaperFigure, Statement, band_axis, close, metadata,
                   new_axes_grid, register)
from .common import GROUNDS, PASSBY_RESOLUTION, RECEIVERS_M, leading_axle_force_levels, passby_for

CASES = {
    14: dict(change={"n_strips": 1}, label="Ns = 1 strip", title="uniform traction (Ns = 1)"),
    15: dict(change={"vehicle": "unsprung"}, label="unsprung mass only",
             title="unsprung mass only"),
}

_SLOW = "tests/paper/test_passby_statements.py::"
_FAST = "tests/paper/test_figure_13_15_statements.py::"
_DATA = "tests/paper/test_figure_statements_on_baselines.py::"

STATEMENTS = {
    14: (Statement(
            "Figure 14(a) shows that the contact force is almost independent of the number of "
            "strips used for the track/ground loading (N_s = 1 and N_s = 8) for both ground "
            "types.",
            "differs",
            "Within 1 dB in every band up to 80 Hz on both grounds (at most 0.72 dB) and in "
            "every band on the soft ground (at most 0.31 dB); on the stiff ground the 100 Hz "
            "band, at the coupled wheel/track resonance, is 1.6 dB higher with N_s = 1.",
            (_FAST + "test_figure_14_contact_force_within_1_db_up_to_63_hz",
             _SLOW + "test_contact_force_almost_independent_of_the_strips",
             _SLOW + "test_contact_force_within_1_db_below_the_coupled_resonance",
             _DATA + "test_figure_14_contact_force_within_1_db_below_the_coupled_resonance")),
         Statement(
            "for the soft ground, using a uniform track/ground loading distribution "
            "underestimates the predicted vibration level compared with the nominal case by up "
            "to about 3 dB at 40 Hz for a distance of 8 m and at 31.5 Hz for 16 m from the "
            "track. For the stiff ground [...] the maximum underestimation of 5 dB at 80 Hz for "
            "8 m from the track.",
            "agrees",
            "Soft ground: the largest underestimation in 20-63 Hz lies in the 40 Hz band at "
            "8 m (3.1 dB) and in the 31.5 Hz band at 16 m (2.6 dB; 3.3 and 2.9 dB on the CI "
            "data). Stiff ground: 4.2 dB at 80 Hz for 8 m, its largest underestimation "
            "(full resolution, slow test).",
            (_FAST + "test_figure_14_one_strip_underestimates_by_about_3_db_at_40_and_31_5_hz",
             _SLOW + "test_one_strip_underestimates_the_ground_vibration",
             _DATA + "test_figure_14_one_strip_underestimates_at_16_m_near_31_5_hz",
             _DATA + "test_figure_14_stiff_ground_underestimates_by_5_db_at_80_hz"))),
    15: (Statement(
            "the differences between the two models occur mainly in the frequency range below "
            "10 Hz where the dynamics of the sprung mass and the suspension contribute to the "
            "wheelset response. For both cases Figure 15 show differences of up to around "
            "8 dB.",
            "agrees",
            "Below 10 Hz the largest difference of the total level is 8.2 dB (soft ground, "
            "16 m, 4 Hz; 8.1 dB on the stiff ground), above 20 Hz at most 0.6 dB; the contact "
            "force differs by up to 7.5 dB below 10 Hz and at most 1.3 dB above.",
            (_FAST + "test_figure_15_vehicles_differ_below_10_hz_by_up_to_about_8_db",
             _SLOW + "test_unsprung_only_differs_below_10_hz_by_up_to_about_8_db",)),
         Statement(
            "In Figure 15(b), below 2 to 3 Hz the total response is dominated by the "
            "quasi-static excitation which is independent of the dynamic properties of the "
            "vehicle.",
            "agrees",
            "The unsprung-mass and 10-DOF totals are within 0.56 dB of each other in the "
            "1-2.5 Hz bands (both grounds and distances), while they differ by up to 8.2 dB "
            "at 4-5 Hz; the quasi-static part itself does not depend on the vehicle "
            "(an exact identity, tests/unit/test_passby_system.py).",
            (_FAST + "test_figure_15_quasi_static_dominates_below_2_to_3_hz",
             _SLOW + "test_unsprung_within_1_db_below_2_to_3_hz",
             _DATA + "test_figure_15_quasi_static_dominates_below_2_to_3_hz"))),
}


def _compute(number: int, resolution: str) -> FigureData:
    change = CASES[number]["change"]
    force_diff, ground_diff = [], []
    for ground in GROUNDS:
        # the pass-bys first: their strip table (the larger box) then serves the forces too,
        # whichever figure or test comes first (the other way round Ns = 1 built two tables)
        nominal = passby_for(ground, resolution)
        changed = passby_for(ground, resolution, **change)
        ground_diff.append(changed.level_total_db - nominal.level_total_db)
        centres, nominal_force = leading_axle_force_levels(ground, resolution)
        _, changed_force = leading_axle_force_levels(ground, resolution, **change)
        force_diff.append(changed_force - nominal_force)
    arrays = {"band_centre_hz": centres, "receiver_y_m": np.array(RECEIVERS_M),
              "force_difference_db": np.stack(force_diff),
              "ground_difference_db": np.stack(ground_diff)}
    return FigureData(number, arrays, metadata(
        number, resolution, grounds=list(GROUNDS), change=change,
        settings=PASSBY_RESOLUTION[resolution],
        quantity="level difference, changed model minus nominal model: one-third-octave band "
                 "levels of the leading axle's contact force per wheel and of the total ground "
                 "velocity", unit="dB",
        axes="force_difference_db[ground, band]; ground_difference_db[ground, band, receiver]"))


def _plot(number: int, data: FigureData, target) -> None:
    a = data.arrays
    fig, axes = new_axes_grid(1, 2, figsize=(11, 4.5))
    centres = a["band_centre_hz"]
    ax = axes[0, 0]
    for g, (ground, style) in enumerate(zip(GROUNDS, ("-", "--"))):
        ax.semilogx(centres, a["force_difference_db"][g], style, color="k",
                    label=f"{ground} ground")
    ax.set_ylabel("Contact force level difference [dB]")
    ax.set_title("(a) contact force, leading axle")
    ax = axes[0, 1]
    styles = {("soft", 0): "-", ("soft", 1): "--", ("stiff", 0): "-.", ("stiff", 1): ":"}
    for g, ground in enumerate(GROUNDS):
        for j, y in enumerate(a["receiver_y_m"]):
            ax.semilogx(centres, a["ground_difference_db"][g, :, j], styles[(ground, j)],
                        color="k", label=f"{ground}, {y:g} m")
    ax.set_ylabel("Ground velocity level difference [dB]")
    ax.set_title("(b) total ground vibration")
    for ax in axes[0]:
        ax.set_xlabel("One-third-octave band centre frequency [Hz]")
        band_axis(ax, centres)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Figure {number}: {CASES[number]['title']} minus the nominal model "
                 "(single beam, Ns = 8, 10-DOF, 250 km/h);\nfully correlated nominal unevenness "
                 "(substitute for the paper's Steventon data: ORE B176 low, k$^{-3}$ below 1 m)",
                 fontsize=10)
    close(fig, target)


def _figure(number: int) -> PaperFigure:
    return register(PaperFigure(number, f"Level differences, {CASES[number]['label']}",
                                lambda resolution: _compute(number, resolution),
                                lambda data, target: _plot(number, data, target),
                                STATEMENTS[number]))


FIGURE_14 = _figure(14)
FIGURE_15 = _figure(15)
