// eikomesh — Delaunay edge flips inside the flat parts of a surface.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/DelaunayFlips.h"

#include "surface/EdgeFaces.h"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace eiko {

namespace {

/// The angle at p between the directions to q and r.
double angleAt(const Vec3& p, const Vec3& q, const Vec3& r)
{
    const Vec3 u = q - p, v = r - p;
    return std::atan2(u.cross(v).norm(), u.dot(v));
}

} // namespace

std::size_t flipCoplanarToDelaunay(Surface& s, double maxAngle)
{
    const double cosMax = std::cos(maxAngle);
    EdgeFaces edges = edgeFaces(s);
    // Every triangle edge once, in the order of the faces that first hold it.
    std::vector<std::pair<std::int32_t, std::int32_t>> todo;
    todo.reserve(3 * s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& F = s.faces[f];
        if (Surface::isQuad(F)) continue;
        for (int k = 0; k < 3; ++k)
            if (edges.at(edgeKey(F[k], F[(k + 1) % 3]))[0] == static_cast<std::int32_t>(f)) todo.emplace_back(F[k], F[(k + 1) % 3]);
    }
    auto patchOf = [&](std::int32_t f) { return static_cast<std::size_t>(f) < s.facePatch.size() ? s.facePatch[f] : 0; };
    auto replace = [&](std::int32_t u, std::int32_t v, std::int32_t from, std::int32_t to) {
        auto& e = edges[edgeKey(u, v)];
        for (int i = 0; i < 2; ++i)
            if (e[i] == from) e[i] = to;
    };
    const std::size_t limit = 20 * s.faces.size() + 100; // off the plane the flips need not end
    std::size_t flips = 0;
    while (!todo.empty() && flips < limit) {
        const auto [u, v] = todo.back();
        todo.pop_back();
        const auto it = edges.find(edgeKey(u, v));
        if (it == edges.end() || it->second[2] != 2) continue;
        const std::int32_t t = it->second[0], n = it->second[1];
        if (t == n || patchOf(t) != patchOf(n)) continue;
        auto& T = s.faces[t];
        auto& N = s.faces[n];
        // T = (a, b, c) with the edge a -> b, N = (b, a, d).
        int k = 0;
        while (k < 3 && !((T[k] == u && T[(k + 1) % 3] == v) || (T[k] == v && T[(k + 1) % 3] == u))) ++k;
        if (k == 3) continue;
        const std::int32_t a = T[k], b = T[(k + 1) % 3], c = T[(k + 2) % 3];
        int j = 0;
        while (j < 3 && !(N[j] == b && N[(j + 1) % 3] == a)) ++j;
        if (j == 3) continue; // inconsistent orientation: the check reports it
        const std::int32_t d = N[(j + 2) % 3];
        if (c == d || edges.count(edgeKey(c, d))) continue;
        const Vec3 &A = s.points[a], &B = s.points[b], &C = s.points[c], &D = s.points[d];
        const Vec3 nt = (B - A).cross(C - A), nn = (A - B).cross(D - B);
        const double lt = nt.norm(), ln = nn.norm();
        if (!(lt > 0 && ln > 0) || nt.dot(nn) < cosMax * lt * ln) continue; // a crease, or a flat face
        if (!(angleAt(C, A, B) + angleAt(D, B, A) > M_PI * (1 + 1e-12))) continue; // Delaunay already
        // The flip to (c, a, d) and (d, b, c): both facing as the two did (the quad is convex there).
        const Vec3 normal = nt / lt + nn / ln;
        if (!((A - C).cross(D - C).dot(normal) > 0 && (B - D).cross(C - D).dot(normal) > 0)) continue;
        T = {c, a, d, -1};
        N = {d, b, c, -1};
        edges.erase(it);
        edges[edgeKey(c, d)] = {t, n, 2};
        replace(a, d, n, t); // a -> d moved from N to T; c -> a stays in T
        replace(b, c, t, n); // b -> c moved from T to N; d -> b stays in N
        todo.insert(todo.end(), {{c, a}, {a, d}, {d, b}, {b, c}});
        ++flips;
    }
    return flips;
}

} // namespace eiko
