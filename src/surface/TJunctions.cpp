// eikomesh — T-junctions closed by splitting the face across them (see TJunctions.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/TJunctions.h"
#include "surface/AabbTree.h"

#include "common/Keys.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace eiko {

TJunctionRepair closeTJunctions(Surface& s, double tol)
{
    TJunctionRepair r;
    std::vector<char> counted(s.numPoints(), 0);
    for (int pass = 0; pass < 16; ++pass) {
        // Open edges: undirected edges used by one face only, with that face and the edge's place in it.
        struct Use {
            std::int32_t face = -1, k = 0, count = 0;
        };
        std::unordered_map<std::uint64_t, Use> uses;
        uses.reserve(3 * s.numFaces());
        for (std::size_t f = 0; f < s.numFaces(); ++f) {
            const Surface::Face& F = s.faces[f];
            const int m = Surface::arity(F);
            for (int k = 0; k < m; ++k) {
                Use& u = uses[edgeKey(F[k], F[(k + 1) % m])];
                if (u.count++ == 0) u.face = std::int32_t(f), u.k = k;
            }
        }
        struct Open {
            std::int32_t face, k, a, b;
        };
        std::vector<Open> open;
        for (const auto& [e, u] : uses)
            if (u.count == 1 && !Surface::isQuad(s.faces[std::size_t(u.face)])) {
                const Surface::Face& F = s.faces[std::size_t(u.face)];
                open.push_back({u.face, u.k, F[u.k], F[(u.k + 1) % 3]});
            }
        if (open.empty()) break;
        std::sort(open.begin(), open.end(), [](const Open& x, const Open& y) { return x.face != y.face ? x.face < y.face : x.k < y.k; });
        std::vector<std::int32_t> ends;
        for (const Open& o : open) ends.push_back(o.a), ends.push_back(o.b);
        std::sort(ends.begin(), ends.end());
        ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
        std::vector<AabbBox> boxes(open.size());
        for (std::size_t i = 0; i < open.size(); ++i) {
            const Vec3 &a = s.points[std::size_t(open[i].a)], &b = s.points[std::size_t(open[i].b)];
            boxes[i] = {a.cwiseMin(b) - Vec3::Constant(tol), a.cwiseMax(b) + Vec3::Constant(tol)};
        }
        const AabbTree tree(boxes);
        // Per open edge, the open edges' end points on it, by their place along it.
        std::vector<std::vector<std::pair<double, std::int32_t>>> on(open.size());
        for (const std::int32_t v : ends) {
            const Vec3& p = s.points[std::size_t(v)];
            tree.anyContaining(p, [&](std::int32_t i) {
                const Open& o = open[std::size_t(i)];
                if (v == o.a || v == o.b) return false;
                const Vec3 &a = s.points[std::size_t(o.a)], &b = s.points[std::size_t(o.b)];
                const Vec3 ab = b - a;
                const double len2 = ab.squaredNorm();
                if (!(len2 > 0)) return false;
                const double t = (p - a).dot(ab) / len2;
                const double margin = tol / std::sqrt(len2);
                if (t <= margin || t >= 1 - margin) return false;
                if ((a + t * ab - p).squaredNorm() > tol * tol) return false;
                on[std::size_t(i)].emplace_back(t, v);
                return false;
            });
        }
        // Each face split across one edge per pass (its other edges' points, if any, in the next pass).
        std::size_t split = 0;
        std::int32_t lastFace = -1;
        for (std::size_t i = 0; i < open.size(); ++i) {
            if (on[i].empty() || open[i].face == lastFace) continue;
            lastFace = open[i].face;
            auto& pts = on[i];
            std::sort(pts.begin(), pts.end());
            const Surface::Face F = s.faces[std::size_t(open[i].face)];
            const std::int32_t a = open[i].a, b = open[i].b, c = F[(open[i].k + 2) % 3];
            std::vector<std::int32_t> chain{a};
            for (const auto& tv : pts)
                if (tv.second != chain.back() && tv.second != c) chain.push_back(tv.second);
            chain.push_back(b);
            if (chain.size() < 3) continue;
            const std::int32_t patch = s.facePatch.empty() ? 0 : s.facePatch[std::size_t(open[i].face)];
            s.faces[std::size_t(open[i].face)] = {chain[0], chain[1], c, -1};
            for (std::size_t j = 1; j + 1 < chain.size(); ++j) {
                s.faces.push_back({chain[j], chain[j + 1], c, -1});
                if (!s.facePatch.empty()) s.facePatch.push_back(patch);
            }
            for (std::size_t j = 1; j + 1 < chain.size(); ++j)
                if (!counted[std::size_t(chain[j])]) counted[std::size_t(chain[j])] = 1, ++r.points;
            ++r.faces, ++split;
        }
        if (!split) break;
    }
    return r;
}

} // namespace eiko
