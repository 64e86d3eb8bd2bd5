"""Issue 15: the faster study finds the same instabilities as the code before the speed work.

Reference: ``data/reference_rows.json``, written by ``benchmarks/reference_rows.py`` on the commit
named in the file (before the coarser seed grid and the crossing pre-selection of
:mod:`loopsqueal.studies.evaluate`), for the first 16 cases of every bundled study on seed 0 -- the
fast CI variant of the 450-case comparison in the closing note of issue 15. The same rows mean the
same bands and occurrences (both are functions of the rows).

Tolerances: a crossing is root-found until ``|Im lambda| <= 1e-10 |lambda|`` or its bracket reaches
1e-13 of the frequency (:mod:`loopsqueal.stability._crossings`), from brackets that now lie on another
grid, so the located frequency agrees to about 1e-10 relative and the real part to about 1e-9 of the
eigenvalue; 1e-8 and 1e-7 leave a margin of ten without letting another crossing pass (neighbouring
crossings are at least 1e-4 apart in relative frequency).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from loopsqueal.loop.case import CASE_DIR
from loopsqueal.studies import load_uncertain_case
from loopsqueal.studies.evaluate import evaluate_chunk

REFERENCE = json.loads((Path(__file__).parent / "data" / "reference_rows.json").read_text(encoding="utf-8"))


def _key_sorted(columns: dict):
    keys = np.c_[np.asarray(columns["case"]), np.asarray(columns["criterion"]), np.asarray(columns["mode_index"])]
    keys = keys.reshape(-1, 3).astype(int)
    freq = np.asarray(columns["freq_hz"], dtype=float)
    order = np.lexsort((freq, keys[:, 2], keys[:, 1], keys[:, 0]))
    return keys[order], freq[order], np.asarray(columns["eigenvalue_real"], dtype=float)[order]


def _columns(rows: list) -> dict:
    table = np.asarray(rows, dtype=float).reshape(-1, len(REFERENCE["columns"]))
    return {c: table[:, i] for i, c in enumerate(REFERENCE["columns"])}


@pytest.mark.parametrize("name", sorted(REFERENCE["studies"]))
def test_same_instabilities_as_before_the_speed_work(name):
    ref = REFERENCE["studies"][name]
    case = load_uncertain_case(CASE_DIR / f"{name}.toml")
    got = evaluate_chunk(case, range(REFERENCE["n_cases"]), REFERENCE["seed"], criteria=tuple(REFERENCE["criteria"]))
    k0, f0, v0 = _key_sorted(_columns(ref))
    k1, f1, v1 = _key_sorted(got.rows)
    assert k1.shape == k0.shape and np.array_equal(k1, k0), (name, k0.shape, k1.shape)
    np.testing.assert_allclose(f1, f0, rtol=1e-8, atol=0.0)
    np.testing.assert_allclose(v1, v0, rtol=1e-7, atol=1e-9)


def test_reference_covers_every_bundled_study():
    from loopsqueal.cli.cases import study_cases

    assert sorted(REFERENCE["studies"]) == sorted(r["name"] for r in study_cases())
    assert sum(len(r) for r in REFERENCE["studies"].values()) > 1000  # instabilities to compare
