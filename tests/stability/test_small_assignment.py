"""Tests of loopsqueal.stability._small_assignment: least-cost assignments by subset recursion.

Reference: scipy's ``linear_sum_assignment`` (the Jonker-Volgenant shortest augmenting path, an
independent exact method). The assignments are compared by their total cost -- where several are
optimal the two may pick different ones -- to 1e-12 relative: both sum the same six to ten costs,
in different orders (a few ulps).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from loopsqueal.stability._small_assignment import MAX_ORDER, assign


def _scipy_costs(cost):
    return np.array([c[linear_sum_assignment(c)].sum() for c in cost])


def _costs(cost, perm):
    return np.take_along_axis(cost, perm[:, :, None], axis=2)[:, :, 0].sum(axis=1)


@pytest.mark.parametrize("order", [1, 2, 3, 6, 8, MAX_ORDER, MAX_ORDER + 1])
def test_least_cost_as_scipy(order):
    """Random costs of every size handled here and one beyond (scipy's path): permutations of least
    total cost."""
    rng = np.random.default_rng(order)
    cost = rng.exponential(size=(300, order, order))
    perm = assign(cost)
    assert perm.shape == (300, order)
    assert np.all(np.sort(perm, axis=1) == np.arange(order))  # permutations
    ref = _scipy_costs(cost)
    assert np.allclose(_costs(cost, perm), ref, rtol=1e-12, atol=0.0)


def test_ties_and_structured_costs():
    """Unfriendly costs: all equal (every permutation optimal), integer costs with many ties, and the
    tracking's own shape (distances of eigenvalues, two of them repeated): still of least cost."""
    rng = np.random.default_rng(3)
    equal = np.ones((5, 6, 6))
    ties = rng.integers(0, 3, size=(200, 6, 6)).astype(float)
    ev_old = rng.standard_normal((50, 6)) + 1j * rng.standard_normal((50, 6))
    ev_old[:, 1] = ev_old[:, 0]
    ev_new = ev_old + 0.3 * (rng.standard_normal((50, 6)) + 1j * rng.standard_normal((50, 6)))
    dist = np.abs(ev_new[:, None, :] - ev_old[:, :, None])
    for cost in (equal, ties, dist):
        perm = assign(cost)
        assert np.all(np.sort(perm, axis=1) == np.arange(cost.shape[1]))
        assert np.allclose(_costs(cost, perm), _scipy_costs(cost), rtol=1e-12, atol=0.0)


def test_non_finite_costs_go_to_scipy_and_bad_shapes_are_refused():
    """An infinite cost (a forbidden pair) is scipy's to handle; a non-square stack is an error."""
    cost = np.ones((2, 3, 3))
    cost[:, 0, 0] = np.inf
    perm = assign(cost)
    assert np.all(perm[:, 0] != 0)
    with pytest.raises(ValueError, match="expected"):
        assign(np.ones((2, 3, 4)))
