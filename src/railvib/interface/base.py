"""The track/ground interface: :class:`InterfaceModel`."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class InterfaceModel(ABC):
    """The contact of width ``2b`` between track and ground, split into ``Ns`` strips.

    Contract
    --------
    Strip ``j`` (``j = 0 .. Ns-1``) spans ``y_j +/- Delta/2`` with ``Delta = 2b / Ns`` and
    ``y_j = -b + Delta (j + 1/2)``. A strip force ``F_j`` [N/m per unit length of track] acts as
    a uniform downward traction ``F_j / Delta`` over its width; displacement compatibility is
    imposed on the line ``y = y_j`` (paper Section 3.3).

    * ``strip_flexibility(kx, omega)``: the matrix ``Hg`` of shape ``(..., Ns, Ns)`` with
      ``w_g(kx, y_j) = sum_i Hg[..., j, i] F_i(kx)``, the ground displacement on line ``j`` in
      the ``(kx, omega)`` domain per unit strip force [m^2/N] (transform in ``x`` only), where
      ``...`` is ``np.broadcast(kx, omega).shape``. Complex symmetric (not Hermitian),
      Toeplitz for equal strips, even in ``kx``, ``Hg(kx, -omega) = conj(Hg(kx, omega))``.
    * ``receiver_transfer(kx, omega, y)``: shape ``(..., ny, Ns)``, displacement at lateral
      positions ``y`` [m] per unit force on each strip [m^2/N].

    Positive downwards, ``exp(+i omega t)``, as everywhere in railvib.
    """

    name: str = "interface"

    @property
    @abstractmethod
    def n_strips(self) -> int:
        """Number of strips ``Ns``."""

    @property
    @abstractmethod
    def width(self) -> float:
        """Total contact width ``2b`` [m]."""

    @property
    def strip_width(self) -> float:
        """Width ``Delta = 2b / Ns`` of one strip [m]."""
        return self.width / self.n_strips

    @property
    def strip_centres(self) -> np.ndarray:
        """Lateral positions ``y_j`` of the strip centre lines [m], shape ``(Ns,)``."""
        delta = self.strip_width
        return -0.5 * self.width + delta * (np.arange(self.n_strips) + 0.5)

    @abstractmethod
    def strip_flexibility(self, kx, omega) -> np.ndarray:
        """Strip flexibility matrix ``Hg(kx, omega)``, shape ``(..., Ns, Ns)`` [m^2/N]."""

    @abstractmethod
    def receiver_transfer(self, kx, omega, y) -> np.ndarray:
        """Transfer from strip forces to receivers at ``y``, shape ``(..., ny, Ns)`` [m^2/N]."""


class DerivedInterface(InterfaceModel):
    """An interface computed from another one (a table of it, a bounded view of a table).

    Its soil and strip geometry are those of the interface it derives from, kept in
    ``self.interface``; subclasses provide ``strip_flexibility`` and ``receiver_transfer``.
    """

    interface: InterfaceModel

    @property
    def soil(self):
        """The ground model of the underlying interface."""
        return self.interface.soil

    @property
    def n_strips(self) -> int:
        return self.interface.n_strips

    @property
    def width(self) -> float:
        return self.interface.width
