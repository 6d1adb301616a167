// eikomesh — the quality bounds OpenFOAM's checkMesh fails a mesh with positive corner Jacobians on: cell
// aspect ratio past 1000, face skewness past 4 (primitiveMeshTools::cellClosedness, faceSkewness and
// boundaryFaceSkewness) and inverted face pyramids (primitiveMesh::checkFacePyramids: the pyramid from a
// cell's centre to one of its faces has a negative volume — a sliver prism whose centre falls outside it),
// with OpenFOAM's own face and cell centres: quality/CellGeometry.h. Also counted: -allGeometry's face tets.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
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

    /// Cell faces whose pyramid from the cell's centre is inverted (volume below -1e-15, checkMesh's bound),
    /// each interior face counted once per cell it fails for; the worst (by volume over area^1.5): its
    /// cell, that cell's face (cellFaces order) and the face centre.
    std::size_t wrongPyramids = 0;
    std::int64_t wrongPyramidCell = -1;
    int wrongPyramidFace = -1;
    Vec3 wrongPyramidAt = Vec3::Zero();

    /// Faces failing checkMesh -allGeometry's face tets (quality/CellGeometry.h, foamFaceTetsOk; each face once) and
    /// the first one's centre. Not in ok(): plain checkMesh does not run it, the finite-volume solvers do not need it.
    std::size_t faceTets = 0;
    Vec3 faceTetsAt = Vec3::Zero();

    bool ok() const { return highAspectCells == 0 && skewFaces == 0 && wrongPyramids == 0; }
    nlohmann::json toJson() const;
    std::string text() const;
};

/// checkMesh's aspect ratio of every cell, skewness of every face and face pyramids of `mesh` (the cell across each
/// face from mesh/FaceNeighbours.h: about 40 B per cell while it runs; TBB parallel over cells).
/// Faces on no other cell are taken as checkMesh takes boundary faces.
FoamCriteria foamCriteria(const HybridMesh& mesh);

} // namespace eiko
