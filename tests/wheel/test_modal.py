"""Tests of loopsqueal.wheel.modal: the wheel modal block (thesis eqs 6.20, 7.7, 6.53-6.58)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from loopsqueal.frames import ContactPoint, rigid_transformation, transform_mobility
from loopsqueal.validation import InputError
from loopsqueal.wheel import ModeLabel, WheelModes

TWO_POINTS = (
    ContactPoint((0.0, 0.012, -0.004), np.deg2rad(5.0), name="tread"),
    ContactPoint((0.0, -0.035, -0.015), np.deg2rad(60.0), name="flange"),
)


def random_wheel(n_modes: int, seed: int = 1, zeta_min: float = 5e-5) -> WheelModes:
    """A wheel with random, well spread modes; shapes of a ~50 kg modal mass scale (1/sqrt(kg))."""
    rng = np.random.default_rng(seed)
    freq = np.sort(rng.uniform(150.0, 5000.0, n_modes))
    zeta = 10 ** rng.uniform(np.log10(zeta_min), -2, n_modes)
    shapes = rng.normal(size=(n_modes, 6)) / np.sqrt(50.0)
    shapes[:, 3:] *= 10.0  # rotations per unit modal mass are larger: ~1/(0.1 m) lever
    return WheelModes(freq, zeta, shapes)


def rel_err(a, b):
    """Largest error relative to the largest entry, frequency by frequency."""
    a, b = np.asarray(a), np.asarray(b)
    num = np.abs(a - b).reshape(a.shape[0], -1).max(axis=1)
    den = np.abs(b).reshape(b.shape[0], -1).max(axis=1)
    return float(np.max(num / den))


# ---------------------------------------------------------------------------- closed forms
@pytest.mark.parametrize("zeta", [5e-5, 1e-3, 0.05, 0.5])
@pytest.mark.parametrize("dof", [0, 1, 2, 5])
def test_one_mode_reproduces_single_dof_mobility(zeta, dof):
    # Reference: single-DOF mass-spring-damper (eq 6.20 with one term),
    # Y = j w / (m (w_n^2 - w^2 + 2 j zeta w w_n))
    mass, fn = 35.0, 1234.5
    shape = np.zeros((1, 6))
    shape[0, dof] = 1.0 / np.sqrt(mass)
    wheel = WheelModes([fn], [zeta], shape)
    f = np.concatenate([np.linspace(1.0, 5000.0, 301), [fn]])
    w, wn = 2 * np.pi * f, 2 * np.pi * fn
    expected = 1j * w / (mass * (wn**2 - w**2 + 2j * zeta * w * wn))
    point = ContactPoint()
    y = wheel.mobility(f, points=[point])
    contact_index = {0: 0, 1: 1, 2: 2, 5: 3}[dof]
    # round-off only: a handful of float operations per entry
    np.testing.assert_allclose(y[:, contact_index, contact_index], expected, rtol=1e-12)
    others = np.delete(np.delete(y, contact_index, axis=1), contact_index, axis=2)
    assert np.all(others == 0)


def test_resonance_peak_equals_one_over_two_zeta_omega():
    # Reference: at w = w_n the one-mode mobility is real, phi^2 / (2 zeta w_n)
    fn, zeta, phi = 2200.0, 2e-4, 0.17
    wheel = WheelModes([fn], [zeta], [[0, phi, 0, 0, 0, 0]])
    y = wheel.mobility([fn], points=[ContactPoint()])[0, 1, 1]
    assert y == pytest.approx(phi**2 / (2 * zeta * 2 * np.pi * fn), rel=1e-13)  # round-off
    assert abs(y.imag) < 1e-12 * abs(y.real)  # real at resonance


# ---------------------------------------------------------------------------- state space
@pytest.mark.parametrize("points", [TWO_POINTS[:1], TWO_POINTS], ids=["one_point", "two_points"])
@pytest.mark.parametrize("zeta_min", [5e-5, 1e-2])
def test_modal_sum_equals_python_control_frequency_response(points, zeta_min):
    # Reference: python-control's own frequency response of to_statespace() (eqs 6.53-6.58)
    wheel = random_wheel(40, seed=3, zeta_min=zeta_min)
    f = np.sort(np.concatenate([np.linspace(20.0, 6000.0, 400), wheel.freq_hz]))
    sys = wheel.to_statespace(points)
    assert isinstance(sys, control.StateSpace)
    assert sys.nstates == 2 * wheel.n_modes and sys.ninputs == 4 * len(points)
    resp = sys.frequency_response(2 * np.pi * f, squeeze=False).frdata  # (out, in, freq)
    ours = wheel.mobility(f, points=points)
    # 1e-10 relative (the bound); the state-space solve loses a few digits near resonances
    assert rel_err(ours, np.moveaxis(resp, -1, 0)) < 1e-10


def test_mobility_at_complex_s_equals_state_space_transfer_matrix():
    # Reference: C (sI - A)^-1 B evaluated by python-control at complex s (closed-loop pole search use)
    wheel = random_wheel(12, seed=5)
    s = np.array([-50.0 + 2j * np.pi * 800.0, 30.0 + 2j * np.pi * 2500.0, -1e3 - 2j * np.pi * 100.0])
    sys = wheel.to_statespace(TWO_POINTS)
    ref = np.stack([sys(sk) for sk in s])
    assert rel_err(wheel.mobility_at(s, points=TWO_POINTS), ref) < 1e-10  # linear solve round-off


def test_state_space_matrices_follow_thesis_layout():
    # Reference: eqs 6.55-6.58, state [qdot, q], A = [[-2 zeta w, -w^2], [I, 0]], B = [Phi^T; 0], C = [Phi, 0]
    wheel = random_wheel(3, seed=2)
    sys = wheel.to_statespace(TWO_POINTS[:1])
    n, w, z = 3, wheel.omega_rad_s, wheel.damping_ratio
    # states [q, p]: thesis eqs 6.53-6.58 with the state order swapped (displacements first)
    np.testing.assert_array_equal(sys.A[:n, :n], 0)
    np.testing.assert_array_equal(sys.A[:n, n:], np.eye(n))
    np.testing.assert_array_equal(sys.A[n:, :n], np.diag(-(w**2)))
    np.testing.assert_array_equal(sys.A[n:, n:], np.diag(-2 * z * w))
    np.testing.assert_array_equal(sys.B[:n], 0)
    np.testing.assert_array_equal(sys.C, sys.B.T)
    np.testing.assert_array_equal(sys.D, 0)
    # one signal-naming scheme for every block (loopsqueal.blocks): DOF and contact index
    assert sys.input_labels == ["f_x[0]", "f_y[0]", "f_z[0]", "f_spin[0]"]
    assert sys.output_labels == ["v_x[0]", "v_y[0]", "v_z[0]", "v_spin[0]"]
    # poles of a modal model: -zeta w_n +- j w_n sqrt(1 - zeta^2)
    expected = np.concatenate([-z * w + 1j * w * np.sqrt(1 - z**2), -z * w - 1j * w * np.sqrt(1 - z**2)])
    got = sys.poles()
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(expected), rtol=1e-10)


def test_frd_matches_mobility_and_layout():
    wheel = random_wheel(8)
    f = np.linspace(100.0, 3000.0, 50)
    frd = wheel.frd(points=TWO_POINTS, freq_hz=f)
    assert isinstance(frd, control.FrequencyResponseData)
    np.testing.assert_allclose(frd.omega, 2 * np.pi * f)
    np.testing.assert_array_equal(np.moveaxis(frd.frdata, -1, 0), wheel.mobility(f, points=TWO_POINTS))
    assert frd.input_labels[4:] == ["f_x[1]", "f_y[1]", "f_z[1]", "f_spin[1]"]


# ---------------------------------------------------------------------------- transformed points
@pytest.mark.parametrize("point", TWO_POINTS + (ContactPoint((0.004, -0.02, 0.03), -0.7),))
def test_mobility_at_transformed_point_is_modal_sum_of_transformed_shapes(point):
    # Reference: explicit per-mode sum of eq 7.7 with Phi_c = T Phi_0 (A.2), written independently here
    wheel = random_wheel(6, seed=7)
    f = np.linspace(100.0, 5000.0, 37)
    t = rigid_transformation(point.offset_m, point.angle_rad)
    phi_c = (t @ wheel.shapes.T)[[0, 1, 2, 5]]  # (4, n_modes)
    w = 2j * np.pi * f
    ref = np.zeros((f.size, 4, 4), complex)
    for n in range(wheel.n_modes):
        wn, zn = wheel.omega_rad_s[n], wheel.damping_ratio[n]
        ref += (w / (wn**2 + w**2 + 2 * zn * wn * w))[:, None, None] * np.outer(phi_c[:, n], phi_c[:, n])
    got = wheel.mobility(f, points=[point])
    assert rel_err(got, ref) < 1e-12  # same arithmetic, different summation order
    # and equals the mobility transformation Y_c = T Y_0 T^T of eq A.10 applied to the 6x6 nominal mobility
    y6 = transform_mobility(wheel.mobility6(f), point.offset_m, point.angle_rad)
    assert rel_err(got, y6[:, [0, 1, 2, 5]][:, :, [0, 1, 2, 5]]) < 1e-12
    np.testing.assert_allclose(wheel.mobility6(f, point=point), y6, rtol=1e-11, atol=1e-20)


def test_two_point_mobility_blocks_and_reciprocity():
    # Reference: Maxwell-Betti reciprocity, Y_ab = Y_ba^T, and blocks equal the one-point mobilities (eq 7.4)
    wheel = random_wheel(25, seed=11)
    f = np.linspace(50.0, 5000.0, 211)
    y = wheel.mobility(f, points=TWO_POINTS)
    assert y.shape == (211, 8, 8)
    np.testing.assert_allclose(y, np.swapaxes(y, 1, 2), rtol=0, atol=1e-15 * np.abs(y).max())
    # equal to round-off: the two evaluations sum different column sets (BLAS blocking differs)
    np.testing.assert_allclose(y[:, :4, :4], wheel.mobility(f, points=TWO_POINTS[:1]), rtol=1e-13)
    np.testing.assert_allclose(y[:, 4:, 4:], wheel.mobility(f, points=TWO_POINTS[1:]), rtol=1e-13)


def test_mobility_is_passive():
    # Reference: a viscously damped structure dissipates power, Re(F^H Y F) >= 0: Hermitian part PSD
    wheel = random_wheel(30, seed=13)
    y = wheel.mobility(np.linspace(10.0, 6000.0, 97), points=TWO_POINTS)
    herm = 0.5 * (y + np.conj(np.swapaxes(y, 1, 2)))
    eig = np.linalg.eigvalsh(herm)
    assert np.all(eig > -1e-12 * np.abs(eig).max())  # round-off around zero eigenvalues


def test_named_point_shapes_replace_rigid_translation():
    # Reference: store T_off Phi_0 (translation only) as a named point; with the rotation applied on top,
    # the result must equal the full rigid transformation T(l, theta) of an unnamed point.
    wheel = random_wheel(5, seed=17)
    offset, angle = (0.0, -0.035, -0.015), 1.0
    translated = wheel.shapes @ rigid_transformation(offset, 0.0).T
    named = WheelModes(wheel.freq_hz, wheel.damping_ratio, wheel.shapes, points={"flange": translated})
    via_name = named.contact_shapes([ContactPoint((0.0, 0.0, 0.0), angle, name="flange")])
    via_rigid = wheel.contact_shapes([ContactPoint(offset, angle)])
    np.testing.assert_allclose(via_name, via_rigid, rtol=1e-13, atol=1e-16)
    # an unknown name falls back to the rigid transformation
    np.testing.assert_array_equal(named.contact_shapes([ContactPoint(offset, angle, "other")]), via_rigid)


def test_degenerate_pair_members_split_contact_motion():
    # Reference: a pair cos(n phi)/sin(n phi) of an axisymmetric wheel; at the contact (phi = 0) the cos
    # member moves axially/radially, the sin member longitudinally and in spin: mobilities do not couple.
    labels = (ModeLabel(2, 0, "axial", "cos"), ModeLabel(2, 0, "axial", "sin"))
    shapes = [[0.0, 0.2, 0.05, 1.1, 0.0, 0.0], [0.03, 0.0, 0.0, 0.0, 0.5, 0.9]]
    wheel = WheelModes([800.0, 800.0], [1e-3, 1e-3], shapes, labels=labels)
    y = wheel.mobility([700.0, 800.0, 900.0], points=[ContactPoint()])
    assert np.all(y[:, 0, 1:3] == 0) and np.all(y[:, 3, 1:3] == 0)
    assert wheel.mode_indices(near_hz=800.0) == (0, 1)
    assert wheel.mode_indices(family="axial", nodal_diameters=2) == (0, 1)


# ---------------------------------------------------------------------------- study variants
def test_with_damping_scales_only_chosen_modes():
    wheel = random_wheel(6)
    doubled = wheel.with_damping(2.0, modes=[1, 4])
    expected = np.array(wheel.damping_ratio)
    expected[[1, 4]] *= 2.0
    np.testing.assert_array_equal(doubled.damping_ratio, expected)
    np.testing.assert_array_equal(wheel.with_damping(3.0).damping_ratio, 3.0 * wheel.damping_ratio)
    set_ = wheel.with_damping_ratio(0.02, modes=[0])
    assert set_.damping_ratio[0] == 0.02 and np.all(set_.damping_ratio[1:] == wheel.damping_ratio[1:])


def test_without_modes_removes_exactly_their_modal_terms():
    # Reference: linearity of the modal sum: Y(all) = Y(kept) + Y(removed)
    wheel = random_wheel(10, seed=19)
    f = np.linspace(100.0, 5000.0, 123)
    kept, removed = wheel.without_modes([2, 7]), wheel.select([2, 7])
    assert kept.n_modes == 8
    total = wheel.mobility(f, points=TWO_POINTS)
    parts = kept.mobility(f, points=TWO_POINTS) + removed.mobility(f, points=TWO_POINTS)
    assert rel_err(parts, total) < 1e-12  # summation order only


def test_from_modal_mass_matches_eq_6_20_with_modal_masses():
    # Reference: eq 6.20 with explicit m_n and unnormalised shapes
    rng = np.random.default_rng(23)
    freq, zeta, raw, mass = [400.0, 1500.0], [0.01, 0.002], rng.normal(size=(2, 6)), np.array([12.0, 80.0])
    wheel = WheelModes.from_modal_mass(freq, zeta, raw, mass)
    f = np.linspace(10.0, 3000.0, 31)
    w = 2 * np.pi * f
    wn = 2 * np.pi * np.array(freq)
    ref = sum(
        1j * w * raw[n, 2] ** 2 / (mass[n] * (wn[n] ** 2 - w**2 + 2j * zeta[n] * w * wn[n])) for n in range(2)
    )
    np.testing.assert_allclose(wheel.mobility(f, points=[ContactPoint()])[:, 2, 2], ref, rtol=1e-12)


def test_arrays_are_read_only():
    wheel = random_wheel(3)
    for arr in (wheel.freq_hz, wheel.damping_ratio, wheel.shapes):
        with pytest.raises(ValueError):
            arr[0] = 1.0


# ---------------------------------------------------------------------------- refusals
@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"shapes": np.ones((3, 5))}, "shapes"),
        ({"shapes": np.ones((2, 6))}, "shapes"),
        ({"freq_hz": [100.0, np.nan, 300.0]}, "freq_hz"),
        ({"freq_hz": [100.0, 0.0, 300.0]}, "freq_hz"),
        ({"freq_hz": [100.0, -5.0, 300.0]}, "freq_hz"),
        ({"damping_ratio": [0.01, -0.01, 0.01]}, "damping_ratio"),
        ({"damping_ratio": [0.01, 0.01]}, "damping_ratio"),
        ({"shapes": np.full((3, 6), np.inf)}, "shapes"),
        ({"labels": (ModeLabel(),)}, "labels"),
        ({"labels": (ModeLabel(), ModeLabel(), "radial")}, "labels[2]"),
        ({"points": {"flange": np.ones((3, 4))}}, "points['flange']"),
        ({"points": {"": np.ones((3, 6))}}, "points key"),
        ({"freq_hz": []}, "freq_hz"),
    ],
)
def test_bad_wheel_input_is_refused_naming_the_field(kwargs, field):
    base = {"freq_hz": [100.0, 200.0, 300.0], "damping_ratio": [0.01, 0.01, 0.01], "shapes": np.ones((3, 6))}
    base.update(kwargs)
    if base["freq_hz"] == []:
        base.update(damping_ratio=[], shapes=np.ones((0, 6)))
    with pytest.raises(InputError, match=field.replace("[", r"\[")):
        WheelModes(**base)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"family": "torsional"}, "family"),
        ({"partner": "tan", "nodal_diameters": 2}, "partner"),
        ({"partner": "cos", "nodal_diameters": 0}, "partner"),
        ({"nodal_diameters": -1}, "nodal_diameters"),
        ({"nodal_diameters": 1.5}, "nodal_diameters"),
        ({"nodal_circles": True}, "nodal_circles"),
    ],
)
def test_bad_label_is_refused(kwargs, field):
    with pytest.raises(InputError, match=field):
        ModeLabel(**kwargs)


def test_bad_calls_are_refused():
    wheel = random_wheel(4)
    p = ContactPoint()
    with pytest.raises(TypeError):
        wheel.mobility([1.0], s=[1j], points=[p])  # complex s goes to mobility_at
    with pytest.raises(InputError, match="freq_hz"):
        wheel.mobility([p])
    with pytest.raises(InputError, match="freq_hz"):
        wheel.mobility([[1.0]], points=[p])
    with pytest.raises(InputError, match="points is empty"):
        wheel.mobility([1.0], points=[])
    with pytest.raises(InputError, match="single ContactPoint"):
        wheel.mobility([1.0], points=p)
    with pytest.raises(InputError, match="distinct names"):
        wheel.to_statespace([ContactPoint(name="a"), ContactPoint(name="a")])
    with pytest.raises(InputError, match="factor"):
        wheel.with_damping(-1.0)
    with pytest.raises(InputError, match="modes"):
        wheel.with_damping(2.0, modes=[4])
    with pytest.raises(InputError, match="modes"):
        wheel.select([1, 1])
    with pytest.raises(InputError, match="leaves no wheel"):
        wheel.without_modes([0, 1, 2, 3])
    with pytest.raises(InputError, match="damping_ratio"):
        wheel.with_damping_ratio([0.1, 0.2], modes=[0, 1, 2])
    with pytest.raises(InputError, match="increasing"):
        wheel.frd(points=[p], freq_hz=[200.0, 100.0])


# ---------------------------------------------------------------------------- pairs and response object
def test_unpaired_modes_finds_missing_partners():
    labels = (
        ModeLabel(2, 0, "axial", "cos"),
        ModeLabel(2, 0, "axial", "sin"),
        ModeLabel(3, 0, "radial", "cos"),  # its sin member is missing
        ModeLabel(0, 1, "axial"),
        ModeLabel(4, 0, "axial", "sin"),  # partner at another frequency: not a pair
        ModeLabel(4, 0, "axial", "cos"),
    )
    freq = [800.0, 800.0, 2900.0, 1200.0, 3000.0, 3000.5]
    wheel = WheelModes(freq, [1e-3] * 6, np.ones((6, 6)), labels=labels)
    assert wheel.unpaired_modes() == (2, 4, 5)
    assert wheel.unpaired_modes(tol_hz=1.0) == (2,)
    assert random_wheel(3).unpaired_modes() == ()


def test_response_object_holds_the_mobility_and_plots(tmp_path):
    wheel = random_wheel(5)
    f = np.linspace(100.0, 3000.0, 40)
    r = wheel.response(f, TWO_POINTS)
    np.testing.assert_array_equal(r.mobility, wheel.mobility(f, points=TWO_POINTS))
    assert r.dofs[:4] == ("x_tread", "y_tread", "z_tread", "spin_tread")
    r6 = wheel.response(f)
    np.testing.assert_array_equal(r6.mobility, wheel.mobility6(f))
    assert r6.dofs == ("ux", "uy", "uz", "rx", "ry", "rz")
    path = tmp_path / "wheel.png"
    r.plot(path)
    assert path.read_bytes()[:4] == b"\x89PNG"


# ---------------------------------------------------------------------------- fast modal sum
@pytest.mark.parametrize("axis", ["imaginary", "off-axis"])
def test_blocked_modal_sum_equals_mode_by_mode_extended_precision_sum(axis):
    """The fast modal sum (frequency blocks, real arithmetic on the imaginary axis) against a second
    method written here: eq. 6.20 summed mode by mode in complex division in extended precision
    (numpy longdouble).

    The grid spans several blocks and includes ``omega = 0`` (mobility exactly 0), negative
    frequencies and the resonances. 5e-12 relative to the largest entry: double rounding of the
    resonant denominators ``w_n^2 - omega^2`` (measured 3.3e-13 on the axis, 1.9e-12 off it, where
    ``s = -30 + j omega`` puts the roundings of ``w_n^2 + s^2`` against a larger ``|h|``).
    """
    from loopsqueal.wheel.modal_sum import modal_sum_products

    wheel = random_wheel(600, seed=4)
    w, z = wheel.omega_rad_s, wheel.damping_ratio
    phi = wheel.contact_shapes(TWO_POINTS)
    products = (phi[:, :, None] * phi[:, None, :]).reshape(phi.shape[0], -1)
    om = np.concatenate([[0.0], np.linspace(-2.0 * w.max(), 2.0 * w.max(), 401), w[::7]])
    s = 1j * om if axis == "imaginary" else -30.0 + 1j * om
    sl, wl, zl = s.astype(np.clongdouble), w.astype(np.longdouble), z.astype(np.longdouble)
    ref = np.zeros((s.size, products.shape[1]), dtype=np.clongdouble)
    for n in range(w.size):
        h = sl / (wl[n] ** 2 + sl**2 + 2 * zl[n] * wl[n] * sl)
        ref += h[:, None] * products[n].astype(np.longdouble)
    got = modal_sum_products(w, z, products, s)
    diff = np.abs(got[1:].astype(np.clongdouble) - ref[1:]).max(axis=1)
    assert float(np.max(diff / np.abs(ref[1:]).max(axis=1))) < 5e-12  # rounding (see docstring)
    if axis == "imaginary":
        assert np.all(got[0] == 0.0)  # s = 0: no velocity


def test_wheel_with_points_pickles_and_keeps_them_read_only():
    """Regression: ``points`` is a read-only mapping, which ``pickle`` refuses; the time domain's set-up
    cache pickles the wheel (``loopsqueal simulate sirio-two-contact-inner`` failed on a fresh cache).
    Reference: the wheel before pickling -- the round trip is exact, so equality is bit for bit."""
    import pickle

    base = random_wheel(5)
    rng = np.random.default_rng(3)
    flange = {"flange": rng.normal(size=(5, 6))}
    wheel = WheelModes(base.freq_hz, base.damping_ratio, base.shapes, points=flange)
    back = pickle.loads(pickle.dumps(wheel, protocol=pickle.HIGHEST_PROTOCOL))
    np.testing.assert_array_equal(back.points["flange"], wheel.points["flange"])
    f = np.array([200.0, 1234.5])
    np.testing.assert_array_equal(back.mobility(f, points=TWO_POINTS), wheel.mobility(f, points=TWO_POINTS))
    with pytest.raises(TypeError):
        back.points["tread"] = np.zeros((5, 6))  # still a read-only mapping
    with pytest.raises(ValueError):
        back.points["flange"][0, 0] = 1.0  # of read-only arrays
