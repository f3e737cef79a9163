"""Undamped synchronous critical speeds (``rotordtf critical``).

A critical speed is a reference speed ``Ω`` at which ``j r Ω`` is an
eigenvalue of the undamped system at speed ``Ω``, ``r`` the speed ratio of
the synchronising rotor (every rotor turns at its own ratio × Ω).  The zeros
of ``Ω ↦ det M(j r Ω, Ω)`` are found in the complex Ω-plane box

    h ≤ Re Ω ≤ Ω_max,   |Im Ω| ≤ 0.1 Ω_max,    h = 1e-6 Ω_max,

by the same verified contour solver as the eigenvalues; the real ones are
the critical speeds.  Bearing damping is dropped (stiffness kept, including
cross-coupling).  Each is labelled by the whirl of its mode shape relative to
the synchronising rotor's spin, never by the sign of ``s``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..dtf.system import System
from . import guess, nep
from .eigen import classify, first_estimate
from .functions import SyncFunction

DEFAULT_COUNT = 4
#: |Im Ω| / |Ω| below this is a real (physical) critical speed
REAL_TOL = 1e-7


@dataclass
class CriticalResult:
    """Undamped synchronous critical speeds (rad/s, reference speed) and their whirl."""

    speeds: np.ndarray
    whirl: list[str]
    whirl_indicator: np.ndarray
    shapes: np.ndarray  #: (n, unknowns) physical mode vectors at each critical speed
    sync_rotor: str
    max_speed: float
    system: System = field(repr=False)
    warnings: list[str] = field(default_factory=list)

    @property
    def speeds_rpm(self) -> np.ndarray:
        return self.speeds * 60 / (2 * np.pi)


def _box(w: float) -> nep.Box:
    return nep.Box(1e-6 * w, w, -0.1 * w, 0.1 * w)


def _system(model, w: float, ratio: float) -> System:
    rmax = max(abs(r.ratio) for r in model.rotors)
    return System(model, 1.2 * abs(ratio) * w, 1.2 * rmax * w, damped=False)


def _range_for(model, ratio: float, count: int) -> tuple[float, System]:
    """A speed range holding about ``count`` zeros, and its System: grows ×2 from a
    low estimate until the estimates (or the exact count) reach ``count``; the
    range then ends midway between the ``count``-th estimate and the next."""
    w = 10 * first_estimate(model)
    for _ in range(40):
        system = _system(model, w, ratio)
        est = guess.sync_estimates(system, ratio)[0]
        est = est[(est.real > 1e-6 * w) & (est.real <= w) & (np.abs(est.imag) <= 0.1 * w)]
        if len(est) > count:
            return 0.5 * (est[count - 1].real + est[count].real), system
        if nep.ContourCounter(SyncFunction(system, ratio)).count(_box(w)) >= count:
            return w, system
        w *= 2.0
    return w, system


def _from_estimates(fn: SyncFunction, box: nep.Box) -> list[nep.Zero] | None:
    """Zeros in ``box`` by Newton from the quadratic model's estimates, accepted only
    if the exact count of ``box`` agrees; None (use the contour solver) otherwise."""
    est, x0 = guess.sync_estimates(fn.system, fn.ratio)
    sel = (est.real >= 0.5 * box.x0) & (est.real <= 1.05 * box.x1) & (np.abs(est.imag) <= 1.05 * box.y1)
    if not sel.any():
        return None
    z, _, ok = nep.newton_batch(fn, est[sel], x0[:, sel])
    z = z[ok & np.isfinite(z)]
    z = z[np.array([box.contains(complex(v)) for v in z], bool)]
    zeros = []
    for g in nep.cluster(z, 1e-8 * box.x1):
        zc = complex(np.mean(z[g]))
        if len(g) > 1:
            r = 1e-6 * abs(zc)
            if nep.circle_count(fn, zc, r, nep.circle_samples(fn, zc, r, 16)[2]) != len(g):
                return None
        zeros.append(nep.Zero(zc, len(g), np.empty((fn.n, 0))))
    try:
        if nep.ContourCounter(fn).count(box) != sum(zr.multiplicity for zr in zeros):
            return None
    except (nep.RootOnContour, nep.SearchFailed):
        return None
    for zr in zeros:
        zr.vectors, zr.residual = nep.null_space(fn, zr.z, zr.multiplicity)
    return sorted(zeros, key=lambda zr: zr.z.real)


def critical_speeds(model, max_speed: float | None = None, sync_rotor: str | None = None,
                    count: int | None = None) -> CriticalResult:
    """Undamped synchronous critical speeds of ``model`` up to ``max_speed`` (rad/s).

    ``sync_rotor`` names the rotor whose speed the excitation follows
    (default: the first).  Without ``max_speed`` the range grows by ×2 until
    it holds ``count`` (default 4) zeros.
    """
    names = [r.name for r in model.rotors]
    name = names[0] if sync_rotor is None else sync_rotor
    if name not in names:
        raise ValueError(f"unknown rotor '{name}' (rotors: {', '.join(names)})")
    ratio = model.rotors[names.index(name)].ratio
    if any(getattr(b, "table", None) is not None for b in [*model.bearings, *model.intershaft_bearings]):
        from .critical_tables import critical_speeds_tabulated  # tables: searched piece by piece

        return critical_speeds_tabulated(model, max_speed, sync_rotor, count)
    if max_speed is None:
        w, system = _range_for(model, ratio, DEFAULT_COUNT if count is None else count)
    else:
        w = float(max_speed)
        system = _system(model, w, ratio)
    fn = SyncFunction(system, ratio)
    zeros = _from_estimates(fn, _box(w))
    if zeros is None:
        zeros = nep.find_zeros(fn, _box(w))
    speeds, words, inds, shapes, warnings = [], [], [], [], []
    for zr in zeros:
        if abs(zr.z.imag) > REAL_TOL * abs(zr.z):
            continue
        # s = j r Ω: the mode turns with the sync rotor's spin when indicator · sign(r) > 0,
        # and forward is that rotor's spin sense
        vecs, ws, ins = classify(system, zr, 1.0)
        for vec, word, ind in zip(vecs, ws, ins):
            speeds.append(zr.z.real)
            words.append(word)
            inds.append(ind)
            shapes.append(vec)
    order = np.argsort(speeds, kind="stable")
    return CriticalResult(
        speeds=np.array(speeds)[order],
        whirl=[words[i] for i in order],
        whirl_indicator=np.array(inds)[order] if inds else np.empty(0),
        shapes=np.array(shapes)[order] if shapes else np.empty((0, len(system.keep))),
        sync_rotor=name,
        max_speed=w,
        system=system,
        warnings=warnings,
    )
