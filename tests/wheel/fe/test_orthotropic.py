"""Cylindrically orthotropic material and the element's general-D path against closed forms."""

import numpy as np
import pytest

from loopsqueal.validation import InputError
from loopsqueal.wheel.fe.harmonic import assemble, solve_harmonic
from loopsqueal.wheel.fe.material import IsotropicMaterial
from loopsqueal.wheel.fe.mesh import rectangle_mesh
from loopsqueal.wheel.fe.orthotropic import OrthotropicMaterial


def _isotropic_as_orthotropic(e, nu, rho):
    g = e / (2 * (1 + nu))
    return OrthotropicMaterial(e, e, e, nu, nu, nu, g, g, g, rho)


def _hooke_isotropic(e, nu):
    """Textbook 3-D Hooke's law (Timoshenko & Goodier, sec. 5), Voigt order rr, zz, tt, rz, rt, zt."""
    c = e / ((1 + nu) * (1 - 2 * nu))
    d = np.zeros((6, 6))
    d[:3, :3] = c * nu
    d[np.arange(3), np.arange(3)] = c * (1 - nu)
    d[np.arange(3, 6), np.arange(3, 6)] = e / (2 * (1 + nu))
    return d


@pytest.mark.parametrize(("e", "nu"), [(210e9, 0.3), (36e6, 0.475), (1e6, 0.0)])
def test_equal_moduli_reduce_to_isotropic_hooke(e, nu):
    ortho = _isotropic_as_orthotropic(e, nu, 1000.0).constitutive_matrix()
    iso = IsotropicMaterial(e, nu, 1000.0).constitutive_matrix()
    ref = _hooke_isotropic(e, nu)
    scale = np.abs(ref).max()
    # matrix inversion in double precision: round-off ~1e-12 relative even at nu = 0.475
    np.testing.assert_allclose(ortho / scale, ref / scale, atol=1e-11)
    np.testing.assert_allclose(iso / scale, ref / scale, atol=1e-13)


ORTHO = OrthotropicMaterial(
    youngs_r_pa=3e9,
    youngs_z_pa=5e9,
    youngs_theta_pa=80e9,
    poisson_rz=0.25,
    poisson_rt=0.02,
    poisson_zt=0.03,
    shear_rz_pa=1.5e9,
    shear_rt_pa=2.0e9,
    shear_zt_pa=2.5e9,
    density_kg_m3=1600.0,
)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_uniaxial_stress_gives_engineering_strains(axis):
    # closed form: uniaxial stress s along i -> eps_i = s / E_i, eps_j = -nu_ij s / E_i, the
    # reciprocal ratios following nu_ji = nu_ij E_j / E_i; D must map these strains back to pure s
    e = [ORTHO.youngs_r_pa, ORTHO.youngs_z_pa, ORTHO.youngs_theta_pa]
    nu = {(0, 1): ORTHO.poisson_rz, (0, 2): ORTHO.poisson_rt, (1, 2): ORTHO.poisson_zt}
    s = 1e6
    eps = np.zeros(6)
    eps[axis] = s / e[axis]
    for j in range(3):
        if j != axis:
            nu_ij = nu[(axis, j)] if (axis, j) in nu else nu[(j, axis)] * e[axis] / e[j]
            eps[j] = -nu_ij * s / e[axis]
    sigma = ORTHO.constitutive_matrix() @ eps
    expected = np.zeros(6)
    expected[axis] = s
    np.testing.assert_allclose(sigma, expected, atol=1e-9 * s)  # inversion round-off


def test_non_positive_definite_compliance_is_refused():
    with pytest.raises(InputError, match="poisson_rz"):
        OrthotropicMaterial(1e9, 1e9, 1e9, 1.2, 0.0, 0.0, 1e8, 1e8, 1e8, 1000.0)  # nu_rz^2 > E_r / E_z


@pytest.mark.parametrize("field", ["youngs_theta_pa", "shear_rt_pa", "density_kg_m3"])
def test_non_positive_modulus_is_refused(field):
    kwargs = dict(
        youngs_r_pa=1e9,
        youngs_z_pa=1e9,
        youngs_theta_pa=1e9,
        poisson_rz=0.3,
        poisson_rt=0.3,
        poisson_zt=0.3,
        shear_rz_pa=4e8,
        shear_rt_pa=4e8,
        shear_zt_pa=4e8,
        density_kg_m3=1000.0,
    )
    kwargs[field] = 0.0
    with pytest.raises(InputError, match=field):
        OrthotropicMaterial(**kwargs)


def _ring(material, radius=1.0, thickness=0.02, n_r=2, n_z=2):
    h = thickness
    return rectangle_mesh(radius - h / 2, radius + h / 2, -h / 2, h / 2, n_r, n_z, material)


@pytest.mark.parametrize("n", [0, 2, 5])
def test_general_d_path_equals_plain_isotropic_element(n):
    # second method: the isotropic energy G e_dev^2 + kappa e_v^2 integrated in full ("full"
    # volumetric) is the same quadratic form as B^T D_iso B, so both stiffness matrices agree
    e, nu = 210e9, 0.3
    k_plain, m_plain = assemble(_ring(IsotropicMaterial(e, nu, 7850.0)), n, volumetric="full")
    k_d, m_d = assemble(_ring(_isotropic_as_orthotropic(e, nu, 7850.0)), n)
    scale = abs(k_plain).max()
    assert abs(k_plain - k_d).max() / scale < 1e-10  # round-off of the D inversion
    assert abs(m_plain - m_d).max() == 0.0


def test_thin_orthotropic_ring_breathing_follows_hoop_modulus():
    # closed form: a thin free ring's n = 0 in-plane breathing is a uniaxial hoop stress state,
    # omega^2 = E_theta / (rho R^2), whatever E_r, E_z and the Poisson ratios (Love, sec. 294)
    modes = solve_harmonic(_ring(ORTHO), 0, 4)
    radial = np.sum(modes.vectors[:, :, 0] ** 2, axis=1) / np.sum(modes.vectors**2, axis=(1, 2))
    k = int(np.flatnonzero(radial > 0.9)[0])
    ref = np.sqrt(ORTHO.youngs_theta_pa / ORTHO.density_kg_m3) / (2 * np.pi * 1.0)
    # R / h = 50: curvature and Poisson (sigma_rr, sigma_zz ~ 0) corrections O((h/R)^2) ~ 4e-4;
    # measured +5e-5
    assert modes.freq_hz[k] == pytest.approx(ref, rel=2e-3)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_thin_orthotropic_ring_in_plane_bending_follows_hoop_modulus(n):
    # thin-ring in-plane bending (Blevins, Table 9-1) with the bending modulus = the hoop modulus:
    # the bending stress of a ring is sigma_theta-theta only
    modes = solve_harmonic(_ring(ORTHO), n, 4)
    axial = np.sum(modes.vectors[:, :, 2] ** 2, axis=1) / np.sum(modes.vectors**2, axis=(1, 2))
    k = int(np.flatnonzero(axial < 0.05)[0])
    h, r = 0.02, 1.0
    omega = np.sqrt(ORTHO.youngs_theta_pa * h**4 / 12 / (ORTHO.density_kg_m3 * h**2 * r**4))
    ref = omega * n * (n * n - 1) / np.sqrt(n * n + 1) / (2 * np.pi)
    # E_theta / G_rt = 40 adds shear flexibility that grows with n (Timoshenko ring): measured
    # -0.4, -0.8, -1.3 % for n = 2, 3, 4, inside the 2 % of issue 4's isotropic ring test
    assert modes.freq_hz[k] == pytest.approx(ref, rel=0.02)
