// eikomesh — subdomains of a tetrahedral mesh (see Partition.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Partition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace eiko {

double triangleRadiusEdge(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const double area2 = (b - a).cross(c - a).norm(); // twice the area
    const double shortest = std::min({la, lb, lc});
    if (!(area2 > 0) || !(shortest > 0)) return std::numeric_limits<double>::infinity();
    return la * lb * lc / (2 * area2) / shortest; // R = abc / (4 area)
}

std::vector<std::int32_t> partitionTets(const std::vector<Vec3>& points,
                                        const std::vector<std::array<std::int32_t, 4>>& tets,
                                        const std::vector<std::array<std::int32_t, 4>>& neighbours, int parts,
                                        double maxRadiusEdge, int passes, PartitionReport* report)
{
    const std::size_t n = tets.size();
    parts = std::max(1, parts);
    std::vector<std::int32_t> part(n, 0);
    std::vector<Vec3> centroid(n);
    for (std::size_t t = 0; t < n; ++t)
        centroid[t] = 0.25 * (points[tets[t][0]] + points[tets[t][1]] + points[tets[t][2]] + points[tets[t][3]]);

    // Recursive bisection: a range of `order` becomes `k` parts numbered from `first`; uneven k splits
    // its tets in proportion, so every part gets about n / parts.
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    struct Range { std::size_t begin, end; int first, k; };
    std::vector<Range> todo{{0, n, 0, parts}};
    while (!todo.empty()) {
        const Range r = todo.back();
        todo.pop_back();
        if (r.k == 1 || r.end - r.begin < 2) {
            for (std::size_t i = r.begin; i < r.end; ++i) part[order[i]] = r.first;
            continue;
        }
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (std::size_t i = r.begin; i < r.end; ++i) lo = lo.cwiseMin(centroid[order[i]]), hi = hi.cwiseMax(centroid[order[i]]);
        int axis = 0;
        (hi - lo).maxCoeff(&axis);
        const int kLeft = r.k / 2;
        const std::size_t mid = r.begin + (r.end - r.begin) * kLeft / r.k;
        std::nth_element(order.begin() + r.begin, order.begin() + mid, order.begin() + r.end,
                         [&](std::int32_t a, std::int32_t b) { return centroid[a][axis] < centroid[b][axis]; });
        todo.push_back({r.begin, mid, r.first, kLeft});
        todo.push_back({mid, r.end, r.first + kLeft, r.k - kLeft});
    }

    auto faceQuality = [&](std::size_t t, int j) {
        std::int32_t v[3], k = 0;
        for (int i = 0; i < 4; ++i)
            if (i != j) v[k++] = tets[t][i];
        return triangleRadiusEdge(points[v[0]], points[v[1]], points[v[2]]);
    };
    auto countBad = [&](std::size_t* faces) {
        std::size_t bad = 0, all = 0;
        for (std::size_t t = 0; t < n; ++t)
            for (int j = 0; j < 4; ++j) {
                const std::int32_t u = neighbours[t][j];
                if (u < 0 || static_cast<std::size_t>(u) <= t || part[u] == part[t]) continue;
                ++all;
                bad += faceQuality(t, j) > maxRadiusEdge;
            }
        if (faces) *faces = all;
        return bad;
    };
    PartitionReport rep;
    rep.parts = parts;
    if (parts > 1) {
        rep.badBefore = countBad(nullptr);
        std::vector<std::uint8_t> moves(n, 0);
        for (int pass = 0; pass < passes; ++pass) {
            std::size_t movedNow = 0;
            for (std::size_t t = 0; t < n; ++t)
                for (int j = 0; j < 4; ++j) {
                    const std::int32_t u = neighbours[t][j];
                    if (u < 0 || part[u] == part[t] || faceQuality(t, j) <= maxRadiusEdge) continue;
                    // Move whichever of the two has moved less (u on a tie): the face leaves the interface.
                    const std::int32_t m = moves[u] <= moves[t] ? u : static_cast<std::int32_t>(t);
                    if (moves[m] >= 2) continue;
                    part[m] = part[m == u ? static_cast<std::int32_t>(t) : u];
                    ++moves[m], ++movedNow;
                    if (m == static_cast<std::int32_t>(t)) break;
                }
            rep.moved += movedNow;
            if (!movedNow) break;
        }
        rep.badAfter = countBad(&rep.interfaceFaces);
    }
    if (report) *report = rep;
    return part;
}

} // namespace eiko
