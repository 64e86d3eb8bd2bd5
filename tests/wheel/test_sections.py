"""Parametric wheel sections: validation of dimensions and geometry of the structured mesh."""

import numpy as np
import pytest

from loopsqueal.validation import InputError
from loopsqueal.wheel.fe.block_ring import BlockRingMaterial
from loopsqueal.wheel.fe.element import element_geometry, gauss_3x3
from loopsqueal.wheel.fe.material import IsotropicMaterial
from loopsqueal.wheel.sections import MonoblocSection, ResilientSection


def _area_and_volume(mesh):
    pts, wq = gauss_3x3()
    geom = element_geometry(mesh.element_coords(), pts)
    da = geom["det_j"] * wq
    return float(da.sum()), float((2 * np.pi * geom["r"] * da).sum())


def _monobloc_exact(s: MonoblocSection):
    """Area and volume of the section from its parts (rectangles and trapezoids, Pappus)."""
    r0, r_rim = s.nominal_radius_m, s.rim_inner_radius_m
    parts = []  # (area, centroid radius)
    parts.append((s.rim_width_m * s.rim_thickness_m, 0.5 * (r0 + r_rim)))
    b, t, h = s.flange_width_m, s.flange_tip_width_m, s.flange_height_m
    parts.append((0.5 * (b + t) * h, r0 + h * (b + 2 * t) / (3 * (b + t))))
    b, t, h = s.web_thickness_hub_m, s.web_thickness_rim_m, r_rim - s.hub_outer_radius_m
    parts.append((0.5 * (b + t) * h, s.hub_outer_radius_m + h * (b + 2 * t) / (3 * (b + t))))
    parts.append(
        (
            s.hub_width_m * (s.hub_outer_radius_m - s.bore_radius_m),
            0.5 * (s.hub_outer_radius_m + s.bore_radius_m),
        )
    )
    area = sum(a for a, _ in parts)
    volume = sum(2 * np.pi * rc * a for a, rc in parts)
    return area, volume


@pytest.mark.parametrize("bulge", [0.0, 0.01])
@pytest.mark.parametrize("size", [0.02, 0.008])
def test_monobloc_mesh_area_and_volume(size, bulge):
    s = MonoblocSection(element_size_m=size, web_bulge_m=bulge)
    area, volume = _area_and_volume(s.mesh())
    exact_area, exact_volume = _monobloc_exact(s)
    # a sideways bulge of the web mid-line shears it but keeps the axial thickness, so area and the
    # Pappus volume are unchanged; Q9 maps straight edges exactly -> agreement to round-off
    assert area == pytest.approx(exact_area, rel=1e-10)
    assert volume == pytest.approx(exact_volume, rel=1e-10)


def test_mesh_is_conforming_and_clamped_on_the_bore():
    s = MonoblocSection(element_size_m=0.015)
    mesh = s.mesh()
    edges = mesh.boundary_edges()
    # an interface with mismatched nodes would leave interior edges on the "boundary": the free-edge
    # length must equal the outline perimeter (straight web: a polygon written out here)
    z_back, z_field = -s.flange_back_to_nominal_m, -s.flange_back_to_nominal_m + s.rim_width_m
    r0, rr, rh, rb = s.nominal_radius_m, s.rim_inner_radius_m, s.hub_outer_radius_m, s.bore_radius_m
    h0, h1 = s.hub_offset_m - s.hub_width_m / 2, s.hub_offset_m + s.hub_width_m / 2
    wr = (s.web_offset_rim_m - s.web_thickness_rim_m / 2, s.web_offset_rim_m + s.web_thickness_rim_m / 2)
    wh = (s.web_offset_hub_m - s.web_thickness_hub_m / 2, s.web_offset_hub_m + s.web_thickness_hub_m / 2)
    outline = [
        (rb, h0),
        (rb, h1),
        (rh, h1),
        (rh, wh[1]),
        (rr, wr[1]),
        (rr, z_field),
        (r0, z_field),
        (r0, z_back + s.flange_width_m),
        (r0 + s.flange_height_m, z_back + s.flange_tip_width_m),
        (r0 + s.flange_height_m, z_back),
        (rr, z_back),
        (rr, wr[0]),
        (rh, wh[0]),
        (rh, h0),
    ]
    poly = np.array(outline + outline[:1])
    perimeter = np.sum(np.linalg.norm(np.diff(poly, axis=0), axis=1))
    nodes = mesh.nodes
    length = np.sum(np.linalg.norm(nodes[edges[:, 2]] - nodes[edges[:, 0]], axis=1))
    assert length == pytest.approx(perimeter, rel=1e-12)  # straight edges, exact
    bore = nodes[mesh.clamped_nodes]
    assert np.allclose(bore[:, 0], rb, atol=1e-12)
    assert mesh.clamped_nodes.size == np.count_nonzero(np.isclose(nodes[:, 0], rb, atol=1e-12))


def test_resilient_mesh_regions_and_area():
    s = ResilientSection(element_size_m=0.01)
    mesh = s.mesh()
    area, _ = _area_and_volume(mesh)
    r_foot, r_rub, r_tyre = s._radii()
    exact = (
        s.tyre_width_m * s.tyre_thickness_m
        + 0.5 * (s.flange_width_m + s.flange_tip_width_m) * s.flange_height_m
        + s.rubber_width_m * (s.rubber_thickness_m + s.foot_thickness_m)
        + s.web_thickness_m * (r_foot - s.hub_outer_radius_m)
        + s.hub_width_m * (s.hub_outer_radius_m - s.bore_radius_m)
    )
    assert area == pytest.approx(exact, rel=1e-10)  # straight-edged parts, exact quadrature
    assert set(mesh.region_names) == {"foot", "rubber", "tyre", "flange", "web", "hub"}
    assert mesh.materials["rubber"].poisson_ratio == pytest.approx(0.475)  # thesis section 3.1.5


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"web_thickness_rim_m": -0.01}, "web_thickness_rim_m"),
        ({"rim_thickness_m": 0.0}, "rim_thickness_m"),
        ({"flange_height_m": float("nan")}, "flange_height_m"),
        ({"bore_radius_m": 0.15}, "bore_radius_m"),  # bore outside the hub: overlapping regions
        ({"rim_thickness_m": 0.33}, "hub_outer_radius_m"),  # rim reaches into the hub
        ({"web_offset_rim_m": 0.07}, "web at the rim"),  # web beyond the field side
        ({"hub_width_m": 0.01}, "web at the hub"),
        ({"flange_tip_width_m": 0.05}, "flange_tip_width_m"),
        ({"flange_back_to_nominal_m": 0.2}, "flange_back_to_nominal_m"),
        ({"flange_width_m": 0.08}, "flange_width_m"),
    ],
)
def test_bad_monobloc_parameters_are_refused(kwargs, field):
    with pytest.raises(InputError, match=field):
        MonoblocSection(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"rubber_thickness_m": -0.002}, "rubber_thickness_m"),
        ({"rubber_width_m": 0.2}, "rubber ring"),
        ({"web_thickness_m": 0.09}, "web"),
        ({"foot_thickness_m": 0.2}, "hub_outer_radius_m"),
    ],
)
def test_bad_resilient_parameters_are_refused(kwargs, field):
    with pytest.raises(InputError, match=field):
        ResilientSection(**kwargs)


def test_incompressible_rubber_is_refused():
    with pytest.raises(InputError, match="poisson_ratio"):
        ResilientSection(rubber=IsotropicMaterial(36e6, 0.5, 1000.0, "rubber"))


def test_resilient_section_takes_the_smeared_block_ring():
    # the effective medium of separate blocks (thesis 3.1.1: half-filled gap) meshes as the rubber
    # region; its elements carry a D matrix instead of the mixed element's G and kappa
    blocks = BlockRingMaterial(40e6, 0.5, 1957.0, 0.5)
    mesh = ResilientSection(element_size_m=0.03, rubber=blocks).mesh()
    rubber = mesh.region_of("rubber")
    g, kappa, rho = mesh.material_arrays()
    d = mesh.constitutive_arrays()
    assert np.all(g[rubber] == 0.0) and np.all(kappa[rubber] == 0.0)
    np.testing.assert_array_equal(d[rubber[0]], blocks.constitutive_matrix())
    assert np.all(d[mesh.region_of("tyre")] == 0.0)  # steel stays on the mixed element
    assert np.all(rho[rubber] == blocks.density_kg_m3)


def test_rubber_of_the_wrong_type_is_refused():
    with pytest.raises(InputError, match="rubber"):
        ResilientSection(rubber="rubber")
