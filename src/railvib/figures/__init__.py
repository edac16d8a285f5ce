"""The paper's figures, regenerated from the model.

Each figure module defines a :class:`~railvib.figures.base.PaperFigure`: how to compute its
data at a given resolution (``"ci"``: reduced and fixed, for the regression tests; ``"full"``:
what ``railvib figures`` draws) and how to plot it. The scripts in ``paper_figures/`` and
``railvib figures [--only N]`` call :func:`generate`.
"""

from __future__ import annotations

from .base import FIGURES, VERDICTS, FigureData, PaperFigure, Statement, generate, register

# Importing the figure modules registers them in FIGURES (in the paper's order).
from . import fig07  # noqa: E402,F401
from . import fig09  # noqa: E402,F401
from . import fig10  # noqa: E402,F401
from . import fig11  # noqa: E402,F401
from . import fig12  # noqa: E402,F401
from . import fig13  # noqa: E402,F401
from . import fig14  # noqa: E402,F401  (Figures 14 and 15)
from . import fig16  # noqa: E402,F401
from . import fig17  # noqa: E402,F401

__all__ = ["FIGURES", "VERDICTS", "FigureData", "PaperFigure", "Statement", "generate", "register"]
