"""The compiled ``Q`` of :mod:`loopsqueal.loop._open_loop_kernel` against the numpy formulation.

Reference: :func:`loopsqueal.loop.algebra.open_loop_matrices` (``B = -Y_nn^-1 Y_nt`` by LAPACK,
``E = Y_tt + Y_tn B``, ``Q = K1 E + K2c B``, thesis eqs 6.29, 7.33-7.42) and, independently of both,
``Q`` written out from its definition with an explicit inverse on one contact pair.

Tolerance: 1e-13 of ``max |Q|``. The kernel eliminates and sums in another order than LAPACK and
BLAS, so the two agree to rounding (measured: ~2e-15 on random mobilities of one to four contacts)
and not to the bit; the random ``Y_nn`` here have condition numbers up to ~1e3, which the margin of
~50 covers.
"""

from __future__ import annotations

import numpy as np
import pytest

from loopsqueal.loop._open_loop_kernel import MAX_CONTACTS, open_loop_q
from loopsqueal.loop.algebra import normal_indices, open_loop_matrices, tangential_indices


def _random(rng, n, n_c, block_k1=True):
    y = rng.normal(size=(n, 4 * n_c, 4 * n_c)) + 1j * rng.normal(size=(n, 4 * n_c, 4 * n_c))
    k1 = rng.normal(size=(3 * n_c, 3 * n_c))
    if block_k1:  # the loop's own K1 is block-diagonal (one 3x3 block per contact)
        k1 *= np.kron(np.eye(n_c), np.ones((3, 3)))
    return y, k1, rng.normal(size=(n_c, 3))


@pytest.mark.parametrize("n_c", [1, 2, 3, 4, MAX_CONTACTS])
@pytest.mark.parametrize("block_k1", [True, False])
def test_equals_the_numpy_formulation(n_c, block_k1):
    rng = np.random.default_rng(10 + n_c)
    y, k1, k2 = _random(rng, 40, n_c, block_k1)
    q = open_loop_q(y, k1, k2)
    ref = open_loop_matrices(y, k1, k2)[2]
    assert q.shape == ref.shape == (40, 3 * n_c, 3 * n_c)
    np.testing.assert_allclose(q, ref, rtol=0, atol=1e-13 * np.abs(ref).max())


def test_two_contacts_from_the_definition():
    """``Q = K1 (Y_tt - Y_tn Y_nn^-1 Y_nt) - K2c Y_nn^-1 Y_nt`` with ``Y_nn^-1`` by the 2x2 adjugate."""
    rng = np.random.default_rng(3)
    y, k1, k2 = _random(rng, 5, 2)
    t, n = tangential_indices(2), normal_indices(2)
    k2c = np.zeros((6, 2))
    k2c[0:3, 0], k2c[3:6, 1] = k2[0], k2[1]
    q = open_loop_q(y, k1, k2)
    for p in range(5):
        ynn = y[p][np.ix_(n, n)]
        inv = np.array([[ynn[1, 1], -ynn[0, 1]], [-ynn[1, 0], ynn[0, 0]]]) / (
            ynn[0, 0] * ynn[1, 1] - ynn[0, 1] * ynn[1, 0]
        )
        x = inv @ y[p][np.ix_(n, t)]
        want = k1 @ (y[p][np.ix_(t, t)] - y[p][np.ix_(t, n)] @ x) - k2c @ x
        np.testing.assert_allclose(q[p], want, rtol=0, atol=1e-13 * np.abs(want).max())


def test_pivoting_on_a_zero_leading_entry():
    """``Y_nn = [[0, 1], [1, 0]]``: elimination without a row exchange would divide by zero."""
    rng = np.random.default_rng(4)
    y, k1, k2 = _random(rng, 3, 2)
    n = normal_indices(2)
    y[:, n[0], n[0]] = 0.0
    y[:, n[1], n[1]] = 0.0
    y[:, n[0], n[1]] = y[:, n[1], n[0]] = 1.0
    ref = open_loop_matrices(y, k1, k2)[2]
    np.testing.assert_allclose(open_loop_q(y, k1, k2), ref, rtol=0, atol=1e-13 * np.abs(ref).max())


def test_singular_and_non_finite_mobilities_behave_as_numpy():
    rng = np.random.default_rng(5)
    for n_c in (1, 2):
        y, k1, k2 = _random(rng, 4, n_c)
        singular = y.copy()
        singular[2][np.ix_(normal_indices(n_c), normal_indices(n_c))] = 0.0
        with pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
            open_loop_matrices(singular, k1, k2)
        with pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
            open_loop_q(singular, k1, k2)
        bad = y.copy()
        bad[1, 0, 0] = np.nan
        with np.errstate(invalid="ignore"):
            ref = open_loop_matrices(bad, k1, k2)[2]
            got = open_loop_q(bad, k1, k2)
        np.testing.assert_array_equal(np.isnan(got), np.isnan(ref))


def test_more_contacts_than_compiled_and_empty_grids():
    rng = np.random.default_rng(6)
    y, k1, k2 = _random(rng, 2, MAX_CONTACTS + 1)
    np.testing.assert_array_equal(open_loop_q(y, k1, k2), open_loop_matrices(y, k1, k2)[2])
    y, k1, k2 = _random(rng, 0, 2)
    assert open_loop_q(y, k1, k2).shape == (0, 6, 6)


def test_the_loop_uses_it_on_a_study_case():
    """A drawn Sprinter loop (two contacts, tabulated track): ``open_loop`` against the numpy ``Q`` of
    its own mobility, and ``open_loop_at`` off the axis (the rail frozen at ``j |Im s|``)."""
    from loopsqueal.loop.case import CASE_DIR
    from loopsqueal.studies import load_uncertain_case
    from loopsqueal.studies.batch_contacts import build_contacts
    from loopsqueal.studies.evaluate import build_loop, load_context

    case = load_uncertain_case(CASE_DIR / "sprinter-check-rail.toml")
    ctx = load_context(case, None)
    det = case.case_dict(case.sample(3, 0))
    v0 = float(det["loop"]["v0_m_s"])
    loop = build_loop(ctx.wheel, build_contacts([det], [v0])[0], v0, rail=ctx.rail)
    f = np.linspace(300.0, 6000.0, 97)
    ref = open_loop_matrices(loop.mobility(f), loop.k1, loop.k2c_vectors)[2]
    np.testing.assert_allclose(loop.open_loop(f), ref, rtol=0, atol=1e-13 * np.abs(ref).max())
    s = -30.0 + 2j * np.pi * f[:5]
    ref_s = open_loop_matrices(loop.mobility_at(s, frozen_rail=True), loop.k1, loop.k2c_vectors)[2]
    got = loop.open_loop_at(s, frozen_rail=True)
    np.testing.assert_allclose(got, ref_s, rtol=0, atol=1e-13 * np.abs(ref_s).max())
