// eikomesh — which cells hold a face (see FaceNeighbours.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "mesh/FaceNeighbours.h"

#include "mesh/MeshCheck.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

namespace eiko {

NodeCells::NodeCells(const HybridMesh& mesh, const std::vector<std::uint8_t>* use) : mesh_(mesh)
{
    const std::size_t nc = mesh.numCells(), np = mesh.numPoints();
    auto used = [&](std::size_t c) { return !use || (*use)[c]; };
    start_.assign(np + 1, 0);
    for (std::size_t c = 0; c < nc; ++c)
        if (used(c))
            for (int k = 0; k < cellNodeCount(mesh.cellType[c]); ++k) ++start_[static_cast<std::size_t>(mesh.cell(c)[k]) + 1];
    for (std::size_t i = 0; i < np; ++i) start_[i + 1] += start_[i];
    cells_.resize(static_cast<std::size_t>(start_[np]));
    std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t c = 0; c < nc; ++c)
        if (used(c))
            for (int k = 0; k < cellNodeCount(mesh.cellType[c]); ++k) cells_[fill[mesh.cell(c)[k]]++] = static_cast<std::int32_t>(c);
}

int NodeCells::cellsWithFace(const std::int32_t* v, int n, std::int64_t except, std::int32_t* cells, std::uint8_t* faces,
                             int max) const
{
    // The cells holding every node of the face: the intersection of the nodes' cell lists, each sorted, walked
    // together (sequential reads; a cell's own nodes are read only for the one or two cells found).
    std::int64_t at[4], end[4];
    for (int k = 0; k < n; ++k) at[k] = start_[v[k]], end[k] = start_[v[k] + 1];
    int found = 0;
    while (at[0] < end[0]) {
        std::int32_t d = cells_[at[0]];
        bool inAll = true;
        for (int k = 1; k < n; ++k) {
            while (at[k] < end[k] && cells_[at[k]] < d) ++at[k];
            if (at[k] == end[k]) return found;
            if (cells_[at[k]] > d) { // d is not in list k: move list 0 up to list k's cell
                inAll = false;
                const std::int32_t next = cells_[at[k]];
                while (at[0] < end[0] && cells_[at[0]] < next) ++at[0];
                break;
            }
        }
        if (!inAll) continue;
        ++at[0];
        if (d == except) continue;
        // d has every node of the face (a cell's nodes are distinct): it holds the face if one of its faces of
        // n nodes is made of them only
        const std::int32_t* dv = mesh_.cell(d);
        const CellFaceTable& D = cellFaces(mesh_.cellType[d]);
        for (int g = 0; g < D.numFaces; ++g) {
            if (D.faceSize[g] != n) continue;
            bool all = true;
            for (int k = 0; k < n && all; ++k) all = std::find(v, v + n, dv[D.node[g][k]]) != v + n;
            if (all) {
                if (found < max) cells[found] = d, faces[found] = static_cast<std::uint8_t>(g);
                ++found;
                break;
            }
        }
    }
    return found;
}

std::vector<std::int32_t> faceNeighbours(const HybridMesh& mesh, std::int64_t* shared3)
{
    const NodeCells index(mesh);
    std::vector<std::int32_t> nb(mesh.cellNodes.size(), -1);
    // A face found from one side is filled in for both: the other side skips the lookup. Entries are read
    // and written with relaxed atomics (both sides of a face may look it up at once; they write the same).
    auto load = [&](std::int64_t i) { return __atomic_load_n(&nb[static_cast<std::size_t>(i)], __ATOMIC_RELAXED); };
    auto store = [&](std::int64_t i, std::int32_t x) { __atomic_store_n(&nb[static_cast<std::size_t>(i)], x, __ATOMIC_RELAXED); };
    std::atomic<std::int64_t> firstShared{-1};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.numCells(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c < r.end(); ++c) {
            const CellFaceTable& T = cellFaces(mesh.cellType[c]);
            for (int f = 0; f < T.numFaces; ++f) {
                if (load(mesh.cellOffset[c] + f) >= 0) continue;
                std::int32_t v[4], d;
                std::uint8_t g;
                for (int k = 0; k < T.faceSize[f]; ++k) v[k] = mesh.cell(c)[T.node[f][k]];
                const int found = index.cellsWithFace(v, T.faceSize[f], static_cast<std::int64_t>(c), &d, &g, 1);
                if (found == 1) {
                    store(mesh.cellOffset[c] + f, d);
                    store(mesh.cellOffset[d] + g, static_cast<std::int32_t>(c));
                } else if (found > 1) {
                    std::int64_t expected = -1;
                    firstShared.compare_exchange_strong(expected, static_cast<std::int64_t>(c));
                }
            }
        }
    });
    if (shared3) *shared3 = firstShared.load();
    return nb;
}

} // namespace eiko
