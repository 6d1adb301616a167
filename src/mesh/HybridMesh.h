// eikomesh — HybridMesh: the volume mesh every writer, check and quality report reads.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <cstdint>
#include <string>
#include <vector>

namespace eiko {

/// Cell kinds by node count, VTK/Gmsh node order. Orientation convention (all cell kinds): the
/// base face's right-hand normal points INTO the cell —
///   Tet   (4): det(p1-p0, p2-p0, p3-p0) > 0
///   Pyramid(5): base quad 0-1-2-3, apex 4
///   Wedge (6): base triangle 0-1-2, top 3-4-5 (3 above 0, 4 above 1, 5 above 2)
///   Hex   (8): base quad 0-1-2-3, top 4-5-6-7 (4 above 0, ...)
enum class CellType : std::uint8_t { Tet = 4, Pyramid = 5, Wedge = 6, Hex = 8 };

inline int cellNodeCount(CellType t) { return static_cast<int>(t); }
const char* cellTypeName(CellType t);

/// Region tag of a cell: 1..N for the prism layer (1 = on the wall), 0 for the tetrahedral core.
using Region = std::int16_t;
constexpr Region kCoreRegion = 0;

struct HybridMesh {
    std::vector<Vec3> points;

    // Cells, flat: nodes of cell c are cellNodes[cellOffset[c] .. cellOffset[c+1]).
    std::vector<CellType> cellType;
    std::vector<std::int64_t> cellOffset{0};
    std::vector<std::int32_t> cellNodes;
    std::vector<Region> cellRegion;
    std::vector<std::int32_t> cellPatch; ///< patch of the wall face a prism grows from; -1 for core

    // Boundary faces (3 or 4 nodes, faceNodes[f][3] == -1 for triangles), right-hand normal
    // pointing OUT of the domain, each with a patch index into patchNames.
    std::vector<Surface::Face> boundaryFaces;
    std::vector<std::int32_t> boundaryPatch;
    std::vector<std::string> patchNames;

    std::size_t numCells() const { return cellType.size(); }
    std::size_t numPoints() const { return points.size(); }

    void addCell(CellType t, const std::int32_t* nodes, Region region, std::int32_t patch = -1)
    {
        cellType.push_back(t);
        cellNodes.insert(cellNodes.end(), nodes, nodes + cellNodeCount(t));
        cellOffset.push_back(static_cast<std::int64_t>(cellNodes.size()));
        cellRegion.push_back(region);
        cellPatch.push_back(patch);
    }
    const std::int32_t* cell(std::size_t c) const { return cellNodes.data() + cellOffset[c]; }
    std::size_t count(CellType t) const;
};

} // namespace eiko
