// eikomesh — flat cap triangles removed by edge flips.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Caps.h"
#include "surface/EdgeFaces.h"
#include "surface/SelfIntersection.h"

#include "common/Keys.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace eiko {

namespace {

double ratio(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const double l2 = std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
    const double area2 = (b - a).cross(c - a).norm();
    return area2 > 0 ? l2 / area2 : std::numeric_limits<double>::infinity();
}

} // namespace

std::size_t flipFlatCaps(Surface& s, double maxRatio)
{
    std::size_t flips = 0;
    for (int pass = 0; pass < 8; ++pass) {
        // Edge -> the triangles on it; any edge on a quad or on more than two faces is left alone.
        EdgeFaces edges = edgeFaces(s);
        // Point -> its faces, kept true under the flips: a flip is tested against the faces around its quad.
        std::vector<std::vector<std::int32_t>> around(s.points.size());
        for (std::size_t f = 0; f < s.faces.size(); ++f)
            for (int k = 0; k < Surface::arity(s.faces[f]); ++k) around[s.faces[f][k]].push_back(static_cast<std::int32_t>(f));
        auto move = [&](std::int32_t v, std::int32_t f, bool add) {
            auto& l = around[v];
            if (add) l.push_back(f);
            else l.erase(std::remove(l.begin(), l.end(), f), l.end());
        };
        // A cap whose apex sits next to a sharp fold (CSG cuts make them) can flip into the faces around
        // it: the flip must not make the surface cut itself.
        auto crossesAround = [&](const std::array<std::int32_t, 3>& t0, const std::array<std::int32_t, 3>& t1,
                                 std::size_t t, std::int32_t n) {
            for (const std::int32_t v : {t0[0], t0[1], t0[2], t1[1]}) // b, m, c and a
                for (const std::int32_t g : around[v]) {
                    if (g == static_cast<std::int32_t>(t) || g == n) continue;
                    const auto& G = s.faces[g];
                    for (int h = 0; h + 2 < Surface::arity(G); ++h) { // a quad as its triangles (0,1,2), (0,2,3)
                        const std::array<std::int32_t, 3> u{G[0], G[h + 1], G[h + 2]};
                        if (!((s.points[u[1]] - s.points[u[0]]).cross(s.points[u[2]] - s.points[u[0]]).squaredNorm() > 0))
                            continue; // degenerate: reported by the surface check, no plane to cross
                        if (trianglesIntersect(s.points, t0, u) || trianglesIntersect(s.points, t1, u)) return true;
                    }
                }
            return false;
        };
        std::size_t flipsThisPass = 0;
        for (std::size_t t = 0; t < s.faces.size(); ++t) {
            auto& T = s.faces[t];
            if (Surface::isQuad(T)) continue;
            const Vec3 &p0 = s.points[T[0]], &p1 = s.points[T[1]], &p2 = s.points[T[2]];
            const double q = ratio(p0, p1, p2);
            if (!(q > maxRatio)) continue;
            // The longest edge (a → b in T's orientation) and the apex m.
            int k = 0;
            double best = -1;
            for (int i = 0; i < 3; ++i) {
                const double l = (s.points[T[i]] - s.points[T[(i + 1) % 3]]).squaredNorm();
                if (l > best) best = l, k = i;
            }
            const std::int32_t a = T[k], b = T[(k + 1) % 3], m = T[(k + 2) % 3];
            const Vec3 ab = s.points[b] - s.points[a];
            const double u = (s.points[m] - s.points[a]).dot(ab) / ab.squaredNorm();
            // A cap has its apex's angle near 180 degrees: the foot inside the edge, farther from either end
            // than ten times the height (about 170 degrees). The apex may sit close to one end (a short side:
            // CSG exports and remeshed creases make those); a needle's apex is as close to its end as to the edge.
            const double len = std::sqrt(ab.squaredNorm()), height = len / q;
            if (!(std::min(u, 1 - u) * len > 10 * height)) continue; // a needle, not a cap
            const auto it = edges.find(edgeKey(a, b));
            if (it == edges.end() || it->second[2] != 2) continue;
            const std::int32_t n = it->second[0] == static_cast<std::int32_t>(t) ? it->second[1] : it->second[0];
            if (n < 0 || Surface::isQuad(s.faces[n])) continue;
            auto& N = s.faces[n];
            int j = 0;
            while (j < 3 && !(N[j] == b && N[(j + 1) % 3] == a)) ++j;
            if (j == 3) continue; // inconsistent orientation: not ours to fix here
            const std::int32_t c = N[(j + 2) % 3];
            if (c == m || edges.count(edgeKey(m, c))) continue;
            const double q1 = ratio(s.points[b], s.points[m], s.points[c]);
            const double q2 = ratio(s.points[m], s.points[a], s.points[c]);
            if (!(std::max(q1, q2) < q)) continue;
            if (crossesAround({b, m, c}, {m, a, c}, t, n)) continue;
            T = {b, m, c, -1};
            N = {m, a, c, -1};
            move(a, static_cast<std::int32_t>(t), false), move(c, static_cast<std::int32_t>(t), true);
            move(b, n, false), move(m, n, true);
            if (t < s.facePatch.size() && static_cast<std::size_t>(n) < s.facePatch.size()) s.facePatch[t] = s.facePatch[n];
            // Keep the edge map true for the rest of this pass.
            edges.erase(edgeKey(a, b));
            edges[edgeKey(m, c)] = {static_cast<std::int32_t>(t), n, 2};
            auto& bc = edges[edgeKey(b, c)];
            for (int i = 0; i < 2; ++i)
                if (bc[i] == n) bc[i] = static_cast<std::int32_t>(t);
            auto& ma = edges[edgeKey(m, a)];
            for (int i = 0; i < 2; ++i)
                if (ma[i] == static_cast<std::int32_t>(t)) ma[i] = n;
            ++flipsThisPass;
        }
        flips += flipsThisPass;
        if (!flipsThisPass) break;
    }
    return flips;
}

} // namespace eiko
