// eikomesh — local surface refinement by edge midpoints (red-green splitting of triangles).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Red-green refinement (R. E. Bank, A. H. Sherman, A. Weiser, "Refinement algorithms and data
// structures for regular local mesh refinement", Scientific Computing, IMACS 1983): a triangle with all
// three edges split becomes four similar ones (red); one or two split edges close it with two or three
// (green). Midpoints lie on the piecewise-linear surface, so the geometry, the enclosed volume and every
// crease are exactly those of the input; only the triangulation gets finer where asked.
// Used where the layers thin out along long edges (a wall triangle larger than the layers are thick,
// one of whose corners a thin gap or a layer end holds down, tilts its whole layer top: split, the thin
// spot stays near the corner).
#pragma once

#include "surface/Surface.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace eiko {

/// Splits each listed edge (a pair of point ids joined by a triangle edge) of `surface` at its midpoint,
/// and every triangle on such edges red or green as above, orientation and patch kept. A triangle with two
/// split edges takes the shorter diagonal of the quadrilateral that is left. Edges on quads, and pairs
/// that are no edge, are ignored. New points are appended (old point ids stay valid). Returns the number
/// of edges split.
std::size_t splitEdgesAtMidpoints(Surface& surface, const std::vector<std::pair<std::int32_t, std::int32_t>>& edges);

struct LongEdgeSplit {
    std::size_t split = 0;     ///< edges split, all rounds
    double longest = 0;        ///< the longest selected edge before
    double projectedFaces = 0; ///< the face count splitting to maxLength would reach (estimated up front)
    bool refused = false;      ///< that estimate exceeded maxFaces: nothing was split
};

/// Splits (splitEdgesAtMidpoints), round after round, every edge longer than `maxLength` of the triangles whose
/// patch is flagged in `patchSelected` (facePatch indexes it; every triangle when it is empty) until none is
/// left. Refuses up front when about (length / maxLength)^2 faces per long edge would take the surface past
/// `maxFaces`, and stops after the round that passes it.
LongEdgeSplit splitEdgesLongerThan(Surface& surface, double maxLength, const std::vector<char>& patchSelected,
                                   double maxFaces);

} // namespace eiko
