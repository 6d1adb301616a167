// eikomesh — the cell across each cell face, from a node → cells index (no table of all faces).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <cstdint>
#include <vector>

namespace eiko {

/// For every cell c and local face f (mesh/MeshCheck.h cellFaces(), HybridMesh order), the other cell
/// with exactly that face, at index mesh.cellOffset[c] + f (a cell has no more faces than nodes), or -1
/// when the face is on no other cell. A face found on two or more other cells sets `shared3` to the
/// cell of one such face (else -1) and is left -1.
///
/// Memory: the result (4 B per cell node) and a node → cells index (4 B per cell node + 8 B per point):
/// about 40 B per cell in a tet/prism mesh, against ~100 B per cell for a sorted table of all cell faces
/// (issue #7: the OpenFOAM writer at 100 M cells). Each face is found by scanning the cells around its
/// least-shared node; parallel over cells (TBB).
std::vector<std::int32_t> faceNeighbours(const HybridMesh& mesh, std::int64_t* shared3 = nullptr);

} // namespace eiko
