"""Evaluate a chunk of drawn cases of a study: draw, build the loops, find every instability.

One chunk is a fixed range of case indices. Its cases are drawn from their own seeds
(:func:`~loopsqueal.studies.uncertain.case_seed`), their contacts built in one batch
(:func:`~loopsqueal.studies.batch_contacts.build_contacts`), and each loop analysed by

* ``"max-eig"`` (default) -- the thesis' max-eigenvalue criterion (eqs 6.51-6.52, 6.3.2) over the
  band: every real-axis crossing beyond +1 of the largest eigenvalue, with its real part and the wheel
  mode behind it (:func:`dominant_mode`, the one definition of :mod:`loopsqueal.stability.modes`: the
  largest modal energy share). The crossings are those of the characteristic loci where the crossing
  locus is the largest eigenvalue (:func:`loopsqueal.stability.max_eigenvalue_from_loci`, as
  :func:`loopsqueal.stability.analyse_loop` does; ``tests/stability/test_criteria.py`` checks it
  against the direct root-finding of :func:`~loopsqueal.stability.max_eigenvalue_response`). Until
  issue 15 the rows were kept only where ``Im lambda_max`` also changed sign between two grid points
  (the direct route's brackets); that dropped genuine crossings of the largest eigenvalue inside an
  interval whose ends see another locus as the largest, and it made the rows depend on the grid. The
  rows are now every such crossing: a function of the loci alone, whatever grid certified them;
* ``"loci"`` -- the characteristic loci (:func:`loopsqueal.stability.characteristic_loci_response`):
  every crossing beyond +1 of any eigenvalue of ``Q``, not only the largest (CONVENTIONS.md); on the
  same grid and eigen-decomposition as ``"max-eig"``;
* ``"poles"`` (opt-in) -- the closed-loop poles (:func:`loopsqueal.stability.closed_loop_poles_response`;
  exact: for a track through its certified rational model, fitted once per track and rail position
  for contacts at one position along the rail and shared by every case of the study, but once per
  case -- a few seconds -- for contacts at several positions, as on the Sirio two-contact cases):
  every pole with a positive growth rate and a frequency inside the case's band, with the wheel mode
  dominating it.

The wheel and the rail are loaded once per process (``load_context`` is cached), so a worker pays
for them once; a track rail is tabulated there over the case's band
(:class:`~loopsqueal.rail.track_table.TabulatedTrack`: certified to 1e-9 against the exact track, which
every case would otherwise evaluate at a few thousand frequencies of its own). The result of a case
depends only on the case file, the seed and the case index -- not on the chunk, the worker or the
executor.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from loopsqueal.loop import build_loop
from loopsqueal.rail.track import Track
from loopsqueal.rail.track_table import TabulatedTrack
from loopsqueal.stability import (
    characteristic_loci_response,
    closed_loop_poles_response,
    max_eigenvalue_from_loci,
)
from loopsqueal.stability._adaptive import resolved_source
from loopsqueal.stability._source import as_source
from loopsqueal.stability.grid import mode_aware_grid
from loopsqueal.stability.modes import crossing_mode as dominant_mode
from loopsqueal.stability.modes import crossing_modes as dominant_modes
from loopsqueal.studies.batch_contacts import build_contacts
from loopsqueal.studies.uncertain import UncertainCase, load_uncertain_case, parse_deterministic

__all__ = [
    "CRITERIA",
    "StudyContext",
    "ChunkResult",
    "load_context",
    "evaluate_chunk",
    "analyse_case",
    "dominant_mode",
    "chunk_task",
]

#: Criterion codes stored in the results (index into this tuple).
CRITERIA = ("poles", "max-eig", "loci")

#: The seed grid the certified refinement starts from (:func:`~loopsqueal.stability.mode_aware_grid`):
#: points per resonance, spaced uniformly in resonance phase (the peak and both flanks of every
#: resonance the grid knows of sampled), and a uniform background. The refinement
#: (:func:`~loopsqueal.stability._adaptive.refine_grid`) then adds points wherever an eigenvalue moves by
#: more than half its size -- with ``axis_beyond=1`` (the rows keep only crossings beyond +1) the size is
#: at least its distance to the ray [1, +inf), which relaxes the test left of ``Re lambda = 1/2`` --
#: and wherever a locus passes the real axis beyond +1 closer than it moves (two crossings could hide
#: in such an interval). The analysis functions' default
#: grid (16 points per resonance) spends most of its points on resonances whose circles in the
#: eigenvalue plane are far smaller than that. The background stays as dense as theirs: it is what
#: samples the resonances the grid does not know of -- the spring-held modes shifted by a flexible
#: rail (``loop_resonances`` places them on a rigid rail) -- whose whole circle the certificate cannot
#: see between two points (Sirio hybrid, case 76: two crossings near 2295 Hz, 13-22 Hz from the
#: nearest placed resonance, were lost with a 100 Hz background). ``tests/studies/test_results_unchanged.py``
#: checks the instabilities against the code before.
SEED_POINTS_PER_MODE = 4
#: Background points of the seed grid over the band (12.5 Hz steps over a 0-5 kHz band).
SEED_BACKGROUND_POINTS = 400


@dataclass(frozen=True)
class StudyContext:
    """What every case of a study shares: the case description, the wheel, the rail and the band.

    Attributes
    ----------
    case : UncertainCase
    wheel : WheelModes
    rail : "rigid", a Track, or a TabulatedTrack (a track with a band)
    band_hz : (float, float) or None [Hz]
    """

    case: UncertainCase
    wheel: object
    rail: object
    band_hz: tuple | None


@functools.lru_cache(maxsize=4)
def _context(path: str, digest: str, wheel_override: str | None) -> StudyContext:
    case = load_uncertain_case(path, check=False)
    if case.digest != digest:
        raise RuntimeError(f"{path} changed while the study ran")
    det = parse_deterministic(case.path, case.case_dict(case.centre()))
    wheel = det.wheel
    if wheel_override is not None:
        from loopsqueal.wheel import load_modes

        wheel = load_modes(wheel_override)
    rail = det.rail
    if isinstance(rail, Track) and det.band_hz is not None:
        # every case evaluates the same rail-frame mobilities: tabulated once per process (certified
        # to 1e-9 against the exact track, exact where the table fails; rail.track_table)
        rail = TabulatedTrack(rail, tuple(det.band_hz))
    return StudyContext(case, wheel, rail, det.band_hz)


def load_context(case: UncertainCase, wheel_override=None) -> StudyContext:
    """Return the (per-process cached) context of a validated case.

    ``wheel_override`` (a modal file path) replaces the case's wheel, as the damping design does with
    a modified wheel. It is taken as the wheel in the case's frame: the case's ``flange_side`` mirror
    is not applied to it again.

    Parameters
    ----------
    case : UncertainCase
        The validated study case; the cache key is its path and digest.
    wheel_override : str or path-like, optional
        Modal file replacing the case's wheel; None keeps the case's wheel.

    Returns
    -------
    StudyContext
        The case, the wheel, the rail (``"rigid"``, the exact :class:`~loopsqueal.rail.track.Track`, or
        a :class:`~loopsqueal.rail.track_table.TabulatedTrack` over the band when the case has one)
        and the band [Hz] (or None), built once per process and wheel.
    """
    return _context(str(case.path), case.digest, None if wheel_override is None else str(wheel_override))


@dataclass(frozen=True)
class ChunkResult:
    """Outcome of :func:`evaluate_chunk`.

    Attributes
    ----------
    case_index : (k,) int, the chunk's case indices
    inputs : (k, n_inputs) drawn values in file units (:attr:`UncertainCase.input_names`)
    active_contacts : (k,) int, contacts present in each case
    rows : dict of 1-D arrays, one entry per instability: ``case`` (case index), ``criterion``
        (index into :data:`CRITERIA`), ``freq_hz``, ``growth_rate_per_s`` (poles; NaN for max-eig),
        ``eigenvalue_real`` (max-eig ``Re lambda``; NaN for poles), ``mode_index`` (dominant wheel
        mode of a pole or of a crossing)
    """

    case_index: np.ndarray
    inputs: np.ndarray
    active_contacts: np.ndarray
    rows: dict


def _empty_rows() -> dict:
    return {
        k: [] for k in ("case", "criterion", "freq_hz", "growth_rate_per_s", "eigenvalue_real", "mode_index")
    }


def analyse_case(loop, band_hz, index: int, rows: dict, criteria=("max-eig",)) -> None:
    """Append the instabilities of one loop to ``rows`` (see :class:`ChunkResult`).

    Parameters
    ----------
    loop : SquealLoop
    band_hz : (float, float) or None
        Band [Hz] of the max-eigenvalue criterion, and the poles kept.
    index : int
        Case index written in the rows.
    rows : dict of lists
    criteria : tuple of str
        Any of :data:`CRITERIA`.
    """
    lo, hi = (0.0, np.inf) if band_hz is None else band_hz

    def add(code, f, g, v, m):
        rows["case"].append(index)
        rows["criterion"].append(code)
        rows["freq_hz"].append(float(f))
        rows["growth_rate_per_s"].append(float(g))
        rows["eigenvalue_real"].append(float(v))
        rows["mode_index"].append(int(m))

    if "poles" in criteria:
        poles = closed_loop_poles_response(loop)
        keep = poles.unstable & (poles.freq_hz > max(lo, 0.0)) & (poles.freq_hz <= hi)
        for f, g, m in zip(
            poles.freq_hz[keep], poles.growth_rate_per_s[keep], poles.mode_index[keep], strict=True
        ):
            add(0, f, g, np.nan, m)
    if "max-eig" in criteria or "loci" in criteria:
        # one certified grid and one eigen-decomposition for both: the source is refined here once (the
        # criteria take a resolved source as it is), not once per criterion
        seed = mode_aware_grid(
            loop, band_hz, points_per_mode=SEED_POINTS_PER_MODE, background_points=SEED_BACKGROUND_POINTS
        )
        src = resolved_source(as_source(loop, seed, band_hz), axis_beyond=1.0)
        # the loci first, then the largest eigenvalue's crossings as the loci crossings that are the
        # largest eigenvalue there (max_eigenvalue_from_loci, as analyse_loop does: one evaluation of Q
        # at the crossings). Whatever criteria are asked for, max-eig is found this way, so its rows do
        # not depend on whether the loci are stored too.
        # only the crossings that can lie beyond +1 are located (the rows keep no other)
        lo_ = characteristic_loci_response(src, min_crossing_value=1.0)
        # (criterion code, freq, value, value picking the crossing eigenvalue -- NaN: the largest)
        parts = []
        if "max-eig" in criteria:
            me = max_eigenvalue_from_loci(lo_, src)
            keep = me.crossing_value > 1.0
            f, v = me.crossing_freq_hz[keep], me.crossing_value[keep]
            parts.append((np.full(f.size, 1), f, v, np.full(f.size, np.nan)))
        if "loci" in criteria:
            keep = lo_.crossing_value > 1.0
            f, v = lo_.crossing_freq_hz[keep], lo_.crossing_value[keep]
            parts.append((np.full(f.size, 2), f, v, v))
        code, freq, value, pick = (np.concatenate(p) for p in zip(*parts, strict=True))
        if freq.size:
            # the wheel mode behind every crossing of the case in one evaluation of the loop
            modes = dominant_modes(loop, freq, pick)
            for c, f, v, m in zip(code, freq, value, modes, strict=True):
                add(c, f, np.nan, v, m)


def evaluate_chunk(
    case: UncertainCase, indices, seed: int, wheel_override=None, criteria=("max-eig",)
) -> ChunkResult:
    """Draw and analyse the cases ``indices`` of a study with seed ``seed``.

    Parameters
    ----------
    case : UncertainCase
        The validated study case.
    indices : sequence of int
        Case indices (0-based).
    seed : int
        Study seed.
    wheel_override : path, optional
        Modal file replacing the case's wheel.
    criteria : tuple of str
        Criteria to apply (:data:`CRITERIA`).

    Returns
    -------
    ChunkResult
        The chunk's case indices, drawn inputs (file units), active contacts per case and one row per
        instability found (frequency [Hz], growth rate [1/s] or ``Re lambda`` [-], dominant mode).
    """
    ctx = load_context(case, wheel_override)
    idx = np.asarray(list(indices), dtype=int)
    inputs = np.array([case.sample(i, seed) for i in idx]).reshape(idx.size, len(case.entries))
    dets = [case.case_dict(v) for v in inputs]
    v0 = np.array([d["loop"]["v0_m_s"] for d in dets])
    contacts = build_contacts(dets, v0)
    rows = _empty_rows()
    for i, cs, speed in zip(idx, contacts, v0, strict=True):
        if cs:
            loop = build_loop(ctx.wheel, cs, float(speed), rail=ctx.rail)
            analyse_case(loop, ctx.band_hz, int(i), rows, criteria)
    return ChunkResult(
        idx,
        inputs,
        np.array([len(c) for c in contacts], dtype=int),
        {
            k: np.asarray(v, dtype=float if k in ("freq_hz", "growth_rate_per_s", "eigenvalue_real") else int)
            for k, v in rows.items()
        },
    )


def chunk_task(
    path: str, digest: str, indices: tuple, seed: int, wheel_override=None, criteria=("max-eig",)
) -> ChunkResult:
    """Picklable task for an executor: re-read the case in the worker and evaluate a chunk.

    Parameters
    ----------
    path : str
        Path of the uncertain case file.
    digest : str
        Digest of the case the study started with (:attr:`UncertainCase.digest`); a different file
        raises ``RuntimeError``.
    indices : tuple of int
        Case indices of the chunk (0-based).
    seed : int
        Study seed.
    wheel_override : str or path-like, optional
        Modal file replacing the case's wheel.
    criteria : tuple of str
        Criteria to apply (:data:`CRITERIA`).

    Returns
    -------
    ChunkResult
        The chunk's case indices, drawn inputs (file units), active contacts per case and one row per
        instability found (frequency [Hz], growth rate [1/s] or ``Re lambda`` [-], dominant mode).
    """
    case = load_uncertain_case(Path(path), check=False)
    if case.digest != digest:
        raise RuntimeError(f"{path} changed while the study ran")
    return evaluate_chunk(case, indices, seed, wheel_override, criteria)
