"""Transfer matrices of non-uniform spans: fundamental matrix of ``x' = A(z, s) x`` (method.md §4).

Two integrators over ``n`` equal steps of a span, in the span's scaled
variables (one reference EI):

- ``midpoint``: the classic step approximation, a uniform sub-span with the
  properties at each step's middle (second order in the step);
- ``magnus``: fourth-order Magnus with two Gauss points per step,
  ``Ω = h/2 (A1 + A2) + √3/12 h² [A2, A1]`` (fourth order, exact for uniform
  spans).

The section along the span is a function ``section_at(z) -> Section`` of the
absolute position (m).  Both use the physical-state form, valid for
tapers (no derivative of EI appears), unlike the η form of method.md §3.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .expm import expm
from .segment import Section, scaled_exponent, state_scale

_G = np.sqrt(3) / 6


def _step_exponents(s, spin, section_at: Callable[[float], Section], z0: float, length: float,
                    steps: int, method: str, ei_ref: float) -> list[np.ndarray]:
    h = 1.0 / steps
    out = []
    for k in range(steps):
        if method == "midpoint":
            sec = section_at(z0 + (k + 0.5) * h * length)
            out.append(h * scaled_exponent(s, spin, sec, length, ei_ref))
        elif method == "magnus":
            a1 = scaled_exponent(s, spin, section_at(z0 + (k + 0.5 - _G) * h * length), length, ei_ref)
            a2 = scaled_exponent(s, spin, section_at(z0 + (k + 0.5 + _G) * h * length), length, ei_ref)
            out.append(0.5 * h * (a1 + a2) + (np.sqrt(3) / 12) * h * h * (a2 @ a1 - a1 @ a2))
        else:
            raise ValueError(f"unknown integrator '{method}' (expected 'magnus' or 'midpoint')")
    return out


def varying_transfer(s, spin, section_at: Callable[[float], Section], z0: float, length: float,
                     steps: int, method: str = "magnus") -> np.ndarray:
    """Physical transfer matrix ``x(z0 + length) = T x(z0)`` of a non-uniform span: (..., 8, 8)."""
    ref = section_at(z0 + 0.5 * length)
    phis = expm(np.stack(_step_exponents(s, spin, section_at, z0, length, steps, method, ref.ei)))
    t = phis[0]
    for phi in phis[1:]:
        t = phi @ t
    sc = state_scale(ref, length)
    return t * (1.0 / sc)[:, None] * sc[None, :]


def steps_for_tolerance(s_max: complex, spin: float, section_at, z0: float, length: float,
                        tol: float, method: str = "magnus", start: int = 2, limit: int = 4096) -> int:
    """Smallest power-of-two step count whose transfer matrix at ``s_max`` agrees
    with twice as many steps to ``tol`` (relative, max norm)."""
    n = start
    t = varying_transfer(np.array([s_max]), spin, section_at, z0, length, n, method)
    while n < limit:
        t2 = varying_transfer(np.array([s_max]), spin, section_at, z0, length, 2 * n, method)
        if np.max(np.abs(t2 - t)) <= tol * np.max(np.abs(t2)):
            return 2 * n
        n, t = 2 * n, t2
    return n
