"""The compiled time step (:mod:`loopsqueal.timedomain.compiled_step`) against the numpy path it compiles,
the reference: :meth:`NonlinearContactLaw.forces` (with :class:`SurfaceStack`) for the forces and
Jacobians, and the numpy loop of :func:`integrate_loop` (``compiled=False``) for whole integrations.

The kernel does the same operations in the same order: on this machine its forces and Jacobians are
the law's to the bit, and whole integrations differ by ~1e-15 of the signals' range after 2000 steps
of a stick-slip cycle (the small matrix products are BLAS's in the kernel, numpy's own loops in
places there). The tolerances allow for that and for numpy's SIMD ``exp``, ``arcsinh`` and ``cbrt``
against libm's on another CPU, an ulp each: 1e-13 relative on one evaluation, 1e-12 of the range
over 400 steps on the cycle, where such differences are carried from step to step but do not grow
(the cycle is stable)."""

from pathlib import Path

import numpy as np
import pytest

from loopsqueal.loop import load_case
from loopsqueal.timedomain import setup_from_case
from loopsqueal.timedomain.compiled_step import _forces, kernel_law
from loopsqueal.timedomain.integrate import discretise_loop, integrate_loop
from loopsqueal.validation import InputError

DATA = Path(__file__).resolve().parent / "data"
pytestmark = pytest.mark.filterwarnings("ignore::loopsqueal.timedomain.wheel_sound.RadiationWarning")


@pytest.fixture(scope="module")
def setups():
    return {
        name: setup_from_case(load_case(DATA / f"{name}.toml"))
        for name in ("two-contact-track", "stick-slip-rigid")
    }


def _states(law, rng, k):
    """Outputs about the steady state: small, at the creepage's size, far into full sliding (outside
    the table) and contacts lifted (loss of contact)."""
    scale = law.output_scale()
    out = []
    for i in range(k):
        y = rng.normal(0.0, 1.0, scale.shape) * scale * [0.01, 0.3, 3.0, 300.0][i % 4]
        y[:, 3] = rng.normal(0.0, 0.5, law.n_contacts) * law.delta0
        if i % 5 == 4:
            y[rng.integers(law.n_contacts), 3] = -2.0 * law.delta0[0]  # one contact lifted
        out.append(y)
    return out


@pytest.mark.parametrize("name", ["two-contact-track", "stick-slip-rigid"])
@pytest.mark.parametrize("with_jacobian", [False, True])
def test_kernel_forces_and_jacobian_are_the_laws(setups, name, with_jacobian):
    law = setups[name].law
    kernel = kernel_law(law)
    assert kernel is not None
    rng = np.random.default_rng(3)
    n_c = law.n_contacts
    seen_outside = seen_lifted = False
    for y in _states(law, rng, 40):
        before = [sf.outside_states for sf in law._surfaces]
        ref = law.forces(y, with_jacobian=with_jacobian)
        counted = [sf.outside_states - b for sf, b in zip(law._surfaces, before, strict=True)]
        u, jac, outside = np.empty((n_c, 4)), np.empty((n_c, 4, 4)), np.zeros(n_c, np.int64)
        _forces(kernel, y, with_jacobian, u, jac, outside)
        u_ref, jac_ref = ref if with_jacobian else (ref, None)
        np.testing.assert_allclose(u, u_ref, rtol=1e-13, atol=1e-13 * np.abs(law.f0).max())
        if with_jacobian:
            np.testing.assert_allclose(jac, jac_ref, rtol=1e-13, atol=1e-13 * np.abs(jac_ref).max())
        assert outside.tolist() == counted  # the same states brought onto the table's edge
        seen_outside |= outside.any()
        seen_lifted |= bool((law.normal_load(y) == 0.0).any())
    assert seen_outside and seen_lifted  # both unfriendly branches were exercised


def _cycle_start(setup):
    """A state on the stick-slip cycle (the compiled loop run into saturation) and the loop there."""
    law = setup.law
    j0 = law.forces(np.zeros((law.n_contacts, 4)), with_jacobian=True)[1]
    disc = discretise_loop(setup.plant, j0, 1.0 / (20 * setup.f_max_hz))
    x0 = np.zeros(setup.plant.n_states)
    x0[setup.plant.n_modes] = 1e-4
    warm = integrate_loop(disc, law, x0, 12000, record_every=12000, progress=False)
    return disc, warm.states[-1]


@pytest.mark.parametrize("name", ["two-contact-track", "stick-slip-rigid"])
@pytest.mark.parametrize("jacobian_every, max_newton", [(1, 8), (3, 8), (1, 1)])
def test_compiled_loop_is_the_numpy_loop_on_a_stick_slip_cycle(setups, name, jacobian_every, max_newton):
    law = setups[name].law
    disc, x_cycle = _cycle_start(setups[name])
    opts = dict(record_every=2, jacobian_every=jacobian_every, max_newton=max_newton, progress=False)
    ref = integrate_loop(disc, law, x_cycle, 400, compiled=False, **opts)
    got = integrate_loop(disc, law, x_cycle, 400, compiled=True, **opts)
    assert ref.newton["newton_steps"] > 100  # on the cycle: most steps need the Newton corrections
    assert got.newton == ref.newton
    np.testing.assert_array_equal(got.time_s, ref.time_s)
    for field in ("outputs", "forces", "normal_load_n", "states"):
        a, b = getattr(got, field), getattr(ref, field)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.ptp(b))


def test_compiled_loop_counts_states_outside_the_table_like_the_numpy_loop(setups):
    law = setups["two-contact-track"].law
    disc, x_cycle = _cycle_start(setups["two-contact-track"])
    x_kick = x_cycle * 30.0  # far beyond the cycle: full sliding, off the table
    counts = []
    for compiled in (False, True):
        before = [sf.outside_states for sf in law._surfaces]
        integrate_loop(disc, law, x_kick, 50, compiled=compiled, progress=False)
        counts.append([sf.outside_states - b for sf, b in zip(law._surfaces, before, strict=True)])
    assert counts[0] == counts[1] and sum(counts[0]) > 0


def test_compiled_divergence_is_the_numpy_loops_error(setups):
    setup = setups["stick-slip-rigid"]
    law = setup.law
    j0 = law.forces(np.zeros((law.n_contacts, 4)), with_jacobian=True)[1]
    disc = discretise_loop(setup.plant, j0, 1.0 / (20 * setup.f_max_hz))
    x0 = np.full(setup.plant.n_states, 1e300)  # overflows at the first step
    messages = []
    for compiled in (False, True):
        # numpy warns of the overflow on its way (the compiled loop does not): only the error is compared
        with (
            np.errstate(all="ignore"),
            pytest.raises(InputError, match="integration diverged at t = ") as err,
        ):
            integrate_loop(disc, law, x0, 10, compiled=compiled, progress=False)
        messages.append(str(err.value))
    assert messages[0] == messages[1]


@pytest.mark.parametrize("what", ["linear law", "per-direction falling law", "FASTSIM called directly"])
def test_laws_the_kernel_does_not_cover_run_the_numpy_loop_or_say_so(setups, what, tmp_path):
    setup = setups["stick-slip-rigid"]
    if what == "linear law":
        from loopsqueal.timedomain.contact_law import LinearContactLaw

        law0 = setup.law
        jac = law0.forces(np.zeros((1, 4)), with_jacobian=True)[1]
        law = LinearContactLaw(jac[:, :3, :3], jac[:, :3, 3] / law0.kh[:, None], law0.kh, law0.n0)
    else:
        text = (DATA / "stick-slip-rigid.toml").read_text()
        if what == "per-direction falling law":
            assert 'model = "fastsim-falling"' in text
            text = text.replace(
                'model = "fastsim-falling"', 'model = "fastsim-falling"\nfalling_creepage = "per-direction"'
            )
            case = tmp_path / "per-direction.toml"
            case.write_text(text)
            law = setup_from_case(load_case(case)).law
        else:
            law = setup_from_case(load_case(DATA / "stick-slip-rigid.toml"), surface_nodes=None).law
    assert kernel_law(law) is None
    j0 = law.forces(np.zeros((1, 4)), with_jacobian=True)[1]
    disc = discretise_loop(setup.plant, j0, 1.0 / (20 * setup.f_max_hz))
    x0 = np.zeros(setup.plant.n_states)
    x0[setup.plant.n_modes] = 1e-6
    assert integrate_loop(disc, law, x0, 5, progress=False).states.shape[0] == 6  # the numpy loop
    with pytest.raises(InputError, match=r"^compiled = True: the compiled step does not cover this law"):
        integrate_loop(disc, law, x0, 5, compiled=True, progress=False)
