// eikomesh — the two quality bounds OpenFOAM's checkMesh fails a valid mesh on: cell aspect ratio
// past 1000 and face skewness past 4 (primitiveMeshTools::cellClosedness, faceSkewness and
// boundaryFaceSkewness, with OpenFOAM's own face and cell centres: quality/CellGeometry.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>

namespace eiko {

struct FoamCriteria {
    static constexpr double kMaxAspect = 1000, kMaxSkewness = 4;
    std::size_t highAspectCells = 0; ///< cells past kMaxAspect
    std::size_t skewFaces = 0;       ///< faces past kMaxSkewness (each interior face once, boundary faces too)
    double maxAspect = 0, maxSkewness = 0;
    Vec3 maxAspectAt = Vec3::Zero(), maxSkewnessAt = Vec3::Zero(); ///< cell centre / face centre of the worst
    /// The most skewed face itself: its corners (maxSkewnessFaceSize of them) and whether it is a boundary
    /// face (a wall triangle under a prism whose top has slid sideways across a sliver, say).
    std::array<Vec3, 4> maxSkewnessFace{};
    int maxSkewnessFaceSize = 0;
    bool maxSkewnessOnBoundary = false;

    bool ok() const { return highAspectCells == 0 && skewFaces == 0; }
    nlohmann::json toJson() const;
    std::string text() const;
};

/// checkMesh's aspect ratio of every cell and skewness of every face of `mesh` (the cell across each
/// face from mesh/FaceNeighbours.h: about 40 B per cell while it runs; TBB parallel over cells).
/// Faces on no other cell are taken as checkMesh takes boundary faces.
FoamCriteria foamCriteria(const HybridMesh& mesh);

} // namespace eiko
