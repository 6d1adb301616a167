// eikomesh — the surface refined where the layers thin out across long edges (see Layers.h,
// edgesWhereLayersThin and refineWhereLayersThin).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "layers/Layers.h"

#include "common/Error.h"
#include "common/Keys.h"
#include "surface/Refine.h"

#include <cmath>
#include <unordered_set>

namespace eiko {

std::vector<std::pair<std::int32_t, std::int32_t>> edgesWhereLayersThin(const Surface& s, const LayerStack& stack,
                                                                        double T, double lengthFactor, double drop)
{
    std::vector<std::pair<std::int32_t, std::int32_t>> out;
    const auto& r = stack.nodeThicknessRatio;
    if (!(T > 0) || r.size() != s.numPoints()) return out;
    const double minLength2 = lengthFactor * T * lengthFactor * T;
    std::unordered_set<std::uint64_t> seen;
    for (const auto& F : s.faces) {
        if (Surface::isQuad(F)) continue; // the layers keep hexahedra on quads: not split
        for (int k = 0; k < 3; ++k) {
            const std::int32_t a = F[k], b = F[(k + 1) % 3];
            if (!(r[a] >= 0 && r[b] >= 0) || !(std::abs(r[a] - r[b]) > drop)) continue; // -1: no layers there
            if (!((s.points[a] - s.points[b]).squaredNorm() > minLength2)) continue;
            if (seen.insert(edgeKey(a, b)).second) out.emplace_back(a, b);
        }
    }
    return out;
}

LayerRefinement refineWhereLayersThin(Surface& surface, LayerStack& stack, const DistanceField& field,
                                      const LayerOptions& options, double below, double minGain, int maxRounds)
{
    LayerRefinement r;
    r.reachedBefore = stack.thicknessReached, r.fullBefore = stack.wallFacesFullThickness;
    r.facesBefore = r.facesAfter = surface.numFaces();
    if (!(stack.thicknessReached < below) || stack.layerDistance.empty()) return r;
    const double T = stack.layerDistance.back();
    for (; r.rounds < maxRounds; ++r.rounds) {
        const auto edges = edgesWhereLayersThin(surface, stack, T, 4.0, 0.5);
        if (edges.empty()) break;
        Surface finer = surface;
        const std::size_t n = splitEdgesAtMidpoints(finer, edges);
        if (n == 0) break;
        LayerStack again;
        try {
            again = growLayers(finer, field, options);
        } catch (const MeshingError&) {
            break; // the coarser surface's layers stand
        }
        if (!(again.thicknessReached > stack.thicknessReached + minGain) || again.skewFaces > stack.skewFaces) break;
        surface = std::move(finer), stack = std::move(again), r.edgesSplit += n;
    }
    r.facesAfter = surface.numFaces();
    return r;
}

} // namespace eiko
