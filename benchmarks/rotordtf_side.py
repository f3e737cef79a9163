"""rotordtf side of the benchmark: the four questions at rotordtf's defaults."""

from __future__ import annotations

import importlib.util

import numpy as np

from rotordtf.analysis.critical import critical_speeds
from rotordtf.analysis.eigen import eigen
from rotordtf.dtf.system import System

HAVE_CAMPBELL = importlib.util.find_spec("rotordtf.analysis.campbell") is not None
HAVE_HARMONIC = importlib.util.find_spec("rotordtf.analysis.harmonic") is not None

#: points per chunk of banded matrices in the direct sweep (as harmonic.CHUNK)
CHUNK = 32


def q_eigen(model, speed: float, count: int = 8) -> np.ndarray:
    return eigen(model, speed, modes=count).eigenvalues


def q_campbell(model, speeds, count: int = 8) -> np.ndarray:
    """(nspeeds, count) damped natural frequencies (the ``count`` lowest per speed).

    With ``rotordtf.analysis.campbell``: ``track_modes(model, speeds, count)``
    (verified branch continuation in a band that holds ``count`` modes at
    every speed, chosen from the quadratic model; all timed).  Without it:
    ``eigen`` per speed at its defaults.
    """
    speeds = np.asarray(speeds, float)
    if HAVE_CAMPBELL:
        from rotordtf.analysis import campbell

        res = campbell.track_modes(model, speeds, count)
        lam = np.array([br.lam for br in res.branches])  # (branches, speeds), NaN where absent
        im = np.where(np.isfinite(lam), lam.imag, np.inf)
        return np.sort(im, axis=0)[:count].T
    return np.array([eigen(model, float(w), modes=count).eigenvalues.imag for w in speeds])


def q_campbell_loop(model, speeds, count: int = 8) -> np.ndarray:
    return np.array([eigen(model, float(w), modes=count).eigenvalues.imag for w in speeds])


def q_critical(model, max_speed: float) -> np.ndarray:
    return np.asarray(critical_speeds(model, max_speed=max_speed).speeds)


def q_unbalance_harmonic(model, speeds, node: str, me: float, probe: str):
    """(X, Y) at ``probe`` via ``rotordtf.analysis.harmonic.unbalance`` (no peak refinement)."""
    from rotordtf.analysis import harmonic
    from rotordtf.analysis.locations import node_location
    from rotordtf.model.loads import Unbalance

    res = harmonic.unbalance(model, np.asarray(speeds, float), [node_location(model, probe)],
                             unbalances=[Unbalance(node=node, me=me)], refine=False)
    d = res.responses[0].disp[:, 0]
    return d[:, 0], d[:, 2]


def unbalance_system(model, speeds) -> System:
    rmax = max(abs(r.ratio) for r in model.rotors)
    w = float(np.max(np.abs(speeds)))
    return System(model, 1.05 * w, 1.05 * rmax * w)


def q_unbalance_direct(model, speeds, node: str, me: float, probe: str, system: System | None = None):
    """(X, Y) at ``probe``: the engine's fast path, ``System.band`` in chunks, one banded
    LU + solve per speed.  Unbalance on a rotor of ratio r: w = r Ω, force
    ``me w^2 [1, 0, -j, 0]``."""
    from rotordtf.dtf import banded

    speeds = np.asarray(speeds, float)
    sysm = unbalance_system(model, speeds) if system is None else system
    ratio = model.rotors[model.node_rotor(node)].ratio
    w = ratio * speeds
    base = sysm.load_vector(node, me * np.array([1, 0, -1j, 0]))
    d = sysm._dofs(sysm.node_index[probe])  # noqa: SLF001 - probe unknowns
    keep = sysm.reduced[d]
    X = np.empty(len(speeds), complex)
    Y = np.empty_like(X)
    for a in range(0, len(speeds), CHUNK):
        ab = sysm.band(1j * w[a:a + CHUNK], speeds[a:a + CHUNK])
        for i in range(len(ab)):
            x = banded.factor(ab[i], sysm.kl, sysm.ku).solve(w[a + i] ** 2 * base)
            X[a + i], Y[a + i] = x[keep[0]], x[keep[2]]
    sc = sysm.unknown_scale[d]
    return X / sc[0], Y / sc[2]
