"""Issue 15: the faster study finds the same instabilities as the code before the speed work.

Reference: ``data/reference_rows.json``, written by ``benchmarks/reference_rows.py`` on the commit
named in the file (before the seed grid, the near-axis test and the crossing pre-selection of
:mod:`loopsqueal.studies.evaluate`), for the first 16 cases of every bundled study on seed 0 -- the
fast CI variant of the 450-case comparison in the closing note of issue 15.

* The loci rows are the same rows (the same cases and wheel modes, the crossings at the same
  frequencies and real parts): the same loci bands and occurrences.
* The max-eig rows contain every old one. The old code kept a max-eig crossing only where
  ``Im lambda_max`` also changed sign between two grid points, which depends on the grid; a row it
  dropped is now kept when it is a loci crossing at which the crossing eigenvalue is the largest --
  checked here independently, by the eigenvalues of ``Q`` evaluated at that frequency.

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

from loopsqueal.loop import build_loop
from loopsqueal.loop.case import CASE_DIR
from loopsqueal.studies import load_uncertain_case
from loopsqueal.studies.batch_contacts import build_contacts
from loopsqueal.studies.evaluate import CRITERIA, evaluate_chunk, load_context

REFERENCE = json.loads((Path(__file__).parent / "data" / "reference_rows.json").read_text(encoding="utf-8"))


def _key_sorted(columns: dict):
    keys = np.c_[
        np.asarray(columns["case"]), np.asarray(columns["criterion"]), np.asarray(columns["mode_index"])
    ]
    keys = keys.reshape(-1, 3).astype(int)
    freq = np.asarray(columns["freq_hz"], dtype=float)
    order = np.lexsort((freq, keys[:, 2], keys[:, 1], keys[:, 0]))
    return keys[order], freq[order], np.asarray(columns["eigenvalue_real"], dtype=float)[order]


def _columns(rows: list) -> dict:
    table = np.asarray(rows, dtype=float).reshape(-1, len(REFERENCE["columns"]))
    return {c: table[:, i] for i, c in enumerate(REFERENCE["columns"])}


def _select(columns: dict, criterion: int) -> dict:
    keep = np.asarray(columns["criterion"]) == criterion
    return {k: np.asarray(v)[keep] for k, v in columns.items()}


@pytest.mark.parametrize("name", sorted(REFERENCE["studies"]))
def test_same_instabilities_as_before_the_speed_work(name):
    ref = _columns(REFERENCE["studies"][name])
    case = load_uncertain_case(CASE_DIR / f"{name}.toml")
    n, seed = REFERENCE["n_cases"], REFERENCE["seed"]
    got = evaluate_chunk(case, range(n), seed, criteria=tuple(REFERENCE["criteria"])).rows
    loci = CRITERIA.index("loci")
    k0, f0, v0 = _key_sorted(_select(ref, loci))
    k1, f1, v1 = _key_sorted(_select(got, loci))
    assert k1.shape == k0.shape and np.array_equal(k1, k0), (name, k0.shape, k1.shape)
    np.testing.assert_allclose(f1, f0, rtol=1e-8, atol=0.0)
    np.testing.assert_allclose(v1, v0, rtol=1e-7, atol=1e-9)

    me = CRITERIA.index("max-eig")
    old, new = _select(ref, me), _select(got, me)
    matched = np.zeros(new["freq_hz"].size, dtype=bool)
    for c, m, f in zip(old["case"], old["mode_index"], old["freq_hz"], strict=True):
        hit = (new["case"] == c) & (new["mode_index"] == m) & np.isclose(new["freq_hz"], f, rtol=1e-8, atol=0)
        assert hit.sum() == 1, (name, int(c), int(m), float(f))  # every old max-eig row is still there
        matched |= hit
    ctx = load_context(case)
    for c, f, v in zip(
        new["case"][~matched], new["freq_hz"][~matched], new["eigenvalue_real"][~matched], strict=True
    ):
        # a new max-eig row: a loci crossing (same case and frequency) at which Re lambda is the
        # largest eigenvalue's modulus -- the eigenvalues of Q there, from a loop built anew
        assert np.any((k1[:, 0] == c) & np.isclose(f1, f, rtol=1e-12, atol=0)), (name, int(c), float(f))
        det = case.case_dict(case.sample(int(c), seed))
        contacts = build_contacts([det], np.array([det["loop"]["v0_m_s"]]))[0]
        loop = build_loop(ctx.wheel, contacts, float(det["loop"]["v0_m_s"]), rail=ctx.rail)
        largest = np.abs(np.linalg.eigvals(loop.open_loop([f]))[0]).max()
        assert v == pytest.approx(largest, rel=1e-7), (name, int(c), float(f))


def test_reference_covers_every_bundled_study():
    from loopsqueal.cli.cases import study_cases

    assert sorted(REFERENCE["studies"]) == sorted(r["name"] for r in study_cases())
    assert sum(len(r) for r in REFERENCE["studies"].values()) > 1000  # instabilities to compare
