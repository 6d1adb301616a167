// eikomesh — which cells hold a face (see FaceNeighbours.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "mesh/FaceNeighbours.h"

#include "common/Keys.h"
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
    int pivot = 0;
    for (int k = 1; k < n; ++k)
        if (start_[v[k] + 1] - start_[v[k]] < start_[v[pivot] + 1] - start_[v[pivot]]) pivot = k;
    const FaceKey key = faceKey(v, n);
    int found = 0;
    for (std::int64_t i = start_[v[pivot]]; i < start_[v[pivot] + 1]; ++i) {
        const std::int32_t d = cells_[i];
        if (d == except) continue;
        const std::int32_t* dv = mesh_.cell(d);
        const int dn = cellNodeCount(mesh_.cellType[d]);
        bool all = true;
        for (int k = 0; k < n && all; ++k) all = std::find(dv, dv + dn, v[k]) != dv + dn;
        if (!all) continue;
        const CellFaceTable& D = cellFaces(mesh_.cellType[d]);
        for (int g = 0; g < D.numFaces; ++g) {
            if (D.faceSize[g] != n) continue;
            std::int32_t w[4];
            for (int k = 0; k < n; ++k) w[k] = dv[D.node[g][k]];
            if (faceKey(w, n) == key) {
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
    std::atomic<std::int64_t> firstShared{-1};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.numCells(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c < r.end(); ++c) {
            const CellFaceTable& T = cellFaces(mesh.cellType[c]);
            for (int f = 0; f < T.numFaces; ++f) {
                std::int32_t v[4], d;
                std::uint8_t g;
                for (int k = 0; k < T.faceSize[f]; ++k) v[k] = mesh.cell(c)[T.node[f][k]];
                const int found = index.cellsWithFace(v, T.faceSize[f], static_cast<std::int64_t>(c), &d, &g, 1);
                if (found == 1) nb[mesh.cellOffset[c] + f] = d;
                else if (found > 1) {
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
