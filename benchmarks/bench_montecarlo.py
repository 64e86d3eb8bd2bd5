"""Benchmark of the Monte-Carlo studies (issues 6 and 15, "Performance").

For every bundled study case: cases per second with 1 and with 2 worker processes (wall clock) and
the CPU seconds per case; then, for one case, where the time goes (cProfile of one chunk, by
function). The criteria are those of ``loopsqueal run`` (max-eig and loci).

Figures are also given in **reference units**: the time numpy's ``eigvals`` takes for 90 000 random
complex 6x6 matrices on one core (one BLAS thread), measured in the same run (before and after the
studies; the smaller is the unit, the larger says how much the load changed). A study's ratio (its
wall time on 2 workers divided by the unit) compares across machines and loads. Aims (issue 15):
450 Sprinter cases (``loopsqueal run sprinter-check-rail``) at <= 5.5 units, every bundled 450-case
study <= 8 units. ``--cli`` times the command itself (450 cases, 2 workers, start-up included), with
the unit measured right before and after each run (the machine's speed drifts under load).

Run: ``python benchmarks/bench_montecarlo.py [--cases N] [--only CASE ...] [--cli] [--wheel-dir DIR]``.
``--wheel-dir`` points the cases at modal files ``DIR/<name>.json`` (e.g. a build of the FE datasets
outside the package, ``loopsqueal fe build NAME --out DIR``) instead of the shipped ones. The machine
may be shared: the CPU time per case is the figure that does not depend on the other load.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import pstats
import re
import resource
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from _timing import reference_unit  # noqa: E402

from loopsqueal.cli.cases import study_cases  # noqa: E402
from loopsqueal.loop.case import CASE_DIR  # noqa: E402
from loopsqueal.studies import load_uncertain_case, run_study  # noqa: E402
from loopsqueal.studies.evaluate import evaluate_chunk  # noqa: E402


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    s = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime + s.ru_utime + s.ru_stime


def _case_path(name: str, wheel_dir, tmp: Path) -> Path:
    path = CASE_DIR / f"{name}.toml"
    if wheel_dir is None:
        return path
    text = re.sub(
        r'modes = "([^"]+)"',
        lambda m: f'modes = "{Path(wheel_dir) / (m.group(1) + ".json")}"',
        path.read_text(encoding="utf-8"),
    )
    out = tmp / f"{name}.toml"
    out.write_text(text, encoding="utf-8")
    return out


CRITERIA = ("max-eig", "loci")  # what `loopsqueal run` applies


def bench(name: str, n: int, wheel_dir, tmp: Path, unit: float) -> None:
    case = load_uncertain_case(_case_path(name, wheel_dir, tmp))
    row = [f"{name:30s}"]
    for workers in (1, 2):
        cpu0, t0 = _cpu_children(), time.perf_counter()
        run_study(case, n, seed=0, workers=workers, criteria=CRITERIA)
        wall, cpu = time.perf_counter() - t0, _cpu_children() - cpu0
        row.append(
            f"{workers} worker(s): {n / wall:6.1f} cases/s ({wall:6.1f} s, {cpu / n * 1e3:5.0f} ms CPU/case)"
        )
        if workers == 1:
            base = wall
    est = 450 * wall / n
    row.append(f"speed-up x{base / wall:.2f}; 450 cases on 2 workers ~{est:5.1f} s = {est / unit:4.1f} units")
    print("  ".join(row), flush=True)


def bench_cli(name: str, tmp: Path) -> float:
    """Wall time [s] of ``loopsqueal run NAME`` (450 cases, 2 workers, start-up included); prints it,
    and the study time (the cases' run, as issue 15 measures it) in reference units.

    The reference unit is measured right before and right after the run and the ratio taken to their
    mean: this machine's speed drifts by up to 1.7x under sustained load (the unit measured every few
    seconds of a steady load went from 2.1 to 3.7 s), so a unit measured minutes away misstates it.
    """
    import subprocess

    out = tmp / f"cli-{name}"
    before = reference_unit(1)
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "loopsqueal.cli", "run", name, "--workers", "2", "--out", str(out)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    wall = time.perf_counter() - t0
    after = reference_unit(1)
    mean = 0.5 * (before + after)
    # the study time of issue 15's ratio: the run of the cases (summary.json's elapsed_s), without the
    # command's start-up, the plot and the report
    study = float(json.loads((out / "summary.json").read_text(encoding="utf-8"))["elapsed_s"])
    print(
        f"loopsqueal run {name:30s} study {study:5.1f} s = {study / mean:4.1f} units; {wall:5.1f} s wall "
        f"with start-up and outputs = {wall / mean:4.1f} units (unit {before:.2f} s before, {after:.2f} s "
        "after)",
        flush=True,
    )
    return wall


def profile(name: str, wheel_dir, tmp: Path, top: int = 12) -> None:
    case = load_uncertain_case(_case_path(name, wheel_dir, tmp))
    evaluate_chunk(case, range(2), 0, criteria=CRITERIA)  # warm: wheel and rail loaded, rail tabulated
    prof = cProfile.Profile()
    prof.enable()
    evaluate_chunk(case, range(10, 20), 0, criteria=CRITERIA)
    prof.disable()
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(top)
    print(f"\nwhere the time goes, {name}, one chunk of 10 cases (cProfile, by own time):")
    print("\n".join(line for line in buf.getvalue().splitlines() if line.strip())[:4000])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=90)
    parser.add_argument("--only", nargs="+", default=None)
    parser.add_argument("--wheel-dir", default=None)
    parser.add_argument("--profile", default="sprinter-check-rail")
    parser.add_argument(
        "--cli", action="store_true", help="time `loopsqueal run CASE` (450 cases, 2 workers) instead"
    )
    args = parser.parse_args()
    names = args.only or [r["name"] for r in study_cases()]
    unit = reference_unit()
    print(
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; reference unit (eigvals of "
        f"90 000 complex 6x6 on one core) {unit:.2f} s; "
        + ("450 cases per run, the CLI" if args.cli else f"{args.cases} cases per run"),
        flush=True,
    )
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            if args.cli:
                bench_cli(name, Path(tmp))
            else:
                bench(name, args.cases, args.wheel_dir, Path(tmp), unit)
        after = reference_unit()
        print(
            f"reference unit after the studies {after:.2f} s (before {unit:.2f} s); load average "
            f"{os.getloadavg()[0]:.1f}",
            flush=True,
        )
        if args.profile and not args.cli:
            profile(args.profile, args.wheel_dir, Path(tmp))


if __name__ == "__main__":
    sys.exit(main())
