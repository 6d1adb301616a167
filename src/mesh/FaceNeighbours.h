// eikomesh — which cells hold a face, from a node → cells index (no table of all cell faces).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <cstdint>
#include <vector>

namespace eiko {

/// Node → cells index of a mesh (CSR, cells ascending): 4 B per cell node + 8 B per point, against
/// ~100 B per cell for a sorted table of all cell faces (issue #7: 100 M cells). A face is looked up by
/// scanning the cells around its least-shared node.
class NodeCells {
public:
    /// Over the cells with use[c] != 0 (all cells when `use` is null). Node ids must be in range for them.
    explicit NodeCells(const HybridMesh& mesh, const std::vector<std::uint8_t>* use = nullptr);

    /// The cells other than `except` that have the face v[0..n) (n = 3 or 4, as a node set; a triangle's
    /// nodes on a quad face are not that face), ascending: the first `max` of them in cells[] with their
    /// local face (mesh/MeshCheck.h cellFaces()) in faces[]. Returns how many there are in all.
    int cellsWithFace(const std::int32_t* v, int n, std::int64_t except, std::int32_t* cells, std::uint8_t* faces,
                      int max) const;

private:
    const HybridMesh& mesh_;
    std::vector<std::int64_t> start_;
    std::vector<std::int32_t> cells_;
};

/// For every cell c and local face f (cellFaces(), HybridMesh order), the other cell with exactly that
/// face, at index mesh.cellOffset[c] + f (a cell has no more faces than nodes), or -1 when the face is on
/// no other cell. A face found on two or more other cells sets `shared3` to the cell of one such face
/// (else -1) and is left -1. About 40 B per cell in a tet/prism mesh (the result and a NodeCells); parallel
/// over cells (TBB).
std::vector<std::int32_t> faceNeighbours(const HybridMesh& mesh, std::int64_t* shared3 = nullptr);

} // namespace eiko
