// eikomesh — proximity refinement: the triangles on either side of a thin gap of the fluid made no larger
// than a few times the gap.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Why: TetGen keeps the boundary triangles (-Y) and adds no point on them, so the tetrahedra spanning a gap g
// between two facing triangles of size L are about L / g flat (two cubes 1 across and 0.001 apart, 12
// triangles each: aspect ratio 1000, checkMesh fails it), and so are the prisms the layers squeeze into the gap.
// The facing pairs come from the AABB tree of surface/SelfIntersection.h (facing normals, closer than a
// clearance per face); only pairs facing each other through the fluid count (a thin plate's two sides face
// each other through the solid). The splitting is surface/Refine.h's red-green midpoint refinement: the
// geometry stays exactly the input's. This is the "proximity" size source of CFD surface meshers (e.g.
// ANSYS Meshing's proximity size function, Pointwise's proximity refinement), applied to a given surface.
#pragma once

#include "surface/Surface.h"

#include <cstddef>
#include <limits>

namespace eiko {

/// Do faces f and g face each other through the fluid, each on the fluid side of the other? `fluidSign` +1:
/// the fluid is where the normals point (outside flow), -1: behind them. A thin plate's two sides face each
/// other through the solid.
bool facingThroughFluid(const Surface& surface, std::size_t f, std::size_t g, double fluidSign);

struct ThinGapRefinement {
    std::size_t rounds = 0, edgesSplit = 0;
    std::size_t facesBefore = 0, facesAfter = 0;
    std::size_t pairs = 0; ///< facing face pairs found in the first round
    double narrowest = std::numeric_limits<double>::infinity(); ///< the narrowest gap found
    bool budgetHit = false; ///< stopped because the next round would pass maxFaces
};

/// Splits, round after round, the edges longer than `ratio` × g of every triangle that faces another one across
/// a gap g of the fluid narrower than its longest edge / `ratio` (fluidOutside: the fluid is on the side the
/// face normals point to, as for external flow; otherwise behind them), until none is left, `maxRounds` have
/// run (each halves the edges) or the next round would take the surface past `maxFaces` faces. No edge is split
/// below `minLength`, nor for a gap the rounds left cannot bring within `limitRatio` (at least `ratio`) × g (a
/// contact, not a gap). Quads are left as they are. Returns what was done; the surface is changed in place (new
/// points appended).
ThinGapRefinement refineAcrossThinGaps(Surface& surface, bool fluidOutside, double ratio, double maxFaces,
                                       double minLength = 0, int maxRounds = 6, double limitRatio = 0);

} // namespace eiko
