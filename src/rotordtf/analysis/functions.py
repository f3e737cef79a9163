"""``M`` as a function of one complex variable, for the zero finder (``nep``).

``EigenFunction``: ``z = s`` at a fixed reference speed (eigenvalues).
``SyncFunction``: ``z = Ω`` with ``s = j r Ω`` (synchronous critical speeds,
the reference rotor turning at ``r Ω``).
"""

from __future__ import annotations

import numpy as np

from ..dtf import banded
from ..dtf.system import System


class EigenFunction:
    """``z ↦ M(z, speed)`` for a fixed reference speed (rad/s)."""

    def __init__(self, system: System, speed: float):
        self.system, self.speed = system, float(speed)
        self.n = system.n

    def args(self, z):
        z = np.atleast_1d(np.asarray(z, complex))
        return z, np.full(z.shape, self.speed, complex)

    def logdet(self, z):
        return self.system.logdet(*self.args(z))

    def dense(self, z):
        return self.system.dense(*self.args(z))

    def matvec(self, z, x):
        """``M(z) x`` for a single point ``z`` (shape (1,))."""
        ab = self.system.band(*self.args(z))[0]
        return banded.band_matvec(ab, self.system.kl, self.system.ku, x)

    def factors_band(self, z, pairs=None):
        """Band storage of M at each z (``pairs``: which eigenpair each z belongs to; unused here)."""
        return self.system.band(*self.args(z))

    def factor_band(self, ab):
        """Banded LU of one band storage of ``factors_band``."""
        return banded.factor(ab, self.system.kl, self.system.ku)

    def band_matvec(self, ab, x):
        """``M x`` from one band storage of ``factors_band``."""
        return banded.band_matvec(ab, self.system.kl, self.system.ku, x)

    def band_matvecs(self, abs_, xs):
        """``M_k x_k`` for a stack of band storages of ``factors_band`` and vectors (m, n)."""
        return banded.band_matvecs(abs_, self.system.kl, self.system.ku, xs)

    def factors(self, z):
        ab = self.system.band(*self.args(z))
        return [banded.factor(a, self.system.kl, self.system.ku) for a in ab]


class SyncFunction(EigenFunction):
    """``Ω ↦ M(j r Ω, Ω)``: zero where ``j r Ω`` is an eigenvalue at speed Ω.

    Both ``s`` and the spin are continued analytically to complex ``Ω`` so
    that the contour counting applies; physical critical speeds are the
    real zeros.
    """

    def __init__(self, system: System, ratio: float):
        self.system, self.ratio = system, float(ratio)
        self.n = system.n

    def args(self, z):
        z = np.atleast_1d(np.asarray(z, complex))
        return 1j * self.ratio * z, z


class PairSpeeds(EigenFunction):
    """``M(z, Ω_k)`` with a reference speed per eigenpair: Newton on several speeds at once."""

    def __init__(self, system: System, speeds):
        self.system, self.speeds = system, np.asarray(speeds, float)
        self.n = system.n

    def factors_band(self, z, pairs=None):
        return self.system.band(np.atleast_1d(np.asarray(z, complex)), self.speeds[pairs].astype(complex))
