"""The set-up cache: a hit gives the set-up (and the simulation) of a fresh set-up; a changed input misses.

Reference: :func:`loopsqueal.timedomain.setup_from_case` run afresh on the same case (``use_cache=False``).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from loopsqueal.loop import load_case, parse_case
from loopsqueal.timedomain import setup_cache, simulate
from loopsqueal.timedomain.setup_cache import CACHE_ENV, cache_dir, cached_setup_from_case, setup_key

DATA = Path(__file__).resolve().parent / "data"
CASE = DATA / "one-contact-track.toml"  # two-mode wheel on UIC60, one FASTSIM contact: a quick set-up


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache" / "timedomain"


def _raw():
    return tomllib.loads(CASE.read_text(encoding="utf-8"))


def _run(setup):
    return simulate(setup, duration_s=0.01, stability_poles=False).sliding_velocity_m_s


# the synthetic two-mode wheel has no FE faces: its SPL falls back with a RadiationWarning (checked in
# test_wheel_sound.py); here only the set-up matters
@pytest.mark.filterwarnings("ignore::loopsqueal.timedomain.wheel_sound.RadiationWarning")
def test_a_hit_gives_the_fresh_set_up_and_the_same_simulation(cache):
    case = load_case(CASE)
    fresh, hit0 = cached_setup_from_case(case, _raw(), use_cache=False)
    first, hit1 = cached_setup_from_case(case, _raw())
    second, hit2 = cached_setup_from_case(load_case(CASE), _raw())
    assert (hit0, hit1, hit2) == (False, False, True)
    assert len(list(cache.glob("*.pkl"))) == 1 and not list(cache.glob(".*tmp*"))  # no temporary left
    f = np.array([500.0, 1327.0])
    np.testing.assert_array_equal(second.rail_model.evaluate(f), fresh.rail_model.evaluate(f))
    np.testing.assert_array_equal(_run(second), _run(fresh))  # bit for bit: the same set-up


@pytest.mark.parametrize(
    "path, value",
    [
        (("contact", 0, "n0_kn"), 26.0),
        (("loop", "v0_m_s"), 5.5),
        (("contact", 0, "friction", "falling_ratio"), 0.7),
    ],
)
def test_a_changed_input_is_a_miss(cache, path, value):
    cached_setup_from_case(load_case(CASE), _raw())
    raw = _raw()
    node = raw
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    changed = parse_case(raw, CASE)
    assert setup_key(changed, raw) != setup_key(load_case(CASE), _raw())
    _, hit = cached_setup_from_case(changed, raw)
    assert not hit and len(list(cache.glob("*.pkl"))) == 2


def test_changed_options_and_wheel_data_change_the_key(tmp_path):
    case = load_case(CASE)
    key = setup_key(case, _raw())
    assert setup_key(case, _raw(), surface_nodes=17) != key
    assert setup_key(case, _raw(), fit_band_hz=(200.0, 7000.0)) != key
    # the same case file beside an edited modal file (one natural frequency 1 Hz higher)
    import json

    wheel = json.loads((DATA / "two-mode-wheel.json").read_text(encoding="utf-8"))
    text = json.dumps(wheel)
    (tmp_path / "two-mode-wheel.json").write_text(text, encoding="utf-8")
    (tmp_path / "case.toml").write_text(CASE.read_text(encoding="utf-8"), encoding="utf-8")
    same = load_case(tmp_path / "case.toml")
    assert setup_key(same, _raw()) == key  # same content elsewhere: same key
    wheel["freq_hz"][0] += 1.0
    (tmp_path / "two-mode-wheel.json").write_text(json.dumps(wheel), encoding="utf-8")
    assert setup_key(load_case(tmp_path / "case.toml"), _raw()) != key


def test_a_damaged_entry_is_recomputed(cache):
    case = load_case(CASE)
    cached_setup_from_case(case, _raw())
    (entry,) = cache.glob("*.pkl")
    entry.write_bytes(entry.read_bytes()[:100])  # truncated, as by a full disk
    setup, hit = cached_setup_from_case(case, _raw())
    assert not hit and setup.rail_model is not None
    assert cached_setup_from_case(case, _raw())[1]  # rewritten whole


def test_cache_directory_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "a"))
    assert cache_dir() == tmp_path / "a" / "timedomain"
    monkeypatch.delenv(CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "loopsqueal" / "timedomain"
    assert setup_cache.CACHE_ENV == "LOOPSQUEAL_CACHE_DIR"


def test_writing_an_entry_keeps_the_most_recently_used_ones(cache, monkeypatch):
    # Reference: the modification times set here. Three stale entries and the limit at two: the write
    # of a fourth keeps it and the most recently used (hit) old one, and removes the others.
    import os

    cache.mkdir(parents=True)
    for k, name in enumerate(("old", "older", "used")):
        (cache / f"{name}.pkl").write_bytes(b"x")
        os.utime(cache / f"{name}.pkl", (1000.0 + k, 1000.0 + k))
    os.utime(cache / "used.pkl", (5000.0, 5000.0))
    monkeypatch.setattr(setup_cache, "MAX_ENTRIES", 2)
    cached_setup_from_case(load_case(CASE), _raw())
    names = sorted(p.stem for p in cache.glob("*.pkl"))
    assert len(names) == 2 and "used" in names and "old" not in names and "older" not in names
