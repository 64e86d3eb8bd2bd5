"""Axisymmetric harmonic finite elements of railway wheels (issue 4).

The wheel cross-section in the (r, z) plane is meshed with nine-node quadratic elements (mixed Q9/3,
locking-free for rubber; orthotropic regions and the smeared ring of separate rubber blocks use
their constitutive matrix); displacements are expanded in circumferential harmonics n = 0...N, and the
eigenproblem of each n is solved with shift-invert Lanczos (:func:`solve_harmonic`).
"""

from loopsqueal.wheel.fe.block_ring import BlockRingMaterial
from loopsqueal.wheel.fe.datasets import build_dataset, dataset_names, load_dataset, load_parameters
from loopsqueal.wheel.fe.harmonic import HarmonicModes, assemble, solve_harmonic
from loopsqueal.wheel.fe.material import SIRIO_RUBBER, STEEL, IsotropicMaterial
from loopsqueal.wheel.fe.mesh import (
    MATERIAL_TYPES,
    Patch,
    SectionMesh,
    mesh_patches,
    quad_patch,
    rectangle_mesh,
)
from loopsqueal.wheel.fe.model import FEMode, FEWheel, solve_wheel
from loopsqueal.wheel.fe.orthotropic import OrthotropicMaterial
from loopsqueal.wheel.fe.points import field_at, locate, six_dof_shapes
from loopsqueal.wheel.fe.updating import MeasuredMode, UpdateResult, match_modes, update_section

__all__ = [
    "MeasuredMode",
    "UpdateResult",
    "build_dataset",
    "dataset_names",
    "load_dataset",
    "load_parameters",
    "match_modes",
    "update_section",
    "FEMode",
    "FEWheel",
    "solve_wheel",
    "field_at",
    "locate",
    "six_dof_shapes",
    "HarmonicModes",
    "IsotropicMaterial",
    "OrthotropicMaterial",
    "BlockRingMaterial",
    "MATERIAL_TYPES",
    "Patch",
    "SIRIO_RUBBER",
    "STEEL",
    "SectionMesh",
    "assemble",
    "mesh_patches",
    "quad_patch",
    "rectangle_mesh",
    "solve_harmonic",
]
