"""The precomputed FASTSIM surface against FASTSIM itself (the reference: ``contact.fastsim`` on the
real patch at the real load, called directly)."""

import numpy as np
import pytest

from loopsqueal.contact import creep_force_model
from loopsqueal.contact.hertz import hertz_contact, hertz_semi_axes, shear_modulus
from loopsqueal.contact.kalker import kalker_coefficients
from loopsqueal.timedomain.friction_surface import FastsimSurface
from loopsqueal.validation import InputError

MODELS = {
    "falling-combined": dict(name="fastsim-falling", mu0=0.3, falling_ratio=0.8, saturation=0.05),
    "falling-per-direction": dict(
        name="fastsim-falling", mu0=0.3, falling_ratio=0.5, saturation=0.02, falling_creepage="per-direction"
    ),
    "coulomb": dict(name="fastsim-coulomb", mu0=0.4),
}
STEADY = {"tread": np.array([0.002, -0.01, 0.3]), "pure-lateral": np.array([0.0, -0.01, 0.0])}
N0 = 30e3


def _patch():
    shape = hertz_contact(1.0, 0.42, 0.0, 0.3)
    a, b, _ = hertz_semi_axes(
        1.0, shape.curvature_long_per_m, shape.curvature_lat_per_m, shape.reduced_modulus_pa
    )
    return float(a), float(b), shear_modulus(2.1e11, 0.3), kalker_coefficients(shape.a_over_b, 0.3)


def _surface(model_key, gamma0, **kw):
    opts = dict(MODELS[model_key])
    model = creep_force_model(opts.pop("name"), **opts)
    steps = np.maximum(1e-3 * np.abs(gamma0), [1e-7, 1e-7, 1e-5])
    return FastsimSurface(
        model, *_patch(), anchor_creepage=gamma0, anchor_load_n=N0, anchor_steps=steps, **kw
    )


@pytest.mark.parametrize("model_key", MODELS)
@pytest.mark.parametrize("steady", STEADY)
def test_surface_reproduces_fastsim_over_the_range_a_squeal_explores(model_key, steady):
    g0 = STEADY[steady]
    surf = _surface(model_key, g0)
    rng = np.random.default_rng(3)
    gam = g0 + rng.uniform(-2.0, 2.0, (1500, 3)) * np.maximum(np.abs(g0), [1e-3, 1e-3, 0.1])
    load = N0 * rng.uniform(0.05, 2.0, 1500)  # down to near loss of contact
    err = np.abs(surf.mu(gam, load) - surf.exact_mu(gam, load))
    # 61 cubic nodes per axis resolve FASTSIM's creep curve to a few 0.1 % of mu0 N (measured 0.2 %):
    # 1 % of mu0 is far below the friction data's own uncertainty
    assert err[:, :2].max() < 0.01 * 0.4
    assert surf.report["max_error"] < 0.01  # the build-time check, in units of mu_b N


@pytest.mark.parametrize("model_key", MODELS)
def test_similarity_in_load_and_bound_is_exact(model_key):
    """The table's three variables: FASTSIM of the 1 N patch at bound 1 scaled as the module says equals
    FASTSIM of the real patch (outside the table, where the surface evaluates FASTSIM that way)."""
    surf = _surface(model_key, STEADY["tread"], check_states=0)
    rng = np.random.default_rng(5)
    gam = rng.uniform(-0.05, 0.05, (50, 3)) * [1, 1, 100]
    load = rng.uniform(1e3, 8e4, 50)
    xi, s, bound = surf._normalise(gam, load)
    scaled = surf._exact_t(xi) * bound[:, None]
    scaled[:, 2] *= s
    scaled = scaled * surf.model.direction_scale(gam, surf.c1 * s)
    # pure rescaling of the same arithmetic: rounding only
    np.testing.assert_allclose(scaled, surf.exact_mu(gam, load), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("steady", STEADY)
def test_value_and_slope_at_the_steady_state_are_fastsims(steady):
    g0 = STEADY[steady]
    surf = _surface("falling-combined", g0, check_states=0)
    steps = np.maximum(1e-3 * np.abs(g0), [1e-7, 1e-7, 1e-5])
    pts = np.vstack([g0, g0 + np.diag(steps)])
    load = np.full(4, N0)
    mu_s, mu_e = surf.mu(pts, load), surf.exact_mu(pts, load)
    # the anchoring makes the value exact and the one-sided slope exact to first order in the step
    np.testing.assert_allclose(mu_s[0], mu_e[0], rtol=1e-9, atol=1e-14)
    slope_s = (mu_s[1:] - mu_s[0]) / steps[:, None]
    slope_e = (mu_e[1:] - mu_e[0]) / steps[:, None]
    np.testing.assert_allclose(slope_s, slope_e, rtol=1e-3, atol=1e-6 * np.abs(slope_e).max())


def test_surface_is_odd_and_states_outside_the_table_are_projected_onto_its_edge():
    surf = _surface("coulomb", STEADY["tread"], check_states=0)
    xi = np.random.default_rng(0).uniform(-5, 5, (20, 3)) * surf._lim / surf.report["span"]
    # the spline itself (no anchoring term) is odd by construction of the table
    q = np.stack([gr.to_q(xi[:, i]) for i, gr in enumerate(surf.grids)], axis=1)
    np.testing.assert_allclose(surf.spline(-q), -surf.spline(q), atol=1e-12)
    rng = np.random.default_rng(1)
    direction = rng.normal(size=(200, 3))
    far = 3.0 * direction / np.max(np.abs(direction) / surf._lim, axis=1)[:, None]  # 3 x beyond the edge
    before = surf.outside_states
    err = np.abs(surf.unit_forces(far) - surf._exact_t(far))
    assert surf.outside_states == before + 200
    # full sliding: FASTSIM's force depends on the direction only, to the adhesion zone left at the
    # edge (|xi| = 300 saturation creepages): 0.5 % of mu N
    assert err.max() < 5e-3


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(nodes=60), "nodes = 60"),
        (dict(nodes=5), "nodes = 5"),
        (dict(span=0.1), "span = 0.1"),
        (dict(anchor_load_n=-1.0), "anchor_load_n"),
    ],
)
def test_bad_surface_parameters_are_refused(kw, match):
    model = creep_force_model("fastsim-coulomb", mu0=0.3)
    args = dict(anchor_creepage=STEADY["tread"], anchor_load_n=N0, anchor_steps=[1e-6, 1e-6, 1e-4])
    args.update(kw)
    with pytest.raises(InputError, match=match):
        FastsimSurface(model, *_patch(), **args)


def test_a_model_without_fastsim_is_refused():
    model = creep_force_model("she-falling", mu0=0.3)
    with pytest.raises(InputError, match="FASTSIM"):
        FastsimSurface(
            model, *_patch(), anchor_creepage=STEADY["tread"], anchor_load_n=N0, anchor_steps=[1e-6] * 3
        )
