// SPDX-License-Identifier: AGPL-3.0-or-later
#include "mesh/HybridMesh.h"

#include <algorithm>

namespace eiko {

const char* cellTypeName(CellType t)
{
    switch (t) {
    case CellType::Tet: return "tetrahedron";
    case CellType::Pyramid: return "pyramid";
    case CellType::Wedge: return "prism";
    case CellType::Hex: return "hexahedron";
    }
    return "unknown";
}

std::size_t HybridMesh::count(CellType t) const
{
    return static_cast<std::size_t>(std::count(cellType.begin(), cellType.end(), t));
}

} // namespace eiko
