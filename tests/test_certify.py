"""Speed-interval certificates (analysis/certify.py) on functions whose zeros move on known paths."""

import numpy as np
import pytest

from rotordtf.analysis import certify, nep

BOX = nep.Box(-1.0, 1.0, 1e-6, 1.0)
EPS = 1e-7


class Moving:
    """A stand-in for ``System``: det M(z, Ω) = exp(g z) Π (z − z_k(Ω)), zeros given as functions of Ω."""

    def __init__(self, paths, growth=6 - 4j):
        self.paths, self.growth, self.n = paths, growth, 1

    def logdet(self, s, speed):
        s = np.atleast_1d(s)
        w = float(np.real(np.atleast_1d(speed)[0]))
        zk = np.array([p(w) for p in self.paths], complex)
        f = self.growth * s + np.sum(np.log(s[:, None] - zk[None, :]), axis=1)
        return f.real + 1j * np.angle(np.exp(1j * f.imag))


def still(z):
    return lambda w: z


def dip(w):
    """A zero that comes down through the top edge and goes back up, inside the box for 0.4 < Ω < 0.6."""
    return 0.2 + (1.0 + 2.0 * (w - 0.4) * (w - 0.6)) * 1j


def ends(system, wa, wb):
    a = certify.sample(system, BOX, wa, EPS)
    b = certify.sample(system, BOX, wb, EPS, grid=a)
    return a, b


def test_a_zero_that_enters_and_leaves_between_the_two_counts_is_not_certified():
    system = Moving([still(0.1 + 0.5j), still(-0.3 + 0.2j), dip])
    a, b = ends(system, 0.0, 1.0)
    assert a.count == b.count == 2  # the counts at the ends cannot see it ...
    tracked = [(z, 0, z, 0) for z in (0.1 + 0.5j, -0.3 + 0.2j)]
    assert not certified(system, a, b, tracked)  # ... the certificate does
    # and on pieces of the interval away from the dip it certifies
    assert certified(system, *ends(system, 0.0, 0.2), tracked)
    assert certified(system, *ends(system, 0.8, 1.0), tracked)


def certified(system, a, b, tracked):
    return certify.certified(system, a, b, tracked, EPS)


def test_tracked_zeros_crossing_an_edge_are_deflated_and_certified():
    def rise(w):  # crosses the top edge at Ω = 0.5
        return 0.4 + (0.8 + 0.4 * w) * 1j

    system = Moving([still(0.1 + 0.5j), rise])
    a, b = ends(system, 0.0, 1.0)
    assert (a.count, b.count) == (2, 1)
    tracked = [(0.1 + 0.5j, 0, 0.1 + 0.5j, 0), (rise(0.0), 0.4j, rise(1.0), 0.4j)]
    assert certified(system, a, b, tracked)
    # without its deflation the crossing is (rightly) not certified
    assert not certified(system, a, b, tracked[:1])


@pytest.mark.parametrize("speed_b", [0.05, 0.3])
def test_slow_untracked_motion_far_from_the_edges_is_certified(speed_b):
    system = Moving([lambda w: 0.1 + 0.4j + 0.05 * w, still(-0.5 + 0.6j)])
    a, b = ends(system, 0.0, speed_b)
    assert certified(system, a, b, [])


def test_rates_from_three_grid_values_are_exact_for_quadratics():
    speeds = np.array([0.0, 1.0, 3.0, 4.0])
    lam = {k: complex(2 * w * w - w + 1, w) for k, w in enumerate(speeds)}
    for k, w in enumerate(speeds):
        assert certify.rate(speeds, lam, k) == pytest.approx(complex(4 * w - 1, 1), abs=1e-12)
    assert certify.rate(speeds, {0: 1j}, 0) is None
