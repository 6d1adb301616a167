// eikomesh — the faces on each edge of a surface, for the edge flips (surface/Caps.h, surface/DelaunayFlips.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "common/Keys.h"
#include "surface/Surface.h"

#include <array>
#include <cstdint>
#include <unordered_map>

namespace eiko {

/// Edge (edgeKey) -> {the first face on it, the second, a count}: the count adds 1 per triangle and 3 per
/// quad, so exactly 2 means the edge of two triangles and of no other face — the edges a flip may take.
using EdgeFaces = std::unordered_map<std::uint64_t, std::array<std::int32_t, 3>>;

inline EdgeFaces edgeFaces(const Surface& s)
{
    EdgeFaces edges;
    edges.reserve(2 * s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& F = s.faces[f];
        const int n = Surface::arity(F);
        for (int k = 0; k < n; ++k) {
            auto& e = edges.try_emplace(edgeKey(F[k], F[(k + 1) % n]), std::array<std::int32_t, 3>{-1, -1, 0}).first->second;
            if (e[2] < 2) e[e[2]] = static_cast<std::int32_t>(f);
            e[2] += n == 4 ? 3 : 1;
        }
    }
    return edges;
}

} // namespace eiko
