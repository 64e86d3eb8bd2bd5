"""Tests of loopsqueal.stability._small_eigvals: the compiled small-matrix eigensolver.

References: mpmath's eigenvalues at 40 digits (``mpmath.eig``, an independent QR code in extended
precision) on the study's loop matrices and on unfriendly ones, and LAPACK (``numpy.linalg.eigvals``)
on random matrices.

Tolerances. Both solvers are backward stable: each set is exact for a matrix within ``c n eps ||A||``
of ``A`` (Golub & Van Loan, section 7.5.6), so a well-separated eigenvalue is off by at most that
times its condition number. Compared as matched sets, relative to the largest eigenvalue: 1e-13 is
about 100 eps -- room for the order n = 8 and the random matrices' modest condition numbers, far
below any change the criteria could see (they resolve moves of half an eigenvalue). A defective
eigenvalue of multiplicity k moves by ``eps^(1/k)``: the Jordan-block test allows that.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from loopsqueal.loop import build_loop
from loopsqueal.loop.case import CASE_DIR
from loopsqueal.stability._small_eigvals import MAX_ORDER, MIN_BATCH, eigvals
from loopsqueal.stability.grid import mode_aware_grid
from loopsqueal.studies import load_uncertain_case
from loopsqueal.studies.batch_contacts import build_contacts
from loopsqueal.studies.evaluate import load_context

BACKWARD = 1e-13  # relative to the largest eigenvalue (module docstring)


def _set_distance(x, y):
    """Largest distance from an eigenvalue of each row of ``x`` to the nearest of the same row of ``y``,
    both ways (the Hausdorff distance of the two sets), shape (k,)."""
    d = np.abs(x[:, :, None] - y[:, None, :])
    return np.maximum(d.min(axis=2).max(axis=1), d.min(axis=1).max(axis=1))


def _mpmath_eigvals(a) -> np.ndarray:
    mpmath.mp.dps = 40
    values = mpmath.eig(mpmath.matrix(a.tolist()), left=False, right=False)
    return np.array([complex(v) for v in values])


def _study_matrices(name: str, cases=range(3), points_per_mode: int = 4):
    """Q of the first cases of a bundled study on their seed grids (the matrices the studies solve)."""
    case = load_uncertain_case(CASE_DIR / f"{name}.toml")
    ctx = load_context(case, None)
    dets = [case.case_dict(case.sample(i, 0)) for i in cases]
    v0 = np.array([d["loop"]["v0_m_s"] for d in dets])
    out = []
    for contacts, speed in zip(build_contacts(dets, v0), v0, strict=True):
        loop = build_loop(ctx.wheel, contacts, float(speed), rail=ctx.rail)
        f = mode_aware_grid(loop, ctx.band_hz, points_per_mode=points_per_mode, background_points=100)
        out.append(loop.open_loop(f))
    return np.concatenate(out)


@pytest.mark.parametrize("order", range(1, MAX_ORDER + 1))
def test_random_matrices_match_lapack(order):
    """Random complex matrices of every order handled: the same eigenvalue sets as LAPACK."""
    rng = np.random.default_rng(order)
    a = rng.standard_normal((400, order, order)) + 1j * rng.standard_normal((400, order, order))
    mine, lapack = eigvals(a), np.linalg.eigvals(a)
    assert mine.shape == lapack.shape == (400, order)
    scale = np.abs(lapack).max(axis=1)
    assert np.all(_set_distance(mine, lapack) <= BACKWARD * scale)


@pytest.mark.parametrize("name", ["sprinter-check-rail", "sirio-two-contact-inner", "sirio-inner-1445"])
def test_study_matrices_match_lapack_and_mpmath(name):
    """The loop matrices of the bundled studies (mixed units: the spin rows ~1e-6 of the force rows):
    the same sets as LAPACK on all of them, and on the twenty where the two differ most each solver is
    as close to mpmath's 40-digit eigenvalues as the other (within 4x of LAPACK's own error, or of
    the backward bound when LAPACK is exact): ill-conditioned eigenvalues of a non-normal Q are off
    by ~1e-10 of themselves in both (condition x eps), and nothing here is worse than LAPACK."""
    q = _study_matrices(name)
    mine, lapack = eigvals(q), np.linalg.eigvals(q)
    scale = np.abs(lapack).max(axis=1)
    dist = _set_distance(mine, lapack)
    assert np.all(dist <= BACKWARD * scale)
    for k in np.argsort(dist / scale)[-20:]:
        ref = _mpmath_eigvals(q[k])
        err_mine = _set_distance(mine[k][None], ref[None])[0]
        err_lapack = _set_distance(lapack[k][None], ref[None])[0]
        assert err_mine <= max(4.0 * err_lapack, BACKWARD * scale[k])


def _stack(a, copies: int = MIN_BATCH):
    """``copies`` copies of one matrix: a stack the compiled path takes (at least MIN_BATCH)."""
    return np.repeat(np.asarray(a, dtype=complex)[None], copies, axis=0)


def _cyclic(n: int):
    return np.roll(np.eye(n), 1, axis=0)


_TRIANGULAR = np.triu(np.arange(1.0, 37.0).reshape(6, 6))
_JORDAN_MOVE = 10.0 * np.finfo(float).eps ** 0.25
_GRADE = np.diag(10.0 ** np.arange(0, 18, 3))
_ROTATION = np.linalg.qr(np.random.default_rng(7).standard_normal((6, 6)))[0]
_GRADED = _GRADE @ _ROTATION @ np.diag(np.arange(1.0, 7.0)) @ _ROTATION.T @ np.linalg.inv(_GRADE)


@pytest.mark.parametrize(
    ("label", "matrix", "exact", "tolerance"),
    [
        # the cyclic shift: eigenvalues the n-th roots of unity, all of modulus 1; Wilkinson's shift is 0
        # on it and the plain iteration stalls (the exceptional shift is what converges)
        ("cyclic permutation", _cyclic(6), np.exp(2j * np.pi * np.arange(6) / 6), BACKWARD),
        ("zero", np.zeros((6, 6)), np.zeros(6), 0.0),
        ("identity times 3-2j", (3 - 2j) * np.eye(5), np.full(5, 3 - 2j), BACKWARD),
        ("upper triangular", _TRIANGULAR, np.diag(_TRIANGULAR), BACKWARD),
        # a 4 x 4 Jordan block of eigenvalue 2: a perturbation eps moves it by eps^(1/4) ~ 1.2e-4
        ("Jordan block", 2.0 * np.eye(4) + np.eye(4, k=1), np.full(4, 2.0), _JORDAN_MOVE),
        # graded: a dense symmetric matrix of eigenvalues 1..6 with its rows and columns scaled over 15
        # decades (a similarity: the same eigenvalues); balancing undoes it, without it the small
        # entries would be lost in the large ones' rounding
        ("graded similarity", _GRADED, np.arange(1.0, 7.0), BACKWARD),
    ],
)
def test_unfriendly_matrices(label, matrix, exact, tolerance):
    """Matrices with closed-form eigenvalues on which QR codes are known to struggle (see each case)."""
    got = eigvals(_stack(matrix))
    scale = max(np.abs(exact).max(), 1.0)
    assert np.all(_set_distance(got, np.tile(exact, (got.shape[0], 1))) <= tolerance * scale), label


def test_fallback_to_lapack_when_the_iteration_is_stopped():
    """With no sweep allowed every matrix that needs one goes to LAPACK: the result is LAPACK's, bit for
    bit (a triangular matrix needs none and is read off its diagonal)."""
    rng = np.random.default_rng(5)
    a = rng.standard_normal((20, 6, 6)) + 1j * rng.standard_normal((20, 6, 6))
    a[3] = np.triu(a[3])
    got = eigvals(a, sweeps_per_order=0)
    lapack = np.linalg.eigvals(a)
    full = np.arange(20) != 3
    assert np.array_equal(got[full], lapack[full])
    assert np.allclose(np.sort_complex(got[3]), np.sort_complex(np.diag(a[3])), rtol=0.0, atol=0.0)


@pytest.mark.parametrize(
    ("label", "a"),
    [
        ("real input", np.arange(9.0 * MIN_BATCH).reshape(MIN_BATCH, 3, 3)),
        ("fewer than MIN_BATCH", np.ones((MIN_BATCH - 1, 3, 3), dtype=complex) + np.eye(3)),
        ("larger than MAX_ORDER", np.ones((MIN_BATCH, MAX_ORDER + 1, MAX_ORDER + 1), dtype=complex)),
        ("one matrix", np.eye(4, dtype=complex) + 1j),
    ],
)
def test_inputs_numpy_handles_give_numpy_results(label, a):
    """Outside the compiled path the result is numpy's own, dtype and order included."""
    got, ref = eigvals(a), np.linalg.eigvals(a)
    assert got.dtype == ref.dtype and np.array_equal(got, ref), label


def test_shapes_and_errors_as_numpy():
    """Leading dimensions are kept; an empty stack gives an empty result; non-finite input raises
    numpy's LinAlgError (the same message)."""
    rng = np.random.default_rng(2)
    a = rng.standard_normal((3, 4, 5, 5)) + 1j * rng.standard_normal((3, 4, 5, 5))
    got = eigvals(a)
    assert got.shape == (3, 4, 5)
    lapack = np.linalg.eigvals(a).reshape(-1, 5)
    assert np.all(_set_distance(got.reshape(-1, 5), lapack) <= BACKWARD * np.abs(lapack).max(axis=1))
    assert eigvals(np.zeros((0, 6, 6), dtype=complex)).shape == (0, 6)
    bad = _stack(np.eye(6))
    bad[2, 1, 1] = np.nan
    with pytest.raises(np.linalg.LinAlgError) as mine:
        eigvals(bad)
    with pytest.raises(np.linalg.LinAlgError) as ref:
        np.linalg.eigvals(bad)
    assert str(mine.value) == str(ref.value)
