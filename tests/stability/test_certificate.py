"""The frequency criteria cannot silently miss: the adaptive grid against a ten times finer grid, and
every sign change in stored data accounted for.

References: (1) the characteristic loci crossings on a grid ten times denser than the starting grid
(ten times the points per resonance and the background), evaluated as stored data -- an independent
sampling of the same exact loci; every crossing it finds that can matter (modulus >= 0.5) must be
found by the adaptive grid, at the same frequency. (2) On stored data, every sign change of
``Im lambda_max`` between grid points is either a reported crossing or a rejected candidate with its
reason, and a grid too coarse for the loci says so in a ResolutionWarning.
"""

import warnings

import numpy as np
import pytest
from random_loops import random_loop

from loopsqueal.stability import (
    ResolutionWarning,
    characteristic_loci_response,
    max_eigenvalue_response,
    mode_aware_grid,
)


@pytest.mark.parametrize("seed", range(8))
def test_adaptive_grid_finds_every_crossing_of_a_ten_times_finer_grid(seed):
    loop = random_loop(seed)
    band = (0.0, 1.5 * loop.wheel_freq_hz.max())
    adaptive = characteristic_loci_response(loop, band_hz=band)
    assert adaptive.certificate["refined"] and adaptive.certificate["resolved"]
    fine_f = mode_aware_grid(loop, band, points_per_mode=160, background_points=4000)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)  # the reference may itself be coarse somewhere
        fine = characteristic_loci_response(loop.response(fine_f))
    big = np.abs(fine.crossing_value) >= 0.5
    for f, v in zip(fine.crossing_freq_hz[big], fine.crossing_value[big], strict=True):
        k = np.argmin(np.abs(adaptive.crossing_freq_hz - f))
        # the reference interpolates between its points (error ~ step^2); 1e-4 relative covers it
        assert abs(adaptive.crossing_freq_hz[k] - f) <= 1e-4 * f, (f, v)


@pytest.mark.parametrize("seed", range(6))
def test_every_sign_change_in_stored_data_is_reported(seed):
    loop = random_loop(seed)
    f = np.linspace(10.0, 1.5 * loop.wheel_freq_hz.max(), 1500)  # deliberately coarse
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = max_eigenvalue_response(loop.response(f))
    lam = res.eigenvalue
    changes = np.flatnonzero(np.sign(lam.imag[:-1]) * np.sign(lam.imag[1:]) < 0)
    accounted = 0
    for i in changes:
        inside = (res.crossing_freq_hz >= f[i]) & (res.crossing_freq_hz <= f[i + 1])
        rejected = [r for r in res.rejected if f[i] <= r["freq_hz"] <= f[i + 1]]
        accounted += bool(inside.any() or rejected)
        assert all(r["reason"] for r in rejected)
    assert accounted == changes.size
    if not res.certificate["resolved"]:  # a coarse grid says so, naming its bands
        assert any(issubclass(w.category, ResolutionWarning) for w in caught)


def _dipping_locus(f_hz):
    """A 1x1 "Q" whose eigenvalue dips across the real axis beyond +1 and back near 1000 Hz.

    ``lambda(f) = 1.5 + 0.015 (f - 1000) + 0.1 j - 0.2 j exp(-((f - 1000) / 3)^2)``: Im lambda < 0 for
    |f - 1000| < 3 sqrt(ln 2) Hz, so two crossings there (closed form), inside one 10 Hz interval whose
    ends lie on the same side of the axis, 0.1 from it, and 0.15 apart -- a tenth of the eigenvalue's
    size, so the relative-step test passes there, but more than their distance to the axis.
    """
    f = np.asarray(f_hz, dtype=float)
    lam = 1.5 + 0.015 * (f - 1000.0) + 0.1j - 0.2j * np.exp(-(((f - 1000.0) / 3.0) ** 2))
    return lam[:, None, None]


@pytest.mark.parametrize("beyond, found", [(None, 0), (1.0, 2)])
def test_axis_pass_test_finds_two_crossings_hidden_in_one_interval(beyond, found):
    from loopsqueal.stability._adaptive import refine_grid
    from loopsqueal.stability._source import OpenLoopSource

    seed = np.arange(905.0, 1100.0, 10.0)  # 995 and 1005 Hz bracket both crossings
    f, q, ev, worst = refine_grid(seed, _dipping_locus(seed), _dipping_locus, axis_beyond=beyond)
    src = OpenLoopSource(f, q, _dipping_locus)
    src._eigenvalues = ev
    src.certificate = {
        "refined": True,
        "points": f.size,
        "max_relative_step": worst,
        "resolved": True,
        "coarse_bands_hz": [],
    }
    loci = characteristic_loci_response(src)
    assert loci.crossing_freq_hz.size == found
    if found:
        exact = 1000.0 + np.array([-1.0, 1.0]) * 3.0 * np.sqrt(np.log(2.0))  # Im lambda = 0
        # root-found to |Im| <= 1e-10 |lambda| with a slope of ~0.05 per Hz: ~3e-9 Hz
        np.testing.assert_allclose(np.sort(loci.crossing_freq_hz), exact, rtol=0, atol=1e-6)
        # Re lambda there, from the same closed form; the root's 3e-9 Hz move it by 5e-11
        np.testing.assert_allclose(np.sort(loci.crossing_value), 1.5 + 0.015 * (exact - 1000.0), atol=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_min_crossing_value_keeps_every_crossing_beyond_it(seed):
    # reference: the same loci with every crossing located; those beyond +1 must be the same
    loop = random_loop(seed)
    band = (0.0, 1.5 * loop.wheel_freq_hz.max())
    every = characteristic_loci_response(loop, band_hz=band)
    beyond = characteristic_loci_response(loop, band_hz=band, min_crossing_value=1.0)
    ref = np.sort(every.crossing_freq_hz[every.crossing_value > 1.0])
    got = np.sort(beyond.crossing_freq_hz[beyond.crossing_value > 1.0])
    np.testing.assert_array_equal(got, ref)  # same grid, same brackets, same root-finding
    assert beyond.crossing_freq_hz.size <= every.crossing_freq_hz.size


@pytest.mark.parametrize("seed", range(8))
def test_studies_certificate_finds_every_crossing_beyond_one_of_a_ten_times_finer_grid(seed):
    # The studies' certificate (axis_beyond=1: sizes at least the distance to the ray [1, +inf), the
    # near-axis test) resolves the loci only as far as they can reach the ray. Reference: the same loci
    # on the ten times finer grid of the test above; every crossing beyond +1 there must be found, at
    # the same frequency (1e-4 relative: the reference's interpolation error, as above).
    from loopsqueal.stability._adaptive import resolved_source
    from loopsqueal.stability._source import as_source

    loop = random_loop(seed)
    band = (0.0, 1.5 * loop.wheel_freq_hz.max())
    seed_grid = mode_aware_grid(loop, band)
    studies = resolved_source(as_source(loop, seed_grid, band), axis_beyond=1.0)
    assert studies.certificate["resolved"]
    found = characteristic_loci_response(studies, min_crossing_value=1.0)
    fine_f = mode_aware_grid(loop, band, points_per_mode=160, background_points=4000)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)
        fine = characteristic_loci_response(loop.response(fine_f))
    for f in fine.crossing_freq_hz[fine.crossing_value > 1.0]:
        assert np.min(np.abs(found.crossing_freq_hz - f)) <= 1e-4 * f, f


def _left_circle(f_hz):
    """A 1x1 "Q" circling left of 0: ``-0.6 + 0.5 exp(j 2 pi (f - 1000) / 50)`` (one turn per 50 Hz)."""
    f = np.asarray(f_hz, dtype=float)
    return (-0.6 + 0.5 * np.exp(2j * np.pi * (f - 1000.0) / 50.0))[:, None, None]


def test_ray_sizes_relax_the_test_only_where_the_ray_is_further_than_the_origin():
    # Closed form: the circle's modulus is 0.1-1.1 (sizes 0.5-1.1 with the floor), its distance to the
    # ray [1, +inf) 1.1-2.1. A seed step of 5 Hz moves it by 2 * 0.5 sin(pi / 10) = 0.309: more than
    # half its size where |lambda| < 0.62, less than half its distance to the ray everywhere.
    from loopsqueal.stability._adaptive import locus_steps, refine_grid

    seed = np.arange(900.0, 1100.0 + 1e-9, 5.0)
    ev = _left_circle(seed)[:, :, 0]
    assert locus_steps(ev, 0.5).max() > 0.5 >= locus_steps(ev, 0.5, beyond=1.0).max()
    f_all = refine_grid(seed, _left_circle(seed), _left_circle)[0]
    f_ray, _, _, worst = refine_grid(seed, _left_circle(seed), _left_circle, axis_beyond=1.0)
    assert f_ray.size == seed.size < f_all.size and worst <= 0.5
    # a circle right of Re = 1/2 (centre 1.1) is nearer the ray than the origin everywhere: the same test
    near = ev + 1.7
    np.testing.assert_array_equal(locus_steps(near, 0.5, beyond=1.0), locus_steps(near, 0.5))


@pytest.mark.parametrize("beyond", [None, 1.0])
@pytest.mark.parametrize("rounds", [14, 3])
def test_refined_grid_reports_the_largest_step_of_its_final_grid(beyond, rounds):
    # refine_grid keeps the largest step as it settles the intervals, without a pass over the final
    # grid. Reference: locus_steps over the grid it returns, computed afresh; equal bit for bit (the
    # same formula on the same end eigenvalues), also when the rounds run out (3) before it is resolved.
    from loopsqueal.stability._adaptive import locus_steps, refine_grid

    for seed in range(4):
        loop = random_loop(seed)
        band = (0.0, 1.5 * loop.wheel_freq_hz.max())
        grid = mode_aware_grid(loop, band, points_per_mode=4, background_points=100)
        f, q, ev, worst = refine_grid(
            grid, loop.open_loop(grid), loop.open_loop, axis_beyond=beyond, max_rounds=rounds
        )
        assert worst == locus_steps(ev, 0.5, beyond).max()
