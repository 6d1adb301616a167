// eikomesh — point welding by a sorted cell grid and union-find.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Weld.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace eiko {
namespace {

struct UnionFind {
    std::vector<std::int32_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    std::int32_t find(std::int32_t x)
    {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::int32_t a, std::int32_t b)
    {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b); // root = lowest index
    }
};

} // namespace

std::size_t weldPoints(Surface& s, double tol)
{
    const std::size_t n = s.points.size();
    if (n == 0) return 0;
    UnionFind uf(n);
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    Vec3 lo, hi;
    s.bounds(lo, hi);
    // Cell keys must fit in 64 bits; a tolerance that small is identical coordinates anyway.
    if (tol > 0 && (hi - lo).maxCoeff() / tol > 1e15) tol = 0;
    if (!(tol > 0)) {
        auto less = [&](std::int32_t a, std::int32_t b) {
            const Vec3 &p = s.points[a], &q = s.points[b];
            return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
        };
        std::sort(order.begin(), order.end(), less);
        for (std::size_t i = 1; i < n; ++i)
            if (s.points[order[i]] == s.points[order[i - 1]]) uf.unite(order[i], order[i - 1]);
    } else {
        // Cells of size tol: close points lie in the same or a neighbouring cell.
        using Key = std::array<std::int64_t, 3>;
        std::vector<Key> key(n);
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) key[i][k] = static_cast<std::int64_t>(std::floor((s.points[i][k] - lo[k]) / tol));
        std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return key[a] < key[b]; });
        std::vector<Key> sortedKeys(n);
        for (std::size_t i = 0; i < n; ++i) sortedKeys[i] = key[order[i]];
        const double tol2 = tol * tol;
        for (std::size_t i = 0; i < n; ++i) {
            const std::int32_t a = order[i];
            const Key& ka = key[a];
            // Visit the 13 "forward" neighbour cells plus this cell, so each cell pair is seen once.
            for (int dx = 0; dx <= 1; ++dx)
                for (int dy = (dx ? -1 : 0); dy <= 1; ++dy)
                    for (int dz = (dx || dy ? -1 : 0); dz <= 1; ++dz) {
                        const Key kb{ka[0] + dx, ka[1] + dy, ka[2] + dz};
                        auto range = std::equal_range(sortedKeys.begin(), sortedKeys.end(), kb);
                        for (auto it = range.first; it != range.second; ++it) {
                            const std::int32_t b = order[it - sortedKeys.begin()];
                            if (b == a || (kb == ka && b < a)) continue;
                            if ((s.points[a] - s.points[b]).squaredNorm() <= tol2) uf.unite(a, b);
                        }
                    }
        }
    }
    // Remap faces to cluster roots, then keep only referenced points (in order of first index).
    std::vector<std::int32_t> newId(n, -1);
    std::vector<char> used(n, 0);
    for (auto& f : s.faces)
        for (int k = 0; k < Surface::arity(f); ++k) {
            f[k] = uf.find(f[k]);
            used[f[k]] = 1;
        }
    std::vector<Vec3> pts;
    pts.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        if (used[i]) {
            newId[i] = static_cast<std::int32_t>(pts.size());
            pts.push_back(s.points[i]);
        }
    for (auto& f : s.faces)
        for (int k = 0; k < Surface::arity(f); ++k) f[k] = newId[f[k]];
    const std::size_t removed = n - pts.size();
    s.points = std::move(pts);
    return removed;
}

} // namespace eiko
