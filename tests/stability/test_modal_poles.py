"""Tests of loopsqueal.stability._modal_poles: the rigid-rail loop as diagonal wheel + low-rank coupling."""

from __future__ import annotations

import numpy as np
import pytest
from random_loops import random_loop

from loopsqueal.loop.statespace import closed_loop_state_matrix
from loopsqueal.stability._modal_poles import low_rank_loop, rigid_mode_index
from loopsqueal.stability.poles import dominant_modes


@pytest.mark.parametrize("seed", range(8))
def test_small_matrix_determinant_equals_quadratic_pencil_determinant(seed):
    """Matrix determinant lemma: ``det(D + V M) = det D det S``, with ``s^2 I - s C + K`` read off the
    reduced state matrix ``A = [[0, I], [-K, C]]`` (second construction). Off the poles, both sides in
    log form; 1e-9 relative: ``log det`` of ~40 x 40 matrices with entries spread over 1e6."""
    loop = random_loop(seed)
    a = closed_loop_state_matrix(loop)
    n = loop.n_modes
    k, c = -a[n:, :n], a[n:, n:]
    lr = low_rank_loop(loop)
    s = np.array([-20.0 + 2j * np.pi * 700.0, 5.0 + 2j * np.pi * 3100.0, -1.0 + 2j * np.pi * 4999.0])
    for si in s:
        sign_big, log_big = np.linalg.slogdet(si**2 * np.eye(n) - si * c + k)
        d = lr.d(np.array([si]))[0]
        sign_small, log_small = np.linalg.slogdet(lr.small(np.array([si]))[0])
        lhs = np.log(sign_big) + log_big
        rhs = np.sum(np.log(d)) + np.log(sign_small) + log_small
        # compare on the unit circle: log branches differ by 2 pi j
        assert abs(np.exp(lhs - rhs) - 1.0) < 1e-9  # rounding of the determinants (see docstring)


@pytest.mark.parametrize("seed", range(12))
def test_mode_index_equals_dominant_mode_of_full_eigenvector(seed):
    """The null vector of the small matrix gives the same dominant wheel mode as the eigenvectors of
    the full ``2 n`` state matrix (second method: ``numpy.linalg.eig`` + energy share)."""
    loop = random_loop(seed)
    lam, vec = np.linalg.eig(closed_loop_state_matrix(loop))
    up = lam.imag > 0
    w = 2.0 * np.pi * loop.wheel_freq_hz
    expected = dominant_modes(vec[:, up], loop.n_modes, w)
    np.testing.assert_array_equal(rigid_mode_index(loop, lam[up]), expected)
