"""The argument-principle counter on functions with known zeros, placed where they are hard to see."""

import numpy as np
import pytest

from rotordtf.analysis import nep


class Scalar:
    """``M(z) = exp(g z) Π (z - z_k)`` as a 1×1 matrix function (only ``logdet`` is used)."""

    n = 1

    def __init__(self, zeros, growth=0.0):
        self.zeros = np.asarray(zeros, complex)
        self.growth = complex(growth)

    def logdet(self, z):
        z = np.atleast_1d(z)
        f = self.growth * z + np.sum(np.log(z[:, None] - self.zeros[None, :]), axis=1)
        return f.real + 1j * np.angle(np.exp(1j * f.imag))


BOX = nep.Box(-1.0, 1.0, 1e-6, 1.0)


@pytest.mark.parametrize("gap", [1e-2, 1e-4, 1e-7])
def test_zeros_hugging_every_edge_are_counted_inside_or_outside(gap):
    rng = np.random.default_rng(3)
    inside, outside = [], []
    for _ in range(6):  # one just inside and one just outside each edge, at random places along it
        t = rng.uniform(-0.9, 0.9)
        u = rng.uniform(0.1, 0.9)
        inside += [complex(t, 1 - gap), complex(1 - gap, u), complex(-1 + gap, u), complex(t, 1e-6 + gap)]
        outside += [complex(t, 1 + gap), complex(1 + gap, u), complex(-1 - gap, u), complex(t, 1e-6 - gap)]
    zeros = inside + outside
    assert nep.ContourCounter(Scalar(zeros, growth=8 - 5j)).count(BOX) == len(inside)


def test_a_tight_cluster_near_the_top_edge_counts_with_multiplicity():
    zeros = [0.3 + 0.999j, 0.3 + 0.999j, 0.3001 + 0.9991j, 0.3 + 1.0005j, -0.5 + 0.5j]
    assert nep.ContourCounter(Scalar(zeros)).count(BOX) == 4


def test_a_zero_on_the_edge_is_reported_not_miscounted():
    with pytest.raises(nep.RootOnContour):
        nep.ContourCounter(Scalar([0.1234 + 1.0j, 0.2 + 0.3j])).count(BOX)
