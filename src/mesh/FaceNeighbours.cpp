// eikomesh — the cell across each cell face (see FaceNeighbours.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "mesh/FaceNeighbours.h"

#include "common/Keys.h"
#include "mesh/MeshCheck.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

namespace eiko {

std::vector<std::int32_t> faceNeighbours(const HybridMesh& mesh, std::int64_t* shared3)
{
    const std::size_t nc = mesh.numCells(), np = mesh.numPoints();
    // node -> cells (CSR, cells ascending)
    std::vector<std::int64_t> start(np + 1, 0);
    for (auto v : mesh.cellNodes) ++start[static_cast<std::size_t>(v) + 1];
    for (std::size_t i = 0; i < np; ++i) start[i + 1] += start[i];
    std::vector<std::int32_t> cellsOf(mesh.cellNodes.size());
    {
        std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
        for (std::size_t c = 0; c < nc; ++c)
            for (int k = 0; k < cellNodeCount(mesh.cellType[c]); ++k) cellsOf[fill[mesh.cell(c)[k]]++] = static_cast<std::int32_t>(c);
    }
    std::vector<std::int32_t> nb(mesh.cellNodes.size(), -1);
    std::atomic<std::int64_t> firstShared{-1};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nc, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c < r.end(); ++c) {
            const CellFaceTable& T = cellFaces(mesh.cellType[c]);
            const std::int32_t* cv = mesh.cell(c);
            for (int f = 0; f < T.numFaces; ++f) {
                const int n = T.faceSize[f];
                std::int32_t v[4];
                int pivot = 0;
                for (int k = 0; k < n; ++k) {
                    v[k] = cv[T.node[f][k]];
                    if (start[v[k] + 1] - start[v[k]] < start[v[pivot] + 1] - start[v[pivot]]) pivot = k;
                }
                const FaceKey key = faceKey(v, n);
                std::int32_t found = -1;
                int matches = 0;
                for (std::int64_t i = start[v[pivot]]; i < start[v[pivot] + 1]; ++i) {
                    const std::int32_t d = cellsOf[i];
                    if (static_cast<std::size_t>(d) == c) continue;
                    const std::int32_t* dv = mesh.cell(d);
                    const int dn = cellNodeCount(mesh.cellType[d]);
                    bool all = true;
                    for (int k = 0; k < n && all; ++k) all = std::find(dv, dv + dn, v[k]) != dv + dn;
                    if (!all) continue;
                    // d holds the nodes; is it d's face too (a triangle's nodes on a quad face are not)?
                    const CellFaceTable& D = cellFaces(mesh.cellType[d]);
                    for (int g = 0; g < D.numFaces; ++g) {
                        if (D.faceSize[g] != n) continue;
                        std::int32_t w[4];
                        for (int k = 0; k < n; ++k) w[k] = dv[D.node[g][k]];
                        if (faceKey(w, n) == key) {
                            found = d, ++matches;
                            break;
                        }
                    }
                }
                if (matches == 1) nb[mesh.cellOffset[c] + f] = found;
                else if (matches > 1) {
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
