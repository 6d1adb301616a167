// eikomesh — point welding by a sorted cell grid and union-find.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Weld.h"
#include "surface/UnionFind.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <vector>

namespace eiko {

std::size_t weldPoints(Surface& s, double tol)
{
    const std::size_t n = s.points.size();
    if (n == 0) return 0;
    UnionFind uf(n);
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    using Key = std::array<std::int64_t, 3>;
    Vec3 lo, hi;
    s.bounds(lo, hi);
    // Cell keys must fit in 64 bits; a tolerance that small is identical coordinates anyway.
    if (!(std::isfinite(tol) && (hi - lo).maxCoeff() / tol <= 1e14)) tol = 0;
    if (!(tol > 0)) {
        auto less = [&](std::int32_t a, std::int32_t b) {
            const Vec3 &p = s.points[a], &q = s.points[b];
            return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
        };
        std::sort(order.begin(), order.end(), less);
        for (std::size_t i = 1; i < n; ++i)
            if (s.points[order[i]] == s.points[order[i - 1]]) uf.unite(order[i], order[i - 1]);
    } else {
        // Cells of 16 tol, sorted: a point only looks into a neighbouring cell along the axes where
        // it lies within tol of the cell's side, so almost every point meets only its own cell.
        const double cell = 16.0 * tol;
        struct Entry {
            Key key;
            std::int32_t id;
        };
        std::vector<Entry> e(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) e[i].key[k] = static_cast<std::int64_t>(std::floor((s.points[i][k] - lo[k]) / cell));
            e[i].id = static_cast<std::int32_t>(i);
        }
        std::sort(e.begin(), e.end(), [](const Entry& x, const Entry& y) { return x.key != y.key ? x.key < y.key : x.id < y.id; });
        // Runs of equal keys, found by binary search on the sorted entries.
        auto run = [&](const Key& k) {
            auto lb = std::lower_bound(e.begin(), e.end(), k, [](const Entry& x, const Key& v) { return x.key < v; });
            auto ub = lb;
            while (ub != e.end() && ub->key == k) ++ub;
            return std::make_pair(lb, ub);
        };
        const double tol2 = tol * tol;
        std::size_t b = 0;
        while (b < n) {
            std::size_t m = b + 1;
            while (m < n && e[m].key == e[b].key) ++m;
            // Within the cell: sweep along x.
            std::vector<std::int32_t> ids;
            ids.reserve(m - b);
            for (std::size_t i = b; i < m; ++i) ids.push_back(e[i].id);
            std::sort(ids.begin(), ids.end(), [&](std::int32_t x, std::int32_t y) { return s.points[x].x() < s.points[y].x(); });
            for (std::size_t i = 0; i < ids.size(); ++i)
                for (std::size_t j = i + 1; j < ids.size() && s.points[ids[j]].x() - s.points[ids[i]].x() <= tol; ++j)
                    if ((s.points[ids[i]] - s.points[ids[j]]).squaredNorm() <= tol2) uf.unite(ids[i], ids[j]);
            // Across cell sides: from points within tol of a side, into the cells beyond it; of
            // each pair of cells only the lexicographically forward offset is visited.
            const Key& kc = e[b].key;
            const double reach = 1.01 * tol; // generous against rounding in the cell keys
            for (std::size_t i = b; i < m; ++i) {
                const Vec3& p = s.points[e[i].id];
                int from[3], to[3];
                for (int k = 0; k < 3; ++k) {
                    const double x = p[k] - lo[k];
                    from[k] = x - reach < kc[k] * cell ? -1 : 0;
                    to[k] = x + reach >= (kc[k] + 1) * cell ? 1 : 0;
                }
                for (int dx = from[0]; dx <= to[0]; ++dx)
                    for (int dy = from[1]; dy <= to[1]; ++dy)
                        for (int dz = from[2]; dz <= to[2]; ++dz) {
                            const int firstNonZero = dx != 0 ? dx : dy != 0 ? dy : dz;
                            if (firstNonZero <= 0) continue; // (0,0,0) or a backward offset
                            const auto [first, last] = run(Key{kc[0] + dx, kc[1] + dy, kc[2] + dz});
                            for (auto it = first; it != last; ++it)
                                if ((p - s.points[it->id]).squaredNorm() <= tol2) uf.unite(e[i].id, it->id);
                        }
            }
            b = m;
        }
    }
    if (tol > 0) {
        // A cluster holding two corners of one face that are not the same point would collapse that face
        // (a wing's trailing edge 3e-6 thick, welded at 1e-7 of a wind tunnel's diagonal): such clusters
        // merge identical points only.
        std::vector<char> bad(n, 0);
        bool any = false;
        for (const auto& f : s.faces) {
            const int m = Surface::arity(f);
            for (int k = 0; k < m; ++k)
                for (int l = k + 1; l < m; ++l)
                    if (f[k] != f[l] && uf.find(f[k]) == uf.find(f[l]) && s.points[f[k]] != s.points[f[l]])
                        bad[static_cast<std::size_t>(uf.find(f[k]))] = 1, any = true;
        }
        if (any) {
            UnionFind kept(n);
            std::vector<std::int32_t> exact;
            for (std::size_t i = 0; i < n; ++i) {
                const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
                if (!bad[static_cast<std::size_t>(r)]) kept.unite(static_cast<std::int32_t>(i), r);
                else exact.push_back(static_cast<std::int32_t>(i));
            }
            std::sort(exact.begin(), exact.end(), [&](std::int32_t a, std::int32_t b) {
                const Vec3 &p = s.points[a], &q = s.points[b];
                return std::tie(p.x(), p.y(), p.z(), a) < std::tie(q.x(), q.y(), q.z(), b);
            });
            for (std::size_t i = 1; i < exact.size(); ++i)
                if (s.points[exact[i]] == s.points[exact[i - 1]]) kept.unite(exact[i], exact[i - 1]);
            uf = std::move(kept);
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
    pts.reserve(static_cast<std::size_t>(std::count(used.begin(), used.end(), char(1)))); // exact: a 10 M-triangle STL keeps 1/6 of its points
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
