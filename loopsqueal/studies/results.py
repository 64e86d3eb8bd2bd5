"""Results of a Monte-Carlo study: an xarray Dataset (``results.nc``), its bands, summary and figure.

Dataset layout (NetCDF 3 through scipy; no netCDF4 library needed)::

    dims:  case, input, instability, mode, mobility_freq
    inputs(case, input)            drawn values, in the case file's units
    input_name(input)              where each input sits in the case file (``contact[2].n0_kn``)
    active_contacts(case)          contacts present in the case (a drawn load of 0 removes one)
    inst_case(instability)         case index of each instability
    inst_criterion(instability)    0 = closed-loop poles, 1 = max-eigenvalue, 2 = characteristic loci
    inst_freq_hz(instability)      unstable frequency [Hz]
    inst_growth_rate_per_s(...)    growth rate Re s [1/s] (poles; NaN for max-eig)
    inst_eigenvalue_real(...)      Re lambda at the crossing [-] (max-eig, loci; NaN for poles)
    inst_mode_index(instability)   dominant wheel mode
    mode_freq_hz(mode), mode_damping_ratio(mode), mode_label(mode)
    mobility_tangential / mobility_normal(mobility_freq)  |Y^w| at the driving contact (largest
                                   falling ratio; attribute mobility_contact) of the centre case
                                   [m/(N s)], lateral and normal directions (background of Fig. 6.9)

Attributes: ``case_name``, ``title``, ``case_digest``, ``seed``, ``n_cases``, ``criteria``,
``band_criterion``, ``criterion_names`` (comma-separated), ``mobility_contact``. No timing is
stored in the data, so the same case and seed give identical files whatever the executor.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from loopsqueal.studies.bands import find_bands
from loopsqueal.validation import InputError, require_choice

__all__ = ["StudyResult", "open_results", "CRITERION_NAMES", "INSTABILITY_FIELDS"]

CRITERION_NAMES = ("poles", "max-eig", "loci")
#: The fields of the instability rows (variables ``inst_<field>``, above).
INSTABILITY_FIELDS = ("case", "criterion", "freq_hz", "growth_rate_per_s", "eigenvalue_real", "mode_index")


@dataclass(frozen=True, eq=False)
class StudyResult:
    """A finished (or partial) study.

    Attributes
    ----------
    dataset : xarray.Dataset, layout in the module docstring
    elapsed_s : float, wall time of the run [s] (NaN when read back from a file)
    already_complete : bool, True when ``run_study(..., resume=True)`` found the run finished and
        computed nothing
    """

    dataset: object
    elapsed_s: float = float("nan")
    already_complete: bool = False

    @property
    def n_cases(self) -> int:
        return int(self.dataset.attrs["n_cases"])

    @property
    def band_criterion(self) -> str:
        return str(self.dataset.attrs["band_criterion"])

    @property
    def computed_criteria(self) -> tuple:
        """The criteria the study applied."""
        return tuple(str(self.dataset.attrs["criteria"]).split(","))

    def instabilities(self, criterion: str | None = None) -> dict:
        """Return the rows of one criterion (default: the band criterion) as arrays.

        Parameters
        ----------
        criterion : {"poles", "max-eig", "loci"}, optional
            Criterion whose rows are returned (default: the band criterion).

        Returns
        -------
        dict of numpy.ndarray, shape (k,)
            One entry per instability of that criterion: ``case`` (case index), ``freq_hz`` [Hz],
            ``growth_rate_per_s`` [1/s] (NaN but for poles), ``eigenvalue_real`` (``Re lambda`` [-],
            NaN for poles), ``mode_index`` (dominant wheel mode).
        """
        crit = self.band_criterion if criterion is None else criterion
        require_choice("criterion", crit, CRITERION_NAMES)
        ds = self.dataset
        sel = np.asarray(ds["inst_criterion"].values) == CRITERION_NAMES.index(crit)
        return {
            "case": np.asarray(ds["inst_case"].values)[sel],
            "freq_hz": np.asarray(ds["inst_freq_hz"].values)[sel],
            "growth_rate_per_s": np.asarray(ds["inst_growth_rate_per_s"].values)[sel],
            "eigenvalue_real": np.asarray(ds["inst_eigenvalue_real"].values)[sel],
            "mode_index": np.asarray(ds["inst_mode_index"].values)[sel],
        }

    def mode_labels(self) -> list:
        return [str(x) for x in np.asarray(self.dataset["mode_label"].values)]

    def bands(self, criterion: str | None = None, **options) -> list:
        """Return the occurrence bands (:func:`~loopsqueal.studies.bands.find_bands`) of one criterion.

        Parameters
        ----------
        criterion : {"poles", "max-eig", "loci"}, optional
            Criterion whose instabilities are grouped (default: the band criterion).
        **options
            Band options of :func:`~loopsqueal.studies.bands.find_bands`: ``rel_gap`` [-],
            ``min_gap_hz`` [Hz], ``min_share`` [-], ``labels``.

        Returns
        -------
        list of Band
            Bands in ascending frequency (range [Hz], occurrence [%], cases, dominant modes with
            their labels); empty when there is no instability.
        """
        rows = self.instabilities(criterion)
        bands = find_bands(
            rows["freq_hz"],
            rows["case"],
            rows["mode_index"],
            self.n_cases,
            wheel_freq_hz=np.asarray(self.dataset["mode_freq_hz"].values),
            **options,
        )
        labels = self.mode_labels()
        for b in bands:
            for m in b.modes:
                m["label"] = labels[m["index"]]
        return bands

    def unstable_case_pct(self, criterion: str | None = None) -> float:
        """Return the share of cases with at least one instability of one criterion.

        Parameters
        ----------
        criterion : {"poles", "max-eig", "loci"}, optional
            Criterion (default: the band criterion).

        Returns
        -------
        float
            Unstable cases over all cases [%].
        """
        return 100.0 * np.unique(self.instabilities(criterion)["case"]).size / self.n_cases

    def summary(self, criterion: str | None = None) -> dict:
        """``summary.json``: ``n_cases``, ``elapsed_s``, ``bands`` (``lo_hz``, ``hi_hz``,
        ``occurrence_pct``, ``modes``) and context.

        Parameters
        ----------
        criterion : {"poles", "max-eig", "loci"}, optional
            Criterion of ``bands`` and ``unstable_cases_pct``; the other computed criteria go
            under ``other_criteria`` (default: the band criterion).

        Returns
        -------
        dict
            JSON-ready: ``case``, ``title``, ``n_cases``, ``seed``, ``elapsed_s`` [s] (None when read
            back from a file), ``criterion``, ``unstable_cases_pct`` [%], ``bands`` (``lo_hz``,
            ``hi_hz`` [Hz], ``occurrence_pct`` [%], ``n_cases``, ``modes``), ``other_criteria``.
        """
        crit = self.band_criterion if criterion is None else criterion
        ds = self.dataset
        return {
            "case": str(ds.attrs["case_name"]),
            "title": str(ds.attrs["title"]),
            "n_cases": self.n_cases,
            "seed": int(ds.attrs["seed"]),
            "elapsed_s": None if np.isnan(self.elapsed_s) else float(self.elapsed_s),
            "criterion": crit,
            "unstable_cases_pct": self.unstable_case_pct(crit),
            "bands": [b.to_dict() for b in self.bands(crit)],
            "other_criteria": {
                c: {
                    "unstable_cases_pct": self.unstable_case_pct(c),
                    "bands": [b.to_dict() for b in self.bands(c)],
                }
                for c in self.computed_criteria
                if c != crit
            },
        }

    def text(self, criterion: str | None = None, top: int = 12) -> str:
        """Readable summary: the most frequent bands with their modes."""
        s = self.summary(criterion)
        lines = [
            f"{s['title']}",
            f"  {s['n_cases']} cases, seed {s['seed']}, criterion {s['criterion']}"
            + ("" if s["elapsed_s"] is None else f", {s['elapsed_s']:.1f} s"),
            f"  unstable in {s['unstable_cases_pct']:.1f} % of the cases",
        ]
        for c, o in s["other_criteria"].items():
            top_o = sorted(o["bands"], key=lambda b: -b["occurrence_pct"])[:4]
            shown = f"top {len(top_o)} of {len(o['bands'])} bands" if len(o["bands"]) > 4 else "bands"
            lines.append(
                f"  criterion {c}: unstable in {o['unstable_cases_pct']:.1f} % of the cases; {shown} "
                + (
                    ", ".join(
                        f"{b['lo_hz']:.0f}-{b['hi_hz']:.0f} Hz {b['occurrence_pct']:.1f} %" for b in top_o
                    )
                    or "-"
                )
            )
        bands = sorted(s["bands"], key=lambda b: -b["occurrence_pct"])[:top]
        if not bands:
            lines.append("  no instability")
        else:
            head = "  band [Hz]          occurrence   modes (natural frequency)"
            if len(s["bands"]) > len(bands):
                head += f"   [the {len(bands)} most frequent of {len(s['bands'])} bands; all in summary.json]"
            lines.append(head)
        for b in bands:
            modes = ", ".join(f"{m['label']} ({m['freq_hz']:.0f} Hz)" for m in b["modes"]) or "-"
            lines.append(
                f"  {b['lo_hz']:7.0f} - {b['hi_hz']:<7.0f}   {b['occurrence_pct']:6.1f} %    {modes}"
            )
        return "\n".join(lines)

    def write_summary(self, path, criterion: str | None = None) -> Path:
        """Write :meth:`summary` as JSON to ``path`` (whole or not at all).

        Parameters
        ----------
        path : str or path-like
            File to write (replaced if it exists).
        criterion : {"poles", "max-eig", "loci"}, optional
            Criterion of the summary (default: the band criterion).

        Returns
        -------
        pathlib.Path
            The path written.
        """
        from loopsqueal._files import write_atomically

        return write_atomically(Path(path), json.dumps(self.summary(criterion), indent=2) + "\n")

    def plot(self, path=None, criterion: str | None = None):
        """Draw the occurrence diagram (:func:`loopsqueal.plots.plot_occurrence`)."""
        from loopsqueal.plots import plot_occurrence

        return plot_occurrence(self, path, criterion=criterion)


def open_results(path) -> StudyResult:
    """Read a ``results.nc`` or ``results.zarr`` written by :func:`loopsqueal.studies.run_study` (or the
    directory holding one; a zarr store is opened lazily, ``xarray.open_zarr(..., consolidated=False)``).

    Parameters
    ----------
    path : str or path-like
        ``results.nc``, ``results.zarr``, or a run's output directory (its ``results.nc`` is preferred
        when both exist).

    Returns
    -------
    StudyResult
        The study; ``elapsed_s`` is NaN (no timing is stored). A ``.nc`` file is loaded into memory.

    Raises
    ------
    InputError
        ``path`` (or the results file in the directory) does not exist.
    """
    import xarray as xr

    path = Path(path)
    if path.is_dir() and path.suffix != ".zarr":
        path = (
            path / "results.nc"
            if (path / "results.nc").is_file() or not (path / "results.zarr").is_dir()
            else (path / "results.zarr")
        )
    if path.suffix == ".zarr" and path.is_dir():
        from loopsqueal.studies.zarr_results import open_zarr_results

        return StudyResult(open_zarr_results(path))
    if not path.is_file():
        raise InputError(f"results = {str(path)!r}: no such file")
    with xr.open_dataset(path, engine="scipy") as ds:
        return StudyResult(ds.load())
