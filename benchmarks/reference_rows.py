"""Write the rows of the first cases of every bundled study: the reference of "results unchanged".

Run on the code *before* a speed change; ``tests/studies/test_results_unchanged.py`` then checks that
the changed code finds the same instabilities (the same cases, criteria and wheel modes; frequencies
and real parts to round-off) on the same seeds. The stored file says which commit wrote it.

Run: ``python benchmarks/reference_rows.py [--cases N] [--out tests/studies/data/reference_rows.json]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from loopsqueal.cli.cases import study_cases  # noqa: E402
from loopsqueal.loop.case import CASE_DIR  # noqa: E402
from loopsqueal.studies import load_uncertain_case  # noqa: E402
from loopsqueal.studies.evaluate import evaluate_chunk  # noqa: E402

CRITERIA = ("max-eig", "loci")  # what `loopsqueal run` applies
SEED = 0  # the seed `loopsqueal run` uses by default


COLUMNS = ("case", "criterion", "mode_index", "freq_hz", "eigenvalue_real")


def rows_of(name: str, n_cases: int) -> list:
    """The rows of cases ``0 .. n_cases - 1`` of the bundled study ``name`` (seed 0), one list each."""
    case = load_uncertain_case(CASE_DIR / f"{name}.toml")
    r = evaluate_chunk(case, range(n_cases), SEED, criteria=CRITERIA)
    cols = [np.asarray(r.rows[c]).tolist() for c in COLUMNS]
    return [list(row) for row in zip(*cols, strict=True)]


def dump(out: dict) -> str:
    """The reference as JSON with one row per line (diffable)."""
    head = {k: v for k, v in out.items() if k != "studies"}
    lines = ["{"] + [f" {json.dumps(k)}: {json.dumps(v)}," for k, v in head.items()] + [' "studies": {']
    names = sorted(out["studies"])
    for i, name in enumerate(names):
        rows = ",\n   ".join(json.dumps(r) for r in out["studies"][name])
        body = f"\n   {rows}\n  " if rows else ""
        lines.append(f"  {json.dumps(name)}: [{body}]" + ("," if i < len(names) - 1 else ""))
    return "\n".join(lines + [" }", "}"]) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=16)
    parser.add_argument("--out", default="tests/studies/data/reference_rows.json")
    args = parser.parse_args()
    root = Path(__file__).resolve().parents[1]
    commit = subprocess.run(
        ["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    out = {
        "commit": commit,
        "seed": SEED,
        "n_cases": args.cases,
        "criteria": list(CRITERIA),
        "columns": list(COLUMNS),
        "studies": {},
    }
    for row in study_cases():
        out["studies"][row["name"]] = rows_of(row["name"], args.cases)
        print(row["name"], len(out["studies"][row["name"]]), "rows", flush=True)
    Path(args.out).write_text(dump(out), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
