"""Every contact's FASTSIM surface in one pass (:mod:`loopsqueal.timedomain.surface_stack`) against each
surface evaluated on its own (the reference: :meth:`FastsimSurface.mu`, contact by contact, and the
contact law's per-contact path). The stack does the same operations on every entry, so the results
are equal to the bit: ``assert_array_equal``, no tolerance."""

from pathlib import Path

import numpy as np
import pytest

from loopsqueal.contact import creep_force_model
from loopsqueal.contact.hertz import hertz_contact, hertz_semi_axes, shear_modulus
from loopsqueal.contact.kalker import kalker_coefficients
from loopsqueal.loop import load_case
from loopsqueal.timedomain import setup_from_case
from loopsqueal.timedomain.friction_surface import FastsimSurface
from loopsqueal.timedomain.surface_stack import SurfaceStack
from loopsqueal.validation import InputError

DATA = Path(__file__).resolve().parent / "data"
N0 = 30e3
# two contacts unlike in everything but their knots: falling friction read on the combined creepage,
# and per direction; a tread and a flange-like patch; their own steady states
CONTACTS = [
    (dict(name="fastsim-falling", mu0=0.3, falling_ratio=0.8, saturation=0.05), (0.42, 0.0, 0.3),
     np.array([0.002, -0.01, 0.3])),
    (dict(name="fastsim-falling", mu0=0.35, falling_ratio=0.5, saturation=0.02,
          falling_creepage="per-direction"), (0.40, 0.0, 0.015), np.array([0.0, -0.012, 0.0])),
    (dict(name="fastsim-coulomb", mu0=0.4), (0.45, 0.0, 0.3), np.array([0.001, 0.008, -0.2])),
]  # fmt: skip
# (contacts, whether their traction bounds are evaluated at once: every law read on the combined
# creepage, Huang's or Coulomb's)
PAIRS = [((0, 1), False), ((0, 2), True), ((2, 0, 1), False)]


def _surface(opts, radii, gamma0, nodes=21):
    opts = dict(opts)
    model = creep_force_model(opts.pop("name"), **opts)
    shape = hertz_contact(1.0, *radii)
    a, b, _ = hertz_semi_axes(
        1.0, shape.curvature_long_per_m, shape.curvature_lat_per_m, shape.reduced_modulus_pa
    )
    coef = kalker_coefficients(shape.a_over_b, 0.3)
    steps = np.maximum(1e-3 * np.abs(gamma0), [1e-7, 1e-7, 1e-5])
    return FastsimSurface(
        model, float(a), float(b), shear_modulus(2.1e11, 0.3), coef,
        anchor_creepage=gamma0, anchor_load_n=N0, anchor_steps=steps, nodes=nodes, check_states=0,
    )  # fmt: skip


@pytest.fixture(scope="module")
def all_surfaces():
    return [_surface(*c) for c in CONTACTS]


@pytest.fixture
def surfaces(all_surfaces):
    return all_surfaces[:2]


def _states(rng, gamma0, k):
    gamma = gamma0 * (1.0 + rng.uniform(-3.0, 3.0, (k, 3))) + rng.normal(0.0, 1e-3, (k, 3)) * [1, 1, 30]
    gamma[: k // 4] *= 1e4  # deep in full sliding: outside the table, projected onto its edge
    load = N0 * rng.uniform(0.2, 2.0, k)
    return gamma, load


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("pick, at_once", PAIRS)
def test_stack_gives_each_surfaces_own_mu_to_the_bit(all_surfaces, pick, at_once, seed):
    surfaces = [all_surfaces[i] for i in pick]
    rng = np.random.default_rng(seed)
    rows = [_states(rng, CONTACTS[i][2], 12) for i in pick]
    gamma = np.stack([g for g, _ in rows])
    load = np.stack([n for _, n in rows])
    before = [sf.outside_states for sf in surfaces]
    stack = SurfaceStack(surfaces)
    assert stack._bound_at_once == at_once
    got = stack.mu(gamma, load)
    counted = [sf.outside_states - b for sf, b in zip(surfaces, before, strict=True)]
    for c, sf in enumerate(surfaces):
        start = sf.outside_states
        np.testing.assert_array_equal(got[c], sf.mu(gamma[c], load[c]))
        assert counted[c] == sf.outside_states - start > 0  # the same states brought onto the edge


def test_surfaces_on_other_knots_are_not_stacked(surfaces):
    coarse = _surface(*CONTACTS[0], nodes=15)
    assert SurfaceStack.compatible(surfaces)
    assert not SurfaceStack.compatible([surfaces[0], coarse]) and not SurfaceStack.compatible(
        [surfaces[0], None]
    )
    with pytest.raises(InputError, match="share their knots"):
        SurfaceStack([surfaces[0], coarse])


@pytest.mark.filterwarnings("ignore::loopsqueal.timedomain.wheel_sound.RadiationWarning")
def test_contact_law_forces_and_jacobian_are_those_of_the_per_contact_path():
    law = setup_from_case(load_case(DATA / "two-contact-track.toml")).law
    assert law._surface_stack() is not None
    rng = np.random.default_rng(7)
    scale = law.output_scale()
    for trial in range(6):
        y = rng.normal(0.0, 0.05, (law.n_contacts, 4)) * scale
        if trial == 5:
            y[1, 3] = -2.0 * law.delta0[1]  # the second contact lifted: both take the per-contact path
        u, jac = law.forces(y, with_jacobian=True)
        law._stack = None  # the reference: contact by contact
        u_ref, jac_ref = law.forces(y, with_jacobian=True)
        del law._stack
        np.testing.assert_array_equal(u, u_ref)
        np.testing.assert_array_equal(jac, jac_ref)
