// eikomesh — wall edges along which the layers thin out (see Layers.h, edgesWhereLayersThin).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "layers/Layers.h"

#include "common/Keys.h"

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

} // namespace eiko
