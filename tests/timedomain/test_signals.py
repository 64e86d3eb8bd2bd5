"""Signal tools against synthetic signals with known parameters and the closed-form SPL of one mode."""

import numpy as np
import pytest

from loopsqueal.timedomain import a_weighting_db, fit_poles, fit_weights, limit_cycle, sound_pressure_level
from loopsqueal.timedomain.radiation import C_AIR, P_REF, RHO_AIR
from loopsqueal.validation import InputError


@pytest.mark.parametrize("sigma", [-20.0, 0.0, 35.0])
def test_matrix_pencil_recovers_damped_sinusoids(sigma):
    t = np.arange(4000) * 2e-5
    s1, s2 = sigma + 2j * np.pi * 1300.0, -60.0 + 2j * np.pi * 1710.0
    x = np.column_stack(
        [np.real(2.0 * np.exp(s1 * t) + 0.5 * np.exp(s2 * t)), np.imag(1.0 * np.exp(s1 * t) - np.exp(s2 * t))]
    )
    fit = fit_poles(t, x)
    # noise-free exponentials: exact to rounding
    assert fit.dominant == pytest.approx(s1, rel=1e-8)
    assert np.min(np.abs(fit.poles - s2)) < 1e-6 * abs(s2)


def test_long_windows_are_decimated_without_aliasing_the_tone():
    """A slowly growing 3484 Hz tone over 0.25 s (the Sprinter squeal): plain decimation to 1500
    samples would put the Nyquist frequency at 3 kHz and alias the tone; f_max_hz keeps it."""
    t = np.arange(25_000) * 1e-5
    s1 = 12.0 + 2j * np.pi * 3484.0
    x = np.real(np.exp(s1 * t))[:, None]
    fit = fit_poles(t, x, order=2, f_max_hz=4000.0)
    assert fit.dominant == pytest.approx(s1, rel=1e-8)  # noise-free: exact to rounding
    aliased = fit_poles(t, x, order=2)
    assert abs(aliased.dominant.imag - s1.imag) > 0.1 * s1.imag  # what the option prevents


def test_fit_weights_drop_a_channel_of_numerical_noise():
    """Equal weights amplify a channel that holds only noise; per-unit weights drop it."""
    rng = np.random.default_rng(0)
    t = np.arange(3000) * 2e-5
    s1 = 40.0 + 2j * np.pi * 1327.0
    x = np.column_stack(
        [np.real(1e-3 * np.exp(s1 * t)), 1e-12 * rng.normal(size=t.size), np.imag(np.exp(s1 * t))]
    )
    w = fit_weights(x, [0, 0, 1])
    assert w[1] == 0.0 and w[0] > 0 and w[2] > 0
    assert fit_poles(t, x, order=2, weights=w).dominant == pytest.approx(s1, rel=1e-6)
    with pytest.raises(InputError, match="weights"):
        fit_poles(t, x, weights=[0.0, 0.0, 0.0])


def test_limit_cycle_of_a_stick_slip_waveform_with_ripples():
    """Stick-slip: flat stick phases with ripples (several local extremes per period), a tone at a
    frequency whose period is not a whole number of samples. Reference: the waveform's own half
    peak-to-peak, known in closed form."""
    t = np.arange(40_000) * 5.75e-6
    w = 2 * np.pi * 2652.5
    envelope = np.minimum(1e-3 * np.exp(900.0 * t), 1.0)
    wave = np.minimum(np.sin(w * t), 0.6) + 0.02 * np.sin(7 * w * t) * (np.sin(w * t) > 0.6)
    x = envelope * wave
    lc = limit_cycle(t, x)
    # closed form: max 0.6 + ripple (at most 0.02), min -1 - ripple-free: half p2p 0.8..0.81; sampling
    # at 65 points per period misses a peak by at most 1 - cos(pi / 65) = 0.1 %
    assert lc.detected
    assert 0.8 * 0.999 < lc.amplitude < 0.81
    assert lc.period_s == pytest.approx(1 / 2652.5, rel=1e-3)


def test_limit_cycle_detection():
    t = np.arange(20000) * 2e-5
    grow = 1e-3 * np.exp(60.0 * t)
    envelope = np.minimum(grow, 0.05)
    x = envelope * np.sin(2 * np.pi * 900.0 * t)
    lc = limit_cycle(t, x)
    assert lc.detected and lc.amplitude == pytest.approx(0.05, rel=1e-3)
    assert not limit_cycle(t, 1e-3 * np.exp(10.0 * t) * np.sin(2 * np.pi * 900.0 * t)).detected


@pytest.mark.parametrize(
    ("freq", "expected"), [(1000.0, 0.0), (100.0, -19.1), (10000.0, -2.5), (50.0, -30.2)]
)
def test_a_weighting_matches_iec_61672_table(freq, expected):
    # IEC 61672-1 Table 3 gives the analogue formula rounded to one decimal (50 Hz: -30.27 -> -30.2)
    assert a_weighting_db(freq) == pytest.approx(expected, abs=0.08)


def test_spl_of_one_mode_equals_the_closed_form():
    t = np.arange(10000) * 1e-5  # 0.1 s, 250 periods of 2.5 kHz
    amp, mass, radius = 0.3, 250.0, 0.4
    p = amp * np.sin(2 * np.pi * 2500.0 * t)[:, None]
    out = sound_pressure_level(t, p, wheel_mass_kg=mass, wheel_radius_m=radius)
    v2 = amp**2 / 2 / mass
    w = RHO_AIR * C_AIR * 2 * np.pi * radius**2 * v2
    p2 = RHO_AIR * C_AIR * w / (2 * np.pi * 7.5**2)
    expected = 10 * np.log10(p2 / P_REF**2) + a_weighting_db(2500.0)
    assert out["spl_dba"] == pytest.approx(expected, abs=1e-6)  # exact tone on the FFT grid
