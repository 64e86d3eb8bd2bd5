"""Smeared ring of separate rubber blocks: homogenisation closed forms and FE independence of the
regularisation."""

from dataclasses import replace

import numpy as np
import pytest

from loopsqueal.validation import InputError
from loopsqueal.wheel.fe.block_ring import BlockRingMaterial
from loopsqueal.wheel.fe.model import solve_wheel
from loopsqueal.wheel.sections import ResilientSection

E_B, NU_B, RHO_B, PHI = 40e6, 0.49, 1957.0, 0.5
BLOCKS = BlockRingMaterial(E_B, NU_B, RHO_B, PHI)


def _strain_for(d, stress, free):
    """Solve D eps = sigma for the strains with the components ``free`` stress-free (others zero strain)."""
    free = list(free)
    eps = np.zeros(6)
    eps[free] = np.linalg.solve(d[np.ix_(free, free)], stress[free])
    return eps


def test_uniaxial_radial_stress_loads_the_blocks_in_parallel():
    # independent force balance: a mean stress s on an r face is carried by the fraction phi of the
    # area, each block at s / phi in uniaxial stress (free in z and towards the gaps): eps = s / (phi E_b)
    s = 1e5
    stress = np.zeros(6)
    stress[0] = s
    eps = _strain_for(BLOCKS.constitutive_matrix(), stress, [0, 1, 2])
    assert eps[0] == pytest.approx(s / (PHI * E_B), rel=1e-12)  # linear algebra round-off
    assert eps[1] == pytest.approx(-NU_B * s / (PHI * E_B), rel=1e-12)  # lateral contraction of a block


def test_shear_of_bonded_blocks_and_no_stress_across_the_gaps():
    d = BLOCKS.constitutive_matrix()
    g_b = E_B / (2 * (1 + NU_B))
    assert d[3, 3] == pytest.approx(PHI * g_b, rel=1e-12)  # r-z shear: blocks sheared in parallel
    assert d[4, 4] == pytest.approx(PHI * g_b, rel=1e-12)  # r-theta: each block sheared between bonded faces
    # hoop and z-theta: only the regularising residual (1e-3) across the gaps
    assert d[2, 2] == pytest.approx(1e-3 * PHI * E_B, rel=1e-12)
    assert d[5, 5] == pytest.approx(1e-3 * PHI * g_b, rel=1e-12)
    assert np.all(d[2, [0, 1]] == 0.0)  # no Poisson coupling to the hoop direction


def test_incompressible_blocks_make_a_compressible_layer():
    # nu_b = 0.5 is allowed: the blocks bulge into the gaps, so the (r, z) bulk stiffness of the
    # layer is phi E_b / (2 (1 - nu_b)) = phi E_b (plane stress with respect to theta), finite
    d = replace(BLOCKS, block_poisson_ratio=0.5).constitutive_matrix()
    area_bulk = (d[0, 0] + d[0, 1]) / 2
    assert area_bulk == pytest.approx(PHI * E_B, rel=1e-12)
    assert np.linalg.eigvalsh(d).min() > 0.0


def test_equivalent_density_of_thesis_section_3_1_1():
    # thesis 3.1.1: measured 1957 kg/m^3, blocks filling half the gap, equivalent density 1000
    assert BlockRingMaterial(E_B, NU_B, 1957.0, 1000.0 / 1957.0).density_kg_m3 == pytest.approx(1000.0)
    assert BLOCKS.density_kg_m3 == pytest.approx(978.5)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("block_youngs_modulus_pa", -1.0),
        ("block_poisson_ratio", 0.6),
        ("block_poisson_ratio", -0.1),
        ("fill_fraction", 0.0),
        ("fill_fraction", 1.2),
        ("residual_fraction", 0.0),
        ("block_density_kg_m3", float("nan")),
    ],
)
def test_bad_block_ring_is_refused(field, value):
    with pytest.raises(InputError, match=field):
        replace(BLOCKS, **{field: value})


def test_frequencies_do_not_depend_on_the_regularising_residual():
    # the bonded faces leave no zero-energy field in the layer, so the hoop / z-theta residual only
    # keeps D positive definite: ten times less changes the tyre modes by less than 1e-5 (measured
    # 1.3e-7 on the shipped sirio section)
    sec = ResilientSection(element_size_m=0.03, rubber=replace(BLOCKS, residual_fraction=1e-3))
    ref = solve_wheel(sec, 3, 3000.0)
    low = solve_wheel(replace(sec, rubber=replace(BLOCKS, residual_fraction=1e-4)), 3, 3000.0)
    for family in ("axial", "radial"):
        for n in (2, 3):
            a = ref.find(n, family, 0 if family == "axial" else None)
            b = low.find(n, family, 0 if family == "axial" else None)
            assert a is not None and b is not None
            assert b.freq_hz == pytest.approx(a.freq_hz, rel=1e-5)


def test_effective_axial_shear_modulus_sets_only_the_r_z_shear():
    # the V-held blocks' stand-in: an independent G for an axial shift of the tyre (G_rz); the
    # tangential shear of the blocks (G_r-theta) and the (r, z) compression keep the isotropic values
    base = BLOCKS.constitutive_matrix()
    stiff = replace(BLOCKS, block_axial_shear_modulus_pa=3 * E_B).constitutive_matrix()
    assert stiff[3, 3] == pytest.approx(PHI * 3 * E_B, rel=1e-12)
    mask = np.ones((6, 6), dtype=bool)
    mask[3, 3] = False
    np.testing.assert_allclose(stiff[mask], base[mask], rtol=1e-12, atol=1e-9 * E_B)


def test_non_positive_axial_shear_modulus_is_refused():
    with pytest.raises(InputError, match="block_axial_shear_modulus_pa"):
        replace(BLOCKS, block_axial_shear_modulus_pa=0.0)
