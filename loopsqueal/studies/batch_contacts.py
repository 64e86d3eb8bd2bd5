"""The contacts of many drawn cases at once: one Hertz call per set of elastic constants and one
linearisation call per friction law.

A Monte-Carlo worker holds cases that differ in their loads, creepages, radii and in the falling-law
parameters ``lambda`` and ``kappa`` (thesis Tables 6.1, 7.1, 7.3 draw ``kappa`` per case). The contact
layer's :func:`~loopsqueal.contact.linearise_contacts` is batched over states but takes one creep-force
model. Every friction law of the registry (:mod:`loopsqueal.contact.registry`) runs here: the contacts
of one law whose parameters agree -- all but the law's ``per_state`` ones, which its batched
constructor takes per contact (``lambda`` and ``kappa`` of the falling laws, through
:class:`~loopsqueal.contact.friction.PerStateFallingFriction`) -- and whose elastic constants agree go
through one linearisation call.

:func:`build_contacts` turns the ``[[contact]]`` tables of deterministic cases (issue-5 format, as
drawn by :class:`~loopsqueal.studies.uncertain.UncertainCase`) into
:class:`~loopsqueal.loop.LoopContact` objects exactly as :func:`loopsqueal.loop.load_case` does: the
friction tables are read by the same :func:`~loopsqueal.contact.registry.read_friction_table`
(``tests/studies/test_batch_contacts.py`` checks both give the same loop, for every registered law).
"""

from __future__ import annotations

import numpy as np

from loopsqueal.contact import hertz_contact, linearise_contacts
from loopsqueal.contact.friction import PerStateFallingFriction
from loopsqueal.contact.registry import PrescribedFriction, read_friction_table
from loopsqueal.loop import LoopContact, PrescribedLinearisation

# PerStateFallingFriction moved to the contact layer (the registry's batched falling laws build it);
# it is re-exported here for older callers.
__all__ = ["PerStateFallingFriction", "build_contacts"]

_RADII = ("wheel_rolling_radius_mm", "wheel_transverse_radius_mm", "rail_transverse_radius_mm")


def build_contacts(cases: list, v0_m_s) -> list:
    """Return the :class:`LoopContact` tuples of many deterministic cases.

    Parameters
    ----------
    cases : list of dict
        Deterministic cases (issue-5 TOML tables, already validated), each with ``contact`` a list of
        contact tables.
    v0_m_s : array_like, shape (len(cases),)
        Rolling speed of each case [m/s].

    Returns
    -------
    list of tuple of LoopContact
        One tuple per case, in the order of its contact tables.
    """
    flat = [(i, k, c) for i, case in enumerate(cases) for k, c in enumerate(case["contact"])]
    v0 = np.asarray(v0_m_s, dtype=float)
    if not flat:
        return [() for _ in cases]
    n0 = np.array([c["n0_kn"] * 1e3 for _, _, c in flat])
    angle = np.array([np.deg2rad(c["angle_deg"]) for _, _, c in flat])
    stiffness = np.empty(len(flat))
    lins: list = [None] * len(flat)
    groups: dict = {}
    hertz_groups: dict = {}  # contacts of the same elastic constants: one Hertz call
    for j, (_, k, c) in enumerate(flat):
        if "contact_stiffness_n_per_m" in c:
            stiffness[j] = c["contact_stiffness_n_per_m"]
        else:
            hertz_groups.setdefault((c.get("young_pa"), c.get("poisson")), []).append(j)
        fr = read_friction_table(f"contact[{k}].friction", c["friction"])
        if isinstance(fr, PrescribedFriction):
            lins[j] = PrescribedLinearisation(fr.dmu_dgamma, fr.k2c)
        else:
            key = (fr.name, fr.law.group_key(fr.parameters), c.get("young_pa"), c.get("poisson"))
            groups.setdefault(key, []).append((j, fr))
    for (young, poisson), rows in hertz_groups.items():
        elastic = {e: v for e, v in (("young_pa", young), ("poisson", poisson)) if v is not None}
        hz = hertz_contact(
            n0[rows],
            *(np.array([flat[j][2][r] * 1e-3 for j in rows]) for r in _RADII),
            contact_angle_rad=angle[rows],
            **elastic,
        )
        stiffness[rows] = hz.stiffness_n_per_m
    for (_, _, young, poisson), members in groups.items():
        rows = [j for j, _ in members]
        tables = [fr for _, fr in members]
        cs = [flat[j][2] for j in rows]
        radii = {r.replace("_mm", "_m"): np.array([c[r] * 1e-3 for c in cs]) for r in _RADII}
        elastic = {e: v for e, v in (("young_pa", young), ("poisson", poisson)) if v is not None}
        batch = linearise_contacts(
            tables[0].law.batch_model([fr.parameters for fr in tables]),
            np.array([fr.creepage for fr in tables]),
            n0[rows],
            v0[[flat[j][0] for j in rows]],
            **radii,
            **elastic,
        )
        for pos, j in enumerate(rows):
            lins[j] = batch[pos]
    out: list = [[] for _ in cases]
    for j, (i, k, c) in enumerate(flat):
        out[i].append(
            LoopContact(
                np.asarray(c["wheel_pos_mm"], dtype=float) * 1e-3,
                np.asarray(c["rail_pos_mm"], dtype=float) * 1e-3,
                angle[j],
                n0[j],
                stiffness[j],
                lins[j],
                name=c.get("name", f"contact{k + 1}"),
                rail_id=c.get("rail_id", "rail"),  # separate rails: zero cross mobility (thesis eq. 7.9)
            )
        )
    return [tuple(x) for x in out]
