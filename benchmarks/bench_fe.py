"""Figures of the wheel FE (issue 4): timing, mesh convergence, measured comparison, Appendix A.

Run: ``.venv/bin/python benchmarks/bench_fe.py [--quick] [--with-update]``. Prints

1. build time of each shipped dataset and the solve time per harmonic;
2. mesh convergence of the class15x frequencies of thesis Table 2.3 (n = 2, 4, 6, 8);
3. class15x against Table 2.3, n = 2...8, laid out like thesis Table 3.3, and sirio against the tyre
   modes of Figs 2.6-2.15 / Table 3.1 and the web modes of Figs 2.16-2.21, with the mesh convergence
   of those sirio modes;
4. thesis Appendix A's claim: the mobility at a tread point 50 mm from the nominal one from the FE
   shapes there, against the rigid transformation T(l) of the nominal shapes, below 5 kHz;
5. with ``--with-update``, the time of the sirio rebuild with the model updating.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from loopsqueal.frames import rigid_transformation
from loopsqueal.wheel.fe.datasets import (
    build_dataset,
    load_parameters,
    measured_modes,
    section_from_parameters,
)
from loopsqueal.wheel.fe.model import solve_wheel
from loopsqueal.wheel.fe.updating import match_modes
from loopsqueal.wheel.modal_sum import modal_mobility

KEYS = (("axial", 0, "0-n-c"), ("radial", None, "radial"), ("axial", 1, "1-n-c"))


def timings(out_dir):
    print("1. build time and solve time per harmonic")
    for name in ("class15x", "sirio"):
        res = build_dataset(name, out_dir)
        per = ", ".join(f"{t:.2f}" for t in res.wheel.solve_seconds)
        mesh = res.wheel.mesh
        print(
            f"   {name}: {mesh.n_elements} Q9 elements, {mesh.n_nodes} nodes, build {res.build_seconds:.1f} s"
        )
        print(f"      solve per harmonic n = 0...{len(res.wheel.solve_seconds) - 1} [s]: {per}")


def convergence(sizes):
    print("2. class15x mesh convergence (Hz; Table 2.3 modes)")
    params = load_parameters("class15x")
    header = "   size_mm  elements " + " ".join(f"{n}:{lab:>7}" for n in (2, 4, 6, 8) for _, _, lab in KEYS)
    print(header)
    for h in sizes:
        sec = section_from_parameters(params, element_size_m=h)
        t0 = time.perf_counter()
        wheel = solve_wheel(sec, 8, 9000.0)
        dt = time.perf_counter() - t0
        row = []
        for n in (2, 4, 6, 8):
            for fam, circ, _ in KEYS:
                m = wheel.find(n, fam, circ)
                row.append(f"{m.freq_hz:9.1f}" if m else f"{'-':>9}")
        print(f"   {1e3 * h:7.1f} {wheel.mesh.n_elements:9d} " + " ".join(row) + f"   ({dt:.1f} s)")


def comparison():
    print("3a. class15x against thesis Table 2.3 (error = (FE - measured) / measured), cf. Table 3.3")
    params = load_parameters("class15x")
    wheel = solve_wheel(section_from_parameters(params), 8, 9000.0)
    res = match_modes(wheel, measured_modes(params, "undamped", n_range=(2, 8)))
    table = {(r.measured.nodal_diameters, r.measured.family, r.measured.nodal_circles): r for r in res}
    print(f"   {'n':>3} " + " ".join(f"{lab:>8}" for _, _, lab in KEYS))
    means = {lab: [] for _, _, lab in KEYS}
    for n in range(2, 9):
        cells = []
        for fam, circ, lab in KEYS:
            r = table.get((n, fam, circ))
            if r is None or r.error is None:
                cells.append(f"{'-':>8}")
            else:
                cells.append(f"{100 * r.error:+7.1f}%")
                means[lab].append(abs(r.error))
        print(f"   {n:>3} " + " ".join(cells))
    print(
        "   mean "
        + " ".join(f"{100 * np.mean(v):7.1f}%" for v in means.values())
        + "   (thesis FE: 5.9 %, 1.4 %, 3.0 %)"
    )
    print("3b. sirio against the measured tyre modes (Figs 2.6-2.14), then the web modes (Figs 2.16-2.21)")
    params = load_parameters("sirio")
    wheel = solve_wheel(section_from_parameters(params), 6, 7000.0)
    res = match_modes(wheel, measured_modes(params, n_range=(2, 6), for_update=True))
    for group in (("axial", "radial"), ("web",)):
        errs = []
        for r in sorted(res, key=lambda r: r.measured.freq_hz):
            if r.measured.family not in group:
                continue
            e = "-" if r.error is None else f"{100 * r.error:+.1f}%"
            fe = "-" if r.fe_hz is None else f"{r.fe_hz:.0f}"
            print(
                f"   n={r.measured.nodal_diameters} {r.measured.family:<7} {r.measured.freq_hz:7.0f} Hz  "
                f"FE {fe:>6}  {e}"
            )
            errs.append(1.0 if r.error is None else abs(r.error))
        print(
            f"   {'/'.join(group)}: mean |error| {100 * np.mean(errs):.2f} %, max {100 * np.max(errs):.2f} %"
            + ("   (issue 4: every tyre mode within 5 %, mean within 3 %)" if "axial" in group else "")
        )


def sirio_convergence(sizes):
    print("3c. sirio mesh convergence (Hz) of the measured tyre and web modes, labels included")
    params = load_parameters("sirio")
    measured = sorted(
        measured_modes(params, n_range=(2, 6), for_update=True),
        key=lambda m: (m.family == "web", m.freq_hz),
    )
    heads = [f"{m.nodal_diameters}{m.family[0]}{m.freq_hz:.0f}".rjust(7) for m in measured]
    print("   size_mm " + " ".join(heads))
    for h in sizes:
        t0 = time.perf_counter()
        wheel = solve_wheel(section_from_parameters(params, element_size_m=h), 6, 6700.0)
        dt = time.perf_counter() - t0
        matched = match_modes(wheel, measured)
        cells = [("-" if r.fe_hz is None else f"{r.fe_hz:.0f}").rjust(7) for r in matched]
        print(f"   {1e3 * h:7.0f} " + " ".join(cells) + f"   ({wheel.mesh.n_elements} elements, {dt:.1f} s)")


def update_timing(out_dir):
    print("5. sirio build with --update (least-squares refit of the [update] parameters)")
    res = build_dataset("sirio", out_dir, update=True)
    errs = [abs(r.error) for r in res.residuals if r.measured.family != "web" and r.error is not None]
    print(
        f"   {res.update.evaluations} FE solves, build {res.build_seconds:.0f} s; tyre modes after the "
        f"refit: mean {100 * np.mean(errs):.2f} %, max {100 * np.max(errs):.2f} %"
    )


def appendix_a(offset_y_m=0.050, f_max_hz=5000.0):
    print(
        f"4. Appendix A: tread point y = {1e3 * offset_y_m:+.0f} mm, FE shapes vs rigid transformation of P0"
    )
    params = load_parameters("class15x")
    sec = section_from_parameters(params)
    wheel = solve_wheel(sec, 10, 12000.0)
    r0 = sec.nominal_radius_m
    pt = (r0, offset_y_m)
    modes = wheel.to_wheel_modes(1e-3, named_points={"p": pt})  # light, uniform damping for the comparison
    phi0, phip = modes.shapes, modes.points["p"]
    phit = phi0 @ rigid_transformation((0.0, offset_y_m, 0.0), 0.0).T
    f = np.linspace(50.0, f_max_hz, 4000)
    s = 2j * np.pi * f
    w = modes.omega_rad_s
    z = modes.damping_ratio
    dofs = {"x": 0, "y": 1, "z": 2}
    for name, d in dofs.items():
        y_fe = modal_mobility(w, z, phip[:, [d]], phip[:, [d]], s)[:, 0, 0]
        y_rt = modal_mobility(w, z, phit[:, [d]], phit[:, [d]], s)[:, 0, 0]
        rel = np.abs(y_rt - y_fe) / np.abs(y_fe)
        # "away from antiresonances": drop frequencies where |Y_FE| is below a tenth of its running median
        mag = np.abs(y_fe)
        med = np.array([np.median(mag[max(0, i - 100) : i + 100]) for i in range(mag.size)])
        keep = mag > 0.1 * med
        ok = rel[keep] <= 0.10
        bands = []
        for lo, hi in ((0.0, 1000.0), (1000.0, 2500.0), (2500.0, f_max_hz)):
            sel = keep & (f >= lo) & (f < hi)
            bands.append(f"{lo / 1e3:.1f}-{hi / 1e3:.1f} kHz {100 * np.mean(rel[sel] <= 0.10):.0f} %")
        print(
            f"   Y_{name}{name}: within 10 % at {100 * ok.mean():.1f} % of frequencies off antiresonances "
            f"(median diff {100 * np.median(rel[keep]):.1f} %); by band: " + ", ".join(bands)
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the fine meshes of the convergence table")
    parser.add_argument(
        "--out", default="/tmp/loopsqueal_bench_fe", help="where the timing build writes files"
    )
    parser.add_argument(
        "--with-update", action="store_true", help="also time the sirio rebuild with --update (minutes)"
    )
    args = parser.parse_args()
    timings(args.out)
    convergence((0.03, 0.015, 0.008) if args.quick else (0.03, 0.02, 0.015, 0.01, 0.008, 0.006))
    comparison()
    sirio_convergence((0.015, 0.012, 0.008) if args.quick else (0.015, 0.012, 0.010, 0.008, 0.006))
    appendix_a()
    if args.with_update:
        update_timing(args.out)


if __name__ == "__main__":
    main()
