// eikomesh — building the sparse narrow band: exact thin band, Euclidean leaf activation, pruning
// (internal to src/field; includes OpenVDB).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Everything here works in voxel units: the surface is mapped to index space (x / h) before
// rasterising, so a model in millimetres or metres, or scaled by 10³, gives the same numbers.
#pragma once

#include "field/DistanceField.h"

#include <openvdb/openvdb.h>

#include <vector>

namespace eiko::field {

using FloatTree = openvdb::FloatTree;
using FloatLeaf = FloatTree::LeafNodeType;
using LeafMask = FloatLeaf::NodeMaskType;

/// Initialises OpenVDB once (grid type registry for file I/O); thread-safe.
void initOpenVdb();

/// The world point of index (0, 0, 0) for a surface: a lattice point (voxel × integers) next to the
/// centre of its bounding box. meshToVolume takes its points in float index coordinates, whose
/// resolution at 10⁸ voxels from the origin is 8 voxels: a model far from the world origin (a part
/// in plant coordinates) keeps the precision of one at the origin, on the very same lattice.
Vec3 latticeOrigin(const Surface& surface, double voxel);

/// Exact signed distance in a thin band: openvdb::tools::meshToVolume on the surface mapped to
/// index space ((points − origin) / voxel), quads passed as quads. Values in voxels (φ/h), negative
/// inside; active voxels have −interiorWidth ≤ φ ≤ exteriorWidth, inactive values carry the
/// flood-filled sign. The grid's transform is the identity (index = (world − origin) / voxel).
/// Throws std::invalid_argument if the surface is empty or the grid would overflow int coordinates.
openvdb::FloatGrid::Ptr initialBand(const Surface& surface, double voxel, float exteriorWidth,
                                    float interiorWidth, const Vec3& origin = Vec3::Zero());

/// Exterior and interior widths (voxels) of the exact initial band for these options:
/// options.exactBand on the solved side(s) (at least 3), 3 on the other.
void exactBandWidths(const FieldOptions& options, float& exterior, float& interior);

/// The unknowns of the sweep after extendBand.
struct BandLayout {
    std::vector<FloatLeaf*> leaves;  ///< leaves with at least one unknown
    std::vector<LeafMask> update;    ///< per leaf: voxels to solve (not in the thin band, on the side)
    std::size_t leavesAdded = 0;     ///< leaves allocated beyond the thin band
};

/// Extend: allocates every leaf whose box lies within `cut` voxels (Euclidean) of the surface on
/// the requested side(s). The surface is bounded by the voxels with |φ| < 0.9 of the thin band (any
/// surface point is within √3/2 of a voxel centre), so a leaf is kept when its box is within
/// cut + √3/2 of the box of those voxels in some band leaf; a dense bit per leaf over the leaf
/// bounding box marks candidates (1 bit per 512 voxels). Unknown voxels get ±kFarValue with the
/// sign of the flood-filled thin band; the thin band's active voxels are frozen.
BandLayout extendBand(openvdb::FloatGrid& grid, float cut, Side side);

/// After the solve: keeps active the thin band and the solved voxels with |φ| ≤ cut on the
/// requested side(s), clamps every inactive value to ±cut, sets the background to cut and prunes
/// leaves left without active voxels into tiles of the right sign.
void pruneBand(openvdb::FloatGrid& grid, float cut, Side side);

/// Rough count of active voxels for a band of `band` world units at `voxel`: area·(band/h + 6)/h² per
/// side while the band is thin; a band deeper than the body, by the volume it can hold (outside: a sphere of
/// the same area, or the bounding box, grown by it; inside: the enclosed volume). Used to refuse absurd
/// requests before any work.
double estimateBandVoxels(const Surface& surface, double voxel, double band, Side side);

} // namespace eiko::field
