"""Time-domain speed: simulated seconds per wall-clock second, one and two contacts (issue 7).

Run: ``.venv/bin/python benchmarks/bench_timedomain.py [--duration-s T] [--bundled]``. Prints, per
case, the state count, the step, the set-up time (rail fit, friction surface) fresh and read back
from the set-up cache (:mod:`loopsqueal.timedomain.setup_cache`, in a temporary directory here), the
integration time per step and the rate; ``--sirio-0.5`` times the issue-15 aim: ``loopsqueal
simulate sirio-two-contact-inner --duration-s 0.5`` in <= 40 s wall including set-up, twice (a fresh
cache, then a hit).
``--bundled`` adds the thesis' Sirio two-contact and Sprinter check-rail cases (FE wheels, centre of
their distributions) -- the issue's aim is 0.5 s of a two-contact squeal in under 60 s on one core.
``--exact-fastsim`` calls FASTSIM at every step instead of its precomputed surface (the comparison);
``--points-per-period`` sets the step (default 20, as ``simulate``); ``--numpy-loop`` integrates
with the numpy loop instead of the compiled step (:mod:`loopsqueal.timedomain.compiled_step`), the
comparison. The integration is timed apart from the analysis that follows it (fits, spectra, sound).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from _timing import reference_unit

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

DATA = Path(__file__).resolve().parents[1] / "tests" / "timedomain" / "data"


def _timed_integration(compiled):
    """Patch simulate's ``integrate_loop`` to time itself (and run the numpy loop when asked); returns
    the list its wall times are appended to."""
    import functools
    import sys

    import loopsqueal.timedomain.simulate  # noqa: F401  (the module, not the function of that name)
    from loopsqueal.timedomain.integrate import integrate_loop

    module = sys.modules["loopsqueal.timedomain.simulate"]
    times = []

    @functools.wraps(integrate_loop)
    def timed(*args, **kwargs):
        t0 = time.perf_counter()
        out = integrate_loop(*args, compiled=compiled, **kwargs)
        times.append(time.perf_counter() - t0)
        return out

    module.integrate_loop = timed
    return times


def _bench(label, case, raw, duration, nodes, ppp, times):
    from loopsqueal.timedomain import cached_setup_from_case, simulate

    t0 = time.perf_counter()
    setup, _ = cached_setup_from_case(case, raw, surface_nodes=nodes)
    t_fresh = time.perf_counter() - t0
    t0 = time.perf_counter()
    setup, hit = cached_setup_from_case(case, raw, surface_nodes=nodes)
    t1 = time.perf_counter()
    t_cached = t1 - t0
    res = simulate(setup, duration_s=duration, stability_poles=False, points_per_period=ppp)
    t2 = time.perf_counter()
    d = res.to_dict()
    run = t2 - t1
    integration = times[-1]
    per_step = integration / d["newton"]["steps"] * 1e3
    print(
        f"{label:34s} contacts {len(case.contacts)}  modes {setup.plant.n_modes:4d}  "
        f"states {setup.plant.n_states:4d}  dt {d['dt_s'] * 1e6:6.2f} us  setup {t_fresh:6.1f} s fresh, "
        f"{t_cached:6.3f} s cached ({'hit' if hit else 'MISS'})  "
        f"run {run:7.1f} s (integration {integration:6.1f} s, {per_step:.3f} ms/step; analysis "
        f"{run - integration:4.1f} s)  -> {duration / run:.4f} simulated s per s  "
        f"limit cycle {d['limit_cycle']}  newton {d['newton']['newton_steps']}/{d['newton']['steps']} "
        f"(unconverged {d['newton']['unconverged_steps']})",
        flush=True,
    )


def _sirio_cli(duration: float) -> None:
    """Wall time of ``loopsqueal simulate sirio-two-contact-inner`` with a fresh cache, then a hit."""
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, LOOPSQUEAL_CACHE_DIR=cache)
        argv = [sys.executable, "-m", "loopsqueal.cli", "simulate", "sirio-two-contact-inner"]
        argv += ["--duration-s", str(duration), "--json"]
        for what in ("fresh cache", "cache hit"):
            before = reference_unit(1)
            t0 = time.perf_counter()
            subprocess.run(argv, check=True, env=env, stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - t0
            after = reference_unit(1)
            # in reference units too (bench_montecarlo.py): this machine's speed drifts by up to 2x
            # under load; the aim, 40 s on the machine of issue 15 (unit 1.78 s), is 22.5 units
            print(
                f"loopsqueal simulate sirio-two-contact-inner --duration-s {duration:g} ({what}): "
                f"{wall:6.1f} s wall = {wall / (0.5 * (before + after)):5.1f} units (unit {before:.2f} s "
                f"before, {after:.2f} s after), load average {os.getloadavg()[0]:.1f}",
                flush=True,
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration-s", type=float, default=0.1)
    parser.add_argument("--bundled", action="store_true")
    parser.add_argument(
        "--exact-fastsim", action="store_true", help="call FASTSIM at every step instead of its surface"
    )
    parser.add_argument("--points-per-period", type=int, default=20)
    parser.add_argument("--sirio-0.5", dest="sirio", action="store_true", help="time the issue-15 aim only")
    parser.add_argument(
        "--numpy-loop", action="store_true", help="integrate with the numpy loop, not the compiled step"
    )
    args = parser.parse_args()
    if args.sirio:
        _sirio_cli(0.5)
        return
    import tempfile

    os.environ["LOOPSQUEAL_CACHE_DIR"] = tempfile.mkdtemp(prefix="bench-timedomain-")
    from loopsqueal.timedomain.friction_surface import DEFAULT_NODES

    nodes = None if args.exact_fastsim else DEFAULT_NODES
    ppp = args.points_per_period
    from loopsqueal.loop import load_case

    times = _timed_integration(False if args.numpy_loop else None)

    for name in ("stick-slip-rigid", "one-contact-track", "two-contact-track"):
        _bench(
            name + " (two-mode wheel)",
            load_case(DATA / f"{name}.toml"),
            None,
            args.duration_s,
            nodes,
            ppp,
            times,
        )
    if args.bundled:
        from loopsqueal.studies.uncertain import load_uncertain_case, parse_deterministic

        for name in ("sirio-two-contact-inner", "sprinter-check-rail"):
            u = load_uncertain_case(name)
            data = u.case_dict(u.centre())
            case = parse_deterministic(u.path, data)
            _bench(name + " (centre)", case, data, args.duration_s, nodes, ppp, times)


if __name__ == "__main__":
    main()
