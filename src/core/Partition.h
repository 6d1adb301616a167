// eikomesh — splitting a tetrahedral mesh into subdomains with well-shaped interfaces.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Issue #7: TetGen's quality refinement costs more per point as the mesh grows, so a large core is
// refined in pieces. The pieces are groups of tets of one unrefined tetrahedralization of the whole
// core, so neighbouring pieces share their interface triangles exactly; each piece is then refined
// with those triangles kept (-Y), like the layer tops. The interfaces are as good as their faces,
// which this split chooses: recursive coordinate bisection (Berger & Bokhari, IEEE Trans. Comput.
// 36(5), 1987) of the tet centroids, then tets moved across the interface until its faces are not
// much worse than the lattice's.
#pragma once

#include "surface/Surface.h"

#include <array>
#include <cstdint>
#include <vector>

namespace eiko {

struct PartitionReport {
    int parts = 0;
    std::size_t interfaceFaces = 0;
    std::size_t badBefore = 0, badAfter = 0; ///< interface faces past maxRadiusEdge, before/after the moves
    std::size_t moved = 0;                   ///< tets moved to the other side of a bad interface face
};

/// Radius–edge ratio of a triangle: circumradius over shortest edge (1/√3 equilateral, ∞ flat).
double triangleRadiusEdge(const Vec3& a, const Vec3& b, const Vec3& c);

/// Assigns each tet (corner ids into `points`) to one of `parts` groups (0..parts-1) of about equal
/// size: recursive bisection of the centroids at the median along the longest side of each group's
/// box. `neighbours[t][j]` is the tet across the face opposite corner j (−1: none). Then, for up to
/// `passes` sweeps, a tet on the far side of an interface face whose radius–edge ratio exceeds
/// `maxRadiusEdge` joins the near side (each tet moves at most twice), which removes that face from
/// the interface. Returns the group of every tet.
std::vector<std::int32_t> partitionTets(const std::vector<Vec3>& points,
                                        const std::vector<std::array<std::int32_t, 4>>& tets,
                                        const std::vector<std::array<std::int32_t, 4>>& neighbours, int parts,
                                        double maxRadiusEdge = 2.0, int passes = 6, PartitionReport* report = nullptr);

} // namespace eiko
