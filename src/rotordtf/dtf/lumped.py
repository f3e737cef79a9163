"""Lumped components: the force needed at their nodes is ``Z(s, Ω) · a`` (method.md §5).

Every part is written as ``Z = K + s C + s² M + s Ω_part G`` on the stacked
displacements ``[u, θx, v, θy]`` of its nodes (one node, or two for an
inter-shaft bearing), SI units: N/m, N·s/m, kg, kg·m².  ``Ω_part`` is the spin
of the part's rotor (its ratio times the reference speed).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class LumpedPart:
    """A lumped component acting on ``nodes`` (node ids), matrices 4k×4k."""

    name: str
    nodes: tuple[str, ...]
    k: np.ndarray
    c: np.ndarray
    m: np.ndarray
    g: np.ndarray
    ratio: float = 1.0  #: spin ratio of the rotor that spins the part (for G)
    meta: dict = field(default_factory=dict)

    def value(self, s: np.ndarray, speed: np.ndarray, damped: bool = True) -> np.ndarray:
        """``Z`` for arrays ``s`` (rad/s) and reference ``speed`` (rad/s): (nz, d, d)."""
        s = np.asarray(s, complex)[:, None, None]
        w = np.asarray(speed, complex)[:, None, None] * self.ratio
        z = self.k + s * s * self.m + s * w * self.g
        if damped:
            z = z + s * self.c
        return z


def thin_disk(name: str, node: str, m: float, i_d: float, i_p: float, ratio: float) -> LumpedPart:
    """Rigid thin disk: mass ``m`` (kg), diametral ``Id`` and polar ``Ip`` (kg·m²)."""
    mass = np.diag([m, i_d, m, i_d]).astype(complex)
    gyro = np.zeros((4, 4), complex)
    gyro[1, 3] = i_p
    gyro[3, 1] = -i_p
    zero = np.zeros((4, 4), complex)
    return LumpedPart(name, (node,), zero, zero.copy(), mass, gyro, ratio)


def bearing_block(kxx, kxy, kyx, kyy) -> np.ndarray:
    """4×4 block acting on the translations only (rows Fx, Fy; columns u, v)."""
    b = np.zeros((4, 4), complex)
    b[0, 0], b[0, 2], b[2, 0], b[2, 2] = kxx, kxy, kyx, kyy
    return b


def bearing(name: str, node: str, coef: dict) -> LumpedPart:
    """Bearing or seal to ground with the 8 coefficients of ``coef`` (SI)."""
    k = bearing_block(coef["kxx"], coef["kxy"], coef["kyx"], coef["kyy"])
    c = bearing_block(coef["cxx"], coef["cxy"], coef["cyx"], coef["cyy"])
    zero = np.zeros((4, 4), complex)
    return LumpedPart(name, (node,), k, c, zero, zero.copy())


def intershaft(name: str, inner: str, outer: str, coef: dict) -> LumpedPart:
    """Bearing between two rotors: force on the inner shaft ``-Kb (a_inner - a_outer)``."""
    k = bearing_block(coef["kxx"], coef["kxy"], coef["kyx"], coef["kyy"])
    c = bearing_block(coef["cxx"], coef["cxy"], coef["cyx"], coef["cyy"])
    pair = np.array([[1.0, -1.0], [-1.0, 1.0]])
    zero = np.zeros((8, 8), complex)
    return LumpedPart(name, (inner, outer), np.kron(pair, k), np.kron(pair, c), zero, zero.copy())
