// eikomesh — self-intersecting face pairs of a surface: an AABB tree over the triangles and exact
// triangle-triangle tests built from orient3d/orient2d only, so faces that merely share a vertex or
// an edge (mesh neighbours) are never reported.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace eiko {

struct SelfIntersections {
    /// Face pairs (f < g) whose closed faces intersect other than in their shared vertices/edge,
    /// sorted. Quads are tested as their two triangles (0,1,2) and (0,2,3).
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    /// With clearances: face pairs (f < g, sorted) that do not intersect and share no point, face each other
    /// (triangle normals more than 120° apart) and are closer than max(clearance[f], clearance[g]).
    std::vector<std::pair<std::int32_t, std::int32_t>> near;
};

/// Finds all intersecting face pairs, and with `clearance` (one distance per face) the facing pairs closer
/// than it (two walls' layer tops about to meet across a thin gap: the core between them would be needles). Faces flagged in `skip` (e.g. degenerate ones, which are
/// reported separately) are ignored; `skip` may be empty. With `moved` (one flag per face, optional) only
/// pairs with at least one flagged face are tested: for a surface checked before whose other faces have
/// not moved since (the layer stage re-checking its mid-layer surfaces after thinning a few nodes). Runs
/// the pair tests in parallel (TBB).
SelfIntersections findSelfIntersections(const Surface& surface, const std::vector<char>& skip = {},
                                        const std::vector<double>& clearance = {},
                                        const std::vector<char>& moved = {});

/// Exact test: do closed triangles (a,b,c) and (d,e,f) of point indices into `p` intersect other
/// than in the vertices they share by index? Both triangles must be non-degenerate.
bool trianglesIntersect(const std::vector<Vec3>& p, const std::array<std::int32_t, 3>& t,
                        const std::array<std::int32_t, 3>& u);
/// The same with the corners given directly (tp[i] is the point of id t[i]): for points kept elsewhere.
bool trianglesIntersect(const std::array<const Vec3*, 3>& tp, const std::array<const Vec3*, 3>& up,
                        const std::array<std::int32_t, 3>& t, const std::array<std::int32_t, 3>& u);

} // namespace eiko
