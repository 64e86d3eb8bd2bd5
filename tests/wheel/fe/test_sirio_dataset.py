"""The shipped sirio FE dataset against the measured tyre modes (issue 4 must-show)."""

import numpy as np
import pytest

from loopsqueal.wheel.fe.datasets import load_dataset, load_parameters, section_from_parameters
from loopsqueal.wheel.fe.model import solve_wheel

# Measured tyre modes of the suspended Sirio wheel, thesis Figs 2.6-2.14 (captions: peak, in-plane =
# radial, out-of-plane = axial, nodal diameters) and, for the 734 Hz radial n = 2 mode that the
# experiment could not shape, section 3.1.2 / Table 3.1. Transcribed here independently of the
# parameter file.
MEASURED_TYRE_MODES = [
    (2, "axial", 535.0),
    (2, "radial", 734.0),
    (3, "axial", 1273.0),
    (3, "radial", 1423.0),
    (4, "radial", 2230.0),
    (4, "axial", 2479.0),
    (5, "radial", 3367.0),
    (5, "axial", 3736.0),
    (6, "radial", 4662.0),
    (6, "axial", 5112.0),
]


def _lowest(modes, n, family):
    circles = 0 if family == "axial" else None  # out-of-plane tyre modes have no nodal circle
    hits = [
        f
        for f, lab in zip(modes.freq_hz, modes.labels, strict=True)
        if (lab.nodal_diameters, lab.family, lab.nodal_circles) == (n, family, circles)
    ]
    return min(hits) if hits else None


@pytest.fixture(scope="module")
def shipped():
    return load_dataset("sirio")


def test_every_measured_tyre_mode_has_its_label_in_the_shipped_dataset(shipped):
    missing = [(n, fam) for n, fam, _ in MEASURED_TYRE_MODES if _lowest(shipped, n, fam) is None]
    assert missing == []


def test_shipped_sirio_meets_the_issue_4_accuracy_target(shipped):
    errors = np.array([_lowest(shipped, n, fam) / f - 1.0 for n, fam, f in MEASURED_TYRE_MODES])
    # issue 4: every measured tyre mode within 5 %, their mean |error| within 3 % -- the thesis' own
    # updated ANSYS model (Table 3.1, numerical column) reached 1.1 % at most on the same ten modes
    assert np.max(np.abs(errors)) <= 0.05, np.round(100 * errors, 2)
    assert np.mean(np.abs(errors)) <= 0.03, np.round(100 * errors, 2)


def test_shipped_file_is_what_the_parameter_file_builds(shipped):
    # guards against a stale data file: the n = 2, 3 tyre modes solved now from sirio.toml at its own
    # mesh must equal the shipped ones (same mesh and solver: only eigen-solver round-off, < 1e-6)
    params = load_parameters("sirio")
    wheel = solve_wheel(section_from_parameters(params), 3, 1600.0)
    checked = 0
    for n in (2, 3):
        for family in ("axial", "radial"):
            mode = wheel.find(n, family, 0 if family == "axial" else None)
            assert mode is not None
            assert _lowest(shipped, n, family) == pytest.approx(mode.freq_hz, rel=1e-6)
            checked += 1
    assert checked == 4
