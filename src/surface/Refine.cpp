// eikomesh — red-green refinement at edge midpoints (see Refine.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Refine.h"

#include "common/Keys.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace eiko {

std::size_t splitEdgesAtMidpoints(Surface& s, const std::vector<std::pair<std::int32_t, std::int32_t>>& edges)
{
    std::unordered_set<std::uint64_t> onQuad, isEdge;
    for (const auto& F : s.faces)
        for (int k = 0, n = Surface::arity(F); k < n; ++k)
            (n == 4 ? onQuad : isEdge).insert(edgeKey(F[k], F[(k + 1) % n]));
    std::unordered_map<std::uint64_t, std::int32_t> mid; // edge -> its new midpoint
    for (const auto& [a, b] : edges) {
        const std::uint64_t e = edgeKey(a, b);
        if (a == b || onQuad.count(e) || !isEdge.count(e) || mid.count(e)) continue;
        mid.emplace(e, static_cast<std::int32_t>(s.points.size()));
        s.points.push_back(0.5 * (s.points[a] + s.points[b]));
    }
    if (mid.empty()) return 0;
    const bool patches = s.facePatch.size() == s.faces.size();
    const std::size_t n0 = s.faces.size();
    auto add = [&](std::size_t f, std::int32_t a, std::int32_t b, std::int32_t c) {
        s.faces.push_back({a, b, c, -1});
        if (patches) s.facePatch.push_back(s.facePatch[f]);
    };
    for (std::size_t f = 0; f < n0; ++f) {
        const Surface::Face F = s.faces[f];
        if (Surface::isQuad(F)) continue;
        std::array<std::int32_t, 3> m; // m[k]: midpoint of edge (F[k], F[k+1]), or -1
        int split = 0;
        for (int k = 0; k < 3; ++k) {
            const auto it = mid.find(edgeKey(F[k], F[(k + 1) % 3]));
            m[k] = it == mid.end() ? -1 : it->second;
            split += m[k] >= 0;
        }
        if (split == 0) continue;
        if (split == 3) { // red
            s.faces[f] = {m[0], m[1], m[2], -1};
            add(f, F[0], m[0], m[2]), add(f, m[0], F[1], m[1]), add(f, m[2], m[1], F[2]);
            continue;
        }
        // Rotate so that edge (v0, v1) is split and, with two, (v1, v2) too.
        int r = 0;
        if (split == 1) while (m[r] < 0) ++r;
        else while (!(m[r] >= 0 && m[(r + 1) % 3] >= 0)) ++r;
        const std::int32_t v0 = F[r], v1 = F[(r + 1) % 3], v2 = F[(r + 2) % 3], a = m[r];
        if (split == 1) { // green: from the opposite corner
            s.faces[f] = {v0, a, v2, -1};
            add(f, a, v1, v2);
            continue;
        }
        const std::int32_t b = m[(r + 1) % 3];
        s.faces[f] = {a, v1, b, -1}; // the corner cut off; the quad (v0, a, b, v2) on its shorter diagonal
        if ((s.points[v0] - s.points[b]).squaredNorm() <= (s.points[a] - s.points[v2]).squaredNorm())
            add(f, v0, a, b), add(f, v0, b, v2);
        else
            add(f, v0, a, v2), add(f, a, b, v2);
    }
    return mid.size();
}

LongEdgeSplit splitEdgesLongerThan(Surface& s, double maxLength, const std::vector<char>& patchSelected, double maxFaces)
{
    LongEdgeSplit r;
    if (!(maxLength > 0)) return r;
    const double faces0 = static_cast<double>(s.numFaces());
    for (int round = 0; round < 64; ++round) {
        std::vector<std::pair<std::int32_t, std::int32_t>> edges;
        double longest = 0, projected = 0;
        for (std::size_t f = 0; f < s.numFaces(); ++f) {
            const auto& F = s.faces[f];
            if (Surface::isQuad(F)) continue;
            if (!patchSelected.empty()) {
                const std::size_t p = f < s.facePatch.size() ? static_cast<std::size_t>(s.facePatch[f]) : 0;
                if (p >= patchSelected.size() || !patchSelected[p]) continue;
            }
            for (int k = 0; k < 3; ++k) {
                const double l = (s.points[F[k]] - s.points[F[(k + 1) % 3]]).norm();
                longest = std::max(longest, l);
                if (l > maxLength) edges.emplace_back(F[k], F[(k + 1) % 3]), projected += (l / maxLength) * (l / maxLength);
            }
        }
        if (round == 0) {
            r.longest = longest;
            // About (l / maxLength)^2 faces per edge of length l (an edge's triangles' red refinement), counted
            // from both sides: over the count for fat triangles, far over for long thin ones; each edge at the
            // longest edge's length, as this was, refused hinge.stl's split (6,272 faces) as ~136,000.
            r.projectedFaces = faces0 + projected;
            if (!edges.empty() && r.projectedFaces > maxFaces) {
                r.refused = true;
                return r;
            }
        }
        if (edges.empty()) break;
        r.split += splitEdgesAtMidpoints(s, edges);
        if (static_cast<double>(s.numFaces()) > maxFaces) break;
    }
    return r;
}

} // namespace eiko
